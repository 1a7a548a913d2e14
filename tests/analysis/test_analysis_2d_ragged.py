"""2D tracks get the statistics 2D allows (MSD fits with d = 2, speeds), in ``analyze`` and in
the calibration statistics alike; ragged tracks (different lengths, start frames, gaps) give the
ensemble MSD that pools every displacement pair of every track (computed here by brute force).

The named errors for what 2D tracks cannot give (helices, the reorientation angles between
helices) are tested in test_analysis_measures.py (analyze, the CLI and calibrations)."""

from __future__ import annotations

from collections import defaultdict

import numpy as np
import pandas as pd
import pytest

from microswim.analysis import analyze, as_tracks, ensemble_msd, fit_diffusive, fit_persistent_random_walk, synthetic
from microswim.calibration.statistics import SummaryPlan

V, TAU, DT = 10.0, 0.5, 0.05  # um/s, s, s
MSD_KEYS = ("tau_R_s", "speed_prw_um_s", "diffusion_prw_um2_s", "speed_ballistic_um_s", "diffusion_um2_s")
SPEED_KEYS = ("speed_mean_um_s", "speed_median_um_s", "speed_std_um_s")


@pytest.fixture(scope="module")
def flat():
    """A 2D run-and-tumble walk: D = v^2 tau / 2 = 25 um^2/s (it would be 16.7 with d = 3)."""
    return as_tracks(synthetic.persistent_random_walk(30, 401, DT, V, TAU, np.random.default_rng(4), dims=2))


@pytest.fixture(scope="module")
def flat_summary(flat):
    return analyze(flat, what="msd,speed", plots_on=False)


def test_two_d_msd_fits_use_d_2(flat, flat_summary):
    r = flat_summary
    assert flat.attrs["dims"] == ("x", "y")
    d_true = V**2 * TAU / 2
    assert r["diffusion_prw_um2_s"] == pytest.approx(d_true, rel=0.2)
    assert r["diffusion_um2_s"] == pytest.approx(d_true, rel=0.2)
    assert r["tau_R_s"] == pytest.approx(TAU, rel=0.2) and r["speed_prw_um_s"] == pytest.approx(V, rel=0.05)
    em = r["tables"]["msd"]
    sig = em["msd_sem_um2"].to_numpy()
    for dims, same in ((2, True), (3, False)):  # the summary's D is the d = 2 fit of its own MSD table
        prw = fit_persistent_random_walk(em["lag_s"], em["msd_um2"], dims=dims, sigma=sig)
        dif = fit_diffusive(em["lag_s"], em["msd_um2"], min_lag_s=3 * r["tau_R_s"], dims=dims, sigma=sig)
        assert bool(np.isclose(prw.D, r["diffusion_prw_um2_s"], rtol=1e-9)) is same
        assert bool(np.isclose(dif.D, r["diffusion_um2_s"], rtol=1e-9)) is same


def test_two_d_speeds(flat_summary):
    # most frames hold no tumble, and then the chord is v dt exactly
    assert flat_summary["speed_median_um_s"] == pytest.approx(V, rel=1e-9)
    assert V * 0.9 < flat_summary["speed_mean_um_s"] < V


def test_two_d_calibration_statistics_equal_analyze(flat, flat_summary):
    dur = flat.groupby("particle")["t"].agg(np.ptp).max()
    plan = SummaryPlan(MSD_KEYS + SPEED_KEYS + ("msd",), int(np.floor(dur / 2 / DT + 1e-9)))
    ts = plan.pieces(flat)
    assert ts.dims == 2
    v = plan.evaluate(ts)
    for s in MSD_KEYS + SPEED_KEYS:
        np.testing.assert_allclose(v[s], flat_summary[s], rtol=1e-4 if s in MSD_KEYS else 1e-12, err_msg=s)


def _ragged(dims, rng):
    """Tracks of 1, 3, 5, 17 and 40 frames at different start frames, two with gaps."""
    parts = []
    for p, (start, n) in enumerate([(0, 40), (3, 17), (10, 5), (2, 3), (7, 1)]):
        frame = start + np.arange(n)
        pos = np.cumsum(rng.normal(0, 1.0, (n, dims)), axis=0) + rng.uniform(-5, 5, dims)
        keep = np.ones(n, bool)
        if p == 0:
            keep[[6, 7, 20]] = False
        if p == 1:
            keep[4] = False
        parts.append((p, frame[keep], pos[keep]))
    rows = [(p, f * DT, *x) for p, fr, pos in parts for f, x in zip(fr, pos)]
    tr = pd.DataFrame(rows, columns=["particle", "t", *"xyz"[:dims]])
    return tr.sample(frac=1.0, random_state=1), parts  # shuffled rows: sorted by as_tracks


def _brute_force(parts):
    """lag (frames) -> (sum of |r_j - r_i|^2 over every pair of every track, number of pairs)."""
    acc = defaultdict(lambda: [0.0, 0])
    for _, frame, pos in parts:
        for i in range(len(frame)):
            for j in range(i + 1, len(frame)):
                a = acc[int(frame[j] - frame[i])]
                a[0] += float(np.sum((pos[j] - pos[i]) ** 2))
                a[1] += 1
    return dict(sorted(acc.items()))


@pytest.mark.parametrize("dims", [2, 3])
def test_ragged_ensemble_msd_pools_every_pair(dims):
    tr, parts = _ragged(dims, np.random.default_rng(dims))
    want = _brute_force(parts)
    lags = np.array(list(want))
    msd = np.array([s / n for s, n in want.values()])
    pairs = np.array([n for _, n in want.values()])

    em = ensemble_msd(tr).set_index("lag")
    np.testing.assert_array_equal(em.index.to_numpy(), lags)
    np.testing.assert_allclose(em["msd_um2"].to_numpy(), msd, rtol=1e-10)
    np.testing.assert_array_equal(em["n_pairs"].to_numpy(), pairs)
    np.testing.assert_allclose(em["lag_s"].to_numpy(), lags * DT, rtol=1e-12)

    r = analyze(tr, what="msd", plots_on=False, msd_max_lag_s=lags.max() * DT)  # the table analyze fits
    np.testing.assert_allclose(r["tables"]["msd"]["msd_um2"].to_numpy(), msd, rtol=1e-10)
    assert r["n_tracks"] == 5

    plan = SummaryPlan(("msd",), int(lags.max()))  # the calibration's pooled sums over a multiset
    ts = plan.pieces(tr)
    lag_s, m, _ = plan.ensemble_msd(ts, np.ones(ts.n))
    np.testing.assert_allclose(lag_s, lags * DT, rtol=1e-12)
    np.testing.assert_allclose(m, msd, rtol=1e-10)
    w = np.array([2.0, 0.0, 1.0, 3.0, 1.0])  # a resample: track 0 twice, track 1 left out, ...
    acc = defaultdict(lambda: [0.0, 0.0])
    for wi, part in zip(w, parts):
        for k, (s, n) in _brute_force([part]).items():
            acc[k][0] += wi * s
            acc[k][1] += wi * n
    lag_s, m, _ = plan.ensemble_msd(ts, w)
    want_w = {k: s / n for k, (s, n) in sorted(acc.items()) if n > 0}
    np.testing.assert_allclose(lag_s, np.array(list(want_w)) * DT, rtol=1e-12)
    np.testing.assert_allclose(m, list(want_w.values()), rtol=1e-10)
