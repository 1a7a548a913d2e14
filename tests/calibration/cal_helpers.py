"""Small synthetic experiments for the calibration tests: a base scenario, tracks made by
microswim itself with known parameters, and calibration dicts over them."""

from __future__ import annotations

import copy

import numpy as np
import pandas as pd

from microswim.base.paths import set_path
from microswim.calibration.model import simulate_positions
from microswim.config import scenario_from_dict

#: 2.2 um beads with one bacterium each, open fluid, 100 frames/s
BASE = {
    "name": "small_experiment",
    "simulation": {"duration": 5.0, "dt": 0.001, "record_interval": 0.01, "seed": 11, "record": ["position"]},
    "microswimmers": [{"count": 20, "radius": 1.1, "bacteria": 1}],
}


def base(**overrides):
    d = copy.deepcopy(BASE)
    for k, v in overrides.items():
        set_path(d, k, v)
    return d


def synthetic_tracks(params: dict, seed: int = 11, **overrides) -> pd.DataFrame:
    """Tracks (particle, t, x, y, z; um, s) of BASE with ``params`` (dotted path -> value)."""
    d = base(**overrides)
    for k, v in params.items():
        set_path(d, k, v)
    d["simulation"]["seed"] = seed
    t, pos = simulate_positions(scenario_from_dict(d))
    T, B, _ = pos.shape
    return pd.DataFrame(
        {
            "particle": np.repeat(np.arange(B), T),
            "t": np.tile(t, B),
            "x": pos[:, :, 0].T.ravel(),
            "y": pos[:, :, 1].T.ravel(),
            "z": pos[:, :, 2].T.ravel(),
        }
    )


def calibration_dict(tracks_file: str = "tracks.csv", **kw) -> dict:
    """A calibration of run_force on BASE from ``tracks_file`` (speed and MSD)."""
    d = {
        "name": "small_fit",
        "base": base(),
        "statistics": ["speed_mean_um_s", "msd"],
        "parameters": {"microswimmers.0.propulsion.run_force": {"prior": "uniform", "low": 0.1, "high": 0.6}},
        "targets": {"tracks": {"file": tracks_file, "bootstrap": 50}},
        "inference": {"population_size": 30, "generations": 3, "budget": 300, "predictive": 2, "best_replicates": 2},
    }
    d.update(kw)
    return d
