"""Writing a result as the run goes: each commit builds the next version beside the file and renames it
over it (crash-safe: :mod:`microswim.io`)."""

from __future__ import annotations

import errno
import os
import shutil
import time as _time
from pathlib import Path

import h5netcdf
import h5py
import numpy as np

from ..config import Scenario, scenario_from_toml
from ..engine.options import checkpointed_arrays
from ..engine.state import EVENT_DTYPE, State
from .checkpoint import write_checkpoint
from .layout import ResultError, _attr_text, _create_layout, frame
from .read import _open


class ResultWriteError(ResultError):
    """A commit that could not be written (disk full, file size limit, I/O error); the result
    file keeps everything up to its previous commit."""


def partial_path(path: Path) -> Path:
    """Where the next commit of ``path`` is built before it is renamed over ``path``."""
    path = Path(path)
    return path.with_name(f".{path.name}.partial")


def _copy_file(src: Path, dst: Path) -> None:
    """Copy ``src`` to a new file ``dst`` inside the kernel (copy_file_range: a reflink where the
    filesystem shares blocks, else an in-kernel copy), falling back to shutil."""
    with open(src, "rb") as fi, open(dst, "xb") as fo:
        n = os.fstat(fi.fileno()).st_size
        try:
            done = 0
            while done < n:
                k = os.copy_file_range(fi.fileno(), fo.fileno(), n - done)
                if k == 0:
                    break
                done += k
            if done == n:
                return
        except (AttributeError, OSError) as e:
            if isinstance(e, OSError) and e.errno in (errno.ENOSPC, errno.EFBIG, errno.EDQUOT, errno.EIO):
                raise
        fi.seek(0)
        fo.seek(0)
        fo.truncate()
        shutil.copyfileobj(fi, fo, 1 << 20)


def _fsync(path: Path, directory: bool = False) -> None:
    fd = os.open(path, os.O_RDONLY | (getattr(os, "O_DIRECTORY", 0) if directory else 0))
    try:
        os.fsync(fd)
    except OSError:
        if not directory:
            raise
    finally:
        os.close(fd)


def _write_failure(e: BaseException) -> bool:
    """Whether ``e`` (or what it wraps) is the disk refusing a write: full, over a limit, I/O error."""
    while e is not None:
        if isinstance(e, OSError) and e.errno in (errno.ENOSPC, errno.EFBIG, errno.EDQUOT, errno.EIO):
            return True
        text = str(e)
        if any(
            k in text
            for k in (
                "No space left",
                "File too large",
                "Disk quota",
                "file write failed",
                "errno = 28",
                "errno = 27",
                "Input/output error",
            )
        ):
            return True
        e = e.__cause__ or e.__context__
    return False


class ResultWriter:
    """Appends frames to a result file; commits frames, events and a checkpoint together.

    Crash safety: the file at ``path`` is only ever replaced whole. A commit copies the last
    committed file to ``.<name>.partial`` beside it (in the kernel), appends the buffered frames,
    events and the new checkpoint there with h5netcdf, closes it (HDF5 writes all its metadata),
    fsyncs it and renames it over ``path`` (atomic on POSIX), then fsyncs the directory. A
    process killed at any instant leaves ``path`` as the complete file of the previous commit
    (plus perhaps a stale ``.partial``, removed by the next commit); the machine stopping too,
    thanks to the fsyncs. A commit costs a copy of the file; commits are spaced so that they take
    at most a tenth of the run's wall time (and at least ``flush_seconds`` apart; with
    ``flush_seconds = 0``, at every recording point, whatever it costs).

    Use :meth:`create` for a new run and :meth:`reopen` to resume one.
    """

    #: commits take at most 1 / (1 + OVERHEAD) of the wall time: the next waits OVERHEAD x the last's cost
    OVERHEAD = 9.0
    #: buffered frames beyond this many bytes are committed at once
    BUFFER_BYTES = 256 << 20

    def __init__(self, path: Path, scenario: Scenario, flush_seconds: float, frames: int = 0, events: int = 0):
        self.path = Path(path)
        self.scenario = scenario
        self.record = scenario.simulation.record
        self.flush_seconds = flush_seconds
        self.frames_committed = frames
        self.events_committed = events
        self._frames: list[tuple[float, dict]] = []
        self._events: list[np.ndarray] = []
        self._buffered = 0
        self._last_flush = _time.monotonic()
        self._last_cost = 0.0
        self._failure = ""
        self.commits = 0
        self.committed_time = 0.0  # s, simulated time of the last committed frame

    # -- creation ---------------------------------------------------------------------------
    @classmethod
    def create(cls, path: Path, scenario: Scenario, state: State, flush_seconds: float = 5.0) -> "ResultWriter":
        w = cls(path, scenario, flush_seconds)
        w.append(state, np.empty(0, EVENT_DTYPE))
        w._commit(state, "running", lambda f: _create_layout(f, scenario, state))
        return w

    @classmethod
    def reopen(cls, path: Path, flush_seconds: float = 5.0) -> "ResultWriter":
        """Open an interrupted run for appending; anything after its last committed frame is dropped."""
        path = Path(path)
        with _open(path, "r") as f:
            try:
                scenario = scenario_from_toml(str(f.attrs["scenario_toml"]), source=f"{path} (scenario_toml)")
            except ValueError as e:  # ScenarioError: written by a version with other fields
                version = _attr_text(f.attrs.get("microswim_version", "unknown"))
                raise ResultError(
                    f"cannot resume {path}: its scenario (written by microswim {version}) is not "
                    f"valid for this version: {' '.join(str(e).split())[:300]}"
                ) from None
            if _attr_text(f.attrs.get("status", "")) == "failed":
                raise ResultError(
                    f"cannot resume {path}: its run failed ({_attr_text(f.attrs.get('failure', ''))}); "
                    "resuming would fail the same way: change the scenario and run it again"
                )
            n = int(f.attrs["frames_committed"])
            ne = int(f.attrs["events_committed"])
            t = float(f.variables["time"][n - 1]) if n else 0.0
        w = cls(path, scenario, flush_seconds, n, ne)
        w.committed_time = t
        return w

    def restore(self, state: State) -> State:
        """Overwrite the dynamic parts of a freshly initialised ``state`` from the checkpoint."""
        with _open(self.path, "r") as f:
            if "checkpoint" not in f.groups:
                raise ResultError(f"{self.path}: a microswim result without a checkpoint group; it cannot be resumed")
            g = f["checkpoint"]
            version = f.attrs.get("microswim_version", "unknown")
            for key, target, optional in checkpointed_arrays(state):
                if key not in g.variables and optional:
                    continue  # constant in the run that wrote it: the freshly initialised value is right
                if key not in g.variables or g.variables[key].shape != target.shape:
                    raise ResultError(
                        f"{self.path}: its checkpoint lacks '{key}' (written by microswim {version}); "
                        f"this version cannot resume it: run the scenario again"
                    )
                target[...] = g.variables[key][...]
            if "step" not in g.attrs:
                raise ResultError(
                    f"{self.path}: its checkpoint has no step (written by microswim {version}); "
                    f"this version cannot resume it: run the scenario again"
                )
            state.step = int(g.attrs["step"])
        return state

    # -- appending --------------------------------------------------------------------------
    def append(self, state: State, events: np.ndarray) -> None:
        fr = frame(state, self.record)
        self._frames.append((state.step * self.scenario.simulation.dt, fr))
        self._buffered += sum(a.nbytes for a in fr.values())
        if len(events):
            self._events.append(events)
            self._buffered += events.nbytes

    def due(self) -> bool:
        if self.flush_seconds <= 0:
            return True  # every recording point (slow; for tests)
        wait = max(self.flush_seconds, self.OVERHEAD * self._last_cost)
        return _time.monotonic() - self._last_flush >= wait or self._buffered >= self.BUFFER_BYTES

    def maybe_flush(self, state: State) -> None:
        if self.due():
            self.flush(state)

    def flush(self, state: State, status: str | None = None) -> None:
        """Commit the buffered frames and events with the checkpoint of ``state`` (the last frame's)."""
        self._commit(state, status, None)

    def fail(self, message: str) -> None:
        """Commit the buffered frames and events (every frame before the state went bad) with
        ``status = "failed"`` and ``failure = message``, leaving the checkpoint as it was: the
        file cannot be resumed (it would fail the same way)."""
        self._failure = message
        self._commit(None, "failed", None)

    def _commit(self, state: State, status: str | None, layout) -> None:
        t0 = _time.monotonic()
        tmp = partial_path(self.path)
        frames, events = self._frames, self._events
        n1 = self.frames_committed + len(frames)
        ev = np.concatenate(events) if events else np.empty(0, EVENT_DTYPE)
        e1 = self.events_committed + len(ev)
        try:
            tmp.unlink(missing_ok=True)  # a stale one from a killed commit
            if layout is None:
                _copy_file(self.path, tmp)
                # claim the space first: a full disk or a file size limit then stops the commit
                # here, not inside HDF5 (whose failing writes leave its library in a bad state)
                _reserve(tmp, tmp.stat().st_size + _growth_bound(frames, ev))
                _append_h5py(
                    tmp,
                    self.record,
                    self.frames_committed,
                    frames,
                    self.events_committed,
                    ev,
                    state,
                    {
                        "frames_committed": n1,
                        "events_committed": e1,
                        **({"status": status} if status else {}),
                        **({"failure": self._failure} if state is None else {}),
                    },
                )
            else:
                # a new file: claim its space (to fail here, not in HDF5), give it back, write it
                _reserve(tmp, _growth_bound(frames, ev) + 3 * _state_bytes(state) + 4 * 4096 * 8 + (64 << 10))
                tmp.unlink()
                with h5netcdf.File(tmp, "w") as f:
                    layout(f)
                    _append(f, self.record, self.frames_committed, frames, self.events_committed, ev)
                    write_checkpoint(f["checkpoint"], state)
                    f.attrs["frames_committed"] = n1
                    f.attrs["events_committed"] = e1
                    if status:
                        f.attrs["status"] = status
            _fsync(tmp)
            os.replace(tmp, self.path)
            _fsync(self.path.parent, directory=True)
        except BaseException as e:
            try:
                tmp.unlink(missing_ok=True)
            except OSError:
                pass
            if isinstance(e, Exception) and _write_failure(e):
                what = f"cannot write {tmp} (disk full, over a file size limit or an I/O error: {_reason(e)})"
                if layout is not None:
                    raise ResultWriteError(f"{what}; nothing was written to {self.path}") from None
                raise ResultWriteError(
                    f"{what}; {self.path} keeps every frame up to t = {self.committed_time:g} s; "
                    f"free space and run `microswim run --resume {self.path}` to continue"
                ) from None
            raise
        self.frames_committed, self.events_committed = n1, e1
        if frames:
            self.committed_time = frames[-1][0]
        self._frames, self._events, self._buffered = [], [], 0
        self.commits += 1
        self._last_flush = _time.monotonic()
        self._last_cost = self._last_flush - t0

    def close(self) -> None:
        """Nothing is held open between commits; kept for the callers' symmetry."""


def _state_bytes(state: State) -> int:
    """Bytes of the state's arrays: the core records and the options'."""
    records = (state.swimmers, state.free, *state.options.values())
    return sum(a.nbytes for rec in records for a in rec if hasattr(a, "nbytes"))


def _growth_bound(frames, ev: np.ndarray) -> int:
    """An upper bound of what appending ``frames`` and ``ev`` adds to a file: the data, one
    more chunk per variable (chunks are whole), index nodes and attributes (a margin)."""
    data = sum(a.nbytes for _, fr in frames for a in fr.values()) + 8 * len(frames)
    chunk = sum(max(a.nbytes, 1) for a in frames[0][1].values()) * 64 if frames else 0
    return int(1.05 * (data + min(chunk, 64 * (1 << 17)) + 24 * len(ev)) + (64 << 10))


def _reserve(path: Path, size: int) -> None:
    """Make ``path`` (created if missing) occupy ``size`` bytes on the disk (allocating only
    what lies past its end); HDF5 cuts the file back to its own end when it closes it. Where
    the filesystem cannot allocate ahead, nothing is reserved."""
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        start = os.fstat(fd).st_size
        if hasattr(os, "posix_fallocate") and size > start:
            try:
                os.posix_fallocate(fd, start, size - start)
            except OSError as e:
                if e.errno not in (errno.EOPNOTSUPP, errno.EINVAL, errno.ENOSYS, getattr(errno, "ENOTSUP", -1)):
                    raise
    finally:
        os.close(fd)


def _reason(e: BaseException) -> str:
    text = str(e).strip().splitlines()
    return text[-1][:200] if text else type(e).__name__


def _append_h5py(path: Path, record, n0: int, frames, e0: int, ev: np.ndarray, state: State, attrs: dict) -> None:
    """:func:`_append` and :func:`write_checkpoint` through h5py on a copy of a committed file
    (h5netcdf's bookkeeping costs ~50 ms a commit; the layout is known and fixed)."""

    n1, e1 = n0 + len(frames), e0 + len(ev)
    with h5py.File(path, "r+") as f:
        for name in ("time", *record):
            f[name].resize(n1, axis=0)
        for name in ("event", "event_time", "event_body", "event_face", "event_code"):
            f[name].resize(e1, axis=0)
        if frames:
            f["time"][n0:n1] = [t for t, _ in frames]
            for name in record:
                f[name][n0:n1] = np.stack([fr[name] for _, fr in frames])
        if len(ev):
            for k in ("time", "body", "face", "code"):
                f[f"event_{k}"][e0:e1] = ev[k]
        g = f["checkpoint"]
        for key, data, _ in checkpointed_arrays(state) if state is not None else ():
            if key not in g or g[key].shape != data.shape:
                raise ResultError(f"{path}: checkpoint variable {key} missing or of another shape")
            g[key][...] = data
        if state is not None:
            g.attrs["step"] = np.array([state.step], np.int64)  # as h5netcdf writes an integer
        for k, v in attrs.items():
            f.attrs[k] = np.array([v], np.int64) if isinstance(v, int) else v


def _append(f: h5netcdf.File, record, n0: int, frames, e0: int, ev: np.ndarray) -> None:
    """Cut the file to ``n0`` frames and ``e0`` events (what was committed), then append."""
    n1 = n0 + len(frames)
    if int(f.dimensions["time"].size) != n1:
        f.resize_dimension("time", n1)
    if frames:
        f.variables["time"][n0:n1] = [t for t, _ in frames]
        for name in record:
            f.variables[name][n0:n1] = np.stack([fr[name] for _, fr in frames])
    e1 = e0 + len(ev)
    if int(f.dimensions["event"].size) != e1:
        f.resize_dimension("event", e1)
    if len(ev):
        for k in ("time", "body", "face", "code"):
            f.variables[f"event_{k}"][e0:e1] = ev[k]
