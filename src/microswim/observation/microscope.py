"""What a microscope sees of a simulation: frames, motion blur, a finite view, cut tracks, noise,
track selection.

:func:`observe` turns recorded positions ``pos`` (T, B, 3) um at times ``t`` (T,) s (a result
file's frames, or :func:`microswim.calibration.model.simulate_positions` in memory) into a
tracks table as a tracker exports it. In order:

1. **Frames.** Camera frames every ``frame_interval`` = s record intervals (s a whole number),
   from ``start`` to ``start + duration``; frame f is exposed over [t_f, t_f + t_e].
2. **Motion blur.** The seen position is the average of the path over the exposure,
   x_f = (1/t_e) int_{t_f}^{t_f + t_e} x dt, by the trapezoid rule on the recorded samples
   (t_e = e record intervals, e a whole number; the exact mean of the path's linear
   interpolation). For Brownian motion this gives
   MSD(tau) = 2 d D (tau - t_e / 3 - h^2 / (6 t_e)) for tau >= t_e, h the record interval: Savin
   and Doyle (Biophys. J. 88, 623, 2005) for the continuous average, less the variance of the
   linear interpolation's Brownian bridges (h -> 0 gives theirs).
3. **The view.** A body is seen while its blurred position lies inside the view (a box; or an xy
   field and |z - focal_z| <= depth / 2, the tracks then 2D). Its track is cut where it leaves;
   a re-entry is a new track (a new ``particle``), as a tracker does. With ``periodic`` spacing
   P the view is repeated on a lattice (copy k at low + k P): a body is seen in whichever copy
   holds it, at its position relative to that copy, and a move into another copy is a new track.
   A body starting uniformly in one lattice cell then stands for the uniform population of all
   its translates (density 1 / P_x P_y P_z per body), which the one view sees.
4. **Localisation noise.** Independent Gaussian errors per frame, sd ``noise_lateral`` on x, y
   and ``noise_axial`` on z; they add 2 (sx^2 + sy^2 + sz^2) to the MSD at every lag > 0
   (Michalet, Phys. Rev. E 82, 041914, 2010).
5. **Selection.** Tracks shorter than ``min_duration`` or longer than ``max_duration`` (duration =
   (frames - 1) x frame interval) are dropped; then at most ``max_tracks`` are kept: a uniformly
   random subset (``choose = "random"``, seeded) or the longest (``"longest"``, ties by order).

The noise and the random choice come from ``numpy.random.default_rng(seed)`` and
``default_rng([seed, 1])``; the same input gives the same tracks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from .spec import Observation, ObservationError

__all__ = ["Observed", "blur", "frame_indices", "observe", "track_bounds", "view_overlaps"]

#: relative tolerance for times and durations to count as whole multiples
RTOL = 1e-6


def _whole(value: float, unit: float, name: str, unit_name: str) -> int:
    """value / unit as an int when it is a whole number (within RTOL), else ObservationError."""
    k = value / unit
    if abs(k - round(k)) > RTOL * max(1.0, k):
        raise ObservationError(
            f"observation.{name} = {value:g} s is not a whole multiple of the {unit_name} ({unit:g} s); "
            f"allowed: {', '.join(f'{m * unit:g}' for m in range(max(1, int(k)), int(k) + 3))} s, ..."
        )
    return int(round(k))


def frame_indices(t: np.ndarray, obs: Observation) -> tuple[np.ndarray, int, float]:
    """Record indices of the camera frames, the exposure in record intervals, and the frame
    interval (s). ``t`` (T,) s: the recorded times, on a regular grid."""
    if len(t) < 2:
        raise ObservationError("the run has fewer than two recorded frames: nothing to observe")
    h = float(t[1] - t[0])
    fi = obs.frame_interval if obs.frame_interval is not None else h
    stride = _whole(fi, h, "frame_interval", "record interval")
    if stride < 1:
        raise ObservationError(f"observation.frame_interval = {fi:g} s is shorter than the record interval ({h:g} s)")
    n_exp = _whole(obs.exposure, h, "exposure", "record interval") if obs.exposure > 0 else 0
    if n_exp > stride:
        raise ObservationError(
            f"observation.exposure = {obs.exposure:g} s is longer than the frame interval ({fi:g} s)"
        )
    t0, t_last = float(t[0]), float(t[-1])
    i0 = int(math.ceil((obs.start - t0) / h - RTOL))
    if i0 > len(t) - 1 - n_exp:
        raise ObservationError(
            f"observation.start = {obs.start:g} s: the recording starts after the run ends ({t_last:g} s)"
        )
    t_end = t_last if obs.duration is None else obs.start + obs.duration
    if t_end > t_last + RTOL * h + 1e-12:
        raise ObservationError(
            f"observation.duration: the recording [{obs.start:g}, {t_end:g}] s ends after the run ({t_last:g} s); "
            f"at most {t_last - obs.start:g} s"
        )
    i_end = min(int(math.floor((t_end - t0) / h + RTOL)), len(t) - 1 - n_exp)
    return np.arange(i0, i_end + 1, stride), n_exp, stride * h


def blur(pos: np.ndarray, idx: np.ndarray, n_exp: int) -> np.ndarray:
    """The positions averaged over each exposure: ``pos`` (T, B, d) um at the record times,
    ``idx`` (F,) the frames' first record, ``n_exp`` the exposure in record intervals ->
    (F, B, d) um, the trapezoid mean of pos[i], ..., pos[i + n_exp] (pos[i] itself if 0)."""
    if n_exp == 0:
        return pos[idx]
    out = 0.5 * (pos[idx] + pos[idx + n_exp])
    for j in range(1, n_exp):
        out += pos[idx + j]
    return out / n_exp


def _lattice(p: np.ndarray, low: np.ndarray, spacing: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(cell index (..., 3) int64, position relative to its cell's view copy (..., 3) um)."""
    finite = np.isfinite(spacing)
    step = np.where(finite, spacing, 1.0)
    cell = np.where(finite, np.floor((p - low) / step), 0.0)
    return cell.astype(np.int64), p - cell * np.where(finite, spacing, 0.0)


def view_overlaps(obs: Observation, low, high) -> bool:
    """Whether the region [low, high] (um, 3D) meets the view or, with ``periodic``, one of its copies."""
    vlo, vhi = (np.asarray(v, float) for v in obs.view.bounds())
    low, high = np.asarray(low, float), np.asarray(high, float)
    for a in range(3):
        p = obs.spacing()[a]
        if math.isinf(p):
            if high[a] < vlo[a] or low[a] > vhi[a]:
                return False
        else:
            shift = (low[a] - vlo[a]) % p  # where the region starts within a cell of the lattice
            if not (shift <= vhi[a] - vlo[a] or shift + (high[a] - low[a]) >= p):
                return False
    return True


def track_bounds(tracks: pd.DataFrame) -> tuple[np.ndarray, np.ndarray]:
    """(lo, hi) (n,) row bounds of each track of a table sorted by particle: track i is rows lo[i] .. hi[i] - 1."""
    lo = np.flatnonzero(np.r_[True, np.diff(tracks["particle"].to_numpy()) != 0]) if len(tracks) else np.empty(0, int)
    return lo, np.r_[lo[1:], len(tracks)].astype(lo.dtype)


@dataclass
class Observed:
    """The tracks a microscope gives and what happened to the others.

    tracks : the tracks table (trackpy layout): ``particle`` (a track, 0 .. n-1), ``body`` (the
    simulated body it is of), ``frame`` (camera frame from the recording's start), ``t`` (s,
    exposure start), ``x, y[, z]`` (um, relative to the view copy). ``attrs["frame_interval_s"]``.
    counts : bodies, frames, seen (tracks cut at the view), too_short, too_long, not_chosen, kept.
    """

    tracks: pd.DataFrame
    counts: dict = field(default_factory=dict)

    def ragged(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The tracks back to back, as :meth:`SummaryPlan.pieces_from_ragged` takes them: t (R,) s,
        positions (R, d) um, and each track's row bounds lo, hi (n,) (:func:`track_bounds`)."""
        dims = [c for c in ("x", "y", "z") if c in self.tracks.columns]
        return (self.tracks["t"].to_numpy(), self.tracks[dims].to_numpy(), *track_bounds(self.tracks))

    def describe(self) -> str:
        c = self.counts
        return (
            f"{c['kept']} track(s) kept of {c['seen']} seen ({c['bodies']} bodies, {c['frames']} frames): "
            f"{c['too_short']} shorter than min_duration, {c['too_long']} longer than max_duration, "
            f"{c['not_chosen']} beyond max_tracks"
        )


def observe(t: np.ndarray, pos: np.ndarray, obs: Observation, *, allow_empty: bool = False) -> Observed:
    """See positions ``pos`` (T, B, 3) um, recorded at ``t`` (T,) s, through the microscope ``obs``
    (the module docstring gives each step and its equation). Raises :class:`ObservationError`
    when the frames do not fit the record (a frame interval or exposure that is not a whole number
    of record intervals, a recording outside the run) and, unless ``allow_empty``, when no track is
    left (the message says how many were seen and why they were dropped)."""
    t = np.asarray(t, dtype=np.float64)
    pos = np.asarray(pos, dtype=np.float64)
    if pos.ndim != 3 or pos.shape[0] != len(t) or pos.shape[2] != 3:
        raise ObservationError(f"positions must be (T, B, 3) with T = {len(t)} times; got {pos.shape}")
    idx, n_exp, fi = frame_indices(t, obs)
    seen_pos = blur(pos, idx, n_exp)  # (F, B, 3)
    F, B, _ = seen_pos.shape
    vlo, vhi = (np.asarray(v, float) for v in obs.view.bounds())
    cell, local = _lattice(seen_pos, vlo, np.asarray(obs.spacing()))
    inside = np.all((local >= vlo) & (local <= vhi), axis=2)  # (F, B)
    # a new track where a body comes into view or moves into another copy of the view
    moved = np.zeros_like(inside)
    moved[1:] = np.any(cell[1:] != cell[:-1], axis=2)
    start = inside & (moved | ~np.vstack([np.zeros((1, B), bool), inside[:-1]]))
    ins, st = inside.T.ravel(), start.T.ravel()  # body-major: each body's frames in order
    track_of = np.cumsum(st) - 1  # track number of every seen row
    rows = np.flatnonzero(ins)
    track = track_of[rows]
    n_seen = int(st.sum())
    n_frames = np.bincount(track, minlength=n_seen)
    dur = (n_frames - 1) * fi
    keep = dur >= obs.min_duration - RTOL * fi
    too_short = int((~keep).sum())
    too_long = 0
    if obs.max_duration is not None:
        long_ = keep & (dur > obs.max_duration + RTOL * fi)
        too_long = int(long_.sum())
        keep &= ~long_
    kept = np.flatnonzero(keep)
    not_chosen = 0
    if obs.max_tracks is not None and len(kept) > obs.max_tracks:
        if obs.choose == "random":
            pick = np.sort(np.random.default_rng([obs.seed, 1]).choice(len(kept), obs.max_tracks, replace=False))
        else:
            pick = np.sort(np.argsort(-dur[kept], kind="stable")[: obs.max_tracks])
        not_chosen = len(kept) - obs.max_tracks
        kept = kept[pick]
    counts = dict(
        bodies=B, frames=F, seen=n_seen, too_short=too_short, too_long=too_long, not_chosen=not_chosen, kept=len(kept)
    )
    d = len(obs.dims)
    sd = np.array([obs.noise_lateral, obs.noise_lateral, obs.noise_axial])[:d]
    noise = np.random.default_rng(obs.seed).normal(size=(len(rows), d)) * sd  # one draw per seen row, in order
    new_id = np.full(n_seen, -1, dtype=np.int64)
    new_id[kept] = np.arange(len(kept))
    sel = new_id[track] >= 0
    r = rows[sel]
    body, frame = r // F, r % F
    xyz = local[frame, body, :d] + noise[sel]
    table = pd.DataFrame(
        {
            "particle": new_id[track[sel]],
            "body": body,
            "frame": frame.astype(np.int64),
            "t": t[idx][frame],
            **{c: xyz[:, i] for i, c in enumerate(obs.dims)},
        }
    )
    table = table.sort_values(["particle", "frame"], kind="stable").reset_index(drop=True)
    table.attrs["frame_interval_s"] = fi
    out = Observed(table, counts)
    if not len(kept) and not allow_empty:
        if n_seen == 0:
            lo, hi = pos.min(axis=(0, 1)), pos.max(axis=(0, 1))
            raise ObservationError(
                f"no body was seen: the view {vlo.tolist()} .. {vhi.tolist()} um (periodic: {obs.periodic}) holds none "
                f"of the {B} bodies in the {F} frames of the recording; the bodies span "
                f"{np.round(lo, 3).tolist()} .. {np.round(hi, 3).tolist()} um"
            )
        raise ObservationError(f"the selection leaves no track: {out.describe()}")
    return out
