"""The signalling pathway: adaptation, its time constant, the sign of the response, the motor."""

from dataclasses import replace

import numpy as np
import pytest
from conftest import scenario
from scipy.integrate import solve_ivp

from microswim.engine import advance, init
from microswim.model import pathway as pw
from microswim.model.fields import uniform_ligand

STILL = {"count": 1, "run_speed": 0.0, "rotational_diffusion": 0.0, "position": (0.0, 0.0, 0.0)}


def step_response(L0, L1, dt, T, pathway=None):
    """Free cells adapted to L0, then the field jumps to L1 at t = 0; activity every step."""
    sc = scenario(
        simulation={"duration": T, "dt": dt},
        pathway=pathway or {},
        environment={"ligand": {"kind": "uniform", "concentration": L0}},
        free_bacteria=[STILL],
    )
    params, state = init(sc)
    params = replace(params, ligand=uniform_ligand(L1))
    a = []
    for _ in range(int(round(T / dt))):
        advance(params, state, 1)
        a.append(state.free.a[0])
    return sc, np.array(a)


@pytest.mark.parametrize("K_R,K_B", [(0.008, 0.008), (0.012, 0.004)])
def test_adapted_activity(K_R, K_B):
    """Started adapted, the activity stays at K_R/(K_R+K_B); after a step it returns there."""
    a0 = K_R / (K_R + K_B)
    _, a = step_response(0.05, 0.05, 0.05, 20.0, {"K_R": K_R, "K_B": K_B})
    assert a == pytest.approx(np.full_like(a, a0), abs=1e-12)
    _, a = step_response(0.05, 0.06, 0.05, 400.0, {"K_R": K_R, "K_B": K_B})
    assert a[-1] == pytest.approx(a0, abs=1e-4)


def test_adaptation_time_constant():
    """After a small step the activity relaxes with tau = 1/((K_R+K_B) N alpha a0 (1-a0))."""
    sc, a = step_response(0.1, 0.101, 0.01, 120.0)
    p = sc.pathway
    a0 = 0.5
    tau = pw.adaptation_time(p.K_R, p.K_B, p.N, p.alpha, a0)
    assert tau == pytest.approx(1 / (0.016 * 6 * 1.7 * 0.25))
    t = 0.01 * np.arange(1, len(a) + 1)
    d = a0 - a
    fit = np.polyfit(t[d > 0.05 * d[0]], np.log(d[d > 0.05 * d[0]]), 1)
    assert -1 / fit[0] == pytest.approx(tau, rel=0.02)


def test_attractant_lowers_activity_repellent_raises():
    _, a = step_response(0.1, 0.2, 0.01, 0.05)
    assert a[0] < 0.5 - 0.05
    _, a = step_response(0.2, 0.1, 0.01, 0.05)
    assert a[0] > 0.5 + 0.05


def test_euler_converges_to_ode_as_dt_shrinks():
    """Activity after a step against scipy's solution of dm/dt; the error halves with dt (first order)."""
    p = scenario(free_bacteria=[STILL]).pathway
    L0, L1, T = 0.1, 0.3, 30.0
    m0 = pw.adapted_methylation(L0, p.N, p.alpha, p.m0, p.K_i, p.K_a, 0.5)

    def rhs(t, m):
        return pw.methylation_rate(pw.activity(m, L1, p.N, p.alpha, p.m0, p.K_i, p.K_a), p.K_R, p.K_B)

    sol = solve_ivp(rhs, (0, T), [m0], rtol=1e-12, atol=1e-14, dense_output=True)
    errs = []
    for dt in (0.1, 0.05, 0.025, 0.0125):
        _, a = step_response(L0, L1, dt, T)
        t = dt * np.arange(len(a))  # a of step k uses m at the start of the step
        exact = pw.activity(sol.sol(t)[0], L1, p.N, p.alpha, p.m0, p.K_i, p.K_a)
        errs.append(np.abs(a - exact).max())
    ratios = np.array(errs[:-1]) / np.array(errs[1:])
    assert np.all((ratios > 1.8) & (ratios < 2.2)), ratios


def test_tumble_bias_half_at_KD_and_hill_steepness():
    p = scenario(free_bacteria=[STILL]).pathway
    assert pw.tumble_bias(p.K_D, p.g0, p.g1, p.K_D) == pytest.approx(0.5)
    # Hill coefficient d ln(B/(1-B)) / d ln Yp at Yp = K_D: g1/4 = 10 (Cluzel et al. 2000: ~10.3)
    h = 1e-5
    lo, hi = (pw.tumble_bias(p.K_D * np.exp(s), p.g0, p.g1, p.K_D) for s in (-h, h))
    n_hill = (np.log(hi / (1 - hi)) - np.log(lo / (1 - lo))) / (2 * h)
    assert n_hill == pytest.approx(p.g1 / 4, rel=1e-6)
    assert 9 < n_hill < 11
    # and the chosen beta puts the adapted cell at the measured CheY-P and CW bias (REFERENCE.md)
    assert p.beta * 0.5 == pytest.approx(2.59)
    assert pw.tumble_bias(p.beta * 0.5, p.g0, p.g1, p.K_D) == pytest.approx(0.16, abs=0.01)


def test_run_and_tumble_durations_exponential():
    """Constant CheY-P: run and tumble durations are geometric in steps, mean dt/p, CV ~ 1.

    The mean is estimated as time spent in the state over the number of exits (the maximum
    likelihood estimate, free of the bias of keeping only segments complete in the window).
    """
    dt = 0.05
    sc = scenario(
        simulation={"duration": 1.0, "dt": dt, "seed": 7},
        environment={"ligand": {"kind": "uniform", "concentration": 0.05}},
        free_bacteria=[{**STILL, "count": 400}],
    )
    params, state = init(sc)
    n_steps = 8000
    states = np.empty((n_steps, 400), np.int8)
    for k in range(n_steps):
        advance(params, state, 1)
        states[k] = state.free.motor
    p = sc.pathway
    k_plus, k_minus = pw.switching_rates(p.beta * 0.5, p.omega0, p.g0, p.g1, p.K_D)
    for code, rate in ((0, k_minus), (1, k_plus)):
        durations = []
        for col in states.T:
            change = np.flatnonzero(np.diff(col.astype(int)) != 0)
            seg_start, seg_end = change[:-1] + 1, change[1:] + 1  # complete segments only
            durations.append((seg_end - seg_start)[col[seg_start] == code])
        d = np.concatenate(durations) * dt
        mean_want = dt / pw.switch_probability(rate, dt)
        exposure = (states[:-1] == code).sum() * dt
        exits = ((states[:-1] == code) & (states[1:] != code)).sum()
        mean = exposure / exits
        assert abs(mean - mean_want) < 4 * mean_want / np.sqrt(exits), (code, mean, mean_want)
        assert d.std() / d.mean() == pytest.approx(
            np.sqrt(1 - pw.switch_probability(rate, dt)), abs=8 / np.sqrt(len(d))
        )
        assert abs(mean_want * rate - 1) < rate * dt  # the geometric mean is the exponential 1/k to O(k dt)
