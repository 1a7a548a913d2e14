"""Every shipped sweep and study file runs end to end at a tiny size (few beads, 3 s, 2 values per axis)."""

import tomllib
from pathlib import Path

import pytest

from microswim.sweep import run_sweep, sweep_from_dict
from microswim.sweep.optimize import run_study, study_from_dict
from microswim.sweep.plots import plot_sweep
from microswim.sweep.spec import with_overrides

EXAMPLES = Path(__file__).parents[2] / "examples" / "sweeps"
TINY = {
    "microswimmers.0.count": 3,
    "simulation.duration": 3.0,
    "simulation.dt": 0.01,
    "simulation.record_interval": 0.1,
}


def test_shipped_files():
    assert {p.stem for p in EXAMPLES.glob("*.toml")} == {
        "fig7a_gradient",
        "fig7b_diameter",
        "fig7c_bacteria",
        "design_study",
    }


@pytest.mark.parametrize("name", ["fig7a_gradient", "fig7b_diameter", "fig7c_bacteria"])
def test_shipped_sweep_runs_tiny(name, tmp_path):
    path = EXAMPLES / f"{name}.toml"
    data = with_overrides(tomllib.loads(path.read_text()), path.parent, set_base=TINY, replicates=1, max_values=2)
    sw = sweep_from_dict(data, source=str(path))
    assert len(sw.points) == 2 and sw.base.microswimmers[0].count == 3
    res = run_sweep(sw, tmp_path, workers=0, progress=False)
    assert set(res.table["status"]) == {"ok"} and res.table["speed_mean_um_s"].notna().all()
    assert len(plot_sweep(tmp_path)) == len(sw.spec.observables) * len(sw.axes)


def test_shipped_study_runs_tiny(tmp_path):
    path = EXAMPLES / "design_study.toml"
    data = with_overrides(tomllib.loads(path.read_text()), path.parent, set_base=TINY, replicates=1)
    res = run_study(study_from_dict(data, source=str(path)), tmp_path, workers=0, progress=False, n_trials=2)
    assert res.evaluated == 2 and (tmp_path / "tradeoff.png").exists()
