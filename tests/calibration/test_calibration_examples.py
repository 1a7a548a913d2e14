"""The shipped calibration files validate and run."""

from __future__ import annotations

import subprocess
import sys
import tomllib
from pathlib import Path

from microswim.calibration import calibration_from_dict, load_calibration, run_calibration

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "calibration"


def test_fit_tracks_example_end_to_end(tmp_path):
    """The README's commands: run the stand-in experiment, export its tracks, load the fit."""
    nc, csv = tmp_path / "lab.nc", tmp_path / "lab_tracks.csv"
    for args in (
        ["run", str(EXAMPLES / "lab_experiment.toml"), "-o", str(nc), "--no-progress"],
        ["export", str(nc), "-o", str(csv)],
    ):
        r = subprocess.run([sys.executable, "-m", "microswim", *args], capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, r.stderr
    data = tomllib.loads((EXAMPLES / "fit_tracks.toml").read_text())
    data["targets"]["tracks"]["file"] = str(csv)
    data["targets"]["tracks"]["bootstrap"] = 20
    cal = calibration_from_dict(data, source="fit_tracks.toml", folder=EXAMPLES)
    assert len(cal.names) == 4 and len(cal.plan.labels()) == 7 + 8 + 6
    assert (cal.sigma > 0).all()


def test_table_example_runs(tmp_path):
    cal = load_calibration(EXAMPLES / "paper_fig3_table.toml", budget=3, method="optuna")
    d = cal.spec.model_dump()
    d["inference"].update(best_replicates=1, predictive=0)
    d["base"] = {**cal.base.to_dict(), "microswimmers": [{**cal.base.to_dict()["microswimmers"][0], "count": 10}]}
    cal = calibration_from_dict(d, source="paper_fig3_table.toml", folder=EXAMPLES)
    res = run_calibration(cal, tmp_path / "out", workers=0, progress=False)
    assert res.summary["n_simulations"] == 3
    assert (tmp_path / "out" / "best.toml").exists()


def test_every_calibration_file_validates():
    """Each shipped calibration file (all but the stand-in experiment, a scenario) loads: its
    paths, priors (inside each field's allowed range) and targets are valid."""
    files = [p for p in sorted(EXAMPLES.glob("*.toml")) if p.stem != "lab_experiment" and p.stem != "fit_tracks"]
    assert {"paper_fig3_table", "paper_fig3_fig4", "paper_speed_mode"} <= {p.stem for p in files}
    for p in files:
        cal = load_calibration(p)
        assert len(cal.names) >= 2 and (cal.sigma > 0).all(), p.name
