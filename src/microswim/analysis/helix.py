"""Helices: helix fits and helical segments of tracks.

The forward model of one bacterium's helix and its inverse (propulsive force and motor torque
from a fitted helix) are physics, in :mod:`microswim.model.helix_kinematics`
(``propulsion_kinematics``, ``infer_propulsion``, ``PropulsionEstimate``; importable from
:mod:`microswim.analysis` too).

Helix fit of one segment (positions r_j at times t_j, um and s):

1. axis a (start): the chord velocities c_j = (r_{j+1} - r_j) / (t_{j+1} - t_j) of a
   helix all have the same component v_par along the axis (for any sampling
   interval), so a is the direction of least variance of the c_j (principal
   component analysis); a is oriented along the mean chord (net travel), so
   v_par >= 0; first with one-frame chords, then with chords of a quarter
   turn (same axial component, less noise);
2. radius (start): algebraic (Kasa) circle fit to the positions projected on the
   plane perpendicular to a;
3. angular velocity: slope of the unwrapped polar angle about the circle's
   centre against time (needs fewer than half a turn between samples);
   v_par: slope of the axial coordinate against time;
4. the helix r(t) = c + v_par t a + R (cos(omega t + phi) u + sin(omega t + phi) w)
   fitted to every coordinate by least squares with variable projection: given the axis a
   and omega the model is linear in (c, v_par, A = R cos phi, B = R sin phi), so those are
   eliminated in closed form and only (a, omega) are searched. With X_j the positions less
   their mean and t_j the times less theirs (so c_a = 0), z_j = X_j.u + i X_j.w and
   E = sum exp(i omega t_j), the projected cost is

       F(a, omega) = sum |X_j|^2 - (a.m_t)^2 / S_tt - kappa Gamma,
       m_t = sum t_j X_j,  S_tt = sum t_j^2,  kappa = n / (n^2 - |E|^2),
       Gamma = |Z|^2 = |Pc|^2 + |Ps|^2 - (a.Pc)^2 - (a.Ps)^2 + 2 a.(Pc x Ps),
       Pc = sum X_j cos(omega t_j),  Ps = sum X_j sin(omega t_j),

   (Z = sum z_j exp(-i omega t_j); the optimal A + i B = n Z / (n^2 - |E|^2), v_par =
   a.m_t / S_tt). At fixed omega, F is a quadratic in a on the unit sphere, whose global
   minimum is a secular equation in a 3 x 3 eigenbasis: the profile f(omega) = min_a F is
   exact and cheap (one pass over the points per omega), and even in omega ((a, omega) and
   (-a, -omega) are one helix). omega is the local minimum of f downhill from the algebraic
   start's |omega| (step 3): march in steps of a tenth of f's side-lobe spacing pi / max|t_j|
   until f rises, the root of f' (the envelope theorem: dF/domega at the optimal axis) in
   that bracket, then from a side lobe (omega +- pi / max|t_j|) where f is lower there, a few
   times. The linear parameters by ``np.linalg.lstsq`` at the end;
5. pitch = 2 pi v_par / |omega|, frequency = |omega| / (2 pi) Hz, handedness
   +1 (right) if the rotation about the travel direction is anticlockwise,
   -1 (left), 0 for circles and straight segments.

All steps are exact for a noise-free helix sampled at any rate above two
samples per turn.

Engines. This module is the plain NumPy/SciPy reference; :mod:`.helix_fast` is its compiled
twin (the same definitions, numba). Each is one :class:`HelixEngine` in :data:`HELIX_ENGINES`,
``"numpy"`` and ``"numba"``: the same four steps with one signature (the periods of pieces, the
window scores, the segmentation of one piece, the fits of many segments). The functions of
track sets (:func:`segment_tracks`, :func:`segment_pieces`, :func:`helices`,
:func:`microswim.analysis.reorientations`) take ``engine=`` by name, ``"numba"`` by default,
and run one path whichever it is; the one-track functions (:func:`fit_helix`,
:func:`helical_segments`, :func:`estimate_period`) are the reference's. The constants and
columns of both engines are in :mod:`.helix_constants`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass

import numpy as np
import pandas as pd
from scipy import optimize, signal

from . import helix_fast
from .helix_chords import _chord_velocities, cut_at_peaks, estimate_period, piece_windows
from .helix_constants import (
    EVENT_COLUMNS,
    EVENT_FIELDS,
    FIT_COLUMNS,
    FIT_FIELDS,
    MARCH,
    MAX_HOPS,
    NEWTON_RTOL,
    SEGMENT_COLUMNS,
    STRAIGHT_RTOL,
    VP_MAXEV,
)
from .segmentation import confirm_fitted_events, noise_given, segment_fits, segmentation_method
from .tracks import AnalysisInputError, as_tracks, iter_tracks
from .turning import gap_free_pieces

__all__ = [
    "DEFAULT_HELIX_ENGINE",
    "HELIX_ENGINES",
    "HelixEngine",
    "HelixFit",
    "estimate_period",
    "fit_helix",
    "helical_segments",
    "helices",
    "helix_engine",
    "segment_canonical",
    "segment_pieces",
    "segment_tracks",
]


@dataclass(frozen=True)
class HelixFit:
    """One fitted helical segment.

    axis : (3,) unit vector along the net travel.
    radius_um, pitch_um (um); omega_rad_s (rad/s, >= 0); frequency_hz;
    handedness (+1 right, -1 left, 0 circle or line); axial_speed_um_s (um/s);
    speed_um_s = sqrt(v_par^2 + (R omega)^2); turns = omega (t1 - t0) / 2 pi;
    rms_um, the root-mean-square distance of the points from the fitted helix;
    t_start_s, t_end_s, n_points.
    """

    axis: np.ndarray
    radius_um: float
    pitch_um: float
    omega_rad_s: float
    frequency_hz: float
    handedness: int
    axial_speed_um_s: float
    speed_um_s: float
    turns: float
    rms_um: float
    t_start_s: float
    t_end_s: float
    n_points: int

    def as_dict(self):
        d = asdict(self)
        d.update(zip(("axis_x", "axis_y", "axis_z"), d.pop("axis")))
        return d


def _oriented_axis(cov, mean):
    """Least-variance eigenvector(s), oriented along the mean, and the least
    eigenvalue(s); batched over [..., 3, 3]."""
    vals, vecs = np.linalg.eigh(cov)
    a = vecs[..., :, 0]
    flip = np.sum(a * mean, axis=-1) < 0
    return np.where(flip[..., None], -a, a), vals[..., 0]


def fit_helix(t, pos):
    """Fit a circular helix to one segment (method in the module docstring).

    Parameters
    ----------
    t : (N,) increasing times, s.  pos : (N, 3) positions, um; N >= 4.

    Returns :class:`HelixFit`.
    """
    t = np.asarray(t, dtype=np.float64)
    pos = np.asarray(pos, dtype=np.float64)
    if pos.ndim != 2 or pos.shape[1] != 3 or len(t) != len(pos):
        raise AnalysisInputError(f"fit_helix needs (N,) times and (N, 3) positions, got {t.shape} and {pos.shape}")
    if len(t) < 4:
        raise AnalysisInputError(f"fit_helix needs at least 4 points, got {len(t)}")
    c = _chord_velocities(t, pos)
    mean = c.mean(axis=0)
    cov = np.cov(c.T, bias=True)
    scale = max(np.linalg.norm(mean) ** 2, np.trace(cov), 1e-300)
    span = (t[-1] - t[0], len(t))
    if np.trace(cov) <= STRAIGHT_RTOL * scale:  # a straight segment
        if not np.linalg.norm(mean) > 0:  # at rest (e.g. every cell tumbling with no force): no axis
            return HelixFit(np.full(3, np.nan), 0.0, np.inf, 0.0, 0.0, 0, 0.0, 0.0, 0.0, 0.0, t[0], t[-1], len(t))
        axis = mean / np.linalg.norm(mean)
        z = (pos - pos[0]) @ axis
        v_par = np.polyfit(t, z, 1)[0]
        rms = np.sqrt(np.mean(np.sum((pos - pos[0] - np.outer(z, axis)) ** 2, axis=1)))
        return HelixFit(axis, 0.0, np.inf, 0.0, 0.0, 0, v_par, abs(v_par), 0.0, rms, t[0], t[-1], len(t))
    axis = _oriented_axis(cov, mean)[0]
    omega0 = _algebraic(t, pos, axis)[3]
    dt = np.median(np.diff(t))
    lag = int(np.clip(round(np.pi / 2 / max(abs(omega0) * dt, 1e-12)), 1, (len(t) - 1) // 3))
    if lag > 1:  # quarter-turn chords: the same axial component, less noise
        c = _chord_velocities(t, pos, lag)
        axis = _oriented_axis(np.cov(c.T, bias=True), c.mean(axis=0))[0]
    return _refine(t, pos, axis, span)


def _frame(axis):
    """A unit u normal to the unit axis, and w = axis x u (right-handed u, w, axis): u is the
    axis' least component's unit vector less its projection on the axis, normalised."""
    k = int(np.argmin(np.abs(axis)))
    u = np.eye(3)[k] - axis[k] * axis
    u /= np.linalg.norm(u)
    return u, np.cross(axis, u)


def _algebraic(t, pos, axis):
    """Kasa circle fit in the plane normal to ``axis``, phase and axial slopes."""
    u, w = _frame(axis)
    rel = pos - pos.mean(axis=0)
    p, q, z = rel @ u, rel @ w, rel @ axis
    A = np.column_stack([2 * p, 2 * q, np.ones_like(p)])
    (cp, cq, k), *_ = np.linalg.lstsq(A, p * p + q * q, rcond=None)
    radius = float(np.sqrt(max(k + cp * cp + cq * cq, 0.0)))
    phi = np.unwrap(np.arctan2(q - cq, p - cp))
    (omega, phi0), (v_par, z0) = np.polyfit(t, phi, 1), np.polyfit(t, z, 1)
    centre = pos.mean(axis=0) + cp * u + cq * w + z0 * axis
    return radius, centre, phi0, omega, v_par


def _sphere_min(M, b):
    """argmin over unit vectors a of a^T M a - 2 b.a (global): a = (M - lambda I)^-1 b, lambda
    below M's least eigenvalue m0, |a| = 1; in M's eigenbasis x = m0 - lambda solves
    sum beta_i^2 / (m_i - m0 + x)^2 = 1 on [|beta_0|, |b|] (``scipy.optimize.brentq``); the hard
    case (beta_0 = 0, |a(0)| < 1) adds the least eigenvector."""
    m, V = np.linalg.eigh(M)
    beta = V.T @ b
    d = m - m[0]
    if beta[0] == 0.0:
        if not np.any(beta[1:]):
            return V[:, 0]
        y = np.divide(beta[1:], d[1:], out=np.zeros(2), where=d[1:] > 0)
        if y @ y < 1.0:  # the hard case
            return np.sqrt(1.0 - y @ y) * V[:, 0] + V[:, 1:] @ y
    lo, hi = abs(beta[0]), float(np.linalg.norm(b))

    def phi(x):
        return np.sum((beta / (d + x)) ** 2) - 1.0

    x = lo if phi(lo) <= 0.0 else optimize.brentq(phi, lo, hi, xtol=1e-300, rtol=8.9e-16, maxiter=500)
    a = V @ (beta / (d + x))
    return a / np.linalg.norm(a)


def _profile(tc, X, om, Sxx, mt, Stt):
    """The profile f(omega) = min over unit axes a of the projected cost F(a, omega) (module
    docstring), its derivative f'(omega) = dF/domega at that axis (envelope theorem) and the
    axis. Returns (f, f', a); f = inf where omega ~ 0."""
    n = len(tc)
    C, S = np.cos(om * tc), np.sin(om * tc)
    Ec, Es, Ec1, Es1 = C.sum(), S.sum(), -(tc * S).sum(), (tc * C).sum()
    D = n * n - Ec * Ec - Es * Es
    if not D > 1e-12 * n * n:
        return np.inf, 0.0, np.full(3, np.nan)
    kap, kap1 = n / D, 2.0 * n * (Ec * Ec1 + Es * Es1) / D**2
    Pc, Ps, Pc1, Ps1 = C @ X, S @ X, -(tc * S) @ X, (tc * C) @ X
    M = kap * (np.outer(Pc, Pc) + np.outer(Ps, Ps)) - np.outer(mt, mt) / Stt
    b = kap * np.cross(Pc, Ps)
    a = _sphere_min(M, b)
    gam = Pc @ Pc + Ps @ Ps - (a @ Pc) ** 2 - (a @ Ps) ** 2 + 2.0 * a @ np.cross(Pc, Ps)
    gam1 = 2.0 * (
        Pc @ Pc1 - (a @ Pc) * (a @ Pc1) + Ps @ Ps1 - (a @ Ps) * (a @ Ps1) + a @ (np.cross(Pc1, Ps) + np.cross(Pc, Ps1))
    )
    f = Sxx - (a @ mt) ** 2 / Stt - kap * gam
    return f, -kap1 * gam - kap * gam1, a


def _descend(tc, X, om0, Sxx, mt, Stt, dt):
    """The local minimum of the profile downhill from |omega0| (omega > 0; the profile is even):
    march in steps of MARCH pi / max|t| (a tenth of its side-lobe spacing) until f rises or f'
    changes sign, then the root of f' in that bracket (``scipy.optimize.brentq``). Returns
    (f, omega)."""
    half = max(abs(tc[0]), abs(tc[-1]))
    delta = MARCH * np.pi / half
    om_max = np.pi / dt
    cur = max(abs(om0), delta)
    fcur, dcur, _ = _profile(tc, X, cur, Sxx, mt, Stt)
    step = -delta if dcur > 0 else delta
    lo = hi = cur
    dlo = dhi = 0.0
    for _ in range(VP_MAXEV - 1):
        nxt = cur + step
        if not (0.5 * delta < nxt < om_max):
            break
        fn, dn, _ = _profile(tc, X, nxt, Sxx, mt, Stt)
        if fn >= fcur or dn * step > 0:
            (lo, dlo), (hi, dhi) = sorted([(cur, dcur), (nxt, dn)])
            break
        cur, fcur, dcur = nxt, fn, dn
    if lo < hi and dlo < 0 < dhi:
        cur = optimize.brentq(lambda x: _profile(tc, X, x, Sxx, mt, Stt)[1], lo, hi, xtol=1e-300, rtol=NEWTON_RTOL)
    return _profile(tc, X, cur, Sxx, mt, Stt)[0], cur


def _refine(t, pos, axis, span):
    """Variable projection (module docstring): the profile f(omega) minimised from the
    algebraic start's omega (:func:`_descend`, then hops to a lower side lobe), the axis
    there, the linear parameters (c, v_par, A, B) by ``np.linalg.lstsq``."""
    tc = t - t.mean()
    omega0 = _algebraic(tc, pos, axis)[3]
    X = pos - pos.mean(axis=0)
    Sxx, mt, Stt = float(np.sum(X * X)), tc @ X, float(tc @ tc)
    dt = float(np.median(np.diff(t)))
    f, om = _descend(tc, X, omega0, Sxx, mt, Stt, dt)
    lobe = np.pi / max(abs(tc[0]), abs(tc[-1]))
    for _ in range(MAX_HOPS):
        tries = [
            (fy, y)
            for y in (om + lobe, om - lobe)
            if 0.5 * MARCH * lobe < y < np.pi / dt
            for fy in [_profile(tc, X, y, Sxx, mt, Stt)[0]]
            if fy < f
        ]
        if not tries:
            break
        f, om = _descend(tc, X, min(tries)[1], Sxx, mt, Stt, dt)
    a = _profile(tc, X, om, Sxx, mt, Stt)[2]
    u, w = _frame(a)
    # the linear parameters: the 3N x 6 design of c (3), v_par, A, B (R cos(om t + phi) = A cos - B sin)
    C, S = np.cos(om * tc)[:, None], np.sin(om * tc)[:, None]
    design = np.stack(
        [
            *np.broadcast_to(np.eye(3), (len(tc), 3, 3)).transpose(2, 0, 1),
            tc[:, None] * a,
            C * u + S * w,
            -S * u + C * w,
        ],
        axis=-1,
    ).reshape(-1, 6)
    lin = np.linalg.lstsq(design, pos.ravel(), rcond=None)[0]
    model = (design @ lin).reshape(-1, 3)
    v_par, radius, omega = lin[3], float(np.hypot(lin[4], lin[5])), om
    if v_par < 0:  # travel opposite to the chord-oriented axis: only for near-circles
        a, v_par, omega = -a, -v_par, -omega
    W = abs(omega)
    rms = float(np.sqrt(np.mean(np.sum((model - pos) ** 2, axis=1))))
    is_circle = v_par <= 1e-9 * radius * W
    return HelixFit(
        a,
        radius,
        2 * np.pi * v_par / W if W else np.inf,
        W,
        W / (2 * np.pi),
        0 if is_circle else int(np.sign(omega)),
        v_par,
        float(np.hypot(v_par, radius * W)),
        W * span[0] / (2 * np.pi),
        rms,
        t[0],
        t[-1],
        span[1],
    )


def _window_axes(c, ok, W, L):
    """Least-variance axes of the lag-L chords inside the windows of W frames
    before and after every frame boundary i.

    c : (n, 3) chord velocities, c[j] spanning frames j..j+L; ok : (n,) usable.
    Left window: chords j in [i - W, i - L]; right: j in [i, i + W - L].
    Returns, for the left, right and joint (both) windows: axes (n + L + 1, 3)
    and residual sums of squares (n + L + 1,) = count * least eigenvalue, NaN
    where a window is short.
    """
    c = np.where(ok[:, None], c, 0.0)

    def pad(a):
        return np.concatenate([np.zeros((1, *a.shape[1:])), np.cumsum(a, axis=0)])

    S1, S2 = pad(c), pad(c[:, :, None] * c[:, None, :])
    N = pad(ok.astype(np.float64))
    n = len(c)
    i = np.arange(n + L + 1)
    need = max(3, (W - L + 1) // 2)

    def window(lo, hi):
        lo, hi = np.clip(lo, 0, n), np.clip(hi, 0, n)
        cnt = N[hi] - N[lo]
        good = cnt >= need
        m = (S1[hi] - S1[lo])[good] / cnt[good, None]
        cov = (S2[hi] - S2[lo])[good] / cnt[good, None, None] - m[:, :, None] * m[:, None, :]
        axes, rss = np.full((len(i), 3), np.nan), np.full(len(i), np.nan)
        axes[good], lam = _oriented_axis(cov, m)
        rss[good] = lam * cnt[good]
        return axes, rss

    return window(i - W, i - L + 1), window(i, i + W - L + 1), window(i - W, i + W - L + 1)


def _angle(a, b):
    """Angle between unit vectors, degrees (row-wise)."""
    return np.degrees(np.arccos(np.clip(np.sum(a * b, axis=-1), -1.0, 1.0)))


def helical_segments(t, pos, *, period_s=None, min_angle_deg=20.0, pause_fraction=0.2, trim=1):
    """Split one track into helical segments at abrupt changes of the helix axis.

    Method (this package's). Let P be the helix period (``period_s``, default
    :func:`estimate_period`), L = max(1, round(P / 4 dt)) frames (a quarter
    turn) and W = round(P / dt) + L frames. Chord velocities over L frames
    average out positional noise and still have the exact axial component of
    the helix. Frames whose centred chord is slower than ``pause_fraction``
    times the median chord speed are pauses; chords within L/2 frames of a pause
    are left out. At every frame boundary i the helix axes
    of the windows of W frames before and after i are estimated as in
    :func:`fit_helix` (least-variance direction of the chords); the change score
    is the angle between them (degrees), and the gain is the residual sum of
    squares of one plane fitted to both windows less those of the two planes
    fitted separately (a windowed change-point statistic). Interruptions are
    the peaks of the gain at least W frames apart (``scipy.signal.find_peaks``)
    where the angle is at least ``min_angle_deg``; an interruption spans the
    pause cut out there, if any. Segments
    are the stretches between interruptions, less ``trim`` frames at each end.
    Reorientations closer together than about W, or by less than
    ``min_angle_deg``, are not resolved.

    Parameters
    ----------
    t : (N,) times on a regular grid, s, without gaps.  pos : (N, 3) um.

    Returns
    -------
    segments : list of (start, stop) index pairs into t (stop exclusive).
    events : DataFrame ``t_s`` (interruption start, s), ``t_end_s`` (end, s),
        ``score_deg`` (peak score), one row per interruption.
    """
    t = np.asarray(t, dtype=np.float64)
    pos = np.asarray(pos, dtype=np.float64)
    period = estimate_period(t, pos) if period_s is None else period_s
    segs, rows = _split_piece(t, pos, period, min_angle_deg, pause_fraction, trim)
    events = (
        pd.DataFrame(rows, columns=list(EVENT_FIELDS)) if len(rows) else pd.DataFrame({c: [] for c in EVENT_FIELDS})
    )
    return [tuple(ab) for ab in segs.tolist()], events


def _window_scores(c, W, L):
    """Change score (degrees) and gain at every boundary of the (n, 3) lag-L chord velocities c
    in windows of W frames (see :func:`helical_segments`), the ``"numpy"`` engine's step."""
    (left, _l), (right, rss_r), (_, rss_j) = _window_axes(c, np.ones(len(c), bool), W, L)
    score = np.nan_to_num(_angle(left, right), nan=0.0)
    gain = np.nan_to_num(rss_j - _l - rss_r, nan=0.0)
    return score, gain


def _split_piece(t, pos, period, min_angle_deg, pause_fraction, trim):
    """:func:`helical_segments` of one piece with its period given (s; NaN: none), the
    ``"numpy"`` engine's step: segments (K, 2) int64 (start, stop) and events (E, 3) float64
    rows of :data:`.helix_constants.EVENT_FIELDS`."""
    early, win = piece_windows(t, pos, period, pause_fraction)
    if early is not None:
        return early
    _, L, W, active, ca = win
    score, gain = _window_scores(ca, W, L)
    peaks, _ = signal.find_peaks(gain, distance=W)
    peaks = peaks[(score[peaks] >= min_angle_deg) & (peaks > 0) & (peaks < len(active))]
    return cut_at_peaks(t, active, peaks, score, W, trim)


def _estimate_periods(T, POS, lo, hi):
    """:func:`estimate_period` of the pieces T[lo[j]:hi[j]], POS[lo[j]:hi[j]], one by one (the
    ``"numpy"`` engine's step). Returns (J,) periods, s (NaN where none)."""
    return np.array([estimate_period(T[a:b], POS[a:b]) for a, b in zip(lo, hi)], dtype=np.float64)


def _fit_segments(T, POS, starts, stops):
    """:func:`fit_helix` of the segments T[starts[k]:stops[k]], POS[starts[k]:stops[k]], one by
    one (the ``"numpy"`` engine's step). Returns (K, 15) rows of
    :data:`.helix_constants.FIT_FIELDS`."""
    out = np.empty((len(starts), len(FIT_FIELDS)))
    for k, (a, b) in enumerate(zip(starts, stops)):
        # column-major, as a track's positions from pandas are: NumPy's reductions over the
        # points, and so the fits' last bits, follow the layout
        fit = fit_helix(T[a:b], np.asfortranarray(POS[a:b])).as_dict()
        out[k] = [fit[f] for f in FIT_FIELDS]
    return out


@dataclass(frozen=True)
class HelixEngine:
    """One implementation of the steps of the helix analysis, chosen by name
    (:data:`HELIX_ENGINES`); every engine takes and gives the same arrays:

    estimate_periods(T, POS, lo, hi) -> (J,) helix periods, s (NaN where none), of the pieces
        T[lo[j]:hi[j]], POS[lo[j]:hi[j]] (:func:`estimate_period`);
    window_scores(c, W, L) -> score (degrees), gain, each (n + L + 1,), of the (n, 3) lag-L
        chord velocities c in windows of W frames (:func:`helical_segments`);
    split_piece(t, pos, period, min_angle_deg, pause_fraction, trim) -> segments (K, 2) int64
        (start, stop) and events (E, 3) rows of ``EVENT_FIELDS``: :func:`helical_segments` of
        one piece with its period given (NaN: none);
    fit_segments(T, POS, starts, stops) -> (K, 15) rows of ``FIT_FIELDS``: :func:`fit_helix`
        of the segments T[starts[k]:stops[k]].

    Arrays in: float64 T (N,), POS (N, 3) C-contiguous, int64 row ranges.
    """

    name: str
    description: str
    estimate_periods: Callable
    window_scores: Callable
    split_piece: Callable
    fit_segments: Callable


#: The helix engines by name: ``"numba"``, the compiled twin (:mod:`.helix_fast`; about 100
#: times faster) and ``"numpy"``, the NumPy/SciPy reference (this module). Both give the same
#: segments and events (scores to rounding) and the same fits (~1e-9 relative on well-posed
#: segments; tests/analysis/test_analysis_helix_fast.py).
HELIX_ENGINES = {
    "numba": HelixEngine(
        "numba",
        "compiled twin (microswim.analysis.helix_fast)",
        estimate_periods=helix_fast.estimate_periods,
        window_scores=helix_fast.window_scores,
        split_piece=helix_fast.split_piece,
        fit_segments=helix_fast.fit_segments,
    ),
    "numpy": HelixEngine(
        "numpy",
        "NumPy/SciPy reference (microswim.analysis.helix)",
        estimate_periods=_estimate_periods,
        window_scores=_window_scores,
        split_piece=_split_piece,
        fit_segments=_fit_segments,
    ),
}
#: The engine of the functions of track sets unless ``engine=`` names another.
DEFAULT_HELIX_ENGINE = "numba"


def helix_engine(engine=DEFAULT_HELIX_ENGINE):
    """The :class:`HelixEngine` named ``engine`` (a :class:`HelixEngine` is returned as it is);
    :class:`~microswim.analysis.AnalysisInputError` naming the known engines otherwise."""
    if isinstance(engine, HelixEngine):
        return engine
    try:
        return HELIX_ENGINES[engine]
    except (KeyError, TypeError):
        names = ", ".join(repr(k) for k in HELIX_ENGINES)
        raise AnalysisInputError(f"unknown helix engine {engine!r}: choose one of {names}") from None


def segment_tracks(
    tracks,
    *,
    period_s=None,
    min_angle_deg=20.0,
    min_points=6,
    engine=DEFAULT_HELIX_ENGINE,
    noise_um=None,
    method=None,
    **units,
):
    """Find and fit the helical segments of every track, and the interruptions.

    Each track is cut at gaps into contiguous pieces (on the canonical table's rows), each
    piece is split by :func:`helical_segments`, and every segment of at least ``min_points``
    frames is fitted with :func:`fit_helix` (:func:`segment_pieces`).

    ``engine`` names the :class:`HelixEngine` (:data:`HELIX_ENGINES`) that runs these steps:
    ``"numba"`` (default), the compiled twin (:mod:`microswim.analysis.helix_fast`: the window
    scores, the segmentation of a piece and all the fits of the track set in numba, one fit
    call for all segments; ~100 times faster), or ``"numpy"``, this module's NumPy/SciPy
    reference. Both give the same segments and events (boundaries, times; scores to
    rounding). The fits run the same variable-projection search (march, bracket, side-lobe
    hops) on the same profile of the cost, the reference with ``brentq`` on its derivative,
    the compiled one with bracketed Newton steps: they agree to ~1e-9 (relative) on
    well-posed segments (a turn or more, radius above the rms residual) and, barring
    near-ties in the search's comparisons, on ill-posed ones too
    (tests/analysis/test_analysis_helix_fast.py).

    ``noise_um`` (3,) is the localisation noise's sd per axis (um; x, y lateral, z axial; e.g.
    :attr:`microswim.analysis.noise.Noise.sigma_um`) and ``method`` names the segmentation
    method that uses it (:data:`microswim.analysis.segmentation.SEGMENTATION_METHODS`:
    ``"smoothed_confirmed"``, the default when the noise is given: the RTS-smoothed positions
    split, each event then confirmed by the fits of the whole segments; ``"smoothed"``;
    ``"threshold"``; or ``"window"``, the method above, which ignores it; measured in
    docs/noise-segmentation.md). With ``noise_um`` None or all zeros every method is
    ``"window"``, bit for bit. The fits always take the raw positions.

    Returns
    -------
    segments : DataFrame, one row per fitted segment, columns
        :data:`.helix_constants.SEGMENT_COLUMNS`: ``particle, piece`` (contiguous stretch
        between gaps), ``segment`` (index along the piece, counting unfitted short segments
        too), and the :class:`HelixFit` fields (axis as ``axis_x, axis_y, axis_z``; um, s, Hz,
        rad/s).
    events : DataFrame, one row per interruption, columns
        :data:`.helix_constants.EVENT_COLUMNS`: ``particle, piece, t_s, t_end_s, score_deg``
        (see :func:`helical_segments`), ``before, after`` (the segment indices on either side).
    """
    eng = helix_engine(engine)  # named before the table is read, as it always was
    return segment_canonical(
        as_tracks(tracks, **units),
        period_s=period_s,
        min_angle_deg=min_angle_deg,
        min_points=min_points,
        engine=eng,
        noise_um=noise_um,
        method=method,
    )


def segment_canonical(
    tr,
    *,
    period_s=None,
    min_angle_deg=20.0,
    min_points=6,
    engine=DEFAULT_HELIX_ENGINE,
    noise_um=None,
    method=None,
):
    """:func:`segment_tracks` of a table already in :func:`~microswim.analysis.as_tracks`'
    canonical form (sorted by particle and time, ``attrs["dims"]``), without validating it again
    (as :func:`~microswim.analysis.tracks.iter_canonical`): the same parameters and tables. For
    callers that hold the canonical table (the measures of one ``analyze`` run); any other table
    goes through :func:`segment_tracks`."""
    eng = helix_engine(engine)
    dims = list(tr.attrs["dims"])
    if len(dims) != 3:  # named by its first track
        trk = next(iter_tracks(tr))
        raise AnalysisInputError(f"particle {trk.particle!r}: helix fits need 3D tracks")
    part = tr["particle"].to_numpy()
    T = np.ascontiguousarray(tr["t"].to_numpy(np.float64))
    POS = np.ascontiguousarray(tr[dims].to_numpy(np.float64))
    frame = tr["frame"].to_numpy()
    piece_lo, piece_hi = gap_free_pieces(part, frame)
    track_starts = np.flatnonzero(np.r_[True, part[1:] != part[:-1]])
    # piece index within its track: pieces since the one starting at the track's first row
    own_start = track_starts[np.searchsorted(track_starts, piece_lo, side="right") - 1]
    piece_no = np.arange(len(piece_lo)) - np.searchsorted(piece_lo, own_start)
    res = segment_pieces(
        T,
        POS,
        piece_lo,
        piece_hi,
        period_s=period_s,
        min_angle_deg=min_angle_deg,
        min_points=min_points,
        engine=eng,
        noise_um=noise_um,
        method=method,
    )
    if len(res["fits"]):
        sp = res["seg_piece"]
        cols = dict(zip(FIT_FIELDS, res["fits"].T))
        cols["handedness"] = cols["handedness"].astype(np.int64)
        cols["n_points"] = cols["n_points"].astype(np.int64)
        segments = pd.DataFrame(
            {
                "particle": part[piece_lo[sp]],
                "piece": piece_no[sp],
                "segment": res["seg_index"],
                **{c: cols[c] for c in FIT_COLUMNS},
            }
        )
    else:
        segments = pd.DataFrame(columns=list(SEGMENT_COLUMNS))
    if len(res["events"]):
        ep, ev, k = res["ev_piece"], res["events"], res["ev_before"]
        events = pd.DataFrame(
            {
                "particle": part[piece_lo[ep]],
                "piece": piece_no[ep],
                **dict(zip(EVENT_FIELDS, ev.T)),
                "before": k,
                "after": k + 1,
            }
        )
    else:
        events = pd.DataFrame(columns=list(EVENT_COLUMNS))
    return segments, events


def segment_pieces(
    T,
    POS,
    lo,
    hi,
    *,
    period_s=None,
    min_angle_deg=20.0,
    min_points=6,
    engine=DEFAULT_HELIX_ENGINE,
    noise_um=None,
    method=None,
):
    """:func:`segment_tracks` on arrays: the helical segments of the contiguous pieces
    T[lo[j]:hi[j]], POS[lo[j]:hi[j]] and their fits, by the engine named ``engine``
    (:data:`HELIX_ENGINES`): its ``estimate_periods`` (unless ``period_s`` is given),
    ``split_piece`` of every piece and one ``fit_segments`` call for all segments of at least
    ``min_points`` frames (:func:`_piece_fits`). A method that confirms the events
    (``"smoothed_confirmed"``) compares those fits' axes and refits each merged segment
    (:func:`microswim.analysis.segmentation.confirm_fitted_events`, one ``fit_segments`` call per
    merge, on the same rows of T and POS); the fits it leaves are the segments' fits, not made
    again (the same numbers: every fit is of the same rows by the same call).

    Parameters
    ----------
    T : (N,) times, s, a regular grid within each piece.  POS : (N, 3) um.
    lo, hi : (J,) int row ranges of the pieces (hi exclusive).
    noise_um : (3,) localisation noise sd per axis, um, or None; method : the segmentation
    method by name (:data:`microswim.analysis.segmentation.SEGMENTATION_METHODS`; None: the
    default one when the noise is given). The periods are estimated from, and the pieces split
    on, the positions the method prepares (the smoothed ones for ``"smoothed"``); the fits take POS.

    Returns
    -------
    dict of arrays: ``fits`` (K, 15) rows of :data:`.helix_constants.FIT_FIELDS`;
    ``seg_piece``, ``seg_index`` (K,) the piece and the segment's index along it (short
    unfitted segments counted); ``events`` (E, 3) rows of :data:`.helix_constants.EVENT_FIELDS`;
    ``ev_piece``, ``ev_before`` (E,) the piece and the index of the segment before the event
    (``ev_before + 1`` after).
    """
    eng = helix_engine(engine)
    T = np.ascontiguousarray(T, dtype=np.float64)
    POS = np.ascontiguousarray(POS, dtype=np.float64)
    lo, hi = np.asarray(lo, np.int64), np.asarray(hi, np.int64)
    meth = segmentation_method(method)
    sigma = noise_given(noise_um, POS.shape[1])
    confirm = False
    if sigma is None or meth.name == "window":
        POS_split = POS_period = POS
        split_piece = eng.split_piece
    else:
        POS_split, POS_period = meth.prepare(T, POS, lo, hi, sigma)
        split_piece = meth.split(eng, sigma)
        confirm = meth.confirm
    periods = eng.estimate_periods(T, POS_period, lo, hi) if period_s is None else np.full(len(lo), float(period_s))
    pieces = [
        split_piece(T[a0:b0], POS_split[a0:b0], periods[j], min_angle_deg, 0.2, 1)
        for j, (a0, b0) in enumerate(zip(lo.tolist(), hi.tolist()))
    ]
    fits = _piece_fits(T, POS, lo, pieces, min_points, eng.fit_segments)
    fits_k, seg_piece, seg_k = [], [], []
    ev_piece, ev_data = [], []
    for j, a0 in enumerate(lo.tolist()):
        segs, rows = pieces[j]
        if confirm and len(rows):  # on the track set's rows, as the fits of _piece_fits
            segs, rows, fits[j] = confirm_fitted_events(
                T, POS, segs + a0, rows, fits[j], min_angle_deg, min_points, eng.fit_segments
            )
            segs = segs - a0
        k = np.flatnonzero(segs[:, 1] - segs[:, 0] >= min_points)
        fits_k.append(fits[j][k])
        seg_piece.append(np.full(len(k), j))
        seg_k.append(k)
        ev_piece.append(np.full(len(rows), j))
        ev_data.append(np.column_stack([rows, np.arange(len(rows))]))
    ev = np.concatenate(ev_data) if ev_data else np.empty((0, 4))
    return {
        "fits": np.concatenate(fits_k) if fits_k else np.empty((0, len(FIT_FIELDS))),
        "seg_piece": np.array(np.concatenate(seg_piece) if seg_piece else [], np.int64),
        "seg_index": np.array(np.concatenate(seg_k) if seg_k else [], np.int64),
        "events": ev[:, :3],
        "ev_piece": np.array(np.concatenate(ev_piece) if ev_piece else [], np.int64),
        "ev_before": ev[:, 3].astype(np.int64),
    }


def _piece_fits(T, POS, lo, pieces, min_points, fit_segments):
    """The fits of every segment of at least ``min_points`` frames of every piece, in one
    ``fit_segments`` call on the track set's rows (piece j's segments (K_j, 2) from lo[j]).
    Returns one (K_j, 15) array of :data:`.helix_constants.FIT_FIELDS` rows per piece, NaN rows
    for the shorter segments (:func:`microswim.analysis.segmentation.segment_fits`)."""
    if not pieces:
        return []
    segs = np.concatenate([sg + a0 for (sg, _), a0 in zip(pieces, lo.tolist())])
    fits = segment_fits(T, POS, segs, min_points, fit_segments)
    return np.split(fits, np.cumsum([len(sg) for sg, _ in pieces])[:-1])


def helices(tracks, *, noise_um=None, method=None, **kwargs):
    """Fitted helical segments of every track: the ``segments`` table of
    :func:`segment_tracks` (same parameters, ``engine``, ``noise_um`` and ``method`` included)."""
    return segment_tracks(tracks, noise_um=noise_um, method=method, **kwargs)[0]
