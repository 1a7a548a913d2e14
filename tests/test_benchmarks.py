"""The benchmark scripts' plumbing (not their timings: performance is measured by the scripts).

Every script in benchmarks/ runs here on a tiny case (:data:`SMOKE`), so that none can rot: it
must exit 0 and print its table; its numbers are not checked."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[1] / "benchmarks"
sys.path.insert(0, str(BENCH))
import bench_engine  # noqa: E402

#: each script of benchmarks/ -> (the arguments of its tiny case, text its output must hold); a
#: case runs in seconds once the kernels are compiled (the suite compiles them; numba caches them)
SMOKE = {
    "alternate.py": ([".", ".", "--rounds", "1", "--smoke"], "| swarm 20x5 |"),
    "bench_analysis_noise.py": (["--repeat", "1", "--duration", "2"], "| noise estimated |"),
    "bench_calibration.py": (["--repeat", "1", "--tracks", "10"], "statistics / simulation"),
    "bench_calibration_noise.py": (["--quick"], "| noise as nuisance (2 more parameters) |"),
    "bench_call_cost.py": (["--steps", "10"], "bacterium-steps per second:"),
    "bench_cluster_setup.py": (["--beads", "2", "--cells", "3", "--radius", "1.1"], "one bead's solve"),
    "bench_engine.py": (["--smoke"], "1 thread / scalar floor"),
    "bench_interleave.py": (["--smoke", "--counts", "4", "--rounds", "1"], "free 1000"),
    "bench_observation.py": (["--quick"], "observe / simulate"),
    # compiled against the reference, the same segments: the one number checked here
    "bench_statistics.py": (["--quick", "--repeats", "1"], "same segments and events: True"),
    "bench_step.py": (["--suite", "--smoke"], "scaling"),
    "crash_injection.py": (["--chains", "1", "--kills", "1", "--others", "1"], "| h5py SWMR "),
    "floor.py": ([], "scalar floor per bacterium-step"),
    "naive.py": (["--steps", "5"], "ns per bacterium-step"),
    "noise_msd.py": (["--quick", "--duration", "4"], "| 100 | 0.02, 0.05 | estimated |"),
    "noise_segmentation.py": (
        ["--seeds", "1", "--beads", "5", "--duration", "4", "--json", "{tmp}/out.json"],
        "| 2d_blind |",
    ),
}


def _row(case, threads, ns, **kw):
    return {
        "case": case,
        "threads": threads,
        "swimmers": kw.get("s", 0),
        "bacteria_per_swimmer": kw.get("b", 0),
        "free_bacteria": kw.get("f", 0),
        "bacterium_steps_per_s": 1e9 / ns,
        "ns_per_bacterium_step": ns,
        "peak_memory_mb": 1.0,
        "compile_s": 0.1,
        "state_bytes_per_bacterium": 100.0,
    }


def test_floor_script_reports_every_call_and_both_floors():
    out = subprocess.run(
        [sys.executable, str(BENCH / "floor.py"), "--json"], capture_output=True, text=True, check=True
    ).stdout
    t = json.loads(out.strip().splitlines()[-1])
    calls = ("exp", "log", "sin", "cos", "sqrt", "uniform")
    assert all(t[k] > 0 for k in calls)
    pathway = 2 * t["exp"] + t["log"]
    assert (
        abs(
            t["floor_swimmer_bacterium_step"]
            - (pathway + 4 * t["uniform"] + 2 * (t["log"] + t["sqrt"] + t["sin"] + t["cos"]))
        )
        < 1e-9
    )
    assert abs(t["floor_free_cell_step"] - (pathway + t["uniform"] + t["sin"] + t["cos"])) < 1e-9


def test_floor_script_refuses_to_run_after_numba():
    code = f"import sys, numba; sys.path.insert(0, {str(BENCH)!r}); import floor"
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert run.returncode != 0 and "before numba" in run.stderr


def test_checks_and_table_from_records():
    rows = [
        _row("swarm_1000x36", 1, 80.0, s=1000, b=36),
        _row("swarm_1000x36", 2, 60.0, s=1000, b=36),
        _row("free_channel_1e6", 1, 50.0, f=10),
        _row("free_channel_1e6", 2, 25.0, f=10),
        _row("naive", 1, 1e5, s=10, b=5),
        _row("scalar_floor_swimmer", 1, 100.0),
        _row("scalar_floor_free", 1, 50.0),
    ]
    assert bench_engine.scaling_check(rows) == "2 threads / 1 thread: swarm_1000x36 1.33x, free_channel_1e6 2.00x"
    assert bench_engine.floor_check(rows).endswith("swarm_1000x36 0.80, free_channel_1e6 1.00")
    rows[1]["bacterium_steps_per_s"] = 1e9 / 75.0
    assert "NOT SCALING" in bench_engine.scaling_check(rows)
    table = bench_engine.table(rows)
    assert "scalar_floor_free" in table and "1250" in table  # x naive of the 1-thread swarm: 1e5 / 80


def test_every_benchmark_has_a_smoke_case():
    """A script added to benchmarks/ without a tiny case here fails (non-Python files need none)."""
    assert sorted(SMOKE) == sorted(p.name for p in BENCH.glob("*.py"))


@pytest.mark.parametrize("script", sorted(SMOKE))
def test_benchmark_runs_on_a_tiny_case(script, tmp_path):
    args, expected = SMOKE[script]
    args = [a.format(tmp=tmp_path) for a in args]
    run = subprocess.run(
        [sys.executable, str(BENCH / script), *args],
        cwd=BENCH.parent,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert run.returncode == 0, run.stderr[-3000:]
    assert expected in run.stdout, run.stdout[-3000:]
