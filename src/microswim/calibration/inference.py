"""Running a calibration: ABC-SMC (pyabc) for a posterior, or Optuna for a point estimate.

Output directory::

    DIR/calibration.json   the calibration as run: spec, targets and uncertainties, labels, identity
    DIR/abc.db             pyabc's history (SQLite): every generation; a rerun of the same command
                           continues from the last finished generation (the one in flight is redone)
    DIR/optuna.db          Optuna's storage (method = "optuna"), resumable the same way
    DIR/posterior.parquet  the last generation's particles: one column per parameter (dotted
                           path, the field's unit), weight, distance, generation
    DIR/summary.json       per parameter the posterior mean, median, sd and 90% interval; the best
                           point's statistics against the targets, each with its z
    DIR/best.toml          a runnable scenario at the best point
    DIR/*.png              marginals, pair plot, predictive check, MSD and angle overlays
    DIR/.microswim.lock    held by the calibration writing DIR (microswim.base.locking): a second one
                           there stops at once, naming the process that holds it

Why pyabc: ABC-SMC (Toni et al. 2009; Beaumont et al. 2009) gives a weighted sample of the
posterior from a simulator alone, with adaptive epsilon schedules and transition kernels;
pyabc implements it with its own SQLite history (resumable), samplers for process pools and
Dask (``ConcurrentFutureSampler``, ``DaskDistributedSampler``) and adaptive distances
(Klinger and Hasenauer 2017). ELFI and ABCpy offer ABC too, ELFI with a graph model and
BOLFI, ABCpy with MPI backends, but neither keeps a resumable database of generations; sbi
trains neural posteriors (PyTorch), heavy for a 2-core machine and less transparent to test
by parameter recovery than a rejection-based method.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import platform
import time
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np
import optuna
import pandas as pd

from ..base.files import write_json
from ..base.locking import folder_writer
from ..base.pool import open_pool, stream
from ..base.progress import progress_bar
from ..base.seeds import spawn_seeds
from ..posterior.particles import quiet_pyabc, weighted_quantile
from . import plots
from .model import PyabcDistance, PyabcModel, Simulator, distance, z_scores
from .spec import Calibration, CalibrationError
from .statistics import TrackSet, statistic_unit

__all__ = ["METHODS", "CalibrationResult", "Method", "abc_posterior", "run_calibration", "simulator_of", "cpu_name"]


def cpu_name() -> str:
    """The CPU's model name (/proc/cpuinfo), for timings."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def simulator_of(cal: Calibration) -> Simulator:
    follows = cal.spec.statistics_options.noise == "observation"
    data = None
    if follows and cal.data is not None and any(p.startswith("observation.") for p in cal.names):
        # the target's MSD pieces, refitted at each drawn noise (model.Simulator); the rest stays here
        data = TrackSet(cal.data.particles, cal.data.dt, cal.data.dims, S=cal.data.S, N=cal.data.N)
    return Simulator(
        cal.base.to_dict(),
        tuple(cal.names),
        cal.plan,
        cal.target,
        cal.sigma,
        cal.source,
        cal.observation,
        noise_follows=follows,
        data=data,
    )


#: options added later, left out of the identity at their defaults (a calibration run before them resumes)
_LATER_DEFAULTS = {
    "statistics_options": {
        "turn_step_s": None,
        "turn_min_displacement_um": 0.0,
        "noise": None,
        "noise_corrects": ["msd", "segmentation"],
        "segmentation": None,
    }
}


def _identity(cal: Calibration) -> str:
    spec = cal.spec.model_dump(
        mode="json",
        exclude={"inference": {"budget", "generations", "predictive", "best_replicates", "best_candidates"}},
    )
    for table, defaults in _LATER_DEFAULTS.items():
        for key, value in defaults.items():
            if spec.get(table, {}).get(key, value) == value:
                spec.get(table, {}).pop(key, None)
    doc = {
        "spec": spec,
        "target": cal.target.tolist(),
        "sigma": cal.sigma.tolist(),
    }
    return hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()[:16]


@dataclass
class CalibrationResult:
    """What :func:`run_calibration` wrote: the summary dict, the posterior table (None for
    optuna) and the output directory."""

    summary: dict
    posterior: pd.DataFrame | None
    out_dir: Path


def _check_dir(cal: Calibration, out: Path, restart: bool) -> None:
    rec = out / "calibration.json"
    ident = _identity(cal)
    if rec.exists() and not restart:
        try:
            old = json.loads(rec.read_text()).get("identity")
        except ValueError:
            old = None
        if old != ident:
            raise CalibrationError(
                f"{out} holds a different calibration (another file, targets or priors); "
                f"use another -o DIR, or --restart to discard it"
            )
    if restart:
        for name in ("abc.db", "optuna.db", "summary.json"):
            (out / name).unlink(missing_ok=True)
    out.mkdir(parents=True, exist_ok=True)
    write_json(
        rec,
        {
            "identity": ident,
            "source": cal.source,
            "spec": cal.spec.model_dump(mode="json"),
            "labels": cal.plan.labels(),
            "target": cal.target.tolist(),
            "sigma": cal.sigma.tolist(),
            "base": cal.base.to_dict(),
        },
    )


# ---------------------------------------------------------------------------------- tasks in workers
def _simulate_task(task):
    """Worker: one simulation of ``sim`` at ``values`` with ``seed``; the statistics vector and,
    for plots, the full ensemble MSD curve (lag s, um^2), the reorientation angles and the turning
    angles (deg)."""
    sim, values, seed, full = task
    ts = sim.pieces(values, seed)
    if ts is None:  # the observation saw no track
        return {"values": list(values), "seed": seed, "stats": np.full(len(sim.target), np.nan)}
    stats = sim.vector(ts, values)
    out = {"values": list(values), "seed": seed, "stats": stats}
    if full and ts.S is not None:
        out["msd"] = sim.plan.ensemble_msd(ts, np.ones(ts.n))[:2]
    if full and ts.angles:
        out["angles"] = np.concatenate(ts.angles)
    if full and ts.turns:
        out["turns"] = np.concatenate(ts.turns)
    return out


def _indexed(item):
    """Worker: ``(key, task) -> _simulate_task(task)`` (the key stays with the caller)."""
    return _simulate_task(item[1])


def _run_all(pool, tasks) -> list:
    results = [None] * len(tasks)
    for (i, _), fut in stream(pool, _indexed, list(enumerate(tasks))):
        results[i] = fut.result()
    return results


# ---------------------------------------------------------------------------------- ABC-SMC
def _sampler(pool):
    import pyabc  # lazy (here and below): 1.7 s at import (measured), not needed by --method optuna

    if pool.kind == "serial":
        return pyabc.sampler.SingleCoreSampler()
    if pool.kind == "dask":
        return pyabc.sampler.DaskDistributedSampler(pool.executor, client_max_jobs=pool.capacity // 2)
    return pyabc.sampler.ConcurrentFutureSampler(pool.executor, client_max_jobs=pool.capacity // 2)


def _run_abc(cal: Calibration, out: Path, pool, progress: bool) -> None:
    import pyabc

    quiet_pyabc()
    inf = cal.spec.inference
    np.random.seed(inf.seed % 2**32)
    sim = simulator_of(cal)
    prior = pyabc.Distribution(**{f"p{i}": cal.priors[p].rv() for i, p in enumerate(cal.names)})
    if inf.distance == "adaptive":
        dist = pyabc.AdaptivePNormDistance(p=2, scale_function=pyabc.distance.mad)
    else:
        dist = PyabcDistance(cal.sigma)
    abc = pyabc.ABCSMC(PyabcModel(sim), prior, dist, population_size=inf.population_size, sampler=_sampler(pool))
    db = out / "abc.db"
    url = "sqlite:///" + str(db.resolve())
    h = pyabc.History(url) if db.exists() else None
    if h is not None and h.n_populations > 0:
        abc.load(url, h.id)
    else:
        db.unlink(missing_ok=True)
        abc.new(url, {"s": cal.target})
    done_t = abc.history.max_t + 1
    left = inf.generations - done_t
    total = abc.history.total_nr_simulations
    bar = progress_bar(
        total=inf.budget, initial=min(total, inf.budget), unit="sim", desc=cal.spec.name, disable=not progress
    )
    try:
        if left <= 0 or total >= inf.budget:
            return
        t = abc.initialize_components_before_run(
            minimum_epsilon=inf.min_epsilon,
            max_nr_populations=left,
            min_acceptance_rate=inf.min_acceptance,
            max_total_nr_simulations=inf.budget,
            max_walltime=None,
            min_eps_diff=0.0,
        )
        while True:
            ret = abc.run_generation(t=t)
            h = abc.history
            n = h.total_nr_simulations
            bar.update(max(0, min(n, inf.budget) - bar.n))
            if ret["successful"]:
                bar.set_postfix_str(
                    f"generation {t + 1}/{inf.generations}, epsilon {abc.eps(t):.3g}, "
                    f"acceptance {ret['acceptance_rate']:.3f}"
                )
            if not ret["successful"] or abc.check_terminate(t=t, acceptance_rate=ret["acceptance_rate"]):
                break
            t += 1
    finally:
        bar.close()


def abc_posterior(cal: Calibration, out: Path) -> tuple[pd.DataFrame, list[dict], list[dict]]:
    """From ``out/abc.db``: the last generation's particles (one column per parameter, weight,
    distance, generation), one record per generation (epsilon, simulations, acceptance), and
    every generation's particles and weights (for the plots)."""
    import pyabc

    quiet_pyabc()
    h = pyabc.History("sqlite:///" + str((out / "abc.db").resolve()))
    if h.n_populations == 0:
        raise CalibrationError(f"{out / 'abc.db'} holds no finished generation yet")
    df, w = h.get_distribution(m=0, t=h.max_t)
    d = h.get_weighted_distances(t=h.max_t)
    post = pd.DataFrame({p: df[f"p{i}"].to_numpy() for i, p in enumerate(cal.names)})
    post["weight"] = w / w.sum()
    post["distance"] = d["distance"].to_numpy() if len(d) == len(post) else np.nan
    post["generation"] = h.max_t
    gens = []
    pops = h.get_all_populations()
    for _, row in pops[pops["t"] >= 0].iterrows():
        gens.append(
            {
                "generation": int(row["t"]),
                "epsilon": float(row["epsilon"]),
                "simulations": int(row["samples"]),
                "acceptance": float(row["particles"] / row["samples"]) if row["samples"] else math.nan,
            }
        )
    hist = []
    for t in range(h.max_t + 1):
        dft, wt = h.get_distribution(m=0, t=t)
        hist.append(
            {"generation": t, **{p: dft[f"p{i}"].to_numpy() for i, p in enumerate(cal.names)}, "weight": wt / wt.sum()}
        )
    return post, gens, hist


# ---------------------------------------------------------------------------------- Optuna
def _run_optuna(cal: Calibration, out: Path, pool, progress: bool) -> None:

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    inf = cal.spec.inference
    sim = simulator_of(cal)
    url = "sqlite:///" + str((out / "optuna.db").resolve())
    study = optuna.create_study(
        study_name=cal.spec.name,
        storage=url,
        load_if_exists=True,
        direction="minimize",
        sampler=optuna.samplers.TPESampler(seed=inf.seed),
    )
    for tr in study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.RUNNING,)):
        study.tell(tr.number, state=optuna.trial.TrialState.FAIL)  # left by an interrupted session
    done = len([t for t in study.get_trials(deepcopy=False) if t.state.is_finished()])
    todo = max(0, inf.budget - done)
    dists = {}
    for i, p in enumerate(cal.names):
        lo, hi = cal.priors[p].search_range()
        dists[p] = optuna.distributions.FloatDistribution(lo, hi, log=cal.priors[p].prior == "loguniform")
    bar = progress_bar(total=inf.budget, initial=done, unit="sim", desc=cal.spec.name, disable=not progress)

    asked = {}

    def tasks():
        for _ in range(todo):
            trial = study.ask(dists)
            asked[trial.number] = trial
            seed = int(np.random.SeedSequence(inf.seed, spawn_key=(trial.number,)).generate_state(1, np.uint64)[0] >> 1)
            trial.set_user_attr("seed", seed)
            yield trial.number, (sim, [trial.params[p] for p in cal.names], seed, False)

    try:
        for (number, _), fut in stream(pool, _indexed, tasks()):
            trial = asked.pop(number)
            err = fut.exception()
            if err is not None:
                if isinstance(err, KeyboardInterrupt):
                    raise KeyboardInterrupt
                trial.set_user_attr("error", f"{type(err).__name__}: {err}")
                study.tell(trial, state=optuna.trial.TrialState.FAIL)
            else:
                stats = fut.result()["stats"]
                study.tell(trial, distance(stats, cal.target, cal.sigma))
            bar.update(1)
            best = (
                study.best_value
                if any(t.state == optuna.trial.TrialState.COMPLETE for t in study.get_trials(deepcopy=False))
                else math.nan
            )
            bar.set_postfix_str(f"best distance {best:.3g}")
    finally:
        for trial in asked.values():  # in flight when stopped: failed, redone by a rerun
            study.tell(trial, state=optuna.trial.TrialState.FAIL)
        bar.close()


# ---------------------------------------------------------------------------------- outputs
def _seeds(root: int, n: int, key: int) -> list[int]:
    return spawn_seeds(root, n, key)


def _mean_statistics(runs: list[dict]) -> np.ndarray:
    """The mean of each statistic over replicate runs (NaN where none gave it)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return np.nanmean(np.array([r["stats"] for r in runs]), axis=0)


def select_best(cal: Calibration, pool, candidates: list[list[float]]) -> tuple[list[float], list[float]]:
    """The best point among ``candidates`` (parameter vectors, closest first): each simulated
    ``best_replicates`` times on the same fresh seeds (common random numbers, drawn apart from the
    seeds of the reported z-scores), the winner the lowest distance of its mean statistics.
    Returns (winner, the candidates' distances)."""
    inf = cal.spec.inference
    if len(candidates) == 1:
        return candidates[0], [math.nan]
    sim = simulator_of(cal)
    seeds = _seeds(inf.seed, inf.best_replicates, 3)
    runs = _run_all(pool, [(sim, v, s, False) for v in candidates for s in seeds])
    k = len(seeds)
    d = [distance(_mean_statistics(runs[i * k : (i + 1) * k]), cal.target, cal.sigma) for i in range(len(candidates))]
    d = [x if math.isfinite(x) else math.inf for x in d]
    return candidates[int(np.argmin(d))], d


def _summarise(
    cal: Calibration,
    out: Path,
    pool,
    post: pd.DataFrame | None,
    best_values: list[float],
    gens: list[dict],
    n_sims: int,
    wall_s: float,
    history: list | None,
    candidates: list | None = None,
    earlier_s: float = 0.0,
) -> dict:
    inf = cal.spec.inference
    sim = simulator_of(cal)
    best_seeds = _seeds(inf.seed, inf.best_replicates, 1)
    tasks = [(sim, best_values, s, True) for s in best_seeds]
    pred_rows = []
    if post is not None and inf.predictive:
        rng = np.random.default_rng(inf.seed + 1)
        idx = rng.choice(len(post), size=inf.predictive, p=post["weight"].to_numpy())
        pred_seeds = _seeds(inf.seed, inf.predictive, 2)
        pred_rows = [[float(post[p].iloc[i]) for p in cal.names] for i in idx]
        tasks += [(sim, v, s, True) for v, s in zip(pred_rows, pred_seeds)]
    results = _run_all(pool, tasks)
    best_runs, pred_runs = results[: len(best_seeds)], results[len(best_seeds) :]
    labels = cal.plan.labels()
    B = np.array([r["stats"] for r in best_runs])
    fit = _mean_statistics(best_runs)  # a statistic no replicate gave: NaN, reported as such
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        fit_sd = np.nanstd(B, axis=0, ddof=1) if len(B) > 1 else np.full(len(labels), np.nan)
    z = z_scores(fit, cal.target, cal.sigma)
    units = cal.units()
    params = {}
    for i, p in enumerate(cal.names):
        entry = {"unit": units[p], "prior": cal.priors[p].describe(), "best": best_values[i]}
        if post is not None:
            x, w = post[p].to_numpy(), post["weight"].to_numpy()
            q05, q50, q95 = weighted_quantile(x, w, [0.05, 0.5, 0.95])
            mean = float(np.sum(w * x))
            entry.update(
                mean=mean,
                median=float(q50),
                sd=float(np.sqrt(np.sum(w * (x - mean) ** 2))),
                q05=float(q05),
                q95=float(q95),
            )
        params[p] = entry
    stat_unit = []
    for s in cal.plan.statistics:
        n = len(np.atleast_1d(cal.target_values[s]))
        stat_unit += [statistic_unit(s)] * n
    summary = {
        "name": cal.spec.name,
        "source": cal.source,
        "method": inf.method,
        "distance": inf.distance,
        "n_simulations": int(n_sims),
        "wall_s": wall_s,  # this call
        "wall_s_total": earlier_s + wall_s,  # with the earlier calls on this directory that finished
        "cpu": cpu_name(),
        "cores": os.cpu_count(),
        "generations": gens,
        "observation": None if cal.observation is None else cal.observation.model_dump(mode="json"),
        "population": cal.population,
        "parameters": params,
        "best": {
            "params": dict(zip(cal.names, best_values)),
            "seeds": best_seeds,
            "distance": distance(fit, cal.target, cal.sigma),
            "statistics": [
                {
                    "statistic": lab,
                    "unit": u,
                    "target": float(t),
                    "error": float(e),
                    "fit": float(f),
                    "fit_sd": float(sd),
                    "z": float(zz),
                }
                for lab, u, t, e, f, sd, zz in zip(labels, stat_unit, cal.target, cal.sigma, fit, fit_sd, z)
            ],
            # the closest particles that competed for the best point, with their distance over the
            # selection seeds (select_best); NaN for a single candidate
            "candidates": candidates or [],
        },
    }
    write_json(out / "summary.json", summary)
    sc = cal.scenario(dict(zip(cal.names, best_values)), best_seeds[0])
    head = [
        f"# best fit of calibration {cal.spec.name!r} ({cal.source}), method {inf.method}, {n_sims} simulations",
        *(
            f"#   {p} = {v:.6g} {units[p] or ''}".rstrip()
            + (
                f"  (posterior median {params[p]['median']:.4g}, 90% interval "
                f"[{params[p]['q05']:.4g}, {params[p]['q95']:.4g}])"
                if "median" in params[p]
                else ""
            )
            for p, v in zip(cal.names, best_values)
        ),
        f"# the best of the {max(len(candidates or []), 1)} particle(s) closest to the data, re-simulated on common "
        "fresh seeds (select_best)",
        f"# distance of the best point over {len(best_seeds)} other fresh runs: {summary['best']['distance']:.3g} "
        f"({len(labels)} statistics in units of their uncertainty); see summary.json",
    ]
    (out / "best.toml").write_text("\n".join(head) + "\n" + sc.to_toml() + "\n")
    plots.write_plots(cal, out, post, best_runs, pred_runs, summary, history=history)
    return summary


def _abc_results(cal: Calibration, out: Path):
    """A finished ABC-SMC run's posterior (written to ``posterior.parquet``), generations, history,
    best candidates (the particles nearest the data) and simulation count."""
    post, gens, hist = abc_posterior(cal, out)
    near = post.sort_values("distance")[cal.names].drop_duplicates()
    candidates = [[float(v) for v in row] for row in near.to_numpy()[: cal.spec.inference.best_candidates]]
    post.to_parquet(out / "posterior.parquet", index=False)
    import pyabc

    # every simulation, the prior sample that sets the first epsilon included
    n_sims = int(pyabc.History("sqlite:///" + str((out / "abc.db").resolve())).total_nr_simulations)
    return post, gens, hist, candidates, n_sims


def _optuna_results(cal: Calibration, out: Path):
    """A finished Optuna search's trials (written to ``trials.parquet``) and best candidates; no
    posterior."""
    study = optuna.load_study(study_name=cal.spec.name, storage="sqlite:///" + str((out / "optuna.db").resolve()))
    ok = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    if not ok:
        raise CalibrationError("no Optuna trial finished")
    ok = sorted(ok, key=lambda t: t.value)
    candidates = [[float(t.params[p]) for p in cal.names] for t in ok[: cal.spec.inference.best_candidates]]
    pd.DataFrame([{**t.params, "distance": t.value, "trial": t.number} for t in ok]).to_parquet(
        out / "trials.parquet", index=False
    )
    return None, [], None, candidates, len(ok)


@dataclass(frozen=True)
class Method:
    """A calibration method, chosen by ``[inference] method``: ``run(cal, out, pool, progress)``
    simulates into ``out`` (resumable: it continues what is there), and ``results(cal, out)`` reads
    the finished run back as (posterior table or None, generations, history or None, the best
    candidates' parameter vectors, number of simulations); the rest of a calibration (the best
    point, the summary, the plots) is the same for every method."""

    name: str
    run: Callable
    results: Callable


#: the calibration methods by name (``[inference] method``; the spec's choices are these)
METHODS = {"abc": Method("abc", _run_abc, _abc_results), "optuna": Method("optuna", _run_optuna, _optuna_results)}


@folder_writer("out_dir", CalibrationError, "calibration folder")  # one at a time there (microswim.base.locking)
def run_calibration(
    cal: Calibration,
    out_dir: str | Path,
    workers: int | None = None,
    scheduler: Any = None,
    progress: bool = True,
    restart: bool = False,
) -> CalibrationResult:
    """Run (or continue) the calibration ``cal`` into ``out_dir`` (layout in the module docstring).

    workers : local worker processes (default: the number of cores; 0 runs in this process).
    scheduler : Dask scheduler address or ``distributed.Client`` (then ``workers`` is unused).
    restart : discard a previous calibration in ``out_dir``.

    Ctrl-C stops at once; the finished generations (trials) are kept, and the same command
    continues. Returns a :class:`CalibrationResult`.
    """
    out = Path(out_dir)
    _check_dir(cal, out, restart)
    inf = cal.spec.inference
    t0 = time.perf_counter()
    earlier_s = 0.0  # wall time of the earlier calls on this directory that finished
    if (out / "summary.json").exists():
        try:
            old = json.loads((out / "summary.json").read_text())
            earlier_s = float(old.get("wall_s_total", old.get("wall_s", 0.0)))
        except (OSError, ValueError):
            earlier_s = 0.0
    with open_pool(workers, scheduler) as pool:
        method = METHODS[inf.method]
        method.run(cal, out, pool, progress)
        post, gens, hist, candidates, n_sims = method.results(cal, out)
        best_values, candidate_d = select_best(cal, pool, candidates)
        chosen = [{"params": dict(zip(cal.names, v)), "distance": d} for v, d in zip(candidates, candidate_d)]
        summary = _summarise(
            cal,
            out,
            pool,
            post,
            best_values,
            gens,
            n_sims,
            time.perf_counter() - t0,
            hist,
            candidates=chosen,
            earlier_s=earlier_s,
        )
    return CalibrationResult(summary, post, out)
