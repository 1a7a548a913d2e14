"""Pictures of a result: trajectories in 3D with their xy projection, drawn by
:func:`microswim.analysis.plots.plot_trajectories` (matplotlib's object API: no pyplot state, no
backend switched for the caller)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from .analysis.plots import plot_trajectories as plot_tracks
from .viewer.scene import pick_evenly


def plot_trajectories(ds, out: str | Path, max_bodies: int = 50) -> Path:
    """Draw up to ``max_bodies`` trajectories of a result dataset, spread evenly over its bodies:
    3D (left) and xy (right). Units um."""
    pos = ds["position"].values  # (T, B, 3)
    t = ds["time"].values
    nb = pos.shape[1]
    pick = pick_evenly(nb, max_bodies)
    tracks = pd.DataFrame(
        {
            "particle": np.repeat(pick, len(t)),
            "t": np.tile(t, len(pick)),
            **{c: pos[:, pick, i].T.ravel() for i, c in enumerate("xyz")},
        }
    )
    t_end = float(t[-1]) if len(t) else 0.0
    title = f"{ds.attrs.get('title', 'microswim')}: {len(pick)} of {nb} bodies, {t_end:g} s"
    return Path(plot_tracks(tracks, Path(out), max_tracks=len(pick), title=title))
