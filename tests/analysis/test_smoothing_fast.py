"""The compiled twins of the RTS smoothing (microswim.analysis.smoothing) against its NumPy/SciPy
reference, and the confirmation of events with the segments' fits kept (segmentation).

Tolerances: none. The twins run the reference's operations in the reference's order (no
``fastmath``), so every comparison is bit for bit: the innovations are ``scipy.signal.lfilter``'s,
the steady-state gains, log-likelihoods, fitted process noise and smoothed positions the
reference's; the confirmation with incremental angles and kept fits gives the segments, events and
fits of refitting and recomputing every angle at each merge, and the fits of one ``fit_segments``
call on the segments it leaves. (The reference itself is held against pykalman in
test_segmentation_noise.py.)
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import signal

from microswim.analysis import helix_fast, smoothing
from microswim.analysis.helix import HELIX_ENGINES, segment_pieces
from microswim.analysis.helix_chords import _as_pieces
from microswim.analysis.segmentation import (
    CONFIRM_FRACTION,
    confirm_events,
    confirm_fitted_events,
    segment_fits,
)
from microswim.analysis.smoothing import (
    Q_GRID,
    SMOOTHING_ENGINES,
    fit_process_noise,
    fit_process_noise_fast,
    innovations,
    process_noise_log_likelihood,
    process_noise_log_likelihood_fast,
    rts_smooth,
    rts_smooth_fast,
    smooth_pieces,
    steady_state_gain,
    steady_state_gain_fast,
)
from microswim.analysis.synthetic import reorienting_helical_tracks


def _series(rng, n, dt, sigma):
    """A constant-velocity-like track coordinate with white noise of sd sigma, um."""
    return np.cumsum(np.cumsum(rng.normal(size=n))) * dt * 3.0 + rng.normal(size=n) * sigma


def test_innovations_are_lfilters():
    rng = np.random.default_rng(21)
    for trial in range(40):
        n = int(rng.choice([3, 4, 9, 50, 1001, 4000]))
        dt = float(rng.choice([0.01, 0.02, 1 / 30]))
        sigma = float(rng.uniform(0.01, 0.5))
        z = _series(rng, n, dt, sigma)
        k0, k1, _ = steady_state_gain(dt, Q_GRID, sigma**2)
        nu = innovations(z, k0 + dt * k1 - 2.0, 1.0 - k0)
        d2 = z[2:] - 2.0 * z[1:-1] + z[:-2]
        assert nu.shape == (len(Q_GRID), n - 2)
        for i in range(len(Q_GRID)):
            ref = signal.lfilter([1.0], [1.0, k0[i] + dt * k1[i] - 2.0, 1.0 - k0[i]], d2)
            np.testing.assert_array_equal(nu[i], ref)


def test_steady_state_gain_fast_is_the_reference():
    for dt in (0.01, 0.02, 1 / 30, 0.1):
        for r in (0.05**2, 0.2**2, np.linspace(0.01, 0.1, len(Q_GRID)) ** 2):
            for iters in (1, 7, 500):
                got = steady_state_gain_fast(dt, Q_GRID, r, iters)
                ref = steady_state_gain(dt, Q_GRID, r, iters)
                for g, e in zip(got, ref):
                    np.testing.assert_array_equal(g, e)
    q = np.logspace(0, 6, 12).reshape(3, 4)  # any shape, as the reference broadcasts
    for g, e in zip(steady_state_gain_fast(0.01, q, 0.01), steady_state_gain(0.01, q, 0.01)):
        assert g.shape == (3, 4)
        np.testing.assert_array_equal(g, e)


def test_log_likelihood_and_process_noise_are_the_reference():
    rng = np.random.default_rng(22)
    n_q = set()
    for trial in range(60):
        n = int(rng.integers(3, 3000))
        dt = float(rng.choice([0.01, 0.02, 1 / 30]))
        sigma = float(rng.uniform(0.01, 0.5))
        z = _series(rng, n, dt, sigma)
        gains = steady_state_gain(dt, Q_GRID, sigma**2)
        ref = process_noise_log_likelihood(z, dt, sigma, Q_GRID, gains)
        np.testing.assert_array_equal(process_noise_log_likelihood_fast(z, dt, sigma, Q_GRID, gains), ref)
        np.testing.assert_array_equal(process_noise_log_likelihood_fast(z, dt, sigma), ref)
        log_s = np.array([np.log(s) for s in gains[2]])
        np.testing.assert_array_equal(process_noise_log_likelihood_fast(z, dt, sigma, Q_GRID, gains, log_s), ref)
        q = fit_process_noise(z, dt, sigma)
        assert fit_process_noise_fast(z, dt, sigma) == q == fit_process_noise_fast(z, dt, sigma, Q_GRID, gains, log_s)
        n_q.add(q)
    assert len(n_q) >= 3  # the fits land on several grid points
    z = _series(rng, 7, 0.01, 0.1)  # short, or no noise: the grid's last point
    assert fit_process_noise_fast(z, 0.01, 0.1) == fit_process_noise(z, 0.01, 0.1) == Q_GRID[-1]
    z = _series(rng, 100, 0.01, 0.1)
    assert fit_process_noise_fast(z, 0.01, 0.0) == fit_process_noise(z, 0.01, 0.0) == Q_GRID[-1]


@pytest.mark.parametrize("n, S", [(1, 1), (2, 3), (150, 2), (600, 37), (1000, 16)])
def test_rts_smooth_fast_is_the_reference(n, S):
    """Series of several lengths padded with NaN at the end (shorter than n), more and fewer
    series than one block of the kernel, one or two points."""
    rng = np.random.default_rng(n + S)
    dt = 0.02
    Z = np.column_stack([_series(rng, n, dt, 0.1) for _ in range(S)])
    for j in range(1, S, 2):
        Z[int(rng.integers(1, n + 1)) :, j] = np.nan
    q = 10 ** rng.uniform(0, 6, S)
    r = rng.uniform(0.02, 0.3, S) ** 2
    got = rts_smooth_fast(Z, dt, q, r)
    np.testing.assert_array_equal(got, rts_smooth(Z, dt, q, r))
    assert np.array_equal(np.isnan(got), np.isnan(Z))
    assert rts_smooth_fast(np.empty((0, 3)), dt, q[:3], r[:3]).shape == (0, 3)


def test_smooth_pieces_engines_agree_bit_for_bit():
    """Pieces of several lengths and two frame intervals (one batch each), an axis without
    noise, a piece too short to smooth: the same positions and q from either engine."""
    rng = np.random.default_rng(23)
    lens, dts = [400, 8, 7, 1200, 399, 50], [0.01, 0.01, 0.01, 0.02, 0.02, 0.01]
    T = np.concatenate([np.arange(m) * dt for m, dt in zip(lens, dts)])
    POS = np.column_stack([np.concatenate([_series(rng, m, dt, 0.1) for m, dt in zip(lens, dts)]) for _ in range(3)])
    hi = np.cumsum(lens)
    lo = hi - np.array(lens)
    assert set(SMOOTHING_ENGINES) == {"numba", "numpy"}
    for noise in ([0.05, 0.05, 0.2], [0.1, 0.0, 0.3], [0.0, 0.0, 0.0]):
        a, qa = smooth_pieces(T, POS, lo, hi, noise)
        b, qb = smooth_pieces(T, POS, lo, hi, noise, engine="numpy")
        np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(qa, qb)
        assert np.all(np.isnan(qa[2]))  # 7 frames: not smoothed
        assert np.array_equal(a, POS) == (not any(noise))


def test_smoothing_kernels_are_cached():
    for f in (smoothing.innovations, smoothing._rts_kernel, smoothing._riccati):
        assert type(f._cache).__name__ != "NullCache"


def _confirm_by_refitting_everything(t, pos, segments, events, min_angle_deg, min_points, fit_segments):
    """The confirmation as first written: every angle recomputed, one fit per segment, each merge."""
    segs = [tuple(s) for s in np.asarray(segments).tolist()]
    rows = [tuple(r) for r in np.asarray(events).tolist()]
    if not rows:
        return segments, events
    T, POS = np.ascontiguousarray(t), np.ascontiguousarray(pos)

    def axis(seg):
        a, b = seg
        if b - a < min_points:
            return np.full(3, np.nan)
        return fit_segments(T, POS, np.array([a], np.int64), np.array([b], np.int64))[0, :3]

    axes = [axis(sg) for sg in segs]
    while rows:
        cos = np.array([axes[k] @ axes[k + 1] for k in range(len(rows))])
        with np.errstate(invalid="ignore"):
            ang = np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))
        k = int(np.argmin(np.where(np.isfinite(ang), ang, np.inf)))
        if not (np.isfinite(ang[k]) and ang[k] < CONFIRM_FRACTION * min_angle_deg):
            break
        merged = (segs[k][0], segs[k + 1][1])
        segs[k : k + 2] = [merged]
        axes[k : k + 2] = [axis(merged)]
        del rows[k]
    return _as_pieces(segs, rows)


@pytest.fixture(scope="module")
def noisy_pieces():
    rng = np.random.default_rng(24)
    tr, _ = reorienting_helical_tracks(6, 20.0, 0.02, rng, radius_um=0.3, pitch_um=4.0, frequency_hz=2.0)
    tr[["x", "y", "z"]] += rng.normal(size=(len(tr), 3)) * np.array([0.05, 0.05, 0.2])
    T = np.ascontiguousarray(tr["t"].to_numpy(np.float64))
    POS = np.ascontiguousarray(tr[["x", "y", "z"]].to_numpy(np.float64))
    part = tr["particle"].to_numpy()
    b = np.flatnonzero(part[1:] != part[:-1]) + 1
    lo, hi = np.concatenate([[0], b]), np.concatenate([b, [len(T)]])
    SM = smooth_pieces(T, POS, lo, hi, [0.05, 0.05, 0.2])[0]
    return T, POS, SM, lo, hi


@pytest.mark.parametrize("engine", ["numba", "numpy"])
def test_confirmation_with_kept_fits_is_the_refitting_one(noisy_pieces, engine):
    """On the window segments of smoothed noisy tracks (several spurious events per piece, most
    dropped): the same segments and events as refitting every segment and recomputing every angle
    at each merge, and fits that are those of one fit_segments call on the segments left."""
    T, POS, SM, lo, hi = noisy_pieces
    eng = HELIX_ENGINES[engine]
    periods = eng.estimate_periods(T, SM, lo, hi)
    dropped = 0
    for j, (a, b) in enumerate(zip(lo.tolist(), hi.tolist())):
        segs, rows = eng.split_piece(T[a:b], SM[a:b], periods[j], 20.0, 0.2, 1)
        for min_points in (6, 60):
            ref = _confirm_by_refitting_everything(T[a:b], POS[a:b], segs, rows, 20.0, min_points, eng.fit_segments)
            got = confirm_events(T[a:b], POS[a:b], segs, rows, 20.0, min_points, eng.fit_segments)
            np.testing.assert_array_equal(got[0], ref[0])
            np.testing.assert_array_equal(got[1], ref[1])
            fits = segment_fits(T, POS, segs + a, min_points, eng.fit_segments)
            s2, r2, f2 = confirm_fitted_events(T, POS, segs + a, rows, fits, 20.0, min_points, eng.fit_segments)
            np.testing.assert_array_equal(s2 - a, ref[0])
            np.testing.assert_array_equal(r2, ref[1])
            np.testing.assert_array_equal(f2, segment_fits(T, POS, s2, min_points, eng.fit_segments))
            dropped += len(rows) - len(r2)
    assert dropped >= 10


def test_segment_pieces_fits_are_one_call_on_the_segments_left(noisy_pieces):
    """segment_pieces with the confirmation keeps the fits it made: they are those of one
    fit_segments call on the final segments, as before the fits were kept."""
    T, POS, _, lo, hi = noisy_pieces
    res = segment_pieces(T, POS, lo, hi, noise_um=[0.05, 0.05, 0.2], method="smoothed_confirmed")
    starts = lo[res["seg_piece"]]
    # the segments' starts and stops from the fitted times (regular grid)
    dt = T[1] - T[0]
    a = starts + np.rint((res["fits"][:, 12] - T[starts]) / dt).astype(np.int64)
    b = a + res["fits"][:, 14].astype(np.int64)
    np.testing.assert_array_equal(res["fits"], helix_fast.fit_segments(T, POS, a, b))
    assert len(res["events"]) and len(res["fits"]) > len(lo)


def test_segment_canonical_is_segment_tracks_without_the_validation():
    """The canonical table (as_tracks' output) segmented without validating it again gives
    segment_tracks' tables, bit for bit, for the raw table and for the canonical one."""
    from microswim.analysis import as_tracks
    from microswim.analysis.helix import segment_canonical, segment_tracks

    rng = np.random.default_rng(25)
    tr, _ = reorienting_helical_tracks(4, 10.0, 0.02, rng, radius_um=0.3, pitch_um=4.0, frequency_hz=2.0)
    tr[["x", "y", "z"]] += rng.normal(size=(len(tr), 3)) * 0.05
    tr = tr.sample(frac=1.0, random_state=3)  # unsorted: as_tracks sorts it
    canon = as_tracks(tr)
    for kw in ({}, {"noise_um": [0.05, 0.05, 0.2]}, {"noise_um": [0.05, 0.05, 0.2], "method": "threshold"}):
        ref = segment_tracks(tr, **kw)
        for got in (segment_canonical(canon, **kw), segment_tracks(canon, **kw)):
            for g, r in zip(got, ref):
                assert g.equals(r) and list(g.columns) == list(r.columns)
