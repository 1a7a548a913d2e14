"""Shared helpers for the engine tests."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from microswim.config import scenario_from_dict
from microswim.engine import advance, init


def scenario(**sections):
    """A scenario dict from sections (deep-copied); 'simulation' gets defaults."""
    base = {"simulation": {"duration": 1.0, "dt": 1e-3, "seed": 0}}
    for k, v in sections.items():
        if k == "simulation":
            base["simulation"] = {**base["simulation"], **v}
        else:
            base[k] = copy.deepcopy(v)
    return scenario_from_dict(base)


def run_steps(sc, n_steps, backend="numba", record_every=None):
    """Init and advance; return (params, final state, events, list of recorded positions)."""
    params, state = init(sc)
    frames = []
    events = []
    if record_every is None:
        events.append(advance(params, state, n_steps, backend))
    else:
        frames.append(np.concatenate([state.swimmers.pos, state.free.pos]).copy())
        for _ in range(n_steps // record_every):
            events.append(advance(params, state, record_every, backend))
            frames.append(np.concatenate([state.swimmers.pos, state.free.pos]).copy())
    return params, state, np.concatenate(events), np.array(frames)


@pytest.fixture
def rng():
    return np.random.default_rng(12345)
