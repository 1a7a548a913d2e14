"""Simulation control (time step, duration, seed, records) and the fluid."""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field, model_validator

from .common import _Model

RecordName = Literal["position", "orientation", "motor_state", "activity", "methylation"]


#: the most steps a run may take: its step counter stays exact in a float64 (time = step * dt) and
#: far from the int64 limit of the kernels and the uint64 draw counters (step * SLOTS + slot)
MAX_STEPS = 2**53


class Simulation(_Model):
    duration: float = Field(gt=0, description="simulated time, s")
    dt: float = Field(1e-3, gt=0, le=0.1, description="time step, s")
    record_interval: float = Field(0.1, gt=0, description="time between recorded frames, s; a multiple of dt")
    seed: int = Field(0, ge=0, le=2**63 - 1, description="root seed of every random number of the run (an int64)")
    record: tuple[RecordName, ...] = Field(
        ("position", "orientation", "motor_state"),
        description="state recorded every record_interval: position, orientation (bodies); "
        "motor_state, activity, methylation (every bacterium)",
    )

    @model_validator(mode="after")
    def _intervals(self) -> "Simulation":
        steps = self.duration / self.dt
        if not steps <= MAX_STEPS:
            raise ValueError(
                f"duration / dt = {self.duration:g} s / {self.dt:g} s = {steps:.3g} steps, more than a run can count: "
                f"at most 2^53 = {MAX_STEPS:.3g} steps (raise dt or shorten duration)"
            )
        ratio = self.record_interval / self.dt
        if abs(ratio - round(ratio)) > 1e-6 * max(1.0, ratio) or round(ratio) < 1:
            raise ValueError(f"record_interval ({self.record_interval} s) must be a whole multiple of dt ({self.dt} s)")
        return self

    @property
    def steps_per_record(self) -> int:
        return int(round(self.record_interval / self.dt))

    @property
    def n_records(self) -> int:
        """Number of recorded frames after t = 0 (the frame at t = 0 is recorded too)."""
        return int(math.ceil(self.duration / self.record_interval - 1e-9))


class Fluid(_Model):
    EXTENSIONS = ("density",)

    viscosity: float = Field(1e-3, gt=0, description="dynamic viscosity eta, pN s / um^2 (1e-3 = 1 cP, water at 20 C)")
    temperature: float = Field(293.15, gt=0, description="temperature, K (paper: 20 C)")
    density: float = Field(
        0.998,
        gt=0,
        le=25.0,
        description="fluid density rho_f, g/cm^3, for sedimentation (extension; water at 20 C: 0.998, CRC Handbook)",
    )


#: bead materials by name, density in g/cm^3 (sedimentation, an extension; docs/extensions.md):
#: PMMA 1.18 and polystyrene 1.05 (manufacturers' data sheets, e.g. Bangs Laboratories TechNote 206),
#: silica about 2.0 (Stober silica, 1.9-2.1 by porosity)
MATERIALS = {"pmma": 1.18, "polystyrene": 1.05, "silica": 2.0}
Material = Literal["pmma", "polystyrene", "silica"]
