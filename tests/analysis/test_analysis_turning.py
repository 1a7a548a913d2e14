"""Turning angles between successive displacements (microswim.analysis.turning, the ``turning``
measure): closed forms (a zigzag's fixed turn, a helix's chords, isotropic Brownian walks in 2D
and 3D), an independent loop-by-loop computation on ragged tracks with gaps, the same numbers in
``analyze`` and the calibration statistics (tables, arrays, ragged; resampling weights), 2D tracks
where the helix-based angles give their named error, and the errors for bad options."""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner

from microswim.analysis import AnalysisInputError, analyze, as_tracks, synthetic
from microswim.analysis.cli import analyze as analyze_cli
from microswim.analysis.turning import DEFAULT_STEP_S, step_frames, turning_angles
from microswim.calibration import CalibrationError, calibration_from_dict
from microswim.calibration.inference import _identity
from microswim.calibration.statistics import FAST, SummaryPlan

DT = 0.01  # s: 100 frames/s
K = 10  # frames in the default 0.1 s step
TURN_STATS = ("turn_angle_mean_deg", "turn_angle_median_deg", "turn_angle_histogram")


def _table(pos_by_track, dt=DT, frames=None):
    """A tracks table of (n_i, d) position arrays (frames 0 .. n_i - 1 unless given)."""
    rows = []
    for p, pos in enumerate(pos_by_track):
        f = np.arange(len(pos)) if frames is None else frames[p]
        rows.append(
            pd.DataFrame({"particle": p, "t": f * dt, **{c: pos[:, i] for i, c in enumerate("xyz"[: pos.shape[1]])}})
        )
    return as_tracks(pd.concat(rows, ignore_index=True))


def _polyline(directions, speed=20.0, k=K):
    """Positions (n k + 1, d) of a path at ``speed`` um/s along ``directions[j]`` (unit vectors)
    in frames j k .. (j + 1) k (one straight segment per window)."""
    steps = np.repeat(np.asarray(directions, dtype=np.float64), k, axis=0) * speed * DT
    return np.vstack([np.zeros((1, steps.shape[1])), np.cumsum(steps, axis=0)])


def _zigzag(n_windows, half_angle_deg=30.0, dims=2):
    a = np.radians(half_angle_deg) * (-1.0) ** np.arange(n_windows)
    u = np.column_stack([np.cos(a), np.sin(a)] + ([np.zeros(n_windows)] if dims == 3 else []))
    return _polyline(u)


def _rotation(rng):
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    return q * np.sign(np.diag(r))


# ---------------------------------------------------------------- closed forms
@pytest.mark.parametrize("dims", [2, 3])
def test_a_zigzag_turns_60_deg_at_every_window(dims):
    pos = _zigzag(20, dims=dims)
    if dims == 3:  # any orientation of the plane in space
        pos = pos @ _rotation(np.random.default_rng(1)).T
    ta = turning_angles(_table([pos]))
    assert len(ta) == 19 and ta.attrs["step_s"] == pytest.approx(0.1)
    np.testing.assert_allclose(ta["angle_deg"], 60.0, atol=1e-9)
    np.testing.assert_allclose(ta["t_s"], np.arange(1, 20) * K * DT, rtol=1e-12)  # at the shared points
    # half the step: within a segment no turn, across segments 60 deg
    half = turning_angles(_table([pos]), step_s=0.05)["angle_deg"].to_numpy()
    assert len(half) == 39
    np.testing.assert_allclose(half, np.tile([0.0, 60.0], 20)[:39], atol=1e-6)
    # twice the step: two segments add up to a displacement along x, always: no turn
    np.testing.assert_allclose(turning_angles(_table([pos]), step_s=0.2)["angle_deg"], 0.0, atol=1e-6)


def test_a_hexagon_turns_60_deg_and_a_reversal_180():
    a = np.radians(60.0 * np.arange(12))
    r = analyze(_table([_polyline(np.column_stack([np.cos(a), np.sin(a)]))]), what="turning", plots_on=False)
    assert r["n_turn_angles"] == 11
    assert r["turn_angle_mean_deg"] == pytest.approx(60.0, abs=1e-9)
    assert r["turn_angle_median_deg"] == pytest.approx(60.0, abs=1e-9)
    back = turning_angles(_table([_polyline([[1.0, 0.0], [-1.0, 0.0], [1.0, 0.0]])]))["angle_deg"]
    np.testing.assert_allclose(back, 180.0, atol=1e-9)
    # the histogram's bins are 20 deg wide on [0, 180]: 70 deg turns in [60, 80), 180 deg in the last (closed) bin
    plan = SummaryPlan(TURN_STATS, 10)
    a = np.radians(70.0 * np.arange(12))
    v = plan.evaluate(plan.pieces(_table([_polyline(np.column_stack([np.cos(a), np.sin(a)]))])))
    assert v["turn_angle_mean_deg"] == pytest.approx(70.0, abs=1e-9)
    np.testing.assert_array_equal(v["turn_angle_histogram"], np.eye(9)[3])
    reversal = _table([_polyline([[1.0, 0.0], [-1.0, 0.0], [1.0, 0.0]])])
    np.testing.assert_array_equal(plan.evaluate(plan.pieces(reversal))["turn_angle_histogram"], np.eye(9)[8])


def test_helix_chords_turn_by_the_closed_form():
    """r(t) = (R cos wt, R sin wt, v t): successive chords over s turn by
    arccos((c^2 cos ws + a^2) / (c^2 + a^2)), c = 2 R sin(ws / 2), a = v s."""
    R, f, v = 0.5, 4.0, 10.0  # um, Hz, um/s
    w = 2 * np.pi * f
    t = np.arange(401) * DT
    pos = np.column_stack([R * np.cos(w * t), R * np.sin(w * t), v * t])
    for step in (0.1, 0.03, 0.07):
        s = step_frames(step, DT) * DT
        c, a = 2 * R * math.sin(w * s / 2), v * s
        want = math.degrees(math.acos((c**2 * math.cos(w * s) + a**2) / (c**2 + a**2)))
        got = turning_angles(_table([pos]), step_s=step)["angle_deg"].to_numpy()
        assert len(got) == (400 // round(s / DT)) - 1
        np.testing.assert_allclose(got, want, rtol=1e-9)
    # a step of one period removes the helix: the chords are all along the axis
    np.testing.assert_allclose(turning_angles(_table([pos]), step_s=1 / f)["angle_deg"], 0.0, atol=1e-6)


def _brownian(dims, n_tracks=40, n_frames=1201, seed=0):
    rng = np.random.default_rng(seed)
    return [np.cumsum(rng.normal(0.0, 0.3, (n_frames, dims)), axis=0) for _ in range(n_tracks)]


def test_brownian_3d_angles_have_density_sin_over_2_mean_90():
    """Displacements over non-overlapping windows of a Brownian walk are independent and isotropic:
    the angle between successive ones has density sin(theta) / 2 (mean and median 90 deg, standard
    deviation sqrt(pi^2 / 4 - 2) rad = 39.2 deg), and successive angles are independent (each
    relative to the shared displacement, of independent neighbours). Overlapping windows would
    correlate successive displacements and give angles below 90 deg."""
    tr = _table(_brownian(3))
    r = analyze(tr, what="turning", plots_on=False)
    n = r["n_turn_angles"]
    assert n == 40 * 119
    sd = math.degrees(math.sqrt(math.pi**2 / 4 - 2))
    assert abs(r["turn_angle_mean_deg"] - 90.0) < 4 * sd / math.sqrt(n)
    # median: standard error 1 / (2 f(90 deg) sqrt(n)) with f = 1/2 per radian
    assert abs(r["turn_angle_median_deg"] - 90.0) < 4 * math.degrees(1 / math.sqrt(n))
    plan = SummaryPlan(TURN_STATS, 10)
    v = plan.evaluate(plan.pieces(tr))
    e = np.radians(np.linspace(0, 180, 10))
    p = (np.cos(e[:-1]) - np.cos(e[1:])) / 2  # the expected fraction per bin
    assert np.all(np.abs(v["turn_angle_histogram"] - p) < 4 * np.sqrt(p * (1 - p) / n))
    assert v["turn_angle_mean_deg"] == r["turn_angle_mean_deg"]


def test_brownian_2d_projected_angles_are_uniform():
    """In the plane the angle between independent isotropic directions is uniform on [0, 180] deg:
    mean 90 deg, standard deviation 180 / sqrt(12) deg, a flat histogram (each bin 1/9, within
    four binomial standard errors sqrt(p (1 - p) / n)); the 3D walk projected on xy gives the same."""
    for pos in (_brownian(2, seed=1), [x[:, :2] for x in _brownian(3, seed=2)]):
        tr = _table(pos)
        plan = SummaryPlan(TURN_STATS, 10)
        v = plan.evaluate(plan.pieces(tr))
        n = sum(len(x) for x in plan.pieces(tr).turns)
        assert n == 40 * 119
        assert abs(v["turn_angle_mean_deg"] - 90.0) < 4 * (180 / math.sqrt(12)) / math.sqrt(n)
        p = 1 / 9
        assert np.all(np.abs(v["turn_angle_histogram"] - p) < 4 * math.sqrt(p * (1 - p) / n))
        assert v["turn_angle_histogram"].sum() == pytest.approx(1.0)
    # the overlapping-window control: stride 1 instead of k correlates successive displacements
    x = _brownian(2, n_tracks=1, seed=3)[0]
    d = x[K:] - x[:-K]
    cos = np.sum(d[:-1] * d[1:], axis=1) / np.linalg.norm(d[:-1], axis=1) / np.linalg.norm(d[1:], axis=1)
    assert np.degrees(np.arccos(cos)).mean() < 40.0


# ---------------------------------------------------------------- gaps, the noise floor, ragged tracks
def test_gaps_cut_tracks_into_pieces_whose_windows_restart():
    """A missing frame cuts the track: no pair spans it, and windows start again after it."""
    pos = _zigzag(20)  # frames 0 .. 200
    frames = np.delete(np.arange(201), 105)
    ta = turning_angles(_table([pos[frames]], frames=[frames]))
    # piece 0 .. 104: endpoints 0, 10, .., 100: 9 angles of 60 deg; piece 106 .. 200: endpoints 106, .., 196: 8
    assert len(ta) == 17
    np.testing.assert_allclose(ta["angle_deg"][:9], 60.0, atol=1e-9)
    np.testing.assert_allclose(ta["t_s"], np.r_[np.arange(1, 10) * 10, 116 + np.arange(8) * 10] * DT, rtol=1e-12)
    # windows 4 frames on one segment and 6 on the next: (8.66, -+1) against (8.66, +-1)
    np.testing.assert_allclose(ta["angle_deg"][9:], 2 * math.degrees(math.atan2(2 * 0.5, 10 * math.cos(math.pi / 6))))


def test_the_noise_floor_skips_pairs_with_a_short_displacement():
    a = np.radians(30.0) * (-1.0) ** np.arange(10)
    u = np.column_stack([np.cos(a), np.sin(a)])
    u[4:6] = 0.0  # standing still for two windows: no direction there
    pos = _polyline(u)  # 2 um per moving window
    ta = turning_angles(_table([pos]))
    # pairs (3, 4), (4, 5), (5, 6) touch a zero displacement; the others turn by 60 deg
    assert len(ta) == 9 - 3
    np.testing.assert_allclose(ta["angle_deg"], 60.0, atol=1e-9)
    assert len(turning_angles(_table([pos]), min_displacement_um=1.9)) == 6
    r = analyze(_table([pos]), what="turning", turn_min_displacement_um=2.1, plots_on=False)
    assert r["n_turn_angles"] == 0 and math.isnan(r["turn_angle_mean_deg"]) and r["turn_min_displacement_um"] == 2.1
    plan = SummaryPlan(TURN_STATS, 10, turn_min_displacement_um=2.1)
    v = plan.evaluate(plan.pieces(_table([pos])))
    assert math.isnan(v["turn_angle_mean_deg"]) and np.all(np.isnan(v["turn_angle_histogram"]))


def _by_hand(tracks, k, floor=0.0):
    """Turning angles loop by loop, with arccos: per track, per run of consecutive frames."""
    out = []
    for _, g in tracks.groupby("particle", sort=False):
        f, x = g["frame"].to_numpy(), g[list(tracks.attrs["dims"])].to_numpy()
        start = 0
        for end in [*np.flatnonzero(np.diff(f) != 1) + 1, len(f)]:
            ends = x[start:end][::k]
            d = np.diff(ends, axis=0)
            for a, b in zip(d[:-1], d[1:]):
                na, nb = np.linalg.norm(a), np.linalg.norm(b)
                if na > floor and nb > floor:
                    out.append(math.degrees(math.acos(max(-1.0, min(1.0, a @ b / (na * nb))))))
            start = end
    return np.array(out)


@pytest.mark.parametrize("dims", [2, 3])
def test_ragged_tracks_with_gaps_against_a_loop(dims):
    rng = np.random.default_rng(dims)
    pos, frames = [], []
    for n in (1, 4, 11, 35, 80, 123):
        f = np.sort(rng.choice(np.arange(n + 3), n, replace=False)) + int(rng.integers(0, 5))
        pos.append(np.cumsum(rng.normal(0, 1.0, (n, dims)), axis=0))
        frames.append(f)
    tr = _table(pos, frames=frames)
    for step, floor in ((0.01, 0.0), (0.03, 0.0), (0.1, 0.0), (0.03, 1.5)):
        k = step_frames(step, DT)
        want = _by_hand(tr, k, floor)
        got = turning_angles(tr, step_s=step, min_displacement_um=floor)["angle_deg"].to_numpy()
        assert len(want) > 5
        np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-9)
        plan = SummaryPlan(TURN_STATS, 10, turn_step_s=step, turn_min_displacement_um=floor)
        np.testing.assert_array_equal(np.concatenate(plan.pieces(tr).turns), got)


@pytest.mark.parametrize("dims", [2, 3])
def test_arrays_and_ragged_pieces_equal_the_table(dims):
    rng = np.random.default_rng(10 + dims)
    T, B = 150, 5
    pos = np.cumsum(rng.normal(0, 0.4, (T, B, dims)), axis=0) + np.linspace(0, 3, T)[:, None, None]
    t = np.arange(T) * DT
    plan = SummaryPlan(TURN_STATS + ("speed_mean_um_s",), 10, turn_step_s=0.04)
    table = _table([pos[:, b] for b in range(B)])
    a, b = plan.pieces_from_arrays(t, pos), plan.pieces(table)
    for x, y in zip(a.turns, b.turns):
        np.testing.assert_array_equal(x, y)
    lengths = np.array([150, 7, 90, 1, 33])  # ragged: the first n_i frames of each track
    lo = np.r_[0, np.cumsum(lengths)[:-1]]
    flat_t = np.concatenate([t[:m] for m in lengths])
    flat_pos = np.concatenate([pos[:m, i] for i, m in enumerate(lengths)])
    rg = plan.pieces_from_ragged(flat_t, flat_pos, lo, lo + lengths)
    tb = plan.pieces(_table([pos[:m, i] for i, m in enumerate(lengths)]))
    assert [len(x) for x in rg.turns] == [len(x) for x in tb.turns] == [36, 0, 21, 0, 7]
    for x, y in zip(rg.turns, tb.turns):
        np.testing.assert_array_equal(x, y)
    va, vb = plan.evaluate(rg), plan.evaluate(tb)
    for s in plan.statistics:
        np.testing.assert_allclose(va[s], vb[s], rtol=1e-12, err_msg=s)


def test_weights_equal_a_resampled_table():
    tr = as_tracks(synthetic.persistent_random_walk(8, 301, DT, 20.0, 0.5, np.random.default_rng(6), dims=2))
    plan = SummaryPlan(TURN_STATS, 10)
    ts = plan.pieces(tr)
    w = np.array([0, 3, 1, 0, 2, 1, 0, 1])
    parts = [tr[tr["particle"] == p].assign(particle=f"{p}_{c}") for p, k in zip(ts.particles, w) for c in range(k)]
    table = as_tracks(pd.concat(parts, ignore_index=True))
    a, b = plan.evaluate(ts, w), plan.evaluate(plan.pieces(table))
    r = analyze(table, what="turning", plots_on=False)
    for s in TURN_STATS:
        np.testing.assert_allclose(a[s], b[s], rtol=1e-12, err_msg=s)
    assert a["turn_angle_mean_deg"] == pytest.approx(r["turn_angle_mean_deg"], rel=1e-12)
    assert a["turn_angle_median_deg"] == r["turn_angle_median_deg"]
    assert not np.allclose(a["turn_angle_mean_deg"], plan.evaluate(ts)["turn_angle_mean_deg"], rtol=1e-6)


# ---------------------------------------------------------------- 2D tracks, the registry, the CLI, errors
@pytest.fixture(scope="module")
def flat():
    tracks, _ = synthetic.reorienting_helical_tracks(6, 8.0, 0.02, np.random.default_rng(3), noise_um=0.02)
    return tracks.drop(columns="z")


def test_two_d_tracks_give_turning_angles_where_tumbles_is_a_named_error(flat):
    with pytest.raises(AnalysisInputError, match=r"^cannot compute tumbles: needs 3D tracks \(x, y, z\)$"):
        analyze(flat, what="tumbles,turning", plots_on=False)
    r = analyze(flat, what="turning", plots_on=False)
    assert r["n_turn_angles"] > 100 and 0 < r["turn_angle_mean_deg"] < 180
    assert r["units"]["turn_angle_mean_deg"] == "deg" and r["units"]["turn_step_s"] == "s"
    assert "turning" in analyze(flat, plots_on=False)["measures"]  # what 2D allows, by default
    assert all(FAST[s] == "turning" for s in TURN_STATS)
    ts = SummaryPlan(TURN_STATS, 10).pieces(flat)
    assert ts.dims == 2
    with pytest.raises(AnalysisInputError, match=r"^statistic 'angle_mode_deg' needs 3D tracks \(x, y, z\)$"):
        SummaryPlan(TURN_STATS + ("angle_mode_deg",), 10).pieces(flat)
    labels = SummaryPlan(TURN_STATS, 10, angle_bins=6).labels()
    assert labels[2:] == [f"turn_angle_histogram[{a}-{a + 30}deg]" for a in range(0, 180, 30)]


OPEN = {
    "simulation": {"duration": 5.0, "dt": 0.001, "record_interval": 0.01, "seed": 1, "record": ["position"]},
    "microswimmers": [{"count": 5, "radius": 1.1, "bacteria": 1}],
}


def _calibration(statistics, options=None):
    return {
        "name": "c",
        "base": OPEN,
        "statistics": list(statistics),
        "parameters": {"microswimmers.0.propulsion.run_force": {"prior": "uniform", "low": 0.1, "high": 0.6}},
        "statistics_options": options or {},
        "targets": {"tracks": {"file": "flat.csv", "bootstrap": 20}},
    }


def test_a_calibration_of_2d_tracks_uses_the_turning_statistics(tmp_path):
    tr = as_tracks(synthetic.persistent_random_walk(8, 401, DT, 20.0, 0.5, np.random.default_rng(2), dims=2))
    tr[["particle", "t", "x", "y"]].to_csv(tmp_path / "flat.csv", index=False)
    stats = ("speed_mean_um_s", *TURN_STATS)
    cal = calibration_from_dict(_calibration(stats, {"angle_bins": 6}), source="cal.toml", folder=tmp_path)
    assert cal.plan.labels()[3:] == [f"turn_angle_histogram[{a}-{a + 30}deg]" for a in range(0, 180, 30)]
    r = analyze(tr, what="turning", plots_on=False)
    assert cal.target_values["turn_angle_mean_deg"] == r["turn_angle_mean_deg"]
    assert np.all(np.isfinite(cal.target)) and np.all(cal.sigma > 0)
    default = _identity(cal)
    cal = calibration_from_dict(_calibration(stats, {"turn_step_s": 0.05}), source="cal.toml", folder=tmp_path)
    assert _identity(cal) != default  # another step is another calibration (the default leaves old ones alone)
    assert (
        cal.target_values["turn_angle_mean_deg"] == analyze(tr, what="turning", turn_step_s=0.05)["turn_angle_mean_deg"]
    )
    with pytest.raises(
        CalibrationError,
        match=r"^cal.toml: statistics_options.turn_step_s: turn_step_s = 0.004 s "
        r"is shorter than half the frame interval \(0.01 s\)",
    ):
        calibration_from_dict(_calibration(stats, {"turn_step_s": 0.004}), source="cal.toml", folder=tmp_path)
    with pytest.raises(CalibrationError, match="turn_min_displacement_um"):
        calibration_from_dict(_calibration(stats, {"turn_min_displacement_um": -1}), source="cal.toml", folder=tmp_path)


def test_the_step_in_frames_and_its_errors():
    assert step_frames(None, DT) == K and DEFAULT_STEP_S == 0.1
    assert step_frames(0.034, DT) == 3 and step_frames(0.006, DT) == 1
    assert step_frames(None, 1.0) == 1  # the default: at least one frame
    with pytest.raises(AnalysisInputError, match=r"turn_step_s = 0.004 s is shorter than half the frame interval"):
        step_frames(0.004, DT)
    for bad in (0.0, -0.1, math.nan, math.inf, "0.1", True):
        with pytest.raises(AnalysisInputError, match="turn_step_s must be a positive number of seconds"):
            step_frames(bad, DT)
    tr = _table([_zigzag(5)])
    with pytest.raises(AnalysisInputError, match="turn_min_displacement_um must be a number >= 0 um"):
        turning_angles(tr, min_displacement_um=-0.1)
    r = analyze(_table([_zigzag(5)], dt=1.0), what="turning", plots_on=False)  # 1 frame/s: the step is a frame
    assert r["turn_step_s"] == 1.0 and r["n_turn_angles"] == 5 * K - 1
    assert analyze(tr, what="turning", turn_step_s=0.034)["turn_step_s"] == pytest.approx(0.03)


def test_cli_turning(tmp_path, flat):
    path = tmp_path / "flat.csv"
    flat.to_csv(path, index=False)
    runner = CliRunner()
    res = runner.invoke(analyze_cli, [str(path), "--what", "turning", "--turn-step", "0.06", "-o", str(tmp_path / "o")])
    assert res.exit_code == 0, res.output
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert summary["measures"] == ["turning"] and summary["turn_step_s"] == pytest.approx(0.06)
    assert summary["units"]["turn_angle_median_deg"] == "deg"
    assert "turn_angles_hist.png" in summary["plots"] and (tmp_path / "o" / "turn_angles_hist.png").is_file()
    table = pd.read_csv(tmp_path / "o" / "turning_angles.csv")
    assert list(table.columns) == ["particle", "t_s", "angle_deg"] and len(table) == summary["n_turn_angles"]
    assert table["angle_deg"].mean() == pytest.approx(summary["turn_angle_mean_deg"], rel=1e-12)
    res = runner.invoke(
        analyze_cli, [str(path), "--what", "turning", "--turn-step", "0.001", "-o", str(tmp_path / "x")]
    )
    assert res.exit_code == 1 and "turn_step_s = 0.001 s is shorter than half the frame interval (0.02 s)" in res.output
    assert not (tmp_path / "x").exists()  # before anything is written
    help_text = runner.invoke(analyze_cli, ["--help"]).output
    assert "--turn-step" in help_text and "--turn-min-displacement" in help_text
