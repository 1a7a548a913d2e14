"""Before a run: the memory and output estimates, and runs that cannot fit stopped at once;
the progress bar before the set-up; a full disk (a file size limit) during a run."""

from __future__ import annotations

import copy
import resource
import subprocess
import time

import pytest
from test_crash_run import SCENARIO, assert_same_result, check_prefix, cli

import microswim.runner as runner
from microswim.config import scenario_from_dict
from microswim.engine import init
from microswim.io import partial_path


def _toml(tmp_path, d, name="s.toml"):
    p = tmp_path / name
    p.write_text(scenario_from_dict(d).to_toml())
    return p


def test_estimates_match_the_state_and_the_file(tmp_path):
    d = copy.deepcopy(SCENARIO)
    d["simulation"]["duration"] = 5.0
    d["microswimmers"][0]["bacteria"] = 3  # a fixed number: the bacteria count is exact
    sc = scenario_from_dict(d)
    est = runner.estimate_resources(sc)
    _, st = init(sc)
    records = (st.swimmers, st.free, *st.options.values())  # the core records and every option's
    state = sum(
        a.nbytes
        for rec in records
        for a in rec
        if getattr(a, "ndim", 0)  # arrays (an option's record may hold numbers too)
        and a.shape[0]
        in (st.n_bodies, len(st.swimmers.m), len(st.swimmers.radius), len(st.swimmers.radius) + 1, len(st.free.m))
    )
    assert est.bodies == st.n_bodies and est.bacteria == st.n_bacteria
    assert est.state_bytes == pytest.approx(state, rel=0.01)  # (offsets: S + 1 rows, counted as S)
    assert est.frames == 51
    path = runner.run_scenario(sc, tmp_path / "r.nc", progress=False)
    size = path.stat().st_size
    assert 0.7 * size <= est.output_bytes <= 1.5 * size, (est.output_bytes, size)
    assert est.disk_bytes == 2 * est.output_bytes  # a commit writes a copy beside the file
    assert est.memory_bytes > est.state_bytes


def _run_cli(args, timeout=60, preexec_fn=None):
    t0 = time.monotonic()
    proc = subprocess.run(cli(*args), capture_output=True, text=True, timeout=timeout, preexec_fn=preexec_fn)
    return proc, time.monotonic() - t0


def test_a_run_that_cannot_fit_stops_at_once_with_both_numbers(tmp_path):
    """The issue's example: 1e8 free cells for 1e12 s (it used to print nothing for 30 s)."""
    huge = {
        "name": "huge",
        "simulation": {"duration": 1e12, "dt": 0.001, "record_interval": 0.1},
        "free_bacteria": [{"count": 100_000_000}],
    }
    out = tmp_path / "huge.nc"
    proc, wall = _run_cli(["run", str(_toml(tmp_path, huge)), "-o", str(out)])
    assert proc.returncode == 2, proc.stderr
    assert wall < 20  # no set-up: the estimate comes first
    err = proc.stderr
    assert "Traceback" not in err
    assert "GB of memory" in err and "is available" in err  # what is needed, what there is
    assert "frames of" in err and "is free on" in err
    assert not out.exists() and not partial_path(out).exists()


def test_memory_alone_and_disk_alone(tmp_path, monkeypatch):
    many = {
        "name": "many",
        "simulation": {"duration": 0.1, "dt": 0.01, "record_interval": 0.1},
        "free_bacteria": [{"count": 10_000_000}],
    }
    monkeypatch.setattr(runner, "available_memory", lambda: 1e9)
    with pytest.raises(runner.ResourceError, match=r"needs about [\d.]+ GB of memory .* but 1 GB is available") as e:
        runner.run_scenario(scenario_from_dict(many), tmp_path / "m.nc", progress=False)
    assert "free on" not in str(e.value)
    monkeypatch.undo()
    long = {
        "name": "long",
        "simulation": {"duration": 1e9, "dt": 0.01, "record_interval": 0.1},
        "free_bacteria": [{"count": 10}],
    }
    with pytest.raises(runner.ResourceError, match=r"result would be about [\d.]+ TB \(10000000001 frames") as e:
        runner.run_scenario(scenario_from_dict(long), tmp_path / "l.nc", progress=False)
    assert "of memory" not in str(e.value) and "is free on" in str(e.value)
    assert not (tmp_path / "l.nc").exists()


def test_a_file_size_limit_is_checked_before_the_run(tmp_path):
    toml = _toml(tmp_path, SCENARIO)

    def limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (200_000, 200_000))

    proc, _ = _run_cli(["run", str(toml), "-o", str(tmp_path / "r.nc"), "--no-progress"], preexec_fn=limit)
    assert proc.returncode == 2 and "file size limit of 200 kB" in proc.stderr, proc.stderr
    assert not (tmp_path / "r.nc").exists()


def test_progress_bar_appears_before_the_set_up(tmp_path, monkeypatch, capsys):
    seen = {}
    real = runner.init

    def slow_init(scenario):
        seen["stderr"] = capsys.readouterr().err  # what the user sees while the set-up runs
        return real(scenario)

    monkeypatch.setattr(runner, "init", slow_init)
    d = copy.deepcopy(SCENARIO)
    d["simulation"]["duration"] = 0.5
    runner.run_scenario(scenario_from_dict(d), tmp_path / "r.nc", progress=True)
    assert "crash-test (setting up)" in seen["stderr"]
    assert "s simulated" in seen["stderr"]


def test_full_disk_during_a_run_keeps_the_file_and_resumes(tmp_path):
    """A file size limit reached mid-run (the disk filling): a clear error, the file intact up to
    its last commit, and --resume (with room again) gives the uninterrupted file."""
    toml = _toml(tmp_path, SCENARIO)
    whole = runner.run_scenario(scenario_from_dict(SCENARIO), tmp_path / "whole.nc", progress=False)
    out = tmp_path / "full.nc"
    limit_bytes = whole.stat().st_size // 2

    def limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit_bytes, limit_bytes))

    # --no-check: the limit is to be met during the run, as a disk filling up would be
    proc, _ = _run_cli(
        ["run", str(toml), "-o", str(out), "--no-progress", "--threads", "1", "--flush-seconds", "0", "--no-check"],
        timeout=300,
        preexec_fn=limit,
    )
    err = proc.stderr
    assert proc.returncode == 2, err
    assert err.strip().count("\n") == 0 and "Traceback" not in err and "Exception ignored" not in err, err
    assert "File too large" in err and "keeps every frame up to t =" in err and "--resume" in err, err
    n = check_prefix(out, whole)
    assert 1 < n < 401
    assert f"t = {(n - 1) * 0.1:g} s" in err
    assert not partial_path(out).exists()
    proc, _ = _run_cli(["run", "--resume", str(out), "--no-progress", "--threads", "1"], timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert_same_result(out, whole)
