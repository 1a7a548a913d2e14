"""The paper's figures over a calibration's posterior: ``microswim reproduce FIGURE... --posterior DIR``.

Each of ``D`` draws from the weighted posterior (:func:`microswim.posterior.draws.draw_particles`,
seeded with ``--seed``) is a preset (:mod:`.presets`): the calibration's base scenario with the
draw's values set, whose first microswimmer group gives every bead group of every figure its
:data:`~.presets.PRESET_FIELDS`. Draw ``d`` reproduces the figures exactly as
``microswim reproduce FIGURE --preset P_d --seed S+d`` would (``S`` = ``--seed``), so every design
point of a figure (a gradient, a bead size, a number of cells) runs at the same parameters in a
draw: differences between them are paired by parameters; the simulation seeds within a figure
follow the figure's own rule (:meth:`.common.Context.seeds`). ``R`` more reproductions run at the
posterior median (each parameter's weighted median), seeds ``S + MEDIAN_SEED_OFFSET + r``: the
simulation noise at a fixed parameter.

Layout of the output folder::

    DIR/posterior.json            the plan: posterior, draws (particle, seed, values), median, sizes
    DIR/draws/dNNN/FIGURE/        draw NNN's reproduction (figure.png, summary.json)
    DIR/median/rNN/FIGURE/        the same at the posterior median
    DIR/FIGURE/posterior.json     per headline number: band over draws, noise, paired differences
    DIR/FIGURE/posterior.png      the figure's numbers against its design parameter, with bands
    DIR/REPORT.md                 all of it in tables

A draw's figure folder is renamed into place when complete (:func:`.runner.run_figure`), so an
interrupted run keeps every finished (draw, figure) and the same command continues; more draws
or replicates extend the plan (the first draws of a seed do not depend on their number). The
folder is written by one process at a time (:mod:`microswim.base.locking`).
"""

from __future__ import annotations

import hashlib
import importlib
import json
import math
from pathlib import Path
from typing import Callable

import numpy as np
import pandas as pd

from ..base.files import write_json, write_text
from ..base.locking import folder_writer
from ..base.paths import parse_path, set_path
from ..config import ScenarioError, scenario_from_dict
from ..posterior.bands import MAX_PAIR_POINTS, band_note, draw_band, pairs_table, predictive_summary
from ..posterior.draws import DEFAULT_DRAWS, DEFAULT_REPLICATES, check_draws, draw_plan
from ..posterior.particles import Posterior, PosteriorError
from ..posterior.report import READING, p_matrix_rows, summary_rows
from . import common
from .presets import PRESET_FIELDS, preset_of
from .runner import FIGURES, module, run_figure

__all__ = [
    "MEDIAN_SEED_OFFSET",
    "check_study_paths",
    "draw_preset",
    "study_plan",
    "figure_table",
    "figure_posterior",
    "reproduce_posterior",
    "posterior_report",
]

#: the root seed of median replicate r is ``seed + MEDIAN_SEED_OFFSET + r`` (draws use seed + d)
MEDIAN_SEED_OFFSET = 100_000
#: a scenario to carry the draws when the posterior comes without its calibration's base
_BARE_BASE = {"name": "posterior", "simulation": {"duration": 1.0, "dt": 0.001}, "microswimmers": [{"count": 1}]}


def check_study_paths(posterior: Posterior) -> None:
    """Every calibrated path must be a field the studies' bead groups take from a preset:
    ``microswimmers.0.<one of PRESET_FIELDS>[...]``. Raises :class:`PosteriorError` naming it."""
    for name in posterior.names:
        p = parse_path(name)
        if len(p) < 3 or p[0] != "microswimmers" or p[1] != 0 or p[2] not in PRESET_FIELDS:
            raise PosteriorError(
                f"posterior {posterior.source}: parameter {name!r} is not one the studies' bead groups take; "
                f"reproduce --posterior sets microswimmers.0.{{{', '.join(PRESET_FIELDS)}}} (and the fields below "
                "them) of every bead group, and keeps each study's own design and environment"
            )


def draw_preset(posterior: Posterior, values: dict[str, float], label: str) -> dict:
    """The preset of one parameter vector: the calibration's base scenario (or a bare one) with
    ``values`` (path -> value) set, validated, its first group's :data:`PRESET_FIELDS`."""
    data = json.loads(json.dumps(posterior.base if posterior.base is not None else _BARE_BASE))
    for path, v in values.items():
        set_path(data, path, float(v))
    try:
        sc = scenario_from_dict(data, source="")
    except ScenarioError as e:
        raise PosteriorError(
            f"posterior {label}: {str(e).replace('invalid scenario :', 'invalid scenario:')}"
        ) from None
    return preset_of(sc, label)


def study_plan(
    posterior: Posterior,
    *,
    draws: int,
    replicates: int,
    seed: int,
    quick: bool,
    bead_scale: float,
    warning: str | None = None,
) -> dict:
    """The JSON-able plan of a posterior reproduction (module docstring;
    :func:`~microswim.posterior.draws.draw_plan` with the seeds S + d and S + MEDIAN_SEED_OFFSET + r);
    ``identity`` covers what the numbers depend on besides the number of draws and replicates."""
    key = {"posterior": posterior.fingerprint(), "seed": seed, "quick": quick, "bead_scale": bead_scale}
    plan = draw_plan(
        posterior,
        draws,
        seed,
        replicates,
        warning,
        draw_seeds=[seed + d for d in range(draws)],
        median_seeds=[seed + MEDIAN_SEED_OFFSET + r for r in range(replicates)],
    )
    return {
        "identity": hashlib.sha256(json.dumps(key, sort_keys=True).encode()).hexdigest()[:16],
        **plan,
        "quick": quick,
        "bead_scale": bead_scale,
    }


def _jobs(plan: dict) -> list[tuple[str, int, int, dict]]:
    """(kind, index, seed, values) of every reproduction, the median runs interleaved with the
    first draws (so that an interrupted study already has its noise)."""
    draws = [("draw", d, s, v) for d, (s, v) in enumerate(zip(plan["draw_seeds"], plan["values"]))]
    med = [("median", r, s, plan["median"]) for r, s in enumerate(plan["median_seeds"])]
    out = []
    for i in range(max(len(draws), len(med))):
        out += draws[i : i + 1] + med[i : i + 1]
    return out


def _folder(out: Path, kind: str, index: int) -> Path:
    return out / ("draws" if kind == "draw" else "median") / (f"d{index:03d}" if kind == "draw" else f"r{index:02d}")


def _label(plan: dict, kind: str, index: int) -> str:
    if kind == "draw":
        return f"{plan['source']} draw {index} (particle {plan['particles'][index]})"
    return f"{plan['source']} posterior median (replicate {index})"


def _done(path: Path, label: str, seed: int, plan: dict) -> bool:
    try:
        s = json.loads((path / "summary.json").read_text())
    except (OSError, ValueError):
        return False
    return (s.get("preset"), s.get("seed"), s.get("quick"), s.get("bead_scale", 1.0)) == (
        label,
        seed,
        plan["quick"],
        plan["bead_scale"],
    )


def _check_folder(out: Path, plan: dict) -> None:
    try:
        old = json.loads((out / "posterior.json").read_text()).get("identity")
    except (OSError, ValueError):
        return
    if old != plan["identity"]:
        raise PosteriorError(
            f"{out} holds a posterior reproduction of another posterior, seed or size; use another -o DIR"
        )


# ---------------------------------------------------------------------------------- aggregation
def _number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def figure_table(mod, runs: list[tuple[str, int, dict]]) -> list[tuple[str | None, list, pd.DataFrame, list[str]]]:
    """The tidy tables of one figure's runs ``(kind, index, summary)``: per block
    ``(design key, design values, table, observables)``; the first block holds the numbers given
    per design point (the figure's first headline key, when it is a list, is the design), the
    second the figure's single numbers (design key None). Observables are the figure's headline
    ``KEYS`` that vary between runs (``*_err`` left out: a run's own sampling error); the table has
    the columns of a posterior sweep's (``point``, the design, ``kind``, ``draw``, ``replicate``,
    ``status``, one per observable)."""
    first = runs[0][2]
    design = mod.KEYS[0] if isinstance(first.get(mod.KEYS[0]), list) else None
    values = list(first[design]) if design else []
    per_point, single = [], []
    for k in mod.KEYS:
        if k == design or k.endswith("_err"):
            continue
        vs = [r[2].get(k) for r in runs]
        varies = len({json.dumps(v) for v in vs}) > 1
        if all(isinstance(v, list) and len(v) == len(values) and all(x is None or _number(x) for x in v) for v in vs):
            per_point += [k] if varies and design else []
        elif all(v is None or _number(v) for v in vs):
            single += [k] if varies else []
    blocks = []
    for key, names, n in ((design, per_point, len(values)), (None, single, 1)):
        if not names:
            continue
        rows = [
            {
                "point": i,
                **({key: values[i]} if key else {}),
                "kind": kind,
                "draw": idx if kind == "draw" else None,
                "replicate": idx if kind == "median" else 0,
                "status": "ok",
                **{o: _value(s.get(o)[i] if key else s.get(o)) for o in names},
            }
            for kind, idx, s in runs
            for i in range(n)
        ]
        blocks.append((key, values if key else [None], pd.DataFrame(rows), names))
    return blocks


def _value(v) -> float:
    return math.nan if v is None else float(v)


def _runs_of(out: Path, name: str, plan: dict) -> list[tuple[str, int, dict]]:
    runs = []
    for kind, idx, seed, _ in _jobs(plan):
        path = _folder(out, kind, idx) / name
        if _done(path, _label(plan, kind, idx), seed, plan):
            runs.append((kind, idx, json.loads((path / "summary.json").read_text())))
    return runs


def figure_posterior(out: Path, name: str, plan: dict) -> dict | None:
    """Write ``DIR/NAME/posterior.json`` and ``posterior.png`` from the finished runs of figure
    ``name``; return the record (None when no run finished)."""
    mod = module(name)
    runs = _runs_of(out, name, plan)
    if not runs:
        return None
    rec = {
        "figure": name,
        "title": mod.TITLE,
        "draws": sum(k == "draw" for k, _, _ in runs),
        "median_runs": sum(k == "median" for k, _, _ in runs),
        "sizes": runs[0][2].get("sizes"),
        "blocks": [],
    }
    for key, values, table, names in figure_table(mod, runs):
        summary = predictive_summary(table, [key] if key else [], names)
        pairs = pairs_table(table, names) if key and len(values) <= MAX_PAIR_POINTS else None
        rec["blocks"].append(
            {
                "design": key,
                "values": values,
                "observables": names,
                "summary": summary.to_dict("records"),
                "pairs": [] if pairs is None else pairs.to_dict("records"),
            }
        )
    (out / name).mkdir(parents=True, exist_ok=True)
    write_json(out / name / "posterior.json", _clean(rec))
    _plot(out / name / "posterior.png", rec, plan)
    return rec


def _clean(v):
    """JSON-able: numpy scalars to Python, pandas' NA to None."""
    if isinstance(v, dict):
        return {str(k): _clean(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_clean(x) for x in v]
    if isinstance(v, np.generic):
        return v.item()
    if v is pd.NA:
        return None
    return v


def _plot(path: Path, rec: dict, plan: dict) -> None:
    blocks = [b for b in rec["blocks"] if b["design"]]
    if not blocks:
        return
    b = blocks[0]
    n = len(b["observables"])
    fig = common.figure(min(n, 3), math.ceil(n / 3), size=(4.2, 3.4))
    summary = pd.DataFrame(b["summary"])
    log = b["design"].startswith("gradient")
    for k, obs in enumerate(b["observables"]):
        ax = fig.add_subplot(math.ceil(n / 3), min(n, 3), k + 1)
        rows = summary[summary["observable"] == obs].sort_values("point")
        draw_band(ax, b["values"], rows, True)
        if log:
            ax.set_xscale("log")
        ax.set_xlabel(b["design"])
        ax.set_ylabel(obs)
        common.label(ax, "", obs)
    fig.suptitle(f"{rec['figure']}: {band_note(rec['draws'], rec['median_runs'])}", fontsize=8)
    fig.savefig(path, dpi=110)


# ---------------------------------------------------------------------------------- running
def reproduce_posterior(
    figures,
    out,
    posterior: Posterior,
    *,
    draws: int = DEFAULT_DRAWS,
    replicates: int = DEFAULT_REPLICATES,
    seed: int = 1,
    quick: bool = False,
    workers: int | None = None,
    bead_scale: float = 1.0,
    allow_repeats: bool = False,
    echo: Callable | None = None,
    command: str = "",
) -> dict:
    """Reproduce ``figures`` at ``draws`` draws of ``posterior`` and ``replicates`` runs at its
    median into ``out`` (module docstring); return ``{figure: posterior record}``.

    Everything that can be refused is refused before anything runs or is written: a calibrated
    path the bead groups do not take, a draw that makes an invalid scenario, more draws than
    distinct particles without ``allow_repeats``, a folder holding another plan
    (:class:`PosteriorError`). Ctrl-C keeps the finished reproductions and writes the records
    and the report of what finished.
    """
    check_study_paths(posterior)
    warning = check_draws(posterior, draws, allow_repeats)
    names = list(FIGURES) if "all" in figures else list(dict.fromkeys(figures))
    for n in names:
        module(n)
    plan = study_plan(
        posterior, draws=draws, replicates=replicates, seed=seed, quick=quick, bead_scale=bead_scale, warning=warning
    )
    plan.update(figures=names, command=command)
    presets = {(k, i): draw_preset(posterior, v, _label(plan, k, i)) for k, i, _, v in _jobs(plan)}
    _check_folder(Path(out), plan)
    return _run(Path(out), plan, presets, workers or common.default_workers(), echo)


@folder_writer("out", PosteriorError, "posterior reproduction folder")  # one writer (microswim.base.locking)
def _run(out: Path, plan: dict, presets: dict, workers: int, echo) -> dict:
    write_json(out / "posterior.json", plan)
    for m in ("microswim.engine", "microswim.runner", "microswim.analysis"):
        importlib.import_module(m)  # one snapshot of the code for the whole run (as reproduce)
    pool = common.make_pool(workers)
    try:
        for kind, idx, s, _ in _jobs(plan):
            folder = _folder(out, kind, idx)
            for n in plan["figures"]:
                if _done(folder / n, _label(plan, kind, idx), s, plan):
                    continue
                summary = run_figure(
                    n,
                    folder,
                    quick=plan["quick"],
                    seed=s,
                    workers=workers,
                    executor=pool,
                    preset=presets[(kind, idx)],
                    bead_scale=plan["bead_scale"],
                )
                if echo:
                    echo(f"{kind} {idx} {n}: {summary['wall_time_s']:.1f} s")
    finally:
        if pool is not None:
            pool.shutdown(cancel_futures=True)
        done = {n: r for n in plan["figures"] if (r := figure_posterior(out, n, plan)) is not None}
        write_text(out / "REPORT.md", posterior_report(plan, done))
    return done


# ---------------------------------------------------------------------------------- report
def _design_label(key: str | None, v) -> str:
    return "-" if key is None else f"{key} = {v:g}" if isinstance(v, float) else f"{key} = {v}"


def posterior_report(plan: dict, records: dict) -> str:
    """REPORT.md of a posterior reproduction: the plan, then per figure and headline number the
    band over draws with its noise and parameter parts, and P(row > column) between its design
    points (:mod:`microswim.posterior.bands` for every column)."""
    units = plan.get("units") or {}
    lines = [
        "# The paper's figures over a calibration's posterior",
        "",
        f"Command: `{plan.get('command') or 'microswim reproduce ... --posterior'}`.",
        "",
        f"Posterior: `{plan['source']}` ({plan['n_particles']} particles, {plan['n_distinct']} distinct of positive "
        f"weight); {plan['draws']} draws by weight planned (seed {plan['seed']}; each figure below says how many "
        "finished), draw d reproduced as `--preset` of its "
        f"values with `--seed {plan['seed']}+d`; {plan['median_replicates']} reproduction(s) at the posterior median "
        f"(seeds {plan['seed']} + {MEDIAN_SEED_OFFSET} + r). Sizes: {'--quick' if plan['quick'] else 'full'}"
        + (f", beads per channel point x {plan['bead_scale']:g}" if plan["bead_scale"] != 1.0 else "")
        + ".",
        "",
        "Posterior median: "
        + ", ".join(f"{p} = {v:.4g}{' ' + units[p] if units.get(p) else ''}" for p, v in plan["median"].items())
        + ".",
        "",
        READING,
    ]
    if plan.get("warning"):
        lines += ["", f"Warning: {plan['warning']}."]
    for name, rec in records.items():
        lines += ["", f"## {name}: {rec['title']}", "", f"{rec['draws']} draws, {rec['median_runs']} median runs."]
        if any(b["design"] for b in rec["blocks"]):
            lines += ["", f"![{name} over the posterior]({name}/posterior.png)"]
        for b in rec["blocks"]:
            summary, pairs = pd.DataFrame(b["summary"]), pd.DataFrame(b["pairs"])
            labels = [_design_label(b["design"], v) for v in b["values"]]
            for obs in b["observables"]:
                rows = summary[summary["observable"] == obs]
                lines += ["", f"**{obs}**", "", *summary_rows(rows, lambda i: labels[i])]
                if len(pairs):
                    short = [f"{v:g}" if isinstance(v, float) else str(v) for v in b["values"]]
                    lines += ["", *p_matrix_rows(pairs[pairs["observable"] == obs], short)]
    return "\n".join(lines) + "\n"
