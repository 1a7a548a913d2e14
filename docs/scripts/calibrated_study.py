"""The calibrated study of the paper's experiments (docs/calibration/REPORT.md, "Calibrated study").

Reads a finished `microswim calibrate examples/calibration/paper_fig3_fig4.toml -o FIT` and two
reproductions of the same figures, one as printed and one with `--preset paper_calibrated`, and
prints the report's tables as markdown:

1. the posterior (median, 90% interval, width relative to the prior) and the best point's
   statistics re-simulated with fresh seeds, each with its z;
2. the reachable region: every particle ABC accepted in any generation (each a simulation of
   90 beads at its own parameters and seed), and which of the three targets, alone, in pairs
   and all together, they reach within 1 and 2 errors; the persistent-random-walk relation
   D = v^2 tau_R / 3 checked on them;
3. figure by figure (3, 4, 7a, 7b, 7c), the as-printed and the calibrated numbers side by side,
   with the speed's exponent against the number of bacteria (speed ~ n^k: k = 1/2 for randomly
   oriented forces, 1 for aligned ones).

Writes FIT/reachable.png (the accepted particles' speed against D, coloured by the mode).
With --write-preset FILE it writes the preset (examples/presets/paper_calibrated.toml) from the
fit's best.toml with its provenance in the header, and stops.

    python docs/scripts/calibrated_study.py --fit paper_speed_mode --also paper_fit \
        --write-preset examples/presets/paper_calibrated.toml
    python docs/scripts/calibrated_study.py --fit paper_fit --printed docs/reproduction \
        --calibrated reproduction_calibrated
"""

from __future__ import annotations

import argparse
import itertools
import json
import warnings
from pathlib import Path

import numpy as np

SHORT = {"speed_ballistic_um_s": "v", "diffusion_um2_s": "D", "angle_mode_deg": "mode"}


def g(x, d=3):
    return "n/a" if x is None or not np.isfinite(x) else f"{x:.{d}g}"


def posterior_tables(fit: Path) -> list[str]:
    s = json.loads((fit / "summary.json").read_text())
    cal = s["parameters"]
    priors = json.loads((fit / "calibration.json").read_text())["spec"]["parameters"]
    out = [
        f"{s['n_simulations']} simulations in {s.get('wall_s_total', s['wall_s']) / 60:.1f} min on {s['cores']} cores "
        f"({s['cpu']}); "
        f"last epsilon {s['generations'][-1]['epsilon']:.3g} after {len(s['generations'])} generations.",
        "",
        "| parameter | unit | prior | median | 90% interval | width / prior | best |",
        "|---|---|---|---|---|---|---|",
    ]
    for p, e in cal.items():
        lo, hi = priors[p]["low"], priors[p]["high"]
        out.append(
            f"| {p.split('.')[-1]} | {e['unit'] or '1'} | {e['prior']} | {g(e['median'])} "
            f"| [{g(e['q05'])}, {g(e['q95'])}] "
            f"| {(e['q95'] - e['q05']) / (hi - lo):.2f} | {g(e['best'])} |"
        )
    out += [
        "",
        f"Best point, re-simulated with {len(s['best']['seeds'])} fresh seeds (mean +- s.d. over them):",
        "",
        "| statistic | target | error (assumed) | fit | z |",
        "|---|---|---|---|---|",
    ]
    for r in s["best"]["statistics"]:
        out.append(
            f"| {r['statistic']} | {g(r['target'])} | {g(r['error'])} | {g(r['fit'])} +- {g(r['fit_sd'], 2)} "
            f"| {r['z']:+.1f} |"
        )
    return out


def accepted_particles(fit: Path) -> tuple[np.ndarray, np.ndarray]:
    """(P, 6) parameters and (P, 3) statistics of every particle accepted in any generation."""
    import logging

    import pyabc

    logging.getLogger("ABC").setLevel(logging.WARNING)
    h = pyabc.History("sqlite:///" + str((fit / "abc.db").resolve()))
    X, S = [], []
    for t in range(h.max_t + 1):
        df, _ = h.get_distribution(m=0, t=t)
        _, stats = h.get_weighted_sum_stats(t=t)
        X.append(df[sorted(df.columns, key=lambda c: int(c[1:]))].to_numpy())
        S.append(np.array([st["s"] for st in stats]))
    return np.concatenate(X), np.concatenate(S)


def reachable_tables(fit: Path) -> list[str]:
    spec = json.loads((fit / "calibration.json").read_text())["spec"]
    names = spec["statistics"]
    target = np.array([spec["targets"]["table"][n]["value"] for n in names])
    err = np.array([spec["targets"]["table"][n]["error"] for n in names])
    X, S = accepted_particles(fit)
    z = (S - target) / err
    ok = np.isfinite(z).all(axis=1)
    z, X, S = z[ok], X[ok], S[ok]
    summary = json.loads((fit / "summary.json").read_text())
    beads = json.loads((fit / "calibration.json").read_text())["base"]["microswimmers"][0]["count"]
    seen = (
        f"{beads} beads seen through the observation, at most {summary['population']['target_tracks']} tracks"
        if summary.get("population")
        else f"{beads} beads"
    )
    out = [
        f"{len(z)} accepted particles of all generations (each {seen}, its own parameters and seed). "
        "Fraction within 1 (2) errors of the targets:",
        "",
        "| targets | within 1 error | within 2 errors |",
        "|---|---|---|",
    ]
    for k in range(1, len(names) + 1):
        for c in itertools.combinations(range(len(names)), k):
            m1 = (np.abs(z[:, c]) <= 1).all(axis=1).mean()
            m2 = (np.abs(z[:, c]) <= 2).all(axis=1).mean()
            out.append(f"| {' + '.join(SHORT[names[i]] for i in c)} | {m1:.3f} | {m2:.3f} |")
    col = {n: i for i, n in enumerate(names)}
    if {"speed_ballistic_um_s", "diffusion_um2_s"} <= set(col):
        iv, iD = col["speed_ballistic_um_s"], col["diffusion_um2_s"]
        fast, slow = np.abs(z[:, iv]) <= 1, np.abs(z[:, iD]) <= 1
        out += [
            "",
            f"Among the {fast.sum()} particles with v within 1 error: D from {g(S[fast, iD].min())} to "
            f"{g(S[fast, iD].max())} um^2/s (median {g(np.median(S[fast, iD]))}); among the {slow.sum()} with D within "
            f"1 error: v median {g(np.median(S[slow, iv]))} um/s, at most {g(S[slow, iv].max())} um/s.",
        ]
        _plot(fit, S[:, [iv, iD, col.get("angle_mode_deg", iD)]], target[[iv, iD]], err[[iv, iD]])
    pnames = list(spec["parameters"])
    sw = [i for i, n in enumerate(pnames) if n.endswith("tumble_swivel_diffusion")]
    if sw and "angle_mode_deg" in col:
        im = col["angle_mode_deg"]
        d = X[:, sw[0]]
        out += [
            "",
            "| tumble swivel D, rad^2/s | particles | mode of angles: median [10%, 90%], deg | mode within 1 error |",
            "|---|---|---|---|",
        ]
        for lo, hi in ((0, 1), (1, 5), (5, 10), (10, np.inf)):
            m = (d >= lo) & (d < hi)
            if m.sum():
                q = np.quantile(S[m, im], [0.5, 0.1, 0.9])
                within = (np.abs(z[m, im]) <= 1).mean()
                out.append(f"| {lo:g}-{hi:g} | {m.sum()} | {q[0]:.1f} [{q[1]:.1f}, {q[2]:.1f}] | {within:.2f} |")
    return out


def _plot(fit, S, target, err):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.2, 4.0))
    sc = ax.scatter(S[:, 0], S[:, 1], c=S[:, 2], s=8, cmap="viridis", vmin=0, vmax=120)
    ax.errorbar(
        [target[0]], [target[1]], xerr=[err[0]], yerr=[err[1]], fmt="r*", ms=12, capsize=3, label="paper (Fig. 3)"
    )
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("ballistic speed v (um/s)")
    ax.set_ylabel("diffusion coefficient D (um^2/s)")
    fig.colorbar(sc, ax=ax, label="mode of reorientation angle (deg)")
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title("every accepted simulation of the calibration", fontsize=9)
    fig.tight_layout()
    fig.savefig(fit / "reachable.png", dpi=130)


def _load(folder: Path, fig: str) -> dict | None:
    p = folder / fig / "summary.json"
    return json.loads(p.read_text()) if p.exists() else None


def figure_tables(printed: Path, calibrated: Path) -> list[str]:
    out = []
    a3, c3 = _load(printed, "fig3"), _load(calibrated, "fig3")
    a4, c4 = _load(printed, "fig4"), _load(calibrated, "fig4")
    if a3 and c3 and a4 and c4:
        out += [
            "| Figure 3-4 | as printed | calibrated | paper (experiment) |",
            "|---|---|---|---|",
            f"| ballistic speed, um/s | {g(a3['speed_ballistic_um_s'])} | {g(c3['speed_ballistic_um_s'])} | 10.9 |",
            f"| D (diffusive regime), um^2/s | {g(a3['diffusion_um2_s'])} | {g(c3['diffusion_um2_s'])} | 3.7 |",
            f"| tau_R (PRW fit), s | {g(a3['tau_R_s'])} | {g(c3['tau_R_s'])} | (1.26, paper's simulation) |",
            f"| v^2 tau_R / 3, um^2/s | {g(a3['speed_prw_um_s'] ** 2 * a3['tau_R_s'] / 3)} "
            f"| {g(c3['speed_prw_um_s'] ** 2 * c3['tau_R_s'] / 3)} | 41 (with the paper's v, tau_R) |",
            f"| reorientation mode, deg | {g(a4['angle_mode_deg'])} | {g(c4['angle_mode_deg'])} | ~80 |",
            f"| reorientation mean, deg | {g(a4['angle_mean_deg'])} | {g(c4['angle_mean_deg'])} | |",
            f"| reorientations, /s | {g(a4['reorientation_rate_hz'])} | {g(c4['reorientation_rate_hz'])} | |",
            "",
        ]
    for fig, key, label in (
        ("fig7a", "gradient_mM_mm", "gradient, mM/mm"),
        ("fig7b", "diameter_um", "diameter, um"),
        ("fig7c", "bacteria", "bacteria per bead"),
    ):
        a, c = _load(printed, fig), _load(calibrated, fig)
        if not (a and c):
            continue
        out += [
            f"**{fig}**",
            "",
            f"| {label} | CMC as printed | CMC calibrated | speed as printed, um/s | speed calibrated, um/s "
            "| travel speed as printed | travel speed calibrated |",
            "|---|---|---|---|---|---|---|",
        ]
        for i, x in enumerate(a[key]):
            out.append(
                f"| {g(x)} | {a['cmc'][i]:.3f} +- {a['cmc_err'][i]:.3f} | {c['cmc'][i]:.3f} +- {c['cmc_err'][i]:.3f} "
                f"| {g(a['speed_um_s'][i])} | {g(c['speed_um_s'][i])} | {g(a['travel_speed_um_s'][i])} "
                f"| {g(c['travel_speed_um_s'][i])} |"
            )
        if fig == "fig7a":
            out.append(
                f"\nBest gradient: as printed {g(a['best_gradient_mM_mm'])}, calibrated "
                f"{g(c['best_gradient_mM_mm'])} mM/mm; plateau from {g(a['plateau_from_mM_mm'])} and "
                f"{g(c['plateau_from_mM_mm'])} mM/mm."
            )
        if fig == "fig7c":
            out.append(  # the exponents fig7c records (its log-log fits)
                f"\nSpeed ~ n^k: k = {a['speed_exponent']:.2f} as printed, {c['speed_exponent']:.2f} calibrated "
                f"(10 ms chords); travel speed {a['travel_speed_exponent']:.2f} and {c['travel_speed_exponent']:.2f}."
            )
        out.append("")
    return out


def write_preset(fit: Path, path: Path, also: Path | None = None) -> None:
    """Write the preset ``path`` from the calibration ``fit``: its best.toml (a runnable Figure 3
    scenario at the best point) under a header with the provenance: the data, the method, the
    posterior intervals, the best point's statistics and, from the calibration ``also`` (the fit
    to all three numbers), what it says of the left-out statistic."""
    s = json.loads((fit / "summary.json").read_text())
    spec = json.loads((fit / "calibration.json").read_text())["spec"]
    body = (fit / "best.toml").read_text()
    body = "\n".join(line for line in body.splitlines() if not line.startswith("#"))
    table = spec["targets"]["table"]
    name = path.stem
    observed = s.get("observation") is not None
    if observed:
        o, pop = s["observation"], s["population"]
        lo, hi = o["view"]["low"], o["view"]["high"]
        side = " x ".join(f"{b - a:g}" for a, b in zip(lo, hi))
        intro = [
            f"# {name}: the model (with the tumble swivel and the attached-cell drag factors) calibrated against",
            "# all three of the paper's experimental Figure 3-4 numbers (Zhuang, Park and Sitti 2017; REFERENCE.md),",
            f"# every simulated experiment seen through the paper's microscope: a {side} um^3 view volume, tracks",
            f"# cut where a bead leaves it, {o['min_duration']:g}-{o['max_duration']:g} s kept, at most "
            f"{pop['target_tracks']} (microswim.observation; frame interval {o['frame_interval']:g} s, exposure "
            f"{o['exposure']:g} s,",
            f"# localisation noise {o['noise_lateral']:g} / {o['noise_axial']:g} um: assumptions, the paper gives "
            "none).",
        ]
    else:
        intro = [
            f"# {name}: the model (with the tumble swivel and the attached-cell drag factors) calibrated",
            "# against the paper's experimental Figure 3-4 numbers (Zhuang, Park and Sitti 2017; REFERENCE.md).",
        ]
    beads = json.loads((fit / "calibration.json").read_text())["base"]["microswimmers"][0]["count"]
    h = [
        *intro,
        f"# A labelled preset, never a default: `microswim reproduce ... --preset {name}` gives every",
        "# bead group of the figures this file's [microswimmers.propulsion] and drag factors; `microswim run`",
        "# runs it as the Figure 3 motion study. Study and caveats: docs/calibration/REPORT.md, "
        + ("'The paper's D through the paper's microscope'." if observed else "'Calibrated study'."),
        "#",
        "# Data (the paper gives no uncertainties; the errors are assumed):",
        *(f"#   {k} = {v['value']:g} +- {v['error']:g}" for k, v in table.items()),
        *(
            [
                "#   Left out: D = 3.7 um^2/s, biased low in the paper itself and in conflict with the speed",
                "#   within this model family (the report's three-number fit, below).",
            ]
            if "diffusion_um2_s" not in table
            else []
        ),
        f"# Method: `microswim calibrate examples/calibration/{spec['name']}.toml` (ABC-SMC, pyabc),",
        f"#   {s['n_simulations']} simulations of {beads} beads each, {len(s['generations'])} generations, "
        f"last epsilon {s['generations'][-1]['epsilon']:.3g};",
        f"#   {s.get('wall_s_total', s['wall_s']) / 60:.0f} min on {s['cores']} cores ({s['cpu']}).",
        "# Posterior (median, 90% interval; prior) and the best point, which this file holds:",
    ]
    for p, e in s["parameters"].items():
        pr = spec["parameters"][p]
        h.append(
            f"#   {p.split('.')[-1]} = {e['best']:.4g} {e['unit'] or ''}  (median {e['median']:.3g}, "
            f"[{e['q05']:.3g}, {e['q95']:.3g}]; {pr['prior']} [{pr['low']:g}, {pr['high']:g}])"
        )
    h.append(f"# The best point re-simulated with {len(s['best']['seeds'])} fresh seeds:")
    for r in s["best"]["statistics"]:
        h.append(
            f"#   {r['statistic']} = {r['fit']:.3g} +- {r['fit_sd']:.2g} (target {r['target']:g}, z {r['z']:+.1f})"
        )
    if also is not None:
        a = json.loads((also / "summary.json").read_text())
        h.append(
            f"# The three-number fit ({a['name']}) reaches no point with v and D both within their errors; its best:"
        )
        h.append(
            "#   " + ", ".join(f"{r['statistic']} = {r['fit']:.3g} (z {r['z']:+.1f})" for r in a["best"]["statistics"])
        )
    h.append(
        "# Drag factors fitted on 2.2 um beads with 1-3 cells are applied unchanged to other designs: an assumption."
    )
    path.parent.mkdir(parents=True, exist_ok=True)
    text = "\n".join(h) + "\n" + body.lstrip("\n") + "\n"
    for base_name in ("motion_study_fig3", "population_fig3"):
        text = text.replace(f'name = "{base_name}"', f'name = "{name}"', 1)
    what = "seen through the paper's microscope" if observed else "experiments"
    for base_desc in (
        "2.2 um beads, 1-3 bacteria each, unbounded fluid, 20 C, 1 cP",
        "2.2 um beads, 1-3 bacteria each, open fluid, uniform around a 110 um view; 40 s",
    ):
        text = text.replace(
            f'description = "{base_desc}"',
            f'description = "calibrated against the paper\'s Fig. 3-4 {what}: 2.2 um beads, 1-3 bacteria, open fluid"',
            1,
        )
    path.write_text(text)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fit", type=Path, default=Path("paper_fit"))
    ap.add_argument("--printed", type=Path, default=Path("docs/reproduction"))
    ap.add_argument("--calibrated", type=Path, default=Path("reproduction_calibrated"))
    ap.add_argument("--write-preset", type=Path, default=None, help="write the preset file from --fit, then stop")
    ap.add_argument("--also", type=Path, default=None, help="with --write-preset: the three-number fit's folder")
    ap.add_argument("--no-figures", action="store_true", help="the posterior and reachable tables only")
    a = ap.parse_args()
    if a.write_preset:
        write_preset(a.fit, a.write_preset, a.also)
        print(f"wrote {a.write_preset}")
        return
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        lines = ["## Posterior", "", *posterior_tables(a.fit), "", "## Reachable region", ""]
        lines += reachable_tables(a.fit)
        if not a.no_figures:
            lines += ["", "## Figures, as printed and calibrated", "", *figure_tables(a.printed, a.calibrated)]
    print("\n".join(lines))


if __name__ == "__main__":
    main()
