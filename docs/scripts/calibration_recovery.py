"""Parameter recovery of `microswim calibrate` on Figure 3-like synthetic experiments.

For each of three true parameter sets (run force, run torque, tumble torque, force oscillation)
and each number of tracks (30 and 90 by default), microswim makes a synthetic experiment (beads
of 2.2 um with 1-3 bacteria, 15 s at 100 frames/s, open fluid; its own seed), writes its tracks
as a CSV table, and calibrates the four parameters against them with ABC-SMC from uniform
priors. Printed: the true value, posterior median and 90%
interval of every parameter, whether the truth is inside, the interval's width relative to the
prior's, and the posterior correlations (a ridge: |r| > 0.7); written to
OUT/recovery_<sets>_<budget>.md and .json. Figures OUT/<case>/fit/*.png (the true values marked).
The calibrations are resumable: the same command with a larger --budget (and --generations)
continues each case from its database.

    python docs/scripts/calibration_recovery.py [-o OUT] [--tracks 30,90] [--sets A,B,C]
        [--budget 1500] [--population 100] [--generations 8] [--workers 2] [--quick]

About 7 minutes per 30-track case and 9 per 90-track case on 2 cores (this project's 2-core
Intel Xeon VM, shared with other work), 50 minutes for the default six cases.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
import pandas as pd

from microswim.base.paths import set_path
from microswim.calibration import calibration_from_dict, run_calibration
from microswim.calibration.inference import abc_posterior, cpu_name
from microswim.calibration.model import simulate_positions
from microswim.calibration.plots import plot_marginals, plot_pairs
from microswim.config import load_scenario, scenario_from_dict

ROOT = Path(__file__).resolve().parents[2]
P = "microswimmers.0.propulsion."
PRIORS = {
    P + "run_force": (0.1, 0.8),
    P + "run_torque": (0.2, 1.5),
    P + "tumble_torque": (0.05, 1.0),
    P + "force_oscillation": (0.0, 0.4),
}
SETS = {
    "A": {P + "run_force": 0.3, P + "run_torque": 0.7, P + "tumble_torque": 0.4, P + "force_oscillation": 0.1},
    "B": {P + "run_force": 0.5, P + "run_torque": 1.0, P + "tumble_torque": 0.2, P + "force_oscillation": 0.2},
    "C": {P + "run_force": 0.2, P + "run_torque": 0.4, P + "tumble_torque": 0.7, P + "force_oscillation": 0.05},
}
STATISTICS = [
    "speed_mean_um_s",
    "tau_R_s",
    "helix_radius_um",
    "helix_pitch_um",
    "helix_frequency_hz",
    "angle_mean_deg",
    "reorientation_rate_hz",
    "msd",
    "angle_histogram",
]


def experiment_base(n_tracks: int) -> dict:
    d = load_scenario(ROOT / "examples" / "motion_study_fig3.toml").to_dict()
    d["microswimmers"][0]["count"] = n_tracks
    d["simulation"]["record"] = ["position"]
    return d


def synthetic_experiment(truth: dict, n_tracks: int, seed: int, path: Path) -> None:
    d = experiment_base(n_tracks)
    for k, v in truth.items():
        set_path(d, k, v)
    d["simulation"]["seed"] = seed
    t, pos = simulate_positions(scenario_from_dict(d))
    T, B, _ = pos.shape
    pd.DataFrame(
        {
            "particle": np.repeat(np.arange(B), T),
            "t": np.tile(t, B),
            **{c: pos[:, :, i].T.ravel() for i, c in enumerate("xyz")},
        }
    ).to_csv(path, index=False)


def correlations(post: pd.DataFrame, names) -> np.ndarray:
    w = post["weight"].to_numpy()
    X = post[names].to_numpy()
    m = w @ X
    C = ((X - m) * w[:, None]).T @ (X - m)
    s = np.sqrt(np.diag(C))
    return C / np.outer(s, s)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-o", "--out", type=Path, default=Path("recovery"))
    ap.add_argument("--tracks", default="30,90")
    ap.add_argument("--sets", default="A,B,C")
    ap.add_argument("--budget", type=int, default=1500)
    ap.add_argument("--population", type=int, default=100)
    ap.add_argument("--generations", type=int, default=8)
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument("--quick", action="store_true", help="10 tracks, budget 200, population 40 (a smoke run)")
    a = ap.parse_args()
    if a.quick:
        a.tracks, a.budget, a.population, a.generations = "10", 200, 40, 3
    rows, cases = [], []
    for si, name in enumerate(a.sets.split(",")):
        truth = SETS[name]
        for n in (int(x) for x in a.tracks.split(",")):
            case = a.out / f"set{name}_{n}tracks"
            case.mkdir(parents=True, exist_ok=True)
            synthetic_experiment(truth, n, seed=1000 + 10 * si + n, path=case / "tracks.csv")
            cal = calibration_from_dict(
                {
                    "name": f"recovery_{name}_{n}",
                    "base": experiment_base(n),
                    "statistics": STATISTICS,
                    "statistics_options": {"msd_lags": 8, "angle_bins": 6},
                    "parameters": {p: {"prior": "uniform", "low": lo, "high": hi} for p, (lo, hi) in PRIORS.items()},
                    "targets": {"tracks": {"file": "tracks.csv", "bootstrap": 200}},
                    "inference": {
                        "population_size": a.population,
                        "generations": a.generations,
                        "budget": a.budget,
                        "seed": si,
                        "predictive": 8,
                        "best_replicates": 4,
                    },
                },
                source=f"recovery {name}/{n}",
                folder=case,
            )
            t0 = time.perf_counter()
            res = run_calibration(cal, case / "fit", workers=a.workers, progress=True)
            wall = time.perf_counter() - t0
            post, _, hist = abc_posterior(cal, case / "fit")
            plot_marginals(cal, post, hist, case / "fit" / "posterior_marginals.png", truths=truth, summary=res.summary)
            plot_pairs(cal, post, case / "fit" / "posterior_pairs.png", truths=truth)
            corr = correlations(post, cal.names)
            ridges = [
                f"{cal.names[i].split('.')[-1]}-{cal.names[j].split('.')[-1]} {corr[i, j]:+.2f}"
                for i in range(len(cal.names))
                for j in range(i)
                if abs(corr[i, j]) > 0.7
            ]
            cases.append(
                {
                    "set": name,
                    "tracks": n,
                    "simulations": res.summary["n_simulations"],
                    "wall_s": wall,
                    "generations": len(res.summary["generations"]),
                    "epsilon": res.summary["generations"][-1]["epsilon"],
                    "ridges": ridges,
                    "best_distance": res.summary["best"]["distance"],
                }
            )
            for p in cal.names:
                e = res.summary["parameters"][p]
                lo, hi = PRIORS[p]
                rows.append(
                    {
                        "set": name,
                        "tracks": n,
                        "parameter": p.split(".")[-1],
                        "true": truth[p],
                        "median": e["median"],
                        "q05": e["q05"],
                        "q95": e["q95"],
                        "inside": bool(e["q05"] <= truth[p] <= e["q95"]),
                        "width_rel_prior": (e["q95"] - e["q05"]) / (hi - lo),
                    }
                )
            print(pd.DataFrame(rows).tail(len(cal.names)).to_string(index=False), flush=True)
    df = pd.DataFrame(rows)
    head = (
        f"CPU: {cpu_name()}; budget {a.budget} simulations, population {a.population}, at most "
        f"{a.generations} generations per case\n\n"
    )
    tab = [
        "| set | tracks | parameter | true | median | 90% interval | inside | width / prior |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in df.itertuples():
        tab.append(
            f"| {r.set} | {r.tracks} | {r.parameter} | {r.true:g} | {r.median:.3g} | "
            f"[{r.q05:.3g}, {r.q95:.3g}] | {'yes' if r.inside else 'NO'} | {r.width_rel_prior:.2f} |"
        )
    ctab = [
        "| set | tracks | simulations | generations | last epsilon | wall (s) | ridges (posterior r, abs > 0.7) |",
        "|---|---|---|---|---|---|---|",
    ]
    for c in cases:
        ctab.append(
            f"| {c['set']} | {c['tracks']} | {c['simulations']} | {c['generations']} | {c['epsilon']:.3g} | "
            f"{c['wall_s']:.0f} | {', '.join(c['ridges']) or 'none'} |"
        )
    text = head + "\n".join(tab) + "\n\n" + "\n".join(ctab) + "\n"
    tag = f"{a.sets.replace(',', '')}_{a.budget}"
    (a.out / f"recovery_{tag}.md").write_text(text)
    (a.out / f"recovery_{tag}.json").write_text(json.dumps({"rows": rows, "cases": cases, "cpu": cpu_name()}, indent=1))
    print(text)


if __name__ == "__main__":
    main()
