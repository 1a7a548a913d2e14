"""Files written whole or not at all: a temporary file beside the target, fsync, a rename.

A kill at any moment leaves the old file or the new one, never half of one; a temporary file is
named after the process writing it (``.NAME.PID.XXXX.tmp``), so that one a killed process left
can be told from one being written (:func:`remove_stale_tmp`). Used by sweeps, studies and
calibrations for their point files, tables and reports.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path
from typing import Any, Callable

import pandas as pd

__all__ = ["write_json", "write_text", "write_tables", "write_atomic", "remove_stale_tmp"]


def _jsonable(v):
    if isinstance(v, dict):
        return {k: _jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_jsonable(x) for x in v]
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


def _tmp_for(path: Path) -> Path:
    """A temporary file beside ``path`` named after this process (``.NAME.PID.XXXX.tmp``), so
    that one left by a killed process can be told from one being written."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.{os.getpid()}.", suffix=".tmp")
    os.close(fd)
    return Path(tmp)


def _commit(tmp: Path, path: Path) -> None:
    """fsync ``tmp`` and rename it over ``path`` (atomic), then fsync the folder."""
    fd = os.open(tmp, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)
    os.replace(tmp, path)
    try:
        fd = os.open(path.parent, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
    except OSError:
        pass


def write_json(path: Path, doc: dict[str, Any]) -> None:
    """Write ``doc`` as JSON (NaN as null) atomically (:func:`write_atomic`), so that a kill at
    any moment leaves the old file or the new one, never half of one."""
    write_atomic(Path(path), lambda p: p.write_text(json.dumps(_jsonable(doc), indent=1, allow_nan=False)))


def remove_stale_tmp(folder: Path) -> int:
    """Remove the temporary files (``.NAME.PID.XXXX.tmp``) that processes no longer running
    left in ``folder`` (a sweep killed while it wrote a file); return how many."""
    n = 0
    for p in Path(folder).glob(".*.tmp"):
        try:
            pid = int(p.name.rsplit(".", 3)[-3])
        except (ValueError, IndexError):
            continue
        try:
            os.kill(pid, 0)
            continue  # that process still runs: perhaps it is writing this file
        except ProcessLookupError:
            pass
        except PermissionError:
            continue
        p.unlink(missing_ok=True)
        n += 1
    return n


def write_atomic(path: Path, write: Callable[[Path], Any]) -> None:
    """Call ``write(tmp)`` on a temporary file beside ``path``, then rename it over ``path``."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = _tmp_for(path)
    try:
        write(tmp)
        _commit(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_text(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` atomically (:func:`write_atomic`)."""
    write_atomic(Path(path), lambda p: p.write_text(text))


def write_tables(df: pd.DataFrame, out: Path, stem: str) -> None:
    """``out/STEM.parquet`` and ``out/STEM.csv``, each written whole and renamed into place."""
    write_atomic(Path(out) / f"{stem}.parquet", lambda p: df.to_parquet(p, index=False))
    write_atomic(Path(out) / f"{stem}.csv", lambda p: df.to_csv(p, index=False))
