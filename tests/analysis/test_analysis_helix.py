import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from microswim.analysis import (
    AnalysisInputError,
    estimate_period,
    fit_helix,
    helices,
    infer_propulsion,
    propulsion_kinematics,
    synthetic,
)
from microswim.model import helix_kinematics


@pytest.mark.parametrize("handedness", [1, -1])
@pytest.mark.parametrize(
    "radius, pitch, freq, dt", [(1.0, 6.0, 2.0, 0.02), (0.3, 3.5, 3.7, 0.08), (2.0, 0.5, 0.5, 0.3)]
)
def test_exact_helix(radius, pitch, freq, dt, handedness):
    rng = np.random.default_rng(0)
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    t = 3.0 + np.arange(80) * dt
    pos = synthetic.helix_positions(
        t, radius, pitch, freq, axis=axis, handedness=handedness, phase=1.0, origin=(5, -3, 2)
    )
    fit = fit_helix(t, pos)
    assert fit.radius_um == pytest.approx(radius, rel=1e-9)
    assert fit.pitch_um == pytest.approx(pitch, rel=1e-9)
    assert fit.frequency_hz == pytest.approx(freq, rel=1e-9)
    assert fit.handedness == handedness
    assert fit.axis @ axis == pytest.approx(1.0, abs=1e-12)
    assert fit.speed_um_s == pytest.approx(np.hypot(pitch * freq, 2 * np.pi * freq * radius))
    assert fit.rms_um < 1e-9


def test_circle_and_line():
    t = np.arange(40) * 0.05
    circle = synthetic.helix_positions(t, 1.5, 0.0, 1.0)
    fit = fit_helix(t, circle)
    assert fit.radius_um == pytest.approx(1.5, rel=1e-9) and fit.handedness == 0
    assert fit.pitch_um == pytest.approx(0.0, abs=1e-9)
    line = np.outer(t, [3.0, 4.0, 0.0])
    fit = fit_helix(t, line)
    assert fit.radius_um == 0 and fit.speed_um_s == pytest.approx(5.0)
    with pytest.raises(AnalysisInputError, match="at least 4"):
        fit_helix(t[:3], line[:3])


def test_noisy_helix_within_noise_bound():
    """Positional noise sigma on N points: radius error ~ sigma / sqrt(N)."""
    rng = np.random.default_rng(1)
    t = np.arange(400) * 0.02
    sigma = 0.05
    pos = synthetic.helix_positions(t, 1.0, 6.0, 2.0, axis=(1, 1, 0)) + rng.normal(0, sigma, (400, 3))
    fit = fit_helix(t, pos)
    tol = 5 * sigma / np.sqrt(len(t))
    assert abs(fit.radius_um - 1.0) < tol * 2
    assert abs(fit.frequency_hz - 2.0) < 0.01
    assert abs(fit.pitch_um - 6.0) < 0.05
    assert estimate_period(t, pos) == pytest.approx(0.5, abs=0.02 + 1e-9)


def test_table1_forward_model():
    """MODEL.md section 1: paper's Table 1 run values on a 1.1 um bead."""
    R, eta, f, tau = 1.1, 1e-3, 0.3, 0.7
    kin = propulsion_kinematics(f, tau, R, eta, [R, 0, 0], [0, 1, 0])
    assert kin["speed_um_s"] == pytest.approx(f / (6 * np.pi * eta * R))
    T = np.hypot(tau, R * f)
    assert kin["omega_rad_s"] == pytest.approx(T / (8 * np.pi * eta * R**3))
    assert kin["handedness"] == 1
    no_torque = propulsion_kinematics(f, 0.0, R, eta, [R, 0, 0], [0, 1, 0])
    assert no_torque["pitch_um"] == pytest.approx(0.0, abs=1e-12)  # a circle


def test_propulsion_model_is_the_model_packages_on_the_stokes_mobilities():
    """The forward and inverse model live in microswim.model.helix_kinematics (re-exported by
    microswim.analysis) and give the closed forms v = F / (6 pi eta R), omega = T / (8 pi eta R^3)
    to rounding."""
    assert propulsion_kinematics is helix_kinematics.propulsion_kinematics
    assert infer_propulsion is helix_kinematics.infer_propulsion
    R, eta, f, tau = 1.1, 1e-3, 0.3, 0.7
    r, e = np.array([0.0, R, 0.0]), np.array([0.6, 0.0, 0.8])
    kin = propulsion_kinematics(f, tau, R, eta, r, e)
    np.testing.assert_allclose(kin["v"], f * e / (6 * np.pi * eta * R), rtol=1e-15)
    np.testing.assert_allclose(kin["omega"], (tau * e + np.cross(r, f * e)) / (8 * np.pi * eta * R**3), rtol=1e-15)
    est = infer_propulsion(kin["speed_um_s"], kin["omega_rad_s"], R, eta, handedness=kin["handedness"])
    T = 8 * np.pi * eta * R**3 * kin["omega_rad_s"]
    assert est.force_pN == pytest.approx(6 * np.pi * eta * R * kin["speed_um_s"], rel=1e-15)
    assert est.total_torque_pN_um == pytest.approx(T, rel=1e-15)
    assert est.force_pN == pytest.approx(f, rel=1e-12) and est.torque_pN_um == pytest.approx(tau, rel=1e-12)
    assert est.pitch_predicted_um == pytest.approx(kin["pitch_um"], rel=1e-12)


@pytest.mark.parametrize("tau", [0.7, -0.7, 0.2])
def test_recover_force_and_torque(tau):
    """Forward: exact path of a bead with constant body-frame F, T; inverse:
    fit the helix, infer f and tau."""
    R, eta, f = 1.1, 1e-3, 0.3
    t = np.arange(300) * 0.01
    rng = np.random.default_rng(2)
    pos, kin = synthetic.propelled_helix_track(t, f, tau, R, eta, rotation=Rotation.random(random_state=rng))
    fit = fit_helix(t, pos)
    assert fit.radius_um == pytest.approx(kin["radius_um"], rel=1e-8)
    assert fit.pitch_um == pytest.approx(kin["pitch_um"], rel=1e-8)
    est = infer_propulsion(fit.speed_um_s, fit.omega_rad_s, R, eta, handedness=fit.handedness)
    assert est.force_pN == pytest.approx(f, rel=1e-8)
    assert est.torque_pN_um == pytest.approx(tau, rel=1e-7)
    assert est.pitch_predicted_um == pytest.approx(fit.pitch_um, rel=1e-7)
    assert fit.omega_rad_s * (t[-1] - t[0]) > 2 * np.pi  # more than a turn


def test_helices_table_single_segment():
    t = np.arange(500) * 0.02
    pos = synthetic.helix_positions(t, 1.0, 6.0, 2.0)
    segs = helices(synthetic.table([pos], 0.02))
    assert len(segs) == 1
    assert segs["radius_um"].iloc[0] == pytest.approx(1.0, rel=1e-9)
    with pytest.raises(AnalysisInputError, match="3D"):
        helices(synthetic.table([pos[:, :2]], 0.02))


def test_a_segment_at_rest_has_no_axis_and_no_warning():
    import warnings

    t = np.arange(10) * 0.01
    pos = np.tile([1.0, 2.0, 3.0], (10, 1))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fit = fit_helix(t, pos)
    assert np.isnan(fit.axis).all() and fit.speed_um_s == 0.0 and fit.radius_um == 0.0
