import numpy as np
import pandas as pd
import pytest

from microswim.analysis import (
    AnalysisInputError,
    as_tracks,
    bootstrap_over_tracks,
    ensemble_msd,
    fit_ballistic,
    fit_diffusive,
    fit_persistent_random_walk,
    msd,
    msd_fft,
    msd_naive,
    prw_msd,
    synthetic,
)
from microswim.analysis.msd import blurred, prw_msd_gradient


@pytest.mark.parametrize("seed", range(4))
def test_fft_matches_naive_with_gaps(seed):
    rng = np.random.default_rng(seed)
    m = int(rng.integers(5, 300))
    pos = rng.normal(size=(m, 3)).cumsum(axis=0) + 1e3  # offset: round-off check
    pos[rng.random(m) < 0.3] = np.nan
    a, na = msd_naive(pos)
    b, nb = msd_fft(pos)
    np.testing.assert_array_equal(na, nb)
    np.testing.assert_allclose(b, a, rtol=1e-9, atol=1e-9, equal_nan=True)
    c, _ = msd_fft(pos, max_lag=3)
    np.testing.assert_allclose(c, a[:4], rtol=1e-9, atol=1e-9, equal_nan=True)


def test_still_particles_have_zero_msd():
    rng = np.random.default_rng(1)
    pos = [np.tile(rng.uniform(-100, 100, 3), (50, 1)) for _ in range(3)]
    table = msd(synthetic.table(pos, 0.1))
    assert np.abs(table["msd_um2"]).max() < 1e-9


def test_straight_lines_are_ballistic_even_with_gaps():
    rng = np.random.default_rng(2)
    tr = synthetic.straight_tracks(5, 60, 0.05, 12.0, rng)
    tr = tr.drop(index=rng.choice(len(tr), 60, replace=False))
    em = ensemble_msd(tr)
    np.testing.assert_allclose(em["msd_um2"], (12.0 * em["lag_s"]) ** 2, rtol=1e-9)
    fit = fit_ballistic(em["lag_s"], em["msd_um2"], max_lag_s=1.0)
    assert fit.v == pytest.approx(12.0, rel=1e-9)
    assert fit.n_lags == 20


def test_ensemble_weights_pairs():
    short = synthetic.straight_tracks(1, 3, 1.0, 1.0, np.random.default_rng(3))
    long_ = synthetic.table([np.column_stack([np.arange(5.0) * 2, np.zeros(5), np.zeros(5)])], 1.0, particles=[9])
    em = ensemble_msd(pd.concat([short, long_]))
    # lag 1: 2 pairs with 1 um^2, 4 pairs with 4 um^2
    assert em.loc[0, "msd_um2"] == pytest.approx((2 * 1 + 4 * 4) / 6)
    assert list(em["n_tracks"]) == [2, 2, 1, 1]


def test_fits_exact_curves():
    t = np.linspace(0.1, 10, 50)
    b = fit_ballistic(t, 4.0 * t**2 + 0.3, offset=True)
    assert (b.v, b.c) == pytest.approx((2.0, 0.3), rel=1e-9)
    d = fit_diffusive(t, 6 * 2.5 * t - 1.0, min_lag_s=1.0)
    assert (d.D, d.c) == pytest.approx((2.5, -1.0), rel=1e-9)
    assert d.lag_min_s >= 1.0
    p = fit_persistent_random_walk(t, prw_msd(t, 9.9, 1.26))
    assert (p.v, p.tau, p.D) == pytest.approx((9.9, 1.26, 9.9**2 * 1.26 / 3), rel=1e-7)


def test_too_few_points_give_nan():
    fit = fit_ballistic([0.1], [1.0], offset=True)
    assert np.isnan(fit.v) and fit.n_lags == 1


def test_one_point_tracks_only_raise():
    df = pd.DataFrame({"particle": [0, 1], "t": [0.0, 0.0], "x": [0, 1], "y": [0, 0], "z": [0, 0]})
    with pytest.raises(AnalysisInputError, match="two or more points"):
        msd(df)


def test_persistent_random_walk_recovers_tau_v_D():
    """Run-and-tumble with uniform new directions: exact PRW with tau = 1 s.

    Tolerance: 4 bootstrap standard errors (resampling tracks); the test also
    demands that the data pin tau to better than 10 %.
    """
    rng = np.random.default_rng(4)
    v, tau = 10.0, 1.0
    tr = synthetic.persistent_random_walk(120, 601, 0.05, v, tau, rng)
    table = msd(tr, max_lag_s=8.0)
    em = ensemble_msd(table)
    fit = fit_persistent_random_walk(em["lag_s"], em["msd_um2"])
    boot = bootstrap_over_tracks(table, fit_persistent_random_walk, n_boot=60, rng=rng)
    sd = boot.std()
    assert sd["tau"] < 0.1 * tau
    assert abs(fit.tau - tau) < 4 * sd["tau"]
    assert abs(fit.v - v) < 4 * sd["v"]
    assert abs(fit.D - v * v * tau / 3) < 4 * sd["D"]
    # the ballistic regime: lags below tau/3 (bias of v^2 t^2 there is below 6 %)
    bal = fit_ballistic(em["lag_s"], em["msd_um2"], max_lag_s=tau / 3)
    assert bal.v == pytest.approx(v, rel=0.06)


def test_msd_units():
    tr = synthetic.straight_tracks(2, 10, 1.0, 1.0, np.random.default_rng(5))
    a = msd(tr)
    b = msd(tr.assign(x=tr.x * 1e3, y=tr.y * 1e3, z=tr.z * 1e3, t=tr.t * 1e3), length_unit="nm", time_unit="ms")
    np.testing.assert_allclose(a["msd_um2"], b["msd_um2"], rtol=1e-12)
    np.testing.assert_allclose(a["lag_s"], b["lag_s"], rtol=1e-12)
    assert as_tracks(tr).attrs["dims"] == ("x", "y", "z")


def test_analyze_reports_bootstrap_errors_that_match_the_scatter_of_independent_ensembles():
    """The lags of a track are correlated, so curve_fit's errors on the ensemble MSD are far too
    small; analyze() reports the spread of refits over resampled tracks instead. Checked against
    the scatter of the estimates over 12 independent ensembles of 30 PRW tracks: the ratio of the
    two standard deviations must lie within what 12 samples allow (chi-square, ~0.6-1.6)."""
    from microswim.analysis import analyze

    rng = np.random.default_rng(11)
    v, tau = 10.0, 1.0
    taus, errs = [], []
    for _ in range(12):
        tr = synthetic.persistent_random_walk(30, 301, 0.05, v, tau, rng)
        r = analyze(tr, what="msd", msd_max_lag_s=6.0)
        taus.append(r["tau_R_s"])
        errs.append(r["tau_R_err_s"])
        assert r["msd_errors"].startswith("bootstrap over 30 tracks")
    ratio = np.std(taus, ddof=1) / np.mean(errs)
    assert 0.55 < ratio < 1.7, (ratio, taus, errs)
    few = analyze(synthetic.persistent_random_walk(3, 301, 0.05, v, tau, rng), what="msd", msd_max_lag_s=6.0)
    assert few["msd_errors"].startswith("curve_fit covariance (3 tracks")


def test_prw_gradient_is_the_derivative():
    t = np.geomspace(0.01, 30.0, 40)
    v, tau, h = 11.0, 1.7, 1e-6
    dv, dtau = prw_msd_gradient(t, v, tau)
    num_v = (prw_msd(t, v + h, tau) - prw_msd(t, v - h, tau)) / (2 * h)
    num_tau = (prw_msd(t, v, tau + h) - prw_msd(t, v, tau - h)) / (2 * h)
    np.testing.assert_allclose(dv, num_v, rtol=1e-7)
    np.testing.assert_allclose(dtau, num_tau, rtol=1e-5, atol=1e-9 * np.abs(num_tau).max())


@pytest.mark.parametrize("noise", [None, (0.09, 0.01)])
def test_prw_fit_from_a_start_finds_the_default_fit(noise):
    """The bootstrap's warm start (Levenberg-Marquardt, analytic Jacobian) reaches the minimum the
    bounded default reaches, to its tolerance, on a noisy curve."""
    rng = np.random.default_rng(4)
    t = np.arange(1, 1500) * 0.01
    kw = {} if noise is None else {"offset_um2": noise[0], "exposure_s": noise[1]}
    base = prw_msd(t, 9.0, 1.4) if noise is None else blurred(lambda s: prw_msd(s, 9.0, 1.4), t, noise[1])
    y = base * (1 + 0.02 * rng.standard_normal(len(t))) + (0.0 if noise is None else noise[0])
    sig = 0.02 * base
    ref = fit_persistent_random_walk(t, y, sigma=sig, **kw)
    warm = fit_persistent_random_walk(t, y, sigma=sig, start=(8.0, 1.2), **kw)
    assert (warm.v, warm.tau) == pytest.approx((ref.v, ref.tau), rel=1e-5)
    assert (warm.v_err, warm.tau_err) == pytest.approx((ref.v_err, ref.tau_err), rel=1e-3)


def test_linear_fits_are_the_curve_fit_minimum():
    """The closed-form ballistic and diffusive fits equal scipy's curve_fit (the estimator they
    replaced), values and standard errors."""
    from scipy import optimize

    rng = np.random.default_rng(5)
    t = np.linspace(0.01, 1.0, 60)
    sig = 0.05 + 0.1 * t
    y = 16.0 * t * t + 0.3 + sig * rng.standard_normal(len(t))
    b = fit_ballistic(t, y, offset=True, sigma=sig)
    p, cov = optimize.curve_fit(lambda x, v, c: v * v * x * x + c, t, y, p0=[3.0, 0.0], sigma=sig)
    assert (b.v, b.c) == pytest.approx((abs(p[0]), p[1]), rel=1e-7)
    assert (b.v_err, b.c_err) == pytest.approx(tuple(np.sqrt(np.diag(cov))), rel=1e-6)
    k = fit_ballistic(t, y, offset_um2=0.3, sigma=sig)
    p, cov = optimize.curve_fit(lambda x, v: v * v * x * x, t, y - 0.3, p0=[3.0], sigma=sig)
    assert (k.v, k.v_err) == pytest.approx((abs(p[0]), np.sqrt(cov[0, 0])), rel=1e-6)
    d = fit_diffusive(t, y, sigma=sig, dims=2)
    p, cov = optimize.curve_fit(lambda x, a, c: a * x + c, t, y, sigma=sig)
    assert (d.D, d.D_err) == pytest.approx((p[0] / 4, np.sqrt(cov[0, 0]) / 4), rel=1e-7)
