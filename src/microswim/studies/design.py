"""The design studies of Figure 7 (paper 2.5): microswimmers in the channel, one
simulation per design point, CMC of the final distribution and mean speed.

Default design (paper, Figure 7 caption): 3 um beads with "around 5" bacteria (here drawn
uniformly from 4-6 per bead), 0.1 mM/mm. Each point: ``count`` beads starting uniformly at
random, dt = 2 ms, positions every 0.2 s, 8 min (the swarms of Figure 5 settle after ~4 min).

Measures: the CMC of the final distribution (the paper's "evaluated on the final
distribution"): the steady-state value of analysis.steady_state when the run settles, else
the last frame's, with the sampling error over agents (common.cmc_sem); the speed: mean
chord speed over 0.2 s (analysis "speed") of the beads while free, before trapping.
"""

from __future__ import annotations

import numpy as np

from . import common

DT_S, RECORD_S = 0.002, 0.2
AROUND_FIVE = [4, 6]


def _point(item):
    radius_um, bacteria, gradient, count, dur, seed = item
    d = common.scenario("design_point", duration=dur, dt=DT_S, record_interval=RECORD_S,
                        seed=seed, environment=common.channel(gradient),
                        microswimmers=[common.beads(count, radius_um, bacteria)])
    r = common.channel_result(common.simulate_dict(d))
    return {"cmc": common.cmc_value(r), "cmc_err": r["cmc_final_sem"],
            "steady": bool(np.isfinite(r["cmc_steady"])), "speed_um_s": r["speed_um_s"],
            "trapped_final": r["trapped_final"], "t_s": r["t_s"][::5], "cmc_t": r["cmc"][::5]}


def sweep(ctx: common.Context, designs, *, count_full=150, count_quick=30, dur_quick=40.0):
    """Run the design points ``designs`` = [(radius um, bacteria, gradient mM/mm), ...];
    return one dict per point (:func:`_point`), plus the sizes in ``ctx.sizes``."""
    count, dur = ctx.pick(count_full, count_quick), ctx.pick(480.0, dur_quick)
    ctx.sizes.update(beads_per_point=count, duration_s=dur, dt_s=DT_S,
                     record_interval_s=RECORD_S)
    nb = [np.mean(b) for _, b, _ in designs]
    items = [(r, b, g, count, dur, s) for (r, b, g), s in zip(designs, ctx.seeds(len(designs)))]
    return ctx.map(_point, items, cost=nb)


def numbers(points, key: str, values) -> dict:
    """The summary lists of a design study: ``key`` values, cmc, cmc_err, speed_um_s, ..."""
    get = lambda k: [p[k] for p in points]  # noqa: E731
    return {key: list(values), "cmc": get("cmc"), "cmc_err": get("cmc_err"),
            "speed_um_s": get("speed_um_s"), "steady": get("steady"),
            "trapped_final": get("trapped_final")}


def plot(ctx, s: dict, points, key: str, xlabel: str, letter: str, *, logx=False, speed=True):
    """CMC (left axis) and, with ``speed``, speed (right axis) against the design parameter;
    CMC(t) of every point beside it."""
    fig = common.figure(2, size=(4.4, 3.5))
    ax = fig.add_subplot(1, 2, 1)
    x = s[key]
    ax.errorbar(x, s["cmc"], yerr=s["cmc_err"], fmt="o-", color="tab:blue", capsize=3)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("CMC of the final distribution", color="tab:blue")
    if logx:
        ax.set_xscale("log")
    if speed:
        ax2 = ax.twinx()
        ax2.plot(x, s["speed_um_s"], "s--", color="tab:red")
        ax2.set_ylabel("mean speed (um/s)", color="tab:red")
        ax2.set_ylim(0, 1.2 * np.nanmax(s["speed_um_s"]))
    common.label(ax, letter, "chemotaxis" + (" and motility" if speed else ""))
    ax = fig.add_subplot(1, 2, 2)
    for v, p in zip(x, points):
        ax.plot(p["t_s"], p["cmc_t"], lw=1, label=f"{v:g}")
    ax.legend(fontsize=6, title=xlabel.split(" (")[0], title_fontsize=7)
    common.label(ax, "", "CMC(t) of every point")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("CMC")
    common.save(fig, ctx)
