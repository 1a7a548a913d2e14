"""The drag factors the cluster geometry implies, against the calibrated preset's (docs/mobility.md, "What it
changes"; issue 24).

    python docs/scripts/cluster_drag.py              # every design of Figures 3, 7b and 7c
    python docs/scripts/cluster_drag.py --beads 10   # fewer beads a design

For each design (bead radius R, n cells of 2.5 x 0.88 um placed without overlap, as the engine's
``mobility = "cluster"`` draws them) and each bead, the factors over the bare sphere's drag that its 6x6
mobility M (about the bead centre) implies, direction-averaged:

    f_t = 1 / (6 pi eta R tr(M_tt) / 3),   f_r = 1 / (8 pi eta R^3 tr(M_rr) / 3),

i.e. the bare sphere's mobility over the bead's mean mobility, the number a constant drag factor stands for.
With ``--bundle`` also the Figure 3 beads with each cell's flagellar bundle (7.3 um by default). Also the
distance of the centre of mobility from the bead centre, and the placement: the mean of
|sum_i e_i|^2 / n (1 for independent random axes) for the engine's two attachments, random (overlaps allowed,
``mobility = "sphere"``) and without overlap (``"cluster"``), which sets how the cells' forces add up.
Prints markdown tables (mean +- s.d. over beads).
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from microswim.model.bodies import random_attachment
from microswim.model.multiblob import cluster_mobility
from microswim.model.multiblob.geometry import attachment_without_overlap

ETA = 1e-3  # pN s/um^2 (1 cP, the studies' fluid)
LENGTH, WIDTH = 2.5, 0.88  # um, the engine's default cells
BUNDLE_WIDTH = 0.4  # um, the engine's default (bundles are off by default)
PRESET = {"translation": 2.2748, "rotation": 3.7500}  # examples/presets/paper_calibrated.toml
POSTERIOR = {"translation": (1.94, 1.23, 2.81), "rotation": (3.55, 1.33, 5.80)}  # median, 90% interval


def designs() -> list[tuple[str, float, int]]:
    fig3 = [("3", 1.1, n) for n in (1, 2, 3)]
    fig7b = [("7b", d / 2, max(1, round(math.pi * d**2 / 7.0))) for d in (2.0, 3.0, 5.0, 7.0, 9.0, 11.0)]
    fig7c = [("7c", 1.5, n) for n in (1, 2, 3, 5, 8, 12)]
    return fig3 + fig7b + fig7c


def factors(rng, R: float, n: int, beads: int, draws: int, bundle: float = 0.0) -> dict:
    ft, fr, cm, alignment, random = [], [], [], [], []
    for k in range(max(beads, draws)):
        r, e = attachment_without_overlap(rng, n, R, LENGTH, WIDTH, bundle, BUNDLE_WIDTH if bundle else 0.0)
        alignment.append(float(np.sum(np.sum(e, axis=0) ** 2)) / n)
        if k < beads:
            m = cluster_mobility(R, r, e, eta=ETA, cell_length=LENGTH, cell_width=WIDTH, bundle_length=bundle)
            ft.append(1.0 / (6 * math.pi * ETA * R * np.trace(m.M[:3, :3]) / 3))
            fr.append(1.0 / (8 * math.pi * ETA * R**3 * np.trace(m.M[3:, 3:]) / 3))
            cm.append(float(np.linalg.norm(m.center)))
    for _ in range(10 * draws):
        _, e = random_attachment(rng, n, R)
        random.append(float(np.sum(np.sum(e, axis=0) ** 2)) / n)
    return {
        "f_t": np.array(ft),
        "f_r": np.array(fr),
        "center": np.array(cm),
        "align_cluster": np.array(alignment),
        "align_random": np.array(random),
    }


def ms(x: np.ndarray, digits: int = 2) -> str:
    """mean +- s.d."""
    return f"{np.mean(x):.{digits}f} +- {np.std(x, ddof=1):.{digits}f}"


def me(x: np.ndarray, digits: int = 2) -> str:
    """mean +- standard error."""
    return f"{np.mean(x):.{digits}f} +- {np.std(x, ddof=1) / math.sqrt(len(x)):.{digits}f}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--beads", type=int, default=40, help="beads a design (default 40; 10 for the 11 um bead)")
    ap.add_argument("--draws", type=int, default=200, help="placements a design for |sum e|^2 / n (default 200)")
    ap.add_argument("--bundle", type=float, default=7.3, help="also Figure 3 with bundles of this length, um (0: not)")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)
    t0 = time.time()
    print("| figure | bead diameter (um) | cells | beads | f_t | f_r | centre of mobility (um) |", end="")
    print(" sum e ^2 / n, random (+- s.e.) | without overlap (+- s.e.) |")
    print("|---|---|---|---|---|---|---|---|---|")
    fig3 = {"f_t": [], "f_r": []}
    for fig, R, n in designs():
        beads = a.beads if n < 30 else max(5, a.beads // 4)
        f = factors(rng, R, n, beads, a.draws if n < 30 else a.draws // 4)
        if fig == "3":
            fig3["f_t"].append(f["f_t"])
            fig3["f_r"].append(f["f_r"])
        print(
            f"| {fig} | {2 * R:g} | {n} | {beads} | {ms(f['f_t'])} | {ms(f['f_r'])} | {ms(f['center'])} | "
            f"{me(f['align_random'])} | {me(f['align_cluster'])} |"
        )
    ft, fr = np.concatenate(fig3["f_t"]), np.concatenate(fig3["f_r"])
    print("\n| Figure 3 (2.2 um, 1-3 cells, equal shares) | translation | rotation |")
    print("|---|---|---|")
    print(f"| cluster geometry: mean +- s.d. over beads | {ms(ft)} | {ms(fr)} |")
    t, r = PRESET["translation"], PRESET["rotation"]
    print(f"| preset paper_calibrated (the fit's best point) | {t:.2f} | {r:.2f} |")
    pt, pr = POSTERIOR["translation"], POSTERIOR["rotation"]
    print(f"| speed-and-mode posterior: median [90%] | {pt[0]} [{pt[1]}, {pt[2]}] | {pr[0]} [{pr[1]}, {pr[2]}] |")
    print(f"| preset / geometry | {t / np.mean(ft):.2f} | {r / np.mean(fr):.2f} |")
    if a.bundle > 0:
        print(f"\n| Figure 3 with {a.bundle:g} um bundles: cells | beads | f_t | f_r | centre of mobility (um) |")
        print("|---|---|---|---|---|")
        both = {"f_t": [], "f_r": []}
        for n in (1, 2, 3):
            f = factors(rng, 1.1, n, a.beads // 2, a.beads // 2, a.bundle)
            both["f_t"].append(f["f_t"])
            both["f_r"].append(f["f_r"])
            print(f"| {n} | {a.beads // 2} | {ms(f['f_t'])} | {ms(f['f_r'])} | {ms(f['center'])} |")
        ft, fr = np.concatenate(both["f_t"]), np.concatenate(both["f_r"])
        print(f"| 1-3 (equal shares) | {3 * (a.beads // 2)} | {ms(ft)} | {ms(fr)} | |")
    print(f"\n{time.time() - t0:.0f} s")


if __name__ == "__main__":
    main()
