"""Run a selection of measures on tracks or a result dataset; write
``DIR/summary.json`` and PNG plots.

Every number has a key naming its unit (``speed_ballistic_um_s``, ``diffusion_um2_s``,
``tau_R_s``, ``helix_radius_um``, ``cmc_steady``, ...); the keys, their units and what each
measure needs are declared once, in :mod:`.measures` (the docs' measures reference is generated
from it, :func:`microswim.analysis.measures.markdown`).

Helix medians use the segments covering at least one full turn. Numbers that
cannot be computed are ``null`` in the JSON (NaN in the returned dict). :func:`analyze` runs
the measures asked for in registry order: each one's ``compute`` (numbers and tables), then, when
it writes plots, its ``plot``.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd

from . import measures, plots, turning
from .measures import NAMES, REGISTRY, UNITS, Run
from .noise import Noise, noise_from_user
from .segmentation import segmentation_method
from .tracks import AnalysisInputError, as_tracks, tracks_from_dataset

__all__ = ["MEASURES", "UNITS", "analyze"]

#: Measure names accepted by ``what`` (declared in :mod:`.measures`).
MEASURES = NAMES


def _from_dataset(ds, axis):
    info = {"tracks": tracks_from_dataset(ds)}
    attrs = ds.attrs
    if axis is None and "ligand_direction" in attrs:
        d = np.asarray(attrs["ligand_direction"], dtype=np.float64)
        k = int(np.argmax(np.abs(d)))
        info["axis"], info["up"] = "xyz"[k], int(np.sign(d[k]) or 1)
    ax = info.get("axis", axis or "x")
    if "box_low" in attrs and "box_high" in attrs:
        k = "xyz".index(ax)
        info["box"] = (float(np.ravel(attrs["box_low"])[k]), float(np.ravel(attrs["box_high"])[k]))
    if "activity" in ds and "bacterium_body" in ds:
        info["activity"] = np.asarray(ds["activity"].transpose("time", ...).values)
        info["bacterium_body"] = np.asarray(ds["bacterium_body"].values)
        info["time"] = np.asarray(ds["time"].values, dtype=np.float64)
    return info


def analyze(
    data,
    what=None,
    out_dir=None,
    *,
    length_unit="um",
    time_unit="s",
    frame_interval=None,
    box_low=None,
    box_high=None,
    axis=None,
    up=1,
    smoothing_s=1.0,
    period_s=None,
    min_angle_deg=20.0,
    msd_max_lag_s=None,
    turn_step_s=None,
    turn_min_displacement_um=0.0,
    noise=None,
    exposure_s=0.0,
    segmentation=None,
    plots_on=True,
):
    """Run the selected measures and (with ``out_dir``) write the summary and plots.

    Parameters
    ----------
    data : tracks table (see :func:`microswim.analysis.as_tracks`) or a result
        ``xarray.Dataset`` (``microswim.io.open_result``); from a dataset the
        gradient axis, its direction, the channel walls and the activity traces
        are read from its attributes and variables.
    what : list or comma-separated str of :data:`MEASURES`; default every
        measure the input supports.
    out_dir : directory for ``summary.json``, PNGs and CSV tables (created).
    length_unit, time_unit, frame_interval : units of a tracks table.
    box_low, box_high : channel walls along ``axis``, um (``cmc``, ``reversal``
        on tracks tables; override the dataset's).
    axis : gradient axis, "x", "y" or "z" (default: the dataset's
        ``ligand_direction``, else "x"); ``up``: +1 if the attractant increases
        towards +axis, -1 otherwise.
    smoothing_s : Gaussian smoothing of the projected motion for ``reversal``, s.
    period_s, min_angle_deg : helix segmentation (see
        :func:`microswim.analysis.helix.helical_segments`).
    msd_max_lag_s : largest MSD lag, s (default half the longest track).
    turn_step_s, turn_min_displacement_um : the step (s, rounded to whole frames; default 0.1 s,
        at least one frame) and the noise floor (um) of the turning angles (see
        :mod:`microswim.analysis.turning`).
    noise : the localisation noise (:mod:`microswim.analysis.noise`): None (default: estimated
        from the tracks and reported, ``noise_*`` keys, with a ``noise_warning`` where it biases the
        numbers, but nothing corrected: the numbers of noise-free tracks stay as they were),
        ``"estimate"`` (estimated and corrected for), or the microscope's standard deviation, um:
        one number (every axis), two (lateral, axial) or one per axis.
    exposure_s : the camera's exposure, s (motion blur; 0: none or not known).
    segmentation : the helix segmentation method used with a noise corrected for (``helix``,
        ``tumbles``), a name of :data:`microswim.analysis.segmentation.SEGMENTATION_METHODS`
        (None: its default, ``DEFAULT_NOISY_METHOD``); without a noise, the window method of
        noise-free tracks.
    plots_on : write PNGs (with ``out_dir``).

    Returns
    -------
    dict: the headline numbers and the others in :data:`UNITS`, ``units``
    (key -> unit) and ``tables`` (name -> DataFrame; not written to JSON but
    as ``DIR/<name>.csv``).

    Raises AnalysisInputError for bad input or a measure the input cannot give.
    """
    wanted = measures.parse_what(what)
    info = {}
    if isinstance(data, pd.DataFrame):
        info["tracks"] = as_tracks(data, length_unit=length_unit, time_unit=time_unit, frame_interval=frame_interval)
    elif hasattr(data, "data_vars"):
        info = _from_dataset(data, axis)
    else:
        raise AnalysisInputError(f"analyze takes a tracks DataFrame or an xarray Dataset, got {type(data).__name__}")
    if box_low is not None or box_high is not None:
        if box_low is None or box_high is None:
            raise AnalysisInputError("give both box_low and box_high")
        info["box"] = (float(box_low), float(box_high))
    tr = info["tracks"]
    noise = _noise_option(noise, tr, exposure_s)
    run = Run(
        tr,
        axis=axis or info.get("axis", "x"),
        up=info.get("up", up) if axis is None else up,
        box=info.get("box"),
        activity=info.get("activity"),
        bacterium_body=info.get("bacterium_body"),
        time=info.get("time"),
        smoothing_s=smoothing_s,
        period_s=period_s,
        min_angle_deg=min_angle_deg,
        msd_max_lag_s=msd_max_lag_s,
        turn_step_s=turn_step_s,
        turn_min_displacement_um=turn_min_displacement_um,
        noise=noise,
        exposure_s=float(exposure_s),
        segmentation=None if segmentation is None else segmentation_method(segmentation).name,
    )
    has = run.has()
    if wanted is None:
        wanted = [m for m in NAMES if not measures.unmet([m], has)]
    missing = measures.unmet(wanted, has)
    if missing:
        raise AnalysisInputError(measures.input_error(missing))

    runs = set(wanted) | {i for m in wanted for i in REGISTRY[m].includes}
    # bad options stop before the output folder is made
    _check_options(runs, tr.attrs["frame_interval_s"], turn_step_s, turn_min_displacement_um, period_s)

    out = Path(out_dir) if out_dir is not None else None
    if out:
        out.mkdir(parents=True, exist_ok=True)
    run.out = out if plots_on and out else None
    t_of = tr.groupby("particle")["t"]
    run.res = res = {
        "n_tracks": int(tr["particle"].nunique()),
        "duration_total_s": float((t_of.max() - t_of.min()).sum()),
        "frame_interval_s": float(tr.attrs["frame_interval_s"]),
    }
    if run.out:
        run.figs.append(plots.plot_trajectories(tr, out / "trajectories.png"))
    for m in NAMES:  # registry order, whatever the order asked
        if m in runs:
            REGISTRY[m].compute(run)
            if run.out and REGISTRY[m].plot is not None:
                REGISTRY[m].plot(run)
    tables, figs = run.tables, run.figs
    res = {k: _plain(v) for k, v in res.items()}
    res["units"] = {k: UNITS[k] for k in res}
    res["measures"] = list(wanted)
    if out:
        _write(res, tables, out, figs)
    res["tables"] = tables
    return res


#: the fewest frames per helix turn the segmentation and the fits can see: chords of a quarter
#: turn are at least one frame, and less than half a turn passes between samples
MIN_FRAMES_PER_TURN = 4


def _check_options(runs, dt, turn_step_s, turn_min_displacement_um, period_s):
    """AnalysisInputError for bad options of the measures ``runs`` (dt: the frame interval, s)."""
    if "turning" in runs:
        turning.check_options(turn_step_s, turn_min_displacement_um)
        if turn_step_s is not None and np.isfinite(dt):
            turning.step_frames(turn_step_s, dt)
    if runs & {"helix", "tumbles"} and period_s is not None:
        _check_period(period_s, dt)


def _check_period(period_s, dt):
    """AnalysisInputError for a helix period (s) that is not positive, or that the frame
    interval ``dt`` (s) is too long to see (fewer than :data:`MIN_FRAMES_PER_TURN` frames per
    turn)."""
    if not (math.isfinite(period_s) and period_s > 0):
        raise AnalysisInputError(f"period_s = {period_s!r}: the helix period must be a number > 0 (s)")
    if math.isfinite(dt) and period_s < MIN_FRAMES_PER_TURN * dt * (1 - 1e-9):
        raise AnalysisInputError(
            f"period_s = {period_s:g} s is {period_s / dt:.3g} frames at the tracks' {1 / dt:.4g} frames/s: a helix "
            f"needs at least {MIN_FRAMES_PER_TURN} frames per turn to be seen, so at this frame rate the fastest "
            f"helix that can be fitted turns at {1 / (MIN_FRAMES_PER_TURN * dt):.4g} Hz (period "
            f"{MIN_FRAMES_PER_TURN * dt:.3g} s); record faster or leave out helix and tumbles"
        )


def _noise_option(noise, tracks, exposure_s):
    """``analyze``'s ``noise`` as the :class:`Run` takes it: None, "estimate" or a :class:`Noise`
    checked against the tracks (AnalysisInputError for a wrong count, a negative value, or a noise
    larger than every track's extent on its axis)."""
    if noise is None or isinstance(noise, Noise):
        return noise
    if isinstance(noise, str):
        if noise.strip().lower() == "estimate":
            return "estimate"
        try:
            noise = [float(v) for v in noise.replace(",", " ").split()]
        except ValueError:
            raise AnalysisInputError(
                f"noise = {noise!r}: give 'estimate' or the noise in um (one number, 'lateral,axial' or 'x,y,z')"
            ) from None
    dims = list(tracks.attrs["dims"])
    nz = noise_from_user(noise, len(dims), exposure_s=float(exposure_s))
    g = tracks.groupby("particle")[dims]
    extent = (g.max() - g.min()).max().to_numpy(np.float64)
    for axis, sig, ext in zip(dims, nz.sigma_um, extent):
        if sig > ext:
            raise AnalysisInputError(
                f"noise on {axis} = {sig:g} um is larger than the extent of every track on that axis "
                f"(at most {ext:.3g} um): check the unit (um) or the axes' order (lateral, axial)"
            )
    return nz


def _plain(v):
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, np.floating):
        return float(v)
    return v


def _jsonable(v):
    if isinstance(v, (list, tuple)):
        return [_jsonable(x) for x in v]
    if isinstance(v, dict):
        return {k: _jsonable(x) for k, x in v.items()}
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        return float(v) if math.isfinite(v) else None
    return v


def _write(res, tables, out, figs):
    doc = {**res, "plots": [Path(f).name for f in figs]}
    (out / "summary.json").write_text(json.dumps(_jsonable(doc), indent=2, allow_nan=False))
    for name, df in tables.items():
        df.to_csv(out / f"{name}.csv", index=False)
