"""The paper's D through the paper's microscope: the Figure 3 population's v, D, tau_R and angle mode
from complete tracks against the same simulations seen through the holographic view (the tables of
docs/calibration/REPORT.md, "The paper's D through the paper's microscope").

For each parameter set (the as-printed model; the paper_calibrated preset) and seed, one simulation of
examples/observation/population_fig3.toml (2.2 um beads with 1-3 cells, uniform in one 165 um cell of the
view lattice, 40 s) is measured twice with the calibration's statistics (calibration.statistics):

- complete: every bead's whole 40 s track at 100 frames/s, no noise (what microswim compared before);
- observed: seen through examples/calibration/paper_fig3_fig4_observed.toml's [observation] (110 um view
  volume, 4-40 s, 87 tracks, the assumed frame rate and noise), and through variants of it, each one
  assumption changed, on the same simulated positions.

    python docs/scripts/observed_fig3.py [--seeds 8] [--out docs/calibration/observed]

Writes OUT/observed_fig3.json and prints the Markdown tables. Mean +- s.d. over seeds.
"""

from __future__ import annotations

import argparse
import copy
import json
import math
import time
import tomllib
from pathlib import Path

import numpy as np

from microswim.calibration.inference import cpu_name
from microswim.calibration.model import simulate_positions
from microswim.calibration.statistics import SummaryPlan
from microswim.config import scenario_from_dict
from microswim.observation import observation_from_dict, observe

ROOT = Path(__file__).resolve().parents[2]
STATS = ("speed_ballistic_um_s", "diffusion_um2_s", "tau_R_s", "angle_mode_deg")
BEADS = 112  # the calibration's sized population (its summary.json, "population")

#: the assumption each variant changes, relative to the calibration's [observation]
VARIANTS = {
    "as assumed": {},
    "noise 0.02, 0.05 um": {"noise_lateral": 0.02, "noise_axial": 0.05},
    "noise 0.05, 0.2 um": {"noise_lateral": 0.05, "noise_axial": 0.2},
    "noise 0.1, 0.4 um": {"noise_lateral": 0.1, "noise_axial": 0.4},
    "exposure 10 ms": {"exposure": 0.01},
    "50 frames/s": {"frame_interval": 0.02},
    "20 frames/s": {"frame_interval": 0.05},
    "min track 2 s": {"min_duration": 2.0},
    "min track 8 s": {"min_duration": 8.0},
    "all tracks >= 4 s (no cap at 87)": {"max_tracks": None},
    "view 165 um": {"view": {"kind": "box", "low": [0, 0, 0], "high": [165.0, 165.0, 165.0]}, "periodic": 247.5},
    "view 55 um": {"view": {"kind": "box", "low": [0, 0, 0], "high": [55.0, 55.0, 55.0]}, "periodic": 82.5},
}


def _plan(dt: float) -> SummaryPlan:
    return SummaryPlan(tuple(STATS), int(math.floor(20.0 / dt + 1e-9)), dt=dt)


def _stats(plan: SummaryPlan, ts) -> list[float]:
    return [float(v) for v in plan.vector(plan.evaluate(ts))]


def _observed(t, pos, obs) -> tuple[list[float], int]:
    seen = observe(t, pos, obs, allow_empty=True)
    tr = seen.tracks
    if not len(tr):
        return [math.nan] * len(STATS), 0
    plan = _plan(seen.tracks.attrs["frame_interval_s"])
    ts = plan.pieces_from_ragged(*seen.ragged())
    return _stats(plan, ts), seen.counts["kept"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=8)
    ap.add_argument("--out", type=Path, default=ROOT / "docs/calibration/observed")
    args = ap.parse_args()
    base = tomllib.loads((ROOT / "examples/observation/population_fig3.toml").read_text())
    base["microswimmers"][0]["count"] = BEADS
    cal = tomllib.loads((ROOT / "examples/calibration/paper_fig3_fig4_observed.toml").read_text())
    preset = tomllib.loads((ROOT / "examples/presets/paper_calibrated.toml").read_text())["microswimmers"][0]
    sets = {
        "as printed": {},
        "paper_calibrated": {
            "propulsion": preset["propulsion"],
            "drag_factor_translation": preset["drag_factor_translation"],
            "drag_factor_rotation": preset["drag_factor_rotation"],
        },
    }
    t_start = time.time()
    rows = {}
    for name, over in sets.items():
        for seed in range(1, args.seeds + 1):
            data = copy.deepcopy(base)
            g = data["microswimmers"][0]
            g.update(copy.deepcopy(over))
            data["simulation"]["seed"] = seed
            t, pos = simulate_positions(scenario_from_dict(data, source=name))
            plan = _plan(float(t[1] - t[0]))
            rows.setdefault((name, "complete (40 s, all beads)"), []).append(
                (_stats(plan, plan.pieces_from_arrays(t, pos)), BEADS)
            )
            k15 = int(round(15.0 / (t[1] - t[0]))) + 1
            plan15 = SummaryPlan(tuple(STATS), int(math.floor(7.5 / (t[1] - t[0]) + 1e-9)), dt=float(t[1] - t[0]))
            rows.setdefault((name, "complete (15 s, as the calibrated study)"), []).append(
                (_stats(plan15, plan15.pieces_from_arrays(t[:k15], pos[:k15])), BEADS)
            )
            for vname, change in VARIANTS.items():
                obs = observation_from_dict({**cal["observation"], **change, "seed": seed})
                rows.setdefault((name, f"observed: {vname}"), []).append(_observed(t, pos, obs))
            print(f"{name} seed {seed}: {time.time() - t_start:.0f} s", flush=True)
    out = {
        "cpu": cpu_name(),
        "seeds": args.seeds,
        "beads": BEADS,
        "statistics": list(STATS),
        "observation": cal["observation"],
        "variants": VARIANTS,
        "wall_s": time.time() - t_start,
        "rows": [
            {
                "parameters": name,
                "measured": how,
                "tracks_mean": float(np.mean([r[1] for r in runs])),
                "per_seed": [r[0] for r in runs],
                **{
                    s: {
                        "mean": float(np.nanmean(col)),
                        "sd": float(np.nanstd(col, ddof=1)),
                        "n": int(np.isfinite(col).sum()),
                    }
                    for s, col in zip(STATS, np.array([r[0] for r in runs]).T)
                },
            }
            for (name, how), runs in rows.items()
        ],
    }
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "observed_fig3.json").write_text(json.dumps(out, indent=1))
    print("\n| parameters | measured | tracks | v ballistic, um/s | D, um^2/s | tau_R, s | angle mode, deg |")
    print("|---|---|---|---|---|---|---|")
    for r in out["rows"]:
        cells = " | ".join(f"{r[s]['mean']:.3g} +- {r[s]['sd']:.2g}" for s in STATS)
        print(f"| {r['parameters']} | {r['measured']} | {r['tracks_mean']:.0f} | {cells} |")
    print(f"\n{args.seeds} seeds, {out['wall_s']:.0f} s on {out['cpu']}")


if __name__ == "__main__":
    main()
