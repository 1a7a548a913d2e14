"""The tumble-swivel table of docs/extensions.md: the Figure 3 study (90 beads of 2.2 um with 1-3
cells, 15 s, seed 3) with tumble_swivel_diffusion D = 0 (the paper's model), 2, 8 and 30 rad^2/s.
MSD fits, helix and reorientations by ``microswim.analysis.analyze`` (fit errors: its bootstrap over
tracks); the reorientation mode and mean with the standard deviation of 200 resamples of the tracks
(with replacement); the differences from D = 0 with paired bootstraps (the same resampled tracks in
both runs; tau_R by motion_table.boot_tau). About 15 s on 2 cores.

    python docs/scripts/tumble_swivel_table.py [OUT_DIR]
"""

import sys
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd
from motion_table import boot_tau, variant

from microswim.analysis import analyze
from microswim.analysis.reorientation import angle_mode
from microswim.config import scenario_from_dict
from microswim.engine import init
from microswim.io import open_result
from microswim.runner import run_scenario

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "extensions" / "tumble_swivel.toml"
DIFFUSION = (0.0, 2.0, 8.0, 30.0)  # rad^2/s


def with_diffusion(D):
    d = variant(EXAMPLE).to_dict()
    d["microswimmers"][0].setdefault("propulsion", {})["tumble_swivel_diffusion"] = D
    return scenario_from_dict(d)


def angle_bootstrap(table, n_tracks, n_boot=200, seed=0):
    """Mode and mean of the reorientation angles of n_boot resamples of the tracks (with replacement;
    the same resamples for any run of n_tracks tracks, so that differences are paired)."""
    rng = np.random.default_rng(seed)
    angles = table["angle_deg"].to_numpy()
    by_track = [angles[(table["particle"] == i).to_numpy() & np.isfinite(angles)] for i in range(n_tracks)]
    modes, means = [], []
    for _ in range(n_boot):
        x = np.concatenate([by_track[i] for i in rng.integers(0, n_tracks, n_tracks)])
        modes.append(angle_mode(x))
        means.append(x.mean())
    return np.array(modes), np.array(means)


def main():
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp())
    paths, taus, boots, tables = {}, {}, {}, {}
    print(
        "| D, rad^2/s | speed (PRW fit), um/s | tau_R, s | D (PRW fit), um^2/s | helix frequency, Hz "
        "| reorientation mode, deg | mean, deg | reorientations |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for D in DIFFUSION:
        sc = with_diffusion(D)
        path = run_scenario(sc, out / f"swivel_{D:g}.nc", progress=False, overwrite=True)
        paths[D] = path
        with open_result(path) as ds:
            r = analyze(ds, what="tumbles,msd,helix", out_dir=out / f"swivel_{D:g}", plots_on=False)
        taus[D] = r["tau_R_s"]
        tables[D] = pd.read_csv(out / f"swivel_{D:g}" / "reorientations.csv")
        boots[D] = angle_bootstrap(tables[D], r["n_tracks"])
        s_mode, s_mean = (b.std(ddof=1) for b in boots[D])
        cells = [
            f"{D:g}",
            f"{r['speed_prw_um_s']:.2f} +- {r['speed_prw_err_um_s']:.2f}",
            f"{r['tau_R_s']:.2f} +- {r['tau_R_err_s']:.2f}",
            f"{r['diffusion_prw_um2_s']:.0f} +- {r['diffusion_prw_err_um2_s']:.0f}",
            f"{r['helix_frequency_hz']:.2f}",
            f"{r['angle_mode_deg']:.1f} +- {s_mode:.1f}",
            f"{r['angle_mean_deg']:.1f} +- {s_mean:.1f}",
            f"{r['reorientation_rate_hz']:.2f} /s",
        ]
        print("| " + " | ".join(cells) + " |", flush=True)
    print("\n| difference from D = 0 | tau_R, s | mode, deg | mean, deg |\n|---|---|---|---|")
    base = boot_tau(paths[0.0])
    for D in DIFFUSION[1:]:
        d = boot_tau(paths[D]) - base
        dm, da = (boots[D][k] - boots[0.0][k] for k in (0, 1))
        print(
            f"| D = {D:g} | {taus[D] - taus[0.0]:+.2f} +- {d.std(ddof=1):.2f} "
            f"| {np.median(dm):+.1f} +- {dm.std(ddof=1):.1f} | {np.median(da):+.1f} +- {da.std(ddof=1):.1f} |",
            flush=True,
        )

    # by the number of cells on the bead (the same designs in every run: same seed)
    cells_on = np.diff(init(with_diffusion(0.0))[1].swimmers.offsets)
    print("\n| D, rad^2/s | " + " | ".join(f"{k} cell{'s' * (k > 1)}: n, mean (mode), deg" for k in (1, 2, 3)) + " |")
    print("|---|---|---|---|")
    for D in DIFFUSION:
        t = tables[D][np.isfinite(tables[D]["angle_deg"])]
        k = cells_on[t["particle"].to_numpy()]
        row = [
            f"{(k == c).sum()}, {t['angle_deg'][k == c].mean():.0f} ({angle_mode(t['angle_deg'][k == c]):.1f})"
            for c in (1, 2, 3)
        ]
        print(f"| {D:g} | " + " | ".join(row) + " |", flush=True)


if __name__ == "__main__":
    main()
