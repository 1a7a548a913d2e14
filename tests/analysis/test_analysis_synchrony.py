import numpy as np
import pytest

from microswim.analysis import AnalysisInputError, kinase_synchrony, pairwise_correlation


def test_within_and_between():
    """a = common swimmer signal + own noise, variance ratio 4:1: within-swimmer
    correlation 0.8, between 0; tolerance 4 standard errors of one pair's r."""
    rng = np.random.default_rng(0)
    T, bodies, per = 3000, 6, 5
    body = np.repeat(np.arange(bodies), per)
    common = rng.normal(0, 2.0, (T, bodies))
    a = 0.5 + 0.01 * (common[:, body] + rng.normal(0, 1.0, (T, bodies * per)))
    s = kinase_synchrony(a, body)
    rho = 0.8
    assert abs(s["sync_within"] - rho) < 4 * (1 - rho**2) / np.sqrt(T)
    assert abs(s["sync_between"]) < 4 / np.sqrt(T)
    assert s["n_pairs_within"] == bodies * per * (per - 1) // 2
    assert len(s["per_body"]) == bodies


def test_constant_traces_left_out():
    rng = np.random.default_rng(1)
    a = rng.random((100, 3))
    a[:, 2] = 0.5
    r = pairwise_correlation(a)
    assert np.isnan(r[2]).all() and r[0, 0] == pytest.approx(1.0)
    s = kinase_synchrony(a, np.array([0, 0, 0]))
    assert s["n_constant"] == 1 and s["n_pairs_within"] == 1
    assert np.isnan(s["sync_between"])


def test_bad_shapes_and_transient_cut():
    with pytest.raises(AnalysisInputError, match="do not match"):
        kinase_synchrony(np.zeros((10, 3)), np.array([0, 1]))
    with pytest.raises(AnalysisInputError, match="needs the times"):
        kinase_synchrony(np.zeros((10, 2)), np.array([0, 1]), t_min_s=1.0)
    t = np.arange(200.0)
    a = np.column_stack([np.where(t < 100, t, np.sin(t)), np.where(t < 100, t, np.cos(t))])
    s = kinase_synchrony(a, np.array([0, 0]), t=t, t_min_s=100)
    assert abs(s["sync_within"]) < 0.2  # the shared ramp is cut away
