"""Turning angles of the (projected) motion: the angle between successive displacements over a
fixed time step, for 2D (x, y) and 3D (x, y, z) tracks alike.

Definition. A track is cut at its gaps (missing frames) into gap-free pieces. On each piece, with
frames ``f_0, f_0 + 1, ...`` and a step of ``k`` frames, the displacements over consecutive,
non-overlapping windows are

    d_j = r(f_0 + (j + 1) k) - r(f_0 + j k),      j = 0, 1, ...   (um; (d,) vectors, d = 2 or 3)

(frames after the last whole window of a piece are unused), and the turning angle at the shared
point ``f_0 + (j + 1) k`` is

    theta_j = arccos(d_j . d_{j+1} / (|d_j| |d_{j+1}|))    in degrees, in [0, 180],

computed as ``atan2(|d_j x d_{j+1}|, d_j . d_{j+1})``, the same angle without arccos's loss of
precision near 0 and 180 deg. Pairs across a gap do not exist (the pieces are separate), and a
pair is skipped when either displacement is no longer than the noise floor ``min_displacement_um``
(default 0: only displacements of zero length, which have no direction, are skipped; with
localisation noise of standard deviation sigma per coordinate the displacement's noise has length
about sqrt(2 d) sigma, and a floor of about three times that keeps the angles of the noise out;
a floor above the Brownian displacement sqrt(2 d D step) of non-motile cells leaves them out).

The step ``k = round(step_s / dt)`` frames (a given step shorter than half a frame is an error; the
default is at least one frame) is the time over which a direction is measured. The default, 0.1 s
(:data:`DEFAULT_STEP_S`), suits bacterial
tracks at 100 frames/s: ten frames, over which a swimmer at 10-30 um/s moves 1-3 um, far more than
the localisation noise of a tracker (tens of nm), so noise adds a few degrees at most; and
shorter than a run (about 1 s) and comparable to a tumble (0.1-0.3 s), so a tumble shows as one
large turn between successive windows instead of being averaged away over several. On a helical
path of angular frequency omega (radius R, speed v_ax along the axis) the chords turn even
without a reorientation, by ``arccos((c^2 cos(omega s) + a^2) / (c^2 + a^2))`` with
``c = 2 R sin(omega s / 2)``, ``a = v_ax s`` for a step s (tested); a step of one helix period
removes that wobble.

For 2D tracks the angle is that of the projected motion in the xy plane, which is not the 3D
angle: isotropic, independent directions give a 3D angle of density sin(theta) / 2 (mean and
median 90 deg) and a projected 2D angle uniform on [0, 180] deg (mean 90 deg) (tested on
Brownian tracks, whose displacements over non-overlapping windows are independent and isotropic).

Every caller (:func:`microswim.analysis.analyze`'s ``turning`` measure and the calibration
statistics of :mod:`microswim.calibration.statistics`) computes the angles with
:func:`angles_of_pieces`, so they are the same numbers bit for bit.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .tracks import AnalysisInputError, as_tracks

__all__ = ["DEFAULT_STEP_S", "angles_of_pieces", "check_options", "gap_free_pieces", "step_frames", "turning_angles"]

#: the default turning step, s (see the module docstring)
DEFAULT_STEP_S = 0.1


def check_options(step_s: float | None, min_displacement_um: float) -> None:
    """Raise AnalysisInputError for a step that is not a positive number of seconds (None: the
    default) or a noise floor that is not a number >= 0."""

    def number(x):
        return isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(x, bool) and math.isfinite(x)

    if step_s is not None and not (number(step_s) and step_s > 0):
        raise AnalysisInputError(f"turn_step_s must be a positive number of seconds, got {step_s!r}")
    if not (number(min_displacement_um) and min_displacement_um >= 0):
        raise AnalysisInputError(f"turn_min_displacement_um must be a number >= 0 um, got {min_displacement_um!r}")


def step_frames(step_s: float | None, dt: float) -> int:
    """The step in frames: ``step_s / dt`` rounded to the nearest whole number (halves up).

    ``step_s`` None: the default :data:`DEFAULT_STEP_S`, and at least one frame (tracks of fewer
    than 20 frames/s get one frame). Raises AnalysisInputError for a given step that is not
    positive and finite, or shorter than half the frame interval ``dt`` (s)."""
    check_options(step_s, 0.0)
    if not (math.isfinite(dt) and dt > 0):
        raise AnalysisInputError(f"the frame interval must be a positive number of seconds, got {dt!r}")
    k = int(math.floor((DEFAULT_STEP_S if step_s is None else float(step_s)) / dt + 0.5))
    if step_s is None:
        return max(k, 1)
    if k < 1:
        raise AnalysisInputError(
            f"turn_step_s = {float(step_s):g} s is shorter than half the frame interval ({dt:g} s): "
            f"give at least one frame"
        )
    return k


def gap_free_pieces(particle: np.ndarray, frame: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Row ranges ``lo[p] .. hi[p] - 1`` of the gap-free pieces of a canonical tracks table's rows
    (sorted by particle and time): a piece ends where the particle changes or a frame is missing."""
    n = len(particle)
    if n == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    cut = np.r_[True, (particle[1:] != particle[:-1]) | (np.diff(frame) != 1)]
    lo = np.flatnonzero(cut).astype(np.int64)
    return lo, np.r_[lo[1:], n].astype(np.int64)


def _cross_norm(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    if a.shape[1] == 2:
        return np.abs(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0])
    return np.linalg.norm(np.cross(a, b), axis=1)


def angles_of_pieces(
    pos: np.ndarray, lo: np.ndarray, hi: np.ndarray, k: int, min_displacement_um: float = 0.0
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Turning angles of gap-free pieces stored back to back (see the module docstring).

    Parameters
    ----------
    pos : (R, d) positions, um (d = 2 or 3); piece p is rows ``lo[p] .. hi[p] - 1``, one row per
        frame, no frame missing.
    lo, hi : (P,) row ranges of the pieces.
    k : the step, frames (>= 1; :func:`step_frames`).
    min_displacement_um : the noise floor, um: a pair is skipped when either displacement has a
        length <= it.

    Returns
    -------
    angle_deg (A,) in [0, 180], piece (A,) the piece of each angle, row (A,) the row of the turning
    point (the point the two displacements share), in piece order and in time within a piece.
    """
    pos = np.asarray(pos, dtype=np.float64)
    lo, hi = np.asarray(lo, dtype=np.int64), np.asarray(hi, dtype=np.int64)
    empty = np.zeros(0, np.float64), np.zeros(0, np.int64), np.zeros(0, np.int64)
    if len(lo) == 0:
        return empty
    n_pts = np.maximum((hi - lo - 1) // k + 1, 0)  # window endpoints per piece
    n_pts[hi <= lo] = 0
    piece = np.repeat(np.arange(len(lo)), n_pts)
    start = np.cumsum(n_pts) - n_pts
    j = np.arange(len(piece)) - np.repeat(start, n_pts)  # the endpoint's index within its piece
    rows = lo[piece] + j * k
    p = pos[rows]
    same = piece[1:] == piece[:-1]
    d = (p[1:] - p[:-1])[same]  # displacements d_j, piece by piece
    d_piece = piece[1:][same]
    d_end = rows[1:][same]  # the row where each displacement ends
    pair = d_piece[1:] == d_piece[:-1]
    a, b = d[:-1][pair], d[1:][pair]
    turn_row, turn_piece = d_end[:-1][pair], d_piece[:-1][pair]
    floor = float(min_displacement_um)
    ok = (np.linalg.norm(a, axis=1) > floor) & (np.linalg.norm(b, axis=1) > floor)
    a, b = a[ok], b[ok]
    ang = np.degrees(np.arctan2(_cross_norm(a, b), np.sum(a * b, axis=1)))
    return ang, turn_piece[ok], turn_row[ok]


def turning_angles(tracks, *, step_s: float | None = None, min_displacement_um: float = 0.0, **units):
    """Turning angles between successive displacements over ``step_s`` (see the module docstring).

    Parameters
    ----------
    tracks : tracks table, 2D or 3D (see :func:`microswim.analysis.as_tracks`); ``units`` passed
        to it.
    step_s : the step, s (rounded to whole frames, :func:`step_frames`; None: 0.1 s, at least one
        frame).
    min_displacement_um : noise floor, um: pairs with a displacement no longer than it are skipped.

    Returns
    -------
    pandas.DataFrame, one row per angle: ``particle``, ``t_s`` (the time of the turning point, s),
    ``angle_deg`` (deg, in [0, 180]); ``attrs["step_s"]`` the step used (whole frames, s).
    """
    check_options(step_s, min_displacement_um)
    tr = as_tracks(tracks, **units)
    dt = float(tr.attrs["frame_interval_s"])
    particle = tr["particle"].to_numpy()
    if not math.isfinite(dt):  # every track has one point: no displacement
        out = pd.DataFrame({"particle": particle[:0], "t_s": np.zeros(0), "angle_deg": np.zeros(0)})
        out.attrs["step_s"] = math.nan
        return out
    k = step_frames(step_s, dt)
    lo, hi = gap_free_pieces(particle, tr["frame"].to_numpy())
    ang, _, row = angles_of_pieces(tr[list(tr.attrs["dims"])].to_numpy(np.float64), lo, hi, k, min_displacement_um)
    out = pd.DataFrame({"particle": particle[row], "t_s": tr["t"].to_numpy()[row], "angle_deg": ang})
    out.attrs["step_s"] = k * dt
    return out
