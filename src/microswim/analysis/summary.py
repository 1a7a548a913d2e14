"""Run a selection of measures on tracks or a result dataset; write
``DIR/summary.json`` and PNG plots.

Headline numbers (names shared with the figure reproductions):

============================  =========  ====================================
key                           unit       meaning
============================  =========  ====================================
``speed_ballistic_um_s``      um/s       MSD = v^2 t^2 fit on lags <= tau_R/3
``diffusion_um2_s``           um^2/s     MSD = 6 D t + c fit on lags >= 3 tau_R
``tau_R_s``                   s          persistent-random-walk fit
``speed_mean_um_s``           um/s       mean instantaneous speed
``helix_radius_um``           um         median over helical segments
``helix_pitch_um``            um         median over helical segments
``helix_frequency_hz``        Hz         median over helical segments
``reorientation_angles_deg``  deg        list, one per interruption
``angle_mode_deg``            deg        kernel-density mode of the angles
``angle_mean_deg``            deg        mean of the angles
``cmc_steady``                1          steady-state CMC (scale -0.5..0.5)
``reversal_bias``             1          relative reversing rate bias
``sync_within``               1          mean activity correlation, same swimmer
``sync_between``              1          mean activity correlation, different swimmers
============================  =========  ====================================

Helix medians use the segments covering at least one full turn. Numbers that
cannot be computed are ``null`` in the JSON (NaN in the returned dict).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd

from . import chemotaxis, plots, reorientation, speed, synchrony
from .msd import bootstrap_over_tracks, ensemble_msd, fit_ballistic, fit_diffusive, fit_persistent_random_walk
from .msd import msd as msd_table
from .helix import segment_tracks
from .tracks import AnalysisInputError, as_tracks, tracks_from_dataset

__all__ = ["MEASURES", "analyze"]

#: Measure names accepted by ``what``.
MEASURES = ("msd", "speed", "helix", "tumbles", "cmc", "reversal", "sync")

#: Unit of every number :func:`analyze` can report ("1": dimensionless).
UNITS = {
    "n_tracks": "1", "duration_total_s": "s", "frame_interval_s": "s",
    "tau_R_s": "s", "tau_R_err_s": "s", "speed_prw_um_s": "um/s", "speed_prw_err_um_s": "um/s",
    "diffusion_prw_um2_s": "um^2/s", "diffusion_prw_err_um2_s": "um^2/s",
    "speed_ballistic_um_s": "um/s", "speed_ballistic_err_um_s": "um/s",
    "ballistic_max_lag_s": "s", "diffusion_um2_s": "um^2/s", "diffusion_err_um2_s": "um^2/s",
    "diffusive_min_lag_s": "s", "msd_errors": "text",
    "speed_mean_um_s": "um/s", "speed_median_um_s": "um/s", "speed_std_um_s": "um/s",
    "helix_radius_um": "um", "helix_pitch_um": "um", "helix_frequency_hz": "Hz",
    "n_helix_segments": "1",
    "reorientation_angles_deg": "deg", "angle_mode_deg": "deg", "angle_mean_deg": "deg",
    "n_reorientations": "1", "reorientation_rate_hz": "1/s",
    "cmc_steady": "1", "cmc_steady_err": "1", "cmc_steady_std": "1",
    "cmc_steady_t_start_s": "s", "drift_um_s": "um/s", "drift_err_um_s": "um/s",
    "reversal_bias": "1", "reversal_bias_err": "1", "reversal_rate_up_hz": "1/s",
    "reversal_rate_down_hz": "1/s", "reversal_smoothing_s": "s",
    "sync_within": "1", "sync_between": "1", "sync_pairs_within": "1",
    "sync_pairs_between": "1",
}


#: MSD fit errors are bootstrap standard errors over tracks (``N_BOOTSTRAP``
#: resamples) when there are at least this many tracks, else curve_fit's.
MIN_BOOTSTRAP_TRACKS = 5
N_BOOTSTRAP = 100


def _parse_what(what):
    if what is None:
        return None
    names = [w.strip() for w in (what.split(",") if isinstance(what, str) else what)]
    bad = [w for w in names if w not in MEASURES]
    if bad:
        raise AnalysisInputError(f"unknown measure(s) {bad}; choose from {list(MEASURES)}")
    return names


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


def _msd(tr, res, tables, out, max_lag_s, figs):
    dur = tr.groupby("particle")["t"].agg(np.ptp).max()
    table = msd_table(tr, max_lag_s=max_lag_s if max_lag_s is not None else dur / 2)
    em = ensemble_msd(table)
    tables["msd"] = em
    dims = len(tr.attrs["dims"])
    sig = em["msd_sem_um2"].to_numpy()
    prw = fit_persistent_random_walk(em["lag_s"], em["msd_um2"], dims=dims, sigma=sig)
    tau = prw.tau
    bal = fit_ballistic(em["lag_s"], em["msd_um2"], max_lag_s=tau / 3, sigma=sig)
    dif = fit_diffusive(em["lag_s"], em["msd_um2"], min_lag_s=3 * tau, dims=dims, sigma=sig)
    err = {"tau": prw.tau_err, "v_prw": prw.v_err, "D_prw": prw.D_err, "v_bal": bal.v_err, "D_dif": dif.D_err}
    n_tracks = table["particle"].nunique()
    if n_tracks >= MIN_BOOTSTRAP_TRACKS:
        # the lags of one track are correlated, so curve_fit's errors are far too small: resample tracks
        rng = np.random.default_rng(0)  # reproducible summaries
        boot = {name: bootstrap_over_tracks(table, fit, n_boot=N_BOOTSTRAP, rng=rng, sigma=sig, **kw)
                for name, fit, kw in (("prw", fit_persistent_random_walk, {"dims": dims}),
                                      ("bal", fit_ballistic, {"max_lag_s": tau / 3}),
                                      ("dif", fit_diffusive, {"min_lag_s": 3 * tau, "dims": dims}))}
        err = {"tau": boot["prw"]["tau"].std(ddof=1), "v_prw": boot["prw"]["v"].std(ddof=1), "D_prw": boot["prw"]["D"].std(ddof=1),
               "v_bal": boot["bal"]["v"].std(ddof=1), "D_dif": boot["dif"]["D"].std(ddof=1)}
        res["msd_errors"] = f"bootstrap over {n_tracks} tracks, {N_BOOTSTRAP} resamples"
    else:
        res["msd_errors"] = (f"curve_fit covariance ({n_tracks} tracks, fewer than {MIN_BOOTSTRAP_TRACKS} to resample; "
                             "the lags are correlated, so these underestimate the error)")
    res.update(tau_R_s=tau, tau_R_err_s=err["tau"], speed_prw_um_s=prw.v,
               speed_prw_err_um_s=err["v_prw"], diffusion_prw_um2_s=prw.D,
               diffusion_prw_err_um2_s=err["D_prw"], speed_ballistic_um_s=bal.v,
               speed_ballistic_err_um_s=err["v_bal"], ballistic_max_lag_s=tau / 3,
               diffusion_um2_s=dif.D, diffusion_err_um2_s=err["D_dif"], diffusive_min_lag_s=3 * tau)
    if out:
        figs.append(plots.plot_msd(em, out / "msd.png", prw=prw, ballistic=bal, diffusive=dif,
                                   dims=dims))


def analyze(data, what=None, out_dir=None, *, length_unit="um", time_unit="s",
            frame_interval=None, box_low=None, box_high=None, axis=None, up=1,
            smoothing_s=1.0, period_s=None, min_angle_deg=20.0, msd_max_lag_s=None,
            plots_on=True):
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
    plots_on : write PNGs (with ``out_dir``).

    Returns
    -------
    dict: the headline numbers and the others in :data:`UNITS`, ``units``
    (key -> unit) and ``tables`` (name -> DataFrame; not written to JSON but
    as ``DIR/<name>.csv``).

    Raises AnalysisInputError for bad input or a measure the input cannot give.
    """
    wanted = _parse_what(what)
    info = {}
    if isinstance(data, pd.DataFrame):
        info["tracks"] = as_tracks(data, length_unit=length_unit, time_unit=time_unit,
                                   frame_interval=frame_interval)
    elif hasattr(data, "data_vars"):
        info = _from_dataset(data, axis)
    else:
        raise AnalysisInputError(f"analyze takes a tracks DataFrame or an xarray Dataset, "
                                 f"got {type(data).__name__}")
    ax = axis or info.get("axis", "x")
    up = info.get("up", up) if axis is None else up
    if box_low is not None or box_high is not None:
        if box_low is None or box_high is None:
            raise AnalysisInputError("give both box_low and box_high")
        info["box"] = (float(box_low), float(box_high))
    tr = info["tracks"]
    can = {"msd", "speed", "helix", "tumbles"}
    if len(tr.attrs["dims"]) != 3:
        can -= {"helix", "tumbles"}
    if "box" in info:
        can |= {"cmc"}
    can |= {"reversal"}
    if "activity" in info:
        can |= {"sync"}
    if wanted is None:
        wanted = [m for m in MEASURES if m in can]
    missing = [m for m in wanted if m not in can]
    if missing:
        why = {"cmc": "channel walls (box_low, box_high)", "sync": "activity traces (a result file)",
               "helix": "3D tracks", "tumbles": "3D tracks"}
        raise AnalysisInputError("cannot compute " + "; ".join(
            f"{m}: needs {why.get(m, '?')}" for m in missing))

    out = Path(out_dir) if out_dir is not None else None
    if out:
        out.mkdir(parents=True, exist_ok=True)
    figs = [] if plots_on and out else None
    out_figs = out if figs is not None else None
    res = {"n_tracks": int(tr["particle"].nunique()),
           "duration_total_s": float(tr.groupby("particle")["t"].agg(np.ptp).sum()),
           "frame_interval_s": float(tr.attrs["frame_interval_s"])}
    tables = {}
    if out_figs:
        figs.append(plots.plot_trajectories(tr, out / "trajectories.png"))
    if "msd" in wanted:
        _msd(tr, res, tables, out_figs, msd_max_lag_s, figs)
    if "speed" in wanted:
        s = speed.instantaneous_speed(tr)["speed_um_s"].to_numpy()
        res.update(speed_mean_um_s=float(np.mean(s)) if len(s) else math.nan,
                   speed_median_um_s=float(np.median(s)) if len(s) else math.nan,
                   speed_std_um_s=float(np.std(s)) if len(s) > 1 else math.nan)
        if out_figs:
            figs.append(plots.plot_histogram(s, out / "speed_hist.png", xlabel="speed (um/s)",
                                             bins=30))
    if "helix" in wanted or "tumbles" in wanted:
        segs, events = segment_tracks(tr, period_s=period_s, min_angle_deg=min_angle_deg)
        tables["helix_segments"] = segs
        full = segs[segs["turns"] >= 1] if len(segs) else segs
        med = {c: float(full[c].median()) if len(full) else math.nan
               for c in ("radius_um", "pitch_um", "frequency_hz")}
        res.update(helix_radius_um=med["radius_um"], helix_pitch_um=med["pitch_um"],
                   helix_frequency_hz=med["frequency_hz"], n_helix_segments=len(full))
    if "tumbles" in wanted:
        ev = reorientation.angles_between_segments(segs, events)  # the segmentation above, not again
        tables["reorientations"] = ev
        ang = ev["angle_deg"].to_numpy(np.float64)
        ang = ang[np.isfinite(ang)]
        res.update(reorientation_angles_deg=[float(a) for a in ang],
                   angle_mode_deg=reorientation.angle_mode(ang),
                   angle_mean_deg=float(ang.mean()) if len(ang) else math.nan,
                   n_reorientations=len(ev),
                   reorientation_rate_hz=len(ev) / res["duration_total_s"]
                   if res["duration_total_s"] > 0 else math.nan)
        if out_figs:
            figs.append(plots.plot_histogram(ang, out / "angles_hist.png", range_=(0, 180),
                                             xlabel="reorientation angle (deg)"))
    if "cmc" in wanted:
        c = chemotaxis.cmc(tr, *info["box"], axis=ax)
        tables["cmc"] = c
        st = chemotaxis.steady_state(c["t_s"], c["cmc"])
        early = (c["t_s"].min(), st.t_start_s if np.isfinite(st.t_start_s) else c["t_s"].max())
        dr = chemotaxis.drift_velocity(tr, axis=ax, t_range_s=early) if (
            (c["t_s"] <= early[1]).sum() >= 3) else {"drift_um_s": math.nan,
                                                     "drift_err_um_s": math.nan}
        res.update(cmc_steady=up * st.value, cmc_steady_err=st.sem, cmc_steady_std=st.std,
                   cmc_steady_t_start_s=st.t_start_s, drift_um_s=up * dr["drift_um_s"],
                   drift_err_um_s=dr["drift_err_um_s"])
        if out_figs:
            figs.append(plots.plot_cmc(c, out / "cmc.png", steady=st))
    if "reversal" in wanted:
        rates = chemotaxis.reversal_rates(tr, axis=ax, smoothing_s=smoothing_s, up=up)
        tables["reversal_rates"] = rates
        b = chemotaxis.reversal_bias(rates)
        res.update(reversal_bias=b["reversal_bias"], reversal_bias_err=b["reversal_bias_err"],
                   reversal_rate_up_hz=b["rate_up_hz"], reversal_rate_down_hz=b["rate_down_hz"],
                   reversal_smoothing_s=smoothing_s)
        if out_figs and len(rates) >= 2:
            binned = chemotaxis.reversal_bias_vs_speed(rates, bins=min(5, len(rates)))
            tables["reversal_bias_vs_speed"] = binned
            figs.append(plots.plot_reversal_bias(binned, out / "reversal_bias.png"))
    if "sync" in wanted:
        sy = synchrony.kinase_synchrony(info["activity"], info["bacterium_body"])
        tables["sync_per_body"] = sy["per_body"]
        res.update(sync_within=sy["sync_within"], sync_between=sy["sync_between"],
                   sync_pairs_within=sy["n_pairs_within"], sync_pairs_between=sy["n_pairs_between"])
        if out_figs:
            figs.append(plots.plot_activity(info["time"], info["activity"],
                                            info["bacterium_body"], out / "activity.png"))
    res = {k: _plain(v) for k, v in res.items()}
    res["units"] = {k: UNITS[k] for k in res}
    res["measures"] = list(wanted)
    if out:
        _write(res, tables, out, figs or [])
    res["tables"] = tables
    return res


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
