"""Tiny scenarios and picklable test simulators for the sweep tests (importable by the
spawned worker processes: pytest puts this directory on sys.path, which spawn passes on)."""

from __future__ import annotations

import copy
import json
import os
from pathlib import Path

from microswim.base.toml import dumps_toml
from microswim.runner import simulate

#: 3 beads of 3 um with 5 bacteria in a 60 x 60 x 30 um channel (x walls trap), 3 s at dt 0.01
BASE = {
    "name": "tiny",
    "simulation": {"duration": 3.0, "dt": 0.01, "record_interval": 0.1, "record": ["position"]},
    "environment": {
        "box": {"high": [60.0, 60.0, 30.0], "walls": {"x_low": "trap", "x_high": "trap"}},
        "ligand": {"kind": "linear", "low": 0.0, "gradient": 0.1},
    },
    "microswimmers": [{"count": 3, "radius": 1.5, "bacteria": 5}],
}

OBS = ["cmc_steady", "speed_mean_um_s", "drift_um_s"]


def sweep_file(folder: Path, replicates: int, duration: float) -> Path:
    """FOLDER/sweep.toml: :func:`sweep_dict` with ``replicates``, runs of ``duration`` s and a gradient
    axis of two values (its axes written as quoted dotted keys, its base inline)."""
    doc = sweep_dict(replicates=replicates)
    doc["base"]["simulation"]["duration"] = duration
    axes = doc.pop("axes")
    axes["environment.ligand.gradient"] = [0.01, 1.0]
    base = doc.pop("base")
    spec = folder / "sweep.toml"
    spec.write_text(
        dumps_toml(doc)
        + "\n[axes]\n"
        + "".join(f'"{k}" = {json.dumps(v)}\n' for k, v in axes.items())
        + dumps_toml({"base": base})
    )
    return spec


def sweep_dict(**kw):
    """A sweep dict over BASE: radius x gradient grid, 2 replicates, unless overridden."""
    d = {
        "name": "tiny_sweep",
        "base": copy.deepcopy(BASE),
        "seed": 11,
        "replicates": 2,
        "observables": list(OBS),
        "axes": {
            "microswimmers.0.radius": [1.0, 1.5],
            "environment.ligand.gradient": {"start": 0.01, "stop": 1.0, "num": 2, "log": True},
        },
    }
    d.update(kw)
    return d


class CountingSimulator:
    """Simulate on one thread and append the scenario's seed to a log file (one line per run)."""

    def __init__(self, log: Path):
        self.log = str(log)

    def __call__(self, scenario):
        with open(self.log, "a") as f:
            f.write(f"{scenario.simulation.seed}\n")
            f.flush()
            os.fsync(f.fileno())
        return simulate(scenario, threads=1)


class FailingSimulator:
    """Raise for beads of ``bad_radius`` um, simulate the others (a crash inside the engine)."""

    def __init__(self, bad_radius: float):
        self.bad_radius = bad_radius

    def __call__(self, scenario):
        if scenario.microswimmers[0].radius == self.bad_radius:
            raise FloatingPointError(f"engine blew up at radius {self.bad_radius} um")
        return simulate(scenario, threads=1)


class InterruptingSimulator:
    """Simulate ``n_ok`` runs, then raise KeyboardInterrupt (Ctrl-C) on the next."""

    def __init__(self, n_ok: int):
        self.n_ok = n_ok
        self.calls = 0

    def __call__(self, scenario):
        self.calls += 1
        if self.calls > self.n_ok:
            raise KeyboardInterrupt
        return simulate(scenario, threads=1)


def interrupted_simulator(scenario):
    """What the engine raises when Ctrl-C reaches a worker mid-run."""
    from microswim.runner import RunInterrupted

    raise RunInterrupted(Path("run.nc"), 1.5)
