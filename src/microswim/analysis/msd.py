"""Mean squared displacement: per track (time-averaged), over the ensemble, and fits.

Definitions (positions r in um, lags in s). For one track sampled on a regular
grid with frame interval dt, possibly with missing frames, the time-averaged MSD at
lag k dt is

    MSD_i(k) = (1 / N_i(k)) * sum_j m_j m_{j+k} |r_{j+k} - r_j|^2,
    N_i(k)   = sum_j m_j m_{j+k},

with m_j = 1 where frame j was observed and 0 in a gap (trackpy's gap handling:
pairs with a missing end are ignored, never bridged). The ensemble MSD weights
every displacement pair equally:

    MSD(k) = sum_i N_i(k) MSD_i(k) / sum_i N_i(k).

:func:`msd_fft` evaluates the sums with FFT correlations in O(M log M)
(Calandrini et al. 2011, nMoldyn; freud's ``MSD`` and trackpy's ``_msd_fft``),
extended to the mask; :func:`msd_naive` is the O(M^2) reference it is tested
against.

Fits (all on an MSD curve, lags in s, MSD in um^2):

- ballistic, ``MSD = v^2 t^2`` (optionally ``+ c``, c = 2 d sigma^2 for
  positional noise sigma): speed v in um/s, on lags well below tau_R. The paper
  (Zhuang, Park and Sitti 2017, Figure 3c,g) uses lags shorter than tau_R/3.
- diffusive, ``MSD = 2 d D t + c``: effective diffusion coefficient D in
  um^2/s on lags longer than 3 tau_R (paper, Figure 3d,h).
- persistent random walk (Lovely and Dahlquist 1975; REFERENCE.md),
  ``MSD = 2 v^2 tau^2 (t/tau - 1 + exp(-t/tau))`` with the velocity
  autocorrelation ``<v(0).v(t)> = v^2 exp(-t/tau)``: speed v (um/s), persistence
  (crossover) time tau_R = tau (s), and D = v^2 tau / d (um^2/s; d = 3 in 3D).

Localisation noise and motion blur (Michalet, Phys. Rev. E 82, 041914, 2010; Berglund, Phys. Rev.
E 82, 011917, 2010; :mod:`.noise`). A known offset ``offset_um2`` = 2 sum_a sigma_a^2 (the noise's
share of the MSD at every lag) is subtracted in the ballistic and persistent-random-walk fits
instead of being fitted, and a known exposure t_e blurs the persistent-random-walk model as the
camera blurs the path (:func:`blurred`): for a process with MSD g and a uniform exposure t_e,

    g_e(t) = int_{-t_e}^{t_e} (t_e - |u|) / t_e^2 [ (g(t + u) + g(|t - u|)) / 2 - g(|u|) ] du,

which leaves v^2 t^2 unchanged and turns 2 d D t into 2 d D (t - t_e / 3) for t >= t_e (Savin and
Doyle 2005). The diffusive fit keeps its free intercept, which absorbs the offset and the blur
(both constants at t >= t_e), so D needs no correction.

Uncertainties are one standard error from the ``scipy.optimize.curve_fit``
covariance (scaled by the residual variance). MSD values at different lags are
strongly correlated, so these underestimate the true error; use
:func:`bootstrap_over_tracks` (resampling whole tracks) for honest intervals.
"""

from __future__ import annotations

import warnings
from dataclasses import asdict, dataclass

import numpy as np
import pandas as pd
from scipy import fft as sp_fft
from scipy import optimize

from .tracks import AnalysisInputError, as_tracks, iter_canonical

__all__ = [
    "BallisticFit",
    "DiffusiveFit",
    "PRWFit",
    "blurred",
    "bootstrap_over_tracks",
    "ensemble_msd",
    "fit_ballistic",
    "fit_diffusive",
    "fit_persistent_random_walk",
    "msd",
    "msd_fft",
    "msd_naive",
    "prw_msd",
    "per_track_sums",
    "prw_msd_gradient",
]


def _mask_fill(pos):
    pos = np.asarray(pos, dtype=np.float64)
    if pos.ndim != 2:
        raise AnalysisInputError(f"positions must have shape (M, d), got {pos.shape}")
    mask = np.all(np.isfinite(pos), axis=1)
    if mask.any():  # shift to the mean: smaller round-off in the FFT expansion
        pos = pos - pos[mask].mean(axis=0)
    filled = np.where(mask[:, None], pos, 0.0)
    return filled, mask.astype(np.float64)


def _max_lag(m, max_lag):
    return m - 1 if max_lag is None else int(min(max_lag, m - 1))


def msd_naive(pos, max_lag=None):
    """Time-averaged MSD of one gridded track by direct summation, O(M^2).

    Parameters
    ----------
    pos : (M, d) array, um; rows of NaN mark missing frames.
    max_lag : int, optional, largest lag in frames (default M - 1).

    Returns
    -------
    msd : (max_lag + 1,) um^2, NaN where no pair exists (index = lag in frames).
    n_pairs : (max_lag + 1,) int, the number of pairs N(k).
    """
    filled, m = _mask_fill(pos)
    kmax = _max_lag(len(m), max_lag)
    out = np.full(kmax + 1, np.nan)
    n = np.zeros(kmax + 1, dtype=np.int64)
    for k in range(kmax + 1):
        both = (m[k:] * m[: len(m) - k]) > 0
        n[k] = both.sum()
        if n[k]:
            d = filled[k:][both] - filled[: len(m) - k][both]
            out[k] = np.mean(np.sum(d * d, axis=1))
    return out, n


def msd_fft(pos, max_lag=None):
    """Time-averaged MSD of one gridded track by FFT correlations, O(M log M).

    Same parameters and result as :func:`msd_naive`. Uses
    ``sum_j m_j m_{j+k} |r_{j+k} - r_j|^2 = C(m, m|r|^2) + C(m|r|^2, m) - 2 C(r, r)``
    with ``C(a, b)[k] = sum_j a_j b_{j+k}`` and r zero-filled in gaps: one real FFT of m, m|r|^2
    and the components, zero-padded to length >= M + K (no wrap-around at lags <= K), and three
    inverse ones (``C(a, b) + C(b, a)`` is the inverse of ``2 Re(conj(A) B)``).
    """
    filled, m = _mask_fill(pos)
    M = len(m)
    kmax = _max_lag(M, max_lag)
    sq = np.sum(filled * filled, axis=1)
    n_fft = sp_fft.next_fast_len(M + kmax, real=True)
    F = sp_fft.rfft(np.vstack([m, sq, filled.T]), n=n_fft, axis=-1)  # (2 + d, n_fft // 2 + 1)
    Fm, Fq, Fr = F[0], F[1], F[2:]
    spectra = np.vstack([(Fm.conj() * Fm).real, 2.0 * (Fm.conj() * Fq).real, np.sum(Fr.real**2 + Fr.imag**2, axis=0)])
    mm, cross, rr = sp_fft.irfft(spectra, n=n_fft, axis=-1)[:, : kmax + 1]
    n = np.rint(mm).astype(np.int64)
    s = np.maximum(cross - 2.0 * rr, 0.0)
    out = np.full(kmax + 1, np.nan)
    ok = n > 0
    out[ok] = s[ok] / n[ok]
    out[0] = 0.0 if n[0] else np.nan
    return out, n


def msd(tracks, *, max_lag_s=None, **units):
    """Time-averaged MSD of every track.

    Parameters
    ----------
    tracks : tracks table (see :func:`microswim.analysis.as_tracks`).
    max_lag_s : float, optional, the largest lag, s.
    **units : ``length_unit``, ``time_unit``, ``frame_interval`` for :func:`as_tracks`.

    Returns
    -------
    pandas.DataFrame with columns ``particle, lag (frames), lag_s (s),
    msd_um2 (um^2), n_pairs``: one row per track and lag >= 1 with at least one
    pair. One-point tracks contribute no rows (documented result).

    Raises AnalysisInputError if no track has two points.
    """
    tr = as_tracks(tracks, **units)
    dt = tr.attrs["frame_interval_s"]
    if not np.isfinite(dt):
        raise AnalysisInputError("no track has two or more points: the MSD is undefined")
    kmax = None if max_lag_s is None else int(np.floor(max_lag_s / dt + 1e-9))
    parts = []
    for trk in iter_canonical(tr, min_points=2):
        value, n = msd_fft(trk.gridded(), kmax)
        lag = np.arange(len(value))
        keep = (lag > 0) & (n > 0)
        parts.append(
            pd.DataFrame(
                {
                    "particle": trk.particle,
                    "lag": lag[keep],
                    "lag_s": lag[keep] * dt,
                    "msd_um2": value[keep],
                    "n_pairs": n[keep],
                }
            )
        )
    out = pd.concat(parts, ignore_index=True)
    out.attrs["dims"] = len(tr.attrs["dims"])
    return out


def _as_msd_table(data, **units):
    if isinstance(data, pd.DataFrame) and "msd_um2" in data.columns:
        return data
    return msd(data, **units)


def ensemble_msd(data, **kwargs):
    """Ensemble MSD, each displacement pair weighted equally.

    Parameters
    ----------
    data : a per-track MSD table from :func:`msd`, or a tracks table
        (then ``kwargs`` go to :func:`msd`).

    Returns
    -------
    pandas.DataFrame with columns ``lag, lag_s (s), msd_um2 (um^2), n_pairs,
    n_tracks, msd_sem_um2`` (standard error of the mean over tracks of the
    per-track MSDs, um^2; NaN with one track).
    """
    table = _as_msd_table(data, **kwargs)
    w = table["n_pairs"].to_numpy(np.float64)
    g = table.assign(_wm=w * table["msd_um2"]).groupby("lag", sort=True)
    out = pd.DataFrame(
        {
            "lag_s": g["lag_s"].first(),
            "msd_um2": g["_wm"].sum() / g["n_pairs"].sum(),
            "n_pairs": g["n_pairs"].sum(),
            "n_tracks": g["msd_um2"].count(),
        }
    )
    counts = out["n_tracks"].to_numpy()
    std = g["msd_um2"].std(ddof=1).to_numpy() if (counts > 1).any() else np.full(len(out), np.nan)
    with np.errstate(invalid="ignore", divide="ignore"):
        out["msd_sem_um2"] = np.where(counts > 1, std / np.sqrt(counts), np.nan)
    out = out.reset_index()
    out.attrs["dims"] = table.attrs.get("dims", 3)
    return out


def prw_msd(t, v, tau):
    """Persistent-random-walk MSD, um^2: ``2 v^2 tau^2 (t/tau - 1 + exp(-t/tau))``.

    t in s, v in um/s, tau in s (Lovely and Dahlquist 1975). Equal to
    ``v^2 t^2`` for t << tau and ``2 v^2 tau (t - tau)`` for t >> tau.
    """
    x = np.asarray(t, dtype=np.float64) / tau
    return 2.0 * v * v * tau * tau * (x - 1.0 + np.exp(-x))


_GL_X, _GL_W = np.polynomial.legendre.leggauss(8)


def blurred(g, t, exposure_s):
    """The MSD g (a function of lag, s -> um^2) seen through a uniform exposure ``exposure_s``
    (s), at lags ``t`` (s, each >= the exposure): the module docstring's g_e, by 8-point
    Gauss-Legendre quadrature on [0, t_e] (the integrand is even in u). ``exposure_s = 0``
    returns g(t). A ``g`` returning a tuple of arrays (several functions at once, as a gradient's
    components) gives the tuple of their blurs."""
    t = np.asarray(t, dtype=np.float64)
    if exposure_s <= 0:
        return g(t)
    te = float(exposure_s)
    u = 0.5 * te * (_GL_X + 1.0)  # nodes on [0, t_e]
    w = 0.5 * te * _GL_W * 2.0 * (te - u) / (te * te)  # both halves of the triangle
    tt = t[..., None]
    a, b, c = g(tt + u), g(np.abs(tt - u)), g(u)
    if isinstance(a, tuple):  # several functions of the lag at once (a gradient's components)
        return tuple(np.sum(w * (0.5 * (ai + bi) - ci), axis=-1) for ai, bi, ci in zip(a, b, c))
    return np.sum(w * (0.5 * (a + b) - c), axis=-1)


@dataclass(frozen=True)
class _Fit:
    """Fit over lags ``lag_min_s..lag_max_s`` (s), ``n_lags`` points."""

    lag_min_s: float
    lag_max_s: float
    n_lags: int

    def as_dict(self):
        """The fields as a plain dict."""
        return asdict(self)


@dataclass(frozen=True)
class BallisticFit(_Fit):
    """``MSD = v^2 t^2 + c``: v (um/s) and c (um^2) with standard errors."""

    v: float
    v_err: float
    c: float
    c_err: float


@dataclass(frozen=True)
class DiffusiveFit(_Fit):
    """``MSD = 2 d D t + c``: D (um^2/s) and c (um^2) with standard errors."""

    D: float
    D_err: float
    c: float
    c_err: float


@dataclass(frozen=True)
class PRWFit(_Fit):
    """Persistent random walk: v (um/s), tau (s), D = v^2 tau / d (um^2/s),
    with standard errors (D's by propagating the v, tau covariance)."""

    v: float
    v_err: float
    tau: float
    tau_err: float
    D: float
    D_err: float


def _select(lag_s, msd_um2, sigma, lo, hi):
    lag_s = np.asarray(lag_s, dtype=np.float64)
    msd_um2 = np.asarray(msd_um2, dtype=np.float64)
    if lag_s.shape != msd_um2.shape or lag_s.ndim != 1:
        raise AnalysisInputError("lag_s and msd_um2 must be 1D arrays of equal length")
    keep = np.isfinite(lag_s) & np.isfinite(msd_um2) & (lag_s > 0)
    if lo is not None:
        keep &= lag_s >= lo * (1 - 1e-12)
    if hi is not None:
        keep &= lag_s <= hi * (1 + 1e-12)
    if sigma is not None:
        sigma = np.asarray(sigma, dtype=np.float64)
        sigma = sigma[keep] if np.all(np.isfinite(sigma[keep]) & (sigma[keep] > 0)) else None
    return lag_s[keep], msd_um2[keep], sigma


def _curve_fit(f, x, y, p0, sigma, n_params, bounds=(-np.inf, np.inf)):
    """curve_fit returning (popt, pcov) or NaNs when there are too few points."""
    if len(x) < n_params:
        return np.full(n_params, np.nan), np.full((n_params, n_params), np.nan)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", optimize.OptimizeWarning)
        popt, pcov = optimize.curve_fit(f, x, y, p0=p0, sigma=sigma, bounds=bounds, maxfev=20000)
    if len(x) == n_params:
        pcov = np.full_like(pcov, np.nan)
    return popt, pcov


def _range(x):
    if not len(x):
        return {"lag_min_s": np.nan, "lag_max_s": np.nan, "n_lags": 0}
    return {"lag_min_s": float(x.min()), "lag_max_s": float(x.max()), "n_lags": len(x)}


def _weighted_linear_fit(X, y, sigma):
    """Least squares of ``y ~ X p`` with weights 1 / sigma^2 (all 1 without ``sigma``):
    (p (P,), covariance (P, P)), the covariance scaled by the residual variance as
    ``scipy.optimize.curve_fit``'s (``absolute_sigma=False``); NaNs with fewer rows than columns,
    a NaN covariance with as many. X (L, P), y (L,), sigma (L,) or None."""
    n, k = X.shape
    if n < k:
        return np.full(k, np.nan), np.full((k, k), np.nan)
    w = 1.0 / sigma if sigma is not None else np.ones(n)
    A, b = X * w[:, None], y * w
    p, *_ = np.linalg.lstsq(A, b, rcond=None)
    if n == k:
        return p, np.full((k, k), np.nan)
    r = b - A @ p
    cov = np.linalg.pinv(A.T @ A) * (r @ r) / (n - k)
    return p, cov


def fit_ballistic(lag_s, msd_um2, *, max_lag_s=None, offset=False, sigma=None, offset_um2=None):
    """Fit ``MSD = v^2 t^2`` (+ c if ``offset``) on lags ``0 < t <= max_lag_s``.

    Parameters
    ----------
    lag_s, msd_um2 : (L,) lags (s) and MSD (um^2), e.g. from :func:`ensemble_msd`.
    max_lag_s : float, optional, the largest lag used, s (paper: tau_R / 3).
    offset : bool, fit a constant c (um^2) too (positional noise: c = 2 d sigma^2).
    sigma : (L,) optional standard errors of the MSD, um^2 (weights).
    offset_um2 : a known constant c = 2 sum sigma_a^2 (um^2), subtracted instead of fitted
        (``offset`` is then ignored; the weights stay the noisy MSD's standard errors, which
        the noise's scatter is part of); motion blur leaves v^2 t^2 unchanged.

    The model is linear in a = v^2 (and c): weighted linear least squares gives the minimiser
    exactly, v = sqrt(a) (0 if a <= 0), and v's standard error sigma_a / (2 v) is the one of the
    fit in v itself (its Jacobian is 2 v times a's).

    Returns :class:`BallisticFit`; NaNs if fewer lags than parameters.
    """
    x, y, s = _select(lag_s, msd_um2, sigma, None, max_lag_s)
    c_known = offset_um2 is not None
    if c_known:
        y = y - float(offset_um2)
    cols = [x * x] + ([np.ones_like(x)] if offset and not c_known else [])
    p, cov = _weighted_linear_fit(np.column_stack(cols), y, s)
    a = p[0]
    v = np.sqrt(a) if a > 0 else (0.0 if np.isfinite(a) else np.nan)
    with np.errstate(divide="ignore", invalid="ignore"):
        v_err = np.sqrt(cov[0, 0]) / (2.0 * v)
    if c_known:
        c, c_err = float(offset_um2), 0.0
    elif len(cols) == 2:
        c, c_err = p[1], np.sqrt(cov[1, 1])
    else:
        c, c_err = 0.0, 0.0
    return BallisticFit(v=float(v), v_err=float(v_err), c=float(c), c_err=float(c_err), **_range(x))


def fit_diffusive(lag_s, msd_um2, *, min_lag_s=None, max_lag_s=None, dims=3, sigma=None):
    """Fit the line ``MSD = 2 d D t + c`` on lags ``min_lag_s <= t <= max_lag_s``.

    Parameters as :func:`fit_ballistic`; ``dims`` = d, the number of position
    components (3 for 3D tracks). Paper: ``min_lag_s = 3 tau_R``. Weighted linear least squares,
    exactly.

    Returns :class:`DiffusiveFit` (D in um^2/s, c in um^2).
    """
    x, y, s = _select(lag_s, msd_um2, sigma, min_lag_s, max_lag_s)
    p, cov = _weighted_linear_fit(np.column_stack([x, np.ones_like(x)]), y, s)
    err = np.sqrt(np.diag(cov))
    k = 2.0 * dims
    return DiffusiveFit(D=p[0] / k, D_err=err[0] / k, c=p[1], c_err=err[1], **_range(x))


def prw_msd_gradient(t, v, tau):
    """The derivatives of :func:`prw_msd` by v and tau, um^2 s / um and um^2 / s: (2 g / v,
    ``2 v^2 tau (x - 2 + (2 + x) exp(-x))``) with x = t / tau, each shaped like t."""
    x = np.asarray(t, dtype=np.float64) / tau
    e = np.exp(-x)
    return 4.0 * v * tau * tau * (x - 1.0 + e), 2.0 * v * v * tau * (x - 2.0 + (2.0 + x) * e)


def fit_persistent_random_walk(
    lag_s, msd_um2, *, dims=3, max_lag_s=None, sigma=None, offset_um2=None, exposure_s=0.0, start=None
):
    """Fit ``MSD = 2 v^2 tau^2 (t/tau - 1 + exp(-t/tau))`` (see :func:`prw_msd`).

    Parameters as :func:`fit_ballistic`; ``dims`` = d for ``D = v^2 tau / d``. With a known
    ``offset_um2`` (um^2) the model is ``offset + prw`` and, with ``exposure_s`` > 0 (s), the prw
    part is blurred (:func:`blurred`). ``start``: (v um/s, tau s) to start from, for a curve close
    to one already fitted (the bootstrap's resamples start from the whole ensemble's fit): the
    solver is then Levenberg-Marquardt with the analytic Jacobian (:func:`prw_msd_gradient`,
    blurred as the model is), and falls back to the bounded default if it ends outside v, tau > 0.

    Returns :class:`PRWFit`: v (um/s), tau = tau_R (s), D (um^2/s), standard
    errors from the fit covariance. A curve that is still ballistic at the
    largest lag leaves tau poorly determined (large tau_err).
    """
    x, y, s = _select(lag_s, msd_um2, sigma, None, max_lag_s)
    c, te = (0.0, 0.0) if offset_um2 is None else (float(offset_um2), float(exposure_s))
    y = y - c
    if len(x) >= 2:
        v0 = np.sqrt(max(y[0], 1e-300)) / x[0]
        tau0 = np.clip(y[-1] / (2.0 * v0 * v0 * x[-1]), x[0], x[-1])
    else:
        v0, tau0 = 1.0, 1.0
    if offset_um2 is None:
        model = prw_msd
    else:

        def model(t, v, tau):
            return blurred(lambda s_: prw_msd(s_, v, tau), t, te)

    p = None
    if start is not None and len(x) > 2 and np.all(np.isfinite(start)) and min(start) > 0:

        def jac(t, v, tau):
            return np.column_stack(blurred(lambda s_: prw_msd_gradient(s_, v, tau), t, te))

        with warnings.catch_warnings():
            warnings.simplefilter("ignore", optimize.OptimizeWarning)
            try:
                p, cov = optimize.curve_fit(model, x, y, p0=list(start), sigma=s, jac=jac, method="lm", maxfev=2000)
            except RuntimeError:  # no convergence: the default below
                p = None
        if p is not None and not (p[1] > 0 and np.all(np.isfinite(p))):
            p = None
        elif p is not None:
            p = np.array([abs(p[0]), p[1]])  # the model is even in v
    if p is None:
        p, cov = _curve_fit(model, x, y, [v0, tau0], s, 2, bounds=([0, 0], [np.inf, np.inf]))
    v, tau = p
    grad = np.array([2 * v * tau, v * v]) / dims
    D_err = float(np.sqrt(grad @ cov @ grad))
    err = np.sqrt(np.diag(cov))
    return PRWFit(v=v, v_err=err[0], tau=tau, tau_err=err[1], D=v * v * tau / dims, D_err=D_err, **_range(x))


def bootstrap_over_tracks(msd_table, fit, *, n_boot=200, rng=None, sigma=None, **fit_kwargs):
    """Refit resampled ensembles: draw tracks with replacement, form the
    pair-weighted ensemble MSD, apply ``fit``.

    Parameters
    ----------
    msd_table : per-track MSD table from :func:`msd`, or its :func:`per_track_sums` (to resample
        the same tracks for several fits without forming them again).
    fit : one of the ``fit_*`` functions of this module.
    n_boot : number of resamples.
    rng : numpy.random.Generator (default: a fresh unseeded one).
    sigma : optional per-lag weights (um^2) in the order of the table's lags, as
        given to the fit of the whole ensemble (so that the resamples refit the
        same estimator).
    **fit_kwargs : passed to ``fit``.

    Returns
    -------
    pandas.DataFrame, one row per resample, columns the fit's fields; its
    ``std()`` gives bootstrap standard errors (Efron and Tibshirani 1993).
    """
    rng = np.random.default_rng() if rng is None else rng
    lag_s, S, N = msd_table if isinstance(msd_table, tuple) else per_track_sums(msd_table)
    if sigma is not None and len(sigma) != len(lag_s):
        raise AnalysisInputError(f"sigma has {len(sigma)} values for {len(lag_s)} lags")
    n = len(S)
    rows = []
    for _ in range(n_boot):
        w = np.bincount(rng.integers(0, n, n), minlength=n).astype(np.float64)
        num, den = w @ S, w @ N
        ok = den > 0
        sig = None if sigma is None else np.asarray(sigma, dtype=np.float64)[ok]
        rows.append(fit(lag_s[ok], num[ok] / den[ok], sigma=sig, **fit_kwargs).as_dict())
    return pd.DataFrame(rows)


def per_track_sums(msd_table):
    """The per-track MSD sums of a table from :func:`msd`: lag_s (L,) s, S (n, L) um^2 with
    S[i, k] = N_i(k) MSD_i(k), and N (n, L) pairs, tracks in the order of their identifiers and
    lags increasing (what :func:`bootstrap_over_tracks` resamples)."""
    wide_s = (
        (msd_table["msd_um2"] * msd_table["n_pairs"])
        .groupby([msd_table["particle"], msd_table["lag"]])
        .sum()
        .unstack(fill_value=0.0)
    )
    wide_n = msd_table.pivot_table(index="particle", columns="lag", values="n_pairs", aggfunc="sum", fill_value=0)
    lag_s = msd_table.groupby("lag")["lag_s"].first().reindex(wide_s.columns).to_numpy()
    return lag_s, wide_s.to_numpy(), wide_n.reindex_like(wide_s).to_numpy(np.float64)
