"""Running a scenario to a result file: progress, interruption, resumption.

``run_scenario`` records frame 0, then advances one recording interval at a time (one kernel
call each), appending frames and flushing frames + events + a checkpoint every few seconds of
wall time. Ctrl-C (SIGINT) or SIGTERM asks the loop to stop at the next recording point: it
flushes everything recorded so far, marks the file ``interrupted`` and raises
:class:`RunInterrupted`. ``resume_run`` continues such a file to its end; because every random
number is a function of (seed, bacterium, step), the result equals an uninterrupted run.
"""

from __future__ import annotations

import signal
import tempfile
from contextlib import contextmanager
from pathlib import Path


from .config import Scenario
from .engine import advance, init
from .io import ResultError, ResultWriter, open_result


class RunInterrupted(Exception):
    """The run was stopped by a signal; everything up to ``time`` (s) is in ``path``."""

    def __init__(self, path: Path, time: float):
        super().__init__(f"interrupted at t = {time:g} s; everything recorded so far is in {path}")
        self.path = path
        self.time = time

    def __reduce__(self):  # picklable, so that it can cross a process pool
        return (type(self), (self.path, self.time))


@contextmanager
def _stop_on_signals():
    """Turn the first SIGINT/SIGTERM into a stop request; a second SIGINT interrupts at once."""
    flag = {"stop": False}

    def handler(signum, frame):
        if flag["stop"] and signum == signal.SIGINT:
            raise KeyboardInterrupt
        flag["stop"] = True

    old = {}
    try:
        for sig in (signal.SIGINT, signal.SIGTERM):
            old[sig] = signal.signal(sig, handler)
    except ValueError:  # not the main thread: no signal handling
        pass
    try:
        yield flag
    finally:
        for sig, h in old.items():
            signal.signal(sig, h)


def set_threads(threads: int | None) -> None:
    if threads:
        import numba

        numba.set_num_threads(int(threads))


def _loop(writer: ResultWriter, scenario: Scenario, params, state, path: Path, backend: str, progress: bool) -> None:
    sim = scenario.simulation
    total = int(round(sim.duration / sim.dt))
    spr = sim.steps_per_record
    from tqdm.auto import tqdm

    bar = tqdm(total=total, initial=state.step, unit="s", unit_scale=sim.dt, disable=not progress,
               desc=scenario.name, bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.2f}/{total:.2f} s simulated [{elapsed}<{remaining}]")
    with _stop_on_signals() as flag:
        try:
            while state.step < total:
                n = min(spr, total - state.step)
                events = advance(params, state, n, backend)
                writer.append(state, events)
                bar.update(n)
                if flag["stop"]:
                    writer.flush(state, status="interrupted")
                    raise RunInterrupted(path, state.step * sim.dt)
                writer.maybe_flush(state)
            writer.flush(state, status="complete")
        finally:
            bar.close()
            writer.close()


def run_scenario(scenario: Scenario, path: str | Path, *, backend: str = "numba", threads: int | None = None,
                 progress: bool = True, overwrite: bool = False, flush_seconds: float = 5.0) -> Path:
    """Simulate ``scenario`` and write the result file ``path``; return the path."""
    path = Path(path)
    if path.exists() and not overwrite:
        raise ResultError(f"{path} exists; pass overwrite (CLI: --overwrite) to replace it, or --resume to continue it")
    path.parent.mkdir(parents=True, exist_ok=True)
    set_threads(threads)
    params, state = init(scenario)
    writer = ResultWriter.create(path, scenario, state, flush_seconds)
    _loop(writer, scenario, params, state, path, backend, progress)
    return path


def resume_run(path: str | Path, *, backend: str = "numba", threads: int | None = None, progress: bool = True,
               flush_seconds: float = 5.0) -> Path:
    """Continue an interrupted result file to the end of its scenario."""
    path = Path(path)
    writer = ResultWriter.reopen(path, flush_seconds)
    scenario = writer.scenario
    set_threads(threads)
    params, state = init(scenario)
    writer.restore(state)
    _loop(writer, scenario, params, state, path, backend, progress)
    return path


def simulate(scenario: Scenario, *, backend: str = "numba", threads: int | None = None, progress: bool = False):
    """Run ``scenario`` and return its result as an in-memory ``xarray.Dataset``."""
    with tempfile.TemporaryDirectory() as tmp:
        path = run_scenario(scenario, Path(tmp) / "run.nc", backend=backend, threads=threads, progress=progress)
        with open_result(path) as ds:
            return ds.load()


__all__ = ["run_scenario", "resume_run", "simulate", "RunInterrupted"]
