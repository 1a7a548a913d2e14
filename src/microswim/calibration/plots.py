"""Plots of a calibration (matplotlib's Agg canvas, no pyplot state):

``posterior_marginals.png``  each parameter's weighted posterior per generation (the last in
                             bold), its 90% interval, the prior's range, the best point (and the
                             true value in a recovery study);
``posterior_pairs.png``      the last generation's particles, parameter against parameter;
``predictive.png``           every statistic of the targets against the posterior predictive, in
                             units of the target's uncertainty (z = (simulated - target) / error);
``fit_overlay.png``          MSD curves and reorientation-angle histograms of the data and of the
                             best-fit runs (and the predictive runs) overlaid.
"""

from __future__ import annotations

import numpy as np

from ..analysis.plots import _figure, _save
from .model import z_scores

__all__ = ["write_plots"]


def _short(path: str) -> str:
    return path.split(".")[-1]


def plot_marginals(cal, post, history, path, truths=None, summary=None):
    names = cal.names
    units = cal.units()
    fig = _figure(figsize=(3.6 * len(names), 3.2), layout="constrained")
    for i, p in enumerate(names):
        ax = fig.add_subplot(1, len(names), i + 1)
        lo, hi = cal.priors[p].search_range()
        bins = np.linspace(lo, hi, 31)
        gens = history or []
        for k, g in enumerate(gens[:-1]):
            ax.hist(
                g[p],
                bins=bins,
                weights=g["weight"],
                density=True,
                histtype="step",
                color=str(0.85 - 0.5 * k / max(len(gens), 1)),
                lw=0.8,
            )
        ax.hist(
            post[p],
            bins=bins,
            weights=post["weight"],
            density=True,
            histtype="stepfilled",
            alpha=0.5,
            color="C0",
            label=f"generation {int(post['generation'].iloc[0]) + 1}",
        )
        if summary is not None:
            e = summary["parameters"][p]
            ax.axvspan(e["q05"], e["q95"], color="C0", alpha=0.12, label="90% interval")
            ax.axvline(e["best"], color="C3", lw=1.2, label="best")
        if truths and p in truths:
            ax.axvline(truths[p], color="k", ls="--", lw=1.2, label="true")
        ax.set_xlim(lo, hi)
        ax.set_xlabel(f"{_short(p)} ({units[p] or '1'})")
        ax.set_yticks([])
        if i == 0:
            ax.legend(fontsize=7, loc="upper right")
    fig.suptitle(f"{cal.spec.name}: posterior marginals (prior range on the x axis)", fontsize=10)
    return _save(fig, path)


def plot_pairs(cal, post, path, truths=None):
    names = cal.names
    n = len(names)
    units = cal.units()
    fig = _figure(figsize=(2.6 * n, 2.6 * n), layout="constrained")
    w = post["weight"].to_numpy()
    size = 4 + 60 * w / w.max()
    for i, a in enumerate(names):
        for j, b in enumerate(names):
            ax = fig.add_subplot(n, n, i * n + j + 1)
            if i == j:
                ax.hist(post[a], bins=25, weights=w, color="C0", alpha=0.6)
                ax.set_yticks([])
            else:
                ax.scatter(post[b], post[a], s=size, alpha=0.4, color="C0", lw=0)
                if truths and a in truths and b in truths:
                    ax.plot(truths[b], truths[a], "k+", ms=12, mew=2)
            if i == n - 1:
                ax.set_xlabel(f"{_short(b)} ({units[b] or '1'})", fontsize=8)
            if j == 0 and i != j:
                ax.set_ylabel(f"{_short(a)} ({units[a] or '1'})", fontsize=8)
            ax.tick_params(labelsize=7)
    fig.suptitle(f"{cal.spec.name}: posterior particles (size: weight)", fontsize=10)
    return _save(fig, path)


def plot_predictive(cal, best_runs, pred_runs, path):
    labels = cal.plan.labels()
    fig = _figure(figsize=(7, 0.32 * len(labels) + 1.6), layout="constrained")
    ax = fig.add_subplot(1, 1, 1)
    y = np.arange(len(labels))[::-1]
    ax.axvspan(-1, 1, color="0.85", label="target +- 1 error")
    ax.axvline(0, color="k", lw=0.8)
    for k, r in enumerate(pred_runs):
        z = z_scores(r["stats"], cal.target, cal.sigma)
        ax.plot(
            np.clip(z, -10, 10), y, "o", color="C0", ms=3, alpha=0.5, label="posterior predictive" if k == 0 else None
        )
    for k, r in enumerate(best_runs):
        z = z_scores(r["stats"], cal.target, cal.sigma)
        ax.plot(np.clip(z, -10, 10), y, "D", color="C3", ms=4, alpha=0.8, label="best point" if k == 0 else None)
    ax.set_yticks(y, labels, fontsize=7)
    ax.set_xlim(-10.5, 10.5)
    ax.set_xlabel("z = (simulated - target) / target error (clipped to +-10)")
    ax.legend(fontsize=7, loc="lower right")
    ax.set_title(f"{cal.spec.name}: statistics against the targets", fontsize=10)
    return _save(fig, path)


def plot_overlay(cal, best_runs, pred_runs, path):
    fig = _figure(figsize=(10, 4), layout="constrained")
    ax1, ax2 = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    ts = cal.data
    if ts is not None and ts.S is not None:
        ax1.loglog(*cal.plan.ensemble_msd(ts, np.ones(ts.n))[:2], "k", lw=2, label="data")
    for k, r in enumerate(pred_runs):
        if "msd" in r:
            ax1.loglog(*r["msd"], color="C0", lw=0.6, alpha=0.4, label="posterior predictive" if k == 0 else None)
    for k, r in enumerate(best_runs):
        if "msd" in r:
            ax1.loglog(*r["msd"], color="C3", lw=1, alpha=0.8, label="best point" if k == 0 else None)
    ax1.set_xlabel("lag (s)")
    ax1.set_ylabel("MSD (um^2)")
    if ax1.get_legend_handles_labels()[0]:
        ax1.legend(fontsize=7)
    bins = np.linspace(0, 180, cal.plan.angle_bins + 1)
    # the reorientation angles, or the turning angles when only they are fitted (e.g. 2D tracks)
    only_turns = "turning" in cal.plan.measures and "tumbles" not in cal.plan.measures
    key = "turns" if only_turns else "angles"
    if ts is not None and getattr(ts, key, None):
        a = np.concatenate(getattr(ts, key))
        ax2.hist(a, bins=bins, density=True, color="0.6", label=f"data ({len(a)})")
    best = [r[key] for r in best_runs if key in r and len(r[key])]
    if best:
        a = np.concatenate(best)
        ax2.hist(a, bins=bins, density=True, histtype="step", color="C3", lw=2, label=f"best point ({len(a)})")
    pred = [r[key] for r in pred_runs if key in r and len(r[key])]
    if pred:
        a = np.concatenate(pred)
        ax2.hist(a, bins=bins, density=True, histtype="step", color="C0", lw=1, label="posterior predictive")
    ax2.set_xlabel("turning angle (deg)" if only_turns else "reorientation angle (deg)")
    ax2.set_ylabel("density (1/deg)")
    if ax2.get_legend_handles_labels()[0]:
        ax2.legend(fontsize=7)
    else:
        msg = "no turning angles" if only_turns else "no reorientations detected"
        ax2.text(0.5, 0.5, msg, ha="center", transform=ax2.transAxes)
    fig.suptitle(f"{cal.spec.name}: data and fit", fontsize=10)
    return _save(fig, path)


def write_plots(cal, out, post, best_runs, pred_runs, summary, history=None, truths=None):
    """Write the plots of the module docstring into ``out``; returns their paths."""
    paths = []
    if post is not None:
        paths.append(plot_marginals(cal, post, history, out / "posterior_marginals.png", truths, summary))
        if len(cal.names) > 1:
            paths.append(plot_pairs(cal, post, out / "posterior_pairs.png", truths))
    paths.append(plot_predictive(cal, best_runs, pred_runs, out / "predictive.png"))
    paths.append(plot_overlay(cal, best_runs, pred_runs, out / "fit_overlay.png"))
    return paths
