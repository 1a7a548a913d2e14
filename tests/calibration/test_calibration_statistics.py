"""The calibration statistics are the analysis toolkit's numbers: equal to ``analyze`` on the
same tracks, equal over a resampled multiset and over the same tracks written out, and the
in-memory simulation equals the result file's frames."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from cal_helpers import base, synthetic_tracks

from microswim.analysis import analyze, as_tracks
from microswim.calibration.model import simulate_positions
from microswim.calibration.statistics import SummaryPlan
from microswim.config import scenario_from_dict
from microswim.runner import simulate

SCALARS = (
    "tau_R_s",
    "speed_prw_um_s",
    "diffusion_prw_um2_s",
    "speed_ballistic_um_s",
    "diffusion_um2_s",
    "speed_mean_um_s",
    "speed_median_um_s",
    "speed_std_um_s",
    "helix_radius_um",
    "helix_pitch_um",
    "helix_frequency_hz",
    "angle_mode_deg",
    "angle_mean_deg",
    "reorientation_rate_hz",
    "n_reorientations",
    "n_helix_segments",
    "turn_angle_mean_deg",
    "turn_angle_median_deg",
)
#: the MSD curve and its standard errors agree to rounding (tested below); the fits of them stop at
#: curve_fit's tolerances (ftol = xtol = 1e-8 on the cost and the step), so a rounding-level change of
#: their input moves the fitted values by up to ~1e-5 relative (6e-6 seen for tau_R)
FIT_RTOL = {
    "tau_R_s": 1e-4,
    "speed_prw_um_s": 1e-4,
    "diffusion_prw_um2_s": 1e-4,
    "speed_ballistic_um_s": 1e-4,
    "diffusion_um2_s": 1e-4,
}


@pytest.fixture(scope="module")
def tracks():
    tr = synthetic_tracks(
        {}, **{"microswimmers.0.bacteria": [1, 3], "microswimmers.0.count": 10, "simulation.duration": 8.0}
    )
    rng = np.random.default_rng(3)
    tr[["x", "y", "z"]] += rng.normal(0, 0.02, (len(tr), 3))  # localisation noise
    keep = ~((tr["particle"] == 2) & (tr["t"] > 3.0) & (tr["t"] < 3.2))  # a gap
    return as_tracks(tr[keep].reset_index(drop=True))


def _plan(tr, stats=SCALARS + ("msd", "angle_histogram", "turn_angle_histogram")):
    dt = tr.attrs["frame_interval_s"]
    dur = tr.groupby("particle")["t"].agg(np.ptp).max()
    return SummaryPlan(tuple(stats), int(np.floor(dur / 2 / dt + 1e-9))), dur / 2


def test_equal_to_analyze(tracks):
    plan, max_lag = _plan(tracks)
    v = plan.evaluate(plan.pieces(tracks))
    r = analyze(tracks, what="msd,speed,turning,helix,tumbles", plots_on=False, msd_max_lag_s=max_lag)
    for s in SCALARS:
        assert np.isfinite(v[s]) or s == "diffusion_um2_s", s  # (no lag >= 3 tau_R in 8 s tracks: NaN in both)
        np.testing.assert_allclose(v[s], r[s], rtol=FIT_RTOL.get(s, 1e-12), err_msg=s)
    em = r["tables"]["msd"].set_index("lag")
    k = plan.lag_indices()
    np.testing.assert_allclose(v["msd"], np.log10(em.loc[k, "msd_um2"].to_numpy()), rtol=1e-12)
    lag_s, m, sem = plan.ensemble_msd(plan.pieces(tracks), np.ones(10))  # the fits' input
    np.testing.assert_allclose(lag_s, em["lag_s"].to_numpy(), rtol=1e-12)
    np.testing.assert_allclose(m, em["msd_um2"].to_numpy(), rtol=1e-12)
    np.testing.assert_allclose(sem, em["msd_sem_um2"].to_numpy(), rtol=1e-9)
    ang = np.asarray(r["reorientation_angles_deg"])
    np.testing.assert_allclose(v["angle_histogram"], np.histogram(ang, bins=9, range=(0, 180))[0] / len(ang))
    turns = r["tables"]["turning_angles"]["angle_deg"].to_numpy()  # the gap (particle 2) cuts its pairs
    assert len(turns) == r["n_turn_angles"] > 100
    for s in ("turn_angle_mean_deg", "turn_angle_median_deg"):  # the same angles in the same order
        assert v[s] == r[s], s
    np.testing.assert_array_equal(np.concatenate(plan.pieces(tracks).turns), turns)  # one computation, bit for bit
    hist = np.histogram(turns, bins=9, range=(0, 180))[0] / len(turns)
    np.testing.assert_allclose(v["turn_angle_histogram"], hist, rtol=1e-15)
    assert 0 < hist[1:].sum() < 1  # the helices' chords turn, tumbles more: more than one bin is used


def test_weights_equal_a_resampled_table(tracks):
    """Multiplicities w_i give what the table with each track repeated w_i times gives."""
    plan, _ = _plan(tracks)
    ts = plan.pieces(tracks)
    w = np.bincount(np.random.default_rng(5).integers(0, ts.n, ts.n), minlength=ts.n)
    parts = [
        tracks[tracks["particle"] == p].assign(particle=f"{p}_{c}") for p, k in zip(ts.particles, w) for c in range(k)
    ]
    table = as_tracks(pd.concat(parts, ignore_index=True))
    a, b = plan.evaluate(ts, w), plan.evaluate(plan.pieces(table))
    for s in plan.statistics:
        np.testing.assert_allclose(a[s], b[s], rtol=FIT_RTOL.get(s, 1e-12), err_msg=s)


def test_in_memory_simulation_equals_the_result_file():
    sc = scenario_from_dict(base(**{"microswimmers.0.count": 4, "simulation.duration": 1.0}))
    t, pos = simulate_positions(sc)
    ds = simulate(sc, threads=1)
    assert np.array_equal(t, ds["time"].values)
    assert np.array_equal(pos, ds["position"].transpose("time", "body", ...).values)


def test_arrays_equal_table(tracks):
    sc = scenario_from_dict(base(**{"microswimmers.0.count": 6, "microswimmers.0.bacteria": 2}))
    t, pos = simulate_positions(sc)
    T, B, _ = pos.shape
    table = pd.DataFrame(
        {
            "particle": np.repeat(np.arange(B), T),
            "t": np.tile(t, B),
            **{c: pos[:, :, i].T.ravel() for i, c in enumerate("xyz")},
        }
    )
    plan, _ = _plan(as_tracks(table))
    pa, pb = plan.pieces_from_arrays(t, pos), plan.pieces(table)
    np.testing.assert_allclose(pa.S, pb.S, rtol=1e-10, atol=1e-9 * pb.S.max())  # batched FFT against msd_fft
    np.testing.assert_array_equal(pa.N, pb.N)
    # the array path (segment_pieces) keeps the same helix rows and angles per track as the table path
    assert sum(len(h) for h in pb.helix) > 0 and sum(len(x) for x in pb.angles) > 0
    assert sum(len(x) for x in pb.turns) > 0
    for x, y in zip(pa.helix + pa.angles + pa.turns, pb.helix + pb.angles + pb.turns):
        np.testing.assert_array_equal(x, y)
    np.testing.assert_array_equal(pa.n_events, pb.n_events)
    a, b = plan.evaluate(pa), plan.evaluate(pb)
    for s in plan.statistics:
        np.testing.assert_allclose(a[s], b[s], rtol=FIT_RTOL.get(s, 1e-9), err_msg=s)
