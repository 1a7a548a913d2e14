"""Sweep files: a base scenario, axes over its fields, replicates with spawned seeds.

A sweep file is TOML, validated on load (unknown keys are errors; every error names the
axis or field, says what is wrong and what is allowed)::

    name = "fig7a"
    base = "../swarm_channel_fig5.toml"   # a scenario file (relative to this file), or
                                          # an inline [base] table holding a whole scenario
    mode = "grid"          # "grid": every combination of the axes; "zip": axes side by side
    replicates = 5         # runs per point, each with its own seed
    seed = 2017            # root seed: numpy.random.SeedSequence(seed).spawn(points * replicates)
    observables = ["cmc_steady", "speed_mean_um_s"]   # see microswim.sweep.observables

    [axes]                 # dotted path into the scenario -> values
    "environment.ligand.gradient" = { start = 0.001, stop = 10, num = 9, log = true }  # mM/mm
    "microswimmers.0.tilt_max_deg" = [0, 10, 20]                                    # a list

An axis is a list of values, or a table with ``values`` (a list), or a range: ``start``,
``stop`` and either ``num`` (evenly spaced, both ends included; ``log = true`` for
geometric spacing) or ``step`` (``start, start + step, ...`` up to ``stop`` inclusive);
``integer = true`` rounds a range to whole numbers. Values carry the unit of the field
they set (``microswim.config``).

Coupled fields (the paper's Figure 7b: bead radius and number of bacteria, one bacterium per
7 um^2 of surface) are *zipped*: axes given the same ``group = "name"`` advance together
(they must have the same length) while groups form a grid. ``mode = "zip"`` puts every axis
in one group. There is no expression language for derived fields: write the coupled values
out (the shipped ``examples/sweeps/fig7b_diameter.toml`` does, with the rule in a comment).

Seeds: point ``i`` (in grid order, the first axis varying slowest) and replicate ``r`` get
child ``i * replicates + r`` of ``SeedSequence(seed).spawn(points * replicates)``, turned
into a 63-bit integer ``simulation.seed``. Changing the axes renumbers the points and so
changes their seeds. Every seed is recorded in ``sweep.json``, the point files and the
results table.
"""

from __future__ import annotations

import copy
import itertools
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal, Union

import numpy as np
from pydantic import Field, ValidationError, field_validator, model_validator

from ..base import toml as base_toml
from ..base.errors import error_text
from ..base.model import StrictModel
from ..base.paths import PathError, canonical_keys, set_path
from ..base.seeds import spawn_seeds
from ..config import Scenario, point_scenario, resolve_base
from .errors import SweepError
from .observables import check_observables

#: the most runs (points x replicates) one sweep may hold
MAX_RUNS = 1_000_000

__all__ = [
    "SweepError",
    "Axis",
    "SweepSpec",
    "Point",
    "Sweep",
    "load_sweep",
    "sweep_from_dict",
    "with_overrides",
    "resolve_base",
    "read_toml",
    "point_scenario",
    "sweep_parts",
    "check_runs",
]


class Axis(StrictModel):
    """The values one scenario field takes (see the module docstring)."""

    values: list[Any] | None = Field(
        None, description="explicit values (numbers, strings, lists, tables), in the field's unit"
    )
    start: float | None = Field(None, description="range: first value")
    stop: float | None = Field(None, description="range: last value (included when reached)")
    num: int | None = Field(None, ge=1, le=MAX_RUNS, description="range: number of values")
    step: float | None = Field(None, gt=0, description="range: spacing (linear)")
    log: bool = Field(False, description="range with num: geometric spacing (start, stop > 0)")
    integer: bool = Field(False, description="range: round the values to whole numbers")
    group: str | None = Field(None, description="axes with the same group are zipped together")

    @model_validator(mode="before")
    @classmethod
    def _short(cls, v):
        if isinstance(v, list):
            return {"values": v}
        if not isinstance(v, dict):
            raise ValueError(
                f"an axis is a list of values or a table (values = [...], or start, stop and num or step), got {v!r}"
            )
        return v

    @model_validator(mode="after")
    def _one_form(self) -> "Axis":
        rng = [k for k in ("start", "stop", "num", "step") if getattr(self, k) is not None]
        if self.values is not None:
            if rng or self.log or self.integer:
                raise ValueError(
                    "give either 'values' or a range (start, stop, num|step), not both "
                    f"(got values and {rng or ['log/integer']})"
                )
            if not self.values:
                raise ValueError("'values' is empty")
            return self
        if self.start is None or self.stop is None:
            raise ValueError("an axis needs 'values' (a list) or a range with 'start' and 'stop'")
        if (self.num is None) == (self.step is None):
            raise ValueError("a range needs exactly one of 'num' (number of values) or 'step' (spacing)")
        if self.log:
            if self.num is None:
                raise ValueError("log = true needs 'num' (geometric spacing), not 'step'")
            if not (self.start > 0 and self.stop > 0):
                raise ValueError(
                    f"log = true needs start > 0 and stop > 0, got start = {self.start}, stop = {self.stop}"
                )
        if self.step is not None and self.stop < self.start:
            raise ValueError(f"with 'step', stop ({self.stop}) must be >= start ({self.start})")
        n = self.num if self.num is not None else (self.stop - self.start) / self.step + 1
        if n > MAX_RUNS:
            raise ValueError(f"the range has {n:.3g} values; an axis holds at most {MAX_RUNS}")
        return self

    def expand(self) -> list[Any]:
        """The axis' values as plain Python numbers or values."""
        if self.values is not None:
            return list(self.values)
        if self.num is not None:
            f = np.geomspace if self.log else np.linspace
            v = f(self.start, self.stop, self.num)
        else:
            n = int(math.floor((self.stop - self.start) / self.step * (1 + 1e-12) + 1e-9)) + 1
            v = self.start + self.step * np.arange(n)
        return [int(round(x)) for x in v] if self.integer else [float(x) for x in v]


class SweepSpec(StrictModel):
    """A validated sweep file (before the base scenario is loaded; see :class:`Sweep`)."""

    name: str = Field("sweep", description="short name")
    description: str = Field("", description="free text")
    base: Union[str, dict[str, Any]] = Field(
        description="scenario file (relative to the sweep file) or inline scenario table"
    )
    axes: dict[str, Axis] = Field(default_factory=dict, description="dotted scenario path -> values")
    mode: Literal["grid", "zip"] = Field("grid", description="grid: all combinations; zip: axes side by side")
    replicates: int = Field(1, ge=1, le=MAX_RUNS, description="runs per point, each with its own seed")
    seed: int = Field(0, ge=0, description="root seed of the per-run seeds (SeedSequence)")
    observables: list[str] = Field(
        ["cmc_steady", "speed_mean_um_s"],
        min_length=1,
        description="observables to collect (microswim.sweep.observables)",
    )

    @field_validator("axes")
    @classmethod
    def _paths(cls, v):
        return canonical_keys(v, "axis")

    @field_validator("observables")
    @classmethod
    def _observables(cls, v):
        check_observables(v)
        return v

    def groups(self) -> list[list[str]]:
        """Axis paths, grouped: each group is zipped, the groups form a grid."""
        if self.mode == "zip":
            return [list(self.axes)] if self.axes else []
        groups: dict[str, list[str]] = {}
        for path, axis in self.axes.items():
            groups.setdefault(axis.group or f"\0{path}", []).append(path)
        return list(groups.values())


@dataclass(frozen=True)
class Point:
    """One run of a sweep: a point of the grid and one replicate.

    ``params`` maps each axis path to its value here; ``identity`` is the hash of the full
    scenario, seed included (``Scenario.identity``), which names the point's file.
    """

    index: int
    params: dict[str, Any]
    replicate: int
    seed: int
    scenario: Scenario = field(repr=False)
    #: a posterior sweep's run (:mod:`.posterior`): ``kind`` ("draw" or "median"), ``draw`` (the
    #: draw's index, None for a run at the posterior median), ``particle`` (the posterior row drawn,
    #: None at the median) and ``values`` (calibrated path -> value set); empty in a plain sweep
    sample: dict[str, Any] = field(default_factory=dict)

    @property
    def identity(self) -> str:
        return self.scenario.identity()


_ALLOWED = {(): list(SweepSpec.model_fields), ("axes", "*"): list(Axis.model_fields)}


@dataclass(frozen=True)
class Sweep:
    """A sweep ready to run: the spec, its base scenario and every point, each validated."""

    spec: SweepSpec
    base: Scenario
    points: tuple[Point, ...]
    source: str = "(dict)"
    #: a posterior sweep's draws (:func:`.posterior.posterior_sweep`, JSON-able); None in a plain sweep
    posterior: dict[str, Any] | None = None

    @property
    def axes(self) -> list[str]:
        return list(self.spec.axes)

    def plan(self) -> dict[str, Any]:
        """A JSON-able record of the sweep: spec, base scenario and every point's seed."""
        return {
            "name": self.spec.name,
            "source": self.source,
            "spec": self.spec.model_dump(mode="json"),
            "axes": {
                p: {"values": a.expand(), "log": a.log, "group": g}
                for g, paths in enumerate(self.spec.groups())
                for p in paths
                for a in [self.spec.axes[p]]
            },
            "observables": list(self.spec.observables),
            "base": self.base.to_dict(),
            "points": [
                {
                    "index": p.index,
                    "replicate": p.replicate,
                    "seed": p.seed,
                    "identity": p.identity,
                    "params": p.params,
                    **({"sample": p.sample} if p.sample else {}),
                }
                for p in self.points
            ],
            **({"posterior": self.posterior} if self.posterior is not None else {}),
        }


def _combinations(spec: SweepSpec, source: str) -> list[dict[str, Any]]:
    per_group = []
    for paths in spec.groups():
        vals = {p: spec.axes[p].expand() for p in paths}
        lengths = {p: len(v) for p, v in vals.items()}
        if len(set(lengths.values())) > 1:
            what = "mode = 'zip'" if spec.mode == "zip" else f"group {spec.axes[paths[0]].group!r}"
            raise SweepError(
                f"{source}: zipped axes ({what}) must have the same number of values, got "
                + ", ".join(f"{p!r}: {n}" for p, n in lengths.items())
            )
        n = next(iter(lengths.values()))
        per_group.append([{p: vals[p][i] for p in paths} for i in range(n)])
    return [dict(kv for d in combo for kv in d.items()) for combo in itertools.product(*per_group)]


def check_runs(n_points: int, per_point: int, what: str, source: str) -> None:
    """Refuse more than :data:`MAX_RUNS` runs (``n_points`` x ``per_point`` ``what``)."""
    if n_points * per_point > MAX_RUNS:
        raise SweepError(
            f"{source}: {n_points} point(s) x {per_point} {what} = {n_points * per_point} "
            f"runs; a sweep holds at most {MAX_RUNS} (split it, or use `microswim optimize` to search a large space)"
        )


def sweep_parts(data: dict[str, Any], source: str, folder: Path | None) -> tuple[SweepSpec, Scenario, list[dict]]:
    """The validated spec of a sweep dict, its base scenario and its design points (axis path
    -> value, in grid order); raises :class:`SweepError`."""
    try:
        spec = SweepSpec.model_validate(data)
    except ValidationError as err:
        raise SweepError(error_text(err, source, "sweep", _ALLOWED)) from None
    base = resolve_base(spec.base, folder, source, SweepError)
    check_observables(spec.observables, base, source)
    return spec, base, _combinations(spec, source)


def sweep_from_dict(data: dict[str, Any], source: str = "(dict)", folder: Path | None = None) -> Sweep:
    """Validate a sweep given as a dict (the parsed TOML) and every scenario it makes.

    Every point is validated as a full scenario here, before anything runs, so a bad axis
    value is reported up front with its axis name. Raises :class:`SweepError`.
    """
    spec, base, combos = sweep_parts(data, source, folder)
    check_runs(len(combos), spec.replicates, "replicate(s)", source)
    seeds = spawn_seeds(spec.seed, len(combos) * spec.replicates)
    base_dict = base.to_dict()
    points = []
    for i, params in enumerate(combos):
        for r in range(spec.replicates):
            seed = seeds[i * spec.replicates + r]
            points.append(Point(i, params, r, seed, point_scenario(base_dict, params, seed, source, error=SweepError)))
    return Sweep(spec, base, tuple(points), source)


def read_toml(path: str | Path, what: str = "sweep", **overrides) -> dict[str, Any]:
    """Parse the TOML file ``path`` (a ``what`` file), applying :func:`with_overrides`;
    raise :class:`SweepError` if it is missing or not TOML."""
    data = base_toml.read_toml(path, what, SweepError)
    return with_overrides(data, Path(path).parent, **overrides) if overrides else data


def load_sweep(path: str | Path, **overrides) -> Sweep:
    """Read and validate a sweep file; ``overrides`` go to :func:`with_overrides`."""
    data = read_toml(path, "sweep", **overrides)
    return sweep_from_dict(data, source=str(path), folder=Path(path).parent)


def with_overrides(
    data: dict[str, Any],
    folder: Path | None = None,
    *,
    set_base: dict[str, Any] | None = None,
    replicates: int | None = None,
    max_values: int | None = None,
) -> dict[str, Any]:
    """A copy of a sweep (or study) dict with its base scenario inlined and changed
    (only where something is given: ``None`` leaves it).

    set_base: dotted scenario path -> value, applied to the base (e.g. a smaller ``count``
    or ``simulation.duration`` for a quick trial). replicates: replaces the number of
    replicates. max_values: keep only the first ``max_values`` values of every axis (a
    range becomes its first values). Used by the CLI's ``--set`` and by the tests.
    """
    data = copy.deepcopy(data)
    if set_base:
        base = data.get("base")
        if isinstance(base, str):
            base = read_toml(
                Path(base) if Path(base).is_absolute() or folder is None else folder / base, "base scenario"
            )
        if not isinstance(base, dict):
            raise SweepError("the file has no 'base' scenario to override")
        for k, v in set_base.items():
            try:
                set_path(base, k, v)
            except PathError as e:
                raise SweepError(f"--set {k}: {e}") from None
        data["base"] = base
    if replicates is not None:
        data["replicates"] = replicates
    if max_values is not None:
        for k, ax in list(data.get("axes", {}).items()):
            try:
                vals = Axis.model_validate(ax).expand()
            except ValidationError:
                continue  # reported by the full validation
            data["axes"][k] = {
                "values": vals[:max_values],
                **{f: ax[f] for f in ("group",) if isinstance(ax, dict) and f in ax},
            }
    return data
