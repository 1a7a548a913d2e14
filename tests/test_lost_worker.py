"""A Dask worker lost mid-sweep and mid-calibration: its process killed with SIGKILL on a
``LocalCluster`` of two worker processes, at a random moment while it runs a task.

Dask's scheduler hands the lost worker's tasks to the other worker (its nanny starts a new one
too); microswim records each point as its future finishes, so the sweep ends with every point
exactly once and the same results as an undisturbed sweep, and the calibration with a valid
posterior (or, were a generation lost, the same command continues it from its database).
"""

from __future__ import annotations

import os
import random
import signal
import sys
import threading
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from microswim.sweep.runner import run_sweep
from microswim.sweep.spec import sweep_from_dict

sys.path.insert(0, str(Path(__file__).parent / "sweep"))
sys.path.insert(0, str(Path(__file__).parent / "calibration"))
from cal_helpers import calibration_dict, synthetic_tracks  # noqa: E402
from sweep_helpers import sweep_dict  # noqa: E402

distributed = pytest.importorskip("distributed")


class Killer(threading.Thread):
    """Wait a random moment after ``client`` has a task running, then SIGKILL the process of a
    worker running one (the scheduler sees a lost worker). ``killed`` says it did."""

    def __init__(self, client, seed: int):
        super().__init__(daemon=True)
        self.client = client
        self.pids = client.run(os.getpid)  # worker address -> pid
        self.rng = random.Random(seed)
        self.killed = None
        self.stop = threading.Event()

    def _busy(self):
        return [w for w, keys in self.client.processing().items() if keys and w in self.pids]

    def run(self):
        while not self._busy():
            if self.stop.wait(0.01):
                return
        if self.stop.wait(self.rng.uniform(0.0, 0.5)):
            return
        busy = self._busy()
        if busy:
            self.killed = busy[0]
            os.kill(self.pids[busy[0]], signal.SIGKILL)


@pytest.fixture(scope="module")
def cluster():
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as c:
        with Client(c) as client:
            yield client


def test_a_lost_worker_mid_sweep(tmp_path, cluster):
    doc = sweep_dict(replicates=2)  # 8 runs
    doc["base"]["simulation"]["duration"] = 5.0
    sw = sweep_from_dict(doc)
    alone = run_sweep(sw, tmp_path / "alone", workers=0, progress=False)
    killer = Killer(cluster, seed=3)
    killer.start()
    try:
        res = run_sweep(sw, tmp_path / "lost", scheduler=cluster, progress=False)
    finally:
        killer.stop.set()
        killer.join()
    assert killer.killed is not None, "no worker was running a task to kill"
    files = sorted((tmp_path / "lost" / "points").glob("*.json"))
    assert len(files) == len(sw.points) == len({f.stem for f in files})  # every point, once
    assert (res.computed, res.failed) == (len(sw.points), 0)
    pd.testing.assert_frame_equal(res.table, alone.table)  # the same results as undisturbed
    assert (tmp_path / "lost" / "results.csv").read_bytes() == (tmp_path / "alone" / "results.csv").read_bytes()


def test_a_lost_worker_mid_calibration(tmp_path, cluster):
    from microswim.calibration import calibration_from_dict, run_calibration

    force = "microswimmers.0.propulsion.run_force"
    synthetic_tracks({force: 0.35}, seed=5, **{"simulation.duration": 2.0}).to_csv(tmp_path / "tracks.csv", index=False)
    d = calibration_dict(
        inference={
            "population_size": 10,
            "generations": 2,
            "budget": 80,
            "predictive": 0,
            "best_replicates": 1,
            "seed": 2,
        }
    )
    d["base"]["simulation"]["duration"] = 2.0
    d["base"]["microswimmers"][0]["count"] = 10
    cal = calibration_from_dict(d, source="lost-worker", folder=tmp_path)
    killer = Killer(cluster, seed=4)
    killer.start()
    try:
        try:
            res = run_calibration(cal, tmp_path / "out", scheduler=cluster, progress=False)
        except Exception:  # noqa: BLE001 - a generation lost with the worker: the same call continues it
            res = run_calibration(cal, tmp_path / "out", scheduler=cluster, progress=False)
    finally:
        killer.stop.set()
        killer.join()
    assert killer.killed is not None, "no worker was running a task to kill"
    post = res.posterior
    assert len(post) == 10 and post["weight"].sum() == pytest.approx(1.0)
    assert np.isfinite(post[force]).all() and post[force].between(0.1, 0.6).all()  # inside the prior
    assert [g["generation"] for g in res.summary["generations"]] == [0, 1]
    assert np.isfinite(res.summary["best"]["distance"])
