"""Running a sweep: one point file per finished run, then the tidy results table.

Layout of the output directory::

    DIR/sweep.json           the plan: spec, base scenario, every point with its seed and identity
    DIR/points/<id>.json     one per finished run (id = Scenario.identity() of the point's full
                             scenario, seed included): params, replicate, seed, status
                             ("ok" | "failed"), observables, error, the scenario itself
    DIR/results.parquet      one row per point and replicate (also results.csv)

A point file is written (atomically: a temporary file, fsync, a rename) the moment its run
finishes, so Ctrl-C, a crash or SIGKILL loses only the runs in flight and never leaves half a
point file (nor half a results table: those are renamed into place too), and running the same
sweep again computes only what is missing: a point counts as done when its file exists with
status "ok" and every requested observable, or with status "failed" (unless ``retry_failed``).
One sweep writes a folder at a time (``DIR/.microswim.lock``, :mod:`microswim.base.locking`); a
second one there stops at once with :class:`SweepError` naming the process that holds it.
A run that raises is recorded as failed with its error and the sweep goes on.
"""

from __future__ import annotations

import functools
import json
import math
import time
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterable

import pandas as pd

from .. import __version__
from ..base.files import remove_stale_tmp, write_json, write_tables
from ..base.locking import folder_writer
from ..base.pool import open_pool, stream
from ..base.progress import progress_bar
from ..config import scenario_from_dict
from ..runner import RunInterrupted, simulate
from .observables import compute_observables
from .posterior import write_predictive
from .spec import Point, Sweep, SweepError, load_sweep

__all__ = [
    "PointInterrupted",
    "SweepResult",
    "run_point",
    "run_sweep",
    "results_table",
    "default_simulator",
    "write_json",
    "read_point",
    "run_points",
    "remove_stale_tmp",
]


class PointInterrupted(Exception):
    """A run stopped by Ctrl-C in a worker (sent back in place of the engine's
    ``RunInterrupted``, which does not survive pickling); the run is not recorded."""


def default_simulator(scenario):
    """Simulate in memory on one thread (a pool runs one point per core)."""
    return simulate(scenario, threads=1)


def run_point(task: dict[str, Any], simulator: Callable | None = None) -> dict[str, Any]:
    """Run one point (in a worker) and return its record (see the module docstring).

    ``task`` holds ``scenario`` (a scenario dict), ``observables`` and the point's metadata
    (copied into the record). ``simulator(scenario) -> xarray.Dataset`` defaults to
    :func:`default_simulator`. Any exception of the simulation becomes ``status = "failed"``
    with its message; an interruption (Ctrl-C) raises :class:`PointInterrupted`.
    """
    simulator = simulator or default_simulator
    rec = {k: v for k, v in task.items() if k != "scenario"}
    rec.update(
        status="ok",
        error=None,
        observables={},
        observable_errors={},
        warnings=[],
        microswim_version=__version__,
        scenario=task["scenario"],
    )
    t0 = time.perf_counter()
    try:
        ds = simulator(scenario_from_dict(task["scenario"]))
    except RunInterrupted as e:
        raise PointInterrupted(str(e)) from None
    except Exception as e:  # noqa: BLE001 - recorded as a failed point; the sweep goes on
        rec.update(
            status="failed", error=f"{type(e).__name__}: {e}", observables={n: math.nan for n in task["observables"]}
        )
    else:
        rec["observables"], rec["observable_errors"], rec["warnings"] = compute_observables(ds, task["observables"])
    rec["elapsed_s"] = time.perf_counter() - t0
    return rec


def read_point(path: Path) -> dict[str, Any] | None:
    """A point file's record (nulls back to NaN), or None if it is missing or unreadable."""
    try:
        rec = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    rec["observables"] = {k: math.nan if v is None else v for k, v in rec.get("observables", {}).items()}
    return rec


def _done(rec: dict[str, Any] | None, observables, retry_failed: bool) -> bool:
    if rec is None:
        return False
    if rec.get("status") == "failed":
        return not retry_failed
    return rec.get("status") == "ok" and all(n in rec["observables"] for n in observables)


def _task(p: Point, observables) -> dict[str, Any]:
    return {
        "identity": p.identity,
        "index": p.index,
        "params": p.params,
        "replicate": p.replicate,
        "seed": p.seed,
        **({"sample": p.sample} if p.sample else {}),
        "observables": list(observables),
        "scenario": p.scenario.to_dict(),
    }


def run_points(pool, tasks: Iterable[dict], points_dir: Path, simulator, on_record: Callable) -> None:
    """Run ``tasks`` on ``pool``, writing ``points_dir/<identity>.json`` for each as it
    finishes and calling ``on_record(record)``. A task that fails outside the simulation
    (e.g. a Dask worker killed by memory) is recorded as failed too; a dead local process
    pool stops the run with :class:`SweepError` (what finished is kept)."""
    fn = functools.partial(run_point, simulator=simulator) if simulator else run_point
    for task, fut in stream(pool, fn, tasks):
        err = fut.exception()
        if isinstance(err, (PointInterrupted, KeyboardInterrupt)):
            raise KeyboardInterrupt
        if isinstance(err, BrokenProcessPool):
            raise SweepError(
                f"a worker process died ({err}); finished points are saved in {points_dir}, "
                f"run the same command again to continue"
            )
        if err is not None:
            rec = {k: v for k, v in task.items() if k != "scenario"}
            rec.update(
                status="failed",
                error=f"{type(err).__name__}: {err}",
                observable_errors={},
                observables={n: math.nan for n in task["observables"]},
                warnings=[],
                microswim_version=__version__,
                scenario=task["scenario"],
            )
        else:
            rec = fut.result()
        write_json(points_dir / f"{rec['identity']}.json", rec)
        on_record(rec)


@dataclass
class SweepResult:
    """What :func:`run_sweep` did: the results table and how many runs it computed now,
    found already done, and how many of all are failed."""

    table: pd.DataFrame
    out_dir: Path
    computed: int
    skipped: int
    failed: int

    @property
    def observable_errors(self) -> int:
        return int(self.table.attrs.get("observable_errors", 0))


def _column_value(v):
    return json.dumps(v) if isinstance(v, (list, dict)) else v


#: the columns a posterior sweep's table adds before ``replicate`` (then one per calibrated path)
SAMPLE_COLUMNS = ("kind", "draw", "particle")


def _sample_columns(p: Point, names: list[str]) -> dict[str, Any]:
    """A posterior run's columns: the design point's index, kind, draw, particle, the values set."""
    s = p.sample
    return {
        "point": p.index,
        **{k: s.get(k) for k in SAMPLE_COLUMNS},
        **{n: s["values"][n] for n in names},
    }


def results_table(sweep: Sweep, out_dir: str | Path) -> pd.DataFrame:
    """The tidy table of a sweep from its point files: one row per point and replicate.

    Columns: one per axis (its dotted path; list values as JSON text), ``replicate``,
    ``seed``, ``status`` ("ok", "failed", or "missing" for a run not done yet), one per
    observable (NaN where not computed), ``error`` and ``identity``. A posterior sweep
    (:mod:`.posterior`) has first ``point`` (the design point's index) and, after the axes,
    ``kind`` ("draw" or "median"), ``draw`` and ``particle`` (empty at the median) and one column
    per calibrated path with the value the run used; ``replicate`` numbers the runs at the median.
    """
    points_dir = Path(out_dir) / "points"
    names = list(sweep.posterior["names"]) if sweep.posterior is not None else []
    rows = []
    n_obs_err = 0
    for p in sweep.points:
        rec = read_point(points_dir / f"{p.identity}.json") or {"status": "missing", "observables": {}}
        n_obs_err += bool(rec.get("observable_errors"))
        rows.append(
            {
                **{k: _column_value(v) for k, v in p.params.items()},
                **(_sample_columns(p, names) if sweep.posterior is not None else {}),
                "replicate": p.replicate,
                "seed": p.seed,
                "status": rec["status"],
                **{n: rec["observables"].get(n, math.nan) for n in sweep.spec.observables},
                "error": rec.get("error"),
                "identity": p.identity,
            }
        )
    sample = ["point", *sweep.axes, *SAMPLE_COLUMNS, *names] if sweep.posterior is not None else sweep.axes
    cols = [*sample, "replicate", "seed", "status", *sweep.spec.observables, "error", "identity"]
    df = pd.DataFrame(rows, columns=cols)
    for n in sweep.spec.observables:
        df[n] = df[n].astype("float64")
    for n in ("draw", "particle"):
        if n in df:
            df[n] = df[n].astype("Int64")
    df["error"] = df["error"].astype("string")
    df.attrs["observable_errors"] = n_obs_err
    return df


@folder_writer("out_dir", SweepError, "sweep folder")  # one sweep at a time in a folder (microswim.base.locking)
def run_sweep(
    sweep: Sweep | str | Path,
    out_dir: str | Path,
    workers: int | None = None,
    scheduler: Any = None,
    progress: bool = True,
    *,
    retry_failed: bool = False,
    simulator: Callable | None = None,
) -> SweepResult:
    """Run every point of ``sweep`` not already done in ``out_dir``; write the results.

    Parameters
    ----------
    sweep : a :class:`~microswim.sweep.spec.Sweep` or the path of a sweep file.
    out_dir : output directory (created); layout in the module docstring.
    workers : local worker processes (default: the number of cores); 0 runs in this process.
    scheduler : Dask scheduler address or ``distributed.Client``; then ``workers`` is unused.
    progress : a tqdm progress bar over the runs (points x replicates).
    retry_failed : run again the points recorded as failed.
    simulator : picklable ``f(Scenario) -> xarray.Dataset`` (default: the engine, 1 thread).

    Returns a :class:`SweepResult`. On Ctrl-C the results table is still written (runs not
    done have status "missing") and ``KeyboardInterrupt`` is raised again.
    """
    if not isinstance(sweep, Sweep):
        sweep = load_sweep(sweep)
    out = Path(out_dir)
    points_dir = out / "points"
    points_dir.mkdir(parents=True, exist_ok=True)
    remove_stale_tmp(points_dir)
    remove_stale_tmp(out)
    plan = sweep.plan()
    write_json(out / "sweep.json", plan)
    obs = sweep.spec.observables
    todo = [p for p in sweep.points if not _done(read_point(points_dir / f"{p.identity}.json"), obs, retry_failed)]
    post = sweep.posterior
    bar = progress_bar(
        total=len(sweep.points),
        initial=len(sweep.points) - len(todo),
        unit="run" if post is None else "draw",  # a posterior sweep's run is one draw at one point
        desc=sweep.spec.name if post is None else f"{sweep.spec.name} ({post['draws']} draws/point)",
        disable=not progress,
    )
    try:
        if todo:
            with open_pool(workers, scheduler) as pool:
                bar.set_postfix_str(pool.description, refresh=False)
                run_points(pool, (_task(p, obs) for p in todo), points_dir, simulator, lambda rec: bar.update(1))
    finally:
        bar.close()
        table = results_table(sweep, out)
        write_tables(table, out, "results")
        if post is not None:
            write_predictive(out, plan, table)
    return SweepResult(
        table,
        out,
        computed=len(todo),
        skipped=len(sweep.points) - len(todo),
        failed=int((table["status"] == "failed").sum()),
    )
