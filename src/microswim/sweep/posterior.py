"""A sweep over a calibration's posterior: ``microswim sweep SWEEP.toml --posterior DIR [--draws D]``.

Every design point of the sweep (its grid of axes) is run at the same ``D`` draws from the
weighted posterior (:func:`microswim.calibration.posterior.draw_particles`, seeded with the
sweep's ``seed``), and draw ``d`` runs with the same simulation seed at every point, so the
difference between two points is paired: the same parameters and the same random numbers on
both sides. A draw replaces the calibrated fields of the base scenario by the particle's
values, as ``microswim reproduce --preset`` replaces a study's bead fields by a preset's.

Beside the draws, every point runs ``replicates`` times (the sweep file's, or ``--replicates``)
at the posterior median (each parameter's weighted median), again on seeds shared by all points:
their spread is the simulation noise at a fixed parameter, which :mod:`.predictive` sets apart
from the spread over draws.

Seeds: draw ``d`` runs with seed ``d`` of ``SeedSequence(seed, spawn_key=(DRAW_KEY,))``, median
replicate ``r`` with seed ``r`` of ``SeedSequence(seed, spawn_key=(MEDIAN_KEY,))``; neither
depends on ``D`` or on the axes, and the first draws of a seed are the same whatever ``D``, so a
rerun with more draws computes only the new ones. Everything else is the plain sweep's: one
point file per run, resumable, on a process pool or Dask (:mod:`.runner`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..base.paths import PathError, parse_path, resolve_field
from ..base.seeds import spawn_seeds
from ..calibration.posterior import Posterior, check_draws, draw_particles
from ..config import Scenario, point_scenario
from .errors import SweepError
from .options import DEFAULT_DRAWS
from .spec import Point, Sweep, check_runs, read_toml, sweep_parts

__all__ = [
    "DEFAULT_DRAWS",
    "DRAW_KEY",
    "MEDIAN_KEY",
    "check_posterior_paths",
    "draw_plan",
    "posterior_sweep",
    "load_posterior_sweep",
]

#: spawn keys of the draws' and the median replicates' seeds (apart from a plain sweep's)
DRAW_KEY, MEDIAN_KEY = 251, 252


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


def draw_plan(
    posterior: Posterior,
    draws: int,
    seed: int,
    replicates: int,
    warning: str | None = None,
    *,
    draw_seeds: list[int] | None = None,
    median_seeds: list[int] | None = None,
) -> dict:
    """The JSON-able record of a run over ``posterior``'s draws: the particle, values and seed of
    each draw, the posterior median and the seeds of its ``replicates``. The seeds default to a
    sweep's (module docstring); ``reproduce`` gives its own."""
    particles = [int(k) for k in draw_particles(posterior.weights, draws, seed)]
    return {
        "source": posterior.source,
        "fingerprint": posterior.fingerprint(),
        "names": list(posterior.names),
        "units": dict(posterior.units or {}),
        "n_particles": posterior.n,
        "n_distinct": posterior.n_distinct,
        "draws": int(draws),
        "seed": int(seed),
        "particles": particles,
        "draw_seeds": spawn_seeds(seed, draws, DRAW_KEY) if draw_seeds is None else list(draw_seeds),
        "values": [posterior.particle(k) for k in particles],
        "median": dict(zip(posterior.names, map(float, posterior.median()))),
        "median_replicates": int(replicates),
        "median_seeds": spawn_seeds(seed, replicates, MEDIAN_KEY) if median_seeds is None else list(median_seeds),
        "warning": warning,
    }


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
    :class:`~microswim.calibration.posterior.PosteriorError` for more draws than distinct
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
