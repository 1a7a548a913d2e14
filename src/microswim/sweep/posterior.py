"""A sweep over a calibration's posterior: ``microswim sweep SWEEP.toml --posterior DIR [--draws D]``.

Every design point of the sweep (its grid of axes) is run at the same ``D`` draws from the
weighted posterior (:func:`microswim.posterior.draws.draw_particles`, seeded with the
sweep's ``seed``), and draw ``d`` runs with the same simulation seed at every point, so the
difference between two points is paired: the same parameters and the same random numbers on
both sides. A draw replaces the calibrated fields of the base scenario by the particle's
values, as ``microswim reproduce --preset`` replaces a study's bead fields by a preset's.

Beside the draws, every point runs ``replicates`` times (the sweep file's, or ``--replicates``)
at the posterior median (each parameter's weighted median), again on seeds shared by all points:
their spread is the simulation noise at a fixed parameter, which :mod:`microswim.posterior.bands`
sets apart from the spread over draws.

Seeds: draw ``d`` runs with seed ``d`` of ``SeedSequence(seed, spawn_key=(DRAW_KEY,))``, median
replicate ``r`` with seed ``r`` of ``SeedSequence(seed, spawn_key=(MEDIAN_KEY,))``
(:func:`microswim.posterior.draws.draw_plan`); neither depends on ``D`` or on the axes, and the
first draws of a seed are the same whatever ``D``, so a rerun with more draws computes only the new
ones. Everything else is the plain sweep's: one point file per run, resumable, on a process pool or
Dask (:mod:`.runner`), which ends by writing the posterior-predictive files
(:func:`write_predictive`: ``predictive.parquet/.csv``, ``pairs.parquet/.csv``, ``POSTERIOR.md``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pandas as pd

from ..base.files import write_tables, write_text
from ..base.paths import PathError, parse_path, resolve_field
from ..config import Scenario, point_scenario
from ..posterior.bands import MAX_PAIR_POINTS, design_points, pairs_table, predictive_summary
from ..posterior.draws import DEFAULT_DRAWS, check_draws, draw_plan
from ..posterior.particles import Posterior
from ..posterior.report import READING, pair_rows, point_label, summary_rows
from .errors import SweepError
from .spec import Point, Sweep, check_runs, read_toml, sweep_parts

__all__ = [
    "check_posterior_paths",
    "posterior_sweep",
    "load_posterior_sweep",
    "predictive_markdown",
    "write_predictive",
]


def check_posterior_paths(names, base: Scenario, axes, source: str, posterior_source: str) -> None:
    """Refuse, before anything runs, a calibrated path that is not a field of the sweep's base
    scenario, or one that is also (or lies inside, or holds) an axis of the sweep: a draw would
    overwrite the axis. Raises :class:`SweepError` naming the path."""
    for name in names:
        try:
            resolve_field(base, name)
        except PathError as e:
            raise SweepError(
                f"posterior {posterior_source}: parameter {name!r} is not a field of the base scenario of "
                f"{source}: {e}. A posterior fits the sweep whose base has the calibrated fields at the same paths"
            ) from None
        p = parse_path(name)
        for axis in axes:
            a = parse_path(axis)
            if a[: len(p)] == p or p[: len(a)] == a:
                raise SweepError(
                    f"{source}: axis {axis!r} and the posterior's parameter {name!r} set the same field; "
                    "a draw would overwrite the axis (drop the axis, or use a posterior without that parameter)"
                )


def _runs(base_dict: dict, combos: list[dict], sample: dict, seed: int, replicate: int, source: str, what: str):
    """The runs of one parameter vector (``sample["values"]``: a draw or the median) at every
    design point, each validated."""
    here = point_scenario(
        base_dict, sample["values"], None, f"{source} ({what})", "posterior parameter", SweepError
    ).to_dict()
    return [
        Point(i, params, replicate, seed, point_scenario(here, params, seed, source, error=SweepError), sample)
        for i, params in enumerate(combos)
    ]


def posterior_sweep(
    data: dict[str, Any],
    posterior: Posterior,
    draws: int = DEFAULT_DRAWS,
    *,
    source: str = "(dict)",
    folder: Path | None = None,
    allow_repeats: bool = False,
) -> Sweep:
    """A sweep dict run over ``draws`` draws of ``posterior`` (module docstring).

    Every run's scenario is validated here, before anything runs. Raises :class:`SweepError`
    for a bad sweep or a calibrated path the base lacks, and
    :class:`~microswim.posterior.particles.PosteriorError` for more draws than distinct
    particles without ``allow_repeats`` (with it, the returned sweep's ``posterior["warning"]``
    says so).
    """
    spec, base, combos = sweep_parts(data, source, folder)
    check_posterior_paths(posterior.names, base, spec.axes, source, posterior.source)
    warning = check_draws(posterior, draws, allow_repeats)
    check_runs(len(combos), draws + spec.replicates, "draws and median replicates", source)
    plan = draw_plan(posterior, draws, spec.seed, spec.replicates, warning)
    base_dict = base.to_dict()
    points: list[Point] = []
    for d, (k, s, values) in enumerate(zip(plan["particles"], plan["draw_seeds"], plan["values"])):
        sample = {"kind": "draw", "draw": d, "particle": k, "values": values}
        points += _runs(base_dict, combos, sample, s, 0, source, f"draw {d}, particle {k}")
    median = {"kind": "median", "draw": None, "particle": None, "values": plan["median"]}
    for r, s in enumerate(plan["median_seeds"]):
        points += _runs(base_dict, combos, median, s, r, source, "the posterior median")
    return Sweep(spec, base, tuple(points), source, posterior=plan)


def load_posterior_sweep(
    path: str | Path, posterior: Posterior, draws: int = DEFAULT_DRAWS, *, allow_repeats: bool = False, **overrides
) -> Sweep:
    """Read a sweep file (``overrides`` as :func:`.spec.load_sweep`) and run it over ``posterior``."""
    data = read_toml(path, "sweep", **overrides)
    return posterior_sweep(
        data, posterior, draws, source=str(path), folder=Path(path).parent, allow_repeats=allow_repeats
    )


# ---------------------------------------------------------------------------------- files
def predictive_markdown(plan: dict, table: pd.DataFrame, summary: pd.DataFrame, pairs: pd.DataFrame | None) -> str:
    """POSTERIOR.md of a posterior sweep: the draws, then per observable the per-point table and
    the paired differences (:mod:`microswim.posterior.bands` for every column)."""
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
    """Write a posterior sweep's ``predictive.parquet/.csv``
    (:func:`~microswim.posterior.bands.predictive_summary`), ``pairs.parquet/.csv``
    (:func:`~microswim.posterior.bands.pairs_table`, at most
    :data:`~microswim.posterior.bands.MAX_PAIR_POINTS` points) and
    ``POSTERIOR.md`` into ``out``, each whole or not at all."""
    axes, obs = list(plan["axes"]), list(plan["observables"])
    summary = predictive_summary(table, axes, obs)
    write_tables(summary, out, "predictive")
    pairs = pairs_table(table, obs) if table["point"].nunique() <= MAX_PAIR_POINTS else None
    if pairs is not None:
        write_tables(pairs, out, "pairs")
    write_text(out / "POSTERIOR.md", predictive_markdown(plan, table, summary, pairs))
