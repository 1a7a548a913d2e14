"""Chemotaxis measures: CMC(t), its steady state, centre of mass, drift
velocity, and the relative reversing rate bias of the 1D projected motion.

Chemotaxis migration coefficient (Mao et al. 2003 up to scale; the paper's
definition, Zhuang, Park and Sitti 2017, and REFERENCE.md):

    CMC(t) = mean_i (x_i(t) - x0) / w,   x0 = (low + high) / 2,  w = high - low,

x along the gradient axis (um), so CMC lies in [-0.5, 0.5] and is 0 for a
uniform distribution (Mao et al. normalise to [-1, 1]: twice this).

Steady-state window (this package's rule, for the paper's Figure 2d shading):
the earliest candidate start time t_s such that the ordinary least-squares line
fitted to CMC(t >= t_s) has a slope compatible with zero, |b| <= z SE_eff(b)
(z = 2 by default). SE_eff is the OLS standard error inflated for serial
correlation, SE sqrt((n - 2) / (n_eff - 2)) with n_eff = n (1 - rho) / (1 + rho)
and rho the lag-1 autocorrelation of the detrended last ``min_fraction`` of the
series (taken as steady, so the noise structure is measured where no trend is;
Bayley and Hammersley 1946 for n_eff). Candidates are up to ``n_candidates``
sample times, leaving at least ``min_fraction`` of the samples after t_s. The
steady value is the mean of CMC over the window, its error the standard
deviation over sqrt(n_eff).

Relative reversing rate bias (this package's precise definition of the
quantity the paper plots in Figure 5c and attributes to its ref. 24; the
paper prints no formula). Project each track on the gradient axis, smooth
x(t) with a Gaussian kernel of standard deviation ``smoothing_s`` (s;
``scipy.ndimage.gaussian_filter1d``), differentiate (u = dx/dt), and drop
samples within one ``smoothing_s`` of a track's ends or gaps and samples with
|u| <= ``min_speed_um_s``. A sample heads up the gradient if u has the sign of
``up`` (+1: towards +axis), down otherwise. A reversal is a sign change of u
between consecutive kept samples, charged to the heading before it. With N_up,
N_down the reversals and T_up, T_down the time spent heading up and down, pooled
over the tracks given,

    r_up = N_up / T_up,  r_down = N_down / T_down,
    bias = (r_down - r_up) / (r_down + r_up)  in [-1, 1],

positive when runs up the gradient last longer (chemotaxis towards +up). Its
standard error treats the counts as Poisson (var N = N), by the delta method.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
import pandas as pd
from scipy import ndimage, stats

from .speed import track_speeds
from .tracks import AnalysisInputError, _pid, as_tracks, iter_canonical

__all__ = [
    "SteadyState",
    "center_of_mass",
    "cmc",
    "drift_velocity",
    "reversal_bias",
    "reversal_bias_vs_speed",
    "reversal_rates",
    "steady_state",
]


def _axis(tr, axis):
    if axis not in tr.attrs["dims"]:
        raise AnalysisInputError(f"axis {axis!r} is not a position column {tr.attrs['dims']}")
    return axis


def center_of_mass(tracks, *, axis="x", **units):
    """Mean position along ``axis`` over the agents present at each time.

    Returns DataFrame ``t_s, com_um`` (um), ``n`` (agents at that time).
    """
    tr = as_tracks(tracks, **units)
    g = tr.groupby("t")[_axis(tr, axis)]
    return pd.DataFrame({"t_s": g.mean().index, "com_um": g.mean().to_numpy(), "n": g.size().to_numpy()})


def cmc(tracks, low_um, high_um, *, axis="x", **units):
    """Chemotaxis migration coefficient at every time (definition above).

    Parameters
    ----------
    tracks : tracks table.  low_um, high_um : channel walls along ``axis``, um.

    Returns DataFrame ``t_s, cmc`` (dimensionless, [-0.5, 0.5]), ``n`` (agents).

    Raises AnalysisInputError if high <= low or a position lies outside the
    channel (by more than 1e-9 w): a CMC outside [-0.5, 0.5] would be wrong.
    """
    low, high = float(low_um), float(high_um)
    if not high > low:
        raise AnalysisInputError(f"channel high ({high}) must exceed low ({low})")
    tr = as_tracks(tracks, **units)
    x = tr[_axis(tr, axis)].to_numpy()
    w = high - low
    out = (x < low - 1e-9 * w) | (x > high + 1e-9 * w)
    if out.any():
        k = np.flatnonzero(out)[0]
        raise AnalysisInputError(
            f"particle {_pid(tr['particle'].iloc[k])!r} at t = {tr['t'].iloc[k]} s has "
            f"{axis} = {x[k]} um, "
            f"outside the channel [{low}, {high}] um"
        )
    com = center_of_mass(tr, axis=axis)
    return pd.DataFrame({"t_s": com["t_s"], "cmc": (com["com_um"] - (low + high) / 2) / w, "n": com["n"]})


@dataclass(frozen=True)
class SteadyState:
    """Steady-state window and value of a time series (rule in the module doc).

    t_start_s (s; NaN if no window qualifies), value (mean over the window),
    std, sem (std / sqrt(n_eff)), slope and slope_err (per s, effective
    standard error), n (samples in the window), rho (lag-1 autocorrelation used).
    """

    t_start_s: float
    value: float
    std: float
    sem: float
    slope: float
    slope_err: float
    n: int
    rho: float

    def as_dict(self):
        return asdict(self)


def _n_eff(n, rho):
    return n * (1 - rho) / (1 + rho)


def steady_state(t, y, *, z=2.0, min_fraction=0.2, n_candidates=100):
    """Find the steady-state window of ``y(t)`` (rule in the module docstring).

    Parameters
    ----------
    t : (n,) increasing times, s.  y : (n,) values (e.g. CMC).
    z : slope tolerance in effective standard errors.
    min_fraction : least fraction of the samples in the window.

    Returns :class:`SteadyState`.
    """
    t = np.asarray(t, dtype=np.float64)
    y = np.asarray(y, dtype=np.float64)
    if t.shape != y.shape or t.ndim != 1 or not np.all(np.isfinite(t) & np.isfinite(y)):
        raise AnalysisInputError("steady_state needs finite 1D t and y of equal length")
    n = len(t)
    m = max(int(np.ceil(min_fraction * n)), 8)
    if n < m or n < 8:
        raise AnalysisInputError(f"steady_state needs at least {max(m, 8)} samples, got {n}")
    tail = stats.linregress(t[-m:], y[-m:])
    r = y[-m:] - (tail.intercept + tail.slope * t[-m:])
    denom = np.sum(r * r)
    rho = float(np.clip(np.sum(r[1:] * r[:-1]) / denom, 0.0, 0.99)) if denom > 0 else 0.0
    for s in np.unique(np.linspace(0, n - m, min(n_candidates, n - m + 1)).astype(int)):
        tt, yy = t[s:], y[s:]
        k = len(tt)
        fit = stats.linregress(tt, yy)
        ne = _n_eff(k, rho)
        se = fit.stderr * np.sqrt((k - 2) / max(ne - 2, 1.0))
        if abs(fit.slope) <= z * se:
            sd = float(np.std(yy, ddof=1))
            return SteadyState(
                float(tt[0]), float(yy.mean()), sd, sd / np.sqrt(max(ne, 1.0)), float(fit.slope), float(se), k, rho
            )
    return SteadyState(np.nan, np.nan, np.nan, np.nan, np.nan, np.nan, 0, rho)


def drift_velocity(tracks, *, axis="x", t_range_s=None, **units):
    """Chemotactic drift velocity: slope of the centre of mass along ``axis``
    against time, um/s, by least squares over ``t_range_s = (t0, t1)`` (s;
    default all times; in a walled channel use the early, linear part).

    Returns dict ``drift_um_s, drift_err_um_s`` (OLS standard error; times are
    serially correlated, so treat it as a lower bound), ``t0_s, t1_s``.
    """
    com = center_of_mass(tracks, axis=axis, **units)
    if t_range_s is not None:
        com = com[(com["t_s"] >= t_range_s[0]) & (com["t_s"] <= t_range_s[1])]
    if len(com) < 3:
        raise AnalysisInputError("drift_velocity needs at least 3 times in the range")
    fit = stats.linregress(com["t_s"], com["com_um"])
    return {
        "drift_um_s": float(fit.slope),
        "drift_err_um_s": float(fit.stderr),
        "t0_s": float(com["t_s"].min()),
        "t1_s": float(com["t_s"].max()),
    }


def reversal_rates(tracks, *, axis="x", smoothing_s=1.0, up=1, min_speed_um_s=0.0, **units):
    """Reversal counts and heading times of every track (definition above).

    Returns
    -------
    DataFrame ``particle, mean_speed_um_s`` (3D, from
    :func:`microswim.analysis.speed.track_speeds`), ``time_up_s, time_down_s,
    n_up, n_down, rate_up_hz, rate_down_hz, bias``.
    """
    tr = as_tracks(tracks, **units)
    col = list(tr.attrs["dims"]).index(_axis(tr, axis))
    dt = tr.attrs["frame_interval_s"]
    sigma = smoothing_s / dt
    trim = int(np.ceil(sigma))
    rows = []
    for trk in iter_canonical(tr, min_points=2):
        cut = np.flatnonzero(np.diff(trk.frame) > 1) + 1
        T = {1: 0.0, -1: 0.0}
        N = {1: 0, -1: 0}
        for x in np.split(trk.pos[:, col], cut):
            if len(x) <= 2 * trim + 1:
                continue
            u = np.gradient(ndimage.gaussian_filter1d(x, sigma, mode="nearest"), dt)
            u = u[trim : len(u) - trim] if trim else u
            h = (np.sign(u) * up)[np.abs(u) > min_speed_um_s].astype(int)
            for s in (1, -1):
                T[s] += dt * np.sum(h == s)
                N[s] += int(np.sum((h[:-1] == s) & (h[1:] == -s)))
        rows.append((trk.particle, T[1], T[-1], N[1], N[-1]))
    out = pd.DataFrame(rows, columns=["particle", "time_up_s", "time_down_s", "n_up", "n_down"])
    with np.errstate(invalid="ignore", divide="ignore"):
        out["rate_up_hz"] = out["n_up"] / out["time_up_s"]
        out["rate_down_hz"] = out["n_down"] / out["time_down_s"]
        out["bias"] = (out["rate_down_hz"] - out["rate_up_hz"]) / (out["rate_down_hz"] + out["rate_up_hz"])
    speeds = track_speeds(tr)[["particle", "mean_speed_um_s"]]
    return speeds.merge(out, on="particle", how="right")[["particle", "mean_speed_um_s", *out.columns[1:]]]


def reversal_bias(rates):
    """Pooled relative reversing rate bias of a :func:`reversal_rates` table.

    Returns dict ``reversal_bias`` (dimensionless), ``reversal_bias_err``,
    ``rate_up_hz, rate_down_hz, n_up, n_down, time_up_s, time_down_s``;
    NaN bias when there are no reversals or no time in a heading.
    """
    Tu, Td = rates["time_up_s"].sum(), rates["time_down_s"].sum()
    Nu, Nd = int(rates["n_up"].sum()), int(rates["n_down"].sum())
    nan = float("nan")
    ru = Nu / Tu if Tu > 0 else nan
    rd = Nd / Td if Td > 0 else nan
    S = ru + rd
    if not (S > 0):
        bias = err = nan
    else:
        bias = (rd - ru) / S
        var = (2 / S**2) ** 2 * (ru**2 * Nd / Td**2 + rd**2 * Nu / Tu**2)
        err = float(np.sqrt(var))
    return {
        "reversal_bias": bias,
        "reversal_bias_err": err,
        "rate_up_hz": ru,
        "rate_down_hz": rd,
        "n_up": Nu,
        "n_down": Nd,
        "time_up_s": float(Tu),
        "time_down_s": float(Td),
    }


def reversal_bias_vs_speed(rates, *, bins=5):
    """Pooled bias in bins of per-track mean speed (the paper's Figure 5c).

    Parameters
    ----------
    rates : table from :func:`reversal_rates`.
    bins : number of equal-count bins (quantiles) or bin edges, um/s.

    Returns
    -------
    DataFrame ``speed_um_s`` (mean speed of the tracks in the bin), ``n_tracks``, and the
    :func:`reversal_bias` fields.
    """
    r = rates.dropna(subset=["mean_speed_um_s"])
    if np.ndim(bins) == 0:
        cats = pd.qcut(r["mean_speed_um_s"], int(bins), duplicates="drop")
    else:
        cats = pd.cut(r["mean_speed_um_s"], bins)
    rows = []
    for _, g in r.groupby(cats, observed=True):
        rows.append({"speed_um_s": g["mean_speed_um_s"].mean(), "n_tracks": len(g), **reversal_bias(g)})
    return pd.DataFrame(rows)
