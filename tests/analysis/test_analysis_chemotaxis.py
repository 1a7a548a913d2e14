import numpy as np
import pandas as pd
import pytest

from microswim.analysis import (
    AnalysisInputError,
    center_of_mass,
    cmc,
    drift_velocity,
    reversal_bias,
    reversal_bias_vs_speed,
    reversal_rates,
    steady_state,
    synthetic,
)


def _points(x, t=0.0):
    return pd.DataFrame({"particle": np.arange(len(x)), "t": t, "x": x, "y": 0.0, "z": 0.0})


def test_cmc_limits_and_uniform():
    rng = np.random.default_rng(0)
    n = 4000
    c = cmc(_points(rng.uniform(0, 500, n)), 0, 500)["cmc"].iloc[0]
    assert abs(c) < 4 / np.sqrt(12 * n)  # 4 standard errors of a uniform mean
    assert cmc(_points(np.full(5, 500.0)), 0, 500)["cmc"].iloc[0] == pytest.approx(0.5)
    assert cmc(_points(np.full(5, 0.0)), 0, 500)["cmc"].iloc[0] == pytest.approx(-0.5)
    with pytest.raises(AnalysisInputError, match="outside the channel"):
        cmc(_points([10.0, 600.0]), 0, 500)
    with pytest.raises(AnalysisInputError, match="must exceed"):
        cmc(_points([10.0]), 5, 5)
    with pytest.raises(AnalysisInputError, match="axis 'w'"):
        cmc(_points([10.0]), 0, 500, axis="w")


def test_drift_and_centre_of_mass():
    tr = synthetic.table(
        [np.column_stack([1.5 * np.arange(20.0) + k, np.zeros(20), np.zeros(20)]) for k in range(3)], 0.5
    )
    com = center_of_mass(tr)
    np.testing.assert_allclose(com["com_um"], 1.0 + 1.5 * np.arange(20.0))
    assert drift_velocity(tr)["drift_um_s"] == pytest.approx(3.0)


def test_steady_state_of_relaxation():
    """y = c (1 - exp(-t/T)) + noise: the window starts after the transient and
    its mean is c within 4 standard errors plus the leftover transient."""
    rng = np.random.default_rng(1)
    T, c, sd = 30.0, 0.2, 0.01
    t = np.arange(0, 300.0, 0.5)
    y = c * (1 - np.exp(-t / T)) + rng.normal(0, sd, len(t))
    st = steady_state(t, y)
    assert T < st.t_start_s < 6 * T
    leftover = c * np.exp(-st.t_start_s / T)
    assert abs(st.value - c) < 4 * st.sem + leftover
    ramp = steady_state(t, 1e-3 * t + rng.normal(0, sd, len(t)))
    assert np.isnan(ramp.t_start_s)
    flat = steady_state(t, rng.normal(0, sd, len(t)))
    assert flat.t_start_s == t[0]
    with pytest.raises(AnalysisInputError):
        steady_state(t[:5], y[:5])


@pytest.mark.parametrize("r_up, r_down", [(0.5, 1.5), (1.0, 1.0)])
def test_reversal_bias_of_telegraph_motion(r_up, r_down):
    """Runs up reverse at r_up, down at r_down: the measured bias is the
    true (r_down - r_up) / (r_down + r_up) within 4 Poisson standard errors."""
    rng = np.random.default_rng(2)
    tr = synthetic.telegraph_tracks(40, 3001, 0.01, 20.0, r_up, r_down, rng)
    rates = reversal_rates(tr, smoothing_s=0.01)
    b = reversal_bias(rates)
    true = (r_down - r_up) / (r_down + r_up)
    assert abs(b["reversal_bias"] - true) < 4 * b["reversal_bias_err"]
    assert b["rate_up_hz"] == pytest.approx(r_up, rel=4 / np.sqrt(b["n_up"]))
    v = rates["mean_speed_um_s"].to_numpy()  # a reversal inside a step shortens its chord
    assert np.all(v <= 20.0 + 1e-9) and np.all(v > 20.0 * (1 - max(r_up, r_down) * 0.01))
    down = reversal_bias(reversal_rates(tr, smoothing_s=0.01, up=-1))
    assert down["reversal_bias"] == pytest.approx(-b["reversal_bias"])
    binned = reversal_bias_vs_speed(rates, bins=2)
    assert binned["n_tracks"].sum() == 40


def test_reversal_of_still_tracks_is_nan():
    tr = synthetic.table([np.zeros((50, 3))], 0.1)
    assert np.isnan(reversal_bias(reversal_rates(tr))["reversal_bias"])
