"""Blob grids of the bodies of a swimmer, and the matched parameters that make each body alone exact.

Lengths in um. Three kinds of body, each discretised by blobs (spheres of radius a carrying a force):

- **sphere** (the bead, radius R): rings of equal arc length, ``nr`` (>= 7) rings from pole to pole
  (``nr - 1`` steps of h = pi R / (nr - 1)); ring k at polar angle k pi / (nr - 1) holds
  max(1, round(2 pi sin(theta) / h)) blobs, every other ring turned by half a step. The blobs sit on a
  shell of radius rho R inside the surface, with radius a = q rho R. The two numbers (rho, q) are the
  ones that make the shell alone reproduce both of the sphere's exact drags, 6 pi eta R and
  8 pi eta R^3 ("hydrodynamically matched grids", Broms, Sandberg and Tornberg, J. Comput. Phys. 487,
  112172 (2023); RigidMultiblobsWall fits the shell radius to the translation only, with a = half the
  blob spacing, which leaves 1.6 % on the rotation at 162 blobs). By scaling, the resistances of a shell
  are rho F(q) and rho^3 G(q) with F, G those of the unit shell, so q solves G(q) / F(q)^3 =
  8 pi / (6 pi)^3 (one root, bracketed) and rho = 6 pi / F(q).
- **spheroid** (a cell body, semi-axes A along its axis and B across, A >= B): ``rings`` rings that
  divide the meridian into rings + 1 arcs of equal length, of ``points`` blobs each (turned by half a step
  every other ring), and one blob at each pole, on a spheroid of semi-axes (A_g, B_g), all of radius a. The three
  numbers (A_g, B_g, a) are fitted (least squares in the relative errors) to Perrin's four exact drags
  of the spheroid (:func:`perrin`), so the fit leaves one degree of freedom as a check; the fit's
  largest relative error is returned and must stay within 2 % (``ResolutionError`` otherwise).
- **slender body** (a flagellar bundle of length L and width d): a chain of touching blobs of radius
  d/2 along its axis, from d/2 to L - d/2 (at most d apart), the classical bead model of a rod (Kirkwood
  and Riseman; Garcia de la Torre and Bloomfield). No fit: a helical bundle is not a rigid rod, and
  this is a model of its envelope's drag, not a grid that converges to a shape.

Every grid is built in the body's own frame (axis along x) and scale-free; the matched parameters are
cached per grid (``functools.lru_cache``), so a second body of the same shape costs nothing.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import scipy.linalg as sl
from scipy.optimize import brentq, least_squares
from scipy.spatial.distance import pdist

from .rpy import rpy_matrix

#: stated accuracy of a lone body's drag from its matched grid: sphere (exact by the match; checked
#: at this level) and spheroid (the fit's largest error over Perrin's four drags)
SPHERE_TOLERANCE = 0.01
SPHEROID_TOLERANCE = 0.02


def rigid_matrix(x: np.ndarray) -> np.ndarray:
    """K (3n, 6): blob velocities u_i = U + Omega x x_i of a rigid motion (U, Omega) about the origin."""
    n = len(x)
    K = np.zeros((n, 3, 6))
    K[:, [0, 1, 2], [0, 1, 2]] = 1.0
    # Omega x x = -[x]x Omega
    K[:, 0, 4], K[:, 0, 5] = x[:, 2], -x[:, 1]
    K[:, 1, 3], K[:, 1, 5] = -x[:, 2], x[:, 0]
    K[:, 2, 3], K[:, 2, 4] = x[:, 1], -x[:, 0]
    return K.reshape(3 * n, 6)


def resistance(x: np.ndarray, a: np.ndarray, eta: float = 1.0) -> np.ndarray:
    """The 6x6 resistance K^T M^-1 K (about the origin; (F, T) from (U, Omega)) of a rigid set of blobs.

    x (n, 3) um, a (n,) um, eta pN s/um^2; M the RPY blob mobility (:mod:`.rpy`). Dense Cholesky."""
    M = rpy_matrix(x, a, eta)
    K = rigid_matrix(x)
    c = sl.cho_factor(M, lower=True, overwrite_a=True, check_finite=False)
    Y = sl.cho_solve(c, K, check_finite=False)
    Res = K.T @ Y
    return 0.5 * (Res + Res.T)


def sphere_points(nr: int) -> np.ndarray:
    """Unit-sphere ring grid with nr rings from pole to pole (nr >= 3): (n, 3), see the module docs."""
    h = math.pi / (nr - 1)
    pts = []
    for k in range(nr):
        th = k * h
        m = max(1, round(2 * math.pi * math.sin(th) / h))
        if m == 1:
            pts.append((0.0, 0.0, math.cos(th)))
            continue
        ph = 2 * math.pi * (np.arange(m) + 0.5 * (k % 2)) / m
        s = math.sin(th)
        pts += [(s * math.cos(p), s * math.sin(p), math.cos(th)) for p in ph]
    return np.array(pts)


@functools.lru_cache(maxsize=None)
def sphere_match(nr: int) -> tuple[float, float]:
    """(rho, q) of the unit sphere's ring grid with nr >= 5 rings: shell radius and blob radius / shell
    radius that give exactly 6 pi eta and 8 pi eta (R = 1, drags averaged over the three axes); see the
    module docs. The grid is not quite isotropic: the drag about its polar axis differs from the others by
    0.8 % at 6 rings, 0.35 % at 7 (the bead's minimum), 0.1 % at 13."""
    if nr < 5:
        raise ValueError(f"nr = {nr}: a sphere's ring grid needs at least 5 rings")
    u = sphere_points(nr)

    def drags(q):
        Res = resistance(u, np.full(len(u), q), 1.0)
        return np.trace(Res[:3, :3]) / 3, np.trace(Res[3:, 3:]) / 3

    def f(q):
        t, r = drags(q)
        return math.log(r / t**3) - math.log(8 * math.pi / (6 * math.pi) ** 3)

    dmin = float(pdist(u).min()) if len(u) > 1 else 1.0
    q = brentq(f, 0.05 * dmin, 0.9 * dmin, xtol=1e-13)
    return 6 * math.pi / drags(q)[0], q


def sphere_grid(R: float, nr: int) -> tuple[np.ndarray, float]:
    """Blob centres (n, 3) um and blob radius (um) of a sphere of radius R with nr rings (matched)."""
    rho, q = sphere_match(nr)
    return sphere_points(nr) * (rho * R), q * rho * R


def sphere_rings(R: float, spacing: float, minimum: int = 7) -> int:
    """Ring count of a sphere of radius R (um) for a blob spacing of about ``spacing`` um (at least ``minimum``)."""
    return max(minimum, int(round(math.pi * R / spacing)) + 1)


def perrin(A: float, B: float, eta: float = 1.0) -> np.ndarray:
    """Perrin's exact drags of a prolate spheroid, semi-axes A >= B (um), viscosity eta (pN s/um^2).

    Returns (F_par, F_perp, T_axial, T_perp): translation along and across the axis (pN s/um) and
    rotation about and across the axis (pN um s). With e = sqrt(1 - B^2/A^2), L = ln((1 + e)/(1 - e))
    (Perrin 1934; Kim and Karrila, Microhydrodynamics, 1991):

        F_par = 16 pi eta A e^3 / ((1 + e^2) L - 2 e)        F_perp = 32 pi eta A e^3 / (2 e + (3 e^2 - 1) L)
        T_axial = (32/3) pi eta A B^2 e^3 / (2 e - (1 - e^2) L)
        T_perp = (32/3) pi eta A^3 e^3 (2 - e^2) / ((1 + e^2) L - 2 e)

    Below e = 1e-3 (A/B < 1 + 5e-7) the sphere's 6 pi eta A, 8 pi eta A^3 (the formulas' limit,
    which they reach only through cancellation) are returned.
    """
    e = math.sqrt(max(0.0, 1.0 - (B / A) ** 2))
    if e < 1e-3:
        return np.array([6 * math.pi * eta * A] * 2 + [8 * math.pi * eta * A**3] * 2)
    L = math.log((1 + e) / (1 - e))
    return np.array(
        [
            16 * math.pi * eta * A * e**3 / ((1 + e**2) * L - 2 * e),
            32 * math.pi * eta * A * e**3 / (2 * e + (3 * e**2 - 1) * L),
            32 / 3 * math.pi * eta * A * B**2 * e**3 / (2 * e - (1 - e**2) * L),
            32 / 3 * math.pi * eta * A**3 * e**3 * (2 - e**2) / ((1 + e**2) * L - 2 * e),
        ]
    )


def spheroid_points(Ag: float, Bg: float, rings: int, points: int) -> np.ndarray:
    """Spheroid ring grid (axis x), semi-axes (Ag, Bg): rings x points blobs and the two poles, (n, 3).

    The rings divide the meridian (x, rho) = (Ag cos t, Bg sin t) into rings + 1 arcs of equal length
    (equal steps in t would crowd them at the poles of an elongated body)."""
    t = np.linspace(0.0, math.pi, 2001)
    ds = np.hypot(Ag * np.sin(t), Bg * np.cos(t))
    s = np.concatenate([[0.0], np.cumsum(0.5 * (ds[1:] + ds[:-1]) * np.diff(t))])
    th = np.interp(np.arange(1, rings + 1) / (rings + 1) * s[-1], s, t)
    pts = [(Ag, 0.0, 0.0), (-Ag, 0.0, 0.0)]
    for k, tk in enumerate(th, 1):
        ph = 2 * math.pi * (np.arange(points) + 0.5 * (k % 2)) / points
        pts += [(Ag * math.cos(tk), Bg * math.sin(tk) * math.cos(p), Bg * math.sin(tk) * math.sin(p)) for p in ph]
    return np.array(pts)


def _drags4(x: np.ndarray, a: float) -> np.ndarray:
    Res = resistance(x, np.full(len(x), a), 1.0)
    return np.array([Res[0, 0], 0.5 * (Res[1, 1] + Res[2, 2]), Res[3, 3], 0.5 * (Res[4, 4] + Res[5, 5])])


@functools.lru_cache(maxsize=None)
def spheroid_match(aspect: float, rings: int, points: int) -> tuple[float, float, float, float]:
    """Matched (A_g, B_g, a, error) of a spheroid with semi-axes (aspect, 1), aspect = A/B >= 1.

    Least squares in the relative errors against :func:`perrin`; ``error`` is the largest relative
    error left over the four drags."""
    target = perrin(aspect, 1.0)

    def resid(p):
        return _drags4(spheroid_points(p[0], p[1], rings, points), p[2]) / target - 1.0

    guess = [aspect - 0.35, 0.85, 1.8 / max(rings, points)]
    lo = [0.3 * aspect, 0.2, 0.02]
    hi = [1.2 * aspect, 1.2, 2.0]
    sol = least_squares(resid, np.clip(guess, lo, hi), bounds=(lo, hi), xtol=1e-12, ftol=1e-12, gtol=1e-12)
    Ag, Bg, a = (float(v) for v in sol.x)
    return Ag, Bg, a, float(np.abs(resid(sol.x)).max())


def spheroid_grid(A: float, B: float, rings: int, points: int) -> tuple[np.ndarray, float, float]:
    """Blob centres (n, 3) um (axis x, centre at the origin), blob radius (um) and the fit's largest
    relative error of a spheroid with semi-axes A >= B (um); see the module docs."""
    Ag, Bg, a, err = spheroid_match(round(A / B, 9), rings, points)
    return spheroid_points(Ag * B, Bg * B, rings, points), a * B, err


def line_grid(length: float, width: float) -> tuple[np.ndarray, float]:
    """Distances (n,) um along the axis from the body's start of the blobs of a slender body of the given
    length and width, and their radius (um): blobs of radius width/2 from width/2 to length - width/2,
    at most width apart (touching or just overlapping)."""
    a = 0.5 * width
    span = max(length - width, 0.0)
    n = max(2, math.ceil(span / width - 1e-9) + 1) if span > 0 else 1
    return a + np.linspace(0.0, span, n), a
