"""Instantaneous speed and its distribution.

The instantaneous speed between consecutive frames j and j+1 of a track is
``|r_{j+1} - r_j| / dt`` (um/s), assigned to the midpoint time. Pairs across a
gap (missing frames) are skipped, not bridged. Positional noise of standard
deviation sigma per coordinate biases it upwards:
``E|r_{j+1} - r_j|^2 = v^2 dt^2 + 2 d sigma^2`` (d coordinates); on a helix the
chord also cuts the corner (a relative shortfall of about (omega dt)^2 / 24 of
the perpendicular part).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .tracks import as_tracks

__all__ = ["instantaneous_speed", "speed_distribution", "track_speeds"]


def instantaneous_speed(tracks, **units):
    """Speed between consecutive frames of every track.

    Parameters
    ----------
    tracks : tracks table (see :func:`microswim.analysis.as_tracks`); ``units``
        passed to it.

    Returns
    -------
    pandas.DataFrame ``particle, t_s`` (midpoint, s), ``speed_um_s`` (um/s):
    one row per consecutive-frame pair; none for one-point tracks.
    """
    tr = as_tracks(tracks, **units)
    dims = list(tr.attrs["dims"])
    same = (tr["particle"].to_numpy()[1:] == tr["particle"].to_numpy()[:-1]) & (np.diff(tr["frame"].to_numpy()) == 1)
    d = np.diff(tr[dims].to_numpy(np.float64), axis=0)[same]
    dt = np.diff(tr["t"].to_numpy())[same]
    t_mid = tr["t"].to_numpy()[:-1][same] + dt / 2
    return pd.DataFrame(
        {
            "particle": tr["particle"].to_numpy()[:-1][same],
            "t_s": t_mid,
            "speed_um_s": np.linalg.norm(d, axis=1) / dt,
        }
    )


def track_speeds(tracks, **units):
    """Mean instantaneous speed of every track: DataFrame ``particle,
    mean_speed_um_s, n_steps`` (tracks without a consecutive pair omitted)."""
    s = instantaneous_speed(tracks, **units).groupby("particle")["speed_um_s"]
    return pd.DataFrame({"mean_speed_um_s": s.mean(), "n_steps": s.size()}).reset_index()


def speed_distribution(speeds_um_s, *, bins=30, range_um_s=None):
    """Histogram estimate of the speed probability density.

    Parameters
    ----------
    speeds_um_s : (n,) speeds, um/s (e.g. ``instantaneous_speed(...)["speed_um_s"]``).
    bins : number of bins or bin edges (um/s), as in ``numpy.histogram``.
    range_um_s : (low, high), um/s; default the data range.

    Returns
    -------
    pandas.DataFrame ``speed_low_um_s, speed_high_um_s, density_s_um`` (1/(um/s),
    integrates to 1), ``count``.
    """
    x = np.asarray(speeds_um_s, dtype=np.float64)
    x = x[np.isfinite(x)]
    if not len(x):
        return pd.DataFrame(columns=["speed_low_um_s", "speed_high_um_s", "density_s_um", "count"])
    count, edges = np.histogram(x, bins=bins, range=range_um_s)
    width = np.diff(edges)
    return pd.DataFrame(
        {
            "speed_low_um_s": edges[:-1],
            "speed_high_um_s": edges[1:],
            "density_s_um": count / (count.sum() * width),
            "count": count,
        }
    )
