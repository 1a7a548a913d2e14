"""Every shipped example validates and runs at a small size (fewer agents, shorter time)."""

import tomllib
from pathlib import Path

import pytest

from microswim.config import load_scenario, scenario_from_dict
from microswim.io import open_result
from microswim.runner import run_scenario

EXAMPLES = sorted((Path(__file__).parent.parent / "examples").glob("*.toml"))


def test_there_are_examples():
    names = {p.stem for p in EXAMPLES}
    assert {"helical_swimmer", "motion_study_fig3", "free_ecoli_channel", "swarm_channel_fig5"} <= names


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_example_runs_small(path, tmp_path):
    load_scenario(path)  # the file as shipped is valid
    data = tomllib.loads(path.read_text())
    sim = data["simulation"]
    sim["duration"] = min(sim["duration"], 20 * sim.get("record_interval", 0.1))
    for group in data.get("microswimmers", []) + data.get("free_bacteria", []):
        group["count"] = min(group["count"], 5)
    out = run_scenario(scenario_from_dict(data), tmp_path / "r.nc", progress=False)
    with open_result(out) as ds:
        assert ds.attrs["status"] == "complete"
        assert ds.sizes["time"] == 21
