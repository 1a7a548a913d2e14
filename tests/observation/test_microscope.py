"""The observation model against closed forms (microswim.observation.microscope's docstring).

Each statistical check's tolerance comes from its sample: k standard errors measured on the sample
itself (k = 4 unless said), plus the bias the set-up is known to have where it has one."""

from __future__ import annotations

import numpy as np
import pytest

from microswim.analysis import ensemble_msd, msd
from microswim.calibration.statistics import SummaryPlan, msd_sums_ragged
from microswim.observation import ObservationError, observation_from_dict, observe
from microswim.observation.microscope import track_bounds

UNIT_CUBE = {"kind": "box", "low": [0.0, 0.0, 0.0], "high": [1.0, 1.0, 1.0]}
EVERYWHERE = {"kind": "box", "low": [-1e9] * 3, "high": [1e9] * 3}


def _obs(**kw):
    return observation_from_dict({"view": UNIT_CUBE, **kw})


def _rays_through_cube(rng, n, start_back=3.0):
    """Isotropic uniform random lines hitting the unit cube, exactly: an isotropic direction d and an
    offset uniform in a disc of radius 0.9 (> the cube's circumradius sqrt(3)/2) about the centre, in
    the plane normal to d; the swimmer starts start_back behind that plane. Returns (p0, d)."""
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    a = np.cross(d, [0.0, 0.0, 1.0])
    a /= np.linalg.norm(a, axis=1, keepdims=True)
    b = np.cross(d, a)
    rho, phi = 0.9 * np.sqrt(rng.random(n)), 2 * np.pi * rng.random(n)
    p0 = 0.5 + (rho * np.cos(phi))[:, None] * a + (rho * np.sin(phi))[:, None] * b - start_back * d
    return p0, d


def _ball_rays(rng, n, radius):
    """Swimmers started uniformly in a ball of ``radius`` about the unit cube's centre, with isotropic
    directions: (p0, d)."""
    u = rng.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    p0 = 0.5 + (radius * rng.random(n) ** (1 / 3))[:, None] * u
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    return p0, d


def _slab_chords(p0, d):
    """Entry and exit parameters s of the rays p0 + s d through the unit cube (slab method), and the mask
    of rays that meet it ahead of their start."""
    with np.errstate(divide="ignore", invalid="ignore"):
        a, b = (0.0 - p0) / d, (1.0 - p0) / d
    s_in, s_out = np.minimum(a, b).max(axis=1), np.maximum(a, b).min(axis=1)
    return s_in, s_out, (s_out > s_in) & (s_in > 0)


def _straight(p0, d, v, t):
    return p0[None] + (v * t)[:, None, None] * d[None]


def _ensemble_msd(tracks, max_lag):
    """(MSD (K + 1,), its standard error over tracks) of a tracks table of gap-free tracks sorted by particle
    and frame, by lag in frames: sum S / sum N, and the sd of the per-track MSDs / sqrt(tracks), as
    analysis.ensemble_msd (held equal to it in test_same_seed_same_tracks_and_ragged_pieces_equal_table_pieces)."""
    dims = [c for c in ("x", "y", "z") if c in tracks.columns]
    lo, hi = track_bounds(tracks)
    S, N = msd_sums_ragged(tracks[dims].to_numpy(), lo, hi, max_lag)
    with np.errstate(invalid="ignore", divide="ignore"):
        per = np.where(N > 0, S / N, np.nan)
        count = np.sum(N > 0, axis=0)
        return S.sum(axis=0) / N.sum(axis=0), np.nanstd(per, axis=0, ddof=1) / np.sqrt(count)


def _complete_durations(tracks, n_frames):
    g = tracks.groupby("particle")["frame"]
    first, last = g.min(), g.max()
    whole = (first > 0) & (last < n_frames - 1)  # neither cut by the recording's start nor its end
    return (last - first)[whole].to_numpy(), g.size()


def test_cauchy_mean_chord_of_a_cube():
    """Straight swimmers on isotropic uniform random lines give complete tracks of mean length 4V/S = 2L/3.
    A track's duration (frames - 1) h underestimates the chord's c / v by h on average (uniform phase),
    so the chord is v (duration + h)."""
    rng = np.random.default_rng(7)
    p0, d = _rays_through_cube(rng, 3000)
    h, v = 0.01, 1.0
    t = np.arange(int(5.0 / h) + 1) * h
    seen = observe(t, _straight(p0, d, v, t), _obs())
    dur, _ = _complete_durations(seen.tracks, len(t))
    chord = v * (dur * h + h)
    se = chord.std(ddof=1) / np.sqrt(len(chord))
    s_in, s_out, hit = _slab_chords(p0, d)
    assert abs(len(chord) - hit.sum()) <= np.sum(hit & (s_out - s_in < 2 * h))  # every line that meets it
    assert abs(chord.mean() - 2 / 3) < 4 * se, (chord.mean(), se)


def test_tracks_from_a_ball_start_are_the_analytic_chords():
    """Swimmers started uniformly in a ball of radius R = 5L with isotropic directions: each complete track
    is its ray's chord through the cube (slab method) to one frame, and their mean is Cauchy's 2L/3 less
    the finite-start bias. The bias, computed on 4e5 analytic rays of the same process, is -2.2 +- 0.3 %
    at R = 5L (it falls like L/R: longer chords start nearer the ball's edge and are cut more often);
    the test holds the mean within 4 standard errors of the analytic rays' mean."""
    rng = np.random.default_rng(11)
    p0, d = _ball_rays(rng, 60000, 5.0)
    s_in, s_out, hit = _slab_chords(p0, d)
    h, v = 0.01, 1.0
    t = np.arange(int(11.0 / h) + 1) * h
    keep = hit | (np.linalg.norm(p0 - 0.5, axis=1) < 1.0)  # the rest never come near the cube
    seen = observe(t, _straight(p0[keep], d[keep], v, t), _obs())
    tr = seen.tracks
    g = tr.groupby("particle")
    first, last, body = g["frame"].min(), g["frame"].max(), g["body"].first()
    whole = (first > 0) & (last < len(t) - 1)
    idx = np.flatnonzero(keep)[body[whole].to_numpy()]
    got = (last - first)[whole].to_numpy() * h * v
    want = (s_out - s_in)[idx]
    assert np.all(np.abs(got - want) <= 2 * h * v + 1e-9)  # each track is its chord, to a frame at each end
    assert set(np.flatnonzero(hit & (s_out - s_in > 2 * h))) <= set(idx) <= set(np.flatnonzero(hit))  # every chord
    # the analytic process's mean complete chord (the finite-ball bias included) and Cauchy's
    q0, e = _ball_rays(rng, 400000, 5.0)
    a_in, a_out, a_hit = _slab_chords(q0, e)
    ref = (a_out - a_in)[a_hit]
    ref_se = ref.std(ddof=1) / np.sqrt(len(ref))
    assert -0.035 < ref.mean() / (2 / 3) - 1 < -0.01  # the finite-start bias: below Cauchy's, ~L/(2R)
    chord = got + h * v
    se = np.hypot(chord.std(ddof=1) / np.sqrt(len(chord)), ref_se)
    assert abs(chord.mean() - ref.mean()) < 4 * se


def test_re_entry_is_a_new_track():
    """A body that leaves the view and comes back gives two tracks (two particle ids), as a tracker does."""
    t = np.arange(0, 3.0001, 0.01)
    x = np.where(t < 1.5, 0.2 + t, 0.2 + 3.0 - t)  # out through x = 1 at t = 0.8, back at t = 2.2
    pos = np.stack([x, np.full_like(t, 0.5), np.full_like(t, 0.5)], axis=1)[:, None, :]
    seen = observe(t, pos, _obs())
    tr = seen.tracks
    assert seen.counts["seen"] == 2 and tr["particle"].nunique() == 2
    assert (tr["body"] == 0).all()
    spans = tr.groupby("particle")["t"].agg(["min", "max"]).to_numpy()
    np.testing.assert_allclose(spans, [[0.0, 0.8], [2.2, 3.0]], atol=0.011)


def test_periodic_views_see_a_body_in_each_copy_it_crosses():
    """With views repeated every P, a straight swimmer crossing k copies gives k tracks, each in the view's
    own coordinates (inside the view)."""
    t = np.arange(0, 10.0001, 0.01)
    pos = np.stack([0.5 + t, np.full_like(t, 0.5), np.full_like(t, 0.5)], axis=1)[:, None, :]
    seen = observe(t, pos, _obs(periodic=2.0))  # copies at x in [2k, 2k + 1]: entered at x = 2, 4, ..., 10
    tr = seen.tracks
    assert seen.counts["seen"] == 6  # [0.5, 1], [2, 3], [4, 5], [6, 7], [8, 9], [10, 10.5]
    assert tr[["x", "y", "z"]].to_numpy().min() >= 0 and tr[["x", "y", "z"]].to_numpy().max() <= 1
    touching = observe(t, pos, _obs(periodic=1.0))  # copies side by side: each face crossed is a new track
    assert touching.counts["seen"] == 11  # x from 0.5 to 10.5 crosses the faces x = 1, ..., 10


def test_localisation_noise_adds_its_variance_at_every_lag():
    """Still bodies with noise (sx, sy, sz): MSD(lag) = 2 (sx^2 + sy^2 + sz^2) at every lag > 0."""
    rng = np.random.default_rng(3)
    B, T = 400, 60
    t = np.arange(T) * 0.1
    pos = np.broadcast_to(rng.uniform(0.2, 0.8, size=(1, B, 3)), (T, B, 3))
    sx, sz = 0.03, 0.08
    seen = observe(t, pos, _obs(noise_lateral=sx, noise_axial=sz, seed=5))
    m, se = _ensemble_msd(seen.tracks, 30)
    want = 2 * (2 * sx**2 + sz**2)
    for lag in (1, 5, 30):
        assert abs(m[lag] - want) < 4 * se[lag], (lag, m[lag], want)


@pytest.mark.parametrize("exposure_records", [0, 2, 4])
def test_motion_blur_and_noise_of_brownian_motion(exposure_records):
    """Brownian motion (D) blurred over t_e = e h and noisy: MSD(tau) = 2 d D (tau - t_e / 3 - h^2 / (6 t_e))
    + 2 (sx^2 + sy^2 + sz^2) for tau >= t_e (Savin and Doyle 2005, less the linear interpolation's
    Brownian bridges; the module docstring)."""
    rng = np.random.default_rng(17 + exposure_records)
    B, T, h, D = 2000, 121, 0.05, 1.0
    steps = rng.normal(scale=np.sqrt(2 * D * h), size=(T, B, 3))
    steps[0] = 0
    pos = np.cumsum(steps, axis=0)
    t = np.arange(T) * h
    te = exposure_records * h
    obs = observation_from_dict(
        {"view": EVERYWHERE, "frame_interval": 0.2, "exposure": te, "noise_lateral": 0.1, "noise_axial": 0.3}
    )
    m, se = _ensemble_msd(observe(t, pos, obs).tracks, 10)
    blur = te / 3 + h**2 / (6 * te) if te else 0.0
    for k in (1, 3, 10):  # frames of 0.2 s
        want = 6 * D * (0.2 * k - blur) + 2 * (0.1**2 * 2 + 0.3**2)
        assert abs(m[k] - want) < 4 * se[k], (k, m[k], want)


def test_pure_diffusion_through_a_view_gives_its_diffusion_coefficient():
    """Brownian bodies seen through a periodic view, their tracks cut at its faces: the ensemble MSD at lags
    well below the time to cross the view (L^2 / D = 2500 s here) gives D without bias."""
    rng = np.random.default_rng(23)
    B, T, h, D, L = 600, 401, 0.1, 1.0, 50.0
    steps = rng.normal(scale=np.sqrt(2 * D * h), size=(T, B, 3))
    steps[0] = rng.uniform(0, 75.0, size=(B, 3))
    pos = np.cumsum(steps, axis=0)
    t = np.arange(T) * h
    obs = observation_from_dict({"view": {"kind": "box", "low": [0] * 3, "high": [L] * 3}, "periodic": 75.0})
    seen = observe(t, pos, obs)
    assert seen.counts["seen"] > B * (L / 75) ** 3  # some bodies enter and leave
    m, se = _ensemble_msd(seen.tracks, 20)
    for k in (5, 20):  # 0.5 and 2 s
        assert abs(m[k] / (6 * k * h) - D) < 4 * se[k] / (6 * k * h), (k, m[k] / (6 * k * h))


def test_widefield_view_gives_2d_tracks_of_the_slice():
    """A widefield view sees only bodies within depth / 2 of the focal plane and gives (x, y) tracks."""
    t = np.arange(0, 1.0001, 0.1)
    z = np.array([0.0, 1.4, 1.6, -3.0])
    pos = np.broadcast_to(np.stack([np.full(4, 5.0), np.full(4, 5.0), z], axis=1), (len(t), 4, 3))
    obs = observation_from_dict({"view": {"low": [0, 0], "high": [10, 10], "focal_z": 0.0, "depth_of_field": 3.0}})
    tr = observe(t, pos, obs).tracks
    assert obs.view.kind == "widefield" and "z" not in tr.columns
    assert sorted(tr["body"].unique()) == [0, 1]


def _two_speed_population(rng, n_each, v_slow, v_fast):
    p0, d = _rays_through_cube(rng, 2 * n_each, start_back=0.0)  # start on the plane through the centre
    back = np.r_[np.full(n_each, 3.0 * v_slow), np.full(n_each, 3.0 * v_fast)]
    return p0 - back[:, None] * d, d, np.r_[np.full(n_each, v_slow), np.full(n_each, v_fast)]


def test_mixture_long_lags_weighted_towards_slow_swimmers():
    """Slow and fast straight swimmers on isotropic random lines, as many of each: the pooled MSD at lag tau
    is tau^2 sum_s v_s^2 P_s(tau) / sum_s P_s(tau), P_s(tau) = E[(c / v_s - tau)^+] the expected number of
    frame pairs per track (times 1 / h), the chord c drawn from an independent sample of analytic chords
    (slab method); the complete tracks' mean v^2 tau^2 would be (v_slow^2 + v_fast^2) / 2 tau^2."""
    rng = np.random.default_rng(31)
    v_slow, v_fast, h = 0.1, 0.4, 0.05
    p0, d, v = _two_speed_population(rng, 1500, v_slow, v_fast)
    T = int(round(7.0 / v_slow / h)) + 1
    t = np.arange(T) * h
    pos = p0[None] + t[:, None, None] * (v[:, None] * d)[None]
    seen = observe(t, pos, _obs())
    tr = seen.tracks
    lo, hi = track_bounds(tr)
    K = 120
    S, N = msd_sums_ragged(tr[["x", "y", "z"]].to_numpy(), lo, hi, K)
    q0, e = _rays_through_cube(rng, 400000)
    s_in, s_out, hit = _slab_chords(q0, e)
    c = (s_out - s_in)[hit]
    speed = v[tr.groupby("particle")["body"].first().to_numpy()]
    for k in (20, 60, 120):
        tau = k * h
        got = S[:, k].sum() / N[:, k].sum()
        P = np.array([np.mean(np.maximum(c / vs - tau, 0.0)) for vs in (v_slow, v_fast)])
        want = tau**2 * (P @ np.array([v_slow, v_fast]) ** 2) / P.sum()
        # bootstrap over tracks for the standard error of the ratio estimator
        boot = []
        for _ in range(200):
            i = rng.integers(0, len(lo), len(lo))
            boot.append(S[i, k].sum() / max(N[i, k].sum(), 1))
        se = np.std(boot, ddof=1)
        assert abs(got - want) < 4 * se + 0.01 * want, (k, got, want, se)  # 1%: frame discretisation of c
        assert got < 0.9 * tau**2 * (v_slow**2 + v_fast**2) / 2  # weighted towards the slow
        assert np.isfinite(speed).all()


def test_selection_and_its_named_errors():
    rng = np.random.default_rng(5)
    p0, d = _rays_through_cube(rng, 200)
    t = np.arange(int(5.0 / 0.01) + 1) * 0.01
    pos = _straight(p0, d, 1.0, t)
    all_ = observe(t, pos, _obs())
    durs = all_.tracks.groupby("particle")["t"].agg(np.ptp).to_numpy()
    sel = observe(t, pos, _obs(min_duration=0.5, max_duration=1.0))
    kept = sel.tracks.groupby("particle")["t"].agg(np.ptp).to_numpy()
    assert len(kept) == np.sum((durs >= 0.5 - 1e-9) & (durs <= 1.0 + 1e-9)) and kept.min() >= 0.5 - 1e-9
    assert sel.counts["too_short"] == np.sum(durs < 0.5 - 1e-9) and sel.counts["too_long"] == np.sum(durs > 1 + 1e-9)
    cap = observe(t, pos, _obs(max_tracks=10, choose="longest"))
    np.testing.assert_allclose(
        np.sort(cap.tracks.groupby("particle")["t"].agg(np.ptp).to_numpy()), np.sort(durs)[-10:], atol=1e-12
    )
    rand = observe(t, pos, _obs(max_tracks=10, seed=3))
    assert rand.counts["kept"] == 10 and rand.counts["not_chosen"] == len(durs) - 10
    with pytest.raises(ObservationError, match="leaves no track: 0 track.*shorter than min_duration"):
        observe(t, pos, _obs(min_duration=4.0))
    with pytest.raises(ObservationError, match="no body was seen"):
        observe(t, pos + 100.0, _obs())
    with pytest.raises(ObservationError, match="frame_interval = 0.015 s is not a whole multiple"):
        observe(t, pos, _obs(frame_interval=0.015))
    with pytest.raises(ObservationError, match="exposure .* longer than the frame interval"):
        _obs(frame_interval=0.02, exposure=0.03)
    with pytest.raises(ObservationError, match="noise_lateral"):
        _obs(noise_lateral=-0.1)
    with pytest.raises(ObservationError, match="ends after the run"):
        observe(t, pos, _obs(start=1.0, duration=10.0))
    with pytest.raises(ObservationError, match="periodic spacing must be at least"):
        _obs(periodic=0.5)


def test_same_seed_same_tracks_and_ragged_pieces_equal_table_pieces():
    rng = np.random.default_rng(2)
    steps = rng.normal(scale=0.05, size=(301, 50, 3))
    pos = 0.5 + np.cumsum(steps, axis=0) * 0.3
    t = np.arange(301) * 0.01
    obs = _obs(noise_lateral=0.01, noise_axial=0.02, seed=4, max_tracks=30)
    a, b = observe(t, pos, obs), observe(t, pos, obs)
    assert a.tracks.equals(b.tracks)
    tr = a.tracks
    stats = ("speed_ballistic_um_s", "diffusion_um2_s", "speed_mean_um_s", "turn_angle_mean_deg")
    plan = SummaryPlan(stats, 100, dt=0.01)
    lo, hi = track_bounds(tr)
    ragged = plan.pieces_from_ragged(tr["t"].to_numpy(), tr[["x", "y", "z"]].to_numpy(), lo, hi)
    table = plan.pieces(tr[["particle", "t", "x", "y", "z"]])
    np.testing.assert_allclose(ragged.S, table.S, rtol=1e-9, atol=1e-12)
    np.testing.assert_array_equal(ragged.N, table.N)
    np.testing.assert_allclose(np.concatenate(ragged.speeds), np.concatenate(table.speeds), rtol=1e-12)
    assert sum(map(len, table.turns)) > 0
    for x, y in zip(ragged.turns, table.turns):  # the turning angles, one computation
        np.testing.assert_array_equal(x, y)
    em = ensemble_msd(msd(tr))  # the analysis toolkit's MSD of the same ragged tracks
    m, se = _ensemble_msd(tr, 300)
    k = em["lag"].to_numpy()
    np.testing.assert_allclose(m[k], em["msd_um2"], rtol=1e-9)
    np.testing.assert_allclose(se[k], em["msd_sem_um2"], rtol=1e-9)
