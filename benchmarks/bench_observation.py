"""What the observation model costs: one simulation of the observed Figure 3 calibration
(examples/calibration/paper_fig3_fig4_observed.toml), its statistics from every bead's complete track
against observing it (view, cut tracks, selection) and the statistics of the observed tracks.

    .venv/bin/python benchmarks/bench_observation.py [--repeat 5] [--quick]

One thread, as the calibration's workers run. Columns: seconds per simulation (median over repeats,
fresh seeds). Ratios to compare: observe / simulate (the observation against the simulation it sees)
and (observe + observed statistics) / (complete statistics) (a calibration with the observation model
against one without, on the same simulations). Prints a table with the CPU's name.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from microswim.calibration.inference import cpu_name, simulator_of
from microswim.calibration.model import simulate_positions
from microswim.calibration.spec import calibration_from_dict, load_calibration
from microswim.calibration.statistics import SummaryPlan
from microswim.observation import observe
from microswim.sweep.spec import read_toml

ROOT = Path(__file__).resolve().parents[1]
FILE = ROOT / "examples/calibration/paper_fig3_fig4_observed.toml"
#: the calibrated preset's propulsion and drag (examples/presets/paper_calibrated.toml)
VALUES = [0.3987, 0.3754, 1.829, 2.492, 2.275, 3.75]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--quick", action="store_true", help="runs of 10 s, 20 tracks, one seed: the plumbing only")
    a = ap.parse_args()
    if a.quick:
        from bench_calibration_noise import QUICK, shortened  # this folder is on the path of a script

        a.repeat = 1
        d = shortened(read_toml(FILE, "calibration"), FILE.parent, *QUICK)
        cal = calibration_from_dict(d, source=str(FILE), folder=FILE.parent)
    else:
        cal = load_calibration(FILE)
    sim = simulator_of(cal)
    obs_plan = cal.plan
    h = cal.base.simulation.record_interval
    complete = SummaryPlan(obs_plan.statistics, int(round(obs_plan.max_lag_frames * obs_plan.dt / h)), dt=h)
    sim.statistics(VALUES, 0)  # compile
    rows = []
    for seed in range(1, a.repeat + 1):
        t0 = time.perf_counter()
        t, pos = simulate_positions(sim.scenario(VALUES, seed))
        t1 = time.perf_counter()
        complete.vector(complete.evaluate(complete.pieces_from_arrays(t, pos)))
        t2 = time.perf_counter()
        seen = observe(t, pos, cal.observation.model_copy(update={"seed": seed}))
        t3 = time.perf_counter()
        tr = seen.tracks
        ts = obs_plan.pieces_from_ragged(*seen.ragged())
        obs_plan.vector(obs_plan.evaluate(ts))
        t4 = time.perf_counter()
        obs_plan.vector(obs_plan.evaluate(obs_plan.pieces(tr[["particle", "t", *cal.observation.dims]])))
        t5 = time.perf_counter()
        rows.append((t1 - t0, t2 - t1, t3 - t2, t4 - t3, seen.counts["kept"], t5 - t4))
    r = np.median(np.array(rows), axis=0)
    B = cal.base.microswimmers[0].count
    print(f"# observation cost, {cpu_name()}, one thread, median of {a.repeat} seeds")
    print(f"# {B} beads x {cal.base.simulation.duration:g} s, observed: {r[4]:.0f} tracks of 4-40 s")
    print(
        "| simulate, s | complete statistics, s | observe, s | observed statistics, s | observe / simulate | "
        "(observe + observed statistics) / complete statistics | per simulation, with / without observation |"
    )
    print("|---|---|---|---|---|---|---|")
    print(
        f"| {r[0]:.3f} | {r[1]:.3f} | {r[2]:.4f} | {r[3]:.3f} | {r[2] / r[0]:.3f} | {(r[2] + r[3]) / r[1]:.2f} | "
        f"{(r[0] + r[2] + r[3]) / (r[0] + r[1]):.2f} |"
    )
    print(f"\nthe observed statistics through a tracks table (SummaryPlan.pieces) instead: {r[5]:.3f} s")


if __name__ == "__main__":
    main()
