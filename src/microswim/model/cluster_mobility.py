"""The cluster mobility as a physical option (issue 24): each bead moves with its own 6x6 mobility.

``microswimmers.mobility = "cluster"``: at set-up, each bead's body-frame mobility M (6, 6) about
its centre is computed from its own geometry (the bead, its cells' bodies and, optionally, their
bundles; :mod:`.multiblob`), and every step its velocities come from the lab-frame loads (F, T) on it:

    (v_b, omega_b) = M (R^T F, R^T T),   v = R v_b,  omega = R omega_b

(R the bead's orientation), the coupling of translation and rotation included, then the exact
screw motion over the step as for a sphere. With Brownian motion the kicks are
sqrt(2 kT dt) R L z (L the lower Cholesky factor of M, z six standard normals from the bead's own
stream), and the position carries the Ito drift of the orientation-dependent lab mobility,

    kT div_theta M_lab = -kT R (epsilon : M_tr),   (epsilon : A)_i = eps_ijk A_jk,

M_tr the block of M giving the bead centre's velocity from a torque: it vanishes about the centre
of mobility, where that block is symmetric, and is constant in the body frame about the bead
centre. The rotational drift vanishes (M_rr is symmetric).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..config import ScenarioError
from .brownian import kick_array, kick_normals, thermal_energy
from .multiblob import ClusterError, Resolution, cluster_mobilities
from .option import KernelCode, Option, var
from .rotations import quat_from_rotvec, quat_mul, quat_normalize, quat_rotate

_EPS = np.zeros((3, 3, 3))
_EPS[0, 1, 2] = _EPS[1, 2, 0] = _EPS[2, 0, 1] = 1.0
_EPS[0, 2, 1] = _EPS[2, 1, 0] = _EPS[1, 0, 2] = -1.0


def thermal_drift(M: np.ndarray, kT: float) -> np.ndarray:
    """(..., 3) body-frame Ito drift velocity -kT eps_ijk M_tr[j, k] of the bead centre, um/s, from
    mobilities M (..., 6, 6) (module docs); 0 about the centre of mobility."""
    return -kT * np.einsum("ijk,...jk->...i", _EPS, M[..., 0:3, 3:6])


class ClusterArrays(NamedTuple):
    """The cluster mobility's record (rows of sphere-mobility beads are zeros)."""

    on: var("(S,)", "1", "1.0 where the bead moves with its cluster mobility, else 0.0 (the sphere's)")
    M: var("(S, 6, 6)", "um/(pN s), 1/(pN s), 1/(pN um s)", "body-frame 6x6 mobility about the bead centre")
    L: var("(S, 6, 6)", "as sqrt(M)", "lower Cholesky factor of M (Brownian kicks)")
    kick: var("(S,)", "sqrt(pN um s)", "sqrt(2 kT dt) where the bead is Brownian, else 0")
    drift: var("(S, 3)", "um/s", "body-frame Ito drift velocity of the bead centre (Brownian beads)")


def _mobilities(scenario, sw, beads, offsets, cells, shape):
    return cluster_mobilities(
        sw.radius[beads],
        offsets,
        sw.r[cells],
        sw.e[cells],
        eta=scenario.fluid.viscosity,
        cell_length=shape.length,
        cell_width=shape.width,
        bundle_length=shape.bundle_length,
        bundle_width=shape.bundle_width,
        resolution=Resolution(),
    )


def build(scenario, params, sw, layout) -> ClusterArrays:
    S = len(sw.radius)
    out = ClusterArrays(np.zeros(S), np.zeros((S, 6, 6)), np.zeros((S, 6, 6)), np.zeros(S), np.zeros((S, 3)))
    kT = thermal_energy(scenario.fluid.temperature)
    for gi, g in enumerate(layout.swimmer_groups):
        if g.mobility != "cluster":
            continue
        beads = np.flatnonzero(layout.bead_group == gi)
        offsets = sw.offsets[beads[0] : beads[-1] + 2] - sw.offsets[beads[0]]
        cells = slice(sw.offsets[beads[0]], sw.offsets[beads[-1] + 1])
        shape = g.cell_shape
        try:
            mob = _mobilities(scenario, sw, beads, offsets, cells, shape)
        except ClusterError as err:
            raise ScenarioError(f"microswimmers[{gi}] (mobility = 'cluster'): {err}") from None
        out.on[beads] = 1.0
        out.M[beads] = mob.M
        out.L[beads] = mob.sqrt
        if g.brownian:
            out.kick[beads] = np.sqrt(2.0 * kT * scenario.simulation.dt)
            out.drift[beads] = thermal_drift(mob.M, kT)
    return out


def _numpy_velocity(step, rec):
    """Reference: the cluster beads' lab velocities from their lab loads through their 6x6 mobility."""
    on = rec.on != 0.0
    if not on.any():
        return step
    Q, force, torque = step.Q, step.force, step.torque
    qi = (Q[:, 0], -Q[:, 1], -Q[:, 2], -Q[:, 3])
    load = np.concatenate([np.stack(quat_rotate(*qi, *force.T), 1), np.stack(quat_rotate(*qi, *torque.T), 1)], axis=1)
    u = np.einsum("sij,sj->si", rec.M, load)
    q = (Q[:, 0], Q[:, 1], Q[:, 2], Q[:, 3])
    vc, oc = np.stack(quat_rotate(*q, *u[:, 0:3].T), 1), np.stack(quat_rotate(*q, *u[:, 3:6].T), 1)
    return step._replace(v=np.where(on[:, None], vc, step.v), om=np.where(on[:, None], oc, step.om))


def _numpy_kick(step, rec):
    """Reference: the cluster beads' Brownian kicks sqrt(2 kT dt) R L z and drift, after the screw motion."""
    on = (rec.on != 0.0) & (rec.kick > 0.0)
    if not on.any():
        return step
    Q = step.Q
    z = kick_array(step.sw.bstart, step.step)
    u = rec.kick[:, None] * np.einsum("sij,sj->si", rec.L, z)
    u[:, 0:3] += rec.drift * step.params.dt
    q = (Q[:, 0], Q[:, 1], Q[:, 2], Q[:, 3])
    dl = np.stack(quat_rotate(*q, *u[:, 0:3].T), 1)
    rl = np.stack(quat_rotate(*q, *u[:, 3:6].T), 1)
    qk = np.stack(quat_normalize(*quat_mul(*quat_from_rotvec(*rl.T), *step.qn.T)), 1)
    return step._replace(d=np.where(on[:, None], step.d + dl, step.d), qn=np.where(on[:, None], qk, step.qn))


def _kernel_setup(sw):
    """Kernel, before the parallel loop: each bead's body stream."""
    bstart = sw.bstart
    return bstart


def _kernel_block():
    """Kernel, each block: a 6-vector of the bead pass."""
    cu6 = np.empty(6)
    return cu6


def _kernel_velocity(s, qw, qx, qy, qz, Flx, Fly, Flz, Tlx, Tly, Tlz, vx, vy, vz, ox, oy, oz, on, M, cu6):
    """Kernel, each mobile bead: its lab velocities from its lab loads through its body-frame 6x6 mobility."""
    if on[s] != 0.0:
        bfx, bfy, bfz = quat_rotate(qw, -qx, -qy, -qz, Flx, Fly, Flz)
        btx, bty, btz = quat_rotate(qw, -qx, -qy, -qz, Tlx, Tly, Tlz)
        for i6 in range(6):
            cu6[i6] = (
                M[s, i6, 0] * bfx + M[s, i6, 1] * bfy + M[s, i6, 2] * bfz
                + M[s, i6, 3] * btx + M[s, i6, 4] * bty + M[s, i6, 5] * btz
            )  # fmt: skip
        vx, vy, vz = quat_rotate(qw, qx, qy, qz, cu6[0], cu6[1], cu6[2])
        ox, oy, oz = quat_rotate(qw, qx, qy, qz, cu6[3], cu6[4], cu6[5])
    return vx, vy, vz, ox, oy, oz


def _kernel_kick(s, c, dt, px, py, pz, qw, qx, qy, qz, quat, on, kick, L, drift, bstart, cu6):
    """Kernel, each mobile bead after its screw motion: the Brownian kicks sqrt(2 kT dt) R L z of its
    cluster mobility, and the Ito drift (body frame, rotated)."""
    if on[s] != 0.0 and kick[s] > 0.0:
        z0, z1, z2, z3, z4, z5 = kick_normals(bstart[s], c)
        for i6 in range(6):
            cu6[i6] = kick[s] * (
                L[s, i6, 0] * z0 + L[s, i6, 1] * z1 + L[s, i6, 2] * z2
                + L[s, i6, 3] * z3 + L[s, i6, 4] * z4 + L[s, i6, 5] * z5
            )  # fmt: skip
        dx_, dy_, dz_ = quat_rotate(
            qw, qx, qy, qz, cu6[0] + drift[s, 0] * dt, cu6[1] + drift[s, 1] * dt, cu6[2] + drift[s, 2] * dt
        )
        px, py, pz = px + dx_, py + dy_, pz + dz_
        rvx, rvy, rvz = quat_rotate(qw, qx, qy, qz, cu6[3], cu6[4], cu6[5])
        bw, bx, by, bz = quat_from_rotvec(rvx, rvy, rvz)
        quat[s, 0], quat[s, 1], quat[s, 2], quat[s, 3] = quat_normalize(
            *quat_mul(bw, bx, by, bz, quat[s, 0], quat[s, 1], quat[s, 2], quat[s, 3])
        )
    return px, py, pz


OPTION = Option(
    name="cluster_mobility",
    summary="the cluster mobility: each bead moves with the 6x6 mobility of its own shape (bead and cells)",
    record=ClusterArrays,
    build=build,
    swimmer=KernelCode(
        active=lambda params, rec: bool(rec.on.any()),
        places={"setup": _kernel_setup, "block": _kernel_block, "velocity": _kernel_velocity, "kick": _kernel_kick},
    ),
    numpy={"velocity": _numpy_velocity, "kick": _numpy_kick},
    prefix="clu",
)
