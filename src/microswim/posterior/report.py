"""The parts of a posterior run's plan and report shared by ``microswim sweep --posterior``
(:mod:`microswim.sweep.posterior`: POSTERIOR.md, compare.md) and ``microswim reproduce
--posterior`` (:mod:`microswim.studies.posterior`: REPORT.md): design points named on the command
line (:func:`select_point`, :func:`select_pair`: ``point=N`` or ``KEY=VALUE[,KEY=VALUE]``), their
labels, and the Markdown rows of :func:`~.bands.predictive_summary`, :func:`~.bands.paired_difference`
and :func:`~.bands.pairs_table` records (:mod:`.bands` for every column), with :data:`READING`, how
to read them. A point named wrongly is a :class:`~.particles.PosteriorError` listing the points.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd

from .particles import PosteriorError

__all__ = [
    "READING",
    "point_label",
    "select_point",
    "select_pair",
    "summary_rows",
    "pair_rows",
    "p_matrix_rows",
]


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
        raise PosteriorError(f"--compare: {key!r} {what}; the axes are {', '.join(axes) or 'none'}")
    return hits[0]


def select_point(points: pd.DataFrame, text: str) -> int:
    """The design point named by ``text``: ``point=N`` (its index), or ``KEY=VALUE[,KEY=VALUE...]``
    with KEY an axis path or its last parts (``radius`` for ``microswimmers.0.radius``), matching
    exactly one point. ``points`` is :func:`~.bands.design_points`. Raises :class:`PosteriorError`
    listing the points when none or several match."""
    axes = list(points.columns)
    listing = "; ".join(f"point={i}: {point_label(r.to_dict())}" for i, r in points.iterrows())
    conds = {}
    for part in text.split(","):
        key, sep, value = part.partition("=")
        if not sep:
            raise PosteriorError(
                f"--compare {text!r}: expected point=N or KEY=VALUE[,KEY=VALUE]; the points: {listing}"
            )
        key, value = key.strip(), value.strip()
        if key == "point":
            if not value.isdigit() or int(value) not in points.index:
                raise PosteriorError(f"--compare {text!r}: no point {value}; the points: {listing}")
            return int(value)
        conds[_axis_of(key, axes)] = value
    hits = [i for i, r in points.iterrows() if all(_matches(r[a], v) for a, v in conds.items())]
    if len(hits) != 1:
        raise PosteriorError(f"--compare {text!r} matches {len(hits)} design points, not one; the points: {listing}")
    return int(hits[0])


def select_pair(points: pd.DataFrame, a: str, b: str) -> tuple[int, int]:
    """The two different design points ``a`` and ``b`` name (:func:`select_point`)."""
    ia, ib = select_point(points, a), select_point(points, b)
    if ia == ib:
        raise PosteriorError(f"--compare {a!r} {b!r}: both name design point {ia}; compare two different points")
    return ia, ib


# ---------------------------------------------------------------------------------- tables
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
    """Markdown rows of :func:`~.bands.predictive_summary` records; ``label_of(point)`` names a point."""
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
    """Markdown rows of :func:`~.bands.paired_difference` records; ``label_of(point)`` names a point."""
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
    """Markdown rows of P(row > column) over the draws, from :func:`~.bands.pairs_table` records of one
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
