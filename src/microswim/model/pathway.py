"""The E. coli chemotaxis signalling pathway (paper Experimental Section, Eq. 5-8; MODEL.md s. 2).

Every function here is written with NumPy ufuncs only, so the same source serves two uses:
called from Python it works elementwise on arrays (the NumPy reference engine), and compiled
with ``numba.njit`` it works on scalars inside the fast kernels (see :mod:`microswim.engine.kernels`).
The two formulas inside the kernels' vectorised passes, the ligand energy and the activity, exist
in two compilations of one source: with NumPy's log and exp (``ligand_energy``,
``activity_from_energy``) and with :mod:`microswim.numerics.vecmath`'s vectorisable ones
(``ligand_energy_v``, ``activity_from_energy_v``, the kernels' batched passes only).

Units: ligand L, K_i, K_a in mM; CheY-P Yp, beta, K_D in uM; rates in 1/s; free energies in kT.
"""

from __future__ import annotations

import numpy as np
from numba.extending import register_jitable

from ..numerics.vecmath import vexp, vlog


def _named(fn, name: str, doc: str):
    fn.__name__ = fn.__qualname__ = name
    fn.__doc__ = doc
    return register_jitable(fn)


def _ligand_energy_with(log, name: str, doc: str):
    """The ligand energy with the natural log ``log``: written once, compiled twice."""

    def energy(L, K_i, K_a):
        return log((1.0 + L / K_i) / (1.0 + L / K_a))

    return _named(energy, name, doc)


def _activity_with(exp, name: str, doc: str):
    """The activity with the exponential ``exp``: written once, compiled twice."""

    def activity(m, lig, N, alpha, m0):
        return 1.0 / (1.0 + exp(N * (alpha * (m0 - m) + lig)))

    return _named(activity, name, doc)


_LIGAND_DOC = """Ligand part of the receptor free energy, kT: ln(1 + L/K_i) - ln(1 + L/K_a), as one log
(paper Eq. 5; L, K_i, K_a in mM)"""
_ACTIVITY_DOC = """Kinase activity a = 1 / (1 + exp(N F)), F = alpha (m0 - m) + lig (paper Eq. 6): m the
methylation level, lig the ligand energy (kT, :func:`ligand_energy`), N receptors per cluster,
alpha kT per methyl group, m0 the methylation offset"""
#: With NumPy's log: the reference backend, the set-up and the kernels' scalar paths (where
#: numba compiles it with the C library's log).
ligand_energy = _ligand_energy_with(np.log, "ligand_energy", _LIGAND_DOC + ".")
#: With vecmath's vectorisable log (< 1 ulp from libm's): the kernels' vectorised passes only.
ligand_energy_v = _ligand_energy_with(vlog, "ligand_energy_v", _LIGAND_DOC + ", with vecmath's log (kernels).")
#: With NumPy's exp: the reference backend.
activity_from_energy = _activity_with(np.exp, "activity_from_energy", _ACTIVITY_DOC + ".")
#: With vecmath's vectorisable exp: the kernels' vectorised passes only.
activity_from_energy_v = _activity_with(
    vexp, "activity_from_energy_v", _ACTIVITY_DOC + ", with vecmath's exp (kernels)."
)


@register_jitable
def mixed_energy(L, K_i, K_a, w, K_i2, K_a2):
    """Ligand energy per receptor of a mixed cluster (extension), kT:
    (1 - w) ln((1 + L/K_i)/(1 + L/K_a)) + w ln((1 + L/K_i')/(1 + L/K_a')), with w the Tsr
    fraction and K_i2 = K_i', K_a2 = K_a' (mM) the Tsr constants.

    MWC with two receptor species in one cluster (Mello and Tu 2005; Keymer et al. 2006):
    N_tot F = N_Tar f_Tar + N_Tsr f_Tsr, each f = alpha (m0 - m) + its ligand term, so that
    N_tot F = N_tot (alpha (m0 - m) + this energy) with w = N_Tsr / N_tot."""
    return (1.0 - w) * ligand_energy(L, K_i, K_a) + w * ligand_energy(L, K_i2, K_a2)


@register_jitable
def free_energy(m, L, alpha, m0, K_i, K_a):
    """MWC free-energy difference (active - inactive) of one receptor, kT (paper Eq. 5, MODEL.md).

        F(m, L) = alpha (m0 - m) + ln(1 + L/K_i) - ln(1 + L/K_a)

    With K_i < K_a an attractant raises F (lowers the activity); methylation lowers F.
    """
    return alpha * (m0 - m) + ligand_energy(L, K_i, K_a)


@register_jitable
def activity(m, L, N, alpha, m0, K_i, K_a):
    """Kinase activity of a cluster of N receptors, a = 1 / (1 + exp(N F(m, L))) (paper Eq. 6)."""
    return activity_from_energy(m, ligand_energy(L, K_i, K_a), N, alpha, m0)


@register_jitable
def methylation_rate(a, K_R, K_B):
    """dm/dt = K_R (1 - a) - K_B a, 1/s (paper Eq. 7)."""
    return K_R * (1.0 - a) - K_B * a


@register_jitable
def adapted_activity(K_R, K_B):
    """Activity at which methylation is stationary, a0 = K_R / (K_R + K_B)."""
    return K_R / (K_R + K_B)


@register_jitable
def adapted_methylation(L, N, alpha, m0, K_i, K_a, a0):
    """Methylation m at which a(m, L) = a0: m = m0 + [ln((1+L/K_i)/(1+L/K_a)) - ln(1/a0 - 1)/N] / alpha."""
    return m0 + (ligand_energy(L, K_i, K_a) - np.log(1.0 / a0 - 1.0) / N) / alpha


def adaptation_time(K_R, K_B, N, alpha, a0):
    """Linear relaxation time of the activity after a small ligand step, s.

        tau = 1 / ((K_R + K_B) N alpha a0 (1 - a0))

    from da/dm = N alpha a (1 - a) and d(m)/dt = K_R - (K_R + K_B) a.
    """
    return 1.0 / ((K_R + K_B) * N * alpha * a0 * (1.0 - a0))


@register_jitable
def motor_free_energy(Yp, g0, g1, K_D):
    """dG(Yp) = g0/4 - (g1/2) Yp / (Yp + K_D), kT (paper Eq. 8)."""
    return g0 / 4.0 - (g1 / 2.0) * Yp / (Yp + K_D)


@register_jitable
def switching_rates(Yp, omega0, g0, g1, K_D):
    """Motor switching rates (k_plus, k_minus), 1/s (paper Eq. 8, after Sneddon et al. 2012).

    k_plus = omega0 exp(+dG) is tumble -> run, k_minus = omega0 exp(-dG) is run -> tumble.
    """
    dG = motor_free_energy(Yp, g0, g1, K_D)
    return omega0 * np.exp(dG), omega0 * np.exp(-dG)


@register_jitable
def tumble_bias(Yp, g0, g1, K_D):
    """Stationary probability of the tumble (CW) state, k_minus / (k_plus + k_minus).

    Equals 1 / (1 + exp(2 dG)); 1/2 at Yp = K_D when g0 = g1.
    """
    return 1.0 / (1.0 + np.exp(2.0 * motor_free_energy(Yp, g0, g1, K_D)))


@register_jitable
def leaving_rate(Yp, motor, omega0, g0, g1, K_D):
    """Rate of leaving the current motor state (0 run, 1 tumble), 1/s, with one exp.

    k_minus = omega0 exp(-dG) from a run, k_plus = omega0 exp(+dG) from a tumble: omega0 exp((2 motor - 1) dG).
    """
    return omega0 * np.exp((2.0 * motor - 1.0) * motor_free_energy(Yp, g0, g1, K_D))


@register_jitable
def switch_probability(rate, dt):
    """Probability of at least one switch in a step of length dt at a constant rate: 1 - exp(-k dt)."""
    return -np.expm1(-rate * dt)


@register_jitable
def spend_hazard(hazard, rate, dt):
    """Integrated-hazard switching: subtract k dt from the hazard left before the next switch.

    The hazard left is drawn as -ln(u) (an Exp(1) variable) at each switch; the motor switches in
    the first step that takes it to <= 0. Then P(no switch over steps 1..n) = exp(-sum k_j dt),
    the same law as switching with probability 1 - exp(-k dt) in each step, for one uniform
    draw (and one log) per switch instead of one per step.
    """
    return hazard - rate * dt
