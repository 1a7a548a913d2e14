"""Running a scenario to a result file: progress, interruption, resumption.

``run_scenario`` first checks that the run fits (:func:`check_resources`: memory for the state
and buffers, disk and file size limit for the result), shows the progress bar, sets up, records
frame 0, then advances one recording interval at a time (one kernel call each), appending frames
and committing frames + events + a checkpoint every few seconds of wall time (atomically, see
:class:`~microswim.io.ResultWriter`: a hard kill keeps the last commit). Ctrl-C (SIGINT) or
SIGTERM asks the loop to stop at the next recording point: it commits everything recorded so
far, marks the file ``interrupted`` and raises :class:`RunInterrupted`. A full disk stops it
with :class:`~microswim.io.ResultWriteError`, the file as of its last commit. A state that turns
non-finite (inf, NaN) stops it with :class:`NonFiniteState`, naming the body and the recording
interval, the file keeping every frame before it (status "failed"). ``resume_run``
continues such a file to its end; because every random number is a function of (seed,
bacterium, step), the result equals an uninterrupted run. Both hold the file's writer lock
(:mod:`microswim.base.locking`) from before they look at it to their end: a second writer of the
same file stops at once, naming the process that writes it.
"""

from __future__ import annotations

import math
import shutil
import signal
import tempfile
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numba
import numpy as np

from .base.locking import writer_lock
from .base.progress import progress_bar
from .config import Scenario, as_scenario, scenario_from_dict
from .engine.setup import advance, init
from .engine.state import EVENT_DTYPE
from .io import ResultError, ResultWriter, frame_chunks, open_result
from .memory import available_memory


class ResourceError(ResultError):
    """A run that cannot fit in the memory or on the disk it has (checked before it starts)."""


def _size(n: float) -> str:
    for unit, k in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if n >= k:
            return f"{n / k:.3g} {unit}"
    return f"{n:.0f} B"


_UNIT_BYTES: dict[str, float] = {}


def _unit_bytes() -> dict[str, float]:
    """Bytes of state per bead, attached bacterium and free cell, measured on a tiny population
    (4 beads of 3 bacteria, 7 free cells: row counts 4, 5 = 4 + 1 (the offsets), 12 and 7, none of
    them a vector's 3) so that new state arrays are counted without a list."""
    if not _UNIT_BYTES:
        probe = scenario_from_dict(
            {
                "name": "probe",
                "simulation": {"duration": 0.01, "dt": 0.01},
                "microswimmers": [{"count": 4, "radius": 1.0, "bacteria": 3}],
                "free_bacteria": [{"count": 7}],
            }
        )
        _, st = init(probe)
        out = {"body": 0.0, "bacterium": 0.0, "free": 0.0}
        swimmer_rows = {4: "body", 5: "body", 12: "bacterium"}
        records = [(st.swimmers, swimmer_rows), (st.free, {7: "free"})]
        records += [(rec, swimmer_rows) for rec in st.options.values()]
        for obj, rows in records:
            for a in obj:
                if getattr(a, "ndim", 0) and a.shape[0] in rows:
                    out[rows[a.shape[0]]] += a.nbytes / (4 if a.shape[0] == 5 else a.shape[0])
        _UNIT_BYTES.update(out)
    return _UNIT_BYTES


#: peak memory of the state, its set-up temporaries and the kernels' work arrays, in states
#: (measured: 2.2 for 1e6 free cells, 1.7 for 1e5 beads of 6-12 bacteria)
STATE_PEAK = 2.5
#: the interpreter, NumPy, numba and the loaded kernels
BASE_MEMORY = 0.3e9


@dataclass
class Resources:
    """What a run will need (estimates, before it starts)."""

    bodies: int
    bacteria: int  # attached (at most, for a drawn number per bead) and free
    frames: int
    frame_bytes: int
    state_bytes: float
    memory_bytes: float  # peak: state, temporaries, buffered frames and the copy a commit stacks
    output_bytes: float  # the finished result file
    disk_bytes: float  # free space needed: the file and the copy a commit writes beside it

    def describe(self) -> str:
        return (
            f"about {_size(self.memory_bytes)} of memory ({self.bodies} bodies, {self.bacteria} bacteria) "
            f"and a result of about {_size(self.output_bytes)} ({self.frames} frames of {_size(self.frame_bytes)})"
        )


def estimate_resources(scenario: Scenario) -> Resources:
    """The memory and output size of ``scenario``, from its population and recording (no set-up)."""
    sim = scenario.simulation
    S = sum(g.count for g in scenario.microswimmers)
    B = sum(
        g.count
        * (
            len(g.points)
            if getattr(g, "points", None)
            else (g.bacteria if isinstance(g.bacteria, int) else max(g.bacteria))
        )
        for g in scenario.microswimmers
    )
    F = sum(g.count for g in scenario.free_bacteria)
    u = _unit_bytes()
    state = S * u["body"] + B * u["bacterium"] + F * u["free"]
    per_body = {"position": 24, "orientation": 32}
    per_bact = {"motor_state": 1, "activity": 4, "methylation": 4}
    fb = 8 + sum(per_body.get(r, 0) * (S + F) + per_bact.get(r, 0) * (B + F) for r in sim.record)
    total = int(round(sim.duration / sim.dt))
    frames = total // sim.steps_per_record + (1 if total % sim.steps_per_record else 0) + 1
    buffered = min(frames * fb, ResultWriter.BUFFER_BYTES + fb)
    events = 2 * (S + F) * EVENT_DTYPE.itemsize  # an event buffer of one recording interval (more with sticky walls)
    memory = BASE_MEMORY + STATE_PEAK * state + 2 * buffered + events
    static = 9 * (S + F) + 56 * (B + F)
    # frames as stored: chunks are whole (io.layout.frame_chunks: up to 64 frames of a variable per chunk)
    stored = 8.0 * 1024 * math.ceil(frames / 1024)
    for r in sim.record:
        n, k = (S + F, {"position": 3, "orientation": 4}[r]) if r in per_body else (B + F, None)
        ct = frame_chunks(n, k)[0]
        stored += math.ceil(frames / ct) * ct * (per_body.get(r, 0) * (S + F) + per_bact.get(r, 0) * (B + F))
    output = static + stored + 2 * state + 64e3  # the checkpoint (with its dimensions), metadata
    return Resources(S + F, B + F, frames, fb, state, memory, output, 2 * output)


def check_resources(scenario: Scenario, path: Path, *, existing_bytes: float = 0.0) -> Resources:
    """Raise :class:`ResourceError`, giving what is needed and what there is, if ``scenario``
    cannot fit in memory or its result on the disk of ``path``; else return the estimate."""
    res = estimate_resources(scenario)
    problems = []
    mem = available_memory()
    if mem is not None and res.memory_bytes > mem:
        problems.append(
            f"it needs about {_size(res.memory_bytes)} of memory for the state of {res.bodies} bodies "
            f"and {res.bacteria} bacteria and its frame buffers, but {_size(mem)} is available"
        )
    where = Path(path).resolve().parent
    while not where.exists() and where != where.parent:
        where = where.parent
    try:
        free = float(shutil.disk_usage(where).free)
    except OSError:
        free = math.inf
    need = res.disk_bytes - existing_bytes
    if need > free:
        problems.append(
            f"its result would be about {_size(res.output_bytes)} ({res.frames} frames of "
            f"{_size(res.frame_bytes)}) and needs about {_size(need)} free while a commit copies it, "
            f"but {_size(free)} is free on {where}"
        )
    try:
        import resource  # Unix only: where it is missing the limit is not checked

        fsize = resource.getrlimit(resource.RLIMIT_FSIZE)[0]
    except (ImportError, ValueError, OSError):
        fsize = -1
    if fsize not in (-1, getattr(resource, "RLIM_INFINITY", -1)) and res.output_bytes > fsize:
        problems.append(
            f"its result would be about {_size(res.output_bytes)} ({res.frames} frames of "
            f"{_size(res.frame_bytes)}), over this process's file size limit of {_size(fsize)} (ulimit -f)"
        )
    if problems:
        raise ResourceError(
            f"{scenario.name}: cannot run: "
            + "; ".join(problems)
            + " (shorten simulation.duration, record less or less often, or use fewer bodies)"
        )
    return res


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


class NonFiniteState(ResultError):
    """The state of a body turned non-finite (inf or NaN); the message says which body and when."""


def _nonfinite(state) -> str | None:
    """Which body of ``state`` first holds a non-finite position or orientation (a phrase), or None."""
    sw, fr = state.swimmers, state.free
    S = len(sw.pos)
    for what, arrays, offset, label in (
        ("microswimmer", (("position", sw.pos), ("orientation", sw.quat)), 0, "microswimmer"),
        ("free bacterium", (("position", fr.pos), ("heading", fr.e)), S, "free bacterium"),
    ):
        for name, a in arrays:
            if len(a) and not np.isfinite(a).all():
                k = int(np.flatnonzero(~np.isfinite(a).all(axis=1))[0])
                return f"body {offset + k} ({label} {k}) has a non-finite {name} {a[k].tolist()}"
    return None


def set_threads(threads: int | None) -> None:
    if threads:
        numba.set_num_threads(int(threads))


def _bar(scenario: Scenario, progress: bool):
    """The progress bar, shown before the set-up (which takes long for a large population)."""
    sim = scenario.simulation
    total = int(round(sim.duration / sim.dt))
    return progress_bar(
        total=total,
        initial=0,
        unit="s",
        unit_scale=sim.dt,
        disable=not progress,
        desc=f"{scenario.name} (setting up)",
        bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.2f}/{total:.2f} s simulated [{elapsed}<{remaining}]",
    )


def _loop(writer: ResultWriter, scenario: Scenario, params, state, path: Path, backend: str, bar) -> None:
    sim = scenario.simulation
    total = int(round(sim.duration / sim.dt))
    spr = sim.steps_per_record
    bar.set_description_str(scenario.name, refresh=False)
    bar.n = state.step
    bar.refresh()
    with _stop_on_signals() as flag:
        try:
            while state.step < total:
                n = min(spr, total - state.step)
                t0 = state.step * sim.dt
                events = advance(params, state, n, backend)
                bad = _nonfinite(state)  # reads the state only: the run's numbers are unchanged
                if bad is not None:
                    msg = (
                        f"{scenario.name}: the state turned non-finite between t = {t0:g} s and "
                        f"t = {state.step * sim.dt:g} s: {bad}"
                    )
                    writer.fail(msg)
                    raise NonFiniteState(
                        f"{msg}; {path} keeps every frame up to t = {t0:g} s (status 'failed'); a smaller "
                        f"simulation.dt or other parameters may keep it finite"
                    )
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


def run_scenario(
    scenario: Scenario | dict | str | Path,
    path: str | Path,
    *,
    backend: str = "numba",
    threads: int | None = None,
    progress: bool = True,
    overwrite: bool = False,
    flush_seconds: float = 5.0,
    check: bool = True,
) -> Path:
    """Simulate ``scenario`` and write the result file ``path``; return the path.

    With ``check`` (the default) a run whose memory or result cannot fit (:func:`check_resources`)
    stops before it starts with :class:`ResourceError`. ``scenario`` may also be a dict of its
    sections or the path of a TOML file (:func:`microswim.config.as_scenario`)."""
    scenario = as_scenario(scenario)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    # one writer at a time (microswim.base.locking): taken before anything here is read or changed
    with writer_lock(path, ResultError, what="result file"):
        if path.exists() and not overwrite:
            raise ResultError(
                f"{path} exists; pass overwrite (CLI: --overwrite) to replace it, or --resume to continue it"
            )
        if check:
            check_resources(scenario, path, existing_bytes=path.stat().st_size if path.exists() else 0.0)
        set_threads(threads)
        bar = _bar(scenario, progress)
        try:
            params, state = init(scenario)
            bad = _nonfinite(state)
            if bad is not None:  # before anything is written
                raise NonFiniteState(f"{scenario.name}: the initial state is not finite: {bad}")
            writer = ResultWriter.create(path, scenario, state, flush_seconds)
        except BaseException:
            bar.close()
            raise
        _loop(writer, scenario, params, state, path, backend, bar)
    return path


def resume_run(
    path: str | Path,
    *,
    backend: str = "numba",
    threads: int | None = None,
    progress: bool = True,
    flush_seconds: float = 5.0,
    check: bool = True,
) -> Path:
    """Continue an interrupted result file to the end of its scenario."""
    path = Path(path)
    if not path.parent.is_dir():
        raise ResultError(f"result file not found: {path}")
    with writer_lock(path, ResultError, what="result file"):
        writer = ResultWriter.reopen(path, flush_seconds)
        scenario = writer.scenario
        if check:
            check_resources(scenario, path, existing_bytes=path.stat().st_size)
        set_threads(threads)
        bar = _bar(scenario, progress)
        try:
            params, state = init(scenario)
            writer.restore(state)
        except BaseException:
            bar.close()
            raise
        _loop(writer, scenario, params, state, path, backend, bar)
    return path


def simulate(
    scenario: Scenario | dict | str | Path,
    *,
    backend: str = "numba",
    threads: int | None = None,
    progress: bool = False,
):
    """Run ``scenario`` (a Scenario, a dict of its sections or a TOML file's path) and return its
    result as an in-memory ``xarray.Dataset``."""
    scenario = as_scenario(scenario)
    with tempfile.TemporaryDirectory() as tmp:
        path = run_scenario(scenario, Path(tmp) / "run.nc", backend=backend, threads=threads, progress=progress)
        with open_result(path) as ds:
            return ds.load()


__all__ = [
    "run_scenario",
    "resume_run",
    "simulate",
    "RunInterrupted",
    "NonFiniteState",
    "ResourceError",
    "Resources",
    "estimate_resources",
    "check_resources",
    "available_memory",
]
