"""The command line: a thin layer over the library (``microswim --help``)."""

from __future__ import annotations

import importlib
import sys
from pathlib import Path

import click

from . import __version__
from .config import ScenarioError, load_scenario


def _fail(msg: str, code: int = 2):
    click.echo(f"error: {msg}", err=True)
    sys.exit(code)


class LazyGroup(click.Group):
    """A group whose heavier subcommands are imported only when used (click docs, "Lazily Loading
    Subcommands"). Their one-line help is kept here, so that ``microswim --help`` imports none of
    them (0.2 s against 2.2 s, measured); ``tests/test_io_cli.py`` holds it equal to each command's own."""

    #: name -> ("module:attribute", the command's short help)
    lazy = {
        "analyze": (
            "microswim.analysis.cli:analyze",
            "Measure trajectories in INPUT (result file, CSV/Parquet track table, or TrackMate XML or spots CSV); "
            "write DIR/summary.json, tables and plots.",
        ),
        "sweep": (
            "microswim.sweep.cli:sweep",
            "Parameter sweeps: run a sweep file (``microswim sweep SWEEP.toml -o DIR``), plot one.",
        ),
        "optimize": (
            "microswim.sweep.cli:optimize",
            "Search a design space (STUDY_FILE) for the best chemotactic guidability at a minimum speed.",
        ),
        "reproduce": (
            "microswim.studies.cli:reproduce",
            "Reproduce the paper's FIGUREs (fig2 ... figS4, or all): DIR/FIGURE/figure.png, "
            "DIR/FIGURE/summary.json and DIR/REPORT.md with each result beside the paper's.",
        ),
        "view": (
            "microswim.viewer.cli:view",
            "Write an interactive 3D view of RESULT.nc: one self-contained HTML page (no server, no network).",
        ),
        "movie": (
            "microswim.viewer.cli:movie",
            "Write a movie of RESULT.nc (.mp4 through ffmpeg, or .gif): cells run/tumble, a clock, the gradient.",
        ),
        "schema": (
            "microswim.schema:schema",
            "Write the JSON Schema of scenario files, for editors to complete and check them (Taplo).",
        ),
        "calibrate": (
            "microswim.calibration.cli:calibrate",
            "Fit the model's free parameters to measured tracks or target statistics (CALIB.toml); write "
            "DIR/posterior.parquet, DIR/summary.json, DIR/best.toml and plots.",
        ),
        "observe": (
            "microswim.observation.cli:observe",
            "See RESULT.nc as a microscope does (view, frames, blur, noise, cut tracks); write a track table.",
        ),
    }

    def list_commands(self, ctx):
        return sorted(set(super().list_commands(ctx)) | set(self.lazy))

    def get_command(self, ctx, name):
        if name in self.lazy:
            module, attr = self.lazy[name][0].split(":")
            return getattr(importlib.import_module(module), attr)
        return super().get_command(ctx, name)

    def invoke(self, ctx):
        """Run the command; a file the system refuses (a folder that does not exist, no permission,
        a full disk) is one line naming the path, not a traceback."""
        try:
            return super().invoke(ctx)
        except OSError as e:
            _fail(f"{e.filename}: {e.strerror or e}" if e.filename is not None else str(e))

    def format_commands(self, ctx, formatter):
        """The commands' one-line help, the lazy ones' from :attr:`lazy` (no import)."""
        rows = []
        limit = formatter.width - 6 - max(len(n) for n in self.list_commands(ctx))
        for name in self.list_commands(ctx):
            if name in self.lazy:
                text = self.lazy[name][1]
                rows.append((name, text if len(text) <= limit else text[: max(limit - 3, 0)].rsplit(" ", 1)[0] + "..."))
            else:
                cmd = super().get_command(ctx, name)
                if cmd is not None and not cmd.hidden:
                    rows.append((name, cmd.get_short_help_str(limit)))
        if rows:
            with formatter.section("Commands"):
                formatter.write_dl(rows)


@click.group(cls=LazyGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="microswim")
def main():
    """Simulate bacteria-driven microswimmers and chemotactic E. coli (Zhuang, Park, Sitti 2017)."""


@main.command()
@click.argument("scenario", required=False, type=click.Path(dir_okay=False, path_type=Path))
@click.option("-o", "--output", type=click.Path(dir_okay=False, path_type=Path), help="result file to write (.nc)")
@click.option(
    "--resume", "resume", type=click.Path(dir_okay=False, path_type=Path), help="continue an interrupted result file"
)
@click.option("--overwrite", is_flag=True, help="replace an existing result file")
@click.option(
    "--threads", type=click.IntRange(min=1), help="numba threads (default: all cores); results do not depend on it"
)
@click.option(
    "--backend",
    type=click.Choice(["numba", "numpy"]),
    default="numba",
    show_default=True,
    help="compiled kernels or the NumPy reference",
)
@click.option("--no-progress", is_flag=True, help="no progress bar")
@click.option(
    "--flush-seconds",
    type=click.FloatRange(min=0),
    default=5.0,
    show_default=True,
    help="wall time between commits to the result file (at least 9x a commit's own cost; "
    "0: at every recording point); a hard kill loses only the frames since the last commit",
)
@click.option("--no-check", is_flag=True, help="skip the check that the run fits in memory and its result on the disk")
def run(scenario, output, resume, overwrite, threads, backend, no_progress, flush_seconds, no_check):
    """Run SCENARIO.toml into a result file, or --resume an interrupted one."""
    # lazy, in every command here: the result-file and engine modules cost 0.5 s at import
    # (measured), matplotlib 0.26 s more for `plot`; `microswim --help` and `scenario` need neither
    from .io import ResultError
    from .runner import RunInterrupted, resume_run, run_scenario

    try:
        if resume is not None:
            if scenario is not None or output is not None:
                _fail("--resume RESULT takes no SCENARIO and no -o (the scenario is in the result file)")
            path = resume_run(
                resume,
                backend=backend,
                threads=threads,
                progress=not no_progress,
                flush_seconds=flush_seconds,
                check=not no_check,
            )
        else:
            if scenario is None or output is None:
                _fail("give SCENARIO.toml and -o RESULT.nc (or --resume RESULT.nc)")
            sc = load_scenario(scenario)
            if not no_progress:
                from .runner import estimate_resources

                click.echo(f"{sc.name}: needs {estimate_resources(sc).describe()}", err=True)
            path = run_scenario(
                sc,
                output,
                backend=backend,
                threads=threads,
                progress=not no_progress,
                overwrite=overwrite,
                flush_seconds=flush_seconds,
                check=not no_check,
            )
    except (ScenarioError, ResultError) as e:
        _fail(str(e))
    except RunInterrupted as e:
        click.echo(f"{e}\nresume with: microswim run --resume {e.path}", err=True)
        sys.exit(130)
    click.echo(f"wrote {path}")


@main.command()
@click.argument("result", type=click.Path(dir_okay=False, path_type=Path))
def info(result):
    """Describe a result file: scenario, sizes, simulated time, seed, version."""
    from .io import ResultError, open_result

    try:
        ds = open_result(result)
    except ResultError as e:
        _fail(str(e))
    with ds:
        a = ds.attrs
        t = ds["time"].values
        kinds = ds["body_kind"].values
        click.echo(f"file:              {result}")
        status = a.get("status")
        if status == "running":
            status = (
                f"running (if no run is writing it, it was stopped without warning: "
                f"`microswim run --resume {result}` continues it)"
            )
        click.echo(f"status:            {status}")
        click.echo(f"microswim version: {a.get('microswim_version')}")
        click.echo(f"seed:              {a.get('seed')}")
        click.echo(f"dt:                {a.get('dt')} s; recorded every {a.get('record_interval')} s")
        click.echo(f"simulated:         {t[-1] if len(t) else 0:g} of {a.get('duration')} s ({len(t)} frames)")
        click.echo(
            f"bodies:            {int((kinds == 0).sum())} microswimmers, {int((kinds == 1).sum())} free bacteria"
        )
        click.echo(f"bacteria:          {ds.sizes['bacterium']}")
        recorded = [v for v in ("position", "orientation", "motor_state", "activity", "methylation") if v in ds]
        click.echo(f"recorded:          {', '.join(recorded)}")
        click.echo(f"wall events:       {ds.sizes.get('event', 0)}")
        click.echo("scenario:")
        for line in str(a["scenario_toml"]).splitlines():
            click.echo(f"  {line}")


@main.command()
@click.argument("result", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "-o",
    "--output",
    required=True,
    type=click.Path(dir_okay=False, path_type=Path),
    help="tracks.csv or tracks.parquet",
)
def export(result, output):
    """Export body tracks as a table: particle, frame, t, x, y, z (trackpy layout)."""
    from .io import ResultError, export_tracks, open_result

    try:
        with open_result(result) as ds:
            export_tracks(ds, output)
    except ResultError as e:
        _fail(str(e))
    click.echo(f"wrote {output}")


@main.command()
@click.argument("result", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "-o", "--output", required=True, type=click.Path(dir_okay=False, path_type=Path), help="picture to write (.png)"
)
@click.option("--max-bodies", default=50, show_default=True, type=click.IntRange(min=1))
def plot(result, output, max_bodies):
    """Draw the trajectories of a result file (3D and xy)."""
    from .io import ResultError, open_result
    from .plots import plot_trajectories

    try:
        with open_result(result) as ds:
            if "position" not in ds:
                _fail(f"{result} has no recorded positions (simulation.record)")
            plot_trajectories(ds, output, max_bodies)
    except ResultError as e:
        _fail(str(e))
    click.echo(f"wrote {output}")


if __name__ == "__main__":  # pragma: no cover
    main()
