"""Workers die with their parent: the parent of each of microswim's process pools is killed
with SIGKILL (only the parent, not its process group) at a random moment after its workers
exist, and no process it started may be left a few seconds later.

The pools: :func:`microswim.base.pool.open_pool` (``sweep``, ``optimize``, ``calibrate``: pyabc's
sampler and Optuna's trials run on it) and :func:`microswim.studies.common.make_pool`
(``reproduce``), each from a small parent script; ``microswim sweep`` itself (the case the issue
met); and the fallback watch on the parent pid (used where Linux's parent-death signal is not
available), forced on here. Without :mod:`microswim.base.workers` every one of these leaves its
workers blocked on their call queue for ever.
"""

from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import psutil
import pytest

sys.path.insert(0, str(Path(__file__).parent / "sweep"))
from sweep_helpers import sweep_file  # noqa: E402

SRC = str(Path(__file__).resolve().parents[1] / "src")

#: a parent that opens the pool and keeps every worker busy (sleeping tasks) or idle
PARENTS = {
    "open_pool": """
        import time
        from microswim.base.pool import open_pool, stream
        with open_pool(2) as pool:
            for _ in stream(pool, time.sleep, [60.0] * 3):
                pass
    """,
    "make_pool": """
        import time
        from microswim.studies.common import make_pool
        ex = make_pool(2)
        futures = [ex.submit(time.sleep, 60.0) for _ in range(3)]
        time.sleep(120)
    """,
    "watch": """
        import concurrent.futures as cf, multiprocessing, os, time
        from microswim.base.workers import die_with_parent
        ex = cf.ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn"),
                                    initializer=die_with_parent, initargs=(os.getpid(), "watch"))
        futures = [ex.submit(time.sleep, 60.0) for _ in range(2)]
        time.sleep(120)
    """,
}


def _env() -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([SRC, env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    return env


def _alive(p: psutil.Process) -> bool:
    try:
        return p.is_running() and p.status() != psutil.STATUS_ZOMBIE  # a zombie is dead, awaiting its reaper
    except psutil.NoSuchProcess:
        return False


def _kill_parent_count_survivors(args: list[str], n_workers: int, seed: int, cwd: Path) -> tuple[int, list[str]]:
    """Start ``args``; once ``n_workers`` processes of it exist, wait a random moment, SIGKILL
    the parent alone; return (how many processes it had started, those alive 60 s later)."""
    proc = subprocess.Popen(
        args, cwd=cwd, env=_env(), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True
    )  # a group of its own: the clean-up below reaches survivors
    try:
        parent = psutil.Process(proc.pid)
        t0 = time.monotonic()
        while len(parent.children(recursive=True)) < n_workers:
            assert proc.poll() is None, proc.stderr.read().decode()
            assert time.monotonic() - t0 < 120, "the workers never started"
            time.sleep(0.02)
        # at a random moment: while the workers import microswim, run their initializer, or wait
        time.sleep(random.Random(seed).uniform(0.0, 2.5))
        started = parent.children(recursive=True)
        assert proc.poll() is None, proc.stderr.read().decode()
        assert len(started) >= n_workers, [" ".join(p.cmdline()) for p in started]
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        # a bound on how long the deaths may take (a worker killed while it starts ends when its
        # initializer runs), not a timing: the loop ends as soon as they are gone
        deadline = time.monotonic() + 60.0
        while any(_alive(p) for p in started) and time.monotonic() < deadline:
            time.sleep(0.05)
        survivors = []
        for p in started:
            if _alive(p):
                try:
                    survivors.append(" ".join(p.cmdline())[:120])
                except psutil.Error:
                    pass
        return len(started), survivors
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)  # whatever survived (a failing test leaks nothing)
        except (ProcessLookupError, PermissionError):
            pass
        proc.stderr.close()


@pytest.mark.parametrize("pool", sorted(PARENTS))
def test_a_killed_parent_leaves_no_worker(tmp_path, pool):
    # -c: spawned workers have no main module to import again
    code = textwrap.dedent(PARENTS[pool])
    n, survivors = _kill_parent_count_survivors(
        [sys.executable, "-c", code], 2, seed=sorted(PARENTS).index(pool), cwd=tmp_path
    )
    assert n >= 2
    assert survivors == [], f"{len(survivors)} of {n} processes outlived their parent: {survivors}"


def test_a_killed_sweep_leaves_no_worker(tmp_path):
    spec = sweep_file(tmp_path, replicates=3, duration=30.0)  # each point runs long: the kill finds workers busy
    args = [
        sys.executable,
        "-m",
        "microswim",
        "sweep",
        str(spec),
        "-o",
        str(tmp_path / "out"),
        "--workers",
        "2",
        "--no-progress",
    ]
    n, survivors = _kill_parent_count_survivors(args, 2, seed=7, cwd=tmp_path)
    assert n >= 2
    assert survivors == [], f"{len(survivors)} of {n} processes outlived their parent: {survivors}"
