"""Set-up cost of the cluster mobility (issue 24, item 4): Figure 7b's largest case by default.

200 beads of 11 um diameter (R = 5.5 um), each with 54 cells at its own random attachment
(``model.bodies.random_attachment``: 200 distinct geometries, 200 solves), at the default resolution;
the time of ``cluster_mobilities`` over all of them (its checks, the blob grids, the RPY matrices, the
Cholesky factors; beads in parallel on the CPUs this process may use, one BLAS thread each), and the
split of one bead's solve into its steps. Random attachment at Figure 7b's
density (1 cell per 7 um^2) makes overlapping cells on every bead, so the default run allows them
(``--placement random``, overlap="allow": the cost is the same); ``--placement separate`` draws
non-overlapping cells instead (``geometry.attachment_without_overlap``).

    python benchmarks/bench_cluster_setup.py                    # 200 x 54, R = 5.5 um
    python benchmarks/bench_cluster_setup.py --bundle 7.3       # with 7.3 um flagellar bundles
    python benchmarks/bench_cluster_setup.py --beads 90 --cells 3 --radius 1.1   # Figure 3's beads

Prints one table (markdown) and the CPU (``lscpu``'s model name), its logical CPUs and the load
average; wall time and this process's CPU time (all its threads): the machine's other load is not
controlled, so run it on an idle machine for numbers to quote (``nice`` on a shared one).
"""

from __future__ import annotations

import argparse
import os
import platform
import subprocess
import time

import numpy as np

from microswim.model.bodies import random_attachment
from microswim.model.multiblob import clear_cache, cluster_mobilities, grids, solver
from microswim.model.multiblob.geometry import attachment_without_overlap
from microswim.model.multiblob.rpy import rpy_matrix


def cpu_name() -> str:
    """The CPU's model name from lscpu (else /proc/cpuinfo, else platform)."""
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True, timeout=10).stdout
        for line in out.splitlines():
            if line.lower().startswith("model name"):
                return line.split(":", 1)[1].strip()
    except (OSError, subprocess.SubprocessError):
        pass
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def geometries(rng, beads, cells, R, placement, sizes):
    rs, es = [], []
    for _ in range(beads):
        if placement == "random":
            r, e = random_attachment(rng, cells, R)
        else:
            r, e = attachment_without_overlap(rng, cells, R, *sizes)
        rs.append(r)
        es.append(e)
    offsets = np.concatenate([[0], np.cumsum([len(r) for r in rs])])
    return offsets, np.concatenate(rs), np.concatenate(es)


def split(R, r, e, res, sizes, eta):
    """Seconds of each step of one bead's solve: blob grids, RPY matrices (float64 and float32), the
    float32 Cholesky with its float64 refinement (solver._solve_blobs), the 6x6 from the solution."""
    kw = dict(cell_length=sizes[0], cell_width=sizes[1], bundle_length=sizes[2], bundle_width=sizes[3])
    t0 = time.perf_counter()
    x, a = solver.blob_model(R, r, e, resolution=res, **kw)
    t1 = time.perf_counter()
    M, M32 = rpy_matrix(x, a, eta, single=True)
    K = grids.rigid_matrix(x)
    t2 = time.perf_counter()
    Y = solver._solve_blobs(M, M32, K)
    t3 = time.perf_counter()
    np.linalg.inv(K.T @ Y)
    t4 = time.perf_counter()
    return len(x), (t1 - t0, t2 - t1, t3 - t2, t4 - t3)


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--beads", type=int, default=200)
    ap.add_argument("--cells", type=int, default=54)
    ap.add_argument("--radius", type=float, default=5.5, help="bead radius, um")
    ap.add_argument("--bundle", type=float, default=0.0, help="bundle length, um (0: none)")
    ap.add_argument("--placement", choices=["random", "separate"], default="random")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args(argv)
    res = solver.DEFAULT_RESOLUTION
    sizes = (solver.CELL_LENGTH, solver.CELL_WIDTH, a.bundle, solver.BUNDLE_WIDTH)
    eta = 1e-3
    rng = np.random.default_rng(a.seed)
    t = time.perf_counter()
    offsets, r, e = geometries(rng, a.beads, a.cells, a.radius, a.placement, sizes)
    t_geom = time.perf_counter() - t
    # the matched grids (cached per shape) and numba's compilation, once, outside the timing
    cluster_mobilities(
        a.radius, offsets[:2], r[: offsets[1]], e[: offsets[1]], eta=eta, bundle_length=a.bundle, overlap="allow"
    )
    clear_cache()
    t, cpu = time.perf_counter(), time.process_time()
    out = cluster_mobilities(a.radius, offsets, r, e, eta=eta, bundle_length=a.bundle, overlap="allow", resolution=res)
    total, cpu = time.perf_counter() - t, time.process_time() - cpu
    with solver.one_blas_thread():
        n, steps = split(a.radius, r[: offsets[1]], e[: offsets[1]], res, sizes, eta)
    row = {
        "beads": a.beads,
        "cells_per_bead": a.cells,
        "radius_um": a.radius,
        "bundle_um": a.bundle,
        "placement": a.placement,
        "blobs_per_bead": int(out.blobs.max()),
        "unknowns": 3 * int(out.blobs.max()),
        "total_s": total,
        "per_bead_s": total / max(a.beads, 1),
        "cpu_s": cpu,
        "geometry_s": t_geom,
        "steps_one_bead_s": steps,
    }
    used = solver.resolve(res, sizes[0], sizes[1])
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"CPU: {cpu_name()}; {os.cpu_count()} logical CPUs; resolution {tuple(used)}; load average {load:.1f}")
    print(
        "| beads | cells/bead | R (um) | bundle (um) | placement | blobs/bead | unknowns | set-up (s) "
        "| per bead (s) | CPU time (s) |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    print(
        f"| {a.beads} | {a.cells} | {a.radius} | {a.bundle} | {a.placement} | {row['blobs_per_bead']} | "
        f"{row['unknowns']} | {total:.1f} | {row['per_bead_s']:.3f} | {cpu:.1f} |"
    )
    g, m, f, s = steps
    print(
        f"one bead's solve ({n} blobs): grids {g:.3f} s, RPY matrices {m:.3f} s, "
        f"Cholesky and refinement {f:.3f} s, 6x6 {s:.4f} s"
    )
    print(f"(drawing the {a.beads} geometries, not counted: {t_geom:.1f} s)")
    return row


if __name__ == "__main__":
    main()
