"""Posterior-predictive numbers of a run over a posterior's draws (a sweep's,
:mod:`microswim.sweep.posterior`; a reproduction's, :mod:`microswim.studies.posterior`), as pure
functions of its results table, and their drawing as bands (:func:`draw_band`).

The table has one row per run: ``point`` (the design point), ``kind`` ("draw" or "median"),
``draw``, ``replicate``, ``status`` ("ok" counts) and one column per observable.

Per design point and observable (:func:`predictive_summary`), over the ``n`` draws that finished
with a finite value:

* ``mean`` (with ``mean_se`` = sd / sqrt(n), the Monte Carlo error of the mean), ``median``,
  ``q05`` and ``q95`` (numpy's linear quantiles: the 90% band), ``sd`` (ddof = 1);
* the two sources of that spread, set apart: ``sd_noise``, the s.d. over the ``n_median`` runs at
  the posterior median on their own seeds (the simulation noise at a fixed parameter), and
  ``sd_param`` = sqrt(max(sd^2 - sd_noise^2, 0)), the part the parameters' uncertainty adds
  (the variance over draws is the mean noise variance plus the variance of the mean over the
  parameters; the noise at the median stands for the mean noise). ``noise_share`` = sd_noise^2 /
  sd^2 (capped at 1) says which dominates: near 1, more simulation (beads, duration, replicates)
  narrows the band; near 0, only more data (a narrower posterior) does. With ``n_median`` runs the
  noise variance is itself uncertain (its relative s.e. is about sqrt(2 / (n_median - 1))).

Paired differences (:func:`paired_difference`) between points A and B over the draws both
finished: ``diff_d`` = y_A,d - y_B,d (same parameters, same seed), its mean, median and 90% band,
``p_a_gt_b`` = the fraction of draws with A above B (ties count one half; its binomial s.e. is
``p_se``), ``sd_paired`` beside ``sd_unpaired`` = sqrt(sd_A^2 + sd_B^2), what the difference's
s.d. would be with independent draws and seeds, and ``sd_noise``, the s.d. of the difference over
the median runs. ``p_a_gt_b`` counts simulated experiments, each with its own parameters and
seed: where the noise is a large part of the spread it is pulled towards 1/2 even when the
expected values differ at every parameter.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pandas as pd

__all__ = [
    "BAND",
    "MAX_PAIR_POINTS",
    "NOISE_Z",
    "band",
    "noise_split",
    "design_points",
    "draws_matrix",
    "predictive_summary",
    "paired_difference",
    "pairs_table",
    "draw_band",
    "band_note",
]

#: the band reported: the 5% and 95% quantiles over draws (a 90% band)
BAND = (0.05, 0.95)
#: the table of all pairs is made for at most this many design points (a sweep's, a figure's)
MAX_PAIR_POINTS = 12


def band(x) -> dict[str, float]:
    """Summary of values over draws (finite ones only): ``n``, ``mean``, ``mean_se``, ``median``,
    ``q05``, ``q95``, ``sd`` (NaN where there are too few values)."""
    x = np.asarray(x, dtype=np.float64)
    x = x[np.isfinite(x)]
    n = len(x)
    if n == 0:
        return {"n": 0, **dict.fromkeys(("mean", "mean_se", "median", "q05", "q95", "sd"), math.nan)}
    sd = float(np.std(x, ddof=1)) if n > 1 else math.nan
    q05, q50, q95 = np.quantile(x, [BAND[0], 0.5, BAND[1]])
    return {
        "n": n,
        "mean": float(x.mean()),
        "mean_se": sd / math.sqrt(n),
        "median": float(q50),
        "q05": float(q05),
        "q95": float(q95),
        "sd": sd,
    }


def noise_split(sd_total: float, sd_noise: float) -> tuple[float, float]:
    """``(sd_param, noise_share)`` from the s.d. over draws and the s.d. at the posterior median
    (module docstring); NaN where either is unknown."""
    if not (math.isfinite(sd_total) and math.isfinite(sd_noise)):
        return math.nan, math.nan
    if sd_total == 0:
        return 0.0, (math.nan if sd_noise == 0 else 1.0)
    return math.sqrt(max(sd_total**2 - sd_noise**2, 0.0)), min(sd_noise**2 / sd_total**2, 1.0)


def design_points(table: pd.DataFrame, axes: list[str]) -> pd.DataFrame:
    """One row per design point (index ``point``) with its axis values."""
    return table.groupby("point", sort=True)[list(axes)].first()


def draws_matrix(table: pd.DataFrame, observable: str, kind: str = "draw") -> pd.DataFrame:
    """(draws x points) values of ``observable`` over the runs of ``kind`` ("draw": rows are draw
    indices; "median": rows are the replicates at the posterior median); NaN where a run is
    missing, failed or gave no value."""
    key = "draw" if kind == "draw" else "replicate"
    rows = table[table["kind"] == kind]
    vals = rows[observable].where(rows["status"] == "ok")
    m = pd.DataFrame({key: rows[key].astype("int64"), "point": rows["point"], "v": vals})
    return m.pivot_table(index=key, columns="point", values="v", aggfunc="first", dropna=False).sort_index()


def _column(m: pd.DataFrame, point: int) -> np.ndarray:
    return m[point].to_numpy(dtype=np.float64) if point in m.columns else np.array([])


def predictive_summary(table: pd.DataFrame, axes: list[str], observables: list[str]) -> pd.DataFrame:
    """One row per design point and observable (module docstring): ``point``, the axes,
    ``observable``, ``n``, ``mean``, ``mean_se``, ``median``, ``q05``, ``q95``, ``sd``,
    ``n_median``, ``median_mean`` (mean of the runs at the posterior median), ``sd_noise``,
    ``sd_param``, ``noise_share``."""
    pts = design_points(table, axes)
    rows = []
    for obs in observables:
        draws, med = draws_matrix(table, obs, "draw"), draws_matrix(table, obs, "median")
        for point, ax in pts.iterrows():
            b, m = band(_column(draws, point)), band(_column(med, point))
            sd_param, share = noise_split(b["sd"], m["sd"])
            rows.append(
                {
                    "point": int(point),
                    **ax.to_dict(),
                    "observable": obs,
                    **b,
                    "n_median": m["n"],
                    "median_mean": m["mean"],
                    "sd_noise": m["sd"],
                    "sd_param": sd_param,
                    "noise_share": share,
                }
            )
    return pd.DataFrame(rows)


def _differences(m: pd.DataFrame, a: int, b: int) -> np.ndarray:
    x, y = _column(m, a), _column(m, b)
    if len(x) == 0 or len(y) == 0:
        return np.array([])
    d = x - y
    return d[np.isfinite(d)]


def paired_difference(table: pd.DataFrame, a: int, b: int, observable: str) -> dict:
    """The paired difference A - B of ``observable`` between design points ``a`` and ``b``
    (module docstring): ``n``, ``mean``, ``mean_se``, ``median``, ``q05``, ``q95``, ``sd_paired``,
    ``sd_unpaired``, ``p_a_gt_b``, ``p_se``, ``sd_noise``."""
    draws = draws_matrix(table, observable, "draw")
    d = _differences(draws, a, b)
    s = band(d)
    n = s.pop("n")
    sd_paired = s.pop("sd")
    p = float(np.mean(d > 0) + 0.5 * np.mean(d == 0)) if n else math.nan
    sd_a, sd_b = band(_column(draws, a))["sd"], band(_column(draws, b))["sd"]
    noise = band(_differences(draws_matrix(table, observable, "median"), a, b))["sd"]
    return {
        "a": int(a),
        "b": int(b),
        "observable": observable,
        "n": n,
        **s,
        "sd_paired": sd_paired,
        "sd_unpaired": math.sqrt(sd_a**2 + sd_b**2),
        "p_a_gt_b": p,
        "p_se": math.sqrt(p * (1 - p) / n) if n else math.nan,
        "sd_noise": noise,
    }


def pairs_table(table: pd.DataFrame, observables: list[str]) -> pd.DataFrame:
    """:func:`paired_difference` of every pair of design points a < b, for every observable."""
    points = sorted(int(p) for p in table["point"].unique())
    rows = [paired_difference(table, a, b, o) for o in observables for a, b in itertools.combinations(points, 2)]
    return pd.DataFrame(rows)


# ---------------------------------------------------------------------------------- drawing
#: the half-width of the noise bars at the posterior median, in noise s.d. (a normal's 90%)
NOISE_Z = 1.645


def draw_band(ax, x, rows: pd.DataFrame, numeric: bool, label: str | None = None) -> None:
    """On ``ax``, one line of a posterior sweep or study against ``x`` (one value per row of
    ``rows``, :func:`predictive_summary` records in x's order): the 90% band over draws (shaded),
    the median over draws (line) and the mean of the runs at the posterior median with +- NOISE_Z
    noise s.d. (bars: the simulation noise alone)."""
    xs = np.asarray(x, dtype=float) if numeric else np.arange(len(rows))
    lo, mid, hi = (rows[c].to_numpy(dtype=float) for c in ("q05", "median", "q95"))
    (line,) = ax.plot(xs, mid, "o-", ms=4, label=label)
    colour = line.get_color()
    if numeric and len(xs) > 1:
        ax.fill_between(xs, lo, hi, color=colour, alpha=0.2, lw=0)
    else:
        ax.errorbar(xs, mid, yerr=[mid - lo, hi - mid], fmt="none", ecolor=colour, alpha=0.4, lw=6)
    noise = NOISE_Z * rows["sd_noise"].fillna(0.0).to_numpy(dtype=float)
    ax.errorbar(xs, rows["median_mean"], yerr=noise, fmt="s", ms=3, color=colour, mfc="white", capsize=3, lw=1)
    if not numeric:
        ax.set_xticks(xs, [str(v) for v in x], rotation=30, ha="right")


def band_note(draws: int, replicates: int) -> str:
    """What :func:`draw_band` shows, for a title (two lines)."""
    return (
        f"line and shading: median and 90% band over {draws} posterior draws\n"
        f"squares: mean of {replicates} run(s) at the posterior median, +- {NOISE_Z} noise s.d."
    )
