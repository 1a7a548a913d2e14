"""The observation model: simulated bodies seen as a microscope sees them (a finite view, frames,
motion blur, localisation noise, tracks cut where a body leaves, track selection)."""

from . import stages
from .microscope import Observed, observe
from .spec import BoxView, Observation, ObservationError, WidefieldView, load_observation, observation_from_dict

__all__ = [
    "BoxView",
    "Observation",
    "ObservationError",
    "Observed",
    "WidefieldView",
    "load_observation",
    "observation_from_dict",
    "observe",
    "stages",
]
