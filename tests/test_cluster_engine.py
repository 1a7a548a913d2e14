"""The cluster mobility in the engine (issue 24; model/cluster_mobility.py): each bead moves with its 6x6 mobility.

numba = NumPy with the option on; a bead whose matrix is the sphere's moves as under 'sphere' (to
rounding); a passive Brownian cluster diffuses at long times with kT tr(M_tt at its centre of
mobility) / 3 (which needs the Ito drift of the orientation-dependent mobility: without it the
bead centre diffuses with its own, larger M_tt); named errors for what the option refuses."""

import math

import numpy as np
import pytest
from conftest import PASSIVE, run_both_backends, scenario

from microswim.config import ScenarioError
from microswim.engine import advance, init
from microswim.model.brownian import thermal_energy
from microswim.model.cluster_mobility import ClusterArrays
from microswim.model.multiblob import center_of_mobility, shift

STILL = PASSIVE


def test_numba_matches_numpy_with_the_cluster_mobility_brownian_and_sedimentation():
    sc = scenario(
        simulation={"duration": 1.0, "dt": 0.002, "seed": 2},
        microswimmers=[
            {"count": 6, "radius": 1.5, "bacteria": [1, 4], "mobility": "cluster", "brownian": True, "density": "pmma"},
            {"count": 4, "radius": 1.1, "bacteria": 2},
        ],
    )
    a, b = run_both_backends(sc)
    np.testing.assert_allclose(a.swimmers.pos, b.swimmers.pos, atol=1e-9, rtol=0)
    np.testing.assert_allclose(a.swimmers.quat, b.swimmers.quat, atol=1e-9, rtol=0)
    M = a.options["cluster_mobility"].M
    assert np.allclose(M[:6], M[:6].transpose(0, 2, 1)) and not M[6:].any()  # only the cluster group's beads


@pytest.mark.parametrize("backend", ["numba", "numpy"])
def test_a_bead_with_the_spheres_matrix_moves_as_under_sphere(backend):
    sc = scenario(simulation={"duration": 1.0, "dt": 0.002, "seed": 7}, microswimmers=[{"count": 5, "bacteria": 3}])
    params, a = init(sc)
    b = a.copy()
    S = len(a.swimmers.radius)
    M = np.zeros((S, 6, 6))
    for k in range(3):
        M[:, k, k], M[:, 3 + k, 3 + k] = a.swimmers.mu_t, a.swimmers.mu_r
    b.options["cluster_mobility"] = ClusterArrays(np.ones(S), M, np.zeros_like(M), np.zeros(S), np.zeros((S, 3)))
    advance(params, a, 100, backend)
    advance(params, b, 100, backend)
    np.testing.assert_allclose(b.swimmers.pos, a.swimmers.pos, atol=1e-12, rtol=0)
    np.testing.assert_allclose(b.swimmers.quat, a.swimmers.quat, atol=1e-12, rtol=0)


def test_a_passive_brownian_cluster_diffuses_with_the_centre_of_mobilitys_coefficient():
    """400 passive beads of R = 0.5 um with one 2.5 x 0.88 um cell and its 7.3 um bundle (centre of
    mobility 3.2 um from the bead centre, D_r ~ 0.1 rad^2/s): the bead centre's displacement over
    the second 200 s, when orientations have long decorrelated, has the mean square
    6 D dt + 2 |p|^2 (p the bead centre's offset from the centre of mobility), D = kT tr(M_tt^c) / 3.
    Without the drift it would be kT tr(M_tt at the bead centre) / 3, 1.8 times larger."""
    T, dt = 400.0, 0.02
    sc = scenario(
        simulation={"duration": T, "dt": dt, "seed": 4},
        microswimmers=[
            {
                "count": 400,
                "radius": 0.5,
                "bacteria": 1,
                "mobility": "cluster",
                "brownian": True,
                "propulsion": STILL,
                "cells": {"bundle_length": 7.3},
                "position": [0.0, 0.0, 0.0],
            }
        ],
    )
    params, st = init(sc)
    M = st.options["cluster_mobility"].M[0]
    c = center_of_mobility(M)
    kT = thermal_energy(293.15)
    D = kT * np.trace(shift(M, c)[:3, :3]) / 3
    n = int(round(T / 2 / dt))
    advance(params, st, n)
    x1 = st.swimmers.pos.copy()
    advance(params, st, n)
    sq = ((st.swimmers.pos - x1) ** 2).sum(axis=1)
    want = 6 * D * (T / 2) + 2 * float(c @ c)
    se = sq.std() / math.sqrt(len(sq))
    assert abs(sq.mean() - want) < 4 * se, (sq.mean(), want, se)
    wrong = 6 * kT * np.trace(M[:3, :3]) / 3 * (T / 2)  # what the bead centre would do without the drift
    assert abs(wrong - want) > 8 * se  # the test tells the two apart


@pytest.mark.parametrize(
    "group,message",
    [
        ({"drag_factor_translation": 1.5}, "drag_factor_translation"),
        ({"drag_factor_rotation": 2.0}, "drag_factor_rotation"),
        ({"propulsion": {"flagella": "soft", "bundle_length": 3.0}}, "soft"),
        ({"propulsion": {"tumble_swivel_diffusion": 1.0}}, "swivel"),
    ],
)
def test_what_the_cluster_mobility_refuses_is_named(group, message):
    with pytest.raises(ScenarioError, match=message):
        scenario(microswimmers=[{"count": 1, "mobility": "cluster", **group}])


def test_a_bead_too_full_for_its_cells_and_cells_without_cluster_are_named_errors():
    with pytest.raises(ScenarioError, match="too full"):
        init(scenario(microswimmers=[{"count": 1, "radius": 1.0, "bacteria": 40, "mobility": "cluster"}]))
    with pytest.raises(ScenarioError, match="cells"):
        scenario(microswimmers=[{"count": 1, "cells": {"length": 2.0}}])
    assert "mobility" not in scenario(microswimmers=[{"count": 1}]).to_toml()  # the paper's file is unchanged
