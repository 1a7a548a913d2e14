"""The accuracy and convergence tables of docs/mobility.md (the cluster mobility, issue 24).

    python docs/scripts/cluster_convergence.py            # every table (the 54-cell bead takes minutes)
    python docs/scripts/cluster_convergence.py --quick    # without the 54-cell bead

Prints markdown tables: the bead alone against 6 pi eta R and 8 pi eta R^3; two touching spheres against
Stimson and Jeffery (along) and Goldman, Cox and Brenner (broadside); the cell body against Perrin; a bead
with its cells against a finer resolution (no exact value exists), with the drag the cells add.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np
from scipy.spatial.distance import pdist

from microswim.model.bodies import random_attachment
from microswim.model.multiblob import Resolution, cluster_mobility, grids, shift, sphere_mobility
from microswim.model.multiblob.geometry import attachment_without_overlap, find_overlaps

STIMSON_JEFFERY = 0.645
GOLDMAN_COX_BRENNER = 0.7247


def pct(x: float) -> str:
    return f"{100 * x:+.2f}"


def rmw_rotation_error(nr: int) -> float:
    """The same ring grid with RigidMultiblobsWall's rule (blob radius half the nearest-neighbour distance,
    shell radius fitted to the translation): the rotational drag's error, averaged over the axes."""
    u = grids.sphere_points(nr)
    a = 0.5 * pdist(u).min()
    Z = grids.resistance(u, np.full(len(u), a), 1.0)
    rho = 6 * math.pi / (np.trace(Z[:3, :3]) / 3)  # drags scale as rho and rho^3
    return rho**3 * np.trace(Z[3:, 3:]) / 3 / (8 * math.pi) - 1


def bead_alone() -> None:
    print("\n### The bead alone (ring grid, matched)\n")
    print("| rings | blobs | translation, worst axis (%) | rotation, worst axis (%) | rotation, RMW rule (%) |")
    print("|---|---|---|---|---|")
    for nr in (5, 6, 7, 9, 11, 13, 17):
        x, a = grids.sphere_grid(1.0, nr)
        Z = grids.resistance(x, np.full(len(x), a), 1.0)
        t = np.diag(Z)[:3] / (6 * math.pi) - 1
        r = np.diag(Z)[3:] / (8 * math.pi) - 1
        print(
            f"| {nr} | {len(x)} | {pct(t[np.abs(t).argmax()])} | {pct(r[np.abs(r).argmax()])} | "
            f"{pct(rmw_rotation_error(nr))} |"
        )


def doublet() -> None:
    print("\n### Two touching equal spheres (each sphere's drag / 6 pi eta a)\n")
    print("| rings per sphere | blobs | along: 0.645 (%) | broadside: 0.7247 (%) |")
    print("|---|---|---|---|")
    for nr in (7, 9, 13, 17):
        x, a = grids.sphere_grid(1.0, nr)
        X = np.concatenate([x + [1.0, 0, 0], x[:, [1, 2, 0]] - [1.0, 0, 0]])
        Z = grids.resistance(X, np.full(len(X), a), 1.0) / (12 * math.pi)
        print(f"| {nr} | {len(X)} | {pct(Z[0, 0] / STIMSON_JEFFERY - 1)} | {pct(Z[1, 1] / GOLDMAN_COX_BRENNER - 1)} |")
    print("\nThrough `cluster_mobility`: a bead of radius 1 um with one spherical cell of diameter 2 um on it\n")
    print("| resolution | blobs | along (%) | broadside (%) |")
    print("|---|---|---|---|")
    for res in (Resolution(3.0, 2, 3), Resolution(3.0, 3, 3), Resolution(2.0, 4, 4), Resolution(1.0, 6, 6)):
        m = cluster_mobility(
            1.0, [[1.0, 0, 0]], [[0, 1.0, 0]], eta=1.0, cell_length=2.0, cell_width=2.0, resolution=res
        )
        Z = np.linalg.inv(shift(m.M, np.array([1.0, 0, 0]))) / (12 * math.pi)
        worst = max(Z[1, 1], Z[2, 2], key=lambda v: abs(v / GOLDMAN_COX_BRENNER - 1))
        along, broad = pct(Z[0, 0] / STIMSON_JEFFERY - 1), pct(worst / GOLDMAN_COX_BRENNER - 1)
        print(f"| {tuple(res)[:3]} | {m.blobs} | {along} | {broad} |")


def cell_body() -> None:
    for L, W in ((2.5, 0.88), (2.0, 1.0), (3.5, 0.8), (6.4, 0.8)):
        print(f"\n### A cell body of {L} x {W} um against Perrin (matched grid)\n")
        print("| rings x points | blobs | F_par (%) | F_perp (%) | T_axial (%) | T_perp (%) |")
        print("|---|---|---|---|---|---|")
        for rp in ((2, 3), (3, 3), (4, 3), (3, 4), (4, 4), (5, 5), (6, 6)):
            x, a, _ = grids.spheroid_grid(L / 2, W / 2, *rp)
            Z = grids.resistance(x, np.full(len(x), a), 1.0)
            got = np.array([Z[0, 0], (Z[1, 1] + Z[2, 2]) / 2, Z[3, 3], (Z[4, 4] + Z[5, 5]) / 2])
            err = got / grids.perrin(L / 2, W / 2) - 1
            print(f"| {rp[0]} x {rp[1]} | {len(x)} | " + " | ".join(pct(v) for v in err) + " |")


def with_cells(cases) -> None:
    ladder = [
        Resolution(3.0, 2, 3),  # the default for E. coli's cells (cell_rings None picks 2)
        Resolution(3.0, 3, 3),
        Resolution(3.0, 3, 4),
        Resolution(2.0, 4, 4),
        Resolution(1.5, 4, 5),
        Resolution(1.0, 5, 5),
        Resolution(1.0, 6, 6),
    ]
    for R, n, bundle, seed in cases:
        r, e = attachment_without_overlap(np.random.default_rng(seed), n, R, 2.5, 0.88, bundle, 0.4)
        kw = dict(eta=1e-3, bundle_length=bundle, bundle_width=0.4)
        runs = []
        for res in ladder:
            t = time.perf_counter()
            m = cluster_mobility(R, r, e, resolution=res, **kw)
            runs.append((res, m, time.perf_counter() - t))
        ref = runs[-1][1].M
        d_ref = np.sqrt(np.diag(ref))
        what = f"{n} cells" + (f" with {bundle} um bundles" if bundle else "")
        print(f"\n### A bead of radius {R} um with {what}: deviation from the finest resolution\n")
        print("| resolution (bead spacing, rings, points) | blobs | largest (%) | translation (%) | rotation (%) | s |")
        print("|---|---|---|---|---|---|")
        for res, m, dt in runs:
            dev = (np.abs(m.M - ref) / np.outer(d_ref, d_ref)).max()
            d = np.diag(m.M) / np.diag(ref) - 1
            tr, ro = d[:3][np.abs(d[:3]).argmax()], d[3:][np.abs(d[3:]).argmax()]
            print(f"| {tuple(res)[:3]} | {m.blobs} | {100 * dev:.2f} | {pct(tr)} | {pct(ro)} | {dt:.1f} |")
        ratio = np.diag(sphere_mobility(R, 1e-3).M) / np.diag(ref)
        print(
            f"\nDrag over the bare sphere's (finest): translation x{ratio[:3].min():.2f}-{ratio[:3].max():.2f}, "
            f"rotation x{ratio[3:].min():.2f}-{ratio[3:].max():.2f}"
        )


def overlap_statistics(draws: int = 400) -> None:
    print("\n### Random attachment (`random_attachment`) at the paper's sizes: beads with overlapping bodies\n")
    print("| bead diameter (um) | cells | beads drawn | with overlapping cell bodies | mean overlapping pairs |")
    print("|---|---|---|---|---|")
    rng = np.random.default_rng(0)
    for R, n in ((1.1, 1), (1.1, 2), (1.1, 3), (1.5, 5), (1.5, 12), (5.5, 54)):
        k = draws if n < 54 else draws // 10
        pairs = [len(find_overlaps(R, *random_attachment(rng, n, R), 2.5, 0.88)) for _ in range(k)]
        print(f"| {2 * R} | {n} | {k} | {100 * np.mean(np.array(pairs) > 0):.0f} % | {np.mean(pairs):.1f} |")


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="leave out the 54-cell bead")
    a = ap.parse_args(argv)
    overlap_statistics()
    bead_alone()
    doublet()
    cell_body()
    cases = [(1.1, 3, 0.0, 7), (1.5, 5, 0.0, 8), (1.5, 5, 7.3, 8)]
    if not a.quick:
        cases.append((5.5, 54, 0.0, 7))
    with_cells(cases)


if __name__ == "__main__":
    main()
