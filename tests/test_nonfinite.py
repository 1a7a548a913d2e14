"""Never a silent NaN: float fields refuse inf and NaN, runs that cannot be represented are
refused before they start, and a run whose state turns non-finite stops with a named error
(which body, when), keeping every frame before it."""

from __future__ import annotations

import math

import numpy as np
import pytest
from click.testing import CliRunner

import microswim.runner as runner
from microswim.cli import main
from microswim.config import ScenarioError, scenario_from_dict
from microswim.io import ResultError, open_result
from microswim.runner import NonFiniteState, resume_run, run_scenario


def _sc(**sim):
    return {
        "name": "nf",
        "simulation": {"duration": 2.0, "dt": 0.01, "record_interval": 0.1, "seed": 1, **sim},
        "microswimmers": [{"count": 3, "radius": 1.0, "bacteria": 2}],
        "free_bacteria": [{"count": 2}],
    }


@pytest.mark.parametrize(
    "path, value",
    [
        ("simulation.duration", math.inf),
        ("simulation.dt", math.nan),
        ("microswimmers.0.radius", math.inf),
        ("microswimmers.0.propulsion.run_force", math.nan),
        ("fluid.viscosity", -math.inf),
        ("free_bacteria.0.run_speed", math.inf),
        ("microswimmers.0.position", [0.0, math.nan, 0.0]),
    ],
)
def test_inf_and_nan_are_refused(path, value):
    d = _sc()
    *head, last = path.split(".")
    node = d
    for k in head:
        node = node[int(k)] if k.isdigit() else node.setdefault(k, {})
    node[last] = value
    with pytest.raises(ScenarioError, match="finite number"):
        scenario_from_dict(d)


def test_unrepresentable_runs_are_refused_before_they_start(tmp_path):
    with pytest.raises(ScenarioError, match=r"simulation: duration / dt = .* steps, more than a run can count"):
        scenario_from_dict(_sc(dt=1e-300))
    d = _sc()
    d["microswimmers"][0]["radius"] = 1e300
    with pytest.raises(ScenarioError, match=r"microswimmers\[0\]\.radius = 1e\+300 um .* rotational drag"):
        scenario_from_dict(d)
    f = tmp_path / "s.toml"
    f.write_text(scenario_from_dict(_sc()).to_toml().replace("radius = 1.0", "radius = 1e300"))
    r = CliRunner().invoke(main, ["run", str(f), "-o", str(tmp_path / "r.nc"), "--no-progress"])
    assert r.exit_code == 2 and "Traceback" not in r.output and "radius" in r.output, r.output
    assert not (tmp_path / "r.nc").exists()


def test_a_state_turning_nan_stops_the_run_naming_the_body(tmp_path, monkeypatch):
    real = runner.advance

    def poisoned(params, state, n, backend):  # the engine, then free bacterium 1 turns NaN at t = 1.2 s
        events = real(params, state, n, backend)
        if state.step >= 120:
            state.free.pos[1, 2] = np.nan
        return events

    sc = scenario_from_dict(_sc())
    whole = run_scenario(sc, tmp_path / "whole.nc", progress=False, flush_seconds=0)
    monkeypatch.setattr(runner, "advance", poisoned)
    path = tmp_path / "bad.nc"
    with pytest.raises(NonFiniteState, match=r"between t = 1\.1 s and t = 1\.2 s: body 4 \(free bacterium 1\)"):
        run_scenario(sc, path, progress=False)
    with open_result(path) as ds, open_result(whole) as w:
        assert ds.attrs["status"] == "failed" and "free bacterium 1" in ds.attrs["failure"]
        assert ds.sizes["time"] == 12  # t = 0 ... 1.1 s: every frame before it
        np.testing.assert_array_equal(ds["position"].values, w["position"].values[:12])
    with pytest.raises(ResultError, match="cannot resume .* its run failed"):
        resume_run(path, progress=False)


def test_a_real_blow_up_is_a_named_error(tmp_path):
    d = _sc()
    d["microswimmers"][0]["propulsion"] = {"run_force": 2e305, "tumble_force": 2e305}  # finite, but |f|^2 is not
    f = tmp_path / "s.toml"
    f.write_text(scenario_from_dict(d).to_toml())
    r = CliRunner().invoke(main, ["run", str(f), "-o", str(tmp_path / "b.nc"), "--no-progress"])
    assert r.exit_code == 2 and "Traceback" not in r.output, r.output
    assert "turned non-finite between t = 0 s and t = 0.1 s: body 0 (microswimmer 0)" in r.output
    r = CliRunner().invoke(main, ["info", str(tmp_path / "b.nc")])
    assert r.exit_code == 0 and "status:            failed" in r.output
    r = CliRunner().invoke(main, ["run", "--resume", str(tmp_path / "b.nc"), "--no-progress"])
    assert r.exit_code == 2 and "its run failed" in r.output
