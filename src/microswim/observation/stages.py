"""The stages of the observation model, registered in the order they run (:data:`STAGES`).

Each stage is a :class:`Stage`: its name, the fields of the ``[observation]`` table it owns, the
counts it adds to :attr:`Observed.counts <microswim.observation.microscope.Observed>` (of tracks or
bodies seen, and of tracks it dropped), and a function ``apply(seen, obs)`` that fills its part of
the :class:`Seen` record from the parts the stages before it filled. :func:`~.microscope.observe`
runs them in order and writes the table from the record. A new stage (a tracker's linking errors,
say, or a detection threshold) is a function and a :class:`Stage` inserted where it acts; its
fields go into :class:`~.spec.Observation` (``tests/observation`` checks that every field has one
owner, and ``docs/architecture.md`` lists the stages as it lists the measures).

The equations are in :mod:`.microscope`'s docstring, one numbered step per stage.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from .spec import Observation, ObservationError

__all__ = ["RTOL", "SHARED_FIELDS", "STAGES", "Seen", "Stage", "blur", "frame_indices", "stage"]

#: relative tolerance for times and durations to count as whole multiples
RTOL = 1e-6

#: fields more than one stage reads (the seed: of the noise and of the random choice)
SHARED_FIELDS = ("seed",)


@dataclass
class Seen:
    """What the microscope has made of the run so far, filled in by the stages in order.

    Given: ``t`` (T,) s record times, ``pos`` (T, B, 3) um recorded positions.
    frames: ``frames`` (F,) the record index where each camera frame's exposure starts,
        ``frame_interval_s``, ``positions`` (F, B, 3) um, blurred over the exposure.
    view: ``cell`` (F, B, 3) int, the periodic copy of the view that holds it (0 without ``periodic``),
        ``local`` (F, B, 3) um, relative to that copy; ``inside`` (F, B) bool.
    cut: ``rows`` (R,) the seen (frame, body) rows, body-major (row = body * F + frame);
        ``track`` (R,) each row's track; ``n_tracks``; ``duration`` (n_tracks,) s.
    noise: ``error`` (R, d) um, each seen row's localisation error.
    selection: ``kept`` (k,) the kept tracks' numbers, in track order.
    ``counts``: name -> number, each stage's.
    """

    t: np.ndarray
    pos: np.ndarray
    frames: np.ndarray | None = None
    frame_interval_s: float = math.nan
    positions: np.ndarray | None = None
    cell: np.ndarray | None = None
    local: np.ndarray | None = None
    inside: np.ndarray | None = None
    rows: np.ndarray | None = None
    track: np.ndarray | None = None
    n_tracks: int = 0
    duration: np.ndarray | None = None
    error: np.ndarray | None = None
    kept: np.ndarray | None = None
    counts: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Stage:
    """One stage of the observation: ``apply(seen, obs)`` fills its part of ``seen`` (:class:`Seen`)
    from the stages before it; ``fields`` are the :class:`~.spec.Observation` fields it owns and
    ``counts`` the names it adds to ``seen.counts``."""

    name: str
    fields: tuple[str, ...]
    counts: tuple[str, ...]
    apply: Callable[[Seen, Observation], None]

    @property
    def doc(self) -> str:
        """The first line of ``apply``'s docstring: what the stage does."""
        return (self.apply.__doc__ or "").strip().splitlines()[0]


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


def lattice(p: np.ndarray, low: np.ndarray, spacing: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(cell index (..., 3) int64, position relative to its cell's view copy (..., 3) um)."""
    finite = np.isfinite(spacing)
    step = np.where(finite, spacing, 1.0)
    cell = np.where(finite, np.floor((p - low) / step), 0.0)
    return cell.astype(np.int64), p - cell * np.where(finite, spacing, 0.0)


def _frames(seen: Seen, obs: Observation) -> None:
    """Camera frames every frame_interval from start, each position blurred over the exposure."""
    idx, n_exp, fi = frame_indices(seen.t, obs)
    seen.frames, seen.frame_interval_s = idx, fi
    seen.positions = blur(seen.pos, idx, n_exp)  # (F, B, 3)
    F, B, _ = seen.positions.shape
    seen.counts.update(bodies=B, frames=F)


def _view(seen: Seen, obs: Observation) -> None:
    """A body is seen while its blurred position lies inside the view (or a periodic copy of it)."""
    vlo, vhi = (np.asarray(v, float) for v in obs.view.bounds())
    seen.cell, seen.local = lattice(seen.positions, vlo, np.asarray(obs.spacing()))
    seen.inside = np.all((seen.local >= vlo) & (seen.local <= vhi), axis=2)  # (F, B)


def _cut(seen: Seen, obs: Observation) -> None:
    """A track is cut where its body leaves the view; a re-entry, or a move into another copy, is a new track."""
    inside, cell = seen.inside, seen.cell
    B = inside.shape[1]
    moved = np.zeros_like(inside)
    moved[1:] = np.any(cell[1:] != cell[:-1], axis=2)
    start = inside & (moved | ~np.vstack([np.zeros((1, B), bool), inside[:-1]]))
    ins, st = inside.T.ravel(), start.T.ravel()  # body-major: each body's frames in order
    track_of = np.cumsum(st) - 1  # track number of every seen row
    seen.rows = np.flatnonzero(ins)
    seen.track = track_of[seen.rows]
    seen.n_tracks = int(st.sum())
    seen.duration = (np.bincount(seen.track, minlength=seen.n_tracks) - 1) * seen.frame_interval_s
    seen.counts["seen"] = seen.n_tracks


def _noise(seen: Seen, obs: Observation) -> None:
    """Independent Gaussian localisation errors on every seen position, sd noise_lateral (x, y) and noise_axial (z)."""
    d = len(obs.dims)
    sd = np.array([obs.noise_lateral, obs.noise_lateral, obs.noise_axial])[:d]
    seen.error = np.random.default_rng(obs.seed).normal(size=(len(seen.rows), d)) * sd  # one per seen row, in order


def _selection(seen: Seen, obs: Observation) -> None:
    """Tracks outside [min_duration, max_duration] are dropped; then at most max_tracks are kept."""
    fi, dur = seen.frame_interval_s, seen.duration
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
    seen.kept = kept
    seen.counts.update(too_short=too_short, too_long=too_long, not_chosen=not_chosen, kept=len(kept))


#: the stages, in the order they run
STAGES: tuple[Stage, ...] = (
    Stage("frames", ("start", "duration", "frame_interval", "exposure"), ("bodies", "frames"), _frames),
    Stage("view", ("view", "periodic"), (), _view),
    Stage("cut", (), ("seen",), _cut),
    Stage("noise", ("noise_lateral", "noise_axial", "seed"), (), _noise),
    Stage(
        "selection",
        ("min_duration", "max_duration", "max_tracks", "choose", "seed"),
        ("too_short", "too_long", "not_chosen", "kept"),
        _selection,
    ),
)


def stage(name: str) -> Stage:
    """The registered stage ``name``."""
    for s in STAGES:
        if s.name == name:
            return s
    raise KeyError(f"no observation stage {name!r}; stages: {', '.join(s.name for s in STAGES)}")


def markdown() -> str:
    """The stages as a markdown table (name, fields, counts, what it does), in their order: the
    table of ``docs/architecture.md`` (a test holds the two equal)."""

    def code(names):
        return ", ".join(f"`{n}`" for n in names) or "-"

    rows = ["| stage | fields | counts | what it does |", "|---|---|---|---|"]
    rows += [f"| `{s.name}` | {code(s.fields)} | {code(s.counts)} | {s.doc} |" for s in STAGES]
    return "\n".join(rows)
