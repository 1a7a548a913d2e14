"""The MSD fits and the noise estimate through a noisy microscope: issue 30's targets for the
ballistic speed (within 5 %) and D (within 10 %) of the same tracks without noise, over a grid of
noise and frame rates, at the printed parameters and at the calibrated preset.

    .venv/bin/python benchmarks/noise_msd.py [--seeds 3] [--duration 40] [--json out.json] [--quick]

For each parameter set (examples/observation/population_fig3.toml, printed;
population_fig3_calibrated.toml, the preset) and seed, the Figure 3 population is simulated once
and seen whole (every bead's complete track) at 100, 50 and 20 frames/s with localisation noise
(lateral, axial) from ``NOISE``. Each set of tracks is analysed (``what="noise,msd"``) three ways:
the noise not corrected (today's default), given (the true values), and estimated from the tracks.
Every number is compared with the noise-free tracks' at the same frame rate (same simulation).
Prints markdown tables (mean +- s.d. over seeds) and writes the per-seed numbers as JSON.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np
from tqdm import tqdm

import microswim as ms
from microswim.calibration.inference import cpu_name
from microswim.calibration.model import simulate_positions
from microswim.config import load_scenario
from microswim.observation import Observation, observe
from microswim.observation.spec import BoxView

ROOT = Path(__file__).resolve().parents[1]
PARAMS = {
    "printed": ROOT / "examples/observation/population_fig3.toml",
    "preset": ROOT / "examples/observation/population_fig3_calibrated.toml",
}
#: (lateral, axial) localisation noise, um
NOISE = [(0.0, 0.0), (0.02, 0.05), (0.05, 0.2), (0.1, 0.5)]
FPS = [100, 50, 20]
MODES = {"uncorrected": None, "given": "given", "estimated": "estimate"}
KEYS = ("speed_ballistic_um_s", "diffusion_um2_s", "tau_R_s", "noise_lateral_um", "noise_axial_um")
#: the issue's targets: relative error of v and D against the noise-free tracks
TARGET = {"speed_ballistic_um_s": 0.05, "diffusion_um2_s": 0.10}


def simulate(path: Path, duration_s: float, seed: int):
    sc = load_scenario(path)
    sim = sc.simulation.model_copy(update={"duration": duration_s, "seed": seed})
    return simulate_positions(sc.model_copy(update={"simulation": sim}))


def seen(t, pos, fps: int, noise, seed: int):
    """Every bead's complete track at ``fps`` frames/s with ``noise`` (lateral, axial) um."""
    view = BoxView(kind="box", low=[-1e7] * 3, high=[1e7] * 3)
    obs = Observation(view=view, frame_interval=1.0 / fps, noise_lateral=noise[0], noise_axial=noise[1], seed=seed)
    return observe(t, pos, obs).tracks


def analyse(tracks, mode, noise):
    kw = {} if mode is None else {"noise": list(noise) if mode == "given" else "estimate"}
    if mode == "given" and noise == (0.0, 0.0):
        kw = {"noise": [0.0, 0.0]}
    res = ms.analyze(tracks, what="noise,msd", plots_on=False, **kw)
    return {k: res[k] for k in KEYS} | {"msd_warning": res["msd_warning"]}


def run(seeds: int, duration_s: float, quick: bool):
    rows = []
    fps_list, noise_list = (FPS[:1], NOISE[:2]) if quick else (FPS, NOISE)
    total = len(PARAMS) * seeds * len(fps_list) * len(noise_list)
    bar = tqdm(total=total, desc="track sets", unit="set")
    for pname, path in PARAMS.items():
        for seed in range(1, seeds + 1):
            t, pos = simulate(path, duration_s, seed)
            for fps in fps_list:
                for noise in noise_list:
                    tr = seen(t, pos, fps, noise, 1000 + seed)
                    for mname, mode in MODES.items():
                        rows.append(
                            {"params": pname, "seed": seed, "fps": fps, "noise": noise, "mode": mname}
                            | analyse(tr, mode, noise)
                        )
                    bar.update()
    bar.close()
    return rows


def _ms(a):
    a = np.asarray([x for x in a if x is not None and math.isfinite(x)], dtype=np.float64)
    if not len(a):
        return "-"
    return f"{a.mean():.3g} +- {a.std(ddof=1):.2g}" if len(a) > 1 else f"{a[0]:.3g}"


def tables(rows, seeds):
    """Markdown: per parameter set and frame rate, each noise and mode: v and D (and their relative
    errors against the noise-free tracks of the same seed), tau_R, and the estimated noise."""
    out = []
    ref = {
        (r["params"], r["seed"], r["fps"]): r for r in rows if r["noise"] == (0.0, 0.0) and r["mode"] == "uncorrected"
    }
    for pname in PARAMS:
        out.append(f"\n### {pname} parameters\n")
        out.append(
            "| frames/s | noise lateral, axial (um) | analysis | v_bal (um/s) | v / v0 - 1 | D (um^2/s) | D / D0 - 1 | "
            "tau_R (s) | noise estimated lateral, axial (um) | targets met |"
        )
        out.append("|---|---|---|---|---|---|---|---|---|---|")
        fps_seen = sorted({r["fps"] for r in rows}, reverse=True)
        noise_seen = sorted({r["noise"] for r in rows})
        for fps in fps_seen:
            for noise in noise_seen:
                for mname in MODES:
                    sel = [
                        r
                        for r in rows
                        if r["params"] == pname and r["fps"] == fps and r["noise"] == noise and r["mode"] == mname
                    ]
                    if not sel:
                        continue
                    rel = {}
                    for k in TARGET:
                        rel[k] = [
                            r[k] / ref[(pname, r["seed"], fps)][k] - 1
                            if r[k] is not None and math.isfinite(r[k])
                            else math.nan
                            for r in sel
                        ]
                    met = all(
                        np.all(np.abs(np.asarray(rel[k])) <= TARGET[k]) and np.all(np.isfinite(rel[k])) for k in TARGET
                    )
                    out.append(
                        f"| {fps} | {noise[0]:g}, {noise[1]:g} | {mname} | "
                        f"{_ms([r['speed_ballistic_um_s'] for r in sel])} | "
                        f"{_ms(rel['speed_ballistic_um_s'])} | {_ms([r['diffusion_um2_s'] for r in sel])} | "
                        f"{_ms(rel['diffusion_um2_s'])} | {_ms([r['tau_R_s'] for r in sel])} | "
                        f"{_ms([r['noise_lateral_um'] for r in sel])}, {_ms([r['noise_axial_um'] for r in sel])} | "
                        f"{'yes' if met else 'no'} |"
                    )
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=None, help="3 (--quick: 1)")
    ap.add_argument(
        "--duration", type=float, default=None, help="simulated s: 40, the paper's longest track (--quick: 10)"
    )
    ap.add_argument("--json", type=Path, default=None, help="write the per-seed numbers here")
    ap.add_argument("--quick", action="store_true", help="one seed, 10 s, 100 frames/s, two noise levels")
    a = ap.parse_args()
    a.seeds = a.seeds or (1 if a.quick else 3)
    a.duration = a.duration or (10.0 if a.quick else 40.0)
    rows = run(a.seeds, a.duration, a.quick)
    print(f"# MSD fits through noise, {cpu_name()}; {a.seeds} seed(s), {a.duration:g} s, every bead's track")
    print(tables(rows, a.seeds))
    if a.json:
        a.json.write_text(json.dumps(rows, indent=1, default=lambda o: None))


if __name__ == "__main__":
    main()
