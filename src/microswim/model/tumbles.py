"""Tumble swivel (extension, docs/extensions.md): an attached cell turns on the bead while it tumbles.

In the paper's model a tumbling cell only reverses its motor torque along a body axis fixed on
the bead. Real tumbles reorient the cell: the bundle comes apart and the cell body turns
(Darnton, Turner, Rojevsky and Berg 2007, J. Bacteriol. 189, 1756); Saragosti, Silberzan and
Buguin 2012 (PLoS One 7, e35412) model a tumble as active rotational diffusion over its duration.
Here, while its motor is in the tumble state, cell i's frame (e, u, w) (body frame of the bead)
turns each step about the outward surface normal n = r_i / |r_i| at its attachment point by

    dphi = sqrt(2 D dt) xi,   xi standard normal (Box-Muller of the draw slots SLOT_SWIVEL, +1)

an in-plane rotational diffusion in the tangent plane: over a tumble of duration tau the
in-plane angle phi has <cos phi> = exp(-D tau), and e . n (the cell's tilt) is kept exactly.
D is ``propulsion.tumble_swivel_diffusion`` (rad^2/s; 0, the default, is the paper's model).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba.extending import register_jitable

from ..numerics.rng import SLOTS, counter, normal_pair, uniform
from .flagella import _turn_about
from .option import KernelCode, Option, var
from .propulsion import TUMBLE

# draw slots of an attached cell's stream in a step (numerics/rng.py: 0 switch, 1-2 force wobble,
# 3-4 torque wobble, 5 the bead's sticky residence): the two uniforms of the swivel's normal
SLOT_SWIVEL = 6
assert SLOT_SWIVEL + 1 < SLOTS


def swivel_step(dt: float, diffusion: float) -> float:
    """sqrt(2 D dt), rad: the s.d. of one step's swivel angle (0: off, the paper's model)."""
    return math.sqrt(2.0 * diffusion * dt)


@register_jitable
def swivel_frame(rx, ry, rz, ex, ey, ez, ux, uy, uz, wx, wy, wz, dphi):
    """The frame (e, u, w) turned by the angle dphi (rad) about n = r / |r| (Rodrigues' formula).

    Returns the nine components of the turned frame; e . n, u . n, w . n are kept (to rounding) and
    the frame stays orthonormal. Scalars (kernels) or arrays of one shape (reference)."""
    inv = 1.0 / np.sqrt(rx * rx + ry * ry + rz * rz)
    nx, ny, nz = rx * inv, ry * inv, rz * inv
    c, s = np.cos(dphi), np.sin(dphi)
    ex, ey, ez = _turn_about(nx, ny, nz, c, s, ex, ey, ez)
    ux, uy, uz = _turn_about(nx, ny, nz, c, s, ux, uy, uz)
    wx, wy, wz = _turn_about(nx, ny, nz, c, s, wx, wy, wz)
    return ex, ey, ez, ux, uy, uz, wx, wy, wz


class Swivel(NamedTuple):
    """The tumble swivel's record."""

    swivel: var("(B,)", "rad", "s.d. sqrt(2 D dt) of a tumbling cell's turn per step about r / |r| (0: off)")


def build(scenario, params, sw, layout) -> Swivel:
    dt = scenario.simulation.dt
    return Swivel(
        swivel=layout.per_cell([swivel_step(dt, g.propulsion.tumble_swivel_diffusion) for g in layout.swimmer_groups])
    )


def _numpy_frames(step, rec):
    """Reference: the frames (e, u, w) of the tumbling cells turned about their surface normals."""
    sw = step.sw
    draw = lambda slot: uniform(sw.start, np.full(1, counter(step.step, slot)))  # noqa: E731
    xi, _ = normal_pair(draw(SLOT_SWIVEL), draw(SLOT_SWIVEL + 1))
    frame = np.stack(swivel_frame(*sw.r.T, *sw.e.T, *sw.u.T, *sw.w.T, rec.swivel * xi), 1)
    upd = (rec.swivel > 0) & (sw.motor == TUMBLE)
    sw.e[upd], sw.u[upd], sw.w[upd] = frame[upd, 0:3], frame[upd, 3:6], frame[upd, 6:9]
    return step


def _kernel_block(b0, b1, swivel):
    """Kernel, each block: a private copy of its cells' swivel sizes."""
    sv = swivel[b0:b1].copy()
    return sv


def _kernel_frames(nb, mo, st, c, geo, GEO_E, GEO_U, GEO_W, GEO_R, sv):
    """Kernel, each step after the cells' forces and torques (for the next step): the tumbling cells'
    frames (the rows of geo) turned about their surface normals."""
    for q in range(nb):
        if mo[q] == TUMBLE and sv[q] > 0.0:
            xi, _ = normal_pair(
                uniform(st[q], c + np.uint64(SLOT_SWIVEL)), uniform(st[q], c + np.uint64(SLOT_SWIVEL + 1))
            )
            (
                geo[GEO_E, q], geo[GEO_E + 1, q], geo[GEO_E + 2, q],
                geo[GEO_U, q], geo[GEO_U + 1, q], geo[GEO_U + 2, q],
                geo[GEO_W, q], geo[GEO_W + 1, q], geo[GEO_W + 2, q],
            ) = swivel_frame(
                geo[GEO_R, q], geo[GEO_R + 1, q], geo[GEO_R + 2, q],
                geo[GEO_E, q], geo[GEO_E + 1, q], geo[GEO_E + 2, q],
                geo[GEO_U, q], geo[GEO_U + 1, q], geo[GEO_U + 2, q],
                geo[GEO_W, q], geo[GEO_W + 1, q], geo[GEO_W + 2, q],
                sv[q] * xi,
            )  # fmt: skip


OPTION = Option(
    name="tumble_swivel",
    summary="tumble swivel: a tumbling cell's frame turns about its surface normal (rotational diffusion D)",
    record=Swivel,
    build=build,
    swimmer=KernelCode(
        active=lambda params, rec: bool(rec.swivel.any()),
        places={"block": _kernel_block, "frames": _kernel_frames},
    ),
    numpy={"frames": _numpy_frames},
    moves_frames=True,
    prefix="swivel",
)
