"""A calibration that sees every simulation through its [observation]: named errors before anything runs,
the population sized to the data's number of tracks, and known parameters recovered from tracks that were
themselves observed (a calibration that ignored the view would compare cut tracks with complete ones)."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
from cal_helpers import base, calibration_dict

from microswim.base.paths import set_path
from microswim.calibration import CalibrationError, calibration_from_dict, run_calibration
from microswim.calibration.model import simulate_positions
from microswim.config import scenario_from_dict
from microswim.observation import observation_from_dict, observe

FORCE = "microswimmers.0.propulsion.run_force"
TRUTH = 0.35
#: beads started uniformly in one 60 um cell of a lattice of 40 um views, 5 s at 100 frames/s
REGION = {"low": [0.0, 0.0, 0.0], "high": [60.0, 60.0, 60.0]}
OBS = {
    "view": {"kind": "box", "low": [0.0, 0.0, 0.0], "high": [40.0, 40.0, 40.0]},
    "periodic": 60.0,
    "min_duration": 0.5,
    "noise_lateral": 0.02,
    "noise_axial": 0.05,
}


def _base(count=40):
    return base(**{"microswimmers.0.position": REGION, "microswimmers.0.count": count})


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    d = tmp_path_factory.mktemp("observed")
    data = _base()
    set_path(data, FORCE, TRUTH)
    data["simulation"]["seed"] = 5
    t, pos = simulate_positions(scenario_from_dict(data))
    seen = observe(t, pos, observation_from_dict({**OBS, "seed": 9}))
    seen.tracks[["particle", "t", "x", "y", "z"]].to_csv(d / "seen.csv", index=False)
    seen.tracks[["particle", "t", "x", "y"]].to_csv(d / "seen2d.csv", index=False)
    seen.tracks.assign(t=seen.tracks["t"] * 2).to_csv(d / "slow.csv", index=False)
    return d


def _cal(folder, observation=OBS, **kw):
    d = calibration_dict(
        tracks_file="seen.csv",
        base=_base(),
        parameters={FORCE: {"prior": "uniform", "low": 0.1, "high": 0.6}},
        observation=observation,
        inference={
            "population_size": 40,
            "generations": 4,
            "budget": 300,
            "predictive": 2,
            "best_replicates": 2,
            "seed": 2,
        },
    )
    d.update(kw)
    return calibration_from_dict(d, source="cal.toml", folder=folder)


def _err(folder, **kw):
    with pytest.raises(CalibrationError) as e:
        _cal(folder, **kw)
    return str(e.value)


def test_named_errors_before_anything_runs(folder):
    far = {**OBS, "periodic": None, "view": {"kind": "box", "low": [500.0] * 3, "high": [540.0] * 3}}
    assert "does not overlap microswimmers[0]'s start region" in _err(folder, observation=far)
    assert "frame_interval = 0.015 s is not a whole multiple" in _err(
        folder, observation={**OBS, "frame_interval": 0.015}
    )
    msg = _err(folder, observation={**OBS, "frame_interval": 0.02})
    assert "frame interval is 0.01 s but the observation's is 0.02 s" in msg
    msg = _err(folder, observation={**OBS, "frame_interval": 0.02, "exposure": 0.04})
    assert "exposure" in msg and "longer than the frame interval" in msg
    assert "exposure = 0.015 s is not a whole multiple" in _err(folder, observation={**OBS, "exposure": 0.015})
    assert "exposure = 0.02 s is longer than the frame interval" in _err(folder, observation={**OBS, "exposure": 0.02})
    assert "noise_axial" in _err(folder, observation={**OBS, "noise_axial": -1.0})
    assert "ends after the base simulation" in _err(folder, observation={**OBS, "start": 1.0, "duration": 10.0})
    assert "unknown key" in _err(folder, observation={**OBS, "fov": 1})
    msg = _err(folder, observation={**OBS, "view": {"low": [0, 0], "high": [40, 40], "depth_of_field": 10.0}})
    assert "target tracks are 3D but the observation's widefield view gives 2D" in msg
    msg = _err(folder, observation={**OBS, "min_duration": 4.9})  # a pilot run sees no track that long
    assert "pilot simulation" in msg and "shorter than min_duration" in msg


def test_population_sized_to_the_data_and_2d_widefield(folder):
    cal = _cal(folder)
    n_data = pd.read_csv(folder / "seen.csv")["particle"].nunique()
    pop = cal.population
    assert pop["target_tracks"] == n_data and cal.observation.max_tracks == n_data
    want = int(np.ceil(40 * n_data / pop["pilot_tracks_passing"]))
    assert cal.base.microswimmers[0].count == want == pop["counts"]["microswimmers.0.count"]["sized"]
    wide = {**OBS, "view": {"low": [0, 0], "high": [40, 40], "focal_z": 30.0, "depth_of_field": 20.0}}
    cal2 = _cal(folder, observation=wide, targets={"tracks": {"file": "seen2d.csv", "bootstrap": 50}})
    assert cal2.observation.dims == ("x", "y") and cal2.data.dims == 2


def test_recovers_run_force_through_the_microscope(folder, tmp_path):
    """The true run force lies in the posterior's 90% interval (probability ~0.9 for a calibrated posterior),
    which is at least 3 times narrower than the prior."""
    res = run_calibration(_cal(folder), tmp_path / "out", workers=0, progress=False)
    e = res.summary["parameters"][FORCE]
    assert e["q05"] <= TRUTH <= e["q95"], e
    assert e["q95"] - e["q05"] < (0.6 - 0.1) / 3
    assert res.summary["observation"]["periodic"] == 60.0 and res.summary["population"]["target_tracks"] > 0


def test_observe_cli(tmp_path):
    sc = tmp_path / "sc.toml"
    sc.write_text(
        'name = "pop"\n[simulation]\nduration = 2.0\nrecord_interval = 0.01\nrecord = ["position"]\n'
        "[[microswimmers]]\ncount = 30\nradius = 1.1\n"
        "position = { low = [0.0, 0.0, 0.0], high = [60.0, 60.0, 60.0] }\n"
    )
    obs = tmp_path / "obs.toml"
    obs.write_text(
        "[observation]\nperiodic = 60.0\nmin_duration = 0.2\nnoise_lateral = 0.05\n"
        '[observation.view]\nkind = "box"\nlow = [0, 0, 0]\nhigh = [40, 40, 40]\n'
    )
    run = [sys.executable, "-m", "microswim"]
    subprocess.run(
        [*run, "run", str(sc), "-o", str(tmp_path / "r.nc"), "--no-progress"], check=True, capture_output=True
    )
    r = subprocess.run(
        [*run, "observe", str(tmp_path / "r.nc"), "-o", str(tmp_path / "seen.csv"), "--observation", str(obs)],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    assert "track(s) kept of" in r.stdout
    tr = pd.read_csv(tmp_path / "seen.csv")
    assert list(tr.columns) == ["particle", "body", "frame", "t", "x", "y", "z"] and tr["x"].between(-1, 41).all()
    again = subprocess.run(
        [*run, "observe", str(tmp_path / "r.nc"), "-o", str(tmp_path / "seen.csv"), "--observation", str(obs)],
        capture_output=True,
        text=True,
    )
    assert again.returncode == 2 and "--overwrite" in again.stderr
    obs.write_text(obs.read_text().replace("min_duration = 0.2", "min_duration = 5.0"))
    bad = subprocess.run(
        [*run, "observe", str(tmp_path / "r.nc"), "-o", str(tmp_path / "s2.csv"), "--observation", str(obs)],
        capture_output=True,
        text=True,
    )
    assert bad.returncode == 2 and "Traceback" not in bad.stderr
    assert "leaves no track" in bad.stderr and "shorter than min_duration" in bad.stderr
    obs.write_text(obs.read_text().replace("min_duration = 5.0", "frame_interval = 0.025"))
    bad = subprocess.run(
        [*run, "observe", str(tmp_path / "r.nc"), "-o", str(tmp_path / "s2.csv"), "--observation", str(obs)],
        capture_output=True,
        text=True,
    )
    assert bad.returncode == 2 and "not a whole multiple of the record interval" in bad.stderr
