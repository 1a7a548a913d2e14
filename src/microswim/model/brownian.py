"""Brownian motion (extension, docs/extensions.md): thermal kicks of beads and free cells.

Stokes-Einstein (fluctuation-dissipation) at the scenario's temperature T and viscosity eta:

    D   = kT mu_t = kT / (6 pi eta R f_t),     D_r = kT mu_r = kT / (8 pi eta R^3 f_r)

(f_t, f_r the drag factors, 1 by default). Each step of length dt a mobile bead is displaced
by sqrt(2 D dt) z (lab frame) and rotated by the rotation vector sqrt(2 D_r dt) z' (lab
frame, applied after the deterministic screw motion), z, z' standard normal 3-vectors: the
Euler-Maruyama step of the overdamped Langevin equations (orientation correlation
<e(t).e(0)> = exp(-2 D_r t) up to O(D_r dt) per unit time). A free cell gets the translational
kick only (its rotational diffusion is FreeBacteria.rotational_diffusion).

The kicks use each body's own random stream (``body_streams``), separate from the bacteria's
streams, so switching Brownian motion on leaves every other random number of a run unchanged.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba.extending import register_jitable

from ..numerics.rng import counter, normal_pair, stream_start, uniform
from ..numerics.vecmath import sincos_2pi, vlog
from .option import KernelCode, Option, var
from .rotations import quat_from_rotvec, quat_mul, quat_normalize
from .walls import HELD, STUCK

BOLTZMANN = 1.380649e-5  # pN um / K
_BODY_TAG = np.uint64(0x426F6479)  # 'Body': keeps body streams apart from bacterium streams
_U1, _U2, _U3, _U4, _U5 = (np.uint64(k) for k in range(1, 6))


def thermal_energy(temperature: float) -> float:
    """kT, pN um, at a temperature in K (4.05e-3 pN um at 20 C)."""
    return BOLTZMANN * temperature


def body_streams(key: np.uint64, first: int, n: int) -> np.ndarray:
    """Start states (n,) uint64 of the random streams of bodies first .. first + n - 1."""
    return stream_start(np.uint64(key) ^ _BODY_TAG, np.arange(first, first + n, dtype=np.uint64))


@register_jitable
def kick_normals(start, c):
    """Six standard normals of draw index c = step * SLOTS of a body stream (slots 0-5):
    the first three for translation, the last three for rotation."""
    z0, z1 = normal_pair(uniform(start, c), uniform(start, c + _U1))
    z2, z3 = normal_pair(uniform(start, c + _U2), uniform(start, c + _U3))
    z4, z5 = normal_pair(uniform(start, c + _U4), uniform(start, c + _U5))
    return z0, z1, z2, z3, z4, z5


class BrownianArrays(NamedTuple):
    """The Brownian option's record (the free cells' coefficients are FreeGroups.D_brown)."""

    diff_t: var("(S,)", "um^2/s", "translational diffusion coefficient kT mu_t of each bead (0 unless Brownian)")
    diff_r: var("(S,)", "rad^2/s", "rotational diffusion coefficient kT mu_r of each bead (0 unless Brownian)")


def build(scenario, params, sw, layout) -> BrownianArrays:
    kT = thermal_energy(scenario.fluid.temperature)
    # a cluster-mobility bead gets its kicks from its own 6x6 mobility (model/cluster_mobility.py)
    brown = layout.per_bead([float(g.brownian and g.mobility == "sphere") for g in layout.swimmer_groups])
    return BrownianArrays(diff_t=brown * kT * sw.mu_t, diff_r=brown * kT * sw.mu_r)


def kick_array(bstart, step):
    """The six normals of each body's kick (:func:`kick_normals`), as an (n, 6) array."""
    return np.stack(kick_normals(bstart, np.full(1, counter(step, 0))), 1)


def _numpy_kick(step, rec):
    """Reference: the beads' kicks after the screw motion; with the walls' hydrodynamics (``fac``,
    hydro.wall_factors' nine columns) the kicks of the local mobility and the Ito drift kT div(M) dt."""
    dt, fac, d = step.params.dt, step.fac, step.d
    z = kick_array(step.sw.bstart, step.step)
    if fac is not None:
        d = (
            d
            + np.sqrt(2.0 * rec.diff_t * dt)[:, None] * np.sqrt(fac[:, 0:3]) * z[:, :3]
            + (rec.diff_t * dt)[:, None] * fac[:, 3:6]
        )
        rv = np.sqrt(2.0 * rec.diff_r * dt)[:, None] * np.sqrt(fac[:, 6:9]) * z[:, 3:]
    else:
        d = d + np.sqrt(2.0 * rec.diff_t * dt)[:, None] * z[:, :3]
        rv = np.sqrt(2.0 * rec.diff_r * dt)[:, None] * z[:, 3:]
    qn = np.stack(quat_normalize(*quat_mul(*quat_from_rotvec(rv[:, 0], rv[:, 1], rv[:, 2]), *step.qn.T)), 1)
    return step._replace(d=d, qn=qn)


def _numpy_move(step, rec):
    """Reference: the free cells' kicks, masked like their swimming step (held cells stay, stuck ones slide)."""
    fr, stuck = step.fr, step.stuck
    kick = np.sqrt(2.0 * step.groups.D_brown * step.params.dt)[:, None] * kick_array(fr.bstart, step.step)[:, :3]
    kick[stuck, fr.trap_face[stuck] // 2] = 0.0
    kick[fr.trap == HELD] = 0.0
    fr.pos[:] += kick
    return step


def _kernel_setup(sw):
    """Kernel, before the parallel loop: each bead's body stream."""
    bstart = sw.bstart
    return bstart


def _kernel_kick(s, c, dt, px, py, pz, quat, wfx, wfy, wfz, gfx, gfy, gfz, dfx, dfy, dfz, diff_t, diff_r, bstart):
    """Kernel, each mobile bead after its screw motion: the thermal kicks of its position and orientation."""
    z0, z1, z2, z3, z4, z5 = kick_normals(bstart[s], c)
    kt, kr = math.sqrt(2.0 * diff_t[s] * dt), math.sqrt(2.0 * diff_r[s] * dt)
    # Ito drift kT div(M) dt of the position-dependent mobility (0 without walls' hydrodynamics)
    px = px + kt * math.sqrt(wfx) * z0 + diff_t[s] * dfx * dt
    py = py + kt * math.sqrt(wfy) * z1 + diff_t[s] * dfy * dt
    pz = pz + kt * math.sqrt(wfz) * z2 + diff_t[s] * dfz * dt
    bw, bx, by, bz = quat_from_rotvec(kr * math.sqrt(gfx) * z3, kr * math.sqrt(gfy) * z4, kr * math.sqrt(gfz) * z5)
    quat[s, 0], quat[s, 1], quat[s, 2], quat[s, 3] = quat_normalize(
        *quat_mul(bw, bx, by, bz, quat[s, 0], quat[s, 1], quat[s, 2], quat[s, 3])
    )
    return px, py, pz


def _free_setup(groups, fr):
    """Free-cell kernel, before the parallel loop: the groups' coefficients and each cell's body stream."""
    D_brown, bstart = groups.D_brown, fr.bstart
    return D_brown, bstart


def _free_block(b0, b1, nb, dt, group, D_brown, bstart):
    """Free-cell kernel, each block: its cells' streams and kick sizes."""
    bst = bstart[b0:b1].copy()
    kick = np.empty(nb)  # Brownian step s.d. sqrt(2 D dt), um
    for q in range(nb):
        kick[q] = math.sqrt(2.0 * D_brown[group[b0 + q]] * dt)
    return bst, kick


def _free_move(nb, c, tr, tf, ph, PH_POS, bst, kick):
    """Free-cell kernel, each step after the swimming move: the kicks (vectorised), held cells stay,
    stuck ones slide."""
    for q in range(nb):
        sq = bst[q]
        rad = math.sqrt(-2.0 * vlog(uniform(sq, c)))
        sn, cs = sincos_2pi(uniform(sq, c + _U1))
        rad2 = math.sqrt(-2.0 * vlog(uniform(sq, c + _U2)))
        _, cs2 = sincos_2pi(uniform(sq, c + _U3))
        tq = tr[q]
        kq = kick[q] * np.float64(tq != HELD)
        ax = tf[q] // 2
        stuck = tq == STUCK
        ph[PH_POS, q] += kq * rad * cs * np.float64(not (stuck and ax == 0))
        ph[PH_POS + 1, q] += kq * rad * sn * np.float64(not (stuck and ax == 1))
        ph[PH_POS + 2, q] += kq * rad2 * cs2 * np.float64(not (stuck and ax == 2))


OPTION = Option(
    name="brownian",
    summary="Brownian motion: thermal kicks of beads (translation and rotation) and free cells (translation)",
    record=BrownianArrays,
    build=build,
    swimmer=KernelCode(
        active=lambda params, rec: bool(rec.diff_t.any() or rec.diff_r.any()),
        places={"setup": _kernel_setup, "kick": _kernel_kick},
    ),
    free=KernelCode(
        active=lambda params, rec: bool((params.groups.D_brown > 0).any()),
        places={"setup": _free_setup, "block": _free_block, "move": _free_move},
    ),
    numpy={"kick": _numpy_kick, "move": _numpy_move},
    prefix="brown",
)
