"""Crash injection for ``microswim sweep`` and ``microswim reproduce``: real processes killed
with SIGKILL at random moments, then run again to the end.

After each kill: every point file there is whole and equals the uninterrupted sweep's (a point
being written when killed has no file yet, and the rerun computes it), a results table there
is readable; every figure folder there is complete and its numbers equal the uninterrupted
reproduction's. After the last rerun: results.parquet equals the uninterrupted sweep's, and the
figures and REPORT.md equal the uninterrupted reproduction's (wall times aside)."""

from __future__ import annotations

import json
import random
import re
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
from test_crash_run import cli, kill, start

from microswim.base.toml import dumps_toml
from microswim.studies import runner as studies
from microswim.sweep.runner import run_sweep
from microswim.sweep.spec import load_sweep

sys.path.insert(0, str(Path(__file__).parent / "sweep"))
from sweep_helpers import sweep_dict  # noqa: E402

VOLATILE = ("wall_time_s", "machine", "workers", "elapsed_s")


def _inline(v) -> str:
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {_inline(x)}" for k, x in v.items()) + " }"
    return json.dumps(v)  # numbers, lists of numbers, true/false


def _kill_after(args, delay: float) -> str:
    """Start ``args`` and kill it (its whole session) ``delay`` s later."""
    proc = start(args)
    t0 = time.monotonic()
    while proc.poll() is None and time.monotonic() - t0 < delay:
        time.sleep(0.005)
    return kill(proc)


def _points(d: Path) -> dict[str, dict]:
    return {p.name: json.loads(p.read_text()) for p in (d / "points").glob("*.json")}


def _same_point(a: dict, b: dict) -> bool:
    return {k: v for k, v in a.items() if k not in VOLATILE} == {k: v for k, v in b.items() if k not in VOLATILE}


def test_sweep_killed_and_rerun_equals_uninterrupted(tmp_path):
    doc = sweep_dict(replicates=3)  # 2 x 2 points x 3 replicates, each a 3 s run of 3 beads
    spec = tmp_path / "sweep.toml"
    axes = doc.pop("axes")
    base = doc.pop("base")
    spec.write_text(
        dumps_toml(doc)
        + "\n[axes]\n"
        + "".join(  # dotted axis keys quoted, as users write them
            f'"{k}" = {_inline(v)}\n' for k, v in axes.items()
        )
        + dumps_toml({"base": base})
    )
    ref = tmp_path / "ref"
    run_sweep(load_sweep(spec), ref, workers=0, progress=False)
    ref_points = _points(ref)
    assert len(ref_points) == 12
    out = tmp_path / "killed"
    args = cli("sweep", str(spec), "-o", str(out), "--workers", "0", "--no-progress")
    rng = random.Random(5)
    seen = []
    for mode in ("startup", "points", "points", "points"):
        proc = start(args)
        t0 = time.monotonic()
        if mode == "startup":  # during imports, the plan or the first point
            delay = rng.uniform(0.2, 1.5)
            while proc.poll() is None and time.monotonic() - t0 < delay:
                time.sleep(0.005)
        else:  # a few more points done, then a moment later (in the next point or its file)
            target = min(11, len(list((out / "points").glob("*.json"))) + rng.randint(1, 4))
            while (
                proc.poll() is None
                and time.monotonic() - t0 < 120
                and len(list((out / "points").glob("*.json"))) < target
            ):
                time.sleep(0.005)
            time.sleep(rng.uniform(0.0, 0.15))
        err = kill(proc)
        assert "Traceback" not in err, err
        pts = _points(out) if (out / "points").exists() else {}  # every file parses: none is half-written
        for name, rec in pts.items():
            assert _same_point(rec, ref_points[name]), name
        if (out / "results.parquet").exists():
            pd.read_parquet(out / "results.parquet")
        seen.append(len(pts))
    before = len(_points(out)) if (out / "points").exists() else 0
    proc = subprocess.run(args, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert f"computed {12 - before}, already done {before}" in proc.stdout + proc.stderr
    pd.testing.assert_frame_equal(pd.read_parquet(out / "results.parquet"), pd.read_parquet(ref / "results.parquet"))
    assert (out / "results.csv").read_text() == (ref / "results.csv").read_text()
    assert not list((out / "points").glob(".*.tmp")) and not list(out.glob(".*.tmp"))
    assert any(0 < n < 12 for n in seen), seen  # kills landed mid-sweep


def _mask(report: str) -> str:
    report = re.sub(r"wall time \d+ s", "wall time N s", report)
    report = re.sub(r"took [\d.]+ min", "took N min", report)
    report = re.sub(r"wall times: [\d.]+ min", "wall times: N min", report)
    return report


def _summary(d: Path) -> dict:
    s = json.loads((d / "summary.json").read_text())
    return {k: v for k, v in s.items() if k not in VOLATILE}


def test_reproduce_killed_and_rerun_equals_uninterrupted(tmp_path):
    figs = ["figS2", "figS3"]
    ref = tmp_path / "ref"
    studies.reproduce(
        figs, ref, quick=True, seed=2, workers=1, command="microswim reproduce figS2 figS3 --quick --seed 2 --workers 1"
    )  # as the CLI says it
    out = tmp_path / "killed"
    args = cli("reproduce", *figs, "--quick", "--seed", "2", "--workers", "1", "-o", str(out))
    rng = random.Random(6)
    for _ in range(4):
        err = _kill_after(args, rng.uniform(0.5, 4.5))
        assert "Traceback" not in err, err
        for name in figs:
            if (out / name).exists():  # a figure folder there is complete
                assert _summary(out / name) == _summary(ref / name), name
                png = (out / name / "figure.png").read_bytes()
                assert png.startswith(b"\x89PNG") and png.rstrip(b"\x00").endswith(b"IEND\xaeB`\x82"), name
        if (out / "REPORT.md").exists():
            assert json.loads((out / "run.json").read_text())["figures"] == figs
    proc = subprocess.run(args, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    for name in figs:
        assert _summary(out / name) == _summary(ref / name), name
    assert _mask((out / "REPORT.md").read_text()) == _mask((ref / "REPORT.md").read_text())
    assert not [p.name for p in out.iterdir() if p.name.startswith(".")]
