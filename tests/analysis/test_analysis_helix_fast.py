"""The compiled helix segmentation and fits (helix_fast, ``engine="numba"``) against the NumPy/SciPy
reference (``engine="numpy"``): the same segments and events, the same fitted helices; the
engine registry (one signature, chosen by name) and the constants defined once.

Tolerances. Segment boundaries, event rows and times are identical; scores (degrees) agree to
rounding. Fitted fields: both run the same variable-projection search on the same profile of the
cost (the reference with brentq on its derivative, the fast path with bracketed Newton steps), so
they end at the same root: well-posed segments (a turn or more, radius above the rms residual) to
rtol 1e-7 or better; ill-posed ones (less than a turn, radius below the noise: flat, multi-modal
profiles) mostly too, and the fast path must never end at a higher cost.
"""

import inspect

import numpy as np
import pandas as pd
import pytest
from scipy.spatial.transform import Rotation

from microswim.analysis import (
    AnalysisInputError,
    fit_helix,
    helices,
    helix,
    helix_fast,
    reorientations,
    segment_tracks,
    synthetic,
)
from microswim.analysis import helix_constants as hc
from microswim.analysis.helix import HELIX_ENGINES, HelixEngine, helix_engine, segment_pieces
from microswim.analysis.reorientation import angles_between_segments

NUMBA, NUMPY = HELIX_ENGINES["numba"], HELIX_ENGINES["numpy"]

FIELDS = [
    "radius_um",
    "pitch_um",
    "omega_rad_s",
    "frequency_hz",
    "axial_speed_um_s",
    "speed_um_s",
    "turns",
    "axis_x",
    "axis_y",
    "axis_z",
]
KEYS = ["particle", "piece", "segment", "n_points", "t_start_s", "t_end_s"]


def fast_fit(t, pos):
    t = np.ascontiguousarray(t, dtype=np.float64)
    pos = np.ascontiguousarray(pos, dtype=np.float64)
    out = helix_fast.fit_segments(t, pos, np.array([0]), np.array([len(t)]))
    d = dict(zip(hc.FIT_FIELDS, out[0]))
    d["axis"] = out[0, :3]
    return d


def assert_same_segmentation(fast, ref):
    (fs, fe), (rs, re) = fast, ref
    assert list(fs.columns) == list(rs.columns) and list(fe.columns) == list(re.columns)
    assert fs.dtypes.equals(rs.dtypes) and fe.dtypes.equals(re.dtypes)
    pd.testing.assert_frame_equal(fs[KEYS], rs[KEYS], check_exact=True)
    pd.testing.assert_frame_equal(fe.drop(columns="score_deg"), re.drop(columns="score_deg"), check_exact=True)
    np.testing.assert_allclose(fe["score_deg"], re["score_deg"], rtol=0, atol=1e-9)


def well_posed(segs):
    return ((segs["turns"] >= 1) & (segs["radius_um"] > segs["rms_um"])).to_numpy()


def assert_fields_close(fs, rs, rtol, mask=None):
    mask = np.ones(len(rs), bool) if mask is None else mask
    for c in FIELDS:
        a, b = fs[c].to_numpy()[mask], rs[c].to_numpy()[mask]
        if c.startswith("axis"):
            np.testing.assert_allclose(a, b, rtol=0, atol=rtol, err_msg=c)
        else:
            np.testing.assert_allclose(a, b, rtol=rtol, atol=0, err_msg=c)
    np.testing.assert_array_equal(fs["handedness"].to_numpy()[mask], rs["handedness"].to_numpy()[mask])
    # the rms residual: relative, or absolute at rounding level for noise-free helices
    a, b = fs["rms_um"].to_numpy()[mask], rs["rms_um"].to_numpy()[mask]
    floor = 1e-12 * np.maximum(rs["radius_um"].to_numpy()[mask], 1.0)
    assert np.all(np.abs(a - b) <= rtol * b + floor)


# ------------------------------------------------------------------ single fits


@pytest.mark.parametrize("handedness", [1, -1])
@pytest.mark.parametrize(
    "radius, pitch, freq, dt", [(1.0, 6.0, 2.0, 0.02), (0.3, 3.5, 3.7, 0.08), (2.0, 0.5, 0.5, 0.3)]
)
def test_exact_helix_recovered_by_both(radius, pitch, freq, dt, handedness):
    rng = np.random.default_rng(0)
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    t = 3.0 + np.arange(80) * dt
    pos = synthetic.helix_positions(
        t, radius, pitch, freq, axis=axis, handedness=handedness, phase=1.0, origin=(5, -3, 2)
    )
    ref, fast = fit_helix(t, pos), fast_fit(t, pos)
    for fit in (ref.as_dict() | {"axis": ref.axis}, fast):
        assert fit["radius_um"] == pytest.approx(radius, rel=1e-9)
        assert fit["pitch_um"] == pytest.approx(pitch, rel=1e-9)
        assert fit["frequency_hz"] == pytest.approx(freq, rel=1e-9)
        assert fit["handedness"] == handedness
        assert fit["axis"] @ axis == pytest.approx(1.0, abs=1e-12)
        assert fit["rms_um"] < 1e-9
    for c in ("radius_um", "pitch_um", "omega_rad_s", "speed_um_s", "turns"):
        assert fast[c] == pytest.approx(getattr(ref, c), rel=1e-10)
    assert fast["n_points"] == 80 and fast["t_start_s"] == t[0] and fast["t_end_s"] == t[-1]


def test_propelled_helix_same_fit():
    R, eta, f = 1.1, 1e-3, 0.3
    t = np.arange(300) * 0.01
    pos, kin = synthetic.propelled_helix_track(
        t, f, 0.7, R, eta, rotation=Rotation.random(random_state=np.random.default_rng(2))
    )
    fast = fast_fit(t, pos)
    assert fast["radius_um"] == pytest.approx(kin["radius_um"], rel=1e-9)
    assert fast["pitch_um"] == pytest.approx(kin["pitch_um"], rel=1e-9)


def test_circle_line_rest_and_noisy_single_fits():
    t = np.arange(40) * 0.05
    circle = synthetic.helix_positions(t, 1.5, 0.0, 1.0)
    ref, fast = fit_helix(t, circle), fast_fit(t, circle)
    assert fast["radius_um"] == pytest.approx(1.5, rel=1e-9) and fast["handedness"] == 0
    assert fast["pitch_um"] == pytest.approx(0.0, abs=1e-9)
    assert abs(fast["axis"] @ ref.axis) == pytest.approx(1.0, abs=1e-12)
    line = 2.0 + np.outer(t, [3.0, 4.0, 0.0])
    ref, fast = fit_helix(t, line), fast_fit(t, line)
    assert fast["radius_um"] == 0 and fast["pitch_um"] == np.inf and fast["handedness"] == 0
    assert fast["speed_um_s"] == pytest.approx(5.0) == ref.speed_um_s
    np.testing.assert_allclose(fast["axis"], ref.axis, atol=1e-15)
    assert fast["rms_um"] == pytest.approx(ref.rms_um, abs=1e-14)
    rest = np.tile([1.0, 2.0, 3.0], (10, 1))
    fast = fast_fit(t[:10], rest)
    assert np.isnan(fast["axis"]).all() and fast["speed_um_s"] == 0 and fast["radius_um"] == 0
    assert fast["pitch_um"] == np.inf and fast["n_points"] == 10
    rng = np.random.default_rng(1)  # noisy, well-posed: the reference's precision
    t = np.arange(400) * 0.02
    pos = synthetic.helix_positions(t, 1.0, 6.0, 2.0, axis=(1, 1, 0)) + rng.normal(0, 0.05, (400, 3))
    ref, fast = fit_helix(t, pos), fast_fit(t, pos)
    for c in ("radius_um", "pitch_um", "omega_rad_s", "rms_um"):
        assert fast[c] == pytest.approx(getattr(ref, c), rel=1e-7)
    np.testing.assert_allclose(fast["axis"], ref.axis, atol=1e-7)


def helix_cost(p, tc, pos):
    """Sum of squared residuals of the full helix model: p = (axis polar angle, azimuth, omega,
    c_x, c_y, c_z, v, A, B), the frame (u, w) of the axis as the fast path builds it."""
    th, ph, om = p[:3]
    a = np.array([np.sin(th) * np.cos(ph), np.sin(th) * np.sin(ph), np.cos(th)])
    u, w = helix_fast._frame(a)
    co, si = np.cos(om * tc)[:, None], np.sin(om * tc)[:, None]
    model = p[3:6] + p[6] * tc[:, None] * a + (p[7] * co - p[8] * si) * u + (p[7] * si + p[8] * co) * w
    return np.sum((model - pos) ** 2)


def projected_cost(a, om, tc, pos):
    """min over (c, v, A, B) of the helix model's squared residuals at (a, omega), by lstsq of the
    3N x 6 design (independent of the closed form)."""
    u, w = helix_fast._frame(a)
    n = len(tc)
    co, si = np.cos(om * tc)[:, None], np.sin(om * tc)[:, None]
    cols = [np.tile(e, (n, 1)) for e in np.eye(3)] + [tc[:, None] * a, co * u + si * w, -si * u + co * w]
    design = np.stack(cols, axis=-1).reshape(3 * n, 6)
    lin, *_ = np.linalg.lstsq(design, pos.ravel(), rcond=None)
    return np.sum((design @ lin - pos.ravel()) ** 2), lin


def test_fast_fit_is_a_true_minimum():
    """At the fast fit the gradient of the full 9-parameter least-squares cost vanishes (central
    differences: cosines of the residual with the Jacobian's columns below 1e-6, the differences'
    own precision), and no nearby (axis, omega) has a lower projected cost."""
    rng = np.random.default_rng(4)
    n = 150
    t = np.arange(n) * 0.01
    pos = synthetic.helix_positions(t, 0.8, 5.0, 3.0, axis=(0, 1, 1)) + rng.normal(0, 0.1, (n, 3))
    fast = fast_fit(t, pos)
    tc = t - t.mean()
    a, om = fast["axis"], fast["omega_rad_s"] * (fast["handedness"] or 1.0)
    cost, lin = projected_cost(a, om, tc, pos)
    assert np.sqrt(cost / n) == pytest.approx(fast["rms_um"], rel=1e-9)
    assert np.hypot(lin[4], lin[5]) == pytest.approx(fast["radius_um"], rel=1e-9)
    assert lin[3] == pytest.approx(fast["axial_speed_um_s"], rel=1e-9)
    p = np.array([np.arccos(a[2]), np.arctan2(a[1], a[0]), om, *lin])
    assert helix_cost(p, tc, pos) == pytest.approx(cost, rel=1e-12)
    eps = 1e-6
    resid_norm = np.sqrt(cost)
    for k in range(9):
        e = np.zeros(9)
        e[k] = eps * max(1.0, abs(p[k]))
        grad = (helix_cost(p + e, tc, pos) - helix_cost(p - e, tc, pos)) / (2 * e[k])
        col = np.sqrt(((helix_cost(p + e, tc, pos) + helix_cost(p - e, tc, pos) - 2 * cost) / 2) / e[k] ** 2)
        assert abs(grad) / 2 <= 1e-6 * resid_norm * col, k
    for d in rng.normal(size=(40, 3)) * [1e-4, 1e-4, 1e-3]:
        b = Rotation.from_rotvec(np.cross(a, d[:2] @ np.eye(3)[:2])).apply(a)
        assert projected_cost(b, om + d[2], tc, pos)[0] >= cost * (1 - 1e-12)
    ref = fit_helix(t, pos)
    assert ref.radius_um == pytest.approx(fast["radius_um"], rel=1e-9)
    assert ref.rms_um == pytest.approx(fast["rms_um"], rel=1e-12)


# ------------------------------------------------------------------ kernels


def _noisy_helix(seed, n, dt, helix, axis, noise):
    """n points of a helix (radius um, pitch um, frequency Hz) every dt s with white noise (um), and the
    centred sums the kernels take: t, pos, tc, X, sum |X|^2, sum t X, sum t^2."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) * dt
    pos = synthetic.helix_positions(t, *helix, axis=axis) + rng.normal(0, noise, (n, 3))
    tc = t - t.mean()
    X = pos - pos.mean(axis=0)
    return t, pos, tc, X, np.sum(X * X), tc @ X, tc @ tc


def test_projected_cost_gradient_and_hessian_are_exact():
    """_vp_cost (closed form from the sums of _vp_sums) against the lstsq projected cost, and its
    gradient and Hessian in the local parameters (e1, e2, omega; the axis rotated by e1 u + e2 w)
    against central differences of it; the regular-grid recurrence gives the same sums."""
    n = 60
    t, pos, tc, X, Sxx, mt, Stt = _noisy_helix(0, n, 0.02, (1.0, 4.0, 2.5), (1, 0.3, 0), 0.2)
    s, P, g, H = np.empty((3, 2)), np.empty((3, 2, 3)), np.empty(3), np.empty((3, 3))
    for a, om in [
        (np.array([0.9, 0.4, 0.1]), 14.0),
        (np.array([0.2, 0.3, -0.9]), -7.0),
        (np.array([1.0, 0.0, 0.0]), 40.0),
    ]:
        a = a / np.linalg.norm(a)
        u, w = helix_fast._frame(a)
        XT, cs = np.ascontiguousarray(X.T), np.empty((2, n))
        helix_fast._vp_sums(tc, XT, om, 0.0, 2, s, P, cs)
        F = helix_fast._vp_cost(float(n), Sxx, mt, Stt, a, u, w, s, P, 2, g, H)
        assert F == pytest.approx(projected_cost(a, om, tc, pos)[0], rel=1e-11)
        s2, P2 = np.empty((3, 2)), np.empty((3, 2, 3))
        helix_fast._vp_sums(tc, XT, om, t[1] - t[0], 2, s2, P2, cs)
        np.testing.assert_allclose(P2, P, rtol=0, atol=1e-12 * np.abs(P).max())

        def cost(h):  # the axis turned by the rotation vector h0 u + h1 w (the kernel's parameters)
            an = Rotation.from_rotvec(h[0] * u + h[1] * w).apply(a)
            return projected_cost(an, om + h[2], tc, pos)[0]

        eps = 1e-4
        E = np.eye(3) * eps
        grad = np.array([(cost(e) - cost(-e)) / (2 * eps) for e in E])
        np.testing.assert_allclose(g, grad, rtol=0, atol=1e-6 * max(np.abs(g).max(), F))
        num = np.array(
            [
                [
                    (cost(E[i] + E[k]) - cost(E[i] - E[k]) - cost(E[k] - E[i]) + cost(-E[i] - E[k])) / (4 * eps * eps)
                    for k in range(3)
                ]
                for i in range(3)
            ]
        )
        np.testing.assert_allclose(H, num, rtol=0, atol=1e-5 * np.abs(H).max())


def test_sphere_minimum_is_global_and_the_reference():
    """_sphere_min (Jacobi eigenbasis, Newton on the secular equation) = helix._sphere_min (eigh,
    brentq), and no unit vector of a dense sample has a lower value; the hard case too."""
    rng = np.random.default_rng(2)
    work = np.zeros((3, 3, 3))
    sample = rng.normal(size=(20000, 3))
    sample /= np.linalg.norm(sample, axis=1)[:, None]
    cases = []
    for _ in range(60):
        Q = rng.normal(size=(3, 3))
        cases.append((Q + Q.T, rng.normal(size=3) * 10.0 ** rng.uniform(-3, 1)))
    V = Rotation.random(random_state=3).as_matrix()
    cases.append((V @ np.diag([-1.0, 2.0, 3.0]) @ V.T, V @ [0.0, 0.5, 0.5]))  # hard case
    cases.append((V @ np.diag([-1.0, 2.0, 3.0]) @ V.T, np.zeros(3)))  # b = 0
    for M, b in cases:
        a = np.empty(3)
        helix_fast._sphere_min(M[0, 0], M[0, 1], M[0, 2], M[1, 1], M[1, 2], M[2, 2], b, work, a)
        ref = helix._sphere_min(M, b)
        assert np.linalg.norm(a) == pytest.approx(1.0, abs=1e-14)

        def val(x):
            return np.einsum("...i,ij,...j->...", x, M, x) - 2.0 * x @ b

        scale = np.abs(M).max() + np.linalg.norm(b)
        assert val(a) == pytest.approx(val(ref), abs=1e-13 * scale)
        assert val(a) <= val(sample).min() + 1e-13 * scale
        if np.any(b):
            np.testing.assert_allclose(a, ref, atol=1e-7)


def test_profile_is_the_reference_and_its_derivatives_exact():
    """The compiled profile f(omega), f'(omega) and the axis = the reference's; f' and f'' against
    central differences of f."""
    n = 90
    t, pos, tc, X, Sxx, mt, Stt = _noisy_helix(5, n, 0.01, (0.7, 3.0, 4.0), (0, 0.2, 1), 0.1)
    s, P, g, H, work = np.empty((3, 2)), np.empty((3, 2, 3)), np.empty(3), np.empty((3, 3)), np.zeros((3, 3, 3))
    a, u, w = np.empty(3), np.empty(3), np.empty(3)
    XT, cs = np.ascontiguousarray(X.T), np.empty((2, n))

    def prof(om):
        return helix_fast._profile(tc, XT, cs, om, 0.0, Sxx, mt, Stt, s, P, a, u, w, g, H, work, 2)

    for om in (5.0, 20.0, 25.1, 33.0, 60.0):
        f, d, c = prof(om)
        fr, dr, ar = helix._profile(tc, X, om, Sxx, mt, Stt)
        assert f == pytest.approx(fr, rel=1e-12) and d == pytest.approx(dr, rel=1e-7, abs=1e-9 * Sxx)
        np.testing.assert_allclose(a, ar, atol=1e-9)
        assert f == pytest.approx(projected_cost(a, om, tc, pos)[0], rel=1e-11)
        h = 1e-4 * om
        fp, dp, _ = prof(om + h)
        fm, dm, _ = prof(om - h)
        assert d == pytest.approx((fp - fm) / (2 * h), rel=1e-5, abs=1e-8 * Sxx)
        assert c == pytest.approx((dp - dm) / (2 * h), rel=1e-4, abs=1e-7 * Sxx)
        assert prof(-om)[0] == pytest.approx(f, rel=1e-12)  # even in omega


def test_eig3_min_agrees_with_eigh():
    rng = np.random.default_rng(5)
    work = np.zeros((2, 3, 3))
    mats = [m @ m.T for m in rng.normal(size=(300, 3, 3))]
    mats += [np.diag([3.0, 1.0, 2.0]), np.zeros((3, 3)), np.eye(3) * 2.0]
    for s in rng.normal(size=(50, 3)):  # nearly planar chords: a small least eigenvalue
        Q = Rotation.from_rotvec(s).as_matrix()
        mats.append(Q @ np.diag([1.0, 1.0 + 1e-3 * s[0] ** 2, 1e-8]) @ Q.T)
    for M in mats:
        vals, vecs = np.linalg.eigh(M)
        lam, *vec = helix_fast.eig3_min(M[0, 0], M[0, 1], M[0, 2], M[1, 1], M[1, 2], M[2, 2], work)
        scale = max(np.abs(vals).max(), 1e-300)
        assert abs(lam - vals[0]) <= 1e-14 * scale
        assert np.linalg.norm(vec) == pytest.approx(1.0, abs=1e-14)
        if vals[1] - vals[0] > 1e-6 * scale:
            assert abs(np.dot(vec, vecs[:, 0])) == pytest.approx(1.0, abs=1e-13)


def test_window_scores_agree_with_reference():
    rng = np.random.default_rng(6)
    t = np.arange(600) * 0.02
    pos = synthetic.helix_positions(t, 1.0, 6.0, 2.0, axis=(1, 0, 0.3))
    pos[300:] = pos[299] + Rotation.from_rotvec([0, 1.0, 0]).apply(pos[300:] - pos[299])
    for noise in (0.0, 0.05):
        p = pos + rng.normal(0, noise, pos.shape) if noise else pos
        for L, W in ((6, 31), (1, 6), (3, 200)):
            ca = helix._chord_velocities(t, p, L)
            s0, g0 = NUMPY.window_scores(ca, W, L)
            s1, g1 = NUMBA.window_scores(ca, W, L)
            # (angles near 0: arccos(1 - eps) ~ 1e-6 degrees of rounding)
            np.testing.assert_allclose(s1, s0, rtol=0, atol=1e-5)
            np.testing.assert_allclose(g1, g0, rtol=0, atol=1e-11 * np.abs(g0).max())
            assert (np.abs(s1 - s0) > 1e-9).sum() <= 0.05 * len(s0) if noise else True


def test_find_peaks_distance_is_scipys():
    """find_peaks_distance = scipy.signal.find_peaks(x, distance=d)[0], plateaus included (peak
    heights distinct: scipy orders equal heights by an unstable sort)."""
    from scipy import signal

    rng = np.random.default_rng(11)
    for trial in range(200):
        n = int(rng.integers(1, 400))
        x = np.cumsum(rng.normal(size=n)) + rng.normal(size=n)
        if trial % 2:  # plateaus of distinct heights
            for start in rng.integers(0, n, size=max(1, n // 20)):
                x[start : start + int(rng.integers(2, 6))] = x[start]
        for d in (1, 2, 7, 31.5, 200):
            np.testing.assert_array_equal(helix_fast.find_peaks_distance(x, d), signal.find_peaks(x, distance=d)[0])


def test_split_piece_is_the_reference(monkeypatch):
    """The compiled per-piece segmentation = the reference's (helix._split_piece) run on the
    compiled window scores: the same segments and events (exactly), on tracks with pauses and
    reorientations, short pieces and no period; with the reference's own window scores, the
    same segments and event times, the scores to rounding."""
    rng = np.random.default_rng(12)
    tracks, _ = synthetic.reorienting_helical_tracks(4, 12.0, 0.02, rng, noise_um=0.05, pause_s=0.2)
    pieces = [(g["t"].to_numpy(), g[["x", "y", "z"]].to_numpy()) for _, g in tracks.groupby("particle")]
    mot = motion_study_tracks(3, 5.0, 2)
    pieces += [(g["t"].to_numpy(), g[["x", "y", "z"]].to_numpy()) for _, g in mot.groupby("particle")]
    n_events = 0
    for t, pos in pieces:
        t, pos = np.ascontiguousarray(t), np.ascontiguousarray(pos)
        for n in (len(t), 300, 41, 13, 12, 11, 5, 3):
            a, b = t[:n], pos[:n]
            lo, hi = np.array([0]), np.array([n])
            for period in (NUMBA.estimate_periods(a, b, lo, hi)[0], np.nan, 0.37):
                s2, r2 = NUMBA.split_piece(a, b, period, 20.0, 0.2, 1)
                s0, r0 = NUMPY.split_piece(a, b, period, 20.0, 0.2, 1)
                assert s0.dtype == s2.dtype == np.int64 and r0.shape[1] == r2.shape[1] == 3
                np.testing.assert_array_equal(s2, s0)
                np.testing.assert_array_equal(r2[:, :2], r0[:, :2])
                np.testing.assert_allclose(r2[:, 2], r0[:, 2], rtol=0, atol=1e-9)
                with monkeypatch.context() as m:
                    m.setattr(helix, "_window_scores", helix_fast.window_scores)
                    s1, r1 = NUMPY.split_piece(a, b, period, 20.0, 0.2, 1)
                np.testing.assert_array_equal(s2, s1)
                np.testing.assert_array_equal(r2, r1)
                n_events += len(r1)
    assert n_events >= 30


def test_period_estimate_is_the_reference():
    """One period estimator in two engines: the compiled engine's batched FFT gives the
    reference's numbers, bit for bit (also the NaN of short pieces)."""
    rng = np.random.default_rng(7)
    tracks, _ = synthetic.reorienting_helical_tracks(4, 12.0, 0.02, rng, noise_um=0.05)
    for _, g in tracks.groupby("particle"):
        t, pos = g["t"].to_numpy(), np.ascontiguousarray(g[["x", "y", "z"]].to_numpy())
        for n in (len(t), 11, 12, 13, 14, 40):
            a = helix.estimate_period(t[:n], pos[:n])
            lo, hi = np.array([0]), np.array([n])
            b = NUMBA.estimate_periods(t[:n], pos[:n], lo, hi)[0]
            c = NUMPY.estimate_periods(t[:n], pos[:n], lo, hi)[0]
            assert (a == b == c) or (np.isnan(a) and np.isnan(b) and np.isnan(c))


def test_batched_period_estimates_are_the_single_ones():
    # pieces of equal length share one FFT (segment_pieces); the same numbers as one by one
    rng = np.random.default_rng(8)
    tracks, _ = synthetic.reorienting_helical_tracks(3, 12.0, 0.02, rng, noise_um=0.05)
    T = tracks["t"].to_numpy(np.float64)
    POS = np.ascontiguousarray(tracks[["x", "y", "z"]].to_numpy(np.float64))
    assert len(T) == 1803  # three tracks of 601 frames; pieces within them, two of length 300
    lo = np.array([0, 40, 51, 63, 300, 601, 901, 961, 1202], np.int64)
    hi = np.array([40, 51, 63, 300, 600, 901, 961, 1202, 1803], np.int64)
    many = NUMBA.estimate_periods(T, POS, lo, hi)
    one = np.array([helix.estimate_period(T[a:b], POS[a:b]) for a, b in zip(lo, hi)])
    np.testing.assert_array_equal(many, one)
    np.testing.assert_array_equal(NUMPY.estimate_periods(T, POS, lo, hi), one)
    assert np.isfinite(one).sum() >= 3
    # whole tracks, back to back (the path of pieces_from_arrays: views instead of gathered rows)
    lo, hi = np.array([0, 601, 1202], np.int64), np.array([601, 1202, 1803], np.int64)
    many = NUMBA.estimate_periods(T, POS, lo, hi)
    one = np.array([helix.estimate_period(T[a:b], POS[a:b]) for a, b in zip(lo, hi)])
    np.testing.assert_array_equal(many, one)
    assert np.isfinite(one).all()


def test_kernels_are_cached_and_constants_defined_once():
    for f in (helix_fast.fit_segments_counted, helix_fast.window_scores, helix_fast.split_piece):
        assert type(f._cache).__name__ != "NullCache"
    for name in ("STRAIGHT_RTOL", "MARCH", "NEWTON_RTOL", "MAX_HOPS", "VP_MAXEV", "FIT_FIELDS"):
        value = getattr(hc, name)
        for mod in (helix, helix_fast):  # imported from helix_constants, not defined again
            assert getattr(mod, name, value) is value, (mod.__name__, name)
            assert f"\n{name} =" not in inspect.getsource(mod), (mod.__name__, name)
    fit = fit_helix(np.arange(10) * 0.1, np.outer(np.arange(10), [1.0, 0.0, 0.0]))
    assert tuple(fit.as_dict()) == hc.FIT_COLUMNS
    assert set(hc.FIT_FIELDS) == set(hc.FIT_COLUMNS) and len(hc.FIT_FIELDS) == 15


def test_engines_share_one_signature():
    """Every engine is a HelixEngine whose steps take the same arguments; segment_pieces gives
    the same arrays (fits to the tolerances below) whichever runs it."""
    steps = [f for f in HelixEngine.__dataclass_fields__ if f not in ("name", "description")]
    assert steps == ["estimate_periods", "window_scores", "split_piece", "fit_segments"]
    for name, eng in HELIX_ENGINES.items():
        assert isinstance(eng, HelixEngine) and eng.name == name and helix_engine(name) is eng
        assert helix_engine(eng) is eng
    for step in steps:
        sigs = {
            name: list(inspect.signature(getattr(getattr(e, step), "py_func", getattr(e, step))).parameters)
            for name, e in HELIX_ENGINES.items()
        }
        assert sigs["numba"] == sigs["numpy"], (step, sigs)
    rng = np.random.default_rng(9)
    tracks, _ = synthetic.reorienting_helical_tracks(3, 10.0, 0.02, rng, noise_um=0.05, pause_s=0.2)
    T = tracks["t"].to_numpy(np.float64)
    POS = np.ascontiguousarray(tracks[["x", "y", "z"]].to_numpy(np.float64))
    n = len(T) // 3
    lo, hi = np.array([0, n, 2 * n]), np.array([n, 2 * n, 3 * n])
    a, b = (segment_pieces(T, POS, lo, hi, engine=e) for e in ("numba", "numpy"))
    assert a.keys() == b.keys() and len(a["fits"]) >= 6
    for k in ("seg_piece", "seg_index", "ev_piece", "ev_before"):
        np.testing.assert_array_equal(a[k], b[k])
    np.testing.assert_array_equal(a["events"][:, :2], b["events"][:, :2])
    np.testing.assert_allclose(a["fits"], b["fits"], rtol=1e-7, atol=1e-9)


def test_unknown_engine_is_one_named_error():
    tracks = synthetic.table([np.zeros((20, 3))], 0.01)
    for call in (
        lambda: segment_tracks(tracks, engine="scipy"),
        lambda: helices(tracks, engine="scipy"),
        lambda: reorientations(tracks, engine="scipy"),
        lambda: segment_pieces(np.zeros(4), np.zeros((4, 3)), [0], [4], engine="scipy"),
    ):
        with pytest.raises(AnalysisInputError, match="unknown helix engine 'scipy': choose one of 'numba', 'numpy'"):
            call()


# ------------------------------------------------------------------ track sets


def test_noisy_synthetic_tumbles_same_as_reference():
    rng = np.random.default_rng(10)
    tracks, _truth = synthetic.reorienting_helical_tracks(3, 12.0, 0.02, rng, noise_um=0.05, pause_s=0.2)
    fast, ref = segment_tracks(tracks), segment_tracks(tracks, engine="numpy")
    assert len(ref[0]) >= 10 and len(ref[1]) >= 7
    assert_same_segmentation(fast, ref)
    assert_fields_close(fast[0], ref[0], rtol=1e-7)
    af, ar = angles_between_segments(*fast), angles_between_segments(*ref)
    pd.testing.assert_frame_equal(
        af.drop(columns=["angle_deg", "score_deg"]), ar.drop(columns=["angle_deg", "score_deg"]), check_exact=True
    )
    np.testing.assert_allclose(af["angle_deg"], ar["angle_deg"], rtol=0, atol=1e-5)
    fast_ev, ref_ev = reorientations(tracks), reorientations(tracks, engine="numpy")
    np.testing.assert_allclose(fast_ev["angle_deg"], ref_ev["angle_deg"], rtol=0, atol=1e-5)


def motion_study_tracks(count, duration_s, seed):
    from microswim.config import load_scenario
    from microswim.io import tracks_table
    from microswim.runner import simulate

    sc = load_scenario("examples/motion_study_fig3.toml")
    sim = sc.simulation.model_copy(update={"duration": duration_s, "seed": seed})
    ms = sc.microswimmers[0].model_copy(update={"count": count})
    return tracks_table(simulate(sc.model_copy(update={"simulation": sim, "microswimmers": (ms,)})))


def test_motion_study_same_as_reference():
    """A few beads of the Figure 3 motion study (1-3 bacteria each, force and torque
    fluctuations): the same segments and events; well-posed segments to the reference's
    precision; no segment fitted to a higher cost than the reference's."""
    tracks = motion_study_tracks(6, 5.0, 1)
    fast, ref = segment_tracks(tracks), segment_tracks(tracks, engine="numpy")
    (fs, _fe), (rs, re) = fast, ref
    assert len(rs) >= 20 and len(re) >= 15
    assert_same_segmentation(fast, ref)
    wp = well_posed(rs)
    assert wp.sum() >= 10
    assert_fields_close(fs, rs, rtol=1e-6, mask=wp)
    assert np.all(fs["rms_um"].to_numpy() <= rs["rms_um"].to_numpy() * (1 + 1e-9) + 1e-12)
    rel = np.abs(fs["radius_um"].to_numpy() - rs["radius_um"].to_numpy()) / rs["radius_um"].to_numpy()
    assert np.mean(rel <= 1e-6) >= 0.95  # the ill-posed ones nearly all too (the same search)
    af, ar = angles_between_segments(*fast), angles_between_segments(*ref)
    both = np.isin(re["before"], rs["segment"][wp]) & np.isin(re["after"], rs["segment"][wp])
    np.testing.assert_allclose(af["angle_deg"][both], ar["angle_deg"][both], rtol=0, atol=1e-4)


def test_gaps_short_straight_and_resting_tracks():
    rng = np.random.default_rng(8)
    dt = 0.02
    t = np.arange(700) * dt
    long = synthetic.helix_positions(t, 1.0, 6.0, 2.0, axis=(0, 1, 0)) + rng.normal(0, 0.03, (700, 3))
    long[350:] = long[349] + Rotation.from_rotvec([1.2, 0, 0]).apply(long[350:] - long[349])
    parts = []

    def add(p, pos, frames):
        parts.append(
            pd.DataFrame({"particle": p, "frame": frames, "t": frames * dt, **dict(zip("xyz", np.asarray(pos).T))})
        )

    keep = np.ones(700, bool)
    keep[[100, 101, 102, 400, 650]] = False  # gaps
    keep[200:210] = False
    add(0, long[keep], np.flatnonzero(keep))
    for p, n in enumerate([1, 3, 4, 5, 7, 11, 12, 13, 30], start=1):  # very short tracks
        add(p, long[:n], np.arange(n))
    # straight (with noise: a noise-free line has chord covariances of rounding noise, whose
    # axes, and so the reference's scores, are arbitrary)
    add(20, 1.0 + np.outer(t[:200], [2.0, 0.0, 1.0]) + rng.normal(0, 0.02, (200, 3)), np.arange(200))
    add(21, np.tile([3.0, 1.0, 2.0], (50, 1)), np.arange(50))  # at rest
    circle = synthetic.helix_positions(t[:120], 1.5, 0.0, 1.0, axis=(0, 0, 1))
    add(22, circle + rng.normal(0, 0.02, circle.shape), np.arange(120))
    tracks = pd.concat(parts, ignore_index=True)
    fast, ref = segment_tracks(tracks), segment_tracks(tracks, engine="numpy")
    assert_same_segmentation(fast, ref)
    (fs, _fe), (rs, re) = fast, ref
    assert set(rs["particle"]) >= {0, 5, 6, 9, 20, 21, 22} and fs["piece"].max() >= 3
    assert len(re) >= 1
    mask = ~np.isnan(rs["axis_x"].to_numpy())
    np.testing.assert_array_equal(np.isnan(fs["axis_x"].to_numpy()), ~mask)  # at rest: no axis
    ok = mask & well_posed(rs)
    assert ok.sum() >= 4
    assert_fields_close(fs, rs, rtol=1e-6, mask=ok)
    line = (rs["particle"] == 20).to_numpy()  # helices fitted to noise: ill-posed
    assert line.sum() >= 1
    assert np.all(fs["rms_um"][line] <= rs["rms_um"][line] * (1 + 1e-6))


def test_empty_and_invalid_input_as_reference():
    tiny = synthetic.table([np.zeros((3, 3)), np.ones((2, 3))], 0.01)
    (fs, fe), (rs, re) = segment_tracks(tiny), segment_tracks(tiny, engine="numpy")
    assert fs.empty and fe.empty and list(fs.columns) == list(rs.columns) == list(hc.SEGMENT_COLUMNS)
    assert list(fe.columns) == list(re.columns) == list(hc.EVENT_COLUMNS)
    assert helices(tiny).empty
    assert reorientations(tiny).empty  # no fitted segment: no axes, no angles
    flat = synthetic.table([np.zeros((20, 2))], 0.01)
    for engine in HELIX_ENGINES:
        with pytest.raises(AnalysisInputError, match="particle 0: helix fits need 3D tracks"):
            segment_tracks(flat, engine=engine)


def test_string_particles_and_units_as_reference():
    rng = np.random.default_rng(3)
    tracks, _ = synthetic.reorienting_helical_tracks(2, 8.0, 0.02, rng, noise_um=0.05)
    tracks["particle"] = tracks["particle"].map({0: "b", 1: "a"})
    tracks[["x", "y", "z"]] *= 1000.0
    fast = segment_tracks(tracks, length_unit="nm")
    ref = segment_tracks(tracks, length_unit="nm", engine="numpy")
    assert_same_segmentation(fast, ref)
    assert list(fast[0]["particle"].unique()) == ["a", "b"]
    assert_fields_close(fast[0], ref[0], rtol=1e-7, mask=well_posed(ref[0]))


def test_algebraic_start_of_points_on_a_line_in_the_plane():
    """Points whose projections on the plane normal to the axis lie on a line make the Kasa
    system singular (det = 0): the compiled start takes the minimum-norm solution, as lstsq
    does, instead of dividing by zero (a ZeroDivisionError from numba stopped a calibration)."""
    from microswim.analysis import helix_fast

    t = np.linspace(0.0, 0.05, 6)
    a, u, w = np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])
    pos = np.column_stack([np.linspace(0.0, 0.5, 6), np.zeros(6), 2.0 * t])  # a line in the (u, a) plane
    radius, centre, phi0, omega, v_par = helix_fast._algebraic(t, pos, a, u, w)
    assert np.isfinite(radius) and np.all(np.isfinite(centre))
    assert v_par == pytest.approx(2.0)
    # the reduced 2x2 system's minimum-norm centre, by NumPy's pseudo-inverse
    p, q = pos[:, 0] - pos[:, 0].mean(), pos[:, 1] - pos[:, 1].mean()
    s = p * p + q * q
    M = np.array(
        [
            [np.sum((p - p.mean()) ** 2), np.sum((p - p.mean()) * (q - q.mean()))],
            [np.sum((p - p.mean()) * (q - q.mean())), np.sum((q - q.mean()) ** 2)],
        ]
    )
    y = 0.5 * np.array([np.sum((p - p.mean()) * (s - s.mean())), np.sum((q - q.mean()) * (s - s.mean()))])
    cp, cq = np.linalg.pinv(M) @ y
    np.testing.assert_allclose(centre[:2] - pos[:, :2].mean(axis=0), [cp, cq], atol=1e-12)
