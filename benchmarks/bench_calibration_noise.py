"""What the noise model costs a calibration (issue 30): one simulation of the observed Figure 3
calibration (examples/calibration/paper_fig3_fig4_observed.toml, seen here with 0.05 um lateral and
0.2 um axial localisation noise), simulated, observed and summarised, without a noise model, with
the noise known (``statistics_options.noise = "observation"``), estimated from each simulation's
tracks (``"estimate"``), and with the noise as two nuisance parameters (drawn per simulation, its
statistics corrected for the drawn noise; the target's MSD fits refitted at it, timed on one
simulation's observed tracks standing for the target, since this file's targets are a table); and,
for reference, the same file seen without noise.

    .venv/bin/python benchmarks/bench_calibration_noise.py [--repeat 5] [--quick]

One thread, as the calibration's workers run; the same seeds in every case. Prints a table (seconds
per simulation, median over the seeds, and the ratio to the case without a noise model) with the
CPU's name.
"""

from __future__ import annotations

import argparse
import time
import tomllib
from pathlib import Path

import numpy as np

from microswim.calibration.inference import cpu_name, simulator_of
from microswim.calibration.spec import calibration_from_dict
from microswim.sweep.spec import read_toml

ROOT = Path(__file__).resolve().parents[1]
FILE = ROOT / "examples/calibration/paper_fig3_fig4_observed.toml"
#: the calibrated preset's propulsion and drag (examples/presets/paper_calibrated.toml)
VALUES = [0.3987, 0.3754, 1.829, 2.492, 2.275, 3.75]
NOISE = {"noise_lateral": 0.05, "noise_axial": 0.2}
#: --quick: simulated s and tracks kept
QUICK = (10.0, 20)


def shortened(d: dict, folder: Path, duration_s: float, tracks: int) -> dict:
    """The calibration dict ``d`` (its base a scenario file relative to ``folder``) with runs of
    ``duration_s`` s, at most ``tracks`` tracks kept (the population sized to them) and the MSD fits'
    longest lag half a run: a quick run's set-up (the plumbing, not the timings)."""
    base = tomllib.loads((folder / d["base"]).read_text())
    base["simulation"]["duration"] = duration_s
    obs = {**d["observation"], "max_tracks": tracks, "max_duration": duration_s}
    opts = {**d.get("statistics_options", {}), "msd_max_lag_s": duration_s / 2}
    return {**d, "base": base, "observation": obs, "statistics_options": opts}


def calibration(noise=None, nuisance=False, seen=NOISE, quick=False):
    d = read_toml(FILE, "calibration")
    if quick:
        d = shortened(d, FILE.parent, *QUICK)
    d["observation"] = {**d["observation"], **seen}
    if noise is not None:
        d["statistics_options"] = {**d.get("statistics_options", {}), "noise": noise}
    if nuisance:
        d["parameters"] = {
            **d["parameters"],
            "observation.noise_lateral": {"prior": "uniform", "low": 0.0, "high": 0.1},
            "observation.noise_axial": {"prior": "uniform", "low": 0.0, "high": 0.5},
        }
    return calibration_from_dict(d, source=str(FILE), folder=FILE.parent)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument(
        "--quick", action="store_true", help=f"runs of {QUICK[0]:g} s, {QUICK[1]} tracks, one seed: the plumbing only"
    )
    a = ap.parse_args()
    if a.quick:
        a.repeat = 1
    q = {"quick": a.quick}
    cases = {
        "noise-free microscope (for reference)": (
            calibration(seen={"noise_lateral": 0.0, "noise_axial": 0.0}, **q),
            VALUES,
        ),
        "no noise model (noise seen, not corrected)": (calibration(**q), VALUES),
        'noise known (noise = "observation")': (calibration("observation", **q), VALUES),
        'noise estimated (noise = "estimate")': (calibration("estimate", **q), VALUES),
        "noise as nuisance (2 more parameters)": (
            calibration("observation", nuisance=True, **q),
            [*VALUES, 0.04, 0.25],
        ),
    }
    sims = {k: simulator_of(c) for k, (c, _) in cases.items()}
    times = {k: [] for k in cases}
    for k, (_, v) in cases.items():
        sims[k].statistics(v, 0)  # compile
    for seed in range(1, a.repeat + 1):
        for k, (_, v) in cases.items():
            t0 = time.perf_counter()
            sims[k].statistics(v, seed)
            times[k].append(time.perf_counter() - t0)
    # the nuisance's refit of a target's MSD fits at the drawn noise (tracks targets only)
    nuis = sims["noise as nuisance (2 more parameters)"]
    target = nuis.pieces([*VALUES, 0.04, 0.25], 99)
    plan = nuis.plan_at([*VALUES, 0.04, 0.25])
    noise = plan.noise_of(None, target.dims)
    refit = []
    for _ in range(max(a.repeat, 5)):
        t0 = time.perf_counter()
        plan.noise_corrected(target, noise)
        refit.append(time.perf_counter() - t0)
    cal = cases["no noise model (noise seen, not corrected)"][0]
    base = float(np.median(times["no noise model (noise seen, not corrected)"]))
    print(f"# noise model cost, {cpu_name()}, one thread, median of {a.repeat} seeds")
    print(
        f"# {cal.base.microswimmers[0].count} beads x {cal.base.simulation.duration:g} s, observed with "
        f"{NOISE['noise_lateral']} um lateral, {NOISE['noise_axial']} um axial noise; "
        f"statistics {list(cal.plan.statistics)}"
    )
    print("| case | per simulation, s | ratio to no noise model |")
    print("|---|---|---|")
    for k in cases:
        m = float(np.median(times[k]))
        print(f"| {k} | {m:.3f} | {m / base:.3f} |")
    r = float(np.median(refit))
    print(
        f"| + the target's MSD fits refitted at the drawn noise ({target.n} tracks) | {r:.4f} | "
        f"{(float(np.median(times['noise as nuisance (2 more parameters)'])) + r) / base:.3f} |"
    )


if __name__ == "__main__":
    main()
