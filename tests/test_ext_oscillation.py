"""Ornstein-Uhlenbeck oscillation (extension): stationary variance, correlation time, numba = NumPy,
white noise unchanged, config errors."""

import math

import numpy as np
import pytest
from conftest import scenario
from test_engine import states_equal

from microswim.config import ScenarioError
from microswim.engine import advance, init

TAU = 0.05  # s


def ou_scenario(tau=TAU, dt=0.002, count=400, seed=5, **extra):
    prop = {"oscillation_correlation_time": tau, "force_oscillation": 0.3, "torque_oscillation": 0.2}
    return scenario(
        simulation={"duration": 1.0, "dt": dt, "seed": seed},
        microswimmers=[{"count": count, "radius": 1.1, "bacteria": 5, "propulsion": prop, **extra}],
    )


def test_stationary_variance_and_autocorrelation_match_the_ou_process():
    """z(t) of every cell: variance 1 at all times (started stationary), <z(t) z(t+s)> = exp(-s/tau_c)."""
    params, st = init(ou_scenario())
    z0 = st.options["oscillation"].osc.copy()
    n = z0.size  # 400 beads x 5 cells x 4 components = 8000 samples
    se_var = math.sqrt(2.0 / n)
    assert abs(z0.var() - 1.0) < 5 * se_var
    step_done = 0
    for lag in (0.5 * TAU, TAU, 2 * TAU, 4 * TAU):
        k = int(round(lag / params.dt))
        advance(params, st, k - step_done)
        step_done = k
        z = st.options["oscillation"].osc
        assert abs(z.var() - 1.0) < 5 * se_var, lag
        rho = np.mean(z0 * z)
        target = math.exp(-lag / TAU)
        se = math.sqrt((1 + target**2) / n)
        assert abs(rho - target) < 5 * se, (lag, rho, target)


def test_correlation_does_not_depend_on_dt():
    """The exact OU update: the correlation at a fixed lag is the same for dt = 1 ms and 5 ms."""
    out = []
    for dt in (0.001, 0.005):
        params, st = init(ou_scenario(dt=dt, seed=9))
        z0 = st.options["oscillation"].osc.copy()
        advance(params, st, int(round(0.04 / dt)))
        out.append(np.mean(z0 * st.options["oscillation"].osc))
    target = math.exp(-0.04 / TAU)
    for r in out:
        assert abs(r - target) < 5 * math.sqrt((1 + target**2) / 8000)


def test_numba_matches_numpy_with_ou_and_white_noise_groups():
    prop = {"oscillation_correlation_time": 0.03}
    sc = scenario(
        simulation={"duration": 1.0, "dt": 0.002, "seed": 8},
        environment={"ligand": {"kind": "linear", "gradient": 2.0, "low": 0.05}},
        microswimmers=[
            {"count": 30, "radius": 1.5, "bacteria": [1, 6], "propulsion": prop},
            {"count": 10, "radius": 1.1, "bacteria": 2},
        ],
    )
    params, a = init(sc)
    b = a.copy()
    for _ in range(4):
        advance(params, a, 50, "numba")
    advance(params, b, 200, "numpy")
    states_equal(a, b, atol=1e-9)
    np.testing.assert_allclose(a.options["oscillation"].osc, b.options["oscillation"].osc, atol=1e-9, rtol=0)


def test_the_ou_force_wobble_moves_the_bead():
    """The OU state is what the force uses: with a long correlation time the bead velocity's angle to
    the nominal cell axis is set by the frozen z, the same in consecutive steps."""
    sc = scenario(
        simulation={"duration": 1.0, "dt": 1e-5, "seed": 2},
        microswimmers=[
            {
                "count": 1,
                "radius": 1.1,
                "bacteria": 1,
                "orientation": "identity",
                "initial_motor": "run",
                "strain": "smooth",
                "propulsion": {
                    "oscillation_correlation_time": 1e6,
                    "force_oscillation": 0.5,
                    "torque_oscillation": 0.0,
                    "run_torque": 0.0,
                },
            }
        ],
    )
    params, st = init(sc)
    sw = st.swimmers
    z1, z2 = st.options["oscillation"].osc[0, 0], st.options["oscillation"].osc[0, 1]
    s = 0.5 * math.sqrt(0.5)
    d = sw.e[0] + s * (z1 * sw.u[0] + z2 * sw.w[0])
    d /= np.linalg.norm(d)
    p0 = sw.pos[0].copy()
    advance(params, st, 1)
    v = (sw.pos[0] - p0) / params.dt
    # the bead turns by ~1e-4 rad (r x f) during the step: v within 5e-4 rad of the wobbled force, far from e
    assert np.dot(v / np.linalg.norm(v), d) > 1 - 1.25e-7
    assert np.dot(v / np.linalg.norm(v), sw.e[0]) < 1 - 1e-3
    assert abs(np.linalg.norm(v) - 0.3 * sw.mu_t[0]) < 1e-3 * 0.3 * sw.mu_t[0]


def test_white_noise_default_has_no_ou_state_and_writes_no_field():
    sc = scenario(microswimmers=[{"count": 3}])
    params, st = init(sc)
    assert not st.options["oscillation"].rho.any() and not st.options["oscillation"].osc.any()
    assert "oscillation_correlation_time" not in sc.to_toml()


def test_bad_correlation_time_is_an_error():
    with pytest.raises(ScenarioError, match="oscillation_correlation_time"):
        ou_scenario(tau=0.0)


def test_resume_with_ou_state_equals_uninterrupted(tmp_path, monkeypatch):
    """The OU state is checkpointed: an interrupted and resumed run is bit-identical to a whole one."""
    from test_io_cli import assert_resume_equals_whole

    sc = scenario(
        simulation={"duration": 1.0, "dt": 0.002, "record_interval": 0.1, "seed": 3},
        microswimmers=[{"count": 4, "bacteria": 2, "propulsion": {"oscillation_correlation_time": 0.05}}],
    )
    assert_resume_equals_whole(sc, tmp_path, monkeypatch)
