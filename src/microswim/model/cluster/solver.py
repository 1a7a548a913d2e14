"""The 6x6 mobility of a whole swimmer (bead, cell bodies, bundles) by the rigid multiblob method.

Body frame, bead centre at the origin; engine units: force pN, torque pN um, velocity um/s, angular
velocity rad/s, lengths um, eta pN s/um^2. The swimmer is one rigid body discretised by n blobs
(:mod:`.grids`, placed by :mod:`.geometry`). With M the (3n, 3n) RPY blob mobility (:mod:`.rpy`) and
K (3n, 6) the rigid-motion matrix (u_i = U + Omega x x_i), the blob forces lambda of a rigid motion
(U, Omega) solve M lambda = K (U, Omega), the force and torque about the origin are K^T lambda, so
(Balboa Usabiaga, Kallemov, Delmotte, Bhalla, Griffith and Donev, Commun. Appl. Math. Comput. Sci. 11,
217 (2016)):

    resistance  Z = K^T M^-1 K   (6x6),      mobility  N = Z^-1,      (v, omega) = N (F, T)

rows and columns ordered (v, omega) and (F, T), v the velocity of the bead centre, T the torque about
it. One dense Cholesky factor of M (3n x 3n), in float32 refined to float64 (:func:`_solve_blobs`),
on one BLAS thread, and a solve with K's six columns; beads are solved in parallel threads
(:func:`cluster_mobilities`). N keeps the translation-rotation coupling N_tr = N_rt^T. The result is
symmetrised and rounded to 12 significant digits (relative to sqrt(N_ii N_jj)), so that it does not
depend on how the BLAS at hand orders its sums (except at a tie). Of N also (:func:`shift`,
:func:`center_of_mobility`): the centre of mobility, the point about which the coupling block is
symmetric (Brenner 1967; where the Brownian drift of a free body in unbounded fluid vanishes, Delong,
Balboa Usabiaga and Donev, J. Chem. Phys. 143, 144107 (2015)), the mobility about it, and the lower
Cholesky factor of N for the Brownian displacements.
"""

from __future__ import annotations

import contextlib
import math
import os
from collections import OrderedDict
from concurrent.futures import ThreadPoolExecutor
from typing import NamedTuple

import numpy as np
import scipy.linalg as sl

from ...config import CellShape
from ...memory import available_memory as process_memory
from ..mobility import rotational_mobility, translational_mobility
from . import geometry, grids
from .errors import CellOverlapError, ClusterGeometryError, ClusterMemoryError, ResolutionError
from .rpy import rpy_matrix

try:  # threadpoolctl comes with scikit-learn (pyabc's); without it BLAS keeps its own thread count
    from threadpoolctl import threadpool_limits
except ImportError:  # pragma: no cover
    threadpool_limits = None

_CELL = CellShape()  # the shape's defaults are declared once, in the config

#: E. coli: cell body about 2-2.5 um long and 0.8-1 um wide (Milo and Phillips, "Cell Biology by the
#: Numbers", 2015: about 2 x 1 um; Darnton, Turner, Rojevsky and Berg, J. Bacteriol. 189, 1756 (2007):
#: 2.5 x 0.88 um for the cells they tracked); the defaults (config.CellShape's) take Darnton et al.'s
CELL_LENGTH = _CELL.length
CELL_WIDTH = _CELL.width
#: flagellar filaments of E. coli are 7.3 +- 2.3 um long (Turner, Ryu and Berg, J. Bacteriol. 182, 2793
#: (2000)); a bundle of them is as long; its width is the normal helix's diameter, 0.4 um (Darnton et al.
#: 2007). The bundle is off by default (bundle_length = 0); ECOLI_BUNDLE_LENGTH is the value to ask for.
ECOLI_BUNDLE_LENGTH = 7.3
BUNDLE_WIDTH = _CELL.bundle_width


class Resolution(NamedTuple):
    """How finely each body is discretised (see :mod:`.grids`).

    bead_spacing: target blob spacing on the bead, in cell widths (the bead gets at least 7 rings,
    46 blobs); cell_rings, cell_points: the cell body's grid (rings x points blobs and the two poles);
    cell_rings None (the default): the fewest rings, from 2, whose matched grid reaches Perrin's four drags
    of the cell's shape within 1 % (2 for E. coli's 2.5 x 0.88 um: 8 blobs; 3 up to an aspect ratio of
    about 5);
    bundle_spacing: largest blob spacing along a bundle, in bundle widths (1: touching blobs)."""

    bead_spacing: float = 3.0
    cell_rings: int | None = None
    cell_points: int = 3


DEFAULT_RESOLUTION = Resolution()
#: a resolution coarser than these is refused (ResolutionError): the convergence table of
#: docs/mobility.md shows the error growing past 1 % beyond them
MAX_BEAD_SPACING = 3.0
MIN_CELL_RINGS = 2
MIN_CELL_POINTS = 3
#: the automatic ring count's target (Perrin's drags) and its search's end
AUTO_CELL_TOLERANCE = 0.01
MAX_AUTO_RINGS = 12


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


def _canonical(M: np.ndarray) -> np.ndarray:
    M = 0.5 * (M + M.T)
    s = np.sqrt(np.outer(np.diag(M), np.diag(M)))
    return np.round(M / s, 12) * s


def _finish(M: np.ndarray, blobs: int) -> ClusterMobility:
    M = _canonical(M)
    c = center_of_mobility(M) if blobs else np.zeros(3)
    return ClusterMobility(M, c, _canonical(shift(M, c)), np.linalg.cholesky(M), blobs)


def sphere_mobility(R: float, eta: float) -> ClusterMobility:
    """The bare sphere's mobility diag(1/(6 pi eta R) I, 1/(8 pi eta R^3) I), exactly as the "sphere"
    path computes it (:mod:`..mobility`): what a bead with no cells gets."""
    mt, mr = translational_mobility(eta, R), rotational_mobility(eta, R)
    M = np.diag([mt, mt, mt, mr, mr, mr])
    return ClusterMobility(M, np.zeros(3), M.copy(), np.diag(np.sqrt(np.diag(M))), 0)


# ---------------------------------------------------------------------------------------------- checks


def _as_cells(r, e, R) -> tuple[np.ndarray, np.ndarray]:
    r = np.asarray(r, float).reshape(-1, 3) if np.size(r) else np.zeros((0, 3))
    e = np.asarray(e, float).reshape(-1, 3) if np.size(e) else np.zeros((0, 3))
    if r.shape != e.shape:
        raise ClusterGeometryError(
            f"r and e: {len(r)} attachment points but {len(e)} axes; allowed: one unit axis (3,) per point (3,)"
        )
    if not (np.all(np.isfinite(r)) and np.all(np.isfinite(e))):
        raise ClusterGeometryError("r, e: not finite; allowed: finite body-frame vectors in um")
    if len(r):
        rn = np.linalg.norm(r, axis=1)
        bad = np.nonzero(np.abs(rn - R) > 1e-6 * R)[0]
        if len(bad):
            raise ClusterGeometryError(
                f"r: attachment points {bad[:5].tolist()} are {rn[bad[:5]].round(6).tolist()} um from the bead "
                f"centre; allowed: on the bead, |r_i| = R = {R} um"
            )
        en = np.linalg.norm(e, axis=1)
        bad = np.nonzero(np.abs(en - 1) > 1e-6)[0]
        if len(bad):
            raise ClusterGeometryError(f"e: axes {bad[:5].tolist()} are not unit vectors; allowed: |e_i| = 1")
        s = np.einsum("ij,ij->i", r / rn[:, None], e)
        bad = np.nonzero(s < -1e-9)[0]
        if len(bad):
            raise ClusterGeometryError(
                f"e: axes {bad[:5].tolist()} point into the bead (e . r < 0); allowed: tangent or tilted outward"
            )
    return r, e


def _check_sizes(R, eta, cell_length, cell_width, bundle_length, bundle_width):
    for name, v, ok, allowed in (
        ("R", R, R > 0, "> 0 um"),
        ("eta", eta, eta > 0, "> 0 pN s/um^2"),
        ("cell_width", cell_width, cell_width > 0, "> 0 um"),
        ("cell_length", cell_length, cell_length >= cell_width, f">= cell_width ({cell_width} um): a prolate body"),
        ("bundle_length", bundle_length, bundle_length >= 0, ">= 0 um (0: no bundle)"),
        ("bundle_width", bundle_width, bundle_width > 0 or bundle_length == 0, "> 0 um"),
    ):
        if not (math.isfinite(v) and ok):
            raise ClusterGeometryError(f"{name} = {v}: allowed {allowed}")
    if bundle_length > 0 and bundle_width > bundle_length:
        raise ClusterGeometryError(
            f"bundle_width = {bundle_width} um is more than bundle_length = {bundle_length} um; "
            "allowed: a slender bundle, width <= length"
        )


def resolve(res: Resolution, cell_length: float, cell_width: float) -> Resolution:
    """The resolution checked, with its automatic ring count (cell_rings None) decided for this cell shape.

    Raises ResolutionError for a field out of range or a cell grid that misses Perrin's drags by more
    than 2 %."""
    if not isinstance(res, Resolution):
        raise ResolutionError(f"resolution: {res!r} is not a Resolution; allowed: Resolution(...)")
    if not (0 < res.bead_spacing <= MAX_BEAD_SPACING):
        raise ResolutionError(
            f"resolution.bead_spacing = {res.bead_spacing} cell widths: too coarse to keep the cluster's "
            f"mobility within 1 % (docs/mobility.md); allowed: 0 < bead_spacing <= {MAX_BEAD_SPACING}"
        )
    aspect = round(cell_length / cell_width, 9)
    if int(res.cell_points) != res.cell_points or res.cell_points < MIN_CELL_POINTS:
        raise ResolutionError(
            f"resolution.cell_points = {res.cell_points}: too coarse for a cell body; allowed: a whole number "
            f">= {MIN_CELL_POINTS}"
        )
    if res.cell_rings is None:
        for rings in range(MIN_CELL_RINGS, MAX_AUTO_RINGS + 1):
            if grids.spheroid_match(aspect, rings, int(res.cell_points))[3] <= AUTO_CELL_TOLERANCE:
                return res._replace(cell_rings=rings, cell_points=int(res.cell_points))
        raise ResolutionError(
            f"resolution.cell_rings = None (automatic): no grid of up to {MAX_AUTO_RINGS} rings of "
            f"{res.cell_points} points reaches Perrin's drags of a {cell_length} x {cell_width} um spheroid "
            f"within {100 * AUTO_CELL_TOLERANCE:.0f} %; allowed: more cell_points, or cell_rings given"
        )
    if int(res.cell_rings) != res.cell_rings or res.cell_rings < MIN_CELL_RINGS:
        raise ResolutionError(
            f"resolution.cell_rings = {res.cell_rings}: too coarse for a cell body; allowed: a whole number "
            f">= {MIN_CELL_RINGS}"
        )
    err = grids.spheroid_match(aspect, int(res.cell_rings), int(res.cell_points))[3]
    if err > grids.SPHEROID_TOLERANCE:
        raise ResolutionError(
            f"resolution.cell_rings = {res.cell_rings}, cell_points = {res.cell_points}: the cell body's grid "
            f"reaches Perrin's drags of a {cell_length} x {cell_width} um spheroid only within {100 * err:.1f} %; "
            f"allowed: a grid within {100 * grids.SPHEROID_TOLERANCE:.0f} % (more rings or points, or "
            "cell_rings = None to choose them)"
        )
    return res._replace(cell_rings=int(res.cell_rings), cell_points=int(res.cell_points))


def _check_overlaps(R, r, e, cell_length, cell_width, bundle_length, bundle_width, bead=None):
    pairs = geometry.find_overlaps(R, r, e, cell_length, cell_width, bundle_length, bundle_width)
    if not pairs:
        return
    where = "" if bead is None else f"bead {bead}: "
    words = {
        "cell-cell": "cell bodies {i} and {j}",
        "bundle-bead": "bundle {i} and the bead",
        "bundle-cell": "bundle {i} and cell body {j}",
        "bundle-bundle": "bundles {i} and {j}",
    }
    shown = ", ".join(words[k].format(i=i, j=j) for k, i, j in pairs[:8])
    more = f" and {len(pairs) - 8} more" if len(pairs) > 8 else ""
    raise CellOverlapError(
        f"{where}r, e: {len(pairs)} pairs of bodies overlap at cell_length = {cell_length} um, cell_width = "
        f"{cell_width} um, bundle_length = {bundle_length} um ({shown}{more}; indices are the bacteria on the "
        "bead); allowed: bodies that at most touch (fewer or smaller cells, other attachment points, or "
        "overlap='allow' to merge them)",
        pairs,
    )


def available_memory() -> float:
    """Bytes this process may still use (:func:`microswim.memory.available_memory`: MemAvailable, or
    less under a cgroup limit); inf if unknown."""
    have = process_memory()
    return math.inf if have is None else have


def matrix_bytes(blobs: int) -> float:
    """Bytes the solve of a swimmer of n blobs holds at once: the dense (3n, 3n) matrix in float64 and
    in float32 (factored in place), and a few (3n, 6) right-hand sides, solutions and residuals."""
    return 12.0 * (3 * blobs) ** 2 + 8.0 * 6 * 6 * 3 * blobs


def _check_memory(blobs: int, memory_bytes: float | None, copies: int = 1) -> None:
    need = copies * matrix_bytes(blobs)
    have = available_memory() if memory_bytes is None else float(memory_bytes)
    if need > have:
        at_once = f" ({copies} solved at once)" if copies > 1 else ""
        raise ClusterMemoryError(
            f"resolution: a swimmer of {blobs} blobs needs a dense {3 * blobs} x {3 * blobs} matrix, "
            f"{need / 2**30:.2f} GiB{at_once}, but {have / 2**30:.2f} GiB of memory is available; allowed: a "
            "coarser resolution (bead_spacing, cell_rings, cell_points), fewer cells or fewer threads"
        )


# ------------------------------------------------------------------------------------------------ blobs


def blob_model(R, r, e, *, cell_length, cell_width, bundle_length, bundle_width, resolution):
    """The swimmer's blobs: centres (n, 3) um and radii (n,) um (bead, then each cell, then each bundle)."""
    res = resolve(resolution, cell_length, cell_width)
    xb, ab = grids.sphere_grid(R, grids.sphere_rings(R, res.bead_spacing * cell_width))
    X, A = [xb], [np.full(len(xb), ab)]
    if len(r):
        c = geometry.place_cells(R, r, e, cell_length, cell_width)
        Q = geometry.cell_frames(e)
        xc, ac, _ = grids.spheroid_grid(0.5 * cell_length, 0.5 * cell_width, int(res.cell_rings), int(res.cell_points))
        X.append((np.einsum("nij,kj->nki", Q, xc) + c[:, None, :]).reshape(-1, 3))
        A.append(np.full(len(r) * len(xc), ac))
        if bundle_length > 0:
            s, af = grids.line_grid(bundle_length, bundle_width)
            start = c - 0.5 * cell_length * e
            X.append((start[:, None, :] - s[None, :, None] * e[:, None, :]).reshape(-1, 3))
            A.append(np.full(len(r) * len(s), af))
    return np.concatenate(X), np.concatenate(A)


def blob_count(R, n_cells, *, cell_length, cell_width, bundle_length, bundle_width, resolution) -> int:
    """How many blobs :func:`blob_model` makes for a bead of radius R with n_cells cells (no build)."""
    res = resolve(resolution, cell_length, cell_width)
    nb = len(grids.sphere_points(grids.sphere_rings(R, res.bead_spacing * cell_width)))
    nc = int(res.cell_rings) * int(res.cell_points) + 2
    nf = len(grids.line_grid(bundle_length, bundle_width)[0]) if bundle_length > 0 else 0
    return nb + n_cells * (nc + nf)


def _solve_blobs(M: np.ndarray, M32: np.ndarray, K: np.ndarray) -> np.ndarray:
    """Y = M^-1 K (3n, 6): Cholesky in float32, refined in float64 to float64's accuracy.

    Mixed-precision iterative refinement (Wilkinson; Moler 1967): Y <- Y + C32^-1 (K - M Y) converges
    while cond(M) eps_32 << 1; the blob matrices of these swimmers have cond(M) ~ 1e3, so each step
    gains about four digits; the loop stops after the step whose correction was below 1e-9 of Y,
    which leaves ~1e-9 cond(M) eps_32 ~ 1e-13: the float64 solution (tested).
    The float32 factor takes half the time and memory of a float64 one. A matrix on which it does not
    converge in 10 steps is factored in float64 instead."""
    c32, info = sl.lapack.spotrf(M32, lower=1, overwrite_a=1, clean=0)
    if info == 0:
        Y = sl.lapack.spotrs(c32, K.astype(np.float32), lower=1)[0].astype(np.float64)
        for _ in range(10):
            d = sl.lapack.spotrs(c32, (K - M @ Y).astype(np.float32), lower=1)[0]
            Y += d
            if np.abs(d).max() <= 1e-9 * np.abs(Y).max():  # the error left after this step: ~1e-9 cond eps_32
                return Y
    c, info = sl.lapack.dpotrf(M, lower=1, overwrite_a=0, clean=0)
    if info != 0:  # pragma: no cover - RPY is positive definite
        raise np.linalg.LinAlgError(f"blob mobility not positive definite (dpotrf info {info})")
    return sl.lapack.dpotrs(c, K, lower=1)[0]


def _multiblob(x: np.ndarray, a: np.ndarray, eta: float) -> np.ndarray:
    """Mobility N (6, 6) about the origin of the rigid set of blobs (module docs)."""
    M, M32 = rpy_matrix(x, a, eta, single=True)
    K = grids.rigid_matrix(x)
    Z = K.T @ _solve_blobs(M, M32, K)
    return np.linalg.inv(0.5 * (Z + Z.T))


def one_blas_thread():
    """A context in which BLAS/LAPACK run on one thread (threadpoolctl; a no-op without it).

    Every solve runs in it: a multithreaded factor of these small matrices gains little, and on a
    machine whose cores are busy with other work its threads wait on each other (measured: ten times
    slower at a load of 5 on 2 cores); beads are solved in parallel instead (:func:`cluster_mobilities`),
    and a single-threaded factor gives the same bits on any machine load and thread count."""
    if threadpool_limits is None:  # pragma: no cover
        return contextlib.nullcontext()
    return threadpool_limits(1, user_api="blas")


def _solve(R, r, e, eta, sizes, resolution) -> ClusterMobility:
    kw = dict(cell_length=sizes[0], cell_width=sizes[1], bundle_length=sizes[2], bundle_width=sizes[3])
    x, a = blob_model(R, r, e, resolution=resolution, **kw)
    return _finish(_multiblob(x, a, eta), len(x))


# ------------------------------------------------------------------------------------------------ cache

_CACHE: OrderedDict = OrderedDict()
CACHE_SIZE = 100_000
_STATS = {"hits": 0, "misses": 0}


def cache_info() -> dict:
    """{"hits", "misses", "size"} of the mobility cache."""
    return {**_STATS, "size": len(_CACHE)}


def clear_cache() -> None:
    """Empty the mobility cache (and its counts)."""
    _CACHE.clear()
    _STATS.update(hits=0, misses=0)


def _key(R, r, e, eta, sizes, res) -> tuple:
    # rounded (1e-9 um, 1e-12 in the axes) and -0.0 folded into 0.0 by the + 0.0
    return (
        round(float(R), 12),
        round(float(eta), 15),
        tuple(round(float(v), 12) for v in sizes),
        tuple(res),
        (np.round(r, 9) + 0.0).tobytes(),
        (np.round(e, 12) + 0.0).tobytes(),
    )


# -------------------------------------------------------------------------------------------------- API


def cluster_mobility(
    R: float,
    r,
    e,
    *,
    eta: float,
    cell_length: float = CELL_LENGTH,
    cell_width: float = CELL_WIDTH,
    bundle_length: float = 0.0,
    bundle_width: float = BUNDLE_WIDTH,
    resolution: Resolution = DEFAULT_RESOLUTION,
    overlap: str = "error",
    memory_bytes: float | None = None,
) -> ClusterMobility:
    """The 6x6 mobility of a bead of radius R (um) with cells attached at r (B, 3) um along axes e (B, 3).

    Body frame, about the bead centre, engine units (module docs); eta in pN s/um^2. Cell bodies are
    prolate spheroids of cell_length x cell_width (um) lying on the bead, bundles (bundle_length > 0)
    slender bodies of bundle_length x bundle_width behind them (:mod:`.geometry`). B = 0 gives the
    sphere's formula exactly (:func:`sphere_mobility`). ``overlap``: "error" (CellOverlapError if bodies
    reach into each other) or "allow" (their blobs simply overlap: the RPY matrix stays positive definite).
    ``memory_bytes``: memory to plan with (default: what is available now). Cached: the same geometry,
    sizes, resolution and eta are solved once. Raises ClusterGeometryError, ResolutionError,
    CellOverlapError, ClusterMemoryError before building anything.
    """
    R, eta = float(R), float(eta)
    sizes = (float(cell_length), float(cell_width), float(bundle_length), float(bundle_width))
    _check_sizes(R, eta, *sizes)
    r, e = _as_cells(r, e, R)
    if len(r) == 0:
        return sphere_mobility(R, eta)
    resolution = resolve(resolution, sizes[0], sizes[1])
    if overlap not in ("error", "allow"):
        raise ClusterGeometryError(f"overlap = {overlap!r}: allowed 'error' or 'allow'")
    if overlap == "error":
        _check_overlaps(R, r, e, *sizes)
    key = _key(R, r, e, eta, sizes, resolution)
    hit = _CACHE.get(key)
    if hit is not None:
        _STATS["hits"] += 1
        _CACHE.move_to_end(key)
        return hit
    kw = dict(cell_length=sizes[0], cell_width=sizes[1], bundle_length=sizes[2], bundle_width=sizes[3])
    _check_memory(blob_count(R, len(r), resolution=resolution, **kw), memory_bytes)
    with one_blas_thread():
        out = _solve(R, r, e, eta, sizes, resolution)
    _store(key, out)
    return out


def _store(key, out: ClusterMobility) -> None:
    _STATS["misses"] += 1
    _CACHE[key] = out
    if len(_CACHE) > CACHE_SIZE:
        _CACHE.popitem(last=False)


def cluster_mobilities(
    R,
    offsets,
    r,
    e,
    *,
    eta: float,
    cell_length: float = CELL_LENGTH,
    cell_width: float = CELL_WIDTH,
    bundle_length: float = 0.0,
    bundle_width: float = BUNDLE_WIDTH,
    resolution: Resolution = DEFAULT_RESOLUTION,
    overlap: str = "error",
    memory_bytes: float | None = None,
    threads: int | None = None,
) -> ClusterMobilities:
    """:func:`cluster_mobility` of S beads at once, the cells in CSR layout as ``engine.state.Swimmers``.

    R: (S,) or a scalar, um; offsets (S + 1,) int: bead s owns cells offsets[s]:offsets[s + 1] of r, e
    (B, 3). Every bead's input is checked (sizes, overlaps, resolution, memory) before the first solve;
    a CellOverlapError names the bead. The distinct geometries not in the cache are solved in parallel,
    ``threads`` at a time (default: the CPUs this process may use), each on one BLAS thread; the results
    do not depend on the thread count. Memory: ``threads`` solves at once. Returns
    :class:`ClusterMobilities` (stacked arrays).
    """
    offsets = np.asarray(offsets, dtype=np.int64)
    S = len(offsets) - 1
    if S < 0 or offsets[0] != 0 or np.any(np.diff(offsets) < 0):
        raise ClusterGeometryError("offsets: allowed (S + 1,) non-decreasing integers from 0")
    Rs = np.broadcast_to(np.asarray(R, float), (S,))
    r = np.asarray(r, float).reshape(-1, 3)
    e = np.asarray(e, float).reshape(-1, 3)
    if offsets[-1] != len(r) or len(r) != len(e):
        raise ClusterGeometryError(f"offsets: the last is {offsets[-1]}, but r has {len(r)} and e {len(e)} rows")
    sizes = (float(cell_length), float(cell_width), float(bundle_length), float(bundle_width))
    kw = dict(cell_length=sizes[0], cell_width=sizes[1], bundle_length=sizes[2], bundle_width=sizes[3])
    if S and offsets[-1] > 0:
        resolution = resolve(resolution, sizes[0], sizes[1])
    most = 0
    for s in range(S):
        _check_sizes(float(Rs[s]), float(eta), *sizes)
        rs, es = _as_cells(r[offsets[s] : offsets[s + 1]], e[offsets[s] : offsets[s + 1]], float(Rs[s]))
        if len(rs):
            if overlap == "error":
                _check_overlaps(float(Rs[s]), rs, es, *sizes, bead=s)
            most = max(most, blob_count(float(Rs[s]), len(rs), resolution=resolution, **kw))
    keys, todo, got = [], {}, {}
    for s in range(S):
        rs, es = r[offsets[s] : offsets[s + 1]], e[offsets[s] : offsets[s + 1]]
        key = _key(float(Rs[s]), rs, es, float(eta), sizes, resolution) if len(rs) else None
        keys.append(key)
        if key is None:
            got[s] = sphere_mobility(float(Rs[s]), float(eta))
        elif key in _CACHE or key in todo:
            _STATS["hits"] += 1
            got[key] = _CACHE.get(key)
        else:
            todo[key] = (float(Rs[s]), rs, es)
    if threads is None:
        threads = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    workers = max(1, min(int(threads), len(todo)))
    if todo:
        _check_memory(most, memory_bytes, copies=workers)
        with one_blas_thread(), ThreadPoolExecutor(workers) as pool:
            solved = pool.map(lambda job: _solve(*job, float(eta), sizes, resolution), todo.values())
            for key, out in zip(todo, solved):
                _store(key, out)
                got[key] = out
    outs = [got[s] if k is None else got[k] for s, k in enumerate(keys)]
    return ClusterMobilities(
        np.array([o.M for o in outs]).reshape(S, 6, 6),
        np.array([o.center for o in outs]).reshape(S, 3),
        np.array([o.M_center for o in outs]).reshape(S, 6, 6),
        np.array([o.sqrt for o in outs]).reshape(S, 6, 6),
        np.array([o.blobs for o in outs], dtype=np.int64),
    )
