"""A scenario with fields set by dotted paths (:mod:`microswim.base.paths`), as sweeps, studies and
calibrations make their points, and the base scenario such a file names."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

from ..base.paths import PathError, scenario_location, set_path
from .common import ScenarioError
from .scenario import Scenario, load_scenario, scenario_from_dict

__all__ = ["point_scenario", "resolve_base"]


def point_scenario(
    base: dict[str, Any],
    params: dict[str, Any],
    seed: int | None,
    source: str,
    what: str = "axis",
    error: type[Exception] = ScenarioError,
) -> Scenario:
    """Validate the base scenario dict with ``params`` (path -> value) and ``seed`` set.

    Raises ``error`` (the caller's kind: SweepError, CalibrationError) naming the ``what`` (axis,
    parameter) and value that made the scenario invalid.
    """
    data = copy.deepcopy(base)
    for path, value in params.items():
        try:
            set_path(data, path, value)
        except PathError as e:
            raise error(f"{source}: {what} {path!r}: {e}") from None
    if seed is not None:
        data.setdefault("simulation", {})["seed"] = seed
    try:
        return scenario_from_dict(data, source="")
    except ScenarioError as e:
        msg = str(e).replace("invalid scenario :", "invalid scenario:")
        blamed = [
            p
            for p in params
            if f"  {scenario_location(p)}" in msg
            or f"  {scenario_location(p)}." in msg
            or f"  {scenario_location(p)}[" in msg
        ]
        who = ", ".join(f"{what} {p!r} = {params[p]!r}" for p in (blamed or params)) or "the base scenario"
        raise error(f"{source}: {who}: {msg}") from None


def resolve_base(
    base: str | dict[str, Any], folder: Path | None, source: str, error: type[Exception] = ScenarioError
) -> Scenario:
    """The base scenario of a sweep, study or calibration file ``source``: a scenario file (relative to
    ``folder``) or a table; raise ``error`` (the caller's kind: SweepError, CalibrationError) naming
    the file if it is invalid."""
    try:
        if isinstance(base, str):
            p = Path(base)
            if not p.is_absolute() and folder is not None:
                p = folder / p
            return load_scenario(p)
        return scenario_from_dict(base, source=f"{source} [base]")
    except ScenarioError as e:
        raise error(f"base scenario of {source}: {e}") from None
