"""What a microscope sees of a simulation: frames, motion blur, a finite view, cut tracks, noise,
track selection.

:func:`observe` turns recorded positions ``pos`` (T, B, 3) um at times ``t`` (T,) s (a result
file's frames, or :func:`microswim.calibration.model.simulate_positions` in memory) into a
tracks table as a tracker exports it, by the registered stages of :mod:`.stages` (named in
brackets), in order:

1. **Frames** [frames]. Camera frames every ``frame_interval`` = s record intervals (s a whole number),
   from ``start`` to ``start + duration``; frame f is exposed over [t_f, t_f + t_e].
2. **Motion blur** [frames]. The seen position is the average of the path over the exposure,
   x_f = (1/t_e) int_{t_f}^{t_f + t_e} x dt, by the trapezoid rule on the recorded samples
   (t_e = e record intervals, e a whole number; the exact mean of the path's linear
   interpolation). For Brownian motion this gives
   MSD(tau) = 2 d D (tau - t_e / 3 - h^2 / (6 t_e)) for tau >= t_e, h the record interval: Savin
   and Doyle (Biophys. J. 88, 623, 2005) for the continuous average, less the variance of the
   linear interpolation's Brownian bridges (h -> 0 gives theirs).
3. **The view** [view, cut]. A body is seen while its blurred position lies inside the view (a box; or an xy
   field and |z - focal_z| <= depth / 2, the tracks then 2D). Its track is cut where it leaves;
   a re-entry is a new track (a new ``particle``), as a tracker does. With ``periodic`` spacing
   P the view is repeated on a lattice (copy k at low + k P): a body is seen in whichever copy
   holds it, at its position relative to that copy, and a move into another copy is a new track.
   A body starting uniformly in one lattice cell then stands for the uniform population of all
   its translates (density 1 / P_x P_y P_z per body), which the one view sees.
4. **Localisation noise** [noise]. Independent Gaussian errors per frame, sd ``noise_lateral`` on x, y
   and ``noise_axial`` on z; they add 2 (sx^2 + sy^2 + sz^2) to the MSD at every lag > 0
   (Michalet, Phys. Rev. E 82, 041914, 2010).
5. **Selection** [selection]. Tracks shorter than ``min_duration`` or longer than ``max_duration`` (duration =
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
from .stages import STAGES, Seen, blur, frame_indices

__all__ = ["Observed", "blur", "frame_indices", "observe", "track_bounds", "view_overlaps"]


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
    """See positions ``pos`` (T, B, 3) um, recorded at ``t`` (T,) s, through the microscope ``obs``:
    the registered stages (:data:`.stages.STAGES`, the module docstring gives each step and its
    equation) in order, then the tracks table. Raises :class:`ObservationError` when the frames do
    not fit the record (a frame interval or exposure that is not a whole number of record
    intervals, a recording outside the run) and, unless ``allow_empty``, when no track is left (the
    message says how many were seen and why they were dropped)."""
    t = np.asarray(t, dtype=np.float64)
    pos = np.asarray(pos, dtype=np.float64)
    if pos.ndim != 3 or pos.shape[0] != len(t) or pos.shape[2] != 3:
        raise ObservationError(f"positions must be (T, B, 3) with T = {len(t)} times; got {pos.shape}")
    seen = Seen(t, pos)
    for st in STAGES:
        st.apply(seen, obs)
    out = Observed(_table(seen, obs), {k: seen.counts[k] for k in COUNTS})
    if not seen.counts["kept"] and not allow_empty:
        if seen.counts["seen"] == 0:
            vlo, vhi = (np.asarray(v, float) for v in obs.view.bounds())
            lo, hi = pos.min(axis=(0, 1)), pos.max(axis=(0, 1))
            raise ObservationError(
                f"no body was seen: the view {vlo.tolist()} .. {vhi.tolist()} um (periodic: {obs.periodic}) holds none "
                f"of the {seen.counts['bodies']} bodies in the {seen.counts['frames']} frames of the recording; the "
                f"bodies span {np.round(lo, 3).tolist()} .. {np.round(hi, 3).tolist()} um"
            )
        raise ObservationError(f"the selection leaves no track: {out.describe()}")
    return out


#: the counts of :attr:`Observed.counts`, in their order
COUNTS = ("bodies", "frames", "seen", "too_short", "too_long", "not_chosen", "kept")


def _table(seen: Seen, obs: Observation) -> pd.DataFrame:
    """The kept tracks' rows as a tracker exports them (:class:`Observed`), renumbered 0 .. k-1."""
    F = seen.positions.shape[0]
    new_id = np.full(seen.n_tracks, -1, dtype=np.int64)
    new_id[seen.kept] = np.arange(len(seen.kept))
    sel = new_id[seen.track] >= 0
    r = seen.rows[sel]
    body, frame = r // F, r % F
    d = len(obs.dims)
    xyz = seen.local[frame, body, :d] + seen.error[sel]
    table = pd.DataFrame(
        {
            "particle": new_id[seen.track[sel]],
            "body": body,
            "frame": frame.astype(np.int64),
            "t": seen.t[seen.frames][frame],
            **{c: xyz[:, i] for i, c in enumerate(obs.dims)},
        }
    )
    table = table.sort_values(["particle", "frame"], kind="stable").reset_index(drop=True)
    table.attrs["frame_interval_s"] = seen.frame_interval_s
    return table
