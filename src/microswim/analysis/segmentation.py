"""Helical segmentation of noisy tracks: methods that use the known localisation noise.

:func:`microswim.analysis.helix.helical_segments` (the ``"window"`` method) splits a piece at the
peaks of a change-point gain between the helix axes of windows of W = P + L frames (P the helix
period, L = P / 4 the chord lag), where the angle between the windows' axes is at least
``min_angle_deg``. Localisation noise (sd sigma_a per axis a, um; x, y lateral, z axial) breaks it
in two places:

1. the period: :func:`~microswim.analysis.helix.estimate_period` takes twice the first local
   minimum of the one-frame chord velocities' autocorrelation at lags >= 2; the noise adds
   ``2 sigma^2 / dt^2`` to those chords' variance and its sampling scatter puts a minimum at a
   lag of a few frames, so P, L and W shrink (measured on the Figure 3 population at 100 frames/s:
   0.86 s -> 0.08 s at 0.05, 0.2 um), and the peaks, at least W apart, multiply;
2. the window axes: the chord velocities carry the noise sqrt(2) sigma / (L dt) per axis, and the
   window axes' angle, compared with a fixed threshold, exceeds it by chance.

Three methods that use the noise, registered in :data:`SEGMENTATION_METHODS` beside ``"window"``:

``"smoothed"``: every coordinate of every piece is smoothed by the Rauch-Tung-Striebel smoother of
    :mod:`.smoothing` (constant-velocity model, the noise variance given, the process noise by
    maximum likelihood per piece and axis); the period is estimated and the pieces are split by the
    ``"window"`` method on the smoothed positions; the helices are fitted to the raw positions.
``"smoothed_confirmed"`` (the default with a noise): ``"smoothed"``, then every event is confirmed
    by the helices fitted to the whole raw segments on either side (:func:`confirm_events`): where
    their axes differ by less than :data:`CONFIRM_FRACTION` x ``min_angle_deg`` the event is
    dropped and the two segments are merged and refitted, smallest angle first. The smoother
    leaves slow wiggles of the noise that the window axes (one turn each) take for axis changes;
    a fit to whole segments averages them out.
``"threshold"``: the period from the smoothed positions (as ``"smoothed"``: it cannot be had from
    the raw chords), the windows on the raw positions, and an event needs its window angle above
    what the noise alone gives there (:func:`axis_angle_threshold`): with the chords' covariance in a
    window, eigenvalues l_0 <= l_1 <= l_2 and eigenvectors e_k (e_0 the axis), n chords, the
    least-variance direction's error towards e_k has variance (principal components, Anderson 1963)

        var delta_k = s_0^2 l_k / (n (l_k - s_0^2)^2),   s_0^2 = 2 sum_a (e_0a sigma_a)^2 / (L dt)^2,

    (s_0^2 the chord noise along the axis, all the variance a helix's chords have there; chords L
    frames apart share one error, the others none, so n counts them), and the angle D between two
    windows' axes, with V the sum of var delta_k over both windows and k = 1, 2, is Rayleigh,
    P(D > theta) = exp(-theta^2 / V), so the threshold is theta_alpha = sqrt(V ln(1 / alpha)),
    alpha = :data:`FALSE_ALARM` per peak, and an event needs max(min_angle_deg, theta_alpha).

With ``noise_um`` None or all zeros every method is the ``"window"`` method, bit for bit.
Cost (measured on the Figure 3 population at 100 frames/s, one core): the smoother, by the
compiled twins of :mod:`.smoothing`, ~0.07 s for the 270 series of 90 tracks of 40 s (its NumPy
reference ~0.6 s: maximum likelihood on a 25-point grid, one ``scipy.signal.lfilter`` pass
each; the filter and smoother vectorised over all series of one frame interval); the
confirmation one fit per segment of the split pieces, in one call (the fits the segments that
stay keep: :func:`confirm_fitted_events`), and one per dropped event; on 90 tracks of 20 s, the
threshold's windows one 3 x 3 eigen-decomposition per frame and window (~0.5 s) and today's
method ~0.1 s (benchmarks/noise_segmentation.py records each method's time).

2D tracks (widefield, x, y only): :func:`projected_segments` (see there).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy import signal, stats

from .helix_chords import _as_pieces, cut_at_peaks, estimate_period, piece_windows
from .helix_constants import FIT_FIELDS
from .smoothing import smooth_pieces
from .tracks import AnalysisInputError

__all__ = [
    "CONFIRM_FRACTION",
    "DEFAULT_NOISY_METHOD",
    "FALSE_ALARM",
    "SEGMENTATION_METHODS",
    "SegmentationMethod",
    "axis_angle_threshold",
    "confirm_events",
    "confirm_fitted_events",
    "noise_given",
    "projected_segments",
    "segment_fits",
    "segmentation_method",
    "split_threshold",
]

#: The probability that noise alone makes one gain peak's window angle exceed the threshold of
#: the ``"threshold"`` method (and of the 2D method).
FALSE_ALARM = 1e-3
#: The events of ``"smoothed_confirmed"`` whose whole segments' fitted axes differ by less than this
#: fraction of ``min_angle_deg`` are dropped (:func:`confirm_events`). Measured on the Figure 3
#: population (docs/noise-segmentation.md): 1 drops the events of 10-20 degrees that the
#: noise-free analysis keeps (mean angle +5 degrees, rate -10 % at the lowest noise), 0.5 keeps
#: them and still drops the spurious events, whose fitted angles are a few degrees.
CONFIRM_FRACTION = 0.5


def noise_given(noise_um, d):
    """The noise per axis as a (d,) float64 array, um, or None when it is None or all zeros;
    :class:`AnalysisInputError` for a wrong length, a negative or a non-finite value."""
    if noise_um is None:
        return None
    s = np.atleast_1d(np.asarray(noise_um, dtype=np.float64))
    if s.shape == (1,):
        s = np.full(d, s[0])
    if s.shape != (d,) or not np.all(np.isfinite(s)) or np.any(s < 0):
        raise AnalysisInputError(f"noise_um must be {d} finite values >= 0 (um, one per axis), got {noise_um!r}")
    return s if np.any(s > 0) else None


def _window_eigen(c, W, L):
    """Eigen-decomposition of the covariance of the lag-L chords c (n, 3) in the left windows
    (chords [i - W, i - L]) and right windows (chords [i, i + W - L]) of every boundary i
    (0..n + L), as :func:`microswim.analysis.helix._window_axes` forms them. Returns, for left
    and right: eigenvalues (n + L + 1, 3) ascending, eigenvectors (n + L + 1, 3, 3) (columns),
    counts (n + L + 1,); NaN where a window is short."""
    S1 = np.concatenate([np.zeros((1, 3)), np.cumsum(c, axis=0)])
    S2 = np.concatenate([np.zeros((1, 3, 3)), np.cumsum(c[:, :, None] * c[:, None, :], axis=0)])
    n = len(c)
    i = np.arange(n + L + 1)
    need = max(3, (W - L + 1) // 2)

    def window(lo, hi):
        lo, hi = np.clip(lo, 0, n), np.clip(hi, 0, n)
        cnt = (hi - lo).astype(np.float64)
        good = cnt >= need
        vals, vecs = np.full((len(i), 3), np.nan), np.full((len(i), 3, 3), np.nan)
        m = (S1[hi] - S1[lo])[good] / cnt[good, None]
        cov = (S2[hi] - S2[lo])[good] / cnt[good, None, None] - m[:, :, None] * m[:, None, :]
        vals[good], vecs[good] = np.linalg.eigh(cov)
        return vals, vecs, np.where(good, cnt, np.nan)

    return window(i - W, i - L + 1), window(i, i + W - L + 1)


def axis_angle_threshold(vals, vecs, count, noise_um, L, dt, alpha=FALSE_ALARM):
    """The window angle that noise alone exceeds with probability ``alpha`` (degrees), per
    boundary (module docstring): V = sum over both windows and k = 1, 2 of
    s_0^2 l_k / (n (l_k - s_0^2)^2), theta = sqrt(V ln(1 / alpha)).

    vals, vecs, count : the left and right windows' (:func:`_window_eigen`), each a pair.
    noise_um : (3,) sd per axis, um.  L : chord lag, frames.  dt : frame interval, s.
    Returns (M,) degrees; 180 where the noise swamps the helix (l_k <= 2 s_0^2) or a window is short.
    """
    sig = np.asarray(noise_um, dtype=np.float64)
    V = 0.0
    for lam, vec, n in zip(vals, vecs, count):
        s0 = 2.0 * np.einsum("...a,a->...", vec[..., :, 0] ** 2, sig**2) / (L * dt) ** 2
        for k in (1, 2):
            lk = lam[:, k]
            with np.errstate(invalid="ignore", divide="ignore"):
                v = np.where(lk > 2.0 * s0, s0 * lk / (n * (lk - s0) ** 2), np.inf)
            V = V + np.where(np.isfinite(n), v, np.inf)
    theta = np.degrees(np.sqrt(V * np.log(1.0 / alpha)))
    return np.minimum(np.nan_to_num(theta, nan=180.0, posinf=180.0), 180.0)


def split_threshold(t, pos, period, min_angle_deg, pause_fraction, trim, noise_um):
    """One piece split by the ``"threshold"`` method (module docstring): the ``"window"``
    method's steps (:func:`microswim.analysis.helix._split_piece`, the same pauses, windows,
    gain and peaks) with the angle threshold max(min_angle_deg, :func:`axis_angle_threshold`).

    t : (N,) s.  pos : (N, 3) raw positions, um.  period : s (NaN: none).  noise_um : (3,) um.
    Returns segments (K, 2) int64 and events (E, 3) rows of ``EVENT_FIELDS``.
    """
    early, win = piece_windows(t, pos, period, pause_fraction)
    if early is not None:
        return early
    dt, L, W, active, ca = win
    n_active = len(active)
    (lv, le, ln), (rv, re, rn) = _window_eigen(ca, W, L)
    # the "window" method's score and gain, from the same decomposition
    joint = _window_eigen_joint(ca, W, L)
    left, right = _orient(le, ca, W, L, "left"), _orient(re, ca, W, L, "right")
    score = np.nan_to_num(np.degrees(np.arccos(np.clip(np.sum(left * right, axis=-1), -1.0, 1.0))), nan=0.0)
    gain = np.nan_to_num(joint - lv[:, 0] * ln - rv[:, 0] * rn, nan=0.0)
    thr = np.maximum(min_angle_deg, axis_angle_threshold((lv, rv), (le, re), (ln, rn), noise_um, L, dt))
    peaks, _ = signal.find_peaks(gain, distance=W)
    peaks = peaks[(score[peaks] >= thr[peaks]) & (peaks > 0) & (peaks < n_active)]
    return cut_at_peaks(t, active, peaks, score, W, trim)


def _window_eigen_joint(c, W, L):
    """Residual sum of squares (count x least eigenvalue) of the joint windows (chords
    [i - W, i + W - L]) of every boundary; NaN where short."""
    S1 = np.concatenate([np.zeros((1, 3)), np.cumsum(c, axis=0)])
    S2 = np.concatenate([np.zeros((1, 3, 3)), np.cumsum(c[:, :, None] * c[:, None, :], axis=0)])
    n = len(c)
    i = np.arange(n + L + 1)
    lo, hi = np.clip(i - W, 0, n), np.clip(i + W - L + 1, 0, n)
    cnt = (hi - lo).astype(np.float64)
    good = cnt >= max(3, (W - L + 1) // 2)
    m = (S1[hi] - S1[lo])[good] / cnt[good, None]
    cov = (S2[hi] - S2[lo])[good] / cnt[good, None, None] - m[:, :, None] * m[:, None, :]
    out = np.full(len(i), np.nan)
    out[good] = np.linalg.eigvalsh(cov)[:, 0] * cnt[good]
    return out


def _orient(vecs, c, W, L, side):
    """The least-variance eigenvectors of the left or right windows, oriented along the window's
    mean chord (as :func:`microswim.analysis.helix._oriented_axis`)."""
    S1 = np.concatenate([np.zeros((1, 3)), np.cumsum(c, axis=0)])
    n = len(c)
    i = np.arange(n + L + 1)
    lo, hi = (i - W, i - L + 1) if side == "left" else (i, i + W - L + 1)
    lo, hi = np.clip(lo, 0, n), np.clip(hi, 0, n)
    m = S1[hi] - S1[lo]
    a = vecs[:, :, 0]
    return np.where((np.sum(a * m, axis=-1) < 0)[:, None], -a, a)


def confirm_events(t, pos, segments, events, min_angle_deg, min_points, fit_segments):
    """Drop the events whose neighbouring whole segments' fitted helix axes differ by less than
    :data:`CONFIRM_FRACTION` x ``min_angle_deg`` (degrees), merging the two segments, smallest
    angle first, refitting the
    merged segment each time, until every event left has its angle (or a neighbour too short
    to fit: fewer than ``min_points`` frames). The window axes that found the events rest on
    about one turn each, the fits on whole segments: the fits' axes are the better measure of
    whether the axis changed.

    t : (N,) s.  pos : (N, 3) raw positions, um.  segments (K, 2) int64, events (K - 1, 3) of
    one piece (a split_piece's output).  fit_segments : an engine's ``fit_segments``.
    Returns segments (K', 2), events (K' - 1, 3) (:func:`confirm_fitted_events` without the fits).
    """
    if not len(events):
        return segments, events
    T = np.ascontiguousarray(t, dtype=np.float64)
    POS = np.ascontiguousarray(pos, dtype=np.float64)
    fits = segment_fits(T, POS, segments, min_points, fit_segments)
    return confirm_fitted_events(T, POS, segments, events, fits, min_angle_deg, min_points, fit_segments)[:2]


def segment_fits(T, POS, segments, min_points, fit_segments):
    """The fit rows (K, 15) of :data:`.helix_constants.FIT_FIELDS` of the segments (K, 2)
    T[a:b], POS[a:b] (float64, C-contiguous) by ``fit_segments`` in one call, NaN rows for those
    of fewer than ``min_points`` frames."""
    segments = np.asarray(segments, dtype=np.int64).reshape(-1, 2)
    out = np.full((len(segments), len(FIT_FIELDS)), np.nan)
    k = np.flatnonzero(segments[:, 1] - segments[:, 0] >= min_points)
    if len(k):
        out[k] = fit_segments(T, POS, np.ascontiguousarray(segments[k, 0]), np.ascontiguousarray(segments[k, 1]))
    return out


def confirm_fitted_events(T, POS, segments, events, fits, min_angle_deg, min_points, fit_segments):
    """:func:`confirm_events` with the segments' fits given and kept: ``fits`` (K, 15) rows of
    :data:`.helix_constants.FIT_FIELDS` of the segments (NaN rows for those shorter than
    ``min_points``; :func:`segment_fits`), the axis the first three fields. Each merged segment is
    fitted once (``fit_segments`` of that segment alone), and only the angles of its two new
    neighbour pairs are computed again: the same angles, merges and fits as refitting and
    recomputing everything each time.

    T : (N,) s, POS : (N, 3) um, float64 C-contiguous (the piece's raw positions).
    Returns segments (K', 2) int64, events (K' - 1, 3), fits (K', 15) of the segments left (the
    rows given for those not merged, the refits for the merged ones).
    """
    segs = [tuple(sg) for sg in np.asarray(segments).tolist()]
    rows = [tuple(r) for r in np.asarray(events).tolist()]
    fits = list(np.asarray(fits, dtype=np.float64).reshape(len(segs), len(FIT_FIELDS)))
    if not rows:
        return (*_as_pieces(segs, rows), np.array(fits).reshape(-1, len(FIT_FIELDS)))

    def refit(seg):
        a, b = seg
        if b - a < min_points:
            return np.full(len(FIT_FIELDS), np.nan)
        return fit_segments(T, POS, np.array([a], np.int64), np.array([b], np.int64))[0]

    def cos_between(k):  # the neighbour pair (k, k + 1)
        return fits[k][:3] @ fits[k + 1][:3]

    cos = [cos_between(k) for k in range(len(rows))]
    while rows:
        with np.errstate(invalid="ignore"):
            ang = np.degrees(np.arccos(np.clip(np.array(cos), -1.0, 1.0)))
        k = int(np.argmin(np.where(np.isfinite(ang), ang, np.inf)))
        if not (np.isfinite(ang[k]) and ang[k] < CONFIRM_FRACTION * min_angle_deg):
            break
        merged = (segs[k][0], segs[k + 1][1])
        segs[k : k + 2] = [merged]
        fits[k : k + 2] = [refit(merged)]
        del rows[k]
        del cos[k]  # the pair (k, k + 1) merged; the pairs (k - 1, k) and (k, k + 1) are new
        if k > 0:
            cos[k - 1] = cos_between(k - 1)
        if k < len(rows):
            cos[k] = cos_between(k)
    return (*_as_pieces(segs, rows), np.array(fits).reshape(-1, len(FIT_FIELDS)))


@dataclass(frozen=True)
class SegmentationMethod:
    """One way to split the pieces of a track set into helical segments, chosen by name
    (:data:`SEGMENTATION_METHODS`).

    prepare(T, POS, lo, hi, noise_um) -> (POS_split (N, 3), POS_period (N, 3)): the positions the
        pieces are split on and those their periods are estimated from (the fits always take the
        raw positions);
    split(engine, noise_um) -> split_piece(t, pos, period, min_angle_deg, pause_fraction, trim):
        the engine's :attr:`HelixEngine.split_piece` or a replacement with the same signature;
    confirm : whether the events are then confirmed by the fits of the whole segments
        (:func:`confirm_events`, on the raw positions).
    """

    name: str
    description: str
    prepare: Callable
    split: Callable
    confirm: bool = False


def _raw(T, POS, lo, hi, noise_um):
    return POS, POS


def _smoothed(T, POS, lo, hi, noise_um):
    sm = np.ascontiguousarray(smooth_pieces(T, POS, lo, hi, noise_um)[0])
    return sm, sm


def _smoothed_period(T, POS, lo, hi, noise_um):
    return POS, np.ascontiguousarray(smooth_pieces(T, POS, lo, hi, noise_um)[0])


def _engine_split(engine, noise_um):
    return engine.split_piece


def _threshold_split(engine, noise_um):
    def split(t, pos, period, min_angle_deg, pause_fraction, trim):
        return split_threshold(t, pos, period, min_angle_deg, pause_fraction, trim, noise_um)

    return split


#: The segmentation methods by name. ``"window"``: :func:`~microswim.analysis.helix.helical_segments`
#: on the raw positions (the noise is not used); ``"smoothed"`` and ``"threshold"``: the module
#: docstring. Every method is ``"window"`` when the noise is None or zero.
SEGMENTATION_METHODS = {
    "window": SegmentationMethod("window", "window axes of the raw positions (noise not used)", _raw, _engine_split),
    "smoothed": SegmentationMethod(
        "smoothed", "window axes of the RTS-smoothed positions (microswim.analysis.smoothing)", _smoothed, _engine_split
    ),
    "smoothed_confirmed": SegmentationMethod(
        "smoothed_confirmed",
        "as 'smoothed', then the events whose whole segments' fitted axes differ by less than "
        "CONFIRM_FRACTION x min_angle_deg dropped",
        _smoothed,
        _engine_split,
        confirm=True,
    ),
    "threshold": SegmentationMethod(
        "threshold",
        "window axes of the raw positions, period from the smoothed ones, noise-calibrated angle threshold",
        _smoothed_period,
        _threshold_split,
    ),
}
#: The method used when the noise is given and no method is named.
DEFAULT_NOISY_METHOD = "smoothed_confirmed"


def segmentation_method(method):
    """The :class:`SegmentationMethod` named ``method`` (None: :data:`DEFAULT_NOISY_METHOD`);
    :class:`~microswim.analysis.AnalysisInputError` naming the known methods otherwise."""
    if isinstance(method, SegmentationMethod):
        return method
    if method is None:
        method = DEFAULT_NOISY_METHOD
    try:
        return SEGMENTATION_METHODS[method]
    except (KeyError, TypeError):
        names = ", ".join(repr(k) for k in SEGMENTATION_METHODS)
        raise AnalysisInputError(f"unknown segmentation method {method!r}: choose one of {names}") from None


def projected_segments(
    t, pos, *, noise_um=None, smoothed=None, period_s=None, min_angle_deg=20.0, trim=1, alpha=FALSE_ALARM
):
    """Reorientations of one 2D (projected) piece from its direction of motion.

    Method. The positions are smoothed (RTS, :mod:`.smoothing`, when the noise is given); P is the
    helix period of the smoothed projected track (``period_s``, default
    :func:`~microswim.analysis.helix.estimate_period`, which takes any dimension) in frames. The
    mean velocity over one turn before and after each frame i,
    m_-(i) = (s_i - s_{i-P}) / (P dt) and m_+(i) = (s_{i+P} - s_i) / (P dt) (s the smoothed
    positions), averages out the projected helix's circle; the score is the angle between m_- and
    m_+, the gain |m_+ - m_-|^2. Events are the peaks of the gain at least P frames apart where
    the score is at least max(min_angle_deg, theta_alpha): the noise makes each window's
    direction err by about sqrt(2) sigma / (P dt |m|) radians (sigma the lateral noise, the larger
    of x and y), the difference of two such is Gaussian with variance
    V = 2 sigma^2 / (P dt)^2 (1 / |m_-|^2 + 1 / |m_+|^2), and theta_alpha = z sqrt(V), z the
    two-sided normal quantile of ``alpha``. Segments are the stretches between events, less
    ``trim`` frames at each end.

    t : (N,) regular times, s.  pos : (N, 2) um.  noise_um : (2,) sd, um, or None.
    smoothed : (N, 2) the smoothed positions when already computed (:func:`.smoothing.smooth_pieces`).
    Returns segments (K, 2) int64 (start, stop) and events (E, 3) rows of ``EVENT_FIELDS``
    (``t_s`` = ``t_end_s``, the frame of the peak; ``score_deg``).
    """
    t = np.asarray(t, dtype=np.float64)
    pos = np.asarray(pos, dtype=np.float64)
    n = len(t)
    if n < 12:
        return _as_pieces([(0, n)] if n >= 4 else [], [])
    sig = noise_given(noise_um, pos.shape[1])
    if smoothed is not None:
        sm = np.asarray(smoothed, dtype=np.float64)
    else:
        sm = pos if sig is None else smooth_pieces(t, pos, [0], [n], sig)[0]
    dt = float(np.median(np.diff(t)))
    period = estimate_period(t, sm) if period_s is None else period_s
    P = int(round(period / dt)) if np.isfinite(period) else n // 4
    P = int(np.clip(P, 2, max(2, n // 3)))
    if n < 2 * P + 4:
        return _as_pieces([(0, n)], [])
    i = np.arange(P, n - P)
    m_minus = (sm[i] - sm[i - P]) / (P * dt)
    m_plus = (sm[i + P] - sm[i]) / (P * dt)
    nm, npl = np.linalg.norm(m_minus, axis=1), np.linalg.norm(m_plus, axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        cos = np.sum(m_minus * m_plus, axis=1) / (nm * npl)
        score = np.nan_to_num(np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))), nan=0.0)
        if sig is None:
            thr = np.full(len(i), float(min_angle_deg))
        else:
            s = float(np.max(sig))
            V = 2.0 * s * s / (P * dt) ** 2 * (1.0 / nm**2 + 1.0 / npl**2)
            z = stats.norm.isf(alpha / 2.0)
            thr = np.maximum(min_angle_deg, np.nan_to_num(np.degrees(z * np.sqrt(V)), nan=180.0, posinf=180.0))
    gain = np.sum((m_plus - m_minus) ** 2, axis=1)
    peaks, _ = signal.find_peaks(gain, distance=P)
    peaks = peaks[score[peaks] >= thr[peaks]]
    frames = i[peaks]
    rows = [(t[f], t[f], score[p]) for f, p in zip(frames, peaks)]
    edges = [0, *frames.tolist(), n - 1]
    segments = []
    for k, (a, b) in enumerate(zip(edges[:-1], edges[1:])):
        a2, b2 = (a + trim if k > 0 else a), (b - trim if k < len(edges) - 2 else b)
        segments.append((a2, b2 + 1))
    return _as_pieces(segments, rows)
