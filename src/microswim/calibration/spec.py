"""Calibration files: the experiment's scenario, the free parameters with their priors, the
targets (measured tracks or a table of statistics) and the statistics that enter the distance.

A calibration file is TOML, validated on load like a scenario or sweep file (unknown keys, bad
paths, empty or inverted bounds, a prior outside the field's allowed range, a statistic the
setup cannot give, tracks too short or too few: each one named error before anything runs)::

    name = "fig3_fit"
    base = "../motion_study_fig3.toml"     # the experiment's scenario (relative to this file),
                                            # or an inline [base] table; record_interval = the
                                            # experiment's frame interval
    statistics = ["speed_mean_um_s", "helix_frequency_hz", "angle_mode_deg", "msd"]

    [parameters."microswimmers.0.propulsion.run_force"]    # a float field, by dotted path
    prior = "uniform"        # "uniform" | "loguniform" | "normal"
    low = 0.1                # pN (the field's unit)
    high = 0.8
    # normal: mean = ..., sd = ... (and optionally low / high to truncate it)

    [targets.tracks]         # measured tracks, read as `microswim analyze` reads them ...
    file = "tracks.csv"      # CSV or Parquet: particle, t (or frame), x, y, z; or TrackMate .xml / spots .csv
    length_unit = "um"
    time_unit = "s"
    # frame_interval = 10    # needed for a table with 'frame' and no 't' (time_unit)
    bootstrap = 200          # resamples of whole tracks for the statistics' uncertainties

    # ... or a table of target statistics with their uncertainties (one standard error):
    # [targets.table]
    # speed_mean_um_s = { value = 10.9, error = 0.5 }

    [statistics_options]
    msd_lags = 10            # log-spaced lags of the msd vector
    angle_bins = 9           # bins of the angle histograms on [0, 180] deg
    # turn_step_s = 0.1      # step of the turning angles, s (default 0.1 s, at least one frame)
    # turn_min_displacement_um = 0.0   # their noise floor, um
    # noise = "observation"  # the MSD fits correct for the localisation noise, as `analyze --noise`:
                             # "observation" (the [observation] table's noise_lateral, noise_axial,
                             # exposure), "estimate" (from each track set) or [lateral, axial] um

    [inference]
    method = "abc"           # "abc" (ABC-SMC posterior, pyabc) or "optuna" (point estimate)
    population_size = 200    # particles per ABC generation
    generations = 8          # at most
    budget = 2000            # simulations in all (the CLI's --budget overrides)
    distance = "uncertainty" # each statistic / its uncertainty ("adaptive": pyabc's adaptive p-norm)
    seed = 0

The localisation noise may be a nuisance parameter with a prior, ``[parameters."observation.noise_lateral"]``
and ``[parameters."observation.noise_axial"]`` (um; an [observation] table is needed): each draw's
simulation is seen with the drawn noise, and with ``noise = "observation"`` its statistics, and the
target tracks' (see :class:`~microswim.calibration.model.Simulator`), correct for the drawn noise.

Statistics are listed in :mod:`microswim.calibration.statistics`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal, Union

import annotated_types
import numpy as np
import pandas as pd
from pydantic import BaseModel, Field, ValidationError, field_validator, model_validator

from ..analysis.measures import THREE_D, scenario_errors, tracks_errors
from ..analysis.segmentation import SEGMENTATION_METHODS
from ..analysis.trackmate import read_track_file
from ..analysis.tracks import AnalysisInputError, TrackFileError
from ..analysis.turning import step_frames as turn_step_frames
from ..base.errors import error_text
from ..base.model import StrictModel
from ..base.paths import canonical_keys, field_unit, parse_path
from ..base.toml import read_toml
from ..config import Scenario, StartRegion, point_scenario, resolve_base
from ..observation import Observation, ObservationError, observation_from_dict, observe
from ..observation.microscope import view_overlaps
from .model import simulate_positions
from .statistics import FAST, SLOW, VECTORS, SummaryPlan, TrackSet, known_statistics

#: the [observation] fields a calibration may vary (nuisance parameters), by dotted path
OBSERVATION_PARAMETERS = ("observation.noise_lateral", "observation.noise_axial")

__all__ = [
    "OBSERVATION_PARAMETERS",
    "CalibrationError",
    "Prior",
    "CalibrationSpec",
    "Calibration",
    "load_calibration",
    "calibration_from_dict",
    "read_tracks",
]


class CalibrationError(ValueError):
    """A calibration file that cannot be used; the message is meant for the user."""


class Prior(StrictModel):
    """The prior of one free parameter, in the unit of its field."""

    prior: Literal["uniform", "loguniform", "normal"] = Field("uniform", description="prior family")
    low: float | None = Field(None, description="uniform/loguniform: lower bound; normal: optional truncation")
    high: float | None = Field(None, description="uniform/loguniform: upper bound; normal: optional truncation")
    mean: float | None = Field(None, description="normal: mean")
    sd: float | None = Field(None, description="normal: standard deviation (> 0)")

    @model_validator(mode="after")
    def _form(self) -> "Prior":
        for k in ("low", "high", "mean", "sd"):
            v = getattr(self, k)
            if v is not None and not math.isfinite(v):
                raise ValueError(f"{k} must be a finite number, got {v}")
        if self.prior in ("uniform", "loguniform"):
            if self.low is None or self.high is None:
                raise ValueError(f"a {self.prior} prior needs 'low' and 'high'")
            if self.mean is not None or self.sd is not None:
                raise ValueError(f"'mean' and 'sd' belong to a normal prior, not {self.prior}")
            if self.prior == "loguniform" and not self.low > 0:
                raise ValueError(f"a loguniform prior needs low > 0, got {self.low}")
        else:
            if self.mean is None or self.sd is None:
                raise ValueError("a normal prior needs 'mean' and 'sd'")
            if not self.sd > 0:
                raise ValueError(f"sd must be > 0, got {self.sd}")
        if self.low is not None and self.high is not None and not self.high > self.low:
            raise ValueError(f"empty or inverted bounds: high ({self.high}) must exceed low ({self.low})")
        return self

    def support(self) -> tuple[float, float]:
        """The interval the prior puts its mass on (a normal without truncation: +-inf)."""
        lo = -math.inf if self.low is None else self.low
        hi = math.inf if self.high is None else self.high
        return lo, hi

    def search_range(self) -> tuple[float, float]:
        """A finite range for a point search (a normal: mean +- 4 sd, within its truncation)."""
        if self.prior != "normal":
            return self.low, self.high
        lo, hi = self.support()
        return max(lo, self.mean - 4 * self.sd), min(hi, self.mean + 4 * self.sd)

    def rv(self):
        """The prior as a pyabc random variable."""
        import pyabc

        if self.prior == "uniform":
            return pyabc.RV("uniform", self.low, self.high - self.low)
        if self.prior == "loguniform":
            return pyabc.RV("loguniform", self.low, self.high)
        lo, hi = self.support()
        if lo == -math.inf and hi == math.inf:
            return pyabc.RV("norm", self.mean, self.sd)
        return pyabc.RV("truncnorm", (lo - self.mean) / self.sd, (hi - self.mean) / self.sd, self.mean, self.sd)

    def describe(self) -> str:
        if self.prior == "normal":
            trunc = "" if self.low is None and self.high is None else f", truncated to [{self.low}, {self.high}]"
            return f"normal({self.mean}, {self.sd}{trunc})"
        return f"{self.prior}[{self.low}, {self.high}]"


class TracksTarget(StrictModel):
    file: str = Field(
        description="CSV or Parquet track table (particle, t or frame, x, y, z), or a TrackMate XML or spots CSV "
        "file, relative to the calibration file"
    )
    length_unit: Union[str, float] = Field(
        "um", description="unit of x, y, z: um, nm, mm, m or um per unit (unset: a TrackMate file's own, else um)"
    )
    time_unit: Union[str, float] = Field(
        "s",
        description="unit of t and frame_interval: s, ms, min, h or s per unit (unset: a TrackMate file's own, else s)",
    )
    frame_interval: float | None = Field(
        None, gt=0, description="time between frames (time_unit), for a table without t"
    )
    bootstrap: int = Field(200, ge=20, le=100000, description="resamples of whole tracks for the uncertainties")


class TargetValue(StrictModel):
    value: float = Field(description="target value, in the statistic's unit")
    error: float = Field(gt=0, description="its uncertainty (one standard error), same unit")


class Targets(StrictModel):
    tracks: TracksTarget | None = None
    table: dict[str, TargetValue] | None = None

    @model_validator(mode="after")
    def _one(self) -> "Targets":
        if (self.tracks is None) == (self.table is None):
            raise ValueError(
                "give exactly one of [targets.tracks] (measured tracks) or [targets.table] (statistics with errors)"
            )
        return self


class StatisticsOptions(StrictModel):
    msd_lags: int = Field(10, ge=2, le=60, description="log-spaced lags of the msd vector")
    angle_bins: int = Field(
        9, ge=2, le=90, description="bins of the angle histograms (reorientation, turning) on [0, 180] deg"
    )
    turn_step_s: float | None = Field(
        None,
        gt=0,
        description="step of the turning angles, s, rounded to whole frames (default 0.1 s, at least one frame; "
        "0.01-1 s for bacteria)",
    )
    turn_min_displacement_um: float = Field(
        0.0,
        ge=0,
        description="noise floor of the turning angles, um: pairs with a displacement no longer than it are "
        "skipped (0: only zero displacements; about 3 sqrt(2 d) times the localisation noise)",
    )
    msd_max_lag_s: float | None = Field(
        None, gt=0, description="largest MSD lag, s (default: half the longest target track)"
    )
    min_angle_deg: float = Field(
        20.0, ge=0, lt=180, description="smallest axis change that counts as a reorientation, deg"
    )
    period_s: float | None = Field(
        None, gt=0, description="helix period for the segmentation, s (default: estimated per track)"
    )
    noise: Union[str, list[float], None] = Field(
        None,
        description="the localisation noise the MSD fits (speed_ballistic_um_s, speed_prw_um_s, tau_R_s, "
        "diffusion_*) correct for, as `microswim analyze --noise`: 'observation' (the [observation] table's "
        "noise_lateral, noise_axial and exposure; drawn ones where they are parameters), 'estimate' (estimated "
        "from each track set, the target's and every simulation's) or [lateral, axial] standard deviations, um; "
        "unset: no correction",
    )

    noise_corrects: list[Literal["msd", "segmentation"]] = Field(
        ["msd", "segmentation"],
        description="what the noise (noise) is used for: 'msd' (the MSD fits correct for it) and "
        "'segmentation' (the helix segmentation of helix_* and the reorientation statistics uses it, as "
        "`microswim analyze --noise` does); e.g. ['segmentation'] to fit targets whose MSD was fitted "
        "without a noise correction",
    )
    segmentation: Union[str, None] = Field(
        None,
        description="the helix segmentation method with a noise (microswim.analysis.segmentation; "
        "default: its default)",
    )

    @field_validator("segmentation")
    @classmethod
    def _segmentation(cls, v):
        if v is not None and v not in SEGMENTATION_METHODS:
            raise ValueError(f"segmentation = {v!r}: choose one of {', '.join(map(repr, SEGMENTATION_METHODS))}")
        return v

    @field_validator("noise", mode="before")
    @classmethod
    def _noise(cls, v):
        allowed = (
            "give 'observation' (the [observation] table's noise_lateral, noise_axial and exposure), 'estimate' "
            "(estimated from each track set) or [lateral, axial], two numbers >= 0 in um"
        )
        if v is None:
            return v
        if isinstance(v, str):
            if v.strip().lower() not in ("observation", "estimate"):
                raise ValueError(f"noise = {v!r} is not a known noise model; {allowed}")
            return v.strip().lower()
        if isinstance(v, (list, tuple)):
            ok = len(v) == 2 and all(
                isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) and x >= 0 for x in v
            )
            if not ok:
                raise ValueError(f"noise = {list(v)!r}: {allowed}")
            return [float(x) for x in v]
        raise ValueError(f"noise = {v!r}: {allowed}")


class Inference(StrictModel):
    method: Literal["abc", "optuna"] = Field(
        "abc", description="abc: ABC-SMC posterior (pyabc); optuna: point estimate (TPE)"
    )
    population_size: int = Field(200, ge=10, description="particles per ABC generation")
    generations: int = Field(8, ge=1, le=100, description="ABC generations at most")
    budget: int = Field(2000, ge=1, description="simulations in all")
    distance: Literal["uncertainty", "adaptive"] = Field(
        "uncertainty",
        description="uncertainty: Euclidean distance of the statistics in units of their uncertainties; "
        "adaptive: pyabc's AdaptivePNormDistance (weights 1/MAD over each generation)",
    )
    min_acceptance: float = Field(
        0.01, gt=0, lt=1, description="stop when the acceptance rate of a generation falls below this"
    )
    min_epsilon: float = Field(0.0, ge=0, description="stop when epsilon falls below this")
    seed: int = Field(0, ge=0, description="seed of the sampler and of the simulations' seeds")
    predictive: int = Field(16, ge=0, description="posterior-predictive simulations for the plots")
    best_replicates: int = Field(4, ge=1, description="simulations of the best point, fresh seeds, for its z-scores")
    best_candidates: int = Field(
        8,
        ge=1,
        description="the particles (trials) closest to the data that compete for the best point: each is simulated "
        "best_replicates times with common fresh seeds and the one of lowest distance of the mean statistics wins "
        "(a single lucky seed does not pick it); its z-scores then come from other fresh seeds; 1 = the closest "
        "particle, no re-selection",
    )


class CalibrationSpec(StrictModel):
    """A validated calibration file (see the module docstring)."""

    name: str = Field("calibration", description="short name")
    description: str = Field("", description="free text")
    base: Union[str, dict[str, Any]] = Field(description="scenario file (relative to this file) or inline [base] table")
    parameters: dict[str, Prior] = Field(min_length=1, description="dotted scenario path -> prior")
    targets: Targets
    statistics: list[str] = Field(min_length=1, description="statistics entering the distance")
    statistics_options: StatisticsOptions = Field(default_factory=StatisticsOptions)
    inference: Inference = Field(default_factory=Inference)
    observation: dict[str, Any] | None = Field(
        None,
        description="how the data were seen ([observation] table, microswim.observation): every simulated "
        "experiment is seen the same way before its statistics are taken",
    )

    @field_validator("parameters")
    @classmethod
    def _paths(cls, v):
        return canonical_keys(v, "parameter")

    @field_validator("statistics")
    @classmethod
    def _stats(cls, v):
        bad = [s for s in v if s not in known_statistics()]
        if bad:
            raise ValueError(f"unknown statistic(s) {bad}; choose from {known_statistics()}")
        if len(set(v)) != len(v):
            raise ValueError(f"a statistic is listed twice: {v}")
        return v


_ALLOWED = {
    (): list(CalibrationSpec.model_fields),
    ("parameters", "*"): list(Prior.model_fields),
    ("targets",): list(Targets.model_fields),
    ("targets", "tracks"): list(TracksTarget.model_fields),
    ("statistics_options",): list(StatisticsOptions.model_fields),
    ("inference",): list(Inference.model_fields),
}


@dataclass(frozen=True)
class Calibration:
    """A calibration ready to run: the spec, the base scenario, the plan of statistics and
    the targets as vectors (``target`` and ``sigma``, in the order of ``plan.labels()``).

    ``data`` is the target tracks' :class:`TrackSet` (None for a table of targets);
    ``target_values`` name -> value (arrays for vectors).
    """

    spec: CalibrationSpec
    base: Scenario
    plan: SummaryPlan
    target: np.ndarray
    sigma: np.ndarray
    target_values: dict
    data: TrackSet | None
    source: str
    observation: Observation | None = None
    #: how the simulated population was sized to the data's number of tracks (None: as in the base)
    population: dict | None = None

    @property
    def names(self) -> list[str]:
        return list(self.spec.parameters)

    @property
    def priors(self) -> dict[str, Prior]:
        return dict(self.spec.parameters)

    def scenario(self, params: dict[str, float], seed: int | None = None) -> Scenario:
        """The base scenario with ``params`` (path -> value; the observation's nuisance parameters
        left out) and ``seed`` set."""
        params = {p: v for p, v in params.items() if p not in OBSERVATION_PARAMETERS}
        return point_scenario(self.base.to_dict(), params, seed, self.source, "parameter", CalibrationError)

    def units(self) -> dict[str, str | None]:
        return {p: "um" if p in OBSERVATION_PARAMETERS else field_unit(self.base, p) for p in self.names}


def read_tracks(path: Path, target: TracksTarget) -> pd.DataFrame:
    """The target tracks, in canonical form (um, s), read as ``microswim analyze`` reads them
    (:func:`microswim.analysis.trackmate.read_track_file`); units written in the file override a
    TrackMate file's own."""
    if not path.is_file():
        raise CalibrationError(f"targets.tracks.file: no such file {path}")
    given = target.model_fields_set  # the units written in the calibration file
    try:
        return read_track_file(
            path,
            length_unit=target.length_unit if "length_unit" in given else None,
            time_unit=target.time_unit if "time_unit" in given else None,
            frame_interval=target.frame_interval,
        )
    except TrackFileError as e:
        raise CalibrationError(f"targets.tracks.file: {e}") from None
    except AnalysisInputError as e:
        raise CalibrationError(f"targets.tracks.file {path}: {e}") from None


def _field(base: Scenario, path: str, source: str):
    """(FieldInfo, value) of the field at ``path``; CalibrationError if it is not a float field."""
    node: Any = base
    parent = name = None
    for part in parse_path(path):
        if isinstance(part, int):
            if not isinstance(node, (list, tuple)) or part >= len(node):
                n = len(node) if isinstance(node, (list, tuple)) else 0
                raise CalibrationError(
                    f"{source}: parameter {path!r}: the base scenario has {n} group(s) there; "
                    f"index {part} does not exist"
                )
            node = node[part]
            continue
        if not isinstance(node, BaseModel) or part not in type(node).model_fields:
            allowed = sorted(type(node).model_fields) if isinstance(node, BaseModel) else []
            raise CalibrationError(
                f"{source}: parameter {path!r}: no field {part!r} here"
                + (f"; fields here: {', '.join(allowed)}" if allowed else "")
            )
        parent, name = node, part
        node = getattr(node, part)
    info = type(parent).model_fields[name] if parent is not None else None
    ann = str(info.annotation) if info is not None else ""
    if info is None or isinstance(node, (bool, str, BaseModel, tuple, list)) or "float" not in ann:
        raise CalibrationError(
            f"{source}: parameter {path!r} is not a continuous (float) field "
            f"(it holds {node!r}); calibration varies float fields only"
        )
    return info, node


def _field_bounds(info) -> tuple[float, float, bool, bool]:
    """(low, high, low inclusive, high inclusive) allowed by the field's constraints."""
    lo, hi, lo_inc, hi_inc = -math.inf, math.inf, True, True
    for m in info.metadata:
        if isinstance(m, annotated_types.Ge):
            lo, lo_inc = float(m.ge), True
        elif isinstance(m, annotated_types.Gt):
            lo, lo_inc = float(m.gt), False
        elif isinstance(m, annotated_types.Le):
            hi, hi_inc = float(m.le), True
        elif isinstance(m, annotated_types.Lt):
            hi, hi_inc = float(m.lt), False
    return lo, hi, lo_inc, hi_inc


def _check_parameter(base: Scenario, path: str, prior: Prior, source: str) -> None:
    info, _ = _field(base, path, source)
    lo, hi, lo_inc, hi_inc = _field_bounds(info)
    plo, phi = prior.support()
    bad_lo = plo < lo or (plo == lo and not lo_inc)
    bad_hi = phi > hi or (phi == hi and not hi_inc)
    if bad_lo or bad_hi:
        allowed = (
            f"{'[' if lo_inc and math.isfinite(lo) else '('}{lo:g}, "
            f"{hi:g}{']' if hi_inc and math.isfinite(hi) else ')'}"
        )
        hint = " (truncate the normal prior with low/high)" if prior.prior == "normal" else ""
        raise CalibrationError(
            f"{source}: parameter {path!r}: the prior {prior.describe()} reaches outside the "
            f"field's allowed range {allowed}{hint}"
        )
    for end in (v for v in prior.search_range() if math.isfinite(v)):  # model-level rules (e.g. a bead fits the box)
        try:
            point_scenario(base.to_dict(), {path: end}, None, source, "parameter", CalibrationError)
        except CalibrationError as e:
            raise CalibrationError(f"the prior's bound {end:g} gives an invalid scenario: {e}") from None


def _check_observation_parameter(obs: Observation | None, path: str, prior: Prior, source: str) -> None:
    """A nuisance parameter of the observation: one of :data:`OBSERVATION_PARAMETERS`, with an
    [observation] table, its prior inside the field's allowed range."""
    if path not in OBSERVATION_PARAMETERS:
        raise CalibrationError(
            f"{source}: parameter {path!r}: the observation's parameters that may be calibrated are "
            f"{', '.join(repr(p) for p in OBSERVATION_PARAMETERS)}"
        )
    if obs is None:
        raise CalibrationError(
            f"{source}: parameter {path!r} varies the observation's noise, but the file has no [observation] "
            "table; add one (how the data were seen: view, noise_lateral, noise_axial, exposure, ...)"
        )
    name = path.split(".", 1)[1]
    lo, hi, lo_inc, hi_inc = _field_bounds(type(obs).model_fields[name])
    plo, phi = prior.support()
    if plo < lo or (plo == lo and not lo_inc) or phi > hi:
        hint = " (truncate the normal prior with low/high)" if prior.prior == "normal" else ""
        raise CalibrationError(
            f"{source}: parameter {path!r}: the prior {prior.describe()} reaches outside the field's allowed "
            f"range [{lo:g}, inf) um{hint}"
        )


def _check_statistics(spec: CalibrationSpec, base: Scenario, source: str) -> None:
    lacking = scenario_errors("statistic", {s: FAST.get(s) or SLOW[s] for s in spec.statistics}, base)
    if lacking:  # what each measure needs is declared in microswim.analysis.measures
        raise CalibrationError(f"{source}: {lacking[0]}")
    if not base.microswimmers and not base.free_bacteria:
        raise CalibrationError(f"{source}: the base scenario has no bodies to track")
    if "position" not in base.simulation.record:
        raise CalibrationError(f"{source}: the base scenario must record 'position' (simulation.record)")


def _bootstrap_sigma(plan: SummaryPlan, ts: TrackSet, n_boot: int, rng) -> np.ndarray:
    """Standard deviation of every statistic over ``n_boot`` resamples of whole tracks."""
    boots = np.array(
        [
            plan.vector(plan.evaluate(ts, np.bincount(rng.integers(0, ts.n, ts.n), minlength=ts.n)))
            for _ in range(n_boot)
        ]
    )
    with np.errstate(invalid="ignore"):
        sigma = np.nanstd(boots, axis=0, ddof=1)
    labels = plan.labels()
    for name, angles in (("angle_histogram", ts.angles), ("turn_angle_histogram", ts.turns)):
        if name in plan.statistics:  # an empty bin has no spread: floor at one angle's share
            n_ang = max(sum(len(a) for a in angles), 1)
            hist = np.array([lab.startswith(name + "[") for lab in labels])
            sigma[hist] = np.maximum(sigma[hist], 1.0 / n_ang)
    bad = [lab for lab, s in zip(labels, sigma) if not (np.isfinite(s) and s > 0)]
    if bad:
        raise CalibrationError(
            f"statistic(s) {bad} have no spread over {n_boot} bootstrap resamples of the target "
            f"tracks, so they cannot be weighted by their uncertainty; leave them out"
        )
    return sigma


def _observation(spec: CalibrationSpec, base: Scenario, source: str) -> Observation | None:
    """The [observation] table, validated, and checked against the base scenario before anything runs:
    the view must meet the region the bodies are in (the box, or where they start in open fluid)."""
    if spec.observation is None:
        return None
    try:
        obs = observation_from_dict(spec.observation, f"{source} [observation]")
    except ObservationError as e:
        raise CalibrationError(str(e)) from None
    box = base.environment.box
    regions = []
    if box is not None:
        regions.append(("the box", box.low, box.high))
    else:
        for kind, groups in (("microswimmers", base.microswimmers), ("free_bacteria", base.free_bacteria)):
            for i, g in enumerate(groups):
                if isinstance(g.position, StartRegion):
                    regions.append((f"{kind}[{i}]'s start region", *g.position.bounds()))
                else:
                    p = np.atleast_2d(np.asarray((0.0, 0.0, 0.0) if g.position is None else g.position, float))
                    regions.append((f"{kind}[{i}]'s start position(s)", p.min(axis=0), p.max(axis=0)))
    for what, lo, hi in regions:
        if not view_overlaps(obs, lo, hi):
            vlo, vhi = obs.view.bounds()
            raise CalibrationError(
                f"{source}: observation.view {list(vlo)} .. {list(vhi)} um does not overlap {what} "
                f"{np.asarray(lo).tolist()} .. {np.asarray(hi).tolist()} um; start the bodies around the view "
                "(position = {low, high}) or move the view"
            )
    if obs.duration is not None and obs.start + obs.duration > base.simulation.duration * (1 + 1e-9):
        raise CalibrationError(
            f"{source}: observation: the recording [{obs.start:g}, {obs.start + obs.duration:g}] s ends after "
            f"the base simulation ({base.simulation.duration:g} s)"
        )
    return obs


def _whole_frames(obs: Observation, base: Scenario, source: str) -> None:
    """The frame interval (default: the record interval) and the exposure must be whole numbers of
    record intervals, the frame interval at least one and the exposure at most the frame interval."""
    h = base.simulation.record_interval
    frame = obs.frame_interval if obs.frame_interval is not None else h
    for name, v in (("frame_interval", frame), ("exposure", obs.exposure)):
        k = v / h
        if abs(k - round(k)) > 1e-6 * max(1.0, k) or (name == "frame_interval" and round(k) < 1):
            raise CalibrationError(
                f"{source}: observation.{name} = {v:g} s is not a whole multiple of the base scenario's "
                f"record interval ({h:g} s, simulation.record_interval)"
            )
    if obs.exposure > frame * (1 + 1e-9):
        raise CalibrationError(
            f"{source}: observation.exposure = {obs.exposure:g} s is longer than the frame interval ({frame:g} s)"
        )


def _longest_seen(obs: Observation | None, base: Scenario) -> float:
    """The longest track the observation can give, s (the run's duration without one)."""
    if obs is None:
        return base.simulation.duration
    rec = obs.duration if obs.duration is not None else base.simulation.duration - obs.start
    return min(rec, obs.max_duration) if obs.max_duration is not None else rec


def _prior_median(prior: Prior) -> float:
    if prior.prior == "uniform":
        return 0.5 * (prior.low + prior.high)
    if prior.prior == "loguniform":
        return math.sqrt(prior.low * prior.high)
    lo, hi = prior.support()
    return min(max(prior.mean, lo), hi)


def _size_population(spec, base: Scenario, obs, plan, n_tracks: int | None, source: str):
    """The base scenario with its groups' counts scaled so that a pilot simulation (the base at the
    priors' medians, seed ``inference.seed``) sees ``n_tracks`` tracks that pass the selection (before
    ``max_tracks``), in expectation: count_g -> ceil(count_g n_tracks / seen). Returns (base, record)."""
    if obs is None or n_tracks is None:
        return base, None
    medians = {p: _prior_median(pr) for p, pr in spec.parameters.items() if p not in OBSERVATION_PARAMETERS}
    pilot = point_scenario(base.to_dict(), medians, spec.inference.seed, source, "parameter", CalibrationError)
    seen = observe(*simulate_positions(pilot), obs.model_copy(update={"max_tracks": None}), allow_empty=True)
    passed = seen.counts["kept"]
    bodies = seen.counts["bodies"]
    if passed == 0:
        raise CalibrationError(
            f"{source}: a pilot simulation at the priors' medians sees no track that passes the observation's "
            f"selection ({seen.describe()}); widen the view, lengthen the run or relax min_duration"
        )
    factor = n_tracks / passed
    data = base.to_dict()
    counts = {}
    for kind in ("microswimmers", "free_bacteria"):
        for i, g in enumerate(data.get(kind, [])):
            new = max(1, math.ceil(g["count"] * factor))
            counts[f"{kind}.{i}.count"] = {"pilot": g["count"], "sized": new}
            g["count"] = new
    try:
        sized = Scenario.model_validate(data)
    except ValidationError as e:
        raise CalibrationError(f"{source}: the population sized to {n_tracks} tracks is invalid: {e}") from None
    record = {
        "target_tracks": int(n_tracks),
        "pilot_bodies": int(bodies),
        "pilot_tracks_passing": int(passed),
        "pilot_parameters": medians,
        "counts": counts,
        "rule": "count_g -> ceil(count_g * target_tracks / pilot_tracks_passing); at most target_tracks are kept "
        "per simulation (a random subset)",
    }
    return sized, record


def _plan_noise(spec: CalibrationSpec, obs: Observation | None, source: str):
    """The plan's ``noise`` and ``exposure_s`` from ``statistics_options.noise`` (the exposure: the
    observation's, 0 without one)."""
    choice = spec.statistics_options.noise
    exposure = obs.exposure if obs is not None else 0.0
    if choice is None:
        return None, 0.0
    if choice == "observation":
        if obs is None:
            raise CalibrationError(
                f"{source}: statistics_options.noise = 'observation' takes the noise from the [observation] table, "
                "but the file has none; add one, or give noise = 'estimate' or [lateral, axial] um"
            )
        return (obs.noise_lateral, obs.noise_axial), exposure
    if choice == "estimate":
        return "estimate", exposure
    return (float(choice[0]), float(choice[1])), exposure


def _plan(
    spec: CalibrationSpec, base: Scenario, default_max_lag_s: float, dt: float, source: str, obs=None
) -> SummaryPlan:
    """The statistics plan: the options of the file, the largest MSD lag (``msd_max_lag_s`` or the
    default, s) in frames of ``dt`` (the frame interval, s), the noise model (:func:`_plan_noise`)
    and, when the base has a box, its walls along the gradient axis (the ligand's direction); the
    axis is x otherwise."""
    opts = spec.statistics_options
    noise, exposure = _plan_noise(spec, obs, source)
    if opts.turn_step_s is not None and any(FAST.get(s) == "turning" for s in spec.statistics):
        try:
            turn_step_frames(opts.turn_step_s, dt)
        except AnalysisInputError as e:
            raise CalibrationError(f"{source}: statistics_options.turn_step_s: {e}") from None
    axis, box = "x", None
    if base.environment.box is not None:
        d = getattr(base.environment.ligand, "direction", "x")
        axis = d if isinstance(d, str) else "xyz"[int(np.argmax(np.abs(d)))]
        k = "xyz".index(axis)
        box = (base.environment.box.low[k], base.environment.box.high[k])
    max_lag = opts.msd_max_lag_s if opts.msd_max_lag_s is not None else default_max_lag_s
    return SummaryPlan(
        tuple(spec.statistics),
        int(math.floor(max_lag / dt + 1e-9)),
        opts.msd_lags,
        opts.angle_bins,
        opts.min_angle_deg,
        opts.period_s,
        box,
        axis,
        dt=dt,
        turn_step_s=opts.turn_step_s,
        turn_min_displacement_um=opts.turn_min_displacement_um,
        noise=noise,
        exposure_s=exposure,
        noise_corrects=tuple(opts.noise_corrects),
        segmentation=opts.segmentation,
    )


def calibration_from_dict(
    data: dict[str, Any],
    source: str = "(dict)",
    folder: Path | None = None,
    *,
    budget: int | None = None,
    method: str | None = None,
) -> Calibration:
    """Validate a calibration given as a dict (the parsed TOML); compute the targets and their
    uncertainties. ``budget`` and ``method`` override ``[inference]``. Raises CalibrationError."""
    if budget is not None or method is not None:
        inf = dict(data.get("inference", {}))
        inf.update({k: v for k, v in (("budget", budget), ("method", method)) if v is not None})
        data = {**data, "inference": inf}
    try:
        spec = CalibrationSpec.model_validate(data)
    except ValidationError as err:
        raise CalibrationError(error_text(err, source, "calibration file", _ALLOWED)) from None
    base = resolve_base(spec.base, folder, source, CalibrationError)
    for path, prior in spec.parameters.items():
        if not path.startswith("observation."):
            _check_parameter(base, path, prior, source)
    _check_statistics(spec, base, source)
    obs = _observation(spec, base, source)
    for path, prior in spec.parameters.items():
        if path.startswith("observation."):
            _check_observation_parameter(obs, path, prior, source)
    dt = base.simulation.record_interval  # the frame interval of the statistics, s
    if obs is not None:
        _whole_frames(obs, base, source)
        if obs.frame_interval is not None and not math.isclose(obs.frame_interval, dt, rel_tol=1e-9):
            dt = obs.frame_interval
    if spec.targets.table is not None:
        return _table_calibration(spec, base, obs, dt, source)
    return _tracks_calibration(spec, base, obs, dt, folder, source)


def _table_calibration(spec: CalibrationSpec, base: Scenario, obs, dt: float, source: str) -> Calibration:
    """The calibration against a [targets.table] of statistics with their errors."""
    vec = [s for s in spec.statistics if s in VECTORS]
    if vec:
        raise CalibrationError(
            f"{source}: the vector statistic(s) {vec} need measured tracks ([targets.tracks]); "
            f"a [targets.table] gives scalars only"
        )
    missing = [s for s in spec.statistics if s not in spec.targets.table]
    extra = [s for s in spec.targets.table if s not in spec.statistics]
    if missing:
        raise CalibrationError(f"{source}: [targets.table] has no value for statistic(s) {missing}")
    if extra:
        raise CalibrationError(
            f"{source}: [targets.table] gives {extra}, which are not in 'statistics' "
            f"({spec.statistics}); add them there or remove them"
        )
    plan = _plan(spec, base, _longest_seen(obs, base) / 2, dt, source, obs)
    values = {s: spec.targets.table[s].value for s in spec.statistics}
    sigma = np.array([spec.targets.table[s].error for s in spec.statistics])
    base, population = _size_population(spec, base, obs, plan, obs.max_tracks if obs else None, source)
    return Calibration(spec, base, plan, plan.vector(values), sigma, values, None, source, obs, population)


def _check_target_tracks(tracks: pd.DataFrame, spec: CalibrationSpec, base: Scenario, obs, dt: float, source: str):
    """The target tracks against the set-up: frame interval, dimensions, number and length.
    Returns (number of tracks, longest track in s)."""
    data_dt = float(tracks.attrs["frame_interval_s"])
    if not math.isclose(data_dt, dt, rel_tol=1e-6):
        raise CalibrationError(
            f"{source}: the target tracks' frame interval is {data_dt:g} s but the "
            + (
                f"observation's is {dt:g} s (observation.frame_interval); make them equal"
                if obs is not None and obs.frame_interval is not None
                else f"base scenario records every {dt:g} s (simulation.record_interval); make them equal"
                + (" or give observation.frame_interval" if obs is not None else "")
            )
        )
    dims = len(tracks.attrs["dims"])
    if obs is not None and dims != len(obs.dims):
        raise CalibrationError(
            f"{source}: the target tracks are {dims}D but the observation's "
            f"{obs.view.kind} view gives {len(obs.dims)}D tracks ({', '.join(obs.dims)})"
        )
    n_tracks = tracks["particle"].nunique()
    if n_tracks < 5:
        raise CalibrationError(
            f"{source}: {n_tracks} target track(s): too few to bootstrap the statistics' "
            f"uncertainties (need at least 5)"
        )
    longest = float(tracks.groupby("particle")["t"].agg(np.ptp).max())
    if base.simulation.duration < longest * (1 - 1e-9):
        raise CalibrationError(
            f"{source}: base simulation.duration ({base.simulation.duration:g} s) is shorter than "
            f"the longest target track ({longest:g} s)"
        )
    if longest < 20 * dt:
        raise CalibrationError(
            f"{source}: the longest target track has {longest / dt + 1:.0f} frames; the statistics need at least 21"
        )
    has = {THREE_D.name} if dims == 3 else set()
    lacking = tracks_errors("statistic", {s: FAST.get(s) or SLOW[s] for s in spec.statistics}, has, among=(THREE_D,))
    if lacking:  # the channel comes from the base scenario (checked above), the dimensions from the tracks
        raise CalibrationError(f"{source}: the target tracks are {dims}D: {'; '.join(lacking)}")
    return n_tracks, longest


def _tracks_calibration(spec: CalibrationSpec, base: Scenario, obs, dt: float, folder, source: str) -> Calibration:
    """The calibration against measured [targets.tracks], their statistics' errors bootstrapped."""
    tt = spec.targets.tracks
    path = Path(tt.file)
    if not path.is_absolute() and folder is not None:
        path = folder / path
    tracks = read_tracks(path, tt)
    n_tracks, longest = _check_target_tracks(tracks, spec, base, obs, dt, source)
    plan = _plan(spec, base, longest / 2, dt, source, obs)
    ts = plan.pieces(tracks)
    values = plan.evaluate(ts)
    vec = plan.vector(values)
    bad = [lab for lab, v in zip(plan.labels(), vec) if not np.isfinite(v)]
    if bad:
        raise CalibrationError(
            f"{source}: statistic(s) {bad} cannot be computed from the target tracks "
            f"({n_tracks} tracks, longest {longest:g} s): too short or too few for them"
        )
    sigma = _bootstrap_sigma(plan, ts, tt.bootstrap, np.random.default_rng(spec.inference.seed))
    base, population = _size_population(spec, base, obs, plan, (obs.max_tracks or n_tracks) if obs else None, source)
    if obs is not None and obs.max_tracks is None:  # as many simulated tracks as the data have
        obs = obs.model_copy(update={"max_tracks": n_tracks})
    return Calibration(spec, base, plan, vec, sigma, values, ts, source, obs, population)


def load_calibration(path: str | Path, *, budget: int | None = None, method: str | None = None) -> Calibration:
    """Read and validate a calibration file (see the module docstring)."""
    path = Path(path)
    data = read_toml(path, "calibration", CalibrationError)
    return calibration_from_dict(data, source=str(path), folder=path.parent, budget=budget, method=method)
