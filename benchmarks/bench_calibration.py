"""What one calibration simulation of the Figure 3 setup costs: the simulation, its statistics,
and the bootstrap of the targets' uncertainties; the projected wall time of a calibration.

    .venv/bin/python benchmarks/bench_calibration.py [--repeat 5] [--tracks 90]

The Figure 3 setup: beads of 2.2 um with 1-3 bacteria, 15 s at dt 1 ms, 100 frames/s, open fluid;
the statistics of the recovery study (docs/scripts/calibration_recovery.py). One thread per
simulation, as the calibration's workers run them. Prints a table; the CPU's name is in its header.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "docs" / "scripts"))

from calibration_recovery import PRIORS, SETS, STATISTICS, experiment_base  # noqa: E402

from microswim.base.paths import set_path  # noqa: E402
from microswim.calibration.inference import cpu_name  # noqa: E402
from microswim.calibration.model import simulate_positions  # noqa: E402
from microswim.calibration.spec import _bootstrap_sigma  # noqa: E402
from microswim.calibration.statistics import SummaryPlan  # noqa: E402
from microswim.config import scenario_from_dict  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--tracks", type=int, default=90)
    ap.add_argument("--workers", type=int, default=2, help="cores for the projection")
    a = ap.parse_args()
    d = experiment_base(a.tracks)
    for k, v in SETS["A"].items():
        set_path(d, k, v)
    plan = SummaryPlan(tuple(STATISTICS), 750, msd_lags=8, angle_bins=6, dt=0.01)
    sims, stats = [], []
    for r in range(a.repeat + 1):  # the first compiles (or loads the cache)
        d["simulation"]["seed"] = 100 + r
        sc = scenario_from_dict(d)
        t0 = time.perf_counter()
        t, pos = simulate_positions(sc, threads=1)
        t1 = time.perf_counter()
        ts = plan.pieces_from_arrays(t, pos)
        plan.vector(plan.evaluate(ts))
        t2 = time.perf_counter()
        if r:
            sims.append(t1 - t0)
            stats.append(t2 - t1)
    t0 = time.perf_counter()
    _bootstrap_sigma(plan, ts, 200, np.random.default_rng(0))
    boot = time.perf_counter() - t0
    sim, st = float(np.median(sims)), float(np.median(stats))
    per = sim + st
    print(
        f"CPU: {cpu_name()}; {a.tracks} tracks of 15 s at 100 frames/s, {len(PRIORS)} free parameters; "
        f"median of {a.repeat} runs, 1 thread each"
    )
    print(f"{'part':40s} {'s':>9s}")
    print("-" * 50)
    print(f"{'simulation (engine, in memory)':40s} {sim:9.3f}")
    print(f"{'statistics of one simulation':40s} {st:9.3f}")
    print(f"{'  statistics / simulation':40s} {st / sim:9.2f}")
    print(f"{'targets: 200 bootstrap resamples':40s} {boot:9.3f}")
    print(f"{'tracks per second (statistics)':40s} {a.tracks / st:9.0f}")
    n = 2000
    print(
        f"\nprojected: {n} simulations on {a.workers} cores = {n * per / a.workers / 60:.1f} min "
        f"(without pyabc's own overhead and idle workers at the ends of generations)"
    )


if __name__ == "__main__":
    main()
