"""Chemical fields beyond uniform and linear (extension): analytic profiles at sample points and
times, trilinear interpolation exact on a linear field, mass balance of the diffusing source, the
time passed to the pathway, numba = NumPy, config errors."""

import math

import numpy as np
import pytest
from conftest import scenario
from scipy.special import erfc
from test_engine import states_equal

from microswim.config import ScenarioError, load_scenario
from microswim.engine import advance, init
from microswim.model.fields import encode_field, encode_grid, ligand_array, ligand_points
from microswim.model.pathway import activity

_compiled = ligand_points  # the kernels' ligand_at, compiled elementwise


def both(field, x, y, z, t, **env):
    """The field's values from the NumPy and the compiled implementation (must agree to rounding)."""
    sc = scenario(environment={"ligand": field, **env}, free_bacteria=[{"count": 1}])
    field, grid = encode_field(sc), encode_grid(sc)
    a = ligand_array(field, grid, x, y, z, t)
    b = _compiled(field, grid, np.asarray(x, float), np.asarray(y, float), np.asarray(z, float), t)
    np.testing.assert_allclose(a, b, rtol=1e-13, atol=1e-300)
    return a


RNG = np.random.default_rng(0)
X, Y, Z = RNG.uniform(-50, 150, (3, 40))


def test_exponential_profile():
    d = np.array([1.0, 2.0, -1.0]) / math.sqrt(6)
    L = both(
        {"kind": "exponential_profile", "low": 0.05, "length": 80.0, "direction": list(d), "origin": [10.0, 0, 5.0]},
        X,
        Y,
        Z,
        0.0,
    )
    np.testing.assert_allclose(L, 0.05 * np.exp((d[0] * (X - 10) + d[1] * Y + d[2] * (Z - 5)) / 80.0), rtol=1e-13)


def test_gaussian_profile():
    L = both(
        {"kind": "gaussian", "background": 0.01, "peak": 2.0, "center": [50.0, 40.0, 30.0], "sigma": 25.0}, X, Y, Z, 0.0
    )
    r2 = (X - 50) ** 2 + (Y - 40) ** 2 + (Z - 30) ** 2
    np.testing.assert_allclose(L, 0.01 + 2.0 * np.exp(-r2 / 1250.0), rtol=1e-13)


def test_step_and_ramps_in_time():
    step = {"kind": "step", "before": 0.1, "after": 0.3, "time": 2.0}
    assert both(step, X, Y, Z, 1.999)[0] == 0.1 and both(step, X, Y, Z, 2.0)[0] == 0.3
    lin = {"kind": "ramp", "start": 0.1, "rate": 0.02, "start_time": 1.0, "end_time": 6.0}
    for t, want in ((0.0, 0.1), (1.0, 0.1), (3.5, 0.15), (6.0, 0.2), (50.0, 0.2)):
        np.testing.assert_allclose(both(lin, X, Y, Z, t), want, rtol=1e-13)
    exp_ = {"kind": "ramp", "shape": "exponential", "start": 0.01, "rate": 0.05}
    for t in (0.0, 3.0, 40.0):
        np.testing.assert_allclose(both(exp_, X, Y, Z, t), 0.01 * math.exp(0.05 * t), rtol=1e-13)
    down = {"kind": "ramp", "start": 0.1, "rate": -0.05}
    assert both(down, X, Y, Z, 10.0)[0] == 0.0  # never below zero


def test_trilinear_interpolation_is_exact_on_a_linear_field_and_clamps_outside():
    origin, h = np.array([-10.0, 5.0, 0.0]), np.array([7.0, 11.0, 4.5])
    n = (6, 5, 8)
    gi = [origin[k] + h[k] * np.arange(n[k]) for k in range(3)]
    G = np.meshgrid(*gi, indexing="ij")
    lin = lambda x, y, z: 0.3 + 0.01 * x - 0.004 * y + 0.02 * z  # noqa: E731  positive on the grid
    field = {"kind": "grid", "values": lin(*G).tolist(), "origin": list(origin), "spacing": list(h)}
    hi = origin + h * (np.array(n) - 1)
    x, y, z = (RNG.uniform(origin[k], hi[k], 200) for k in range(3))
    np.testing.assert_allclose(both(field, x, y, z, 0.0), lin(x, y, z), rtol=0, atol=1e-13)
    # grid points exactly, and nearest-edge values outside
    np.testing.assert_allclose(both(field, G[0].ravel(), G[1].ravel(), G[2].ravel(), 0.0), lin(*G).ravel(), atol=1e-13)
    np.testing.assert_allclose(
        both(field, [origin[0] - 100.0], [hi[1] + 3.0], [0.5 * (origin[2] + hi[2])], 0.0),
        lin(origin[0], hi[1], 0.5 * (origin[2] + hi[2])),
        atol=1e-13,
    )


def test_grid_from_a_file(tmp_path):
    arr = RNG.uniform(0, 1, (3, 4, 2))
    np.save(tmp_path / "g.npy", arr)
    (tmp_path / "s.toml").write_text(
        "[simulation]\nduration = 1.0\n[[free_bacteria]]\ncount = 1\n"
        '[environment.ligand]\nkind = "grid"\nfile = "g.npy"\nspacing = [2.0, 1.0, 3.0]\n'
    )
    sc = load_scenario(tmp_path / "s.toml")  # relative to the scenario file's folder
    np.testing.assert_array_equal(encode_grid(sc), arr)
    # a non-grid point: the trilinear weights by hand
    x, y, z = 1.5, 2.25, 1.2
    fx, fy, fz = 0.75, 0.25, 0.4
    want = sum(
        arr[i, 2 + j, k] * (fx if i else 1 - fx) * (fy if j else 1 - fy) * (fz if k else 1 - fz)
        for i in (0, 1)
        for j in (0, 1)
        for k in (0, 1)
    )
    assert abs(ligand_array(encode_field(sc), encode_grid(sc), [x], [y], [z], 0.0)[0] - want) < 1e-14
    with pytest.raises(ScenarioError, match="grid file not found"):
        scenario(
            environment={"ligand": {"kind": "grid", "file": str(tmp_path / "nope.npy"), "spacing": [1, 1, 1]}},
            free_bacteria=[{"count": 1}],
        )


def test_diffusing_source_profile_steady_state_and_mass_balance():
    Q, D, a, c = 50.0, 900.0, 0.5, np.array([20.0, 30.0, 40.0])
    field = {
        "kind": "diffusing_source",
        "rate": Q,
        "diffusion": D,
        "center": list(c),
        "radius": a,
        "start_time": 1.0,
        "background": 0.002,
    }
    r = np.linalg.norm(np.stack([X, Y, Z], 1) - c, axis=1)
    for t in (0.5, 1.0):  # before the release: the background
        np.testing.assert_allclose(both(field, X, Y, Z, t), 0.002)
    for t in (1.01, 1.5, 4.0):
        np.testing.assert_allclose(
            both(field, X, Y, Z, t),
            0.002 + Q / (4 * math.pi * D * r) * erfc(r / math.sqrt(4 * D * (t - 1.0))),
            rtol=1e-12,
        )
    # long after: the steady state Q / (4 pi D r)
    np.testing.assert_allclose(both(field, X, Y, Z, 1e12) - 0.002, Q / (4 * math.pi * D * r), rtol=1e-4)
    # mass balance: the excess ligand in space is Q (t - t_on) (the source core, r < a, holds a tiny part)
    for tau in (0.2, 2.0):
        rr = np.linspace(0, 12 * math.sqrt(4 * D * tau), 200001)
        L = both(field, c[0] + rr, c[1] + 0 * rr, c[2] + 0 * rr, 1.0 + tau) - 0.002
        mass = np.trapezoid(4 * math.pi * rr**2 * L, rr)
        assert abs(mass / (Q * tau) - 1) < 2e-3, (tau, mass / (Q * tau))


def test_the_pathway_sees_the_field_at_the_start_of_each_step():
    """A step at t = 0.05 s: cells start adapted to `before`; in each step a = a(m before the step, L(t0))."""
    sc = scenario(
        simulation={"duration": 1.0, "dt": 0.01, "seed": 1},
        environment={"ligand": {"kind": "step", "before": 0.02, "after": 0.2, "time": 0.05}},
        free_bacteria=[{"count": 50}],
        microswimmers=[{"count": 5, "bacteria": 3}],
    )
    params, st = init(sc)
    np.testing.assert_allclose(st.free.a, 0.5, rtol=1e-12)
    p = sc.pathway
    for k in range(8):
        m = np.concatenate([st.swimmers.m, st.free.m]).copy()
        advance(params, st, 1)
        L = 0.02 if k * 0.01 < 0.05 - 1e-12 else 0.2
        a = np.concatenate([st.swimmers.a, st.free.a])
        np.testing.assert_allclose(a, activity(m, L, p.N, p.alpha, p.m0, p.K_i, p.K_a), rtol=1e-12)
    assert a.max() < 0.1  # the attractant step suppressed the activity


@pytest.mark.parametrize(
    "field",
    [
        {"kind": "gaussian", "peak": 1.0, "center": [20.0, 20.0, 12.0], "sigma": 10.0, "background": 0.01},
        {"kind": "diffusing_source", "rate": 200.0, "diffusion": 500.0, "center": [10.0, 20.0, 12.0]},
        {"kind": "ramp", "shape": "exponential", "start": 0.01, "rate": 0.5},
        {"kind": "exponential_profile", "low": 0.01, "length": 20.0},
    ],
)
def test_numba_matches_numpy_on_extension_fields(field):
    sc = scenario(
        simulation={"duration": 1.0, "dt": 0.002, "seed": 8},
        environment={"box": {"high": [40.0, 40.0, 25.0]}, "ligand": field},
        microswimmers=[{"count": 20, "radius": 1.5, "bacteria": [1, 5]}],
        free_bacteria=[{"count": 100}],
    )
    params, a = init(sc)
    b = a.copy()
    for _ in range(3):
        advance(params, a, 50, "numba")
    advance(params, b, 150, "numpy")
    states_equal(a, b, atol=1e-9)


def test_numba_matches_numpy_on_a_grid_field():
    g = RNG.uniform(0, 0.5, (5, 6, 4))
    sc = scenario(
        simulation={"duration": 1.0, "dt": 0.002, "seed": 3},
        environment={
            "box": {"high": [40.0, 40.0, 25.0]},
            "ligand": {"kind": "grid", "values": g.tolist(), "spacing": [10.0, 8.0, 8.0]},
        },
        microswimmers=[{"count": 20, "radius": 1.5, "bacteria": [1, 5]}],
        free_bacteria=[{"count": 100}],
    )
    params, a = init(sc)
    b = a.copy()
    advance(params, a, 150, "numba")
    advance(params, b, 150, "numpy")
    states_equal(a, b, atol=1e-9)


@pytest.mark.parametrize(
    "field, msg",
    [
        ({"kind": "exponential_profile", "low": 0.1, "length": 0.0}, "non-zero length"),
        ({"kind": "ramp", "start": 0.1, "rate": 1.0, "start_time": 2.0, "end_time": 1.0}, "end_time"),
        ({"kind": "ramp", "shape": "exponential", "start": 0.0, "rate": 1.0}, "start > 0"),
        ({"kind": "grid", "values": [[[1.0, 2.0]]], "spacing": [1, 1, 1]}, "at least 2 points"),
        ({"kind": "grid", "spacing": [1, 1, 1]}, "exactly one of"),
        ({"kind": "grid", "values": [[[1.0, -2.0], [1, 1]], [[1, 1], [1, 1]]], "spacing": [1, 1, 1]}, ">= 0"),
        ({"kind": "gaussian", "peak": 1.0, "center": [0, 0, 0], "sigma": -1.0}, "sigma"),
        ({"kind": "diffusing_source", "rate": 1.0, "center": [0, 0, 0]}, "diffusion"),
    ],
)
def test_bad_fields_are_errors(field, msg):
    with pytest.raises(ScenarioError, match=msg):
        scenario(environment={"ligand": field}, free_bacteria=[{"count": 1}])


def test_a_grid_of_a_linear_field_runs_as_the_linear_field():
    base = dict(
        simulation={"duration": 1.0, "dt": 0.002, "seed": 6},
        microswimmers=[{"count": 10, "radius": 1.5, "bacteria": 4}],
        free_bacteria=[{"count": 50}],
    )
    box = {"high": [40.0, 40.0, 25.0]}
    lin = scenario(environment={"box": box, "ligand": {"kind": "linear", "low": 0.01, "gradient": 3.0}}, **base)
    grid = scenario(
        environment={
            "box": box,
            "ligand": {
                "kind": "grid",
                "spacing": [40.0, 40.0, 25.0],
                "values": [[[0.01, 0.01], [0.01, 0.01]], [[0.13, 0.13], [0.13, 0.13]]],
            },
        },
        **base,
    )
    (pa, a), (pb, b) = init(lin), init(grid)
    advance(pa, a, 200)
    advance(pb, b, 200)
    states_equal(a, b, atol=1e-9)


KINDS = {
    "uniform": {"kind": "uniform", "concentration": 0.2},
    "linear": {"kind": "linear", "low": 0.05, "gradient": 0.5, "direction": "y", "origin": [1.0, 2.0, 3.0]},
    "exponential_profile": {"kind": "exponential_profile", "low": 0.05, "length": -80.0},
    "gaussian": {"kind": "gaussian", "peak": 0.3, "center": [1.0, 2.0, 3.0], "sigma": 4.0},
    "step": {"kind": "step", "after": 0.01, "time": 3},
    "ramp": {"kind": "ramp", "start": 1, "rate": 1},
    "grid": {
        "kind": "grid",
        "values": [[[0.0, 1.0], [2.0, 3.0]], [[4.0, 5.0], [6.0, 7.0]], [[8, 9], [10, 11]]],
        "spacing": [1, 1, 1],
    },
    "diffusing_source": {"kind": "diffusing_source", "rate": 5.0, "diffusion": 500.0, "center": [1, 2, 3], "radius": 1},
}


def test_every_kind_is_one_named_record_of_one_type():
    """Each kind encodes to a Ligand of the same numba type (so one compiled kernel serves them all),
    of scalars, its parameters by name, in the kernels' units."""
    import numba

    cells = [{"count": 1}]
    encoded = {
        name: encode_field(scenario(environment={"ligand": f}, free_bacteria=cells)) for name, f in KINDS.items()
    }
    assert len({numba.typeof(f) for f in encoded.values()}) == 1
    assert all(isinstance(v, (int, float, bool)) for f in encoded.values() for v in f)
    lin = encoded["linear"]
    assert (lin.low, lin.gradient) == (0.05, 0.5e-3)  # mM/mm -> mM/um
    assert (lin.direction_x, lin.direction_y, lin.direction_z) == (0, 1, 0)
    assert (lin.origin_x, lin.origin_y, lin.origin_z) == (1, 2, 3)
    assert encoded["exponential_profile"].inverse_length == -1 / 80.0
    assert encoded["step"].step_time == 3.0 and encoded["ramp"].end_time == math.inf
    assert (encoded["grid"].n_x, encoded["grid"].n_y, encoded["grid"].n_z) == (3.0, 2.0, 2.0)
    assert encoded["diffusing_source"].source_rate == 5.0
    assert [f.kind for f in encoded.values()] == list(range(8))
