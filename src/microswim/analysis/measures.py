"""The analysis measures, each declared once: name, summary keys and their units, what it needs,
a one-line description and the function that computes it.

Everything that names a measure reads this registry: :func:`microswim.analysis.analyze` (which
runs the measures in registry order and writes their keys), the ``microswim analyze --what``
choices and help, the sweep observables (:mod:`microswim.sweep.observables`) and the calibration
statistics (:mod:`microswim.calibration.statistics`). A measure is one :class:`Measure`::

    Measure(
        name="cmc",
        description="chemotactic migration coefficient in the channel: steady state and early drift",
        needs=(BOX,),
        keys={"cmc_steady": "1", "cmc_steady_err": "1", ..., "drift_um_s": "um/s", ...},
        observables=("cmc_steady", ...),   # the keys a sweep may collect
        statistics=("cmc_steady", ...),    # the keys a calibration may fit
        compute=_cmc,                      # writes those keys (in that order) into a Run
    )

A :class:`Need` is something not every input has (3D tracks, channel walls, activity traces);
the error a user sees for a measure the input or the base scenario cannot give is written once,
from it (:func:`unmet`, :func:`input_error`, :func:`scenario_errors`).

Units: "1" dimensionless, "text" a sentence; vectors (calibration only) name theirs.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from . import chemotaxis, plots, reorientation, synchrony, turning
from .helix import segment_canonical
from .msd import (
    bootstrap_over_tracks,
    ensemble_msd,
    fit_ballistic,
    fit_diffusive,
    fit_persistent_random_walk,
    per_track_sums,
)
from .msd import msd as msd_table
from .noise import Noise, estimate_noise
from .pertrack import (
    CombineOptions,
    TrackSet,
    by_track,
    combine_helix,
    combine_msd,
    combine_speed,
    combine_tumbles,
    combine_turning,
    helix_pieces,
    msd_fits,
    noise_kwargs,
    separation_problem,
    speed_pieces,
    tumble_pieces,
)
from .tracks import AnalysisInputError

__all__ = [
    "Need",
    "Measure",
    "Run",
    "THREE_D",
    "BOX",
    "ACTIVITY",
    "NEEDS",
    "MSD_FRAMES",
    "HELIX_FRAMES",
    "REGISTRY",
    "NAMES",
    "COMMON_KEYS",
    "UNITS",
    "parse_what",
    "unknown",
    "unmet",
    "input_error",
    "scenario_errors",
    "tracks_errors",
]

#: MSD fit errors are bootstrap standard errors over tracks (``N_BOOTSTRAP``
#: resamples) when there are at least this many tracks, else curve_fit's.
MIN_BOOTSTRAP_TRACKS = 5
N_BOOTSTRAP = 100


# ---------------------------------------------------------------- what a measure needs
@dataclass(frozen=True)
class Need:
    """Something a measure needs that not every input has.

    ``tracks``: what the analysis input must give ("channel walls (box_low, box_high)");
    ``in_input``: whether an analysis input (a :class:`Run`) gives it; ``scenario``: what a base
    scenario must give, for sweeps and calibrations (None: every scenario gives it);
    ``in_scenario``: whether a scenario gives it.
    """

    name: str
    tracks: str
    in_input: Callable[[Any], bool]
    scenario: str | None = None
    in_scenario: Callable[[Any], bool] | None = None


THREE_D = Need("3d", "3D tracks (x, y, z)", lambda run: len(run.tracks.attrs["dims"]) == 3)
BOX = Need(
    "box",
    "channel walls (box_low, box_high)",
    lambda run: run.box is not None,
    "a channel: the base scenario has no [environment.box]",
    lambda sc: sc.environment.box is not None,
)
ACTIVITY = Need(
    "activity",
    "activity traces (a result file)",
    lambda run: run.activity is not None,
    "'activity' in the base scenario's simulation.record",
    lambda sc: "activity" in sc.simulation.record,
)
#: the fewest frames without a gap an MSD fit needs in the longest track: three lags within half of
#: it (the persistent random walk has two parameters)
MSD_MIN_FRAMES = 8
#: the fewest frames without a gap the helix segmentation needs to split a piece (shorter pieces
#: are one segment; a fit takes 6): two segments of a reorientation
HELIX_MIN_FRAMES = 12
MSD_FRAMES = Need(
    "msd frames",
    f"a track of at least {MSD_MIN_FRAMES} frames without a gap (three MSD lags within half its length)",
    lambda run: run.longest_piece() >= MSD_MIN_FRAMES,
)
HELIX_FRAMES = Need(
    "helix frames",
    f"a track of at least {HELIX_MIN_FRAMES} frames without a gap (two helical segments)",
    lambda run: run.longest_piece() >= HELIX_MIN_FRAMES,
)
#: every need a measure may declare
NEEDS = (THREE_D, BOX, ACTIVITY, MSD_FRAMES, HELIX_FRAMES)


# ---------------------------------------------------------------- one call of analyze
@dataclass
class Run:
    """What :func:`microswim.analysis.analyze` hands every measure: the input and options, and the
    summary (``res``), tables and plot paths the measures write. ``out`` is the plot folder (None:
    no plots)."""

    tracks: pd.DataFrame
    axis: str = "x"
    up: int = 1
    box: tuple[float, float] | None = None
    activity: np.ndarray | None = None
    bacterium_body: np.ndarray | None = None
    time: np.ndarray | None = None
    smoothing_s: float = 1.0
    period_s: float | None = None
    min_angle_deg: float = 20.0
    msd_max_lag_s: float | None = None
    turn_step_s: float | None = None
    turn_min_displacement_um: float = 0.0
    #: the localisation noise: None (estimated and reported, nothing corrected), "estimate"
    #: (estimated and corrected for) or a given :class:`~microswim.analysis.noise.Noise`
    noise: Any = None
    #: the camera's exposure, s (motion blur; 0: none or not known)
    exposure_s: float = 0.0
    #: the helix segmentation method with a noise corrected for
    #: (:data:`~microswim.analysis.segmentation.SEGMENTATION_METHODS`; None: its default)
    segmentation: str | None = None
    out: Path | None = None
    res: dict[str, Any] = field(default_factory=dict)
    tables: dict[str, pd.DataFrame] = field(default_factory=dict)
    figs: list = field(default_factory=list)
    #: what a measure's plot draws beyond its tables (fits, pooled values), by measure name
    drawn: dict[str, Any] = field(default_factory=dict)
    _segments: tuple | None = field(default=None, repr=False)
    _pieces: TrackSet | None = field(default=None, repr=False)
    _noise: Noise | None = field(default=None, repr=False)

    def noise_record(self) -> Noise:
        """The noise of these tracks: the given one, or estimated from them (once per run)."""
        if self._noise is None:
            if isinstance(self.noise, Noise):
                self._noise = self.noise
            else:
                self._noise = estimate_noise(self.tracks, exposure_s=self.exposure_s)
        return self._noise

    def correction(self) -> Noise | None:
        """The noise the measures correct for: None unless the user gave one or asked for the
        estimate (``noise="estimate"``); an estimate that failed corrects nothing (its reason is
        in the summary's ``noise_source``)."""
        if self.noise is None:
            return None
        nz = self.noise_record()
        return nz if nz.known else None

    def longest_piece(self) -> int:
        """The most frames of one track without a gap."""
        lo, hi = turning.gap_free_pieces(self.tracks["particle"].to_numpy(), self.tracks["frame"].to_numpy())
        return int(np.max(hi - lo)) if len(lo) else 0

    def has(self) -> set[str]:
        """The names of the :class:`Need` s this input meets."""
        return {n.name for n in NEEDS if n.in_input(self)}

    def segments(self):
        """The helical segments and interruptions of the tracks, computed once per run (helix and
        tumbles share them)."""
        if self._segments is None:
            noise = self.correction()
            self._segments = segment_canonical(  # the tracks are as_tracks' already
                self.tracks,
                period_s=self.period_s,
                min_angle_deg=self.min_angle_deg,
                noise_um=None if noise is None else noise.sigma_um,
                method=self.segmentation,
            )
        return self._segments

    def pieces(self) -> TrackSet:
        """The per-track pieces (:mod:`.pertrack`) the per-track measures of this run have filled in,
        one entry per track in :func:`~microswim.analysis.iter_tracks` order."""
        if self._pieces is None:
            tr = self.tracks
            particles = pd.unique(tr["particle"])
            self._pieces = TrackSet(np.asarray(particles), float(tr.attrs["frame_interval_s"]), len(tr.attrs["dims"]))
        return self._pieces

    def weights(self) -> np.ndarray:
        """Equal weights: each track once."""
        return np.ones(self.pieces().n, dtype=np.int64)


# ---------------------------------------------------------------- the measures
#: the share of the MSD at one frame above which uncorrected noise is warned of
NOISE_WARN_SHARE = 0.05


def _given_above_estimate(given: Noise, est: Noise) -> str:
    """A warning when a given noise is more than twice what the tracks carry on some axis (the
    estimate plus 3 of its errors): tracks smoothed before export, or a wrong value; '' else."""
    if not est.known:
        return ""
    sig, e_sig, e_err = np.asarray(given.sigma_um), np.asarray(est.sigma_um), np.asarray(est.sigma_err_um)
    above = sig > 2 * (e_sig + 3 * e_err)
    if not above.any():
        return ""
    axes = ", ".join(
        f"{a}: {s:.3g} um given, {e:.2g} +- {err:.1g} estimated"
        for a, s, e, err, up in zip("xyz", sig, e_sig, e_err, above)
        if up
    )
    return (
        f"the given noise is more than twice what the tracks carry ({axes}): if the tracks were smoothed "
        "before export, the smoothing has already removed the noise and correcting again biases the numbers the "
        "other way; give no noise for smoothed tracks (docs: noise.md)"
    )


def _noise(run: Run) -> None:
    nz = run.noise_record()
    run.res.update(nz.summary())
    warning = ""
    if run.noise is not None and not nz.known:
        warning = f"nothing corrected for noise: {nz.reason}"
    elif isinstance(run.noise, Noise):
        warning = _given_above_estimate(nz, estimate_noise(run.tracks, exposure_s=run.exposure_s))
    elif run.noise is None and nz.known:
        d = run.tracks.groupby("particle")[list(run.tracks.attrs["dims"])].diff().to_numpy()
        ok = np.all(np.isfinite(d), axis=1) & (run.tracks["frame"].diff().to_numpy() == 1)
        msd1 = float(np.mean(np.sum(d[ok] ** 2, axis=1))) if ok.any() else math.nan
        share = nz.offset_um2() / msd1 if msd1 > 0 else math.nan
        if share > NOISE_WARN_SHARE:
            lat, ax = nz.lateral()[0], nz.axial()[0]
            warning = (
                f"the tracks carry localisation noise ({lat:.3g} um lateral"
                + (f", {ax:.3g} um axial" if math.isfinite(ax) else "")
                + f", estimated) that makes up {share:.0%} of the MSD at one frame: the ballistic speed, the helices "
                "and the reorientations are biased by it; analyze with noise='estimate' (--noise estimate) or give "
                "the microscope's value (--noise)"
            )
    run.res["noise_warning"] = warning


def _msd(run: Run) -> None:
    tr, res = run.tracks, run.res
    g = tr.groupby("particle")["t"]
    dur = (g.max() - g.min()).max()
    table = msd_table(tr, max_lag_s=run.msd_max_lag_s if run.msd_max_lag_s is not None else dur / 2)
    em = ensemble_msd(table)
    run.tables["msd"] = em
    dims = len(tr.attrs["dims"])
    sig = em["msd_sem_um2"].to_numpy()
    noise = run.correction()
    kw_prw, kw_bal = noise_kwargs(noise)
    prw, bal, dif = msd_fits(em["lag_s"], em["msd_um2"], sig, dims, noise)
    tau = prw.tau
    err = {"tau": prw.tau_err, "v_prw": prw.v_err, "D_prw": prw.D_err, "v_bal": bal.v_err, "D_dif": dif.D_err}
    n_tracks = table["particle"].nunique()
    if n_tracks >= MIN_BOOTSTRAP_TRACKS:
        # the lags of one track are correlated, so curve_fit's errors are far too small: resample tracks
        rng = np.random.default_rng(0)  # reproducible summaries
        sums = per_track_sums(table)
        boot = {
            name: bootstrap_over_tracks(sums, fit, n_boot=N_BOOTSTRAP, rng=rng, sigma=sig, **kw)
            for name, fit, kw in (
                ("prw", fit_persistent_random_walk, {"dims": dims, "start": (prw.v, prw.tau), **kw_prw}),
                ("bal", fit_ballistic, {"max_lag_s": tau / 3, **kw_bal}),
                ("dif", fit_diffusive, {"min_lag_s": 3 * tau, "dims": dims}),
            )
        }
        err = {
            "tau": boot["prw"]["tau"].std(ddof=1),
            "v_prw": boot["prw"]["v"].std(ddof=1),
            "D_prw": boot["prw"]["D"].std(ddof=1),
            "v_bal": boot["bal"]["v"].std(ddof=1),
            "D_dif": boot["dif"]["D"].std(ddof=1),
        }
        res["msd_errors"] = f"bootstrap over {n_tracks} tracks, {N_BOOTSTRAP} resamples"
    else:
        res["msd_errors"] = (
            f"curve_fit covariance ({n_tracks} tracks, fewer than {MIN_BOOTSTRAP_TRACKS} to resample; "
            "the lags are correlated, so these underestimate the error)"
        )
    problem = separation_problem(em["lag_s"], em["msd_um2"], noise, tau / 3)
    if problem:  # a number the noise swamps is not printed
        bal = dataclasses.replace(bal, v=math.nan, v_err=math.nan)
        err["v_bal"] = math.nan
    res["msd_noise_offset_um2"] = noise.offset_um2() if noise is not None else 0.0
    res["msd_warning"] = problem
    res.update(
        tau_R_s=tau,
        tau_R_err_s=err["tau"],
        speed_prw_um_s=prw.v,
        speed_prw_err_um_s=err["v_prw"],
        diffusion_prw_um2_s=prw.D,
        diffusion_prw_err_um2_s=err["D_prw"],
        speed_ballistic_um_s=bal.v,
        speed_ballistic_err_um_s=err["v_bal"],
        ballistic_max_lag_s=tau / 3,
        diffusion_um2_s=dif.D,
        diffusion_err_um2_s=err["D_dif"],
        diffusive_min_lag_s=3 * tau,
    )
    run.drawn["msd"] = {"prw": prw, "ballistic": bal, "diffusive": dif, "dims": dims}


def _plot_msd(run: Run) -> None:
    run.figs.append(plots.plot_msd(run.tables["msd"], run.out / "msd.png", **run.drawn["msd"]))


def _speed(run: Run) -> None:
    ts = run.pieces()
    ts.speeds, s = speed_pieces(run.tracks)
    run.res.update(combine_speed(ts, run.weights(), CombineOptions()))
    run.drawn["speed"] = s


def _plot_speed(run: Run) -> None:
    run.figs.append(
        plots.plot_histogram(run.drawn["speed"], run.out / "speed_hist.png", xlabel="speed (um/s)", bins=30)
    )


def _turning(run: Run) -> None:
    ta = turning.turning_angles(run.tracks, step_s=run.turn_step_s, min_displacement_um=run.turn_min_displacement_um)
    run.tables["turning_angles"] = ta
    a = ta["angle_deg"].to_numpy(np.float64)
    ts = run.pieces()
    ts.turns = by_track(run.tracks, ta["particle"].to_numpy(), a)
    run.res.update(turn_step_s=ta.attrs["step_s"], turn_min_displacement_um=float(run.turn_min_displacement_um))
    run.res.update(combine_turning(ts, run.weights(), CombineOptions()))


def _plot_turning(run: Run) -> None:
    ta = run.tables["turning_angles"]
    run.figs.append(
        plots.plot_histogram(
            ta["angle_deg"].to_numpy(np.float64),
            run.out / "turn_angles_hist.png",
            range_=(0, 180),
            xlabel=f"turning angle over {ta.attrs['step_s']:.3g} s (deg)",
        )
    )


def _helix(run: Run) -> None:
    segs, _ = run.segments()
    run.tables["helix_segments"] = segs
    ts = run.pieces()
    ts.helix = helix_pieces(run.tracks, segs)
    run.res.update(combine_helix(ts, run.weights(), CombineOptions()))


#: where the noisy segmentation was measured to break (docs/noise-segmentation.md): the chord noise
#: against the helix's normal speed, 4 sigma / (pi R), above which the angle mode falls by 17-22 deg
#: (the printed model at 0.1, 0.5 um: 2.1; it holds at 0.85 and below)
NOISE_HELIX_RATIO = 1.0
#: and, with fewer frames a turn than this, the ratio above which it breaks (4.4 frames a turn at
#: 0.85: mode -16 deg, rate -18 %; it holds at 0.21)
FEW_FRAMES_PER_TURN, FEW_FRAMES_RATIO = 5.0, 0.5
#: the largest lateral noise, um, at which the 2D reorientations were measured to hold (at 0.1 um
#: their rate falls by 21-44 %)
NOISE_2D_HOLDS_UM = 0.05


def reorientation_warning(noise: Noise | None, radius_um: float, frequency_hz: float, dt: float) -> str:
    """The warning of a 3D segmentation with the noise ``noise`` corrected for, on helices of median
    radius ``radius_um`` (um) and frequency ``frequency_hz`` (Hz) sampled every ``dt`` s, beyond the
    level where it was measured to break ('' within it, or without a noise)."""
    if noise is None or not (math.isfinite(radius_um) and radius_um > 0):
        return ""
    sig = max(noise.sigma_um)
    q = 4 * sig / (math.pi * radius_um)
    frames = 1.0 / (frequency_hz * dt) if frequency_hz > 0 else math.inf
    if q > NOISE_HELIX_RATIO:
        why = (
            f"the noise ({sig:.3g} um) makes the chord noise {q:.2g} times the helix's normal speed "
            f"(4 sigma / (pi R), R = {radius_um:.3g} um)"
        )
    elif frames < FEW_FRAMES_PER_TURN and q > FEW_FRAMES_RATIO:
        why = f"the helix turns in {frames:.2g} frames and the chord noise is {q:.2g} times its normal speed"
    else:
        return ""
    return (
        f"{why}: beyond where the noisy segmentation was measured to hold (ratio {NOISE_HELIX_RATIO:g}; "
        f"{FEW_FRAMES_RATIO:g} below {FEW_FRAMES_PER_TURN:g} frames a turn), the angle mode falls by up to ~20 deg "
        "and the rate by up to ~40 % (docs/noise-segmentation.md)"
    )


def _tumbles(run: Run) -> None:
    segs, events = run.segments()
    ev = reorientation.angles_between_segments(segs, events)  # the helix segmentation, not again
    run.tables["reorientations"] = ev
    ts = run.pieces()
    ts.angles, ts.n_events = tumble_pieces(run.tracks, ev)
    ang = ev["angle_deg"].to_numpy(np.float64)
    ang = ang[np.isfinite(ang)]
    run.res["reorientation_angles_deg"] = [float(a) for a in ang]
    run.res.update(combine_tumbles(ts, run.weights(), CombineOptions(total_s=run.res["duration_total_s"])))
    run.res["reorientation_warning"] = reorientation_warning(
        run.correction(), run.res["helix_radius_um"], run.res["helix_frequency_hz"], run.res["frame_interval_s"]
    )
    run.drawn["tumbles"] = ang


def _tumbles_2d(run: Run) -> None:
    noise = run.correction()
    ev = reorientation.reorientations_2d(
        run.tracks,
        noise_um=None if noise is None else noise.sigma_um[:2],
        period_s=run.period_s,
        min_angle_deg=run.min_angle_deg,
    )
    run.tables["reorientations_2d"] = ev
    ts = TrackSet(np.asarray(pd.unique(run.tracks["particle"])), float(run.tracks.attrs["frame_interval_s"]), 2)
    ts.angles, ts.n_events = tumble_pieces(run.tracks, ev)
    out = combine_tumbles(ts, run.weights(), CombineOptions(total_s=run.res["duration_total_s"]))
    ang = ev["angle_deg"].to_numpy(np.float64)
    ang = ang[np.isfinite(ang)]
    run.res["reorientation_angles_2d_deg"] = [float(a) for a in ang]
    run.res.update(
        angle_mode_2d_deg=out["angle_mode_deg"],
        angle_mean_2d_deg=out["angle_mean_deg"],
        n_reorientations_2d=out["n_reorientations"],
        reorientation_rate_2d_hz=out["reorientation_rate_hz"],
    )
    lateral = 0.0 if noise is None else max(noise.sigma_um[:2])
    run.res["reorientation_2d_warning"] = (
        f"the lateral noise ({lateral:.3g} um) is above {NOISE_2D_HOLDS_UM:g} um, the largest at which the 2D "
        "reorientations were measured to hold: at 0.1 um their rate falls by 21-44 % (docs/noise-segmentation.md)"
        if lateral > NOISE_2D_HOLDS_UM
        else ""
    )
    run.drawn["tumbles2d"] = ang


def _plot_tumbles_2d(run: Run) -> None:
    run.figs.append(
        plots.plot_histogram(
            run.drawn["tumbles2d"],
            run.out / "angles_2d_hist.png",
            range_=(0, 180),
            xlabel="reorientation angle of the projected (x, y) motion (deg)",
        )
    )


def _plot_tumbles(run: Run) -> None:
    run.figs.append(
        plots.plot_histogram(
            run.drawn["tumbles"], run.out / "angles_hist.png", range_=(0, 180), xlabel="reorientation angle (deg)"
        )
    )


def _cmc(run: Run) -> None:
    tr, ax = run.tracks, run.axis
    c = chemotaxis.cmc(tr, *run.box, axis=ax)
    run.tables["cmc"] = c
    st = chemotaxis.steady_state(c["t_s"], c["cmc"])
    early = (c["t_s"].min(), st.t_start_s if np.isfinite(st.t_start_s) else c["t_s"].max())
    if (c["t_s"] <= early[1]).sum() >= 3:
        dr = chemotaxis.drift_velocity(tr, axis=ax, t_range_s=early)
    else:
        dr = {"drift_um_s": math.nan, "drift_err_um_s": math.nan}
    run.res.update(
        cmc_steady=run.up * st.value,
        cmc_steady_err=st.sem,
        cmc_steady_std=st.std,
        cmc_steady_t_start_s=st.t_start_s,
        drift_um_s=run.up * dr["drift_um_s"],
        drift_err_um_s=dr["drift_err_um_s"],
    )
    run.drawn["cmc"] = st


def _plot_cmc(run: Run) -> None:
    run.figs.append(plots.plot_cmc(run.tables["cmc"], run.out / "cmc.png", steady=run.drawn["cmc"]))


def _reversal(run: Run) -> None:
    rates = chemotaxis.reversal_rates(run.tracks, axis=run.axis, smoothing_s=run.smoothing_s, up=run.up)
    run.tables["reversal_rates"] = rates
    b = chemotaxis.reversal_bias(rates)
    run.res.update(
        reversal_bias=b["reversal_bias"],
        reversal_bias_err=b["reversal_bias_err"],
        reversal_rate_up_hz=b["rate_up_hz"],
        reversal_rate_down_hz=b["rate_down_hz"],
        reversal_smoothing_s=run.smoothing_s,
    )


def _plot_reversal(run: Run) -> None:
    rates = run.tables["reversal_rates"]
    if len(rates) >= 2:  # the binned bias is the plot's (a table only with plots, as before)
        binned = chemotaxis.reversal_bias_vs_speed(rates, bins=min(5, len(rates)))
        run.tables["reversal_bias_vs_speed"] = binned
        run.figs.append(plots.plot_reversal_bias(binned, run.out / "reversal_bias.png"))


def _sync(run: Run) -> None:
    sy = synchrony.kinase_synchrony(run.activity, run.bacterium_body)
    run.tables["sync_per_body"] = sy["per_body"]
    run.res.update(
        sync_within=sy["sync_within"],
        sync_between=sy["sync_between"],
        sync_pairs_within=sy["n_pairs_within"],
        sync_pairs_between=sy["n_pairs_between"],
    )


def _plot_sync(run: Run) -> None:
    run.figs.append(plots.plot_activity(run.time, run.activity, run.bacterium_body, run.out / "activity.png"))


@dataclass(frozen=True)
class Measure:
    """One analysis measure (see the module docstring).

    name : the name ``what`` takes.  description : one line, for help texts.
    keys : summary key -> unit, in the order ``compute`` writes them.
    needs : the :class:`Need` s it has beyond 2D tracks.
    compute : ``compute(run)`` writes ``keys`` into ``run.res`` (tables into ``run.tables``, what
    its plot draws beyond them into ``run.drawn[name]``); it draws nothing.
    plot : ``plot(run)`` draws what ``compute`` left into ``run.out`` (``run.figs``); ``analyze``
    calls it after ``compute`` when it writes plots (None: the measure has no plot).
    includes : measures whose keys it reports too (run before it, even when not asked for).
    observables : the keys a sweep may collect.  statistics : the keys a calibration may fit.
    vectors : calibration-only vector statistics -> unit.
    combine : for a per-track measure, ``combine(ts, w, opts)``: its numbers from the per-track
    pieces ``ts`` (a :class:`~microswim.analysis.pertrack.TrackSet`) over the multiset of tracks
    with multiplicities ``w`` (:mod:`.pertrack`); ``compute`` fills the pieces from the tracks and
    combines them with equal weights, the calibration with its (resampled) weights.
    per_track : it has a ``combine``: the calibration combines its statistics from per-track pieces
    (fast); otherwise it runs ``analyze`` on the (resampled) tracks (slow).
    """

    name: str
    description: str
    keys: dict[str, str]
    compute: Callable[[Run], None]
    needs: tuple[Need, ...] = ()
    includes: tuple[str, ...] = ()
    observables: tuple[str, ...] = ()
    statistics: tuple[str, ...] = ()
    vectors: dict[str, str] = field(default_factory=dict)
    combine: Callable[[TrackSet, np.ndarray, CombineOptions], dict] | None = None
    plot: Callable[[Run], None] | None = None

    @property
    def per_track(self) -> bool:
        return self.combine is not None

    def __post_init__(self):
        for what in ("observables", "statistics"):
            extra = [k for k in getattr(self, what) if k not in self.keys]
            if extra:
                raise ValueError(f"measure {self.name!r}: {what} {extra} are not among its keys")


#: the keys every summary has, whatever the measures
COMMON_KEYS = {"n_tracks": "1", "duration_total_s": "s", "frame_interval_s": "s"}

_MEASURES = (
    Measure(
        "noise",
        "localisation noise per axis, estimated from the tracks (analysis.noise) or given, with its error",
        keys={
            "noise_lateral_um": "um",
            "noise_lateral_err_um": "um",
            "noise_axial_um": "um",
            "noise_axial_err_um": "um",
            "noise_source": "text",
            "noise_exposure_s": "s",
            "noise_warning": "text",
        },
        compute=_noise,
        observables=("noise_lateral_um", "noise_axial_um"),
    ),
    Measure(
        "msd",
        "mean squared displacement: persistent-random-walk, ballistic and diffusive fits",
        keys={
            "msd_errors": "text",
            "msd_noise_offset_um2": "um^2",
            "msd_warning": "text",
            "tau_R_s": "s",
            "tau_R_err_s": "s",
            "speed_prw_um_s": "um/s",
            "speed_prw_err_um_s": "um/s",
            "diffusion_prw_um2_s": "um^2/s",
            "diffusion_prw_err_um2_s": "um^2/s",
            "speed_ballistic_um_s": "um/s",
            "speed_ballistic_err_um_s": "um/s",
            "ballistic_max_lag_s": "s",
            "diffusion_um2_s": "um^2/s",
            "diffusion_err_um2_s": "um^2/s",
            "diffusive_min_lag_s": "s",
        },
        compute=_msd,
        plot=_plot_msd,
        needs=(MSD_FRAMES,),
        observables=(
            "speed_ballistic_um_s",
            "speed_ballistic_err_um_s",
            "diffusion_um2_s",
            "diffusion_err_um2_s",
            "tau_R_s",
            "tau_R_err_s",
            "speed_prw_um_s",
            "diffusion_prw_um2_s",
        ),
        statistics=("tau_R_s", "speed_prw_um_s", "diffusion_prw_um2_s", "speed_ballistic_um_s", "diffusion_um2_s"),
        vectors={"msd": "log10(um^2)"},
        combine=combine_msd,
    ),
    Measure(
        "speed",
        "instantaneous speed between consecutive frames: mean, median, standard deviation",
        keys={"speed_mean_um_s": "um/s", "speed_median_um_s": "um/s", "speed_std_um_s": "um/s"},
        compute=_speed,
        plot=_plot_speed,
        observables=("speed_mean_um_s", "speed_median_um_s", "speed_std_um_s"),
        statistics=("speed_mean_um_s", "speed_median_um_s", "speed_std_um_s"),
        combine=combine_speed,
    ),
    Measure(
        "turning",
        "turning angles between successive displacements over turn_step_s (default 0.1 s) on "
        "non-overlapping windows: mean, median, histogram; of the projected xy motion for 2D tracks",
        keys={
            "turn_step_s": "s",
            "turn_min_displacement_um": "um",
            "turn_angle_mean_deg": "deg",
            "turn_angle_median_deg": "deg",
            "n_turn_angles": "1",
        },
        compute=_turning,
        plot=_plot_turning,
        observables=("turn_angle_mean_deg", "turn_angle_median_deg"),
        statistics=("turn_angle_mean_deg", "turn_angle_median_deg"),
        vectors={"turn_angle_histogram": "1"},
        combine=combine_turning,
    ),
    Measure(
        "helix",
        "helical segments: median radius, pitch and frequency of those with a full turn",
        keys={"helix_radius_um": "um", "helix_pitch_um": "um", "helix_frequency_hz": "Hz", "n_helix_segments": "1"},
        compute=_helix,
        needs=(THREE_D, HELIX_FRAMES),
        observables=("helix_radius_um", "helix_pitch_um", "helix_frequency_hz"),
        statistics=("helix_radius_um", "helix_pitch_um", "helix_frequency_hz", "n_helix_segments"),
        combine=combine_helix,
    ),
    Measure(
        "tumbles",
        "reorientation angles between helical segments (and the helix medians) and their rate",
        keys={
            "reorientation_angles_deg": "deg",
            "angle_mode_deg": "deg",
            "angle_mean_deg": "deg",
            "n_reorientations": "1",
            "reorientation_rate_hz": "1/s",
            "reorientation_warning": "text",
        },
        compute=_tumbles,
        plot=_plot_tumbles,
        needs=(THREE_D, HELIX_FRAMES),
        includes=("helix",),
        observables=("angle_mode_deg", "angle_mean_deg", "reorientation_rate_hz"),
        statistics=("angle_mode_deg", "angle_mean_deg", "reorientation_rate_hz", "n_reorientations"),
        vectors={"angle_histogram": "1"},
        combine=combine_tumbles,
    ),
    Measure(
        "tumbles2d",
        "reorientation angles of the projected (x, y) motion and their rate (widefield tracks; 3D ones projected)",
        keys={
            "reorientation_angles_2d_deg": "deg",
            "angle_mode_2d_deg": "deg",
            "angle_mean_2d_deg": "deg",
            "n_reorientations_2d": "1",
            "reorientation_rate_2d_hz": "1/s",
            "reorientation_2d_warning": "text",
        },
        compute=_tumbles_2d,
        plot=_plot_tumbles_2d,
        needs=(HELIX_FRAMES,),
        observables=("angle_mode_2d_deg", "angle_mean_2d_deg", "reorientation_rate_2d_hz"),
    ),
    Measure(
        "cmc",
        "chemotactic migration coefficient in the channel: steady state and early drift velocity",
        keys={
            "cmc_steady": "1",
            "cmc_steady_err": "1",
            "cmc_steady_std": "1",
            "cmc_steady_t_start_s": "s",
            "drift_um_s": "um/s",
            "drift_err_um_s": "um/s",
        },
        compute=_cmc,
        plot=_plot_cmc,
        needs=(BOX,),
        observables=(
            "cmc_steady",
            "cmc_steady_err",
            "cmc_steady_std",
            "cmc_steady_t_start_s",
            "drift_um_s",
            "drift_err_um_s",
        ),
        statistics=("cmc_steady", "cmc_steady_std", "drift_um_s"),
    ),
    Measure(
        "reversal",
        "reversal rates up and down the gradient and their relative bias",
        keys={
            "reversal_bias": "1",
            "reversal_bias_err": "1",
            "reversal_rate_up_hz": "1/s",
            "reversal_rate_down_hz": "1/s",
            "reversal_smoothing_s": "s",
        },
        compute=_reversal,
        plot=_plot_reversal,
        observables=("reversal_bias", "reversal_bias_err", "reversal_rate_up_hz", "reversal_rate_down_hz"),
        statistics=("reversal_bias", "reversal_rate_up_hz", "reversal_rate_down_hz"),
    ),
    Measure(
        "sync",
        "kinase-activity correlation of bacteria on the same swimmer and on different ones",
        keys={"sync_within": "1", "sync_between": "1", "sync_pairs_within": "1", "sync_pairs_between": "1"},
        compute=_sync,
        plot=_plot_sync,
        needs=(ACTIVITY,),
        observables=("sync_within", "sync_between"),
    ),
)

#: measure name -> :class:`Measure`, in the order ``analyze`` runs them
REGISTRY: dict[str, Measure] = {m.name: m for m in _MEASURES}
#: the measure names ``what`` accepts
NAMES: tuple[str, ...] = tuple(REGISTRY)
#: unit of every number ``analyze`` can report
UNITS: dict[str, str] = {**COMMON_KEYS, **{k: u for m in _MEASURES for k, u in m.keys.items()}}


def unknown(names: Iterable[str]) -> list[str]:
    """The names in ``names`` that are not measures."""
    return [n for n in names if n not in REGISTRY]


def parse_what(what) -> list[str] | None:
    """``what`` (a list or a comma-separated string of measure names; None: all) as a list; raises
    AnalysisInputError for an unknown name."""
    if what is None:
        return None
    names = [w.strip() for w in (what.split(",") if isinstance(what, str) else what)]
    bad = unknown(names)
    if bad:
        raise AnalysisInputError(f"unknown measure(s) {bad}; choose from {list(NAMES)}")
    return names


def unmet(measures: Iterable[str], has: set[str]) -> dict[str, list[Need]]:
    """measure -> its needs not in ``has`` (need names), for the measures that lack any."""
    out = {}
    for m in measures:
        lack = [n for n in REGISTRY[m].needs if n.name not in has]
        if lack:
            out[m] = lack
    return out


def input_error(missing: dict[str, list[Need]]) -> str:
    """The message for measures an analysis input cannot give (``missing`` from :func:`unmet`):
    ``cannot compute cmc: needs channel walls (box_low, box_high); ...``."""
    return "cannot compute " + "; ".join(
        f"{m}: needs {' and '.join(n.tracks for n in needs)}" for m, needs in missing.items()
    )


def scenario_errors(kind: str, keys: dict[str, str], scenario) -> list[str]:
    """What a base scenario lacks for ``keys`` (name -> measure; ``kind``: "observable",
    "statistic"): one line per name, e.g. ``observable 'cmc_steady' needs a channel: the base
    scenario has no [environment.box]``."""
    return [
        f"{kind} {name!r} needs {n.scenario}"
        for name, m in keys.items()
        for n in REGISTRY[m].needs
        if n.in_scenario is not None and not n.in_scenario(scenario)
    ]


def tracks_errors(kind: str, keys: dict[str, str], has: set[str], among: tuple[Need, ...] | None = None) -> list[str]:
    """What an input lacks for ``keys`` (name -> measure) among the needs ``among`` (default: all):
    ``statistic 'helix_radius_um' needs 3D tracks (x, y, z)``, one line per name."""
    return [
        f"{kind} {name!r} needs {n.tracks}"
        for name, m in keys.items()
        for n in REGISTRY[m].needs
        if n.name not in has and (among is None or n in among)
    ]


# ---------------------------------------------------------------- the reference page
def _row(*cells) -> str:
    return "| " + " | ".join(cells) + " |"


def markdown() -> str:
    """The measures reference page (docs: ``reference/measures.md``, built by ``docs/gen_reference.py``):
    every measure's keys with their units, what it needs, which keys a sweep may collect and a
    calibration may fit, all read from this registry, so the tables cannot drift from the code."""
    out = [
        "# Measures reference",
        "",
        "Generated from the measure registry (`microswim.analysis.measures`): every number "
        "`microswim analyze` writes to `summary.json`, with its unit, the keys a sweep may collect "
        "(`observables`) and those a calibration may fit (`statistics`). Units: `1` dimensionless, "
        "`text` a sentence.",
        "",
        "## Every summary",
        "",
        _row("key", "unit"),
        _row("---", "---"),
        *(_row(f"`{k}`", u) for k, u in COMMON_KEYS.items()),
    ]
    for m in _MEASURES:
        needs = " and ".join(n.tracks for n in m.needs) or "2D or 3D tracks"
        how = (
            "combined from per-track pieces (fast)"
            if m.per_track
            else "computed by `analyze` on the (resampled) tracks (slow)"
        )
        out += [
            "",
            f"## {m.name}",
            "",
            f"{m.description[0].upper()}{m.description[1:]}.",
            "",
            f"Needs: {needs}."
            + (f" Reports the keys of {', '.join(m.includes)} too." if m.includes else "")
            + f" Calibration: {how}.",
            "",
            _row("key", "unit", "sweep observable", "calibration statistic"),
            _row("---", "---", "---", "---"),
            *(
                _row(f"`{k}`", u, "yes" if k in m.observables else "", "yes" if k in m.statistics else "")
                for k, u in m.keys.items()
            ),
            *(_row(f"`{v}` (vector)", u, "", "yes") for v, u in m.vectors.items()),
        ]
    out += [
        "",
        "## Calibration statistics",
        "",
        "Every name a calibration file's `statistics` may use.",
        "",
        _row("statistic", "unit", "measure", "computed"),
        _row("---", "---", "---", "---"),
    ]
    rows = {s: (UNITS[s], m) for m in _MEASURES for s in m.statistics}
    rows.update({v: (u, m) for m in _MEASURES for v, u in m.vectors.items()})
    for s in sorted(rows):
        u, m = rows[s]
        out.append(_row(f"`{s}`", u, m.name, "per track" if m.per_track else "by `analyze`"))
    return "\n".join(out) + "\n"
