"""The algebra of a rigid body's 6x6 mobility: the change of reference point, the centre of mobility,
the canonical (symmetric, rounded) form and its Cholesky factor, and the bare sphere's.

Body frame; engine units: force pN, torque pN um, velocity um/s, angular velocity rad/s, lengths um,
eta pN s/um^2. Rows and columns are ordered (v, omega) and (F, T). The centre of mobility is the point
about which the coupling block is symmetric (Brenner 1967; where the Brownian drift of a free body in
unbounded fluid vanishes, Delong, Balboa Usabiaga and Donev, J. Chem. Phys. 143, 144107 (2015)).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..mobility import rotational_mobility, translational_mobility


class ClusterMobility(NamedTuple):
    """The mobility of one swimmer, body frame (units in the module docs).

    M (6, 6): (v, omega) of the bead centre from (F, T about the bead centre); center (3,) um: centre of
    mobility; M_center (6, 6): the mobility about it; sqrt (6, 6): lower Cholesky factor of M
    (M = sqrt sqrt^T); blobs: how many blobs discretised it (0: the exact sphere)."""

    M: np.ndarray
    center: np.ndarray
    M_center: np.ndarray
    sqrt: np.ndarray
    blobs: int


class ClusterMobilities(NamedTuple):
    """:class:`ClusterMobility` of S swimmers stacked: M (S, 6, 6), center (S, 3), M_center (S, 6, 6),
    sqrt (S, 6, 6), blobs (S,)."""

    M: np.ndarray
    center: np.ndarray
    M_center: np.ndarray
    sqrt: np.ndarray
    blobs: np.ndarray


def cross_matrix(p: np.ndarray) -> np.ndarray:
    """[p]x (3, 3): [p]x v = p x v."""
    return np.array([[0.0, -p[2], p[1]], [p[2], 0.0, -p[0]], [-p[1], p[0], 0.0]])


def shift(M: np.ndarray, p: np.ndarray) -> np.ndarray:
    """The mobility about the point p (3,) um of a body whose mobility about the origin is M (6, 6).

    With P = [p]x, the velocity of p is v_p = v + omega x p and the torque about the origin T = T_p + p x F:

        N_tt = M_tt + M_tr P - P M_rt - P M_rr P,   N_tr = M_tr - P M_rr,   N_rt = M_rt + M_rr P,   N_rr = M_rr
    """
    P = cross_matrix(np.asarray(p, float))
    tt, tr, rt, rr = M[:3, :3], M[:3, 3:], M[3:, :3], M[3:, 3:]
    out = np.empty((6, 6))
    out[:3, :3] = tt + tr @ P - P @ rt - P @ rr @ P
    out[:3, 3:] = tr - P @ rr
    out[3:, :3] = rt + rr @ P
    out[3:, 3:] = rr
    return out


def _axial(A: np.ndarray) -> np.ndarray:
    """The axial vector of A's antisymmetric part."""
    return 0.5 * np.array([A[2, 1] - A[1, 2], A[0, 2] - A[2, 0], A[1, 0] - A[0, 1]])


def center_of_mobility(M: np.ndarray) -> np.ndarray:
    """The point (3,) um about which the coupling block N_rt of the mobility M (6, 6) is symmetric.

    N_rt(p) = M_rt + M_rr [p]x is linear in p; its antisymmetric part vanishes where
    (M_rr - tr(M_rr) I) p / 2 = -axial(M_rt), a 3x3 solve (Brenner 1967)."""
    rr = M[3:, 3:]
    L = np.column_stack([_axial(rr @ cross_matrix(np.eye(3)[k])) for k in range(3)])
    return np.linalg.solve(L, -_axial(M[3:, :3]))


def canonical(M: np.ndarray) -> np.ndarray:
    """M symmetrised and rounded to 12 significant digits (relative to sqrt(M_ii M_jj)), so that it does
    not depend on how the BLAS at hand orders its sums (except at a tie)."""
    M = 0.5 * (M + M.T)
    s = np.sqrt(np.outer(np.diag(M), np.diag(M)))
    return np.round(M / s, 12) * s


def finish(M: np.ndarray, blobs: int) -> ClusterMobility:
    """The :class:`ClusterMobility` of a mobility M (6, 6) about the bead centre solved with ``blobs``
    blobs: its canonical form, centre of mobility, the mobility about that centre and its Cholesky factor."""
    M = canonical(M)
    c = center_of_mobility(M) if blobs else np.zeros(3)
    return ClusterMobility(M, c, canonical(shift(M, c)), np.linalg.cholesky(M), blobs)


def sphere_mobility(R: float, eta: float) -> ClusterMobility:
    """The bare sphere's mobility diag(1/(6 pi eta R) I, 1/(8 pi eta R^3) I), exactly as the "sphere"
    path computes it (:mod:`..mobility`): what a bead with no cells gets."""
    mt, mr = translational_mobility(eta, R), rotational_mobility(eta, R)
    M = np.diag([mt, mt, mt, mr, mr, mr])
    return ClusterMobility(M, np.zeros(3), M.copy(), np.diag(np.sqrt(np.diag(M))), 0)
