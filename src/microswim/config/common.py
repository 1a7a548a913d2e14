"""The scenario records' base, its error and the small validators every section uses."""

from __future__ import annotations

import math
from typing import Any, ClassVar

from pydantic import BaseModel, ConfigDict

from ..base.model import StrictModel

Vec3 = tuple[float, float, float]


class ScenarioError(ValueError):
    """A scenario (file or dict) that cannot be used; the message is meant for the user."""


class _Model(StrictModel):
    # StrictModel's strictness, and the defaults validated too
    model_config = ConfigDict(**StrictModel.model_config, validate_default=True)
    # extension fields (docs/extensions.md): left out of to_dict() at their defaults, so that a
    # scenario without extensions writes the same TOML and has the same identity() as before them
    EXTENSIONS: ClassVar[tuple[str, ...]] = ()


def _prune_extensions(model: BaseModel, data: Any) -> Any:
    """Drop extension fields at their default values from ``data`` (model_dump of ``model``)."""
    if not isinstance(model, _Model) or not isinstance(data, dict):
        return data
    for name in type(model).EXTENSIONS:
        if name in data and getattr(model, name) == type(model).model_fields[name].default:
            del data[name]
    for name, value in data.items():
        sub = getattr(model, name, None)
        if isinstance(sub, BaseModel):
            _prune_extensions(sub, value)
        elif isinstance(sub, tuple) and isinstance(value, list):
            for m, d in zip(sub, value):
                _prune_extensions(m, d)
    return data


def _unit_vector(v: Vec3, what: str) -> Vec3:
    n = math.sqrt(sum(c * c for c in v))
    if not n > 0 or not math.isfinite(n):
        raise ValueError(f"{what} must be a finite, non-zero 3-vector, got {list(v)}")
    return (v[0] / n, v[1] / n, v[2] / n)


AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}
