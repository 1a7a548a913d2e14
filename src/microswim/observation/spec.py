"""The ``[observation]`` table: how a microscope sees a simulation (units and ranges in each field).

One table, read by ``microswim observe RESULT.nc --observation OBS.toml`` and, as the
``[observation]`` table of a calibration file, applied to every simulation of ``calibrate``::

    [observation]
    frame_interval = 0.05          # s
    exposure = 0.01                # s
    noise_lateral = 0.1            # um
    noise_axial = 0.5              # um
    min_duration = 4.0             # s
    [observation.view]
    kind = "box"                   # holographic: a 3D view volume
    low = [0, 0, 0]
    high = [110, 110, 110]

The processing itself is :func:`microswim.observation.microscope.observe`.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path
from typing import Annotated, Literal, Union

from pydantic import Field, ValidationError, model_validator

from ..base.errors import error_text
from ..base.model import StrictModel
from ..config import Vec3

__all__ = ["BoxView", "Observation", "ObservationError", "WidefieldView", "load_observation", "observation_from_dict"]


class ObservationError(ValueError):
    """An observation table or its use that cannot work; the message names the field."""


class _View(StrictModel):
    """A view: its high corner above its low one on every axis."""

    @model_validator(mode="after")
    def _size(self):
        if not all(hi > lo for lo, hi in zip(self.low, self.high)):
            raise ValueError(f"every component of high {list(self.high)} must exceed low {list(self.low)}")
        return self


class BoxView(_View):
    """A 3D view volume, axis-aligned in the lab frame (digital holographic microscopy: the paper's
    is 110 x 110 x 110 um^3; confocal or light-sheet stacks). Tracks are 3D (x, y, z)."""

    kind: Literal["box"] = "box"
    low: Vec3 = Field(description="low corner of the view, um")
    high: Vec3 = Field(description="high corner of the view, um (sides typically 50-500 um)")

    @property
    def dims(self) -> tuple[str, ...]:
        return ("x", "y", "z")

    def bounds(self) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
        """The region seen, (low, high) um."""
        return self.low, self.high


class WidefieldView(_View):
    """A 2D field of view in the xy plane with a depth of field about a focal plane (widefield or
    phase-contrast microscopy, what most labs have): a body is seen while |z - focal_z| <= depth / 2.
    Tracks are 2D (x, y)."""

    kind: Literal["widefield"] = "widefield"
    low: tuple[float, float] = Field(description="low corner of the field of view (x, y), um")
    high: tuple[float, float] = Field(description="high corner of the field of view (x, y), um (sides 50-1000 um)")
    focal_z: float = Field(0.0, description="height of the focal plane, um")
    depth_of_field: float = Field(
        gt=0, description="full depth of the slice in which a body is seen and tracked, um (about 2-20 um for 10x-60x)"
    )

    @property
    def dims(self) -> tuple[str, ...]:
        return ("x", "y")

    def bounds(self) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
        h = self.depth_of_field / 2
        return (*self.low, self.focal_z - h), (*self.high, self.focal_z + h)


View = Annotated[Union[BoxView, WidefieldView], Field(discriminator="kind")]


class Observation(StrictModel):
    """How the microscope sees the simulated bodies (see :func:`microswim.observation.microscope.observe`)."""

    view: View
    periodic: Union[float, Vec3, None] = Field(
        None,
        description="repeat the view every this many um along x, y, z (a lattice of views; each at least the view's "
        "side): one simulated body then stands for a uniform population of density count / (its cell volume), and "
        "a small simulation fills the view as an experiment does; none = one view",
    )
    start: float = Field(0.0, ge=0, description="start of the recording, s of simulated time")
    duration: float | None = Field(None, gt=0, description="length of the recording, s (default: to the run's end)")
    frame_interval: float | None = Field(
        None,
        gt=0,
        description="time between camera frames, s (a whole multiple of the record interval; default the record "
        "interval; cameras give 0.001-0.1 s)",
    )
    exposure: float = Field(
        0.0,
        ge=0,
        description="exposure time, s (0 to frame_interval, a whole multiple of the record interval): each position "
        "is the average over [t, t + exposure] (motion blur)",
    )
    noise_lateral: float = Field(
        0.0, ge=0, description="localisation noise in x and y, standard deviation, um (0.01-0.5)"
    )
    noise_axial: float = Field(
        0.0,
        ge=0,
        description="localisation noise in z (box views), standard deviation, um (0.05-2: holography's is worse)",
    )
    min_duration: float = Field(0.0, ge=0, description="shortest track kept, s (tracks shorter are dropped)")
    max_duration: float | None = Field(None, gt=0, description="longest track kept, s (tracks longer are dropped)")
    max_tracks: int | None = Field(
        None, ge=1, description="at most this many tracks, chosen among those kept by 'choose'"
    )
    choose: Literal["random", "longest"] = Field(
        "random", description="which tracks max_tracks keeps: a uniformly random subset, or the longest ones"
    )
    seed: int = Field(0, ge=0, description="seed of the noise and of the random choice")

    @model_validator(mode="before")
    @classmethod
    def _kind(cls, data):
        """A view without 'kind' is a widefield view if it has a depth_of_field, else a box."""
        if isinstance(data, dict) and isinstance(data.get("view"), dict) and "kind" not in data["view"]:
            view = data["view"]
            data = {**data, "view": {**view, "kind": "widefield" if "depth_of_field" in view else "box"}}
        return data

    @model_validator(mode="after")
    def _consistent(self) -> "Observation":
        if self.frame_interval is not None and self.exposure > self.frame_interval * (1 + 1e-9):
            raise ValueError(
                f"exposure ({self.exposure:g} s) is longer than the frame interval ({self.frame_interval:g} s); "
                "a camera cannot expose longer than a frame"
            )
        if self.max_duration is not None and self.max_duration < self.min_duration:
            raise ValueError(f"max_duration ({self.max_duration:g} s) is below min_duration ({self.min_duration:g} s)")
        if self.periodic is not None:
            if not all(v > 0 for v in self.spacing()):
                raise ValueError(f"periodic spacing must be positive, um (got {self.periodic})")
            lo, hi = self.view.bounds()
            side = [b - a for a, b in zip(lo, hi)]
            p = self.spacing()
            short = [
                f"{a}: {pi:g} < {s:g}" for a, pi, s in zip("xyz", p, side) if math.isfinite(pi) and pi < s * (1 - 1e-12)
            ]
            if short:
                raise ValueError(f"periodic spacing must be at least the view's side ({', '.join(short)} um)")
        return self

    @property
    def dims(self) -> tuple[str, ...]:
        """The coordinates of the tracks: x, y, z (box view) or x, y (widefield)."""
        return self.view.dims

    def spacing(self) -> tuple[float, float, float]:
        """The lattice spacing of the views along x, y, z, um (inf: not repeated)."""
        if self.periodic is None:
            return (math.inf, math.inf, math.inf)
        if isinstance(self.periodic, (int, float)):
            return (float(self.periodic),) * 3
        return tuple(float(v) for v in self.periodic)


_ALLOWED = {
    (): list(Observation.model_fields),
    ("view",): sorted({*BoxView.model_fields, *WidefieldView.model_fields}),
}


def observation_from_dict(data: dict, source: str = "observation") -> Observation:
    """Validate an ``[observation]`` table (a dict); raises :class:`ObservationError` naming the field."""
    try:
        return Observation.model_validate(data)
    except ValidationError as err:
        text = error_text(err, source, "observation table", _ALLOWED)
        for kind in ("box", "widefield"):  # the union's tag in pydantic's locations
            text = text.replace(f"view.{kind}.", "view.")
        raise ObservationError(text) from None


def load_observation(path: str | Path) -> Observation:
    """Read an observation file: a TOML file with an ``[observation]`` table (or the table's keys at the top)."""
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text())
    except FileNotFoundError:
        raise ObservationError(f"observation file not found: {path}") from None
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as e:
        raise ObservationError(f"cannot read observation file {path}: {e}") from None
    return observation_from_dict(data.get("observation", data), str(path))
