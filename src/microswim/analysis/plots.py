"""PNG plots of the analysis results (matplotlib, imported lazily).

Figures are built with ``matplotlib.figure.Figure`` and written with the Agg
canvas, so nothing touches pyplot's global state or needs a display. Each
function takes the tables the measures return and a path; lengths in um,
times in s.
"""

from __future__ import annotations

import numpy as np

from .msd import prw_msd


def _figure(**kw):
    # lazy: matplotlib costs 0.33 s at import (measured), and only a run that writes plots needs it
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(**kw)
    FigureCanvasAgg(fig)
    return fig


def _save(fig, path):
    fig.savefig(path, dpi=100)
    return path


def plot_trajectories(tracks, path, *, max_tracks=10, title=None):
    """3D trajectories (left) and their xy projections (right) of up to ``max_tracks`` tracks of
    a canonical tracks table (um), in table order, each start marked; ``title`` above both
    (:func:`microswim.plots.plot_trajectories` draws a result file's bodies with it)."""
    fig = _figure(figsize=(10, 4.5))
    ax3 = fig.add_subplot(1, 2, 1, projection="3d" if "z" in tracks else None)
    ax2 = fig.add_subplot(1, 2, 2)
    for k, (_, g) in enumerate(tracks.groupby("particle", sort=False)):
        if k >= max_tracks:
            break
        if "z" in tracks:
            ax3.plot(g["x"], g["y"], g["z"], lw=0.8, color=f"C{k % 10}")
        ax2.plot(g["x"], g["y"], lw=0.8, color=f"C{k % 10}")
        ax2.plot(g["x"].iloc[:1], g["y"].iloc[:1], "o", ms=3, color=f"C{k % 10}")
    ax3.set_xlabel("x (um)")
    ax3.set_ylabel("y (um)")
    if "z" in tracks:
        ax3.set_zlabel("z (um)")
    ax2.set(xlabel="x (um)", ylabel="y (um)", title="xy projection")
    ax2.set_aspect("equal", adjustable="datalim")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return _save(fig, path)


def plot_msd(emsd, path, *, prw=None, ballistic=None, diffusive=None, dims=3):
    """Ensemble MSD on log-log axes with the fitted curves (fits from
    :mod:`microswim.analysis.msd`; any may be None)."""
    fig = _figure(figsize=(5.5, 4.5))
    ax = fig.add_subplot()
    t, y = emsd["lag_s"].to_numpy(), emsd["msd_um2"].to_numpy()
    ax.loglog(t, y, "k.", ms=3, label="ensemble MSD")
    if prw is not None and np.isfinite(prw.tau):
        ax.loglog(t, prw_msd(t, prw.v, prw.tau), "C0-", label=f"PRW: tau_R = {prw.tau:.3g} s")
    if ballistic is not None and np.isfinite(ballistic.v):
        tb = t[t <= ballistic.lag_max_s]
        ax.loglog(tb, ballistic.v**2 * tb**2 + ballistic.c, "C1--", label=f"ballistic: v = {ballistic.v:.3g} um/s")
    if diffusive is not None and np.isfinite(diffusive.D):
        td = t[t >= diffusive.lag_min_s]
        ax.loglog(
            td, 2 * dims * diffusive.D * td + diffusive.c, "C2--", label=f"diffusive: D = {diffusive.D:.3g} um^2/s"
        )
        ax.axvspan(diffusive.lag_min_s, diffusive.lag_max_s, color="C2", alpha=0.1)
    ax.set(xlabel="lag (s)", ylabel="MSD (um^2)")
    ax.legend(fontsize=8)
    return _save(fig, path)


def plot_histogram(values, path, *, xlabel, bins=18, range_=None):
    """Probability density histogram of ``values`` (e.g. reorientation
    angles in degrees, range (0, 180), or speeds in um/s)."""
    fig = _figure(figsize=(5, 4))
    ax = fig.add_subplot()
    v = np.asarray(values, dtype=np.float64)
    v = v[np.isfinite(v)]
    if len(v):
        ax.hist(v, bins=bins, range=range_, density=True, color="C0", alpha=0.7)
    ax.set(xlabel=xlabel, ylabel="probability density", title=f"n = {len(v)}")
    return _save(fig, path)


def plot_cmc(cmc_table, path, *, steady=None):
    """CMC(t) (scale [-0.5, 0.5]) with the steady-state window shaded and its
    mean +- standard deviation band."""
    fig = _figure(figsize=(6, 4))
    ax = fig.add_subplot()
    t = cmc_table["t_s"].to_numpy()
    ax.plot(t, cmc_table["cmc"], "k-", lw=1)
    if steady is not None and np.isfinite(steady.t_start_s):
        ax.axvspan(steady.t_start_s, t.max(), color="gold", alpha=0.3, label="steady state")
        ax.fill_between(
            [steady.t_start_s, t.max()],
            steady.value - steady.std,
            steady.value + steady.std,
            color="C3",
            alpha=0.3,
            label=f"CMC = {steady.value:.3g} +- {steady.std:.2g} (s.d.)",
        )
        ax.legend(fontsize=8)
    ax.set(xlabel="t (s)", ylabel="CMC (scale -0.5..0.5)")
    return _save(fig, path)


def plot_activity(t, activity, bacterium_body, path, *, max_bodies=8):
    """Kinase activity traces, one panel per swimmer (up to ``max_bodies``)."""
    bodies = np.unique(bacterium_body)[:max_bodies]
    fig = _figure(figsize=(7, 1.4 * len(bodies) + 0.6))
    for k, b in enumerate(bodies):
        ax = fig.add_subplot(len(bodies), 1, k + 1)
        ax.plot(t, np.asarray(activity)[:, np.asarray(bacterium_body) == b], lw=0.8)
        ax.set_ylabel(f"a, body {b}", fontsize=8)
    ax.set_xlabel("t (s)")
    return _save(fig, path)


def plot_reversal_bias(binned, path):
    """Relative reversing rate bias against mean speed (paper Figure 5c)."""
    fig = _figure(figsize=(5, 4))
    ax = fig.add_subplot()
    ax.errorbar(binned["speed_um_s"], binned["reversal_bias"], binned["reversal_bias_err"], fmt="o")
    ax.set(xlabel="mean speed (um/s)", ylabel="relative reversing rate bias")
    return _save(fig, path)
