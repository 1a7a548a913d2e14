"""Calibration files: every kind of bad input is one named error before anything runs."""

from __future__ import annotations

import subprocess
import sys

import pytest
from cal_helpers import base, calibration_dict, synthetic_tracks

from microswim.calibration import CalibrationError, calibration_from_dict


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    d = tmp_path_factory.mktemp("cal")
    synthetic_tracks({}).to_csv(d / "tracks.csv", index=False)
    synthetic_tracks({}).query("particle < 3").to_csv(d / "three.csv", index=False)
    synthetic_tracks({}).query("t < 0.1").to_csv(d / "short.csv", index=False)
    return d


def _err(folder, **kw):
    with pytest.raises(CalibrationError) as e:
        calibration_from_dict(calibration_dict(**kw), source="cal.toml", folder=folder)
    return str(e.value)


def test_valid_file_gives_targets_and_positive_uncertainties(folder):
    cal = calibration_from_dict(calibration_dict(), source="cal.toml", folder=folder)
    assert len(cal.target) == len(cal.sigma) == len(cal.plan.labels()) == 1 + cal.plan.msd_lags
    assert (cal.sigma > 0).all()
    assert cal.names == ["microswimmers.0.propulsion.run_force"]
    assert cal.units()["microswimmers.0.propulsion.run_force"] == "pN"


def test_unknown_key_is_named(folder):
    msg = _err(folder, priors={})
    assert "priors: unknown key" in msg and "allowed here" in msg
    msg = _err(folder, parameters={"microswimmers.0.propulsion.run_force": {"low": 0.1, "high": 0.5, "hi": 1}})
    assert "hi" in msg and "unknown key" in msg


@pytest.mark.parametrize(
    "path, words",
    [
        ("microswimmers.0.propulsion.run_forse", ["run_forse", "no field", "run_force"]),
        ("microswimmers.3.radius", ["index 3", "1 group"]),
        ("microswimmers.0.count", ["not a continuous (float) field"]),
        ("microswimmers.0.bacteria", ["not a continuous (float) field"]),
        ("microswimmers..radius", ["not a dotted path"]),
    ],
)
def test_bad_parameter_paths(folder, path, words):
    msg = _err(folder, parameters={path: {"low": 0.5, "high": 1.0}})
    assert path in msg or "dotted path" in msg
    for w in words:
        assert w in msg


@pytest.mark.parametrize(
    "prior, words",
    [
        ({"low": 0.5, "high": 0.2}, ["empty or inverted bounds"]),
        ({"low": 0.5, "high": 0.5}, ["empty or inverted bounds"]),
        ({"prior": "loguniform", "low": 0.0, "high": 0.5}, ["loguniform prior needs low > 0"]),
        ({"prior": "uniform", "low": 0.1}, ["needs 'low' and 'high'"]),
        ({"prior": "normal", "mean": 0.3}, ["needs 'mean' and 'sd'"]),
        ({"prior": "normal", "mean": 0.3, "sd": -1}, ["sd must be > 0"]),
    ],
)
def test_bad_priors(folder, prior, words):
    msg = _err(folder, parameters={"microswimmers.0.propulsion.run_force": prior})
    for w in words:
        assert w in msg


def test_prior_outside_the_fields_range(folder):
    msg = _err(folder, parameters={"microswimmers.0.propulsion.force_oscillation": {"low": 0.0, "high": 1.5}})
    assert "force_oscillation" in msg and "allowed range [0, 1)" in msg
    msg = _err(folder, parameters={"microswimmers.0.propulsion.run_force": {"prior": "normal", "mean": 0.3, "sd": 0.1}})
    assert "truncate the normal prior" in msg
    msg = _err(folder, parameters={"microswimmers.0.radius": {"low": 0.0, "high": 2.0}})
    assert "allowed range (0, inf)" in msg


def test_statistics_the_setup_cannot_give(folder):
    assert "unknown statistic" in _err(folder, statistics=["speed_mean_um_s", "speedy"])
    msg = _err(folder, statistics=["cmc_steady"])
    assert "cmc_steady" in msg and "[environment.box]" in msg


def test_bad_targets(folder):
    assert "no such file" in _err(folder, targets={"tracks": {"file": "missing.csv"}})
    assert "too few" in _err(folder, targets={"tracks": {"file": "three.csv"}})
    msg = _err(folder, targets={"tracks": {"file": "short.csv"}})
    assert "frames" in msg and "at least" in msg
    msg = _err(folder, targets={"tracks": {"file": "tracks.csv", "time_unit": "ms"}})
    assert "frame interval" in msg and "record_interval" in msg
    msg = _err(folder, base=base(**{"simulation.duration": 2.0}))
    assert "shorter than the longest target track" in msg
    assert "exactly one of" in _err(folder, targets={})
    msg = _err(folder, targets={"table": {"speed_mean_um_s": {"value": 10.0, "error": 1.0}}})
    assert "vector statistic" in msg and "msd" in msg
    msg = _err(
        folder,
        statistics=["speed_mean_um_s", "diffusion_um2_s"],
        targets={"table": {"speed_mean_um_s": {"value": 10.0, "error": 1.0}}},
    )
    assert "no value for statistic" in msg and "diffusion_um2_s" in msg
    msg = _err(
        folder, statistics=["speed_mean_um_s"], targets={"table": {"speed_mean_um_s": {"value": 10.0, "error": 0.0}}}
    )
    assert "error" in msg and "greater than 0" in msg


def test_table_targets(folder):
    cal = calibration_from_dict(
        calibration_dict(
            statistics=["speed_mean_um_s", "diffusion_um2_s"],
            targets={
                "table": {
                    "speed_mean_um_s": {"value": 10.9, "error": 0.5},
                    "diffusion_um2_s": {"value": 3.7, "error": 0.4},
                }
            },
        ),
        source="cal.toml",
        folder=folder,
    )
    assert list(cal.target) == [10.9, 3.7] and list(cal.sigma) == [0.5, 0.4]
    assert cal.data is None


def test_cli_bad_file_is_one_line_and_status_2(tmp_path):
    f = tmp_path / "cal.toml"
    f.write_text(
        'name = "x"\nbase = "nope.toml"\nstatistics = ["speed_mean_um_s"]\n'
        '[parameters."microswimmers.0.radius"]\nlow = 1\nhigh = 2\n'
        "[targets.table]\nspeed_mean_um_s = { value = 1, error = 1 }\n"
    )
    r = subprocess.run(
        [sys.executable, "-m", "microswim", "calibrate", str(f), "-o", str(tmp_path / "out")],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2
    assert "Traceback" not in r.stderr
    assert r.stderr.startswith("error:") and "nope.toml" in r.stderr
    assert not (tmp_path / "out").exists()


def test_the_methods_a_file_may_name_are_the_registered_ones():
    import typing

    from microswim.calibration.inference import METHODS
    from microswim.calibration.spec import Inference

    assert set(typing.get_args(Inference.model_fields["method"].annotation)) == set(METHODS)
    assert all(m.name == k for k, m in METHODS.items())
