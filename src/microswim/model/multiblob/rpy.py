"""Rotne-Prager-Yamakawa mobility of spherical blobs of unequal radii, with the overlap correction.

Blob i at x_i (um) with radius a_i (um) in a fluid of viscosity eta (pN s/um^2); the velocity of blob i
is u_i = sum_j M_ij f_j (um/s from pN), M_ij a 3x3 block of the (3n, 3n) matrix. With r = x_i - x_j,
r = |r|, rr = r r^T / r^2 (Rotne and Prager 1969; Yamakawa 1970; the overlapping and the unequal cases
from Wajnryb, Mizerski, Zuk and Szymczak, J. Fluid Mech. 731, R3 (2013), and Zuk, Wajnryb, Mizerski and
Szymczak, J. Fluid Mech. 741, R5 (2014)):

    i = j:                    M_ii = I / (6 pi eta a_i)
    r > a_i + a_j:            M_ij = [(1 + (a_i^2 + a_j^2) / (3 r^2)) I + (1 - (a_i^2 + a_j^2) / r^2) rr] / (8 pi eta r)
    |a_i - a_j| < r <= a_i + a_j:
                              M_ij = [(16 r^3 (a_i + a_j) - ((a_i - a_j)^2 + 3 r^2)^2) I
                                      + 3 ((a_i - a_j)^2 - r^2)^2 rr] / (32 r^3 6 pi eta a_i a_j)
    r <= |a_i - a_j|:         M_ij = I / (6 pi eta max(a_i, a_j))   (one blob inside the other)

The matrix is symmetric and positive definite for every configuration, overlapping or not, which is why
the rigid multiblob method uses it (Balboa Usabiaga et al. 2016). Two implementations of the same formula:
:func:`rpy_matrix_numpy` (the reference, vectorised, for tests and small n) and :func:`rpy_matrix` (numba,
one thread and without the GIL, so that several beads' matrices are built at once in threads; what the
solver uses); ``tests/test_cluster_mobility.py`` holds them equal.
"""

from __future__ import annotations

import numpy as np
from numba import njit


def rpy_matrix_numpy(x: np.ndarray, a: np.ndarray, eta: float) -> np.ndarray:
    """The (3n, 3n) blob mobility of blobs at x (n, 3) um with radii a (n,) um, um/(pN s); NumPy reference."""
    x = np.asarray(x, float)
    n = len(x)
    a = np.broadcast_to(np.asarray(a, float), (n,))
    d = x[:, None, :] - x[None, :, :]
    r = np.sqrt(np.einsum("ijk,ijk->ij", d, d))
    ai, aj = a[:, None], a[None, :]
    rs = np.where(r > 0, r, 1.0)
    s2 = ai**2 + aj**2
    dm = (ai - aj) ** 2
    far_i = (1 + s2 / (3 * rs**2)) / (8 * np.pi * eta * rs)
    far_r = (1 - s2 / rs**2) / (8 * np.pi * eta * rs)
    ov_i = (16 * rs**3 * (ai + aj) - (dm + 3 * rs**2) ** 2) / (32 * rs**3 * 6 * np.pi * eta * ai * aj)
    ov_r = 3 * (dm - rs**2) ** 2 / (32 * rs**3 * 6 * np.pi * eta * ai * aj)
    inside = 1 / (6 * np.pi * eta * np.maximum(ai, aj))
    far = r > ai + aj
    nested = r <= np.abs(ai - aj)
    ci = np.where(far, far_i, np.where(nested, inside, ov_i))
    cr = np.where(far, far_r, np.where(nested, 0.0, ov_r))
    rh = d / rs[..., None]
    blocks = ci[:, :, None, None] * np.eye(3) + cr[:, :, None, None] * rh[:, :, :, None] * rh[:, :, None, :]
    return blocks.transpose(0, 2, 1, 3).reshape(3 * n, 3 * n)


@njit(cache=True, nogil=True)
def _rpy_fill(x, a, eta, out, out32):  # pragma: no cover - compiled; tested against rpy_matrix_numpy
    n = x.shape[0]
    twin = out32.shape[0] > 0
    c6 = 1.0 / (6.0 * np.pi * eta)
    c8 = 1.0 / (8.0 * np.pi * eta)
    for i in range(n):
        ai = a[i]
        for j in range(n):
            aj = a[j]
            dx = x[i, 0] - x[j, 0]
            dy = x[i, 1] - x[j, 1]
            dz = x[i, 2] - x[j, 2]
            r2 = dx * dx + dy * dy + dz * dz
            r = np.sqrt(r2)
            if i == j:
                ci = c6 / ai
                cr = 0.0
            elif r > ai + aj:
                s2 = ai * ai + aj * aj
                ci = c8 / r * (1.0 + s2 / (3.0 * r2))
                cr = c8 / r * (1.0 - s2 / r2)
            elif r <= abs(ai - aj):
                ci = c6 / max(ai, aj)
                cr = 0.0
            else:
                dm = (ai - aj) * (ai - aj)
                q = dm + 3.0 * r2
                den = 32.0 * r2 * r * ai * aj
                ci = c6 * (16.0 * r2 * r * (ai + aj) - q * q) / den
                cr = c6 * 3.0 * (dm - r2) * (dm - r2) / den
            if r > 0.0:
                ux = dx / r
                uy = dy / r
                uz = dz / r
            else:
                ux = 0.0
                uy = 0.0
                uz = 0.0
            u = (ux, uy, uz)
            for p in range(3):
                for q in range(3):
                    v = cr * u[p] * u[q] + (ci if p == q else 0.0)
                    out[3 * i + p, 3 * j + q] = v
                    if twin:
                        out32[3 * i + p, 3 * j + q] = v


def rpy_matrix(x: np.ndarray, a: np.ndarray, eta: float, single: bool = False):
    """The (3n, 3n) blob mobility of blobs at x (n, 3) um with radii a (n,) um, um/(pN s) (numba).

    Fortran order, so that LAPACK factors it in place without a copy. ``single``: also its float32
    copy, written in the same pass: returns (float64 matrix, float32 matrix)."""
    x = np.ascontiguousarray(x, dtype=np.float64)
    a = np.ascontiguousarray(np.broadcast_to(np.asarray(a, np.float64), (len(x),)))
    out = np.empty((3 * len(x), 3 * len(x)), order="F")
    out32 = np.empty((3 * len(x), 3 * len(x)) if single else (0, 0), dtype=np.float32, order="F")
    _rpy_fill(x, a, float(eta), out, out32)
    return (out, out32) if single else out
