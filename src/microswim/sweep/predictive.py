"""Posterior-predictive numbers of a posterior sweep (:mod:`.posterior`), as pure functions of its
results table, and the files they are written to.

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
import json
import math

import numpy as np
import pandas as pd

from ..base.files import write_tables, write_text
from .errors import SweepError

__all__ = [
    "BAND",
    "MAX_PAIR_POINTS",
    "band",
    "design_points",
    "draws_matrix",
    "predictive_summary",
    "paired_difference",
    "pairs_table",
    "select_point",
    "select_pair",
    "point_label",
    "summary_rows",
    "pair_rows",
    "p_matrix_rows",
    "predictive_markdown",
    "READING",
    "write_predictive",
]

#: the band reported: the 5% and 95% quantiles over draws (a 90% band)
BAND = (0.05, 0.95)
#: the table of all pairs is written for sweeps of at most this many design points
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


def _value_text(v) -> str:
    return f"{v:g}" if isinstance(v, float) else (json.dumps(v) if isinstance(v, (list, dict)) else str(v))


def point_label(axes_values: dict) -> str:
    """``path = value, ...`` of a design point (the last part of each path)."""
    return ", ".join(f"{k.split('.')[-1]} = {_value_text(v)}" for k, v in axes_values.items()) or "(the base)"


def _matches(value, text: str) -> bool:
    if str(value) == text:
        return True
    try:
        return math.isclose(float(value), float(text), rel_tol=1e-9, abs_tol=1e-12)
    except (TypeError, ValueError):
        return _value_text(value) == text


def _axis_of(key: str, axes: list[str]) -> str:
    hits = [a for a in axes if a == key or a.endswith("." + key)]
    if len(hits) != 1:
        what = "matches no axis" if not hits else f"matches {len(hits)} axes ({', '.join(hits)})"
        raise SweepError(f"--compare: {key!r} {what}; the axes are {', '.join(axes) or 'none'}")
    return hits[0]


def select_point(points: pd.DataFrame, text: str) -> int:
    """The design point named by ``text``: ``point=N`` (its index), or ``KEY=VALUE[,KEY=VALUE...]``
    with KEY an axis path or its last parts (``radius`` for ``microswimmers.0.radius``), matching
    exactly one point. ``points`` is :func:`design_points`. Raises :class:`SweepError` listing the
    points when none or several match."""
    axes = list(points.columns)
    listing = "; ".join(f"point={i}: {point_label(r.to_dict())}" for i, r in points.iterrows())
    conds = {}
    for part in text.split(","):
        key, sep, value = part.partition("=")
        if not sep:
            raise SweepError(f"--compare {text!r}: expected point=N or KEY=VALUE[,KEY=VALUE]; the points: {listing}")
        key, value = key.strip(), value.strip()
        if key == "point":
            if not value.isdigit() or int(value) not in points.index:
                raise SweepError(f"--compare {text!r}: no point {value}; the points: {listing}")
            return int(value)
        conds[_axis_of(key, axes)] = value
    hits = [i for i, r in points.iterrows() if all(_matches(r[a], v) for a, v in conds.items())]
    if len(hits) != 1:
        raise SweepError(f"--compare {text!r} matches {len(hits)} design points, not one; the points: {listing}")
    return int(hits[0])


# ---------------------------------------------------------------------------------- files
#: how to read the tables of a posterior report
READING = (
    "Noise share: the fraction of the variance over draws that the noise at the posterior median explains. "
    "Near 1, more simulation (beads, duration, replicates) would narrow the band; near 0, only more data "
    "(a narrower posterior) would. P(A > B) is the fraction of draws in which point A's value exceeds B's "
    "(each draw one simulated experiment: noise pulls it towards 1/2); +- its binomial s.e."
)


def _num(x, digits: int = 3) -> str:
    return "-" if x is None or not math.isfinite(x) else f"{x:.{digits}g}"


def _band_text(r) -> str:
    return f"[{_num(r['q05'])}, {_num(r['q95'])}]"


def summary_rows(rows: pd.DataFrame, label_of) -> list[str]:
    """Markdown rows of :func:`predictive_summary` records; ``label_of(point)`` names a point."""
    out = [
        "| point | design | mean +- s.e. | median | 90% band | s.d. over draws | noise s.d. (median) "
        "| parameter s.d. | noise share | draws |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for _, r in rows.iterrows():
        out.append(
            f"| {r['point']} | {label_of(r['point'])} | {_num(r['mean'])} +- {_num(r['mean_se'], 2)} | "
            f"{_num(r['median'])} | {_band_text(r)} | {_num(r['sd'])} | {_num(r['sd_noise'])} ({r['n_median']} runs) "
            f"| {_num(r['sd_param'])} | {_num(r['noise_share'], 2)} | {r['n']} |"
        )
    return out


def pair_rows(pairs: pd.DataFrame, label_of) -> list[str]:
    """Markdown rows of :func:`paired_difference` records; ``label_of(point)`` names a point."""
    out = [
        "| A | B | mean A - B | 90% band | P(A > B) | s.d. paired | s.d. unpaired | noise s.d. | draws |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for _, r in pairs.iterrows():
        out.append(
            f"| {label_of(r['a'])} | {label_of(r['b'])} | {_num(r['mean'])} | {_band_text(r)} | "
            f"{_num(r['p_a_gt_b'], 2)} +- {_num(r['p_se'], 1)} | {_num(r['sd_paired'])} | {_num(r['sd_unpaired'])} "
            f"| {_num(r['sd_noise'])} | {r['n']} |"
        )
    return out


def p_matrix_rows(pairs: pd.DataFrame, labels: list[str]) -> list[str]:
    """Markdown rows of P(row > column) over the draws, from :func:`pairs_table` records of one
    observable (``labels``: one per point, in point order)."""
    n = len(labels)
    p = np.full((n, n), np.nan)
    for _, r in pairs.iterrows():
        p[int(r["a"]), int(r["b"])] = r["p_a_gt_b"]
        p[int(r["b"]), int(r["a"])] = 1 - r["p_a_gt_b"]
    out = ["| P(row > column) | " + " | ".join(labels) + " |", "|---" * (n + 1) + "|"]
    for i in range(n):
        out.append(f"| {labels[i]} | " + " | ".join("-" if i == j else _num(p[i, j], 2) for j in range(n)) + " |")
    return out


def predictive_markdown(plan: dict, table: pd.DataFrame, summary: pd.DataFrame, pairs: pd.DataFrame | None) -> str:
    """POSTERIOR.md of a posterior sweep: the draws, then per observable the per-point table and
    the paired differences (module docstring for every column)."""
    post = plan["posterior"]
    points = design_points(table, list(plan["axes"]))
    n_ok = int((table["status"] == "ok").sum())
    units = post.get("units") or {}
    lines = [
        f"# {plan['name']}: posterior-predictive design results",
        "",
        f"Posterior: `{post['source']}` ({post['n_particles']} particles, {post['n_distinct']} distinct of positive "
        f"weight). {post['draws']} draws by weight (seed {post['seed']}), each run with its own seed, the same at "
        f"every design point, so differences between points are paired; {post['median_replicates']} run(s) per "
        "point at the posterior median on their own seeds give the simulation noise at a fixed parameter. "
        f"Runs finished: {n_ok} of {len(table)} ({int((table['status'] == 'failed').sum())} failed).",
        "",
        "Posterior median (each parameter's weighted median): "
        + ", ".join(f"{p} = {v:.4g}{' ' + units[p] if units.get(p) else ''}" for p, v in post["median"].items())
        + ".",
    ]
    if post.get("warning"):
        lines += ["", f"Warning: {post['warning']}."]
    lines += ["", READING]

    def label_of(i):
        return point_label(points.loc[i].to_dict())

    for obs in plan["observables"]:
        lines += ["", f"## {obs}", "", *summary_rows(summary[summary["observable"] == obs], label_of)]
        if pairs is not None and len(pairs):
            lines += ["", f"Paired differences of {obs}:", "", *pair_rows(pairs[pairs["observable"] == obs], label_of)]
    if pairs is None:
        lines += [
            "",
            f"More than {MAX_PAIR_POINTS} design points: no table of all pairs; compare two with "
            "`microswim sweep compare DIR A B`.",
        ]
    return "\n".join(lines) + "\n"


def write_predictive(out, plan: dict, table: pd.DataFrame) -> None:
    """Write a posterior sweep's ``predictive.parquet/.csv`` (:func:`predictive_summary`),
    ``pairs.parquet/.csv`` (:func:`pairs_table`, at most :data:`MAX_PAIR_POINTS` points) and
    ``POSTERIOR.md`` into ``out``, each whole or not at all."""
    axes, obs = list(plan["axes"]), list(plan["observables"])
    summary = predictive_summary(table, axes, obs)
    write_tables(summary, out, "predictive")
    pairs = pairs_table(table, obs) if table["point"].nunique() <= MAX_PAIR_POINTS else None
    if pairs is not None:
        write_tables(pairs, out, "pairs")
    write_text(out / "POSTERIOR.md", predictive_markdown(plan, table, summary, pairs))


def select_pair(points: pd.DataFrame, a: str, b: str) -> tuple[int, int]:
    """The two different design points ``a`` and ``b`` name (:func:`select_point`)."""
    ia, ib = select_point(points, a), select_point(points, b)
    if ia == ib:
        raise SweepError(f"--compare {a!r} {b!r}: both name design point {ia}; compare two different points")
    return ia, ib
