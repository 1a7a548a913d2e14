"""Plots of a finished sweep: every observable against every axis.

Each point of a plot is the mean over the replicates of a grid point (runs with status
"ok" and a finite value); its error bar is the sample standard deviation over those
replicates (s.d., ddof = 1; none with a single replicate). With more than one axis the
other axes' values (of the axes not zipped with the plotted one) label one line each; with
more than :data:`MAX_LINES` combinations the plot pools them (mean and s.d. over all runs
at that value) and says so. An axis spanning two decades or more of positive values, or
a ``log = true`` range, is drawn on a log scale; an axis of non-numbers is categorical.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pandas as pd

from ..base.paths import field_unit
from ..config import ScenarioError, scenario_from_dict
from ..posterior.bands import band_note, draw_band, predictive_summary
from .observables import units
from .spec import SweepError

__all__ = ["plot_sweep", "plot_bands", "MAX_LINES", "ERROR_BARS"]

MAX_LINES = 6
#: what the error bars show
ERROR_BARS = "s.d. over replicates"


def _label(path: str, unit: str | None = None) -> str:
    return path if not unit or unit == "1" else f"{path} ({unit})"


def _axis_units(plan: dict) -> dict[str, str | None]:
    """The unit of each sweep axis, from the base scenario's field descriptions (none if unknown)."""
    try:
        base = scenario_from_dict(plan["base"])
    except (KeyError, ScenarioError):
        return {}
    return {x: field_unit(base, x) for x in plan["axes"]}


def _safe(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name).replace(".", "_")


def _numeric(col: pd.Series) -> bool:
    return pd.api.types.is_numeric_dtype(col) and not pd.api.types.is_bool_dtype(col)


def _stats(df: pd.DataFrame, x: str, obs: str) -> pd.DataFrame:
    g = df.groupby(x, sort=True)[obs]
    return pd.DataFrame({"mean": g.mean(), "sd": g.std(ddof=1), "n": g.count()}).reset_index()


def _axes_labels(ax, col: pd.Series, info: dict, numeric: bool, xlabel: str, ylabel: str) -> None:
    """A log x scale for a ``log = true`` axis or one spanning two decades of positive values; labels."""
    vals = pd.to_numeric(col, errors="coerce") if numeric else None
    if numeric and (info.get("log") or (vals.min() > 0 and vals.max() / vals.min() >= 100)):
        ax.set_xscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)


def _errorbars(ax, st: pd.DataFrame, x: str, label: str | None, numeric: bool) -> None:
    xs = st[x].to_numpy() if numeric else np.arange(len(st))
    ax.errorbar(xs, st["mean"], yerr=st["sd"].fillna(0.0), marker="o", capsize=3, label=label)
    if not numeric:
        ax.set_xticks(xs, [str(v) for v in st[x]], rotation=30, ha="right")


def read_sweep_dir(out_dir: str | Path) -> tuple[dict, pd.DataFrame]:
    """The plan (``sweep.json``) and results table (``results.parquet``) of a sweep directory."""
    out = Path(out_dir)
    try:
        plan = json.loads((out / "sweep.json").read_text())
        df = pd.read_parquet(out / "results.parquet")
    except FileNotFoundError as e:
        raise SweepError(
            f"{out} is not a sweep directory (missing {Path(e.filename).name}); "
            f"run 'microswim sweep SWEEP.toml -o {out}' first"
        ) from None
    return plan, df


def _band_note(plan: dict) -> str:
    post = plan["posterior"]
    return band_note(post["draws"], post["median_replicates"])


def plot_bands(out_dir: str | Path, plot_dir: str | Path | None = None) -> list[Path]:
    """The plots of a posterior sweep (:mod:`.posterior`): ``<observable>__vs__<axis>.png`` with
    :func:`~microswim.posterior.bands.draw_band` for every observable and axis, one line per
    combination of the other axes (the first :data:`MAX_LINES`, said in the title when there are
    more)."""
    plt = _pyplot()
    plan, df = read_sweep_dir(out_dir)
    dest = Path(plot_dir) if plot_dir is not None else Path(out_dir) / "plots"
    dest.mkdir(parents=True, exist_ok=True)
    if not (df["status"] == "ok").any():
        raise SweepError(f"no run of the sweep in {out_dir} finished ok; nothing to plot")
    axes, obs_units, axis_units = plan["axes"], units(plan["observables"]), _axis_units(plan)
    summary = predictive_summary(df, list(axes), plan["observables"])
    paths = []
    for obs in plan["observables"]:
        rows = summary[summary["observable"] == obs]
        for x, info in axes.items():
            others = [a for a, i in axes.items() if i["group"] != info["group"]]
            groups = list(rows.groupby(others, sort=True)) if others else [((), rows)]
            fig, ax = plt.subplots(figsize=(5.5, 4), constrained_layout=True)
            numeric = _numeric(df[x])
            for key, sub in groups[:MAX_LINES]:
                key = key if isinstance(key, tuple) else (key,)
                label = ", ".join(f"{a.split('.')[-1]} = {v}" for a, v in zip(others, key)) or None
                sub = sub.sort_values(x)
                draw_band(ax, sub[x].tolist(), sub, numeric, label)
            if others:
                ax.legend(fontsize=7)
            _axes_labels(ax, df[x], info, numeric, _label(x, axis_units.get(x)), _label(obs, obs_units[obs]))
            more = f"; first {MAX_LINES} of {len(groups)} lines" if len(groups) > MAX_LINES else ""
            ax.set_title(f"{plan['name']}: {obs}\n{_band_note(plan)}{more}", fontsize=7)
            path = dest / f"{_safe(obs)}__vs__{_safe(x)}.png"
            fig.savefig(path, dpi=110)
            plt.close(fig)
            paths.append(path)
    return paths


def _pyplot():
    import matplotlib  # lazy: matplotlib costs 0.33 s at import (measured); only plotting needs it

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_sweep(out_dir: str | Path, plot_dir: str | Path | None = None) -> list[Path]:
    """Draw ``<observable>__vs__<axis>.png`` for every observable and axis of a sweep (of a
    posterior sweep: :func:`plot_bands`).

    Parameters
    ----------
    out_dir : a sweep's output directory (``sweep.json``, ``results.parquet``).
    plot_dir : where to write the PNGs (default ``out_dir/plots``).

    Returns the paths written. Raises :class:`SweepError` if the directory holds no sweep or
    no run finished ok.
    """
    plan, df = read_sweep_dir(out_dir)
    if "posterior" in plan:
        return plot_bands(out_dir, plot_dir)
    plt = _pyplot()
    dest = Path(plot_dir) if plot_dir is not None else Path(out_dir) / "plots"
    dest.mkdir(parents=True, exist_ok=True)
    ok = df[df["status"] == "ok"]
    if ok.empty:
        raise SweepError(f"no run of the sweep in {out_dir} finished ok; nothing to plot")
    axes = plan["axes"]
    obs_units = units(plan["observables"])
    axis_units = _axis_units(plan)
    n_rep = int(df["replicate"].max()) + 1
    paths = []
    for obs in plan["observables"]:
        for x, info in axes.items():
            others = [a for a, i in axes.items() if i["group"] != info["group"]]
            data = ok[[x, *others, obs]].dropna(subset=[obs])
            numeric = _numeric(df[x])
            fig, ax = plt.subplots(figsize=(5.5, 4), constrained_layout=True)
            pooled = bool(others) and data[others].drop_duplicates().shape[0] > MAX_LINES
            if pooled or not others:
                _errorbars(ax, _stats(data, x, obs), x, None, numeric)
            else:
                for key, sub in data.groupby(others, sort=True):
                    key = key if isinstance(key, tuple) else (key,)
                    label = ", ".join(
                        f"{a} = {v:g}" if isinstance(v, float) else f"{a} = {v}" for a, v in zip(others, key)
                    )
                    _errorbars(ax, _stats(sub, x, obs), x, label, numeric)
                ax.legend(fontsize=7)
            _axes_labels(ax, df[x], info, numeric, _label(x, axis_units.get(x)), _label(obs, obs_units[obs]))
            note = f"mean +- {ERROR_BARS} (n <= {n_rep})"
            if pooled:
                note += f"; pooled over {', '.join(others)}"
            ax.set_title(f"{plan['name']}: {obs}\n{note}", fontsize=8)
            if obs.startswith("cmc"):
                ax.axhline(0.0, color="0.7", lw=0.8, zorder=0)
            path = dest / f"{_safe(obs)}__vs__{_safe(x)}.png"
            fig.savefig(path, dpi=110)
            plt.close(fig)
            paths.append(path)
    return paths
