"""Draws from a posterior by weight, and the plan of a run over them.

:func:`draw_particles` draws particle indices by weight with a seeded :class:`numpy.random.Generator`
(inverse CDF on its uniforms: a particle of zero weight is never drawn, and the first ``D`` draws
of a seed are the same whatever the number asked, so more draws extend a run). :func:`check_draws`
refuses more draws than distinct particles. :func:`draw_plan` is the JSON-able record of a run over
``D`` draws and ``R`` runs at the posterior median (each parameter's weighted median), with the
seed of each: by default seed ``d`` of ``SeedSequence(seed, spawn_key=(DRAW_KEY,))`` for draw
``d`` and seed ``r`` of ``SeedSequence(seed, spawn_key=(MEDIAN_KEY,))`` for median run ``r`` (a
sweep's, :mod:`microswim.sweep.posterior`); ``reproduce --posterior`` gives its own
(:mod:`microswim.studies.posterior`). Neither depends on ``D``, ``R`` or the design points.
"""

from __future__ import annotations

import numpy as np

from ..base.seeds import spawn_seeds
from .particles import Posterior, PosteriorError

__all__ = [
    "DEFAULT_DRAWS",
    "DEFAULT_REPLICATES",
    "DRAW_KEY",
    "MEDIAN_KEY",
    "draw_particles",
    "check_draws",
    "draw_plan",
]

#: draws from the posterior per design point when ``--draws`` is not given (sweep and reproduce)
DEFAULT_DRAWS = 32
#: runs at the posterior median when ``--replicates`` is not given to ``reproduce --posterior`` (a
#: sweep's default is its file's ``replicates``)
DEFAULT_REPLICATES = 4
#: spawn keys of the draws' and the median runs' seeds (apart from a plain sweep's)
DRAW_KEY, MEDIAN_KEY = 251, 252


def draw_particles(weights: np.ndarray, draws: int, seed: int) -> np.ndarray:
    """(draws,) int: particle indices drawn with replacement, each with probability its weight.

    The Generator is ``numpy.random.default_rng(SeedSequence(seed, spawn_key=(25,)))``; draw
    ``d`` is the particle whose cumulative-weight interval holds its ``d``-th uniform, so a
    zero-weight particle (an empty interval) is never drawn, and the first draws of a seed do not
    depend on how many are asked for.
    """
    w = np.asarray(weights, dtype=np.float64)
    cdf = np.cumsum(w)
    u = np.random.default_rng(np.random.SeedSequence(int(seed), spawn_key=(25,))).random(int(draws))
    idx = np.searchsorted(cdf, u * cdf[-1], side="right")
    return np.minimum(idx, len(w) - 1)  # u * total rounding up to the total


def check_draws(posterior: Posterior, draws: int, allow_repeats: bool) -> str | None:
    """Refuse more draws than the posterior has distinct particles of positive weight unless
    ``allow_repeats`` (then return the warning to state); None when there are enough."""
    k = posterior.n_distinct
    if draws <= k:
        return None
    msg = (
        f"--draws {draws} is more than the {k} distinct particle(s) of positive weight in {posterior.source}: "
        "repeated particles add seeds, not parameter values"
    )
    if not allow_repeats:
        raise PosteriorError(f"{msg}; ask for --draws {k} or fewer, or pass --allow-repeats to draw them anyway")
    return msg + " (--allow-repeats)"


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
