"""Track tables: validation at the boundary, unit conversion, regular time grids.

Every measure in :mod:`microswim.analysis` takes a *tracks table*: a
:class:`pandas.DataFrame` in the tidy layout used by trackpy, one row per
(particle, time) observation, with columns

``particle``
    track identifier (any hashable, usually int);
``t``
    time, or ``frame`` (integer frame number) plus a frame interval;
``x, y, z``
    position (``x, y`` only for 2D tracks).

:func:`as_tracks` checks such a table and returns a canonical copy: columns
``particle, frame, t, x, y, z`` (z omitted for 2D input), positions in um and
times in s as float64, rows sorted by ``(particle, t)``, index reset. The other
functions call it, so they accept raw tables too. Input problems raise
:class:`AnalysisInputError` naming the column or particle at fault; the
function never drops or repairs data silently, except for sorting (documented
result: unsorted rows are accepted and sorted).

Gaps: a track may miss frames. ``frame`` is the integer index of each row on
the common regular time grid ``t = t0 + frame * dt`` (``t0`` the earliest time in
the table, ``dt`` the frame interval, given or inferred as the smallest positive
time step of any track); times off that grid raise. Measures that need equal
spacing (MSD, speed, helices, smoothing) use ``frame`` and treat missing frames
as gaps, never as neighbours.

Design after trackpy's ``particle, frame, x, y`` convention and freud's
``_convert_array`` (convert and check once, at the boundary).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

__all__ = [
    "AnalysisInputError",
    "LENGTH_UNITS",
    "TIME_UNITS",
    "Track",
    "TrackFileError",
    "as_tracks",
    "infer_frame_interval",
    "iter_canonical",
    "iter_tracks",
    "tracks_from_dataset",
]

#: Micrometres per unit, for ``length_unit`` strings.
LENGTH_UNITS = {"um": 1.0, "nm": 1e-3, "mm": 1e3, "m": 1e6}
#: Seconds per unit, for ``time_unit`` strings.
TIME_UNITS = {"s": 1.0, "ms": 1e-3, "min": 60.0, "h": 3600.0}

#: Positions beyond this (um; 1 km) are refused: no microscope sees them, and their squares overflow the fits.
MAX_POSITION_UM = 1e9

#: Relative tolerance (of the frame interval) for times to count as on the grid.
GRID_RTOL = 1e-6


def _pid(p):
    """A particle identifier as plain Python, for messages."""
    return p.item() if isinstance(p, np.generic) else p


class AnalysisInputError(ValueError):
    """Input that the analysis cannot use; the message names the column or
    particle and what is wrong."""


class TrackFileError(AnalysisInputError):
    """A track file that cannot be read at all: damaged, of an unknown kind, or not
    what its suffix claims (the command line exits with status 2 for it, as for a
    damaged result file)."""


def _scale(unit, table, kind):
    if isinstance(unit, str):
        try:
            return table[unit]
        except KeyError:
            raise AnalysisInputError(
                f"unknown {kind} unit {unit!r}; use one of {sorted(table)} or a number "
                f"(the size of one input unit in {'um' if kind == 'length' else 's'})"
            ) from None
    value = float(unit)
    if not np.isfinite(value) or value <= 0:
        raise AnalysisInputError(f"{kind} unit must be a positive number, got {unit}")
    return value


def _numeric(df, col):
    values = df[col]
    if not (pd.api.types.is_numeric_dtype(values) and not pd.api.types.is_bool_dtype(values)):
        raise AnalysisInputError(f"column {col!r} must be numeric, got dtype {values.dtype}")
    values = values.to_numpy(dtype=np.float64)
    bad = ~np.isfinite(values)
    if bad.any():
        first = np.flatnonzero(bad)[0]
        raise AnalysisInputError(
            f"column {col!r} has {bad.sum()} NaN or infinite value(s), first at particle "
            f"{_pid(df['particle'].iloc[first])!r} (row {first}); drop or interpolate them first"
        )
    return values


def infer_frame_interval(t_by_track):
    """Smallest positive time step over tracks, s.

    Parameters
    ----------
    t_by_track : iterable of 1D float arrays, sorted times of each track (s).

    Returns ``nan`` if no track has two points.
    """
    steps = [np.diff(t) for t in t_by_track if len(t) > 1]
    steps = np.concatenate(steps) if steps else np.empty(0)
    steps = steps[steps > 0]
    return float(steps.min()) if steps.size else float("nan")


def as_tracks(
    tracks,
    *,
    length_unit="um",
    time_unit="s",
    frame_interval=None,
    columns=None,
):
    """Validate a tracks table and return it in canonical form (um, s, float64).

    Parameters
    ----------
    tracks : pandas.DataFrame
        Columns ``particle`` and ``x, y[, z]``, and ``t`` or ``frame``.
    length_unit : str or float
        Unit of the position columns: ``"um"``, ``"nm"``, ``"mm"``, ``"m"`` or
        the size of one unit in um (e.g. 0.1 for 0.1-um pixels).
    time_unit : str or float
        Unit of ``t`` and ``frame_interval``: ``"s"``, ``"ms"``, ``"min"``,
        ``"h"`` or the size of one unit in s.
    frame_interval : float, optional
        Time between frames in ``time_unit``. Required if the table has
        ``frame`` but no ``t``; otherwise inferred as the smallest positive
        time step of any track.
    columns : sequence of str, optional
        Position columns; default ``x, y, z`` if ``z`` is present, else ``x, y``.

    Returns
    -------
    pandas.DataFrame
        Columns ``particle, frame (int64), t (s), x, y[, z] (um)``, sorted by
        ``(particle, t)``; ``attrs["frame_interval_s"]`` holds the frame
        interval in s (``nan`` if every track has one point).

    Raises
    ------
    AnalysisInputError
        Not a DataFrame, empty, missing or non-numeric columns, NaN or infinite
        values, repeated times within a particle, times off a regular grid,
        bad units.
    """
    if not isinstance(tracks, pd.DataFrame):
        raise AnalysisInputError(f"tracks must be a pandas DataFrame, got {type(tracks).__name__}")
    if len(tracks) == 0:
        raise AnalysisInputError("the tracks table is empty (no rows)")
    if columns is None:
        columns = ["x", "y", "z"] if "z" in tracks.columns else ["x", "y"]
    columns = list(columns)
    missing = [c for c in ["particle", *columns] if c not in tracks.columns]
    if "t" not in tracks.columns and "frame" not in tracks.columns:
        missing.append("t (or frame)")
    if missing:
        raise AnalysisInputError(f"the tracks table lacks column(s) {missing}; it has {list(tracks.columns)}")
    if tracks["particle"].isna().any():
        raise AnalysisInputError("column 'particle' has missing values")
    lscale = _scale(length_unit, LENGTH_UNITS, "length")
    tscale = _scale(time_unit, TIME_UNITS, "time")

    out = pd.DataFrame({"particle": tracks["particle"].to_numpy()})
    if "t" in tracks.columns:
        out["t"] = _numeric(tracks, "t") * tscale
    else:
        if frame_interval is None:
            raise AnalysisInputError(
                "the table has 'frame' but no 't' column: give frame_interval (time between frames, in time_unit)"
            )
        out["t"] = _numeric(tracks, "frame") * float(frame_interval) * tscale
    for c in columns:
        out[c] = _numeric(tracks, c) * lscale
        far = np.abs(out[c].to_numpy()) > MAX_POSITION_UM
        if far.any():
            i = int(np.flatnonzero(far)[0])
            raise AnalysisInputError(
                f"column {c!r} has {int(far.sum())} position(s) beyond {MAX_POSITION_UM:g} um (1 km), first "
                f"{float(out[c].iloc[i]):.6g} um at particle {_pid(out['particle'].iloc[i])!r}: a damaged file or a "
                "wrong length unit"
            )
    out = out.sort_values(["particle", "t"], kind="stable").reset_index(drop=True)

    dup = out.duplicated(["particle", "t"])
    if dup.any():
        p, t = out.loc[dup, "particle"].iloc[0], out.loc[dup, "t"].iloc[0]
        raise AnalysisInputError(
            f"particle {_pid(p)!r} has repeated time t = {float(t):.10g} s "
            f"({int(dup.sum())} repeated (particle, t) pair(s) in all)"
        )

    groups = out.groupby("particle", sort=False)["t"]
    if frame_interval is not None:
        dt = float(frame_interval) * tscale
        if not np.isfinite(dt) or dt <= 0:
            raise AnalysisInputError(f"frame_interval must be positive, got {frame_interval}")
    else:
        dt = infer_frame_interval(g.to_numpy() for _, g in groups)
    t0 = out["t"].min()
    if np.isfinite(dt):
        k = (out["t"].to_numpy() - t0) / dt
        frame = np.rint(k)
        if frame_interval is None and frame.max() > 0:  # refine: least squares over all rows
            dt = float(np.sum(frame * (out["t"].to_numpy() - t0)) / np.sum(frame * frame))
            k = (out["t"].to_numpy() - t0) / dt
        off = np.abs(k - frame) > GRID_RTOL
        if off.any():
            p, t = out.loc[off, "particle"].iloc[0], out.loc[off, "t"].iloc[0]
            raise AnalysisInputError(
                f"particle {_pid(p)!r}: time t = {float(t):.10g} s is not on the regular "
                f"grid t0 + k dt (t0 = {float(t0):.10g} s, dt = {float(dt):.10g} s); resample the tracks or give "
                f"the right frame_interval"
            )
        out.insert(1, "frame", frame.astype(np.int64))
    else:
        out.insert(1, "frame", np.zeros(len(out), dtype=np.int64))
    out.attrs["frame_interval_s"] = dt
    out.attrs["dims"] = tuple(columns)
    return out


@dataclass(frozen=True)
class Track:
    """One track on the regular grid.

    Attributes
    ----------
    particle : the track's identifier.
    frame : (N,) int64 frame numbers, increasing (gaps allowed).
    t : (N,) float64 times, s.
    pos : (N, d) float64 positions, um.
    """

    particle: object
    frame: np.ndarray
    t: np.ndarray
    pos: np.ndarray

    def gridded(self):
        """Positions on the full frame range, NaN rows at missing frames.

        Returns (M, d) float64, M = frame[-1] - frame[0] + 1.
        """
        f = self.frame - self.frame[0]
        out = np.full((int(f[-1]) + 1, self.pos.shape[1]), np.nan)
        out[f] = self.pos
        return out


def iter_tracks(tracks, *, min_points=1, **units):
    """Yield :class:`Track` objects of a tracks table (validated with
    :func:`as_tracks`, ``units`` passed on), skipping tracks with fewer than
    ``min_points`` rows."""
    yield from iter_canonical(as_tracks(tracks, **units), min_points=min_points)


def iter_canonical(tr, *, min_points=1):
    """:func:`iter_tracks` of a table already in :func:`as_tracks`'s canonical form (sorted by
    particle and time), without validating it again: the tracks in the table's order."""
    dims = list(tr.attrs["dims"])
    particle = tr["particle"].to_numpy()
    frame, t = tr["frame"].to_numpy(), tr["t"].to_numpy()
    pos = tr[dims].to_numpy(dtype=np.float64)
    cut = np.flatnonzero(particle[1:] != particle[:-1]) + 1 if len(particle) else np.empty(0, np.int64)
    bounds = np.concatenate([[0], cut, [len(particle)]])
    for a, b in zip(bounds[:-1], bounds[1:]):
        if b - a >= min_points:
            key = particle[a]
            yield Track(key.item() if isinstance(key, np.generic) else key, frame[a:b], t[a:b], pos[a:b])


def tracks_from_dataset(ds, *, kind=None):
    """Tracks table of a result :class:`xarray.Dataset` (see ``microswim.io``).

    Parameters
    ----------
    ds : xarray.Dataset with ``time`` (s) and ``position (time, body, xyz)`` (um).
    kind : int, optional
        Keep only bodies with ``body_kind == kind`` (0 microswimmer beads,
        1 free bacteria).

    Returns
    -------
    Canonical tracks table (see :func:`as_tracks`); ``particle`` is the body index.
    Time samples where a body's position is NaN are dropped (gaps).
    """
    if "position" not in ds or "time" not in ds.coords:
        raise AnalysisInputError("the dataset has no 'position (time, body, xyz)' variable")
    pos = np.asarray(ds["position"].transpose("time", "body", ...).values, dtype=np.float64)
    t = np.asarray(ds["time"].values, dtype=np.float64)
    nt, nb, nd = pos.shape
    bodies = np.arange(nb)
    if kind is not None and "body_kind" in ds:
        bodies = bodies[np.asarray(ds["body_kind"].values) == kind]
    df = pd.DataFrame(
        {
            "particle": np.repeat(bodies, nt),
            "t": np.tile(t, len(bodies)),
            **{c: pos[:, bodies, i].T.ravel() for i, c in enumerate("xyz"[:nd])},
        }
    )
    return as_tracks(df.dropna())
