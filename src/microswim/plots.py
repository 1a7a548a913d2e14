"""Pictures of a result: trajectories in 3D with their xy projection, drawn by
:func:`microswim.analysis.plots.plot_trajectories` (matplotlib's object API: no pyplot state, no
backend switched for the caller)."""

from __future__ import annotations

from pathlib import Path

from .analysis.plots import plot_trajectories as plot_tracks
from .io import tracks_table
from .viewer.scene import pick_evenly


def plot_trajectories(ds, out: str | Path, max_bodies: int = 50) -> Path:
    """Draw up to ``max_bodies`` trajectories of a result dataset, spread evenly over its bodies:
    3D (left) and xy (right). Units um."""
    nb = ds.sizes["body"]
    pick = pick_evenly(nb, max_bodies)
    tracks = tracks_table(ds[["position", "time"]].isel(body=pick))
    t = ds["time"].values
    t_end = float(t[-1]) if len(t) else 0.0
    title = f"{ds.attrs.get('title', 'microswim')}: {len(pick)} of {nb} bodies, {t_end:g} s"
    return Path(plot_tracks(tracks, Path(out), max_tracks=len(pick), title=title))
