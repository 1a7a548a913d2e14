"""Command line of sweeps and studies: ``microswim sweep`` and ``microswim optimize``.

Register with the main group: ``main.add_command(sweep); main.add_command(optimize)``.

    microswim sweep SWEEP.toml -o DIR [--workers N] [--scheduler ADDRESS]   (= sweep run ...)
    microswim sweep SWEEP.toml -o DIR --posterior CALIB_DIR [--draws D] [--compare A B]
    microswim sweep plot DIR
    microswim sweep compare DIR A B
    microswim optimize STUDY.toml -o DIR [--workers N] [--scheduler ADDRESS] [--trials N]

Errors in a sweep or study file exit with status 2 and the message, no traceback; Ctrl-C
exits with 130 after writing what finished (run the same command again to continue).
"""

from __future__ import annotations

import json
import sys
import tomllib
from pathlib import Path

import click
import pandas as pd

from ..base.files import write_text
from ..posterior.bands import design_points, paired_difference
from ..posterior.draws import DEFAULT_DRAWS
from ..posterior.options import posterior_options
from ..posterior.particles import PosteriorError, load_posterior
from ..posterior.report import READING, pair_rows, point_label, select_pair
from .optimize import load_study, run_study
from .plots import plot_sweep, read_sweep_dir
from .posterior import load_posterior_sweep
from .runner import run_sweep
from .spec import SweepError, load_sweep

__all__ = ["sweep", "optimize"]


def _fail(msg: str, code: int = 2):
    click.echo(f"error: {msg}", err=True)
    sys.exit(code)


def _interrupted(out: Path):
    click.echo(f"interrupted; finished runs are saved in {out}; run the same command again to continue", err=True)
    sys.exit(130)


def _parse_set(values) -> dict:
    """``PATH=VALUE`` pairs; VALUE is read as TOML (``3``, ``0.5``, ``"trap"``, ``[1, 2]``)."""
    out = {}
    for item in values:
        path, sep, text = item.partition("=")
        if not sep or not path.strip():
            raise click.BadParameter(f"{item!r}: expected PATH=VALUE", param_hint="--set")
        try:
            out[path.strip()] = tomllib.loads(f"v = {text.strip()}")["v"]
        except tomllib.TOMLDecodeError:
            out[path.strip()] = text.strip()  # a bare word: a string
    return out


class _SweepGroup(click.Group):
    """A group whose unknown first argument (a sweep file) means ``run``:
    ``microswim sweep SWEEP.toml ...`` is ``microswim sweep run SWEEP.toml ...``."""

    def parse_args(self, ctx, args):
        if args and args[0] not in self.commands and not args[0].startswith("-"):
            args = ["run", *args]
        return super().parse_args(ctx, args)


_pool_options = [
    click.option(
        "-o",
        "--output",
        "out_dir",
        required=True,
        type=click.Path(file_okay=False, path_type=Path),
        help="output directory (created; a rerun continues it)",
    ),
    click.option(
        "--workers",
        type=click.IntRange(min=0),
        default=None,
        help="local worker processes (default: all cores; 0: run in this process)",
    ),
    click.option(
        "--scheduler",
        metavar="ADDRESS",
        default=None,
        help="Dask scheduler address (e.g. tcp://host:8786); runs on that cluster instead",
    ),
    click.option("--no-progress", is_flag=True, help="no progress bar"),
    click.option(
        "--set",
        "set_",
        multiple=True,
        metavar="PATH=VALUE",
        help="override a field of the base scenario (repeatable; VALUE in TOML), e.g. --set microswimmers.0.count=10",
    ),
    click.option(
        "--replicates",
        type=click.IntRange(min=1),
        help="override the number of replicates (with --posterior: the runs at the posterior median per point)",
    ),
]


def _with_pool_options(f):
    for opt in reversed(_pool_options):
        f = opt(f)
    return f


@click.group(cls=_SweepGroup, context_settings={"help_option_names": ["-h", "--help"]})
def sweep():
    """Parameter sweeps: run a sweep file (``microswim sweep SWEEP.toml -o DIR``), plot one.

    A sweep file names a base scenario, axes over its fields (dotted paths, e.g.
    environment.ligand.gradient = {start = 0.001, stop = 10, num = 9, log = true}),
    replicates and observables; see microswim.sweep.spec.
    """


def _load(sweep_file, set_, replicates, posterior, draws, allow_repeats):
    """The sweep of SWEEP_FILE, over ``posterior``'s draws when it is given; says what it runs."""
    overrides = {"set_base": _parse_set(set_) or None, "replicates": replicates}
    if posterior is None:
        sw = load_sweep(sweep_file, **overrides)
        click.echo(
            f"{sw.spec.name}: {len(sw.points)} runs ({len(sw.points) // sw.spec.replicates} points x "
            f"{sw.spec.replicates} replicates)",
            err=True,
        )
        return sw
    post = load_posterior(posterior)
    sw = load_posterior_sweep(sweep_file, post, draws, allow_repeats=allow_repeats, **overrides)
    p = sw.posterior
    n_points = len(sw.points) // (p["draws"] + p["median_replicates"])
    click.echo(
        f"{sw.spec.name}: {len(sw.points)} runs ({n_points} points x ({p['draws']} posterior draws + "
        f"{p['median_replicates']} runs at the posterior median)); posterior {post.source}: {post.n} particles, "
        f"{post.n_distinct} distinct",
        err=True,
    )
    if p["warning"]:
        click.echo(f"warning: {p['warning']}", err=True)
    return sw


def _compared(sw, a: str, b: str) -> tuple[int, int]:
    """The design points A and B name in posterior sweep ``sw`` (:func:`microswim.posterior.report.select_pair`)."""
    first = [p for p in sw.points if p.sample.get("draw") == 0]
    return select_pair(pd.DataFrame([p.params for p in first], index=[p.index for p in first], columns=sw.axes), a, b)


def _echo_compare(out_dir: Path, a: str, b: str) -> None:
    """Print (and write DIR/compare.md) the paired differences of points A and B of a posterior sweep."""
    plan, table = read_sweep_dir(out_dir)
    if "posterior" not in plan:
        raise SweepError(f"{out_dir} holds a plain sweep; --compare needs one run with --posterior DIR")
    points = design_points(table, list(plan["axes"]))
    ia, ib = select_pair(points, a, b)

    def label_of(i):
        return f"{i}: {point_label(points.loc[i].to_dict())}"

    lines = [f"A = {label_of(ia)}", f"B = {label_of(ib)}"]
    for o in plan["observables"]:
        lines += ["", f"{o}:", "", *pair_rows(pd.DataFrame([paired_difference(table, ia, ib, o)]), label_of)]
    write_text(out_dir / "compare.md", "# Paired differences\n\n" + "\n".join([*lines, "", READING]) + "\n")
    click.echo("\n".join(lines))
    click.echo(f"wrote {out_dir / 'compare.md'}")


@sweep.command("run")
@click.argument("sweep_file", type=click.Path(dir_okay=False, path_type=Path))
@_with_pool_options
@click.option("--retry-failed", is_flag=True, help="run again the points recorded as failed")
@posterior_options(
    "run every design point at --draws draws from its weighted posterior (the same draws and seeds at every point: "
    "paired) and --replicates runs at the posterior median; writes DIR/predictive.csv, pairs.csv and POSTERIOR.md",
    "posterior draws per design point",
)
@click.option(
    "--compare",
    nargs=2,
    metavar="A B",
    default=None,
    help="with --posterior: print the paired difference A - B and P(A > B) of every observable; a point is "
    "point=N or KEY=VALUE[,KEY=VALUE] (KEY an axis path or its last part, e.g. radius=2.5)",
)
def run_cmd(
    sweep_file,
    out_dir,
    workers,
    scheduler,
    no_progress,
    set_,
    replicates,
    retry_failed,
    posterior,
    draws,
    allow_repeats,
    compare,
):
    """Run SWEEP_FILE into DIR: point files as they finish, then results.parquet and results.csv."""

    if posterior is None and (draws or allow_repeats or compare):
        _fail("--draws, --allow-repeats and --compare go with --posterior DIR")
    try:
        sw = _load(sweep_file, set_, replicates, posterior, draws or DEFAULT_DRAWS, allow_repeats)
        if compare:  # a bad point name fails before anything runs
            _compared(sw, *compare)
        res = run_sweep(
            sw, out_dir, workers=workers, scheduler=scheduler, progress=not no_progress, retry_failed=retry_failed
        )
    except (SweepError, PosteriorError) as e:
        _fail(str(e))
    except KeyboardInterrupt:
        _interrupted(out_dir)
    click.echo(
        f"computed {res.computed}, already done {res.skipped}, failed {res.failed}"
        + (f", with observables not computed {res.observable_errors}" if res.observable_errors else "")
    )
    click.echo(f"wrote {out_dir / 'results.parquet'} and {out_dir / 'results.csv'}")
    if posterior is not None:
        click.echo(f"wrote {out_dir / 'predictive.csv'} and {out_dir / 'POSTERIOR.md'}")
    if compare:
        try:
            _echo_compare(out_dir, *compare)
        except (SweepError, PosteriorError) as e:
            _fail(str(e))


@sweep.command("compare")
@click.argument("out_dir", type=click.Path(file_okay=False, path_type=Path))
@click.argument("a")
@click.argument("b")
def compare_cmd(out_dir, a, b):
    """Paired difference A - B of every observable of the posterior sweep in OUT_DIR, with its 90%
    band and P(A > B); A and B are point=N or KEY=VALUE[,KEY=VALUE] (KEY an axis path or its last part)."""
    try:
        _echo_compare(out_dir, a, b)
    except (SweepError, PosteriorError) as e:
        _fail(str(e))


@sweep.command("plot")
@click.argument("out_dir", type=click.Path(file_okay=False, path_type=Path))
@click.option(
    "-o",
    "--output",
    "plot_dir",
    type=click.Path(file_okay=False, path_type=Path),
    help="directory for the PNGs (default DIR/plots)",
)
def plot_cmd(out_dir, plot_dir):
    """Plot every observable of the sweep in OUT_DIR against every axis (mean +- s.d. over replicates)."""

    try:
        paths = plot_sweep(out_dir, plot_dir)
    except SweepError as e:
        _fail(str(e))
    for p in paths:
        click.echo(f"wrote {p}")


@click.command(context_settings={"help_option_names": ["-h", "--help"]})
@click.argument("study_file", type=click.Path(dir_okay=False, path_type=Path))
@_with_pool_options
@click.option("--trials", "n_trials", type=click.IntRange(min=1), help="total trials (default: the file's n_trials)")
def optimize(study_file, out_dir, workers, scheduler, no_progress, set_, replicates, n_trials):
    """Search a design space (STUDY_FILE) for the best chemotactic guidability at a minimum speed.

    Optuna study stored in DIR/study.db (a rerun resumes it); writes DIR/trials.csv,
    DIR/best.json, DIR/best.csv and DIR/tradeoff.png.
    """
    import optuna  # lazy: optuna costs 0.14 s at import (measured); only optimize needs it

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    try:
        study = load_study(study_file, set_base=_parse_set(set_) or None, replicates=replicates)
        res = run_study(
            study, out_dir, workers=workers, scheduler=scheduler, progress=not no_progress, n_trials=n_trials
        )
    except SweepError as e:
        _fail(str(e))
    except KeyboardInterrupt:
        _interrupted(out_dir)
    click.echo(
        f"{res.evaluated}/{res.total} trials evaluated; {len(res.best)} feasible design(s) in {out_dir / 'best.json'}"
    )
    if len(res.best):
        click.echo(json.dumps(res.best.iloc[0].to_dict(), default=str))
