"""The pydantic base of every input record (scenario sections, sweep, study, calibration and
observation files)."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict

__all__ = ["StrictModel"]


class StrictModel(BaseModel):
    """An input record: unknown keys are refused (``extra="forbid"``: a misspelt key is an error,
    never a silently ignored one), it is frozen (hashable, safe to share), and every float field
    (vectors and lists included) refuses inf and NaN ("Input should be a finite number": a run on
    them would only give NaN)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)
