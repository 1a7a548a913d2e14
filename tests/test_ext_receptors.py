"""Receptor clusters (extension): Tar (N = 6), Tsr (N = 13), a Tar/Tsr mixture, the K_i/K_a shift.
Adapted activity, adaptation time, dose-response midpoint against closed forms; numba = NumPy; errors."""

import math

import numpy as np
import pytest
from conftest import scenario
from test_engine import states_equal

from microswim.config import ScenarioError
from microswim.engine import advance, init
from microswim.model.pathway import activity_from_energy, adaptation_time, mixed_energy

KI, KA = 0.0182, 3.0


def midpoint(N, K_i, K_a):
    """L at which a cell adapted at L = 0 (a0 = 1/2) responds with a = a0/2: (1 + L/K_i)/(1 + L/K_a) = 3^(1/N)."""
    c = 3.0 ** (1.0 / N)
    return (c - 1.0) / (1.0 / K_i - c / K_a)


def step_response(pathway, L, n_cells=40, dt=0.001):
    """Free smooth cells adapted at L = 0, a step to L at t = dt: the activity in the first step after it,
    and the state (params, st) to follow the adaptation."""
    sc = scenario(
        simulation={"duration": 1.0, "dt": dt, "seed": 1},
        pathway=pathway,
        environment={"ligand": {"kind": "step", "before": 0.0, "after": L, "time": dt}},
        free_bacteria=[{"count": n_cells, "strain": "smooth"}],
    )
    params, st = init(sc)
    advance(params, st, 2)
    return params, st


@pytest.mark.parametrize(
    "pathway, N, K_i, K_a",
    [
        ({}, 6.0, KI, KA),
        ({"receptors": "tsr", "tsr_K_i": 0.006, "tsr_K_a": 0.4}, 13.0, 0.006, 0.4),
        ({"K_shift": 2.5}, 6.0, 2.5 * KI, 2.5 * KA),
        ({"receptors": "tsr", "tsr_K_i": 0.006, "tsr_K_a": 0.4, "K_shift": 0.3}, 13.0, 0.0018, 0.12),
    ],
)
def test_dose_response_midpoint_moves_with_N_and_the_K_shift(pathway, N, K_i, K_a):
    L_half = midpoint(N, K_i, K_a)
    _, st = step_response(pathway, L_half)
    # one step of methylation (dt 1 ms) moves a by < 1e-4
    np.testing.assert_allclose(st.free.a, 0.25, atol=2e-4)
    # and the response is steeper for the bigger cluster: a at twice the midpoint
    _, st2 = step_response(pathway, 2 * L_half)
    want = activity_from_energy(0.0, math.log((1 + 2 * L_half / K_i) / (1 + 2 * L_half / K_a)), N, 1.7, 0.0)
    np.testing.assert_allclose(st2.free.a, want, atol=2e-4)


def test_midpoints_of_tar_and_tsr_and_the_shift():
    """The closed forms themselves: Tsr (N = 13) responds at 0.44 x Tar's L (same K), the shift scales L."""
    assert midpoint(13, KI, KA) / midpoint(6, KI, KA) == pytest.approx(
        (3 ** (1 / 13) - 1) / (3 ** (1 / 6) - 1), rel=1e-3
    )
    assert midpoint(6, 2 * KI, 2 * KA) == pytest.approx(2 * midpoint(6, KI, KA), rel=1e-12)


def test_mixture_energy_and_dose_response():
    """N Tar + tsr_N Tsr: N_tot F = N f_Tar + tsr_N f_Tsr. With a Tsr that binds (K' = 0.05, 5 mM) the midpoint solves
    N ln r_Tar(L) + tsr_N ln r_Tsr(L) = ln 3 (bisection on the closed form)."""
    N, Ns, Ki2, Ka2 = 6.0, 13.0, 0.05, 5.0

    def f(L):
        return N * math.log((1 + L / KI) / (1 + L / KA)) + Ns * math.log((1 + L / Ki2) / (1 + L / Ka2)) - math.log(3.0)

    lo, hi = 1e-9, 1.0
    for _ in range(200):
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if f(mid) < 0 else (lo, mid)
    pathway = {"receptors": "mixture", "tsr_K_i": Ki2, "tsr_K_a": Ka2}
    _, st = step_response(pathway, lo)
    np.testing.assert_allclose(st.free.a, 0.25, atol=2e-4)
    # the energy function itself, against the two-species sum
    L = 0.013
    assert (N + Ns) * mixed_energy(L, KI, KA, Ns / (N + Ns), Ki2, Ka2) == pytest.approx(f(L) + math.log(3.0), rel=1e-12)
    # a Tsr that does not bind aspartate (the default K') leaves the Tar dose response: same midpoint as Tar alone
    _, st = step_response({"receptors": "mixture"}, midpoint(6, KI, KA))
    np.testing.assert_allclose(st.free.a, 0.25, atol=3e-4)


@pytest.mark.parametrize("pathway, N_tot", [({}, 6.0), ({"receptors": "tsr"}, 13.0), ({"receptors": "mixture"}, 19.0)])
def test_adapted_activity_and_adaptation_time(pathway, N_tot):
    """After a small step the activity relaxes back to a0 = 1/2 as exp(-t/tau),
    tau = 1/((K_R+K_B) N_tot alpha a0 (1-a0));
    (for Tsr the default K' barely sense aspartate, so the step is in serine-like units: tsr_K_i = K_i here)."""
    if pathway.get("receptors") == "tsr":
        pathway = {**pathway, "tsr_K_i": KI, "tsr_K_a": KA}
    dt = 0.01
    params, st = step_response(pathway, 0.001, dt=dt)
    tau = adaptation_time(0.008, 0.008, N_tot, 1.7, 0.5)
    d0 = st.free.a.mean() - 0.5
    assert d0 < -0.01
    advance(params, st, int(round(tau / dt)))
    d1 = st.free.a.mean() - 0.5
    assert d1 / d0 == pytest.approx(math.exp(-1.0), abs=0.03)
    advance(params, st, int(round(8 * tau / dt)))
    assert abs(st.free.a.mean() - 0.5) < 2e-3


@pytest.mark.parametrize("receptors", ["mixture", "tsr"])
def test_numba_matches_numpy_with_receptor_clusters(receptors):
    pathway = {"receptors": receptors, "tsr_K_i": 0.05, "tsr_K_a": 5.0, "K_shift": 1.3}
    for ligand in (
        {"kind": "linear", "gradient": 5.0, "low": 0.01},
        {"kind": "uniform", "concentration": 0.05},
        {"kind": "gaussian", "peak": 0.5, "center": [20.0, 20.0, 12.0], "sigma": 15.0},
    ):
        sc = scenario(
            simulation={"duration": 1.0, "dt": 0.002, "seed": 8},
            pathway=pathway,
            environment={"box": {"high": [40.0, 40.0, 25.0]}, "ligand": ligand},
            microswimmers=[{"count": 20, "radius": 1.5, "bacteria": [1, 5]}],
            free_bacteria=[{"count": 100}],
        )
        params, a = init(sc)
        b = a.copy()
        advance(params, a, 150, "numba")
        advance(params, b, 150, "numpy")
        states_equal(a, b, atol=1e-9)


def test_defaults_are_the_paper_tar_cluster_and_write_nothing():
    sc = scenario(microswimmers=[{"count": 1}])
    params, _ = init(sc)
    p = params.pathway
    assert p.N == 6.0 and p.K_i == KI and p.K_a == KA and p.w_tsr == 0.0
    assert "receptors" not in sc.to_toml() and "K_shift" not in sc.to_toml()


@pytest.mark.parametrize(
    "pathway, msg",
    [
        ({"tsr_N": 13}, "only apply with receptors"),
        ({"receptors": "tsr", "N": 13}, "receptors = 'tsr'"),
        ({"K_shift": 0.0}, "K_shift"),
        ({"receptors": "both"}, "receptors"),
    ],
)
def test_bad_receptor_settings_are_errors(pathway, msg):
    with pytest.raises(ScenarioError, match=msg):
        scenario(pathway=pathway, microswimmers=[{"count": 1}])
