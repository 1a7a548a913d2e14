"""Worker processes that end with the process that started them.

A ``concurrent.futures.ProcessPoolExecutor`` worker blocks on a pipe read of its call queue;
the pipe's write end is held by every worker too (a ``multiprocessing.Queue`` carries both
ends), so a parent killed with SIGKILL (out of memory, a cluster's pre-emption, a closed
terminal) leaves its workers waiting for ever, each holding its memory. Every pool microswim
starts (sweeps, ``optimize``, ``calibrate``, ``reproduce``) therefore runs :func:`die_with_parent`
in each worker before anything else:

- Linux: ``prctl(PR_SET_PDEATHSIG, SIGKILL)`` (through ctypes, from libc): the kernel kills
  the worker the instant its parent ends, however it ends, with nothing to run in the worker
  (a worker deep in a compiled kernel, or ignoring SIGTERM, dies too). The kernel sends it when
  the *thread* that started the worker ends; microswim submits work, which starts the workers
  (on demand, ``spawn``), from the thread that opened the pool and closes the pool before that
  thread ends.
- everywhere else (macOS, the BSDs; or a Linux whose libc cannot be loaded): a daemon thread in
  the worker compares ``os.getppid()`` with the parent's pid every :data:`WATCH_SECONDS` and
  ends the worker (``os._exit``) when it changed (the orphan was adopted by init or a
  subreaper). Python threads run while the main thread is in a numba kernel (numba releases
  the GIL), so the watch fires within a fraction of a second there too.

Both start by checking that the parent is still there: one killed between starting the worker
and the initializer has already handed it to init. The pools' initializer is :func:`init_worker`
of this light module (standard library only), which imports the pool's own initializer by name
only afterwards: a spawned worker unpickles its initializer before running it, and the heavy
imports (the engine, the analysis: seconds on a loaded machine) then come after the worker is
tied to its parent, not before.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import importlib
import os
import signal
import sys
import threading
import time

__all__ = ["die_with_parent", "init_worker", "WATCH_SECONDS"]

#: how often the fallback watch checks the parent, s
WATCH_SECONDS = 0.25
PR_SET_PDEATHSIG = 1  # <linux/prctl.h>


def _pdeathsig() -> bool:
    """Ask Linux to SIGKILL this process when its parent ends; whether that worked."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
        return libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0) == 0
    except (OSError, AttributeError):
        return False


def _watch(parent: int) -> None:
    while True:
        time.sleep(WATCH_SECONDS)
        if os.getppid() != parent:
            os._exit(1)


def die_with_parent(parent: int, means: str = "auto") -> str:
    """Make this process end when ``parent`` (its parent's pid, taken in the parent) ends; return
    the means used ("pdeathsig" or "watch"). Call it first in a pool worker's initializer.
    ``means="watch"`` uses the fallback watch even on Linux (to test it)."""
    how = "pdeathsig" if means == "auto" and _pdeathsig() else "watch"
    if os.getppid() != parent:  # the parent died before the signal was asked for
        os._exit(1)
    if how == "watch":
        threading.Thread(target=_watch, args=(parent,), name="microswim-parent-watch", daemon=True).start()
    return how


def init_worker(parent: int, then: str | None = None, *args) -> None:
    """A pool worker's initializer: :func:`die_with_parent`, then ``then`` ("module:function",
    imported only now) with ``args``."""
    die_with_parent(parent)
    if then:
        module, name = then.split(":")
        getattr(importlib.import_module(module), name)(*args)
