"""The initial state's transcendental functions are the C library's (Python's math module), not
NumPy's CPU-dispatched ufuncs, so that a seed starts from the same bits on every machine."""

from __future__ import annotations

import math

import numpy as np
from conftest import scenario

from microswim.engine import setup as engine
from microswim.model.pathway import adapted_activity
from microswim.numerics import libm
from microswim.numerics.rng import normal_pair


def _adapted_methylation_with_math(L, p):
    """pathway.adapted_methylation at each ligand value of L, with math.log (the C library's);
    p the engine's Pathway record (Params.pathway)."""
    N, alpha, m0, K_i, K_a = p.N, p.alpha, p.m0, p.K_i, p.K_a
    a0 = adapted_activity(p.K_R, p.K_B)
    return [m0 + (math.log((1.0 + v / K_i) / (1.0 + v / K_a)) - math.log(1.0 / a0 - 1.0) / N) / alpha for v in L]


def test_libm_ufuncs_are_the_c_librarys_bit_for_bit():
    x = np.random.default_rng(3).uniform(-30.0, 30.0, 20_000)
    for ours, theirs, arg in (
        (libm.cos, math.cos, x),
        (libm.sin, math.sin, x),
        (libm.log1p, math.log1p, np.abs(x) - 0.999),
    ):
        want = np.array([theirs(v) for v in arg])
        np.testing.assert_array_equal(ours(arg), want)


def test_normal_pairs_match_the_scalar_box_muller():
    u = np.random.default_rng(4).random((2, 5000)) + 1e-12
    z1, z2 = libm.normal_pairs(u[0], u[1])
    want = np.array([normal_pair(a, b) for a, b in zip(u[0], u[1])])  # numpy scalars -> the same formula
    np.testing.assert_allclose(np.stack([z1, z2], 1), want, rtol=1e-14, atol=1e-14)
    r = np.sqrt(-2.0 * np.array([math.log(a) for a in u[0]]))
    np.testing.assert_array_equal(z1, r * np.array([math.cos(2.0 * math.pi * b) for b in u[1]]))


def test_initial_state_uses_the_c_library():
    """engine._initial_pathway: hazards -log1p(-U) and adapted methylation with math's functions, bit for bit."""
    params, _ = engine.init(scenario(simulation={"duration": 0.1, "dt": 0.01, "seed": 9}, free_bacteria=[{"count": 5}]))
    n = 3000
    L = np.random.default_rng(1).uniform(0.0, 2.0, n)
    m, _, _, hazard = engine._initial_pathway(np.random.default_rng(5), params, L, np.full(n, -1), np.zeros(n, bool))
    rng = np.random.default_rng(5)
    rng.random(n)  # the motor draw
    np.testing.assert_array_equal(hazard, [-math.log1p(-u) for u in rng.random(n)])
    np.testing.assert_array_equal(m, _adapted_methylation_with_math(L, params.pathway))


def test_initial_state_of_an_extension_field_uses_the_c_library():
    """An exponential profile's initial ligand (and so the adapted methylation) with math.exp, bit for bit."""
    sc = scenario(
        environment={"ligand": {"kind": "exponential_profile", "low": 0.05, "length": 80.0}},
        free_bacteria=[{"count": 400}],
    )
    params, st = engine.init(sc)
    f = params.ligand
    d, o = (f.direction_x, f.direction_y, f.direction_z), (f.origin_x, f.origin_y, f.origin_z)
    L = [
        f.low * math.exp(f.inverse_length * (d[0] * (x - o[0]) + d[1] * (y - o[1]) + d[2] * (z - o[2])))
        for x, y, z in st.free.pos
    ]
    np.testing.assert_array_equal(st.free.m, _adapted_methylation_with_math(L, params.pathway))
