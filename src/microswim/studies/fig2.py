"""Figure 2: chemotaxis of free E. coli in the channel (paper 2.2, Figure 2b-d).

Setup: free E. coli (run 20 um/s, no motion while tumbling, tumble angles 68 +- 36 deg,
rotational diffusion 0.062 rad^2/s; docs/model.md, "Chosen values") in the 500 x 500 x 250 um
channel with L(x) = g x (L = 0 at x = 0), g from 0.001 to 10 mM/mm; x walls hold a cell for
3 s while it swims along them; y, z walls reflect; dt = 10 ms (switching rates <= 3 /s, so
k dt <= 0.03), positions every 1 s; cells start uniformly at random, adapted.

Measures (microswim.analysis): CMC(t) = mean_i (x_i - x0) / w (scale -0.5..0.5) and its
steady state (analysis.steady_state, the paper's Figure 2d shading); Figure 2c is the steady
CMC against g, with the steady window's standard error (where no window passes the test: the
last frame's CMC and its sampling error over cells, common.cmc_sem).
"""

from __future__ import annotations

import numpy as np

from . import common
from .report import fmt, gradient_rows

NAME = "fig2"
TITLE = "Free E. coli: steady-state CMC against the L-aspartate gradient"
KEYS = (
    "gradient_mM_mm",
    "cmc",
    "cmc_err",
    "cmc_steady_t_start_s",
    "best_gradient_mM_mm",
    "plateau_from_mM_mm",
    "cmc_at_0p1",
)

DT_S, RECORD_S = 0.01, 1.0


def _point(item):
    g, cells, dur, seed = item
    d = common.scenario(
        "free_ecoli_channel",
        duration=dur,
        dt=DT_S,
        record_interval=RECORD_S,
        seed=seed,
        environment=common.channel(g),
        free_bacteria=[{"count": cells}],
    )
    ds = common.simulate_dict(d)
    r = common.channel_result(ds, snapshots_s=[dur])
    r["y_final"] = ds["position"].values[-1, :, 1].copy()
    return r


def run(ctx: common.Context) -> dict:
    """Simulate, analyse and draw this figure (module doc); return its numbers."""
    gs = ctx.pick(common.GRADIENTS_FULL, common.GRADIENTS_QUICK)
    cells, dur = ctx.pick(2000, 300), ctx.pick(600.0, 150.0)
    ctx.sizes.update(
        gradients_mM_mm=list(gs),
        cells=cells,
        duration_s=dur,
        dt_s=DT_S,
        record_interval_s=RECORD_S,
        run_speed_um_s=20.0,
        L_low_mM=common.L_LOW_MM,
    )
    res = ctx.map(_point, [(g, cells, dur, s) for g, s in zip(gs, ctx.seeds(len(gs)))])
    cmc = [common.cmc_value(r) for r in res]
    err = [float(r["cmc_steady_err"]) if np.isfinite(r["cmc_steady"]) else r["cmc_final_sem"] for r in res]
    k01 = int(np.argmin(np.abs(np.log(np.asarray(gs) / common.DEFAULT_GRADIENT))))
    r01 = res[k01]

    fig = common.figure(3, size=(4.2, 3.5))
    ax = fig.add_subplot(1, 3, 1)
    xs = np.linspace(0, common.CHANNEL_WIDTH, 50)
    ax.imshow(
        np.tile(gs[k01] * 1e-3 * xs, (2, 1)),
        extent=(0, 500, 0, 500),
        origin="lower",
        cmap="YlOrRd",
        aspect="auto",
        alpha=0.6,
    )
    ax.plot(r01["x_snapshots"][dur], r01["y_final"], "k.", ms=1)
    common.label(ax, "b", f"steady distribution, {gs[k01]:g} mM/mm")
    ax.set_xlabel("x (um), attractant increases ->")
    ax.set_ylabel("y (um)")
    ax = fig.add_subplot(1, 3, 2)
    ax.errorbar(gs, cmc, yerr=err, fmt="o-", capsize=3)
    ax.set_xscale("log")
    common.label(ax, "c", "chemotaxis response")
    ax.set_xlabel("gradient (mM/mm)")
    ax.set_ylabel("steady CMC (-0.5..0.5)")
    ax = fig.add_subplot(1, 3, 3)
    ax.plot(r01["t_s"], r01["cmc"], "k-", lw=1)
    t0 = r01["cmc_steady_t_start_s"]
    if np.isfinite(t0):
        ax.axvspan(t0, r01["t_s"][-1], color="yellow", alpha=0.4, label="steady state")
        ax.legend(fontsize=7)
    common.label(ax, "d", f"CMC(t), {gs[k01]:g} mM/mm")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("CMC")
    common.save(fig, ctx)
    best = int(np.nanargmax(cmc))
    return {
        "gradient_mM_mm": list(gs),
        "cmc": cmc,
        "cmc_err": err,
        "cmc_steady_t_start_s": [r["cmc_steady_t_start_s"] for r in res],
        "best_gradient_mM_mm": gs[best],
        "cmc_at_0p1": cmc[k01],
        "plateau_from_mM_mm": common.plateau_start(gs, cmc, err),
        "cmc_t_s": r01["t_s"],
        "cmc_t_at_0p1": r01["cmc"],
    }


def report(s: dict) -> list:
    """(rows, notes) for REPORT.md: each number beside the paper\'s, verdict, why."""

    g, c = s["gradient_mM_mm"], s["cmc"]
    lo = [x for x, gg in zip(c, g) if gg <= 0.011]
    rows = [
        ("steady CMC at 0.1 mM/mm", fmt(s["cmc_at_0p1"], 3), "(value not printed)", "(value not printed)", "-"),
        *gradient_rows(s, "rises, best near 0.1 mM/mm, falls", "same shape"),
        ("K_R = K_B (1/s)", "0.008 (the paper's fitted value, used as is)", "0.008", "-", "-"),
    ]
    starts = ", ".join(fmt(t, 0) for t in s["cmc_steady_t_start_s"])
    notes = (
        f"Free cells settle within minutes (steady windows start at {starts} s; n/a: no "
        "window passed the slope test, and the last frame's CMC is used). The response is weak "
        f"at the smallest gradients ({', '.join(fmt(x, 3) for x in lo)} at <= 0.01 mM/mm), "
        "where L stays far below K_i = 18.2 uM and the relative gradient is g / K_i. From "
        "~0.1 mM/mm on our profile is a plateau more than a peak: with L = g x and "
        "K_i << L << K_a the receptors sense d ln L / dx = 1/x, which does not depend on g, "
        "until L approaches K_a = 3 mM (10 mM/mm reaches 5 mM at the far wall) and the "
        "receptors saturate, so the CMC falls a little at the largest gradients. A sharper "
        "peak near 0.1 mM/mm, as in the paper, would need a concentration offset L_low or "
        "K_i/K_a shifts that the paper does not print; we fitted nothing."
    )
    return rows, notes
