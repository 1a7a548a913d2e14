import json

import numpy as np
from click.testing import CliRunner

from microswim.analysis import synthetic
from microswim.analysis.cli import analyze


def _csv(tmp_path, df):
    path = tmp_path / "tracks.csv"
    df.to_csv(path, index=False)
    return path


def test_cli_csv_with_units(tmp_path):
    tr = synthetic.straight_tracks(3, 40, 0.05, 10.0, np.random.default_rng(0))
    path = _csv(tmp_path, tr.assign(t=tr.t * 1e3).drop(columns="frame"))
    out = tmp_path / "out"
    res = CliRunner().invoke(
        analyze, [str(path), "--what", "msd,speed", "-o", str(out), "--time-unit", "ms", "--no-plots"]
    )
    assert res.exit_code == 0, res.output
    doc = json.loads((out / "summary.json").read_text())
    assert abs(doc["speed_mean_um_s"] - 10.0) < 1e-9


def test_cli_parquet_frames_and_channel(tmp_path):
    tr = synthetic.straight_tracks(4, 30, 0.1, 1.0, np.random.default_rng(1))
    path = tmp_path / "tracks.parquet"
    tr.drop(columns="t").to_parquet(path)
    res = CliRunner().invoke(
        analyze,
        [
            str(path),
            "--what",
            "cmc,reversal",
            "-o",
            str(tmp_path / "o"),
            "--frame-interval",
            "0.1",
            "--box-low",
            "-200",
            "--box-high",
            "200",
        ],
    )
    assert res.exit_code == 0, res.output
    assert (tmp_path / "o" / "cmc.png").exists()


def test_cli_bad_input_is_a_clean_error(tmp_path):
    tr = synthetic.straight_tracks(2, 10, 0.1, 1.0, np.random.default_rng(2))
    runner = CliRunner()
    res = runner.invoke(analyze, [str(_csv(tmp_path, tr.drop(columns="y")))])
    assert res.exit_code == 1 and "lacks column(s) ['y']" in res.output
    assert "Traceback" not in res.output and not isinstance(res.exception, KeyError)
    res = runner.invoke(analyze, [str(_csv(tmp_path, tr)), "--what", "msd,nope"])
    assert res.exit_code == 2 and "unknown measure" in res.output
    res = runner.invoke(analyze, [str(_csv(tmp_path, tr)), "--what", "cmc"])
    assert res.exit_code == 1 and "channel walls" in res.output
    txt = tmp_path / "tracks.txt"
    txt.write_text("x")
    res = runner.invoke(analyze, [str(txt)])
    assert res.exit_code == 2 and "expected a result file" in res.output
    res = runner.invoke(analyze, [str(_csv(tmp_path, tr)), "--length-unit", "inch"])
    assert res.exit_code == 2 and "--length-unit" in res.output
    bad_nc = tmp_path / "bad.nc"
    bad_nc.write_text("not netcdf")
    res = runner.invoke(analyze, [str(bad_nc)])
    assert res.exit_code == 2 and "Traceback" not in res.output
