"""The environment: the chemical field, the box and its walls, a magnetic field."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Literal, Union

import numpy as np
from pydantic import AfterValidator, Field, field_validator, model_validator

from .common import AXES, Vec3, _Model, _unit_vector


def _as_direction(v):
    return AXES[v] if isinstance(v, str) else _unit_vector(v, "direction")


# an axis name ("x", "y", "z") or a 3-vector, stored as a unit 3-vector
Direction = Annotated[Union[Literal["x", "y", "z"], Vec3], AfterValidator(_as_direction)]


class UniformField(_Model):
    kind: Literal["uniform"] = "uniform"
    concentration: float = Field(0.0, ge=0, description="ligand concentration, mM")


class LinearField(_Model):
    """L(x) = max(0, low + gradient * (d . (x - origin))), d the unit direction."""

    kind: Literal["linear"]
    low: float = Field(0.0, ge=0, description="ligand concentration at the origin point, mM")
    gradient: float = Field(description="gradient along the direction, mM/mm (= 1e-3 mM/um)")
    direction: Direction = Field("x", description="axis name or 3-vector")
    origin: Vec3 | None = Field(None, description="point where L = low, um; default the box's low corner (or 0)")


# ---- more fields (extension, docs/extensions.md) ----
class ExponentialField(_Model):
    """L(x) = low * exp(d . (x - origin) / length), d the unit direction (length < 0: decaying along d)."""

    kind: Literal["exponential_profile"]
    low: float = Field(gt=0, description="ligand concentration at the origin point, mM")
    length: float = Field(description="e-folding length along the direction, um (non-zero; negative: L falls along d)")
    direction: Direction = Field("x", description="axis name or 3-vector")
    origin: Vec3 | None = Field(None, description="point where L = low, um; default the box's low corner (or 0)")

    @field_validator("length")
    @classmethod
    def _length(cls, v):
        if v == 0 or not math.isfinite(v):
            raise ValueError("must be a finite, non-zero length (um)")
        return v


class GaussianField(_Model):
    """L(x) = background + peak * exp(-|x - center|^2 / (2 sigma^2))."""

    kind: Literal["gaussian"]
    background: float = Field(0.0, ge=0, description="concentration far from the centre, mM")
    peak: float = Field(gt=0, description="height of the Gaussian above the background, mM")
    center: Vec3 = Field(description="centre of the peak, um")
    sigma: float = Field(gt=0, description="standard deviation (width) of the peak, um")


class StepField(_Model):
    """Uniform in space, a step in time: L = before for t < time, after for t >= time (Figure S2 step responses)."""

    kind: Literal["step"]
    before: float = Field(0.0, ge=0, description="concentration before the step, mM")
    after: float = Field(ge=0, description="concentration from the step on, mM")
    time: float = Field(ge=0, description="time of the step, s")


class RampField(_Model):
    """Uniform in space, a ramp in time between start_time and end_time, constant outside it:
    linear L = start + rate (t - t0); exponential L = start exp(rate (t - t0)) (Figure S2 ramps)."""

    kind: Literal["ramp"]
    shape: Literal["linear", "exponential"] = Field(
        "linear", description="linear (rate in mM/s) or exponential (rate in 1/s)"
    )
    start: float = Field(ge=0, description="concentration before and at the start of the ramp, mM")
    rate: float = Field(description="linear: dL/dt, mM/s; exponential: d ln L / dt, 1/s")
    start_time: float = Field(0.0, ge=0, description="start of the ramp, s")
    end_time: float | None = Field(None, description="end of the ramp, s (L holds its value after it); none = never")

    @model_validator(mode="after")
    def _ramp(self) -> "RampField":
        if self.end_time is not None and not self.end_time > self.start_time:
            raise ValueError(f"end_time ({self.end_time} s) must be after start_time ({self.start_time} s)")
        if self.shape == "exponential" and self.start <= 0:
            raise ValueError("an exponential ramp needs start > 0 (mM)")
        return self


class GridField(_Model):
    """Concentrations on a regular grid, trilinearly interpolated; outside the grid the nearest edge
    value holds. Point (i, j, k) of the array sits at origin + (i, j, k) * spacing."""

    kind: Literal["grid"]
    file: str | None = Field(
        None,
        description="a .npy file holding a 3D float array of concentrations, mM (axes x, y, z); "
        "a relative path is taken from the scenario file's folder (else the working directory)",
    )
    values: tuple[tuple[tuple[float, ...], ...], ...] | None = Field(
        None, description="the same array inline, values[i][j][k] in mM"
    )
    origin: Vec3 = Field((0.0, 0.0, 0.0), description="position of grid point (0, 0, 0), um")
    spacing: Vec3 = Field(description="grid spacing along x, y, z, um")

    @model_validator(mode="before")
    @classmethod
    def _resolve(cls, v, info):
        if isinstance(v, dict) and isinstance(v.get("file"), str) and info.context and info.context.get("base"):
            path = Path(v["file"])
            if not path.is_absolute():
                v = {**v, "file": str((Path(info.context["base"]) / path).resolve())}
        return v

    @model_validator(mode="after")
    def _grid(self) -> "GridField":
        if (self.file is None) == (self.values is None):
            raise ValueError("a grid field needs exactly one of 'file' (.npy) and 'values'")
        if not all(h > 0 and math.isfinite(h) for h in self.spacing):
            raise ValueError(f"spacing must be positive in every direction, got {list(self.spacing)}")
        self.array()  # checks the data
        return self

    def array(self):
        """The grid as a float64 (nx, ny, nz) array, checked."""
        if self.file is not None:
            try:
                arr = np.load(self.file, allow_pickle=False)
            except FileNotFoundError:
                raise ValueError(f"grid file not found: {self.file}") from None
            except (OSError, ValueError) as e:
                raise ValueError(f"cannot read grid file {self.file} as .npy: {e}") from None
        else:
            try:
                arr = np.array(self.values, dtype=float)
            except ValueError:
                raise ValueError("values must be a rectangular 3D array (lists of equal lengths)") from None
        if arr.ndim != 3 or min(arr.shape) < 2:
            raise ValueError(
                f"the grid must be a 3D array with at least 2 points along each axis, got shape {arr.shape}"
            )
        if not np.isfinite(arr).all() or (arr < 0).any():
            raise ValueError("grid concentrations must be finite and >= 0 (mM)")
        return np.ascontiguousarray(arr, dtype=np.float64)


class DiffusingSourceField(_Model):
    """A point source releasing ligand at a constant rate from start_time on, diffusing in unbounded fluid
    (the box walls are not seen by the field):

        L(r, t) = background + Q / (4 pi D r) erfc(r / sqrt(4 D (t - start_time))),   r = max(|x - center|, radius)

    (Carslaw and Jaeger 1959, s. 10.4; Crank 1975, Eq. 3.5x); its steady state is Q / (4 pi D r)."""

    kind: Literal["diffusing_source"]
    background: float = Field(0.0, ge=0, description="uniform concentration besides the source, mM")
    rate: float = Field(gt=0, description="release rate Q, mM um^3 / s (1 mM um^3 = 1e-18 mol = 1 amol)")
    diffusion: float = Field(
        gt=0, description="diffusion coefficient D of the ligand, um^2/s (aspartate in water: about 900)"
    )
    center: Vec3 = Field(description="position of the source, um")
    radius: float = Field(
        1.0, gt=0, description="source radius, um: L inside it is its value at r = radius (no singularity)"
    )
    start_time: float = Field(0.0, ge=0, description="time the release begins, s (L = background before it)")


LigandField = Annotated[
    Union[
        UniformField,
        LinearField,
        ExponentialField,
        GaussianField,
        StepField,
        RampField,
        GridField,
        DiffusingSourceField,
    ],
    Field(discriminator="kind"),
]


class Wall(_Model):
    """What a wall does to an agent that reaches it.

    reflect: mirror the position back into the box (a free cell's direction is reflected too);
    trap: the agent stops there for good; sticky: the agent is held (a free cell swims along
    the wall, a microswimmer is immobile) for residence_time and then leaves.
    """

    rule: Literal["reflect", "trap", "sticky"] = "reflect"
    residence_time: float | None = Field(None, gt=0, description="sticky walls: time held, s")
    residence_distribution: Literal["fixed", "exponential"] = Field(
        "fixed", description="sticky walls: fixed time or exponential with that mean"
    )

    @model_validator(mode="before")
    @classmethod
    def _short(cls, v):
        return {"rule": v} if isinstance(v, str) else v

    @model_validator(mode="after")
    def _residence(self) -> "Wall":
        if self.rule == "sticky" and self.residence_time is None:
            raise ValueError("a 'sticky' wall needs residence_time (s)")
        if self.rule != "sticky" and self.residence_time is not None:
            raise ValueError(f"residence_time only applies to rule = 'sticky', not '{self.rule}'")
        return self


FACES = ("x_low", "x_high", "y_low", "y_high", "z_low", "z_high")


class Walls(_Model):
    x_low: Wall = Field(default_factory=Wall)
    x_high: Wall = Field(default_factory=Wall)
    y_low: Wall = Field(default_factory=Wall)
    y_high: Wall = Field(default_factory=Wall)
    z_low: Wall = Field(default_factory=Wall)
    z_high: Wall = Field(default_factory=Wall)


class Box(_Model):
    low: Vec3 = Field((0.0, 0.0, 0.0), description="low corner, um")
    high: Vec3 = Field(description="high corner, um")
    walls: Walls = Field(default_factory=Walls, description="wall rules for every agent")
    free_bacteria_walls: Walls | None = Field(None, description="wall rules for free bacteria, if different")

    @model_validator(mode="after")
    def _size(self) -> "Box":
        if not all(hi > lo for lo, hi in zip(self.low, self.high)):
            raise ValueError(f"every component of high {list(self.high)} must exceed low {list(self.low)}")
        return self


class MagneticField(_Model):
    """Uniform magnetic field B(t) = static + amplitude (cos(2 pi f t) u + sin(2 pi f t) w), (u, w) a basis
    of the plane perpendicular to ``axis`` (u = normalise(axis x a), a the lab axis least aligned with it)."""

    static: Vec3 = Field((0.0, 0.0, 0.0), description="constant part of B, mT")
    amplitude: float = Field(0.0, ge=0, description="magnitude of the rotating part of B, mT")
    frequency: float = Field(0.0, description="rotation frequency of the rotating part, Hz (sign: sense about axis)")
    axis: Union[Literal["x", "y", "z"], Vec3] = Field("z", description="axis the rotating part turns about")

    @field_validator("axis")
    @classmethod
    def _axis(cls, v):
        return AXES[v] if isinstance(v, str) else _unit_vector(v, "axis")

    @model_validator(mode="after")
    def _nonzero(self) -> "MagneticField":
        if self.amplitude == 0 and not any(self.static):
            raise ValueError("a magnetic_field needs a non-zero 'static' part or 'amplitude' (mT)")
        return self


class Environment(_Model):
    EXTENSIONS = ("gravity",)

    box: Box | None = Field(None, description="bounding box; none = unbounded fluid")
    ligand: LigandField = Field(default_factory=UniformField)
    magnetic_field: MagneticField | None = Field(
        None,
        description="uniform magnetic field acting on microswimmers with a "
        "magnetic_moment (extension, docs/extensions.md)",
    )
    gravity: Vec3 = Field(
        (0.0, 0.0, -9.81),
        description="gravitational acceleration g, m/s^2 (its direction: the lab frame's -z by default); acts on "
        "microswimmer groups with a density (sedimentation, extension)",
    )
