"""The observation's registered stages (microswim.observation.stages)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from microswim.observation import Observation, observation_from_dict, observe, stages

DOCS = Path(__file__).resolve().parents[2] / "docs" / "architecture.md"


def test_every_field_of_the_observation_has_one_stage():
    owners = {}
    for s in stages.STAGES:
        for f in s.fields:
            owners.setdefault(f, []).append(s.name)
    assert set(owners) == set(Observation.model_fields), "a field without a stage, or a stage's unknown field"
    shared = {f for f, o in owners.items() if len(o) > 1}
    assert shared == set(stages.SHARED_FIELDS)


def test_the_counts_are_the_stages_and_in_order():
    obs = observation_from_dict({"view": {"low": [0, 0, 0], "high": [5, 5, 5]}, "min_duration": 0.05})
    rng = np.random.default_rng(1)
    t = np.arange(50) * 0.01
    pos = np.cumsum(rng.normal(scale=0.5, size=(50, 6, 3)), axis=0) + 2.5
    seen = observe(t, pos, obs, allow_empty=True)
    names = [c for s in stages.STAGES for c in s.counts]
    assert list(seen.counts) == names and len(names) == len(set(names))
    c = seen.counts
    assert (
        c["kept"] == c["seen"] - c["too_short"] - c["too_long"] - c["not_chosen"] == seen.tracks["particle"].nunique()
    )


def test_the_architecture_page_lists_the_stages_of_the_registry():
    assert stages.markdown() in DOCS.read_text()


def test_an_unknown_stage_is_named():
    assert stages.stage("noise").name == "noise"
    with pytest.raises(KeyError, match="stages: frames, view, cut, noise, selection"):
        stages.stage("tracker")
