"""Design optimisation: an Optuna study over a design space, on the sweep's point runner.

A study file (TOML), validated like a sweep file::

    name = "guidability"
    base = "../swarm_channel_fig5.toml"     # scenario file (relative to this file) or [base] table
    n_trials = 60          # trials in all (a rerun adds only what is missing)
    replicates = 2         # runs per trial (own seeds); the trial's values are their means
    seed = 7               # root of the run seeds and of the sampler
    sampler = "tpe"        # "tpe" (Optuna TPESampler with constraints) or "random"
    objective = "cmc_steady"               # maximised (an observable, microswim.sweep.observables)

    [constraint]           # optional: a minimum of another observable
    observable = "speed_mean_um_s"
    min = 5.0              # um/s

    [params]               # dotted scenario path -> search range, in the field's unit
    "microswimmers.0.radius" = { low = 0.75, high = 6.0, log = true }   # um (diameter / 2)
    "microswimmers.0.bacteria" = { low = 1, high = 20, int = true }
    "microswimmers.0.tilt_max_deg" = { low = 0.0, high = 30.0 }          # alignment, deg
    "environment.ligand.gradient" = { low = 0.001, high = 10.0, log = true }   # mM/mm
    "microswimmers.0.attachment" = { choices = ["random"] }              # categorical

The constraint is handed to Optuna with ``Trial.set_constraint`` (value ``min - mean``,
feasible when <= 0; Optuna >= 5), which TPE uses to tell feasible from infeasible trials,
instead of a penalty distorting the objective. A trial whose runs all fail, or whose objective or
constraint is not finite (e.g. no steady state in a short run), is recorded as FAIL with the reason.

Seeds: run ``r`` of trial ``k`` gets ``SeedSequence(seed, spawn_key=(k, r))`` (the same
children ``SeedSequence(seed).spawn`` would make at depth two), recorded in the trial's
user attributes and point files.

Output directory::

    DIR/study.db         Optuna storage (SQLite; the study resumes from it, load_if_exists)
    DIR/points/<id>.json one per run, as in a sweep
    DIR/trials.csv       every trial: number, state, params, objective, constraint, feasible
    DIR/best.json, best.csv   the best feasible designs (highest objective first)
    DIR/tradeoff.png     objective against the constraint observable, feasible region shaded

Trials left RUNNING by an interrupted session are marked FAIL on resume and their designs
queued again.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Literal, Union

import numpy as np
import pandas as pd
from pydantic import Field, ValidationError, field_validator, model_validator

from ..base.errors import error_text
from ..base.locking import folder_writer
from ..base.model import StrictModel
from ..base.paths import PathError, canonical
from ..base.pool import open_pool
from ..base.progress import progress_bar
from ..config import Scenario, point_scenario, resolve_base
from .observables import check_observables, units
from .runner import run_points, write_json
from .spec import SweepError, read_toml

__all__ = ["StudySpec", "Study", "load_study", "study_from_dict", "run_study", "StudyResult"]


class Param(StrictModel):
    """A search range: ``low``/``high`` (float; ``int = true`` for whole numbers; ``log``;
    ``step``), or ``choices`` (categorical)."""

    low: float | None = None
    high: float | None = None
    log: bool = False
    step: float | None = Field(None, gt=0)
    int_: bool = Field(False, alias="int")
    choices: list[Union[bool, int, float, str]] | None = None

    @model_validator(mode="after")
    def _form(self) -> "Param":
        if self.choices is not None:
            if self.low is not None or self.high is not None:
                raise ValueError("give either 'choices' or 'low'/'high', not both")
            if not self.choices:
                raise ValueError("'choices' is empty")
            return self
        if self.low is None or self.high is None:
            raise ValueError("a parameter needs 'low' and 'high', or 'choices'")
        if not self.high > self.low:
            raise ValueError(f"high ({self.high}) must exceed low ({self.low})")
        if self.log and not self.low > 0:
            raise ValueError(f"log = true needs low > 0, got {self.low}")
        if self.log and self.step is not None:
            raise ValueError("'step' cannot be combined with log = true")
        return self

    def distribution(self):
        # lazy: optuna costs 0.14 s at import (measured); a sweep never needs it
        from optuna.distributions import CategoricalDistribution, FloatDistribution, IntDistribution

        if self.choices is not None:
            return CategoricalDistribution(self.choices)
        if self.int_:
            return IntDistribution(
                int(math.ceil(self.low)), int(math.floor(self.high)), log=self.log, step=int(self.step or 1)
            )
        return FloatDistribution(self.low, self.high, log=self.log, step=self.step)


class Constraint(StrictModel):
    observable: str = Field(description="observable with a lower bound (e.g. speed_mean_um_s)")
    min: float = Field(description="smallest acceptable mean, in the observable's unit")


class StudySpec(StrictModel):
    """A validated study file (see the module docstring)."""

    name: str = "study"
    description: str = ""
    base: Union[str, dict[str, Any]]
    params: dict[str, Param] = Field(min_length=1)
    objective: str = "cmc_steady"
    constraint: Constraint | None = None
    n_trials: int = Field(20, ge=1)
    replicates: int = Field(1, ge=1)
    seed: int = Field(0, ge=0)
    sampler: Literal["tpe", "random"] = "tpe"
    n_best: int = Field(5, ge=1, description="designs written to best.json / best.csv")

    @field_validator("params")
    @classmethod
    def _paths(cls, v):
        try:
            return {canonical(k): p for k, p in v.items()}
        except PathError as e:
            raise ValueError(str(e)) from None

    @model_validator(mode="after")
    def _observables(self) -> "StudySpec":
        check_observables(self.observables)
        return self

    @property
    def observables(self) -> list[str]:
        return list(dict.fromkeys([self.objective] + ([self.constraint.observable] if self.constraint else [])))


_ALLOWED = {
    (): list(StudySpec.model_fields),
    ("params", "*"): ["low", "high", "log", "step", "int", "choices"],
    ("constraint",): list(Constraint.model_fields),
}


@dataclass(frozen=True)
class Study:
    spec: StudySpec
    base: Scenario
    source: str = "(dict)"

    def scenario(self, params: dict[str, Any], seed: int) -> Scenario:
        return point_scenario(self.base.to_dict(), params, seed, self.source, "parameter", SweepError)


def study_from_dict(data: dict[str, Any], source: str = "(dict)", folder: Path | None = None) -> Study:
    """Validate a study (the parsed TOML): fields, base scenario, and each parameter's range
    ends as full scenarios (so a bad path or range is reported before any run)."""
    try:
        spec = StudySpec.model_validate(data)
    except ValidationError as err:
        raise SweepError(error_text(err, source, "study", _ALLOWED)) from None
    study = Study(spec, resolve_base(spec.base, folder, source, SweepError), source)
    check_observables(spec.observables, study.base, source)
    for path, p in spec.params.items():
        for v in p.choices if p.choices is not None else [p.low, p.high]:
            v = int(v) if p.int_ and p.choices is None else v
            study.scenario({path: v}, 0)
    return study


def load_study(path: str | Path, **overrides) -> Study:
    """Read and validate a study file (``overrides``: ``set_base``, ``replicates``, see
    :func:`microswim.sweep.spec.with_overrides`); raise :class:`SweepError`."""
    data = read_toml(path, "study", **overrides)
    return study_from_dict(data, source=str(path), folder=Path(path).parent)


def trial_seeds(root: int, number: int, replicates: int) -> list[int]:
    """63-bit run seeds of trial ``number``: ``SeedSequence(root, spawn_key=(number, r))``."""
    return [
        int(np.random.SeedSequence(int(root), spawn_key=(number, r)).generate_state(1, np.uint64)[0] >> np.uint64(1))
        for r in range(replicates)
    ]


def _sampler(spec: StudySpec, n_existing: int):
    """The sampler; seeded from the root seed and the trials already in storage, so a resumed
    study does not replay the first session's random start."""
    import optuna  # lazy: optuna costs 0.14 s at import (measured); a sweep never needs it

    seed = int(np.random.SeedSequence([spec.seed, n_existing]).generate_state(1)[0])
    if spec.sampler == "random":
        return optuna.samplers.RandomSampler(seed=seed)
    return optuna.samplers.TPESampler(seed=seed)


def _mean(records, name) -> float:
    v = np.array([r["observables"].get(name, math.nan) for r in records if r["status"] == "ok"], dtype=float)
    v = v[np.isfinite(v)]
    return float(v.mean()) if len(v) else math.nan


@dataclass
class StudyResult:
    """What :func:`run_study` did: the trials table, the best feasible designs, counts."""

    trials: pd.DataFrame
    best: pd.DataFrame
    out_dir: Path
    evaluated: int
    total: int


@folder_writer("out_dir", SweepError, "study folder")  # one study at a time in a folder (microswim.base.locking)
def run_study(
    study: Study | str | Path,
    out_dir: str | Path,
    workers: int | None = None,
    scheduler: Any = None,
    progress: bool = True,
    *,
    n_trials: int | None = None,
    simulator: Callable | None = None,
) -> StudyResult:
    """Run (or resume) the study until ``n_trials`` trials (default the file's) are evaluated.

    Parameters as for :func:`microswim.sweep.run_sweep`; trials run in parallel on the pool
    (up to its capacity of runs in flight), each asked from the sampler when a slot frees.
    Writes the outputs of the module docstring; returns a :class:`StudyResult`.
    """
    import optuna  # lazy: optuna costs 0.14 s at import (measured); a sweep never needs it
    from optuna.trial import TrialState

    if not isinstance(study, Study):
        study = load_study(study)
    spec = study.spec
    out = Path(out_dir)
    (out / "points").mkdir(parents=True, exist_ok=True)
    storage = optuna.storages.RDBStorage(f"sqlite:///{(out / 'study.db').resolve()}")
    existing = 0
    try:
        existing = len(optuna.load_study(study_name=spec.name, storage=storage).trials)
    except KeyError:
        pass
    ost = optuna.create_study(
        study_name=spec.name,
        storage=storage,
        direction="maximize",
        sampler=_sampler(spec, existing),
        load_if_exists=True,
    )
    for t in ost.get_trials(deepcopy=False, states=(TrialState.RUNNING,)):
        ost.tell(t.number, state=TrialState.FAIL)
        ost.enqueue_trial(t.params, user_attrs={"retry_of": t.number})
    dists = {p: prm.distribution() for p, prm in spec.params.items()}
    target = n_trials or spec.n_trials
    done = sum(1 for t in ost.get_trials(deepcopy=False) if t.user_attrs.get("evaluated"))
    todo = max(0, target - done)
    pending: dict[int, dict[str, Any]] = {}

    def tasks():
        for _ in range(todo):
            trial = ost.ask(dists)
            seeds = trial_seeds(spec.seed, trial.number, spec.replicates)
            trial.set_user_attr("seeds", seeds)
            pending[trial.number] = {"trial": trial, "records": []}
            for r, seed in enumerate(seeds):
                sc = study.scenario(trial.params, seed)
                yield {
                    "identity": sc.identity(),
                    "index": trial.number,
                    "params": trial.params,
                    "replicate": r,
                    "seed": seed,
                    "observables": spec.observables,
                    "scenario": sc.to_dict(),
                }

    def tell(rec):
        entry = pending[rec["index"]]
        entry["records"].append(rec)
        if len(entry["records"]) < spec.replicates:
            return
        trial, recs = pending.pop(rec["index"])["trial"], entry["records"]
        value = _mean(recs, spec.objective)
        trial.set_user_attr("evaluated", True)
        trial.set_user_attr("identities", [r["identity"] for r in recs])
        trial.set_user_attr(spec.objective, value if math.isfinite(value) else None)
        errors = [r["error"] for r in recs if r["error"]]
        ok = math.isfinite(value)
        if spec.constraint:
            c = _mean(recs, spec.constraint.observable)
            trial.set_user_attr(spec.constraint.observable, c if math.isfinite(c) else None)
            ok = ok and math.isfinite(c)
            if ok:
                trial.set_constraint(spec.constraint.observable, spec.constraint.min - c)
        if not ok:
            reason = (
                "; ".join(errors)
                or "; ".join(f"{k}: {v}" for r in recs for k, v in r["observable_errors"].items())
                or "no finite value"
            )
            trial.set_user_attr("error", reason[:2000])
            ost.tell(trial, state=TrialState.FAIL)
        else:
            ost.tell(trial, value)
        bar.update(1)

    bar = progress_bar(total=target, initial=done, unit="trial", desc=spec.name, disable=not progress)
    try:
        if todo:
            with open_pool(workers, scheduler) as pool:
                bar.set_postfix_str(pool.description, refresh=False)
                run_points(pool, tasks(), out / "points", simulator, tell)
    finally:
        bar.close()
        trials, best = _write_outputs(study, ost, out)
    evaluated = int(trials["evaluated"].sum()) if len(trials) else 0
    return StudyResult(trials, best, out, evaluated=min(evaluated, target), total=target)


def _trials_table(study: Study, ost) -> pd.DataFrame:
    spec = study.spec
    rows = []
    for t in ost.get_trials(deepcopy=False):
        row = {
            "number": t.number,
            "state": t.state.name,
            **{p: t.params.get(p) for p in spec.params},
            spec.objective: t.user_attrs.get(spec.objective),
        }
        if spec.constraint:
            c = t.user_attrs.get(spec.constraint.observable)
            row[spec.constraint.observable] = c
            row["feasible"] = c is not None and c >= spec.constraint.min
        else:
            row["feasible"] = t.state.name == "COMPLETE"
        row.update(
            evaluated=bool(t.user_attrs.get("evaluated")),
            seeds=str(t.user_attrs.get("seeds", "")),
            error=t.user_attrs.get("error"),
        )
        rows.append(row)
    df = pd.DataFrame(rows)
    for col in spec.observables:
        if col in df:
            df[col] = pd.to_numeric(df[col], errors="coerce").astype("float64")
    return df


def _write_outputs(study: Study, ost, out: Path) -> tuple[pd.DataFrame, pd.DataFrame]:
    spec = study.spec
    trials = _trials_table(study, ost)
    trials.to_csv(out / "trials.csv", index=False)
    if len(trials):
        ok = trials[(trials["state"] == "COMPLETE") & trials["feasible"]]
        best = ok.sort_values(spec.objective, ascending=False).head(spec.n_best)
    else:
        best = trials
    best.to_csv(out / "best.csv", index=False)
    write_json(
        out / "best.json",
        {
            "study": spec.name,
            "objective": spec.objective,
            "direction": "maximize",
            "constraint": spec.constraint.model_dump() if spec.constraint else None,
            "n_trials": int(len(trials)),
            "designs": best.to_dict(orient="records"),
        },
    )
    if len(trials):
        plot_tradeoff(trials, spec, out / "tradeoff.png")
    return trials, best


def plot_tradeoff(trials: pd.DataFrame, spec: StudySpec, path: Path) -> Path:
    """Objective against the constraint observable (or trial number without a constraint),
    one marker per evaluated trial; the feasible region shaded, the best design starred."""
    import matplotlib  # lazy: matplotlib costs 0.33 s at import (measured); only plotting needs it

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    u = units(spec.observables)
    fig, ax = plt.subplots(figsize=(5.5, 4.2), constrained_layout=True)
    xcol = spec.constraint.observable if spec.constraint else "number"
    df = trials.dropna(subset=[spec.objective, xcol]) if xcol in trials else trials.iloc[:0]
    feas = df[df["feasible"].astype(bool)]
    ax.scatter(
        df.loc[~df.index.isin(feas.index), xcol],
        df.loc[~df.index.isin(feas.index), spec.objective],
        c="0.6",
        s=18,
        label="infeasible",
    )
    ax.scatter(feas[xcol], feas[spec.objective], c="C0", s=22, label="feasible")
    if spec.constraint:
        ax.axvspan(
            spec.constraint.min,
            max(df[xcol].max() if len(df) else 0, spec.constraint.min) * 1.05 + 1e-12,
            color="C2",
            alpha=0.12,
            label=f"{xcol} >= {spec.constraint.min:g}",
        )
        ax.axvline(spec.constraint.min, color="C2", lw=1)
    if len(feas):
        b = feas.loc[feas[spec.objective].idxmax()]
        ax.scatter(
            [b[xcol]],
            [b[spec.objective]],
            marker="*",
            s=180,
            c="C3",
            zorder=3,
            label=f"best (trial {int(b['number'])})",
        )
    ax.set_xlabel(xcol if xcol == "number" or u.get(xcol) in (None, "1") else f"{xcol} ({u[xcol]})")
    ax.set_ylabel(spec.objective if u[spec.objective] == "1" else f"{spec.objective} ({u[spec.objective]})")
    ax.set_title(f"{spec.name}: {len(df)} evaluated trials", fontsize=9)
    ax.legend(fontsize=7)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
