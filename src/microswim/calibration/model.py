"""The simulator seen by the inference: parameters in, statistics out.

:class:`Simulator` is a picklable callable (it travels to worker processes and Dask workers)
holding the base scenario as a dict, the free parameters' paths and the :class:`SummaryPlan`.
For one parameter set it builds the scenario, simulates it on one thread, takes the tracks of
every body and returns the statistics vector (order of ``plan.labels()``). A statistic a run
cannot give (no reorientation in a run of smooth swimmers, a fit that fails) is replaced by the
target plus ``FAR`` uncertainties, so that the distance is large but finite (pyabc's adaptive
distance takes medians over the population and breaks on NaN); so is a simulation whose analysis
raises a numerical error, with a warning that gives its parameters and seed.

**Noise as a nuisance parameter.** Paths ``observation.noise_lateral`` / ``observation.noise_axial``
among the parameters are not scenario fields: each draw's simulation is seen through a copy of the
observation with the drawn noise. When the statistics correct for the observation's noise
(``statistics_options.noise = "observation"``), a simulation's MSD fits correct for the drawn
noise, and so must the target's, or the two sides would apply different functions to their tracks:
the target tracks' noise-corrected statistics (:data:`~.statistics.NOISE_CORRECTED`) are refitted
at the drawn noise (``data``, their MSD pieces; a few ms) and the simulated statistics are shifted
by their change from the targets, so that the distance to the fixed target vector is the distance
between simulation and data corrected alike: s_sim(sigma) - [T(data; sigma) - T(data; sigma_0)]
(sigma_0 the [observation] table's noise, at which the targets and their bootstrap errors were
computed). A table of targets ([targets.table]) has no tracks to refit; its values stand.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, replace

import numba
import numpy as np

from ..config import point_scenario
from ..engine import advance, init
from ..observation import Observation, observe
from .statistics import SummaryPlan, TrackSet

__all__ = ["FAR", "Simulator", "simulate_positions", "z_scores", "distance"]

#: a statistic a simulation cannot give counts as this many uncertainties away
FAR = 1000.0


def z_scores(stats: np.ndarray, target: np.ndarray, sigma: np.ndarray) -> np.ndarray:
    """(stats - target) / sigma, entry by entry; non-finite statistics count as FAR."""
    z = (np.asarray(stats, dtype=np.float64) - target) / sigma
    return np.where(np.isfinite(z), z, FAR)


def distance(stats: np.ndarray, target: np.ndarray, sigma: np.ndarray) -> float:
    """The calibration distance: the Euclidean norm of the z-scores, sqrt(sum_j z_j^2)."""
    return float(np.sqrt(np.sum(z_scores(stats, target, sigma) ** 2)))


def simulate_positions(scenario, threads: int | None = 1) -> tuple[np.ndarray, np.ndarray]:
    """Run ``scenario`` in memory and return its recorded times (T,) s and positions (T, B, 3)
    um of every body (beads, then free cells): the frames a result file would hold, without the
    file (``microswim.runner.simulate`` writes and reads a netCDF file, ~0.1 s per run).
    Bodies held by a wall keep their position, as in the file."""
    if threads:
        numba.set_num_threads(int(threads))
    params, state = init(scenario)
    sim = scenario.simulation
    total = int(round(sim.duration / sim.dt))
    spr = sim.steps_per_record
    frames, times = [np.concatenate([state.swimmers.pos, state.free.pos])], [state.step * sim.dt]
    while state.step < total:
        advance(params, state, min(spr, total - state.step))
        frames.append(np.concatenate([state.swimmers.pos, state.free.pos]))
        times.append(state.step * sim.dt)
    return np.array(times), np.stack(frames)


@dataclass(frozen=True)
class Simulator:
    """``Simulator(...)(params, seed) -> statistics vector`` (see the module docstring).

    base : the base scenario as a dict.  paths : free parameters (dotted paths) in order.
    plan : the statistics.  target, sigma : the targets, for the FAR replacement.
    observation : how the data were seen (None: every body's complete track); its noise and random
    choice are seeded by the simulation's seed, so one (values, seed) gives one set of tracks.
    noise_follows : the plan's noise is the observation's (``statistics_options.noise =
    "observation"``): a drawn noise is corrected for.  data : the target tracks' pieces (their MSD
    sums suffice), refitted at a drawn noise when ``noise_follows`` (the module docstring); None
    for a table of targets.
    """

    base: dict
    paths: tuple[str, ...]
    plan: SummaryPlan
    target: np.ndarray
    sigma: np.ndarray
    source: str = "calibration"
    observation: Observation | None = None
    noise_follows: bool = False
    data: TrackSet | None = None

    def scenario(self, values, seed: int):
        params = {p: float(v) for p, v in zip(self.paths, values) if not p.startswith("observation.")}
        return point_scenario(self.base, params, seed, self.source, what="parameter")

    def drawn_noise(self, values) -> dict[str, float]:
        """The observation's fields drawn at ``values`` (``noise_lateral``, ``noise_axial``; empty
        without nuisance parameters)."""
        return {p.split(".", 1)[1]: float(v) for p, v in zip(self.paths, values) if p.startswith("observation.")}

    def plan_at(self, values) -> SummaryPlan:
        """The plan that summarises a simulation at ``values``: with ``noise_follows`` and a drawn
        noise, the one that corrects for it."""
        drawn = self.drawn_noise(values)
        if not (drawn and self.noise_follows):
            return self.plan
        lat, ax = self.plan.noise
        return replace(self.plan, noise=(drawn.get("noise_lateral", lat), drawn.get("noise_axial", ax)))

    def pieces(self, values, seed: int) -> TrackSet | None:
        """The per-track pieces of one simulation at ``values`` with ``seed`` (seen through the
        observation, if any, with the drawn noise; None when it sees no track)."""
        t, pos = simulate_positions(self.scenario(values, seed))
        plan = self.plan_at(values)
        if self.observation is None:
            return plan.pieces_from_arrays(t, pos)
        obs = self.observation.model_copy(update={"seed": int(seed) % 2**63, **self.drawn_noise(values)})
        seen = observe(t, pos, obs, allow_empty=True)
        if not len(seen.tracks):
            return None
        return plan.pieces_from_ragged(*seen.ragged())  # each track gap-free, back to back

    def vector(self, ts: TrackSet, values) -> np.ndarray:
        """The statistics vector of the pieces ``ts`` of a simulation at ``values``, shifted by the
        targets' change at a drawn noise (the module docstring)."""
        s = self.plan.vector(self.plan.evaluate(ts))
        if not (self.noise_follows and self.data is not None and self.drawn_noise(values)):
            return s
        plan = self.plan_at(values)
        at_draw = plan.noise_corrected(self.data, plan.noise_of(None, self.data.dims))
        labels = self.plan.labels()
        for name, v in at_draw.items():
            i = labels.index(name)
            s[i] -= v - self.target[i]
        return s

    def statistics(self, values, seed: int) -> np.ndarray:
        """The raw statistics vector of one simulation (NaN where none)."""
        ts = self.pieces(values, seed)
        if ts is None:
            return np.full(len(self.target), np.nan)
        return self.vector(ts, values)

    def __call__(self, values, seed: int) -> np.ndarray:
        try:
            s = self.statistics(values, seed)
        except (ArithmeticError, ValueError, np.linalg.LinAlgError) as e:
            # a failure of the analysis on one simulation must not end a calibration of thousands;
            # it counts as far away, and is reported with what reproduces it
            warnings.warn(
                f"the statistics of a simulation failed ({type(e).__name__}: {e}); it counts as "
                f"{FAR:g} uncertainties away. Reproduce: parameters {dict(zip(self.paths, map(float, values)))}, "
                f"seed {seed}",
                RuntimeWarning,
                stacklevel=2,
            )
            s = np.full(len(self.target), np.nan)
        return np.where(np.isfinite(s), s, self.target + FAR * self.sigma)


class PyabcModel:
    """The :class:`Simulator` as a pyabc model: ``model(parameter) -> {"s": statistics}``.

    pyabc hands a ``Parameter`` (a dict by the names ``p0, p1, ...``); the simulation's seed is
    drawn from NumPy's global generator of the process that runs it.
    """

    def __init__(self, sim: Simulator):
        self.sim = sim

    def __call__(self, parameter) -> dict:
        values = [parameter[f"p{i}"] for i in range(len(self.sim.paths))]
        seed = int(np.random.randint(0, 2**62))
        return {"s": self.sim(values, seed)}


class PyabcDistance:
    """:func:`distance` as a pyabc distance function of two summary-statistics dicts."""

    def __init__(self, sigma: np.ndarray):
        self.sigma = np.asarray(sigma, dtype=np.float64)

    def __call__(self, x: dict, x0: dict) -> float:
        d = distance(x["s"], np.asarray(x0["s"], dtype=np.float64), self.sigma)
        return d if math.isfinite(d) else FAR * math.sqrt(len(self.sigma))
