"""The whole scenario, and loading one from a file, a TOML string or a dict with named errors."""

from __future__ import annotations

import hashlib
import json
import math
import tomllib
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import Field, ValidationError, model_validator

from ..base.errors import allowed_keys, error_text, union_tag
from ..base.toml import dumps_toml
from .biology import FreeBacteria, Microswimmers, Pathway, StartRegion
from .common import ScenarioError, _Model, _prune_extensions
from .environment import Environment
from .simulation import Fluid, Simulation


class Scenario(_Model):
    name: str = Field("scenario", description="short name")
    description: str = Field("", description="free text")
    simulation: Simulation
    fluid: Fluid = Field(default_factory=Fluid)
    pathway: Pathway = Field(default_factory=Pathway)
    environment: Environment = Field(default_factory=Environment)
    microswimmers: tuple[Microswimmers, ...] = Field(
        (), description="groups of microswimmers ([[microswimmers]] tables)"
    )
    free_bacteria: tuple[FreeBacteria, ...] = Field(
        (), description="groups of free bacteria ([[free_bacteria]] tables)"
    )

    @model_validator(mode="after")
    def _agents(self) -> "Scenario":
        if not self.microswimmers and not self.free_bacteria:
            raise ValueError("a scenario needs at least one [[microswimmers]] or [[free_bacteria]] group")
        box = self.environment.box
        for kind, groups in (("microswimmers", self.microswimmers), ("free_bacteria", self.free_bacteria)):
            for i, g in enumerate(groups):
                if g.position == "random" and box is None:
                    raise ValueError(
                        f"{kind}[{i}].position = 'random' needs an [environment.box]; in open fluid give a start "
                        "region instead: position = {low = [x, y, z], high = [x, y, z]} or {center = [x, y, z], "
                        "radius = R} (um)"
                    )
                if isinstance(g.position, StartRegion) and box is not None:
                    lo, hi = g.position.bounds()
                    if (lo < np.asarray(box.low)).any() or (hi > np.asarray(box.high)).any():
                        raise ValueError(
                            f"{kind}[{i}].position: the start region {lo.tolist()} .. {hi.tolist()} um is not "
                            f"inside the box {list(box.low)} .. {list(box.high)} um"
                        )
                if box is not None and kind == "microswimmers":
                    span = min(hi - lo for lo, hi in zip(box.low, box.high))
                    if 2 * g.radius >= span:
                        raise ValueError(
                            f"{kind}[{i}].radius = {g.radius} um does not fit in the box (smallest side {span} um)"
                        )
        self._representable()
        hyd = [i for i, g in enumerate(self.microswimmers) if g.wall_hydrodynamics]
        if hyd and box is None:
            raise ValueError(f"microswimmers[{hyd[0]}].wall_hydrodynamics needs an [environment.box] (its walls)")
        magnets = [i for i, g in enumerate(self.microswimmers) if g.magnetic_moment is not None]
        if magnets and self.environment.magnetic_field is None:
            raise ValueError(f"microswimmers[{magnets[0]}].magnetic_moment needs an [environment.magnetic_field]")
        if self.environment.magnetic_field is not None and not magnets:
            raise ValueError("environment.magnetic_field acts on nothing: no microswimmer group has a magnetic_moment")
        return self

    def _representable(self) -> None:
        """Refuse sizes whose drag or mobility overflows a float64 (the bead's rotational drag
        grows as R^3: radius = 1e300 um) or vanishes, before anything runs."""
        eta = self.fluid.viscosity
        groups = [
            (
                "microswimmers",
                i,
                g,
                g.radius,
                (("translational", 6.0, 1, g.drag_factor_translation), ("rotational", 8.0, 3, g.drag_factor_rotation)),
            )
            for i, g in enumerate(self.microswimmers)
        ]
        groups += [
            ("free_bacteria", i, g, g.brownian_radius, (("translational", 6.0, 1, 1.0),))
            for i, g in enumerate(self.free_bacteria)
            if g.brownian
        ]
        for kind, i, g, R, drags in groups:
            field = "radius" if kind == "microswimmers" else "brownian_radius"
            for what, c, power, factor in drags:
                try:
                    drag = c * math.pi * eta * R**power * factor
                    ok = 0.0 < drag < math.inf and 0.0 < 1.0 / drag < math.inf
                except (OverflowError, ZeroDivisionError):
                    ok = False
                if not ok:
                    raise ValueError(
                        f"{kind}[{i}].{field} = {R:g} um with fluid.viscosity = {eta:g} pN s/um^2: the {what} drag "
                        f"{c:g} pi eta R^{power} is not a representable number (its mobility would be 0 or infinite); "
                        "allowed: sizes and a viscosity whose drag and mobility are finite and non-zero"
                    )

    def to_dict(self) -> dict[str, Any]:
        return _prune_extensions(self, self.model_dump(mode="json", exclude_none=True))

    def to_toml(self) -> str:
        return dumps_toml(self.to_dict())

    def identity(self) -> str:
        """A hash of the full scenario (sorted keys), e.g. to name a sweep point."""
        blob = json.dumps(self.to_dict(), sort_keys=True).encode()
        return hashlib.sha256(blob).hexdigest()[:16]


#: the places pydantic adds to a scenario error's location that are not the file's: the kinds of a
#: field's discriminated union (``[environment.ligand] kind = "uniform"``)
_FIELD_KINDS = ("uniform", "linear", "exponential_profile", "gaussian", "step", "ramp", "grid", "diffusing_source")


def _format_errors(err: ValidationError, source: str) -> str:
    return error_text(
        err,
        source,
        "scenario",
        lambda loc: allowed_keys(Scenario, loc),
        drop=lambda p: p in _FIELD_KINDS or union_tag(p),
        keyed=(),
        brackets=True,
    )


def scenario_from_dict(data: dict[str, Any], source: str = "(dict)", base: str | Path | None = None) -> Scenario:
    """Validate a scenario given as a dict (the parsed TOML); ``base``: folder for relative file paths (grid fields)."""
    try:
        return Scenario.model_validate(data, context={"base": str(base)} if base is not None else None)
    except ValidationError as err:
        raise ScenarioError(_format_errors(err, source)) from None


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a TOML scenario file; raise :class:`ScenarioError` with a clear message."""
    path = Path(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise ScenarioError(f"scenario file not found: {path}") from None
    except OSError as e:
        raise ScenarioError(f"cannot read scenario file {path}: {e.strerror}") from None
    return scenario_from_toml(text, source=str(path), base=path.parent)


def scenario_from_toml(text: str, source: str = "(string)", base: str | Path | None = None) -> Scenario:
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ScenarioError(f"invalid TOML in {source}: {e}") from None
    return scenario_from_dict(data, source, base)


def as_scenario(value: Scenario | dict | str | Path) -> Scenario:
    """A :class:`Scenario` from a Scenario (itself), a dict (:func:`scenario_from_dict`) or the
    path of a TOML file (:func:`load_scenario`); anything else is a :class:`ScenarioError` that
    says what is allowed."""
    if isinstance(value, Scenario):
        return value
    if isinstance(value, dict):
        return scenario_from_dict(value)
    if isinstance(value, (str, Path)):
        return load_scenario(value)
    raise ScenarioError(
        f"a scenario is a Scenario, a dict of its sections or the path of a TOML file, not {type(value).__name__}"
    )
