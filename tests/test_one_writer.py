"""One writer per result (microswim.base.locking): a result file, a sweep folder and a calibration
folder being written by a real ``microswim`` process refuse a second writer with one line
naming the path and the process, exit status 2; the first ends with the same bits as alone.

The first writer is frozen with SIGSTOP while the second ones try (so that the test does not
depend on how fast either runs), then let go with SIGCONT. Readers read the file meanwhile.
A killed writer leaves no stale lock: the next one takes it.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
import xarray as xr
from click.testing import CliRunner
from conftest import walled_channel

from microswim.base.locking import lock_path, writer_lock
from microswim.cli import main
from microswim.config import scenario_from_dict
from microswim.io import ResultError, open_result
from microswim.runner import run_scenario
from microswim.sweep.runner import run_sweep
from microswim.sweep.spec import SweepError, load_sweep

sys.path.insert(0, str(Path(__file__).parent / "sweep"))
sys.path.insert(0, str(Path(__file__).parent / "calibration"))
from cal_helpers import synthetic_tracks  # noqa: E402
from sweep_helpers import sweep_file  # noqa: E402


def _start(args: list[str]) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "microswim", *args],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )


def _freeze_when(proc: subprocess.Popen, *paths: Path) -> None:
    """SIGSTOP ``proc`` as soon as every one of ``paths`` exists (written after it took its lock)."""
    t0 = time.monotonic()
    while not all(p.exists() for p in paths):
        assert proc.poll() is None, proc.stderr.read()
        assert time.monotonic() - t0 < 120, f"{paths} never appeared"
        time.sleep(0.002)
    os.kill(proc.pid, signal.SIGSTOP)
    assert proc.poll() is None, "the first writer ended before the second one could try"


def _finish(proc: subprocess.Popen) -> None:
    os.kill(proc.pid, signal.SIGCONT)
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err


def _refused(args: list[str], path: Path, pid: int) -> None:
    r = CliRunner().invoke(main, args)
    assert r.exit_code == 2, r.output
    assert "Traceback" not in r.output, r.output
    errors = [line for line in r.output.splitlines() if line.startswith("error:")]
    assert len(errors) == 1 and r.output.strip().endswith(errors[0]), r.output  # one line, the last
    assert str(path) in errors[0] and f"process {pid}" in errors[0], errors[0]


@pytest.fixture
def first_writer_cleanup():
    procs = []
    yield procs
    for p in procs:  # a failing test leaves no process behind, frozen or not
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
        p.stderr.close()


def test_a_result_file_has_one_writer(tmp_path, first_writer_cleanup):
    sc = walled_channel("one-writer", duration=8.0, seed=4)
    toml, other = tmp_path / "s.toml", tmp_path / "other.toml"
    toml.write_text(scenario_from_dict(sc).to_toml())
    other.write_text(scenario_from_dict({**sc, "simulation": {**sc["simulation"], "seed": 5}}).to_toml())
    alone = run_scenario(scenario_from_dict(sc), tmp_path / "alone.nc", progress=False, flush_seconds=0)
    path = tmp_path / "mix.nc"
    proc = _start(["run", str(toml), "-o", str(path), "--flush-seconds", "0", "--no-progress"])
    first_writer_cleanup.append(proc)
    _freeze_when(proc, path)
    # a second run -o, --overwrite, --resume: one line each, status 2
    _refused(["run", str(other), "-o", str(path), "--no-progress"], path, proc.pid)
    _refused(["run", str(other), "-o", str(path), "--overwrite", "--no-progress"], path, proc.pid)
    _refused(["run", "--resume", str(path), "--no-progress"], path, proc.pid)
    with pytest.raises(ResultError, match=f"being written by process {proc.pid}"):
        run_scenario(scenario_from_dict(sc), path, overwrite=True, progress=False)
    # readers read it meanwhile
    r = CliRunner().invoke(main, ["info", str(path)])
    assert r.exit_code == 0 and "status:            running" in r.output, r.output
    with open_result(path) as ds:
        assert ds.sizes["time"] >= 1
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        assert ds.sizes["time"] >= 1
    _finish(proc)
    assert path.read_bytes() == alone.read_bytes()  # the same bits as alone
    assert not lock_path(path).exists()  # a clean end removes the lock file


def test_a_killed_writer_leaves_no_stale_lock(tmp_path, first_writer_cleanup):
    sc = walled_channel("stale", duration=8.0, seed=4)
    toml = tmp_path / "s.toml"
    toml.write_text(scenario_from_dict(sc).to_toml())
    path = tmp_path / "k.nc"
    proc = _start(["run", str(toml), "-o", str(path), "--flush-seconds", "0", "--no-progress"])
    first_writer_cleanup.append(proc)
    _freeze_when(proc, path)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert lock_path(path).exists()  # left behind, but no longer locked
    with writer_lock(path, ResultError) as lock:
        assert lock.held
    r = CliRunner().invoke(main, ["run", "--resume", str(path), "--no-progress"])
    assert r.exit_code == 0, r.output


def _sweep_file(tmp_path: Path) -> Path:
    return sweep_file(tmp_path, replicates=2, duration=10.0)


def test_a_sweep_folder_has_one_writer(tmp_path, first_writer_cleanup):
    spec = _sweep_file(tmp_path)
    alone = tmp_path / "alone"
    run_sweep(load_sweep(spec), alone, workers=0, progress=False)
    out = tmp_path / "out"
    proc = _start(["sweep", str(spec), "-o", str(out), "--workers", "0", "--no-progress"])
    first_writer_cleanup.append(proc)
    _freeze_when(proc, out / "sweep.json")
    _refused(["sweep", str(spec), "-o", str(out), "--workers", "0", "--no-progress"], out, proc.pid)
    _refused(
        ["sweep", str(spec), "-o", str(out), "--replicates", "1", "--retry-failed", "--workers", "0", "--no-progress"],
        out,
        proc.pid,
    )
    with pytest.raises(SweepError, match=f"sweep folder {out} is being written by process {proc.pid}"):
        run_sweep(load_sweep(spec), out, workers=0, progress=False)
    _finish(proc)
    pd.testing.assert_frame_equal(pd.read_parquet(out / "results.parquet"), pd.read_parquet(alone / "results.parquet"))
    assert (out / "results.csv").read_bytes() == (alone / "results.csv").read_bytes()
    assert sorted(p.name for p in (out / "points").iterdir()) == sorted(p.name for p in (alone / "points").iterdir())
    assert not lock_path(out, directory=True).exists()


def test_a_calibration_folder_has_one_writer(tmp_path, first_writer_cleanup):
    from microswim.calibration import load_calibration, run_calibration
    from microswim.calibration.spec import CalibrationError

    synthetic_tracks({"microswimmers.0.propulsion.run_force": 0.35}, seed=5, **{"simulation.duration": 2.0}).to_csv(
        tmp_path / "tracks.csv", index=False
    )
    f = tmp_path / "cal.toml"
    f.write_text("""name = "one_writer"
statistics = ["speed_mean_um_s", "msd"]
[base]
simulation = { duration = 2.0, dt = 0.001, record_interval = 0.01, seed = 1, record = ["position"] }
microswimmers = [{ count = 10, radius = 1.1, bacteria = 1 }]
[parameters."microswimmers.0.propulsion.run_force"]
low = 0.1
high = 0.6
[targets.tracks]
file = "tracks.csv"
bootstrap = 20
[inference]
population_size = 10
generations = 2
budget = 60
predictive = 0
best_replicates = 1
""")
    out = tmp_path / "out"
    proc = _start(["calibrate", str(f), "-o", str(out), "--workers", "0", "--no-progress"])
    first_writer_cleanup.append(proc)
    _freeze_when(proc, out / "calibration.json")
    _refused(["calibrate", str(f), "-o", str(out), "--workers", "0", "--no-progress"], out, proc.pid)
    _refused(["calibrate", str(f), "-o", str(out), "--restart", "--workers", "0", "--no-progress"], out, proc.pid)
    with pytest.raises(CalibrationError, match=f"being written by process {proc.pid}"):
        run_calibration(load_calibration(f), out, workers=0, progress=False, restart=True)
    _finish(proc)
    alone = run_calibration(load_calibration(f), tmp_path / "alone", workers=0, progress=False)
    pd.testing.assert_frame_equal(pd.read_parquet(out / "posterior.parquet"), alone.posterior)
    assert json.loads((out / "summary.json").read_text())["parameters"] == alone.summary["parameters"]
    assert not lock_path(out, directory=True).exists()
