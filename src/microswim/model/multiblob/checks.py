"""The checks of a swimmer's input before anything is built: each raises a named error (:mod:`.errors`)
whose message names the field, what is wrong with it and what is allowed."""

from __future__ import annotations

import math

import numpy as np

from ...memory import available_memory as process_memory
from . import geometry
from .errors import CellOverlapError, ClusterGeometryError, ClusterMemoryError


def as_cells(r, e, R) -> tuple[np.ndarray, np.ndarray]:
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


def check_sizes(R, eta, cell_length, cell_width, bundle_length, bundle_width):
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


def check_overlaps(R, r, e, cell_length, cell_width, bundle_length, bundle_width, bead=None):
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


def check_memory(blobs: int, memory_bytes: float | None, copies: int = 1) -> None:
    need = copies * matrix_bytes(blobs)
    have = available_memory() if memory_bytes is None else float(memory_bytes)
    if need > have:
        at_once = f" ({copies} solved at once)" if copies > 1 else ""
        raise ClusterMemoryError(
            f"resolution: a swimmer of {blobs} blobs needs a dense {3 * blobs} x {3 * blobs} matrix, "
            f"{need / 2**30:.2f} GiB{at_once}, but {have / 2**30:.2f} GiB of memory is available; allowed: a "
            "coarser resolution (bead_spacing, cell_rings, cell_points), fewer cells or fewer threads"
        )
