"""One writer per result: an advisory lock on a result file, a sweep or a calibration folder.

A writer (``microswim run -o``, ``--overwrite``, ``--resume``; ``microswim sweep``, ``optimize``,
``calibrate``, ``reproduce`` for their folder) takes :func:`writer_lock` before it reads or
changes anything there, and holds it to its end. A second writer finds it held and stops at
once with one line naming the path and the process that holds it (the CLI exits with status
2); the first is not touched.

The lock is ``flock(LOCK_EX | LOCK_NB)`` on a small file: ``.NAME.lock`` beside a result file
(the result itself is replaced by a rename at every commit, so it cannot carry the lock), or
``DIR/.microswim.lock`` in a folder. The holder writes its pid into it. The system releases
the lock when the holder ends, however it ends (a kill leaves no stale lock: the file may stay,
but unlocked, and the next writer takes it); a clean end removes the file. Readers (``info``,
``analyze``, ``view``, xarray) take no lock and read as before. The descriptor is not inherited
by spawned workers (Python's descriptors are non-inheritable), so a worker cannot keep the
lock after its writer ended.

Where the system has no ``flock`` (no :mod:`fcntl`) or the filesystem refuses it (some network
filesystems: ``ENOLCK``), writing goes on unlocked, as before this lock existed.
"""

from __future__ import annotations

import errno
import functools
import inspect
import os
from pathlib import Path

try:
    import fcntl
except ImportError:  # pragma: no cover - not POSIX
    fcntl = None

__all__ = ["WriterLock", "writer_lock", "lock_path", "folder_writer"]

#: the lock file of a folder
DIR_LOCK = ".microswim.lock"


def lock_path(target: Path, directory: bool = False) -> Path:
    """The lock file of a result file (``.NAME.lock`` beside it) or of a folder (inside it)."""
    target = Path(target)
    return target / DIR_LOCK if directory else target.with_name(f".{target.name}.lock")


def _holder(fd: int) -> str:
    try:
        os.lseek(fd, 0, os.SEEK_SET)
        text = os.read(fd, 64).decode("ascii", "replace").strip()
        pid = int(text)
    except (OSError, ValueError):
        return "another process"
    return f"process {pid}"


class WriterLock:
    """A held lock (:func:`writer_lock`); :meth:`release` (or leaving the ``with`` block) lets it go."""

    def __init__(self, path: Path, fd: int | None):
        self.path = path
        self._fd = fd

    @property
    def held(self) -> bool:
        return self._fd is not None

    def release(self) -> None:
        if self._fd is None:
            return
        try:
            if _same_file(self.path, self._fd):
                self.path.unlink(missing_ok=True)  # while still locked: no one holds the name meanwhile
        except OSError:
            pass
        os.close(self._fd)  # releases the lock
        self._fd = None

    def __enter__(self) -> "WriterLock":
        return self

    def __exit__(self, *exc) -> None:
        self.release()


def _same_file(path: Path, fd: int) -> bool:
    try:
        a, b = os.stat(path), os.fstat(fd)
    except OSError:
        return False
    return (a.st_dev, a.st_ino) == (b.st_dev, b.st_ino)


def writer_lock(target: str | Path, error: type[Exception], *, directory: bool = False, what: str = "") -> WriterLock:
    """Take the writer's lock of ``target`` (a result file, or with ``directory`` a folder, which
    must exist), or raise ``error`` with one line naming ``target`` and the process holding it.

    ``what`` names the target in that line ("sweep folder", ...)."""
    target = Path(target)
    lp = lock_path(target, directory)
    if fcntl is None:
        return WriterLock(lp, None)
    while True:
        fd = os.open(lp, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as e:
            if e.errno not in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
                os.close(fd)  # no flock on this filesystem: unlocked, as before
                return WriterLock(lp, None)
            holder = _holder(fd)
            os.close(fd)
            raise error(
                f"{(what + ' ') if what else ''}{target} is being written by {holder} (it holds {lp}); "
                "wait for it to end or stop it, or write elsewhere"
            ) from None
        if not _same_file(lp, fd):  # its last holder removed it between our open and our lock
            os.close(fd)
            continue
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode())
        return WriterLock(lp, fd)


def folder_writer(param: str, error: type[Exception], what: str):
    """Decorate a function that writes the folder given as its argument ``param``: it creates
    the folder and holds its :func:`writer_lock` while the function runs."""

    def deco(fn):
        sig = inspect.signature(fn)

        @functools.wraps(fn)
        def wrapper(*args, **kwargs):
            out = Path(sig.bind(*args, **kwargs).arguments[param])
            out.mkdir(parents=True, exist_ok=True)
            with writer_lock(out, error, directory=True, what=what):
                return fn(*args, **kwargs)

        return wrapper

    return deco
