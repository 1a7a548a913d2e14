"""Extensions on: numba kernels against the NumPy reference (noise on), threads, chunking, bad combinations."""

import numba
import numpy as np
import pytest
from conftest import scenario
from test_engine import states_equal

from microswim.config import ScenarioError
from microswim.engine import advance, init

ON = dict(
    simulation={"duration": 1.0, "dt": 0.002, "seed": 8},
    environment={
        "box": {
            "low": [0, 0, 0],
            "high": [40.0, 40.0, 25.0],
            "walls": {"x_low": "trap", "x_high": {"rule": "sticky", "residence_time": 0.1}},
            "free_bacteria_walls": {"x_low": {"rule": "sticky", "residence_time": 0.05}, "x_high": "trap"},
        },
        "ligand": {"kind": "linear", "gradient": 5.0, "low": 0.02},
        "magnetic_field": {"static": [0.5, 0.0, 0.2], "amplitude": 1.0, "frequency": 2.0, "axis": [0, 1, 1]},
    },
    microswimmers=[
        {
            "count": 25,
            "radius": 1.5,
            "bacteria": [1, 8],
            "brownian": True,
            "signalling": "shared",
            "magnetic_moment": [0.3, 0, 0.1],
            "drag_factor_translation": 1.3,
            "drag_factor_rotation": 1.8,
            "wall_hydrodynamics": True,
            "propulsion": {
                "flagella": "soft",
                "bundle_length": 4.0,
                "oscillation_correlation_time": 0.03,
                "tumble_swivel_diffusion": 5.0,
            },
        },
        {"count": 40, "radius": 0.6, "bacteria": 3, "strain": "smooth", "brownian": True},
        {"count": 5, "radius": 2.5, "bacteria": 3, "strain": "tumbly"},
    ],
    free_bacteria=[
        {"count": 300, "brownian": True},
        {"count": 20, "strain": "smooth", "brownian": True, "brownian_radius": 0.5},
        {"count": 20, "strain": "tumbly", "tumble_speed": 2.0},
    ],
)


def test_numba_matches_numpy_with_every_extension_on():
    params, a = init(scenario(**ON))
    b = a.copy()
    ea = np.concatenate([advance(params, a, 50, "numba") for _ in range(6)])
    eb = advance(params, b, 300, "numpy")
    states_equal(a, b, atol=1e-9)
    np.testing.assert_allclose(a.swimmers.u, b.swimmers.u, atol=1e-9, rtol=0)  # the soft bundles' frames
    assert len(ea) > 0
    np.testing.assert_array_equal(np.sort(ea, order=("time", "body", "code")), eb)


def test_threads_and_chunking_do_not_change_results_with_extensions():
    before = numba.get_num_threads()
    out = []
    try:
        for threads, chunks in ((1, (300,)), (numba.config.NUMBA_NUM_THREADS, (1, 7, 92, 200))):
            numba.set_num_threads(threads)
            params, st = init(scenario(**ON))
            for n in chunks:
                advance(params, st, n)
            out.append(st)
    finally:
        numba.set_num_threads(before)
    states_equal(out[0], out[1], atol=0)


def test_extensions_leave_the_other_random_numbers_alone():
    """Brownian kicks come from separate body streams: switching them on in a group without motion
    changes nothing in the bacteria's pathways and motors."""
    base = dict(
        simulation={"duration": 1.0, "dt": 0.002, "seed": 3},
        environment={"ligand": {"kind": "linear", "gradient": 0.0, "low": 0.1}},
        microswimmers=[{"count": 20, "bacteria": 4}],
        free_bacteria=[{"count": 30}],
    )
    runs = []
    for on in (False, True):
        cfg = {
            **base,
            "microswimmers": [{**base["microswimmers"][0], "brownian": on}],
            "free_bacteria": [{**base["free_bacteria"][0], "brownian": on}],
        }
        params, st = init(scenario(**cfg))
        advance(params, st, 200)
        runs.append(st)
    for part in ("swimmers", "free"):
        for name in ("m", "a", "motor", "hazard"):
            np.testing.assert_array_equal(getattr(getattr(runs[0], part), name), getattr(getattr(runs[1], part), name))
    assert not np.array_equal(runs[0].free.pos, runs[1].free.pos)


@pytest.mark.parametrize(
    "cfg,message",
    [
        ({"microswimmers": [{"count": 1, "magnetic_moment": [1, 0, 0]}]}, "needs an [environment.magnetic_field]"),
        (
            {"microswimmers": [{"count": 1}], "environment": {"magnetic_field": {"static": [1, 0, 0]}}},
            "acts on nothing",
        ),
        (
            {"microswimmers": [{"count": 1, "magnetic_moment": [1, 0, 0]}], "environment": {"magnetic_field": {}}},
            "non-zero",
        ),
        ({"microswimmers": [{"count": 1, "strain": "smooth", "initial_motor": "tumble"}]}, "locks the motor in run"),
        ({"free_bacteria": [{"count": 1, "strain": "tumbly", "initial_motor": "run"}]}, "locks the motor in tumble"),
        ({"microswimmers": [{"count": 1, "drag_factor_rotation": 0}]}, "greater than 0"),
        ({"microswimmers": [{"count": 1, "signalling": "pooled"}]}, "signalling"),
        ({"free_bacteria": [{"count": 1, "brownian_radius": -1.0}]}, "brownian_radius"),
    ],
)
def test_bad_extension_settings_are_clear_errors(cfg, message):
    with pytest.raises(ScenarioError, match=message.replace("[", r"\[").replace("]", r"\]")):
        scenario(**cfg)
