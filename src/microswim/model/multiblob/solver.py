"""The 6x6 mobility of a whole swimmer (bead, cell bodies, bundles) by the rigid multiblob method: the API.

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
symmetrised and rounded to 12 significant digits, its centre of mobility and the mobility about it
and its Cholesky factor computed (:mod:`.algebra`). Every input is checked first (:mod:`.checks`,
:mod:`.resolution`: named errors before anything is built); each geometry is solved once
(:mod:`.cache`).
"""

from __future__ import annotations

import contextlib
import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import scipy.linalg as sl

from ...config import CellShape
from . import cache, geometry, grids
from .algebra import ClusterMobilities, ClusterMobility, finish, sphere_mobility
from .checks import as_cells, check_memory, check_overlaps, check_sizes
from .errors import ClusterGeometryError
from .resolution import DEFAULT_RESOLUTION, Resolution, resolve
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
    return finish(_multiblob(x, a, eta), len(x))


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
    check_sizes(R, eta, *sizes)
    r, e = as_cells(r, e, R)
    if len(r) == 0:
        return sphere_mobility(R, eta)
    resolution = resolve(resolution, sizes[0], sizes[1])
    if overlap not in ("error", "allow"):
        raise ClusterGeometryError(f"overlap = {overlap!r}: allowed 'error' or 'allow'")
    if overlap == "error":
        check_overlaps(R, r, e, *sizes)
    key = cache.key(R, r, e, eta, sizes, resolution)
    hit = cache.lookup(key)
    if hit is not None:
        return hit
    kw = dict(cell_length=sizes[0], cell_width=sizes[1], bundle_length=sizes[2], bundle_width=sizes[3])
    check_memory(blob_count(R, len(r), resolution=resolution, **kw), memory_bytes)
    with one_blas_thread():
        out = _solve(R, r, e, eta, sizes, resolution)
    cache.store(key, out)
    return out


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
        check_sizes(float(Rs[s]), float(eta), *sizes)
        rs, es = as_cells(r[offsets[s] : offsets[s + 1]], e[offsets[s] : offsets[s + 1]], float(Rs[s]))
        if len(rs):
            if overlap == "error":
                check_overlaps(float(Rs[s]), rs, es, *sizes, bead=s)
            most = max(most, blob_count(float(Rs[s]), len(rs), resolution=resolution, **kw))
    keys, todo, got = [], {}, {}
    for s in range(S):
        rs, es = r[offsets[s] : offsets[s + 1]], e[offsets[s] : offsets[s + 1]]
        key = cache.key(float(Rs[s]), rs, es, float(eta), sizes, resolution) if len(rs) else None
        keys.append(key)
        if key is None:
            got[s] = sphere_mobility(float(Rs[s]), float(eta))
        elif key in todo:  # met before in this call: solved once, below
            cache.count_hit()
        elif (hit := cache.lookup(key, recent=False)) is not None:
            got[key] = hit
        else:
            todo[key] = (float(Rs[s]), rs, es)
    if threads is None:
        threads = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    workers = max(1, min(int(threads), len(todo)))
    if todo:
        check_memory(most, memory_bytes, copies=workers)
        with one_blas_thread(), ThreadPoolExecutor(workers) as pool:
            solved = pool.map(lambda job: _solve(*job, float(eta), sizes, resolution), todo.values())
            for key, out in zip(todo, solved):
                cache.store(key, out)
                got[key] = out
    outs = [got[s] if k is None else got[k] for s, k in enumerate(keys)]
    return ClusterMobilities(
        np.array([o.M for o in outs]).reshape(S, 6, 6),
        np.array([o.center for o in outs]).reshape(S, 3),
        np.array([o.M_center for o in outs]).reshape(S, 6, 6),
        np.array([o.sqrt for o in outs]).reshape(S, 6, 6),
        np.array([o.blobs for o in outs], dtype=np.int64),
    )
