"""Soft flagella (extension, docs/extensions.md; paper, Discussion): the bundle follows its local flow.

Stiff (the paper's model, the default): bacterium i pushes, and its motor's reaction torque
acts, along a fixed body-frame axis e_i.

Soft: e_i becomes the bundle's direction b_i (body frame, unit; stored in place of e_i), a
freely hinged rod that trails in the flow past its attachment point r_i. That flow is the
velocity of the point through the fluid (body-frame components, um/s):

    g_i = v + omega x r_i,          then   g_i <- g_i - min(g_i . r_hat_i, 0) r_hat_i

(v, omega the bead's velocities of the step in the body frame; the inward radial part is
dropped, a bundle cannot point into the bead). The bundle trails behind its moving cell, so it
pushes along g_i. A slender rod of length L dragged at one end with speed |g| at the angle theta
to its axis turns by resistive-force theory (perpendicular drag only) as

    d theta / dt = -(3 |g| / (2 L)) sin(theta),   so   tan(theta / 2) decays as exp(-3 |g| t / (2 L))

and each step applies that solution for the step's g, exactly: b_i turns about b_i x g_i from
theta to 2 atan(tan(theta / 2) exp(-c |g|)), c = 3 dt / (2 L). L is ``bundle_length``; L -> 0
is the paper's "purely soft" bundle, aligned with its local flow. The oscillation basis
(u_i, w_i) turns with b_i. Where g_i = 0 (a bead at rest, or held by a wall) or g_i is along
+-b_i, the bundle keeps its direction.

Two consequences, derived in docs/extensions.md and tested (tests/test_ext_flagella.py), for
one cell at r = R r_hat with force f along b and motor torque tau along b (Stokes mobilities
mu_t, mu_r):

* g = mu_t f b + mu_r R^2 f b_tan + mu_r tau R (b x r_hat): a bundle tilted out of the tangent
  plane by phi sees the flow tilted by psi, tan psi = mu_t tan(phi) / (mu_t + mu_r R^2), so
  soft bundles lie down flat on the bead;
* a flat bundle sees the flow turned within the tangent plane by the fixed angle delta,
  |g| sin(delta) = mu_r tau R: it precesses about -r_hat at the rate 3 mu_r tau R / (2 L)
  (per step exactly delta - 2 atan(tan(delta / 2) exp(-c |g|))): the motor torque sweeps its
  own bundle round.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba.extending import register_jitable

from .option import KernelCode, Option, var
from .propulsion import cross
from .rotations import quat_rotate


def drag_rate(dt: float, bundle_length: float | None) -> float:
    """c = 3 dt / (2 L), s/um: a bundle's tan(theta / 2) shrinks by exp(-c |g|) per step in a flow of speed |g| "
    "(0: stiff)."""
    return 0.0 if bundle_length is None else 1.5 * dt / bundle_length


@register_jitable
def attachment_flow(vx, vy, vz, ox, oy, oz, rx, ry, rz):
    """g = v + omega x r with its inward radial part removed (um/s): the flow a bundle at r trails in.

    Works on scalars (kernels) and on arrays of any one shape (reference)."""
    cx, cy, cz = cross(ox, oy, oz, rx, ry, rz)
    gx, gy, gz = vx + cx, vy + cy, vz + cz
    inv = 1.0 / np.sqrt(rx * rx + ry * ry + rz * rz)
    nx, ny, nz = rx * inv, ry * inv, rz * inv
    gr = gx * nx + gy * ny + gz * nz
    inward = 0.5 * (gr - np.abs(gr))  # min(g . r_hat, 0) without a branch
    return gx - inward * nx, gy - inward * ny, gz - inward * nz


@register_jitable
def _turn_about(nx, ny, nz, c, s, vx, vy, vz):
    """Rodrigues: v turned by the angle with cosine c and sine s about the unit axis n (n = 0: v c)."""
    kx, ky, kz = cross(nx, ny, nz, vx, vy, vz)
    d = (nx * vx + ny * vy + nz * vz) * (1.0 - c)
    return vx * c + kx * s + nx * d, vy * c + ky * s + ny * d, vz * c + kz * s + nz * d


@register_jitable
def relax_bundle(ex, ey, ez, ux, uy, uz, gx, gy, gz, c):
    """Turn the bundle frame (e, u, w = e x u) toward the flow g over one step (c = 3 dt / (2 L), s/um).

    The angle theta between e and g becomes 2 atan(tan(theta/2) exp(-c |g|)) (the trailing rod, exact
    for the step's g); u turns with e. Returns the nine components of the new (e, u, w),
    re-orthonormalised. Scalars or arrays of one shape; c = 0 (stiff), g = 0 or g along +-e leave
    the frame as it is."""
    cx, cy, cz = cross(ex, ey, ez, gx, gy, gz)
    s = np.sqrt(cx * cx + cy * cy + cz * cz)  # |g| sin(theta)
    cg = ex * gx + ey * gy + ez * gz  # |g| cos(theta)
    gn = np.sqrt(gx * gx + gy * gy + gz * gz)
    turning = s > 1e-12 * gn  # a defined axis: not g = 0, not g along -e or +e
    # tan(theta/2) = s / (|g| + cg); the new half angle has tan(theta/2) exp(-c |g|)
    phi = (np.arctan2(s, cg) - 2.0 * np.arctan2(s * np.exp(-c * gn), gn + cg)) * turning
    inv = turning / (s + (1.0 - turning))  # 1/s where turning, else 0 (axis 0 and phi 0: no turn)
    nx, ny, nz = cx * inv, cy * inv, cz * inv
    co, sn = np.cos(phi), np.sin(phi)
    ex, ey, ez = _turn_about(nx, ny, nz, co, sn, ex, ey, ez)
    ux, uy, uz = _turn_about(nx, ny, nz, co, sn, ux, uy, uz)
    inv = 1.0 / np.sqrt(ex * ex + ey * ey + ez * ez)
    ex, ey, ez = ex * inv, ey * inv, ez * inv
    d = ux * ex + uy * ey + uz * ez
    ux, uy, uz = ux - d * ex, uy - d * ey, uz - d * ez
    inv = 1.0 / np.sqrt(ux * ux + uy * uy + uz * uz)
    ux, uy, uz = ux * inv, uy * inv, uz * inv
    wx, wy, wz = cross(ex, ey, ez, ux, uy, uz)
    return ex, ey, ez, ux, uy, uz, wx, wy, wz


class SoftFlagella(NamedTuple):
    """The soft-flagella option's record."""

    soft: var(
        "(B,)",
        "s/um",
        "c = 3 dt / (2 L): a bundle's tan(half angle to the flow) shrinks by exp(-c |g|) per step (0: stiff)",
    )


def build(scenario, params, sw, layout) -> SoftFlagella:
    dt = scenario.simulation.dt
    return SoftFlagella(
        soft=layout.per_cell([drag_rate(dt, g.propulsion.bundle_length) for g in layout.swimmer_groups])
    )


def _numpy_velocity(step, rec):
    """Reference: each soft bundle's frame turned toward the flow at its attachment point (mobile beads)."""
    sw, Q, v, om = step.sw, step.Q, step.v, step.om
    owner = sw.owner
    vb = quat_rotate(Q[:, 0], -Q[:, 1], -Q[:, 2], -Q[:, 3], v[:, 0], v[:, 1], v[:, 2])
    ob = quat_rotate(Q[:, 0], -Q[:, 1], -Q[:, 2], -Q[:, 3], om[:, 0], om[:, 1], om[:, 2])
    g = attachment_flow(*(c[owner] for c in vb), *(c[owner] for c in ob), sw.r[:, 0], sw.r[:, 1], sw.r[:, 2])
    frame = np.stack(relax_bundle(*sw.e.T, *sw.u.T, *g, rec.soft), 1)
    upd = (rec.soft > 0) & step.mobile[owner]
    sw.e[upd], sw.u[upd], sw.w[upd] = frame[upd, 0:3], frame[upd, 3:6], frame[upd, 6:9]
    return step


def _kernel_block(b0, b1, soft):
    """Kernel, each block: a private copy of its cells' drag rates."""
    sk = soft[b0:b1].copy()
    return sk


def _kernel_velocity(s, b0, offsets, qw, qx, qy, qz, vx, vy, vz, ox, oy, oz, geo, GEO_E, GEO_U, GEO_W, GEO_R, sk):
    """Kernel, each mobile bead: its soft bundles turned toward the flow at their attachment points
    (the frames' rows of geo)."""
    bvx, bvy, bvz = quat_rotate(qw, -qx, -qy, -qz, vx, vy, vz)
    bwx, bwy, bwz = quat_rotate(qw, -qx, -qy, -qz, ox, oy, oz)
    for q in range(offsets[s] - b0, offsets[s + 1] - b0):
        if sk[q] > 0.0:
            gx, gy, gz = attachment_flow(
                bvx, bvy, bvz, bwx, bwy, bwz, geo[GEO_R, q], geo[GEO_R + 1, q], geo[GEO_R + 2, q]
            )
            (
                geo[GEO_E, q], geo[GEO_E + 1, q], geo[GEO_E + 2, q],
                geo[GEO_U, q], geo[GEO_U + 1, q], geo[GEO_U + 2, q],
                geo[GEO_W, q], geo[GEO_W + 1, q], geo[GEO_W + 2, q],
            ) = relax_bundle(
                geo[GEO_E, q], geo[GEO_E + 1, q], geo[GEO_E + 2, q],
                geo[GEO_U, q], geo[GEO_U + 1, q], geo[GEO_U + 2, q],
                gx, gy, gz, sk[q],
            )  # fmt: skip


OPTION = Option(
    name="soft_flagella",
    summary="soft flagella: each bundle's direction turns toward the flow past its attachment point",
    record=SoftFlagella,
    build=build,
    swimmer=KernelCode(
        active=lambda params, rec: bool(rec.soft.any()),
        places={"block": _kernel_block, "velocity": _kernel_velocity},
    ),
    numpy={"velocity": _numpy_velocity},
    moves_frames=True,
    prefix="soft",
)
