"""Where the bodies of a swimmer sit (body frame, bead centre at the origin, um), and which of them overlap.

Placement (the documented choice). Bacterium i is attached at r_i (|r_i| = R, :mod:`..bodies`) with
unit axis e_i; its propulsive force pushes along +e_i (MODEL.md s. 1), so the cell swims towards +e_i
and its flagellar bundle trails behind it, along -e_i.

- The **cell body** is a prolate spheroid of length L_c (semi-axis A = L_c/2 along e_i) and width W_c
  (B = W_c/2), lying on the bead on its side: its centre is c_i = r_i + d_i n_i, with n_i the unit
  normal of e_i in the plane of (r_i, e_i) pointing away from the bead, and d_i the smallest lift at
  which the spheroid only touches the sphere. A tangent cell (e_i . r_i = 0, the default attachment)
  has n_i = r_i / R and d_i = B: it touches the bead at r_i with its middle. A cell tilted outward by t
  (e_i . r_i = R sin t) is lifted until it touches; its contact then slides towards its rear.
- The **bundle** (optional, ``bundle_length`` > 0) is a straight slender body of length L_b and width
  W_b on the cell's axis behind it, from the rear pole c_i - A e_i to c_i - (A + L_b) e_i. Behind a
  tangent cell it rises away from the bead; behind a tilted one it can dip into a large bead (the line of
  the axis passes nearest the bead centre at R sin t behind the cell's middle, past its rear pole when
  R sin t > A): an overlap.

Overlaps (checked before any solve, :func:`find_overlaps`): a cell body and another cell body, a
bundle and the bead, a bundle and another cell's body, two bundles. Contact is allowed: a pair counts
when one body reaches into the other deeper than ``CONTACT_TOLERANCE`` of the cell width (sampled
surfaces for spheroids, exact distances between segments for bundles).
"""

from __future__ import annotations

import math

import numpy as np

from ..bodies import random_axes
from ..rotations import perpendicular_basis

#: interpenetration allowed between bodies in contact, as a fraction of the cell width
CONTACT_TOLERANCE = 0.02


def cell_frames(e: np.ndarray) -> np.ndarray:
    """(n, 3, 3) rotations whose columns are (e, u, w): a cell's own frame (axis x along e)."""
    ux, uy, uz, wx, wy, wz = perpendicular_basis(e[:, 0], e[:, 1], e[:, 2])
    return np.stack([e, np.stack([ux, uy, uz], 1), np.stack([wx, wy, wz], 1)], axis=2)


def _ellipse_gap(cx, cy, A, B, R, n=721):
    """Smallest distance from the origin to the ellipse (x - cx)^2/A^2 + (y - cy)^2/B^2 = 1, minus R;
    arrays of centres (cx, cy) (k,), sampled then refined by one Newton-free golden search per centre."""
    t = np.linspace(0, 2 * np.pi, n)
    d = np.hypot(cx[:, None] + A * np.cos(t), cy[:, None] + B * np.sin(t))
    k = d.argmin(1)
    lo, hi = t[k] - 2 * np.pi / (n - 1), t[k] + 2 * np.pi / (n - 1)
    g = (math.sqrt(5) - 1) / 2
    for _ in range(40):
        m1, m2 = hi - g * (hi - lo), lo + g * (hi - lo)
        f1 = np.hypot(cx + A * np.cos(m1), cy + B * np.sin(m1))
        f2 = np.hypot(cx + A * np.cos(m2), cy + B * np.sin(m2))
        lo, hi = np.where(f1 < f2, lo, m1), np.where(f1 < f2, m2, hi)
    tm = 0.5 * (lo + hi)
    return np.hypot(cx + A * np.cos(tm), cy + B * np.sin(tm)) - R


def place_cells(R: float, r: np.ndarray, e: np.ndarray, length: float, width: float) -> np.ndarray:
    """Centres (n, 3) um of the cell bodies (module docs): lifted along n_i until they touch the bead."""
    A, B = 0.5 * length, 0.5 * width
    rhat = r / np.linalg.norm(r, axis=1, keepdims=True)
    s = np.einsum("ij,ij->i", rhat, e)  # sin of the tilt
    nvec = rhat - s[:, None] * e
    nn = np.linalg.norm(nvec, axis=1)
    nvec = nvec / np.where(nn > 0, nn, 1.0)[:, None]
    c2 = np.sqrt(np.maximum(0.0, 1.0 - s * s))
    # in the (e, n) plane the bead centre is at -(R s, R c) from r_i; the ellipse's centre at (0, d)
    d = np.full(len(r), B)  # tangent: exactly B, touching at r_i
    tilted = np.nonzero(np.abs(s) > 1e-12)[0]
    if len(tilted):
        st, ct = s[tilted], c2[tilted]
        lo = np.full(len(tilted), B)
        hi = np.full(len(tilted), B + A + R)
        for _ in range(50):  # bisection on the lift: the gap to the bead grows with it
            mid = 0.5 * (lo + hi)
            gap = _ellipse_gap(R * st, R * ct + mid, A, B, R)
            lo, hi = np.where(gap < 0, mid, lo), np.where(gap < 0, hi, mid)
        d[tilted] = hi
    return r + d[:, None] * nvec


def _segment_distance(p0, p1, q0, q1):
    """Smallest distances (k,) between segments p0-p1 and q0-q1, arrays (k, 3) (Lumelsky's clamping)."""
    d1, d2, r = p1 - p0, q1 - q0, p0 - q0
    a = np.einsum("ij,ij->i", d1, d1)
    e = np.einsum("ij,ij->i", d2, d2)
    f = np.einsum("ij,ij->i", d2, r)
    c = np.einsum("ij,ij->i", d1, r)
    b = np.einsum("ij,ij->i", d1, d2)
    den = a * e - b * b
    s = np.where(den > 1e-12 * a * e, np.clip((b * f - c * e) / np.where(den > 0, den, 1.0), 0, 1), 0.0)
    t = (b * s + f) / e
    s = np.where(t < 0, np.clip(-c / a, 0, 1), np.where(t > 1, np.clip((b - c) / a, 0, 1), s))
    t = np.clip(t, 0, 1)
    return np.linalg.norm(p0 + s[:, None] * d1 - q0 - t[:, None] * d2, axis=1)


def _surface_samples(A, B, n=12):
    th = np.linspace(0, np.pi, n + 1)
    ph = np.linspace(0, 2 * np.pi, 2 * n, endpoint=False)
    T, P = np.meshgrid(th, ph)
    return np.stack([A * np.cos(T), B * np.sin(T) * np.cos(P), B * np.sin(T) * np.sin(P)], -1).reshape(-1, 3)


def find_overlaps(
    R: float,
    r: np.ndarray,
    e: np.ndarray,
    length: float,
    width: float,
    bundle_length: float = 0.0,
    bundle_width: float = 0.0,
    last_only: bool = False,
) -> list[tuple[str, int, int]]:
    """Pairs of bodies that reach into each other beyond contact: (kind, i, j), kind one of
    ``"cell-cell"``, ``"bundle-bead"`` (j = -1), ``"bundle-cell"`` (bundle of i, body of j),
    ``"bundle-bundle"``. Inputs as :func:`place_cells`; sizes in um. ``last_only``: only the pairs
    with the last cell (a new cell against those already placed)."""
    n = len(r)
    if n == 0:
        return []
    A, B = 0.5 * length, 0.5 * width
    tol = CONTACT_TOLERANCE * width
    c = place_cells(R, r, e, length, width)
    Q = cell_frames(e)
    out = []
    # cell-cell: samples of j's surface, pulled in by tol, tested inside i
    shrink = _surface_samples(max(A - tol, 1e-9), max(B - tol, 1e-9))
    if last_only:
        ii, jj = np.arange(n - 1), np.full(n - 1, n - 1)
    else:
        ii, jj = np.triu_indices(n, 1)
    near = np.linalg.norm(c[ii] - c[jj], axis=1) < 2 * A
    for i, j in zip(ii[near], jj[near]):
        for p, q in ((i, j), (j, i)):
            pts = c[q] + shrink @ Q[q].T
            loc = (pts - c[p]) @ Q[p]
            if np.any((loc[:, 0] / A) ** 2 + (loc[:, 1] ** 2 + loc[:, 2] ** 2) / B**2 < 1.0):
                out.append(("cell-cell", int(i), int(j)))
                break
    if bundle_length <= 0:
        return out
    b = 0.5 * bundle_width
    p0 = c - A * e
    p1 = c - (A + bundle_length) * e
    # bundle-bead: distance from the origin to the segment
    t = np.clip(-np.einsum("ij,ij->i", p0, p1 - p0) / np.einsum("ij,ij->i", p1 - p0, p1 - p0), 0, 1)
    dist = np.linalg.norm(p0 + t[:, None] * (p1 - p0), axis=1)
    out += [("bundle-bead", int(i), -1) for i in np.nonzero(dist < R + b - tol)[0] if not last_only or i == n - 1]
    # bundle-bundle: segment distances
    dd = _segment_distance(p0[ii], p1[ii], p0[jj], p1[jj])
    out += [("bundle-bundle", int(i), int(j)) for i, j in zip(ii[dd < 2 * b - tol], jj[dd < 2 * b - tol])]
    # bundle-cell: points on bundle i's axis, inside cell j's spheroid grown by b (an inner bound of the
    # offset surface near the middle, exact at the poles and the equator)
    s = np.linspace(0.0, 1.0, max(2, int(math.ceil(bundle_length / max(b, 1e-3))) + 1))
    for i in range(n):
        axis = p0[i] + s[:, None] * (p1[i] - p0[i])
        for j in np.nonzero(np.linalg.norm(c - 0.5 * (p0[i] + p1[i]), axis=1) < A + b + 0.5 * bundle_length)[0]:
            if j == i or (last_only and n - 1 not in (i, j)):
                continue
            loc = (axis - c[j]) @ Q[j]
            Ai, Bi = A + b - tol, B + b - tol
            if np.any((loc[:, 0] / Ai) ** 2 + (loc[:, 1] ** 2 + loc[:, 2] ** 2) / Bi**2 < 1.0):
                out.append(("bundle-cell", int(i), int(j)))
    return out


def attachment_without_overlap(
    rng: np.random.Generator,
    n: int,
    R: float,
    length: float,
    width: float,
    bundle_length: float = 0.0,
    bundle_width: float = 0.0,
    tilt_max: float = 0.0,
    tries: int = 1000,
) -> tuple[np.ndarray, np.ndarray]:
    """n attachment points and axes (n, 3) as :func:`..bodies.random_attachment` draws them, each cell
    redrawn until it overlaps none placed before it (random sequential addition; the marginal law is
    random_attachment's conditioned on no overlap only for the first cell). ``tries``: draws allowed per
    cell; more raise RuntimeError (the bead is too full for cells of this size)."""
    rs, es = np.zeros((0, 3)), np.zeros((0, 3))
    for k in range(n):
        for _ in range(tries):
            rh = rng.standard_normal((1, 3))
            rh /= np.linalg.norm(rh)
            e1 = random_axes(rng, rh, tilt_max)
            r2, e2 = np.vstack([rs, R * rh]), np.vstack([es, e1])
            if not find_overlaps(R, r2, e2, length, width, bundle_length, bundle_width, last_only=True):
                rs, es = r2, e2
                break
        else:
            raise RuntimeError(
                f"{k} of {n} cells of {length} x {width} um placed on a bead of radius {R} um, then "
                f"{tries} draws of the next one all overlapped: the bead is too full"
            )
    return rs, es
