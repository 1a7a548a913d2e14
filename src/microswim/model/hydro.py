"""Hydrodynamic wall corrections for a bead near the plane walls of the box (extension).

Leading-order mobility reductions of a sphere of radius R whose centre is at distance h from a
plane wall, xi = R / h (method of reflections; Happel and Brenner, *Low Reynolds number
hydrodynamics*, 1965, ch. 7; Goldman, Cox and Brenner 1967, *Chem. Eng. Sci.* 22, 637):

    translation parallel to the wall   f_par(xi)  = 1 - 9/16 xi + 1/8 xi^3 - 45/256 xi^4 - 1/16 xi^5  (Faxen)
    translation normal to the wall     f_perp(xi) = 1 - 9/8 xi + 1/2 xi^3        (Lorentz, Brenner)
    rotation about an axis parallel    g_par(xi)  = 1 - 5/16 xi^3
    rotation about the normal          g_perp(xi) = 1 - 1/8 xi^3

The six faces of the box are combined by multiplying their factors per lab axis (every normal is
a lab axis, so each wall's correction is diagonal in the lab frame): the mobility of the bead is
mu_t diag(F_x, F_y, F_z) and mu_r diag(G_x, G_y, G_z), with, e.g., F_z = f_perp(z_low) f_perp(z_high)
f_par(x faces) f_par(y faces). Translation-rotation coupling (order xi^4) and wall-wall
interference are left out: this is the far-field, one-wall-at-a-time approximation, exact as
R / h -> 0 and approximate at contact (f_perp(1) = 0.375, where the exact value is 0).

With Brownian motion the mobility depends on position, so the Ito step carries the drift
kT div(M) = kT mu_t (dF_x/dx, dF_y/dy, dF_z/dz), which keeps the equilibrium distribution
uniform. Functions use ufunc arithmetic only: arrays (NumPy reference) or scalars (kernels).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba.extending import register_jitable

from .option import KernelCode, Option, var


@register_jitable
def f_par(xi):
    return 1.0 - 0.5625 * xi + 0.125 * xi**3 - 0.17578125 * xi**4 - 0.0625 * xi**5


@register_jitable
def f_perp(xi):
    return 1.0 - 1.125 * xi + 0.5 * xi**3


@register_jitable
def f_perp_slope(xi):
    """d f_perp / d xi."""
    return -1.125 + 1.5 * xi * xi


@register_jitable
def g_par(xi):
    return 1.0 - 0.3125 * xi**3


@register_jitable
def g_perp(xi):
    return 1.0 - 0.125 * xi**3


@register_jitable
def axis_terms(x, lo, hi, R):
    """The two faces normal to one lab axis, bead centre at coordinate x: (P, dP/dx, Q, GP, GQ) =
    (normal translation factor, its derivative along the axis (1/um), parallel translation factor,
    rotation factor about this axis, rotation factor about the other axes)."""
    x1 = np.minimum(R / np.maximum(x - lo, R), 1.0)  # xi of the low face (centre at least R from it)
    x2 = np.minimum(R / np.maximum(hi - x, R), 1.0)
    p1, p2 = f_perp(x1), f_perp(x2)
    # d xi1/dx = -xi1^2 / R, d xi2/dx = +xi2^2 / R
    dP = (-f_perp_slope(x1) * x1 * x1 * p2 + p1 * f_perp_slope(x2) * x2 * x2) / R
    return p1 * p2, dP, f_par(x1) * f_par(x2), g_perp(x1) * g_perp(x2), g_par(x1) * g_par(x2)


@register_jitable
def wall_factors(px, py, pz, R, low, high):
    """Mobility factors of a bead at (px, py, pz) in the box [low, high]: (F_x, F_y, F_z, dF_x/dx,
    dF_y/dy, dF_z/dz, G_x, G_y, G_z); see the module docs."""
    Px, dPx, Qx, GPx, GQx = axis_terms(px, low[0], high[0], R)
    Py, dPy, Qy, GPy, GQy = axis_terms(py, low[1], high[1], R)
    Pz, dPz, Qz, GPz, GQz = axis_terms(pz, low[2], high[2], R)
    return (
        Px * Qy * Qz,
        Qx * Py * Qz,
        Qx * Qy * Pz,
        dPx * Qy * Qz,
        Qx * dPy * Qz,
        Qx * Qy * dPz,
        GPx * GQy * GQz,
        GQx * GPy * GQz,
        GQx * GQy * GPz,
    )


class WallHydro(NamedTuple):
    """The wall-hydrodynamics option's record."""

    whyd: var("(S,)", "1", "1.0 where the bead feels the walls' hydrodynamics, else 0.0")


def build(scenario, params, sw, layout) -> WallHydro:
    return WallHydro(whyd=layout.per_bead([float(g.wall_hydrodynamics) for g in layout.swimmer_groups]))


_NO_WALL = np.array([1.0, 1, 1, 0, 0, 0, 1, 1, 1])  # wall_factors far from every wall


def _numpy_mobility(step, rec):
    """Reference: the (S, 9) factors of wall_factors at the start of the step (no correction where
    whyd is 0)."""
    sw, params = step.sw, step.params
    fac = np.stack(wall_factors(sw.pos[:, 0], sw.pos[:, 1], sw.pos[:, 2], sw.radius, params.low, params.high), 1)
    return step._replace(fac=np.where(rec.whyd[:, None] != 0, fac, _NO_WALL))


def _kernel_mobility(s, pos, radius, low, high, whyd, wfx, wfy, wfz, dfx, dfy, dfz, gfx, gfy, gfz):
    """Kernel, each mobile bead: its mobility factors near the walls."""
    if whyd[s] != 0.0:
        wfx, wfy, wfz, dfx, dfy, dfz, gfx, gfy, gfz = wall_factors(
            pos[s, 0], pos[s, 1], pos[s, 2], radius[s], low, high
        )
    return wfx, wfy, wfz, dfx, dfy, dfz, gfx, gfy, gfz


OPTION = Option(
    name="wall_hydrodynamics",
    summary="hydrodynamic wall corrections: diagonal mobility factors of a bead near the box's faces",
    record=WallHydro,
    build=build,
    swimmer=KernelCode(
        active=lambda params, rec: bool(params.has_box and rec.whyd.any()),
        places={"mobility": _kernel_mobility},
    ),
    numpy={"mobility": _numpy_mobility},
    prefix="whyd",
)
