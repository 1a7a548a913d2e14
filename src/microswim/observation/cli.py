"""``microswim observe RESULT.nc -o TRACKS.csv --observation OBS.toml``: a result file seen through a
microscope (:func:`microswim.observation.observe`), written as a track table that ``analyze`` and
``calibrate`` read like a lab's."""

from __future__ import annotations

from pathlib import Path

import click
import numpy as np

from ..io import ResultError, open_result, result_scenario
from .microscope import observe as run_observe
from .microscope import view_overlaps
from .spec import ObservationError, load_observation


class _Refused(click.ClickException):
    """A user's mistake: one line, no traceback, exit status 2."""

    exit_code = 2


@click.command("observe")
@click.argument("result", type=click.Path(exists=True, dir_okay=False, path_type=Path))
@click.option(
    "-o",
    "--out",
    "out",
    required=True,
    type=click.Path(dir_okay=False, path_type=Path),
    help="Track table to write: .csv or .parquet (particle, body, frame, t, x, y[, z]; um, s).",
)
@click.option(
    "--observation",
    "obs_file",
    required=True,
    type=click.Path(exists=True, dir_okay=False, path_type=Path),
    help="TOML file with an [observation] table (view, frames, exposure, noise, selection).",
)
@click.option("--overwrite", is_flag=True, help="Replace an existing track table.")
def observe(result, out, obs_file, overwrite):
    """See RESULT.nc as a microscope does (view, frames, blur, noise, cut tracks); write a track table."""
    if out.suffix.lower() not in (".csv", ".parquet", ".pq"):
        raise click.UsageError(f"-o {out.name}: write a .csv or .parquet track table")
    if out.exists() and not overwrite:
        raise _Refused(f"{out} exists; give --overwrite to replace it")
    try:
        obs = load_observation(obs_file)
        ds = open_result(result)
    except (ObservationError, ResultError) as e:
        raise _Refused(" ".join(str(e).split("\n"))) from None
    try:
        scenario = result_scenario(ds)
        box = scenario.environment.box
        if box is not None and not view_overlaps(obs, box.low, box.high):
            lo, hi = obs.view.bounds()
            raise _Refused(
                f"observation.view {list(lo)} .. {list(hi)} um does not overlap the simulated box "
                f"{list(box.low)} .. {list(box.high)} um"
            )
        t = np.asarray(ds["time"].values, dtype=np.float64)
        pos = np.asarray(ds["position"].transpose("time", "body", ...).values, dtype=np.float64)
        seen = run_observe(t, pos, obs)
    except ObservationError as e:
        raise _Refused(" ".join(str(e).split("\n"))) from None
    finally:
        ds.close()
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(out.name + ".partial")
    if out.suffix.lower() == ".csv":
        seen.tracks.to_csv(tmp, index=False)
    else:
        seen.tracks.to_parquet(tmp, index=False)
    tmp.replace(out)
    click.echo(f"wrote {out}: {seen.describe()}")
