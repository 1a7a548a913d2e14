"""Where the points run: in this process, a local process pool, or a Dask distributed cluster.

:func:`open_pool` gives one interface over the three; :func:`stream` keeps it busy with tasks
drawn lazily from an iterator and yields each as it finishes, so the caller writes every
result at once and can stop at any time, losing only the tasks in flight.

- ``workers=0``: in the calling process, one task at a time (debugging).
- default: ``concurrent.futures.ProcessPoolExecutor`` with ``workers`` processes (default
  the number of cores), started with the ``spawn`` method (numba's OpenMP threads do not
  survive ``fork``). Idle workers ignore SIGINT, so Ctrl-C reaches the parent, which drops
  the queued runs; the runs in flight stop at their next recording point and are not written.
  Workers end with the parent, however it ends (SIGKILL too): :mod:`microswim.base.workers`.
- ``scheduler``: a Dask scheduler address (``tcp://host:8786``) or a ``distributed.Client``.
  Every worker needs ``microswim`` installed; nothing else is shared (results travel back to
  the client, which writes the files). Each point runs single-threaded, so start the
  workers with one thread per core (``dask worker ADDRESS --nworkers N --nthreads 1``).
"""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
import os
import signal
from contextlib import contextmanager
from typing import Any, Callable, Iterable, Iterator

from .workers import init_worker

__all__ = ["Pool", "open_pool", "stream"]


def _ignore_sigint() -> None:
    """Worker initializer, after :func:`microswim.base.workers.init_worker` tied the worker to its
    parent: an idle worker ignores Ctrl-C (the parent handles it); a running simulation installs
    its own handler and stops at its next recording point."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


class Pool:
    """A pool of workers: ``submit(fn, *args)`` returns a future (``concurrent.futures`` or Dask)."""

    def __init__(self, kind: str, executor: Any, capacity: int, description: str):
        self.kind = kind
        self.executor = executor
        self.capacity = capacity
        self.description = description

    def submit(self, fn: Callable, *args) -> Any:
        if self.kind == "serial":
            fut: cf.Future = cf.Future()
            try:
                fut.set_result(fn(*args))
            except Exception as e:  # noqa: BLE001 - delivered through the future, as a pool would
                fut.set_exception(e)
            return fut
        if self.kind == "dask":
            return self.executor.submit(fn, *args, pure=False)
        return self.executor.submit(fn, *args)

    def wait(self, futures) -> set:
        """Block until at least one of ``futures`` is done; return the done ones."""
        if self.kind == "dask":
            from distributed import wait  # lazy: distributed costs 0.17 s at import (measured); Dask only

            return set(wait(list(futures), return_when="FIRST_COMPLETED").done)
        return set(cf.wait(list(futures), return_when=cf.FIRST_COMPLETED).done)

    def cancel(self, futures) -> None:
        futures = list(futures)
        if self.kind == "dask" and futures:
            self.executor.cancel(futures)
        else:
            for f in futures:
                f.cancel()


@contextmanager
def open_pool(workers: int | None = None, scheduler: Any = None) -> Iterator[Pool]:
    """Open a :class:`Pool` (see the module docstring) and close it afterwards."""
    if scheduler is not None:
        from distributed import Client  # lazy: distributed costs 0.17 s at import (measured); Dask only

        own = not isinstance(scheduler, Client)
        client = Client(scheduler) if own else scheduler
        try:
            n = sum(client.nthreads().values()) or 1
            yield Pool("dask", client, 2 * n, f"Dask cluster at {client.scheduler.address} ({n} threads)")
        finally:
            if own:
                client.close()
        return
    if workers == 0:
        yield Pool("serial", None, 1, "this process")
        return
    n = workers or os.cpu_count() or 1
    ex = cf.ProcessPoolExecutor(
        max_workers=n,
        mp_context=multiprocessing.get_context("spawn"),
        initializer=init_worker,
        initargs=(os.getpid(), f"{__name__}:_ignore_sigint"),
    )
    try:
        yield Pool("processes", ex, 2 * n, f"{n} local worker process(es)")
    finally:
        # after Ctrl-C: queued runs are dropped, running ones stop at their next recording
        # point (they got the signal too) or, if only this process was signalled, finish
        ex.shutdown(wait=True, cancel_futures=True)


def stream(pool: Pool, fn: Callable, tasks: Iterable, *args) -> Iterator[tuple[Any, Any]]:
    """Run ``fn(task, *args)`` for every task, at most ``pool.capacity`` in flight, drawing
    tasks from ``tasks`` only as room frees up; yield ``(task, future)`` as each finishes.

    Closing the generator (or an exception in the consumer) cancels the tasks in flight.
    """
    it = iter(tasks)
    pending: dict[Any, Any] = {}

    def fill():
        while len(pending) < pool.capacity:
            try:
                task = next(it)
            except StopIteration:
                return
            pending[pool.submit(fn, task, *args)] = task

    try:
        fill()
        while pending:
            for fut in pool.wait(pending):
                yield pending.pop(fut), fut
            fill()
    finally:
        pool.cancel(pending)
