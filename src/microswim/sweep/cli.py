"""Command line of sweeps and studies: ``microswim sweep`` and ``microswim optimize``.

Register with the main group: ``main.add_command(sweep); main.add_command(optimize)``.

    microswim sweep SWEEP.toml -o DIR [--workers N] [--scheduler ADDRESS]   (= sweep run ...)
    microswim sweep plot DIR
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

from .optimize import load_study, run_study
from .plots import plot_sweep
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
    click.option("--replicates", type=click.IntRange(min=1), help="override the number of replicates"),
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


@sweep.command("run")
@click.argument("sweep_file", type=click.Path(dir_okay=False, path_type=Path))
@_with_pool_options
@click.option("--retry-failed", is_flag=True, help="run again the points recorded as failed")
def run_cmd(sweep_file, out_dir, workers, scheduler, no_progress, set_, replicates, retry_failed):
    """Run SWEEP_FILE into DIR: point files as they finish, then results.parquet and results.csv."""

    try:
        sw = load_sweep(sweep_file, set_base=_parse_set(set_) or None, replicates=replicates)
        click.echo(
            f"{sw.spec.name}: {len(sw.points)} runs ({len(sw.points) // sw.spec.replicates} points x "
            f"{sw.spec.replicates} replicates)",
            err=True,
        )
        res = run_sweep(
            sw, out_dir, workers=workers, scheduler=scheduler, progress=not no_progress, retry_failed=retry_failed
        )
    except SweepError as e:
        _fail(str(e))
    except KeyboardInterrupt:
        _interrupted(out_dir)
    click.echo(
        f"computed {res.computed}, already done {res.skipped}, failed {res.failed}"
        + (f", with observables not computed {res.observable_errors}" if res.observable_errors else "")
    )
    click.echo(f"wrote {out_dir / 'results.parquet'} and {out_dir / 'results.csv'}")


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
