"""Ornstein-Uhlenbeck wobbles (extension, docs/extensions.md): correlated force and torque directions.

In the paper's model the wobble normals (z1, z2) of an attached cell's force and torque directions
(propulsion.wobble) are drawn afresh every step: white noise. With a correlation time tau_c
(``propulsion.oscillation_correlation_time``, s) each of the four normals is an Ornstein-Uhlenbeck
process sampled exactly at the steps,

    z <- rho z + sqrt(1 - rho^2) xi,    rho = exp(-dt / tau_c),  xi the step's fresh normal,

started in its stationary law (standard normals drawn from each cell's stream at reserved draw
indices), so that every step's z is still standard normal and <z(t) z(0)> = exp(-t / tau_c).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ..numerics import libm
from ..numerics.rng import uniform
from .option import KernelCode, Option, var

# draw indices of the set-up draws of the OU oscillation: far beyond any step's (step * SLOTS + slot)
_OSC_INIT_COUNTER = np.uint64(0xFFFF_FFFF_FFFF_FF00)


class Oscillation(NamedTuple):
    """The OU wobble option's record."""

    rho: var("(B,)", "1", "exp(-dt / tau_c) per step (0: white noise, the paper's)")
    sig: var("(B,)", "1", "sqrt(1 - rho^2) (1: white noise)")
    osc: var("(B, 4)", "1", "the wobble normals of the last step: force z1, z2, torque z1, z2", dynamic=True)


def initial_oscillation(start: np.ndarray, rho: np.ndarray) -> np.ndarray:
    """(B, 4) start of the Ornstein-Uhlenbeck wobble components: standard normals, the process's
    stationary law, from each bacterium's own stream at reserved draw indices; zeros for the
    white-noise cells (rho = 0), whose state is never read."""
    z = np.zeros((len(start), 4))
    on = rho > 0
    if on.any():
        u = [uniform(start[on], np.full(1, _OSC_INIT_COUNTER + np.uint64(k))) for k in range(4)]
        z[on, 0], z[on, 1] = libm.normal_pairs(u[0], u[1])
        z[on, 2], z[on, 3] = libm.normal_pairs(u[2], u[3])
    return z


def build(scenario, params, sw, layout) -> Oscillation:
    dt = scenario.simulation.dt
    taus = [g.propulsion.oscillation_correlation_time for g in layout.swimmer_groups]
    rho = layout.per_cell([0.0 if tau is None else math.exp(-dt / tau) for tau in taus])
    return Oscillation(rho=rho, sig=np.sqrt(1.0 - rho * rho), osc=initial_oscillation(sw.start, rho))


def _numpy_wobble(step, rec):
    """Reference: the wobble normals of column ``step.slot`` (0 force, 2 torque) made OU, and kept."""
    k = step.slot
    z1 = rec.rho * rec.osc[:, k] + rec.sig * step.z1
    z2 = rec.rho * rec.osc[:, k + 1] + rec.sig * step.z2
    rec.osc[:, k], rec.osc[:, k + 1] = z1, z2
    return step._replace(z1=z1, z2=z2)


def _kernel_block(b0, b1, osc, rho, sig):
    """Kernel, each block: private copies of its cells' last normals and constants."""
    osz, rho_b, sig_b = osc[b0:b1].copy(), rho[b0:b1].copy(), sig[b0:b1].copy()
    return osz, rho_b, sig_b


def _kernel_wobble(nb, zz, zo, ZZ_ROWS, osz, rho_b, sig_b):
    """Kernel, each step: z = rho z_last + sqrt(1 - rho^2) xi (the record's four columns are zz's four
    rows, in the same order)."""
    for q in range(nb):
        rq, sq_ = rho_b[q], sig_b[q]
        for c4 in range(ZZ_ROWS):
            zq = rq * osz[q, c4] + sq_ * zz[c4, zo + q]
            zz[c4, zo + q] = zq
            osz[q, c4] = zq


def _kernel_writeback(b0, b1, osc, osz):
    """Kernel, each block after its steps: the last normals back to the record."""
    osc[b0:b1] = osz


OPTION = Option(
    name="oscillation",
    summary="Ornstein-Uhlenbeck wobbles: force and torque directions correlated over tau_c",
    record=Oscillation,
    build=build,
    swimmer=KernelCode(
        active=lambda params, rec: bool(rec.rho.any()),
        places={"block": _kernel_block, "wobble": _kernel_wobble, "writeback": _kernel_writeback},
    ),
    numpy={"wobble": _numpy_wobble},
    prefix="osc",
)
