"""Localisation noise: given by the user, or estimated from the tracks themselves.

A microscope reports each position with an error: x_n = X(t_n) + e_n, e_n independent Gaussian
with standard deviation sigma_a on axis a (lateral x, y; axial z, usually the worst: holographic
3D tracks). The noise adds ``2 sum_a sigma_a^2`` to the MSD at every lag (Michalet, Phys. Rev. E
82, 041914, 2010), which the ballistic fit turns into speed, and it makes the helix segmentation
find reorientations that are not there.

**The estimate** (this package's, for swimmers that persist; Vestergaard, Blainey and Flyvbjerg,
Phys. Rev. E 89, 022726, 2014, for the Brownian case it extends). The displacements
d_n = x_{n+1} - x_n of one gap-free track have, per axis, the autocovariance (uncentred)

    C(j) = <d_n d_{n+j}> = C_m(j) + sigma^2 (2 delta_{j0} - delta_{j1}) + 2 D (dt - t_e / 3) delta_{j0}
           + (D t_e / 3) delta_{j1},

where C_m is the autocovariance of the swimming motion's displacements (smooth in j: a persistent
or helical path), D the thermal (white) diffusion of the body, dt the frame interval and t_e the
exposure (motion blur, Berglund, Phys. Rev. E 82, 011917, 2010: a uniform exposure of t_e). White
noise touches only the lags 0 and 1, so C at lags 2..J (J = :data:`MAX_LAG`) is the motion alone.
Each track's C_m is fitted there with a damped cosine, the displacement autocovariance of a helix
whose phase wanders (a helix of angular velocity omega sampled every dt gives theta = omega dt):

    C_m(j) = U + V cos(theta j) exp(-lambda j),      theta in [0, pi], lambda >= 0,

(U, V linear, solved in closed form on a grid of (theta, lambda): variable projection), and
extrapolated to j = 0 and 1. Then, per axis and track,

    sigma^2 - D t_e / 3 = C_m(1) - C(1),       2 sigma^2 + 2 D (dt - t_e / 3) = C(0) - C_m(0),

solved for sigma^2 (with t_e = 0 when the exposure is not given: then the estimate is the noise
less the blur's share, the offset the MSD actually carries). The estimate of a population is the
median over tracks (robust to the odd track whose motion the cosine does not follow); its error is
the standard deviation of that median over tracks resampled with replacement
(:data:`N_BOOTSTRAP`). Lateral pools x and y (the mean of their variances).

**Limits.** The extrapolation needs the motion smooth at the frame scale: the cosine is fitted with
at least :data:`MIN_FRAMES_PER_TURN` frames per turn (theta <= 2 pi / that), and a track whose
covariances it does not follow (residual variance above :data:`MAX_MISFIT` times their sampling
variance, about C(0)^2 / N for N displacements, Bartlett) is left out. When more than
:data:`MAX_UNRESOLVED` of the tracks are, the motion changes too fast for the frame rate (the
printed model's 4 Hz helix at 20 frames/s: 5 frames a turn), the noise cannot be told from the
helix, and the estimate is NaN with a reason. Tracks with fewer than :data:`MIN_DISPLACEMENTS`
displacements are left out. Measured on the Figure 3 population (docs/noise.md): the estimate's
floor on noise-free tracks is about 0.01 um at 100 frames/s.

Whether the blur's exposure can be told apart from the noise: not from these moments (the noise and
the blur of the thermal motion enter C(0) and C(1) through one combination each, and D is a third
unknown), so the exposure is taken as given (the ``[observation]`` table or ``--exposure``), 0
otherwise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .tracks import AnalysisInputError, as_tracks, iter_canonical

__all__ = [
    "MAX_LAG",
    "MIN_DISPLACEMENTS",
    "MIN_FRAMES_PER_TURN",
    "Noise",
    "displacement_covariances",
    "estimate_noise",
    "noise_from_user",
]

#: the largest displacement lag of the motion's fit, frames
MAX_LAG = 14
#: the fewest frames per helix turn at which the motion is smooth enough to extrapolate
MIN_FRAMES_PER_TURN = 8.0
#: the fewest displacements of a track that enters the estimate
MIN_DISPLACEMENTS = 60
#: the largest misfit of the motion's model (residual over sampling variance) of a track used
MAX_MISFIT = 4.0
#: the largest share of tracks whose motion the model does not follow for the estimate to be given
MAX_UNRESOLVED = 0.2
#: bootstrap resamples of the tracks for the estimate's error
N_BOOTSTRAP = 200

_THETA = np.linspace(0.0, 2 * np.pi / MIN_FRAMES_PER_TURN, 91)
_LAMBDA = np.concatenate([[0.0], np.geomspace(1e-3, 2.0, 40)])


@dataclass(frozen=True)
class Noise:
    """Localisation noise of a set of tracks.

    sigma_um : (d,) standard deviation per position column (x, y[, z]), um.
    sigma_err_um : (d,) its standard error, um (0 for a value given without one).
    exposure_s : the exposure (motion blur), s (0: none or not known).
    source : "given" or "estimated".
    reason : why the estimate is NaN (empty when it is not).
    n_tracks : the tracks the estimate used (0 for a given noise).
    """

    sigma_um: tuple[float, ...]
    sigma_err_um: tuple[float, ...]
    exposure_s: float = 0.0
    source: str = "given"
    reason: str = ""
    n_tracks: int = 0

    @property
    def known(self) -> bool:
        """Whether every axis has a finite value."""
        return all(math.isfinite(s) for s in self.sigma_um)

    def offset_um2(self) -> float:
        """What the noise adds to the MSD at every lag > 0: 2 sum_a sigma_a^2, um^2."""
        return float(2.0 * sum(s * s for s in self.sigma_um))

    def offset_err_um2(self) -> float:
        """The offset's standard error, um^2 (axes independent): sqrt(sum (4 sigma_a err_a)^2)."""
        return float(math.sqrt(sum((4.0 * s * e) ** 2 for s, e in zip(self.sigma_um, self.sigma_err_um))))

    def lateral(self) -> tuple[float, float]:
        """(sigma, err) pooled over x and y, um: the root of the mean of the two variances."""
        s = math.sqrt(0.5 * (self.sigma_um[0] ** 2 + self.sigma_um[1] ** 2))
        e = math.sqrt(0.5 * (self.sigma_err_um[0] ** 2 + self.sigma_err_um[1] ** 2))
        return s, e

    def axial(self) -> tuple[float, float]:
        """(sigma, err) on z, um; NaN for 2D tracks."""
        if len(self.sigma_um) < 3:
            return math.nan, math.nan
        return self.sigma_um[2], self.sigma_err_um[2]

    def summary(self) -> dict:
        """The summary keys (``noise_lateral_um``, ``noise_lateral_err_um``, ``noise_axial_um``,
        ``noise_axial_err_um``, ``noise_source``, ``noise_exposure_s``)."""
        lat, lat_e = self.lateral()
        ax, ax_e = self.axial()
        src = self.source if not self.reason else f"{self.source}: {self.reason}"
        return {
            "noise_lateral_um": lat,
            "noise_lateral_err_um": lat_e,
            "noise_axial_um": ax,
            "noise_axial_err_um": ax_e,
            "noise_source": src,
            "noise_exposure_s": self.exposure_s,
        }


def noise_from_user(values, dims: int, *, exposure_s: float = 0.0, name: str = "noise") -> Noise:
    """A :class:`Noise` from a user's numbers, um: one value (every axis), two (lateral, axial; 3D
    tracks), one per axis (x, y[, z]), or a dict ``{"lateral": .., "axial": ..}`` (an
    ``[observation]`` table's; the axial value unused for 2D tracks). :class:`AnalysisInputError`
    naming ``name`` for a wrong count, a negative or a non-finite value, or a negative exposure."""
    if isinstance(values, dict):
        values = [values["lateral"], values["axial"]] if dims == 3 else [values["lateral"]] * 2
    try:
        vals = [float(v) for v in np.atleast_1d(np.asarray(values, dtype=np.float64))]
    except (TypeError, ValueError):
        raise AnalysisInputError(f"{name} = {values!r}: give numbers, um") from None
    if not all(math.isfinite(v) and v >= 0 for v in vals):
        raise AnalysisInputError(f"{name} = {vals}: every value must be a finite number >= 0 (um)")
    if not (math.isfinite(exposure_s) and exposure_s >= 0):
        raise AnalysisInputError(f"exposure = {exposure_s}: must be a finite number >= 0 (s)")
    if len(vals) == 1:
        sig = vals * dims
    elif len(vals) == 2 and dims == 3:
        sig = [vals[0], vals[0], vals[1]]
    elif len(vals) == dims:
        sig = vals
    else:
        allowed = "1 (every axis), 2 (lateral, axial) or 3 (x, y, z)" if dims == 3 else "1 (every axis) or 2 (x, y)"
        raise AnalysisInputError(f"{name} has {len(vals)} values for {dims}D tracks: give {allowed}, um")
    return Noise(tuple(sig), (0.0,) * dims, exposure_s=float(exposure_s), source="given")


def displacement_covariances(tracks, *, max_lag: int = MAX_LAG, **units) -> tuple[np.ndarray, np.ndarray, float]:
    """The uncentred displacement autocovariances of every track, per axis.

    Returns C (n, max_lag + 1, d) um^2 (C[i, j, a] = mean over n of d_n d_{n+j} on axis a, pairs
    across a gap left out; NaN without a pair), the number of displacements of each track (n,),
    and the frame interval, s.
    """
    tr = as_tracks(tracks, **units)
    dt = float(tr.attrs["frame_interval_s"])
    out, counts = [], []
    for trk in iter_canonical(tr, min_points=3):
        d = np.diff(trk.gridded(), axis=0)
        m = np.all(np.isfinite(d), axis=1)
        d = np.where(m[:, None], d, 0.0)
        c = np.full((max_lag + 1, d.shape[1]), np.nan)
        for j in range(min(max_lag, len(d) - 1) + 1):
            n = np.count_nonzero(m[j:] & m[: len(d) - j])
            if n:
                c[j] = np.sum(d[j:] * d[: len(d) - j], axis=0) / n
        out.append(c)
        counts.append(int(m.sum()))
    dims = len(tr.attrs["dims"])
    if not out:
        return np.empty((0, max_lag + 1, dims)), np.empty(0, np.int64), dt
    return np.array(out), np.array(counts, dtype=np.int64), dt


def _motion_fit(y: np.ndarray, j: np.ndarray):
    """Least-squares damped cosine U + V cos(theta j) exp(-lambda j) of every row of y (m, L) at
    lags j (L,), on the (theta, lambda) grid: returns theta (m,) and the model at lags 0 and 1."""
    th, la = np.meshgrid(_THETA, _LAMBDA, indexing="ij")
    basis = np.cos(th.ravel()[:, None] * j[None, :]) * np.exp(-la.ravel()[:, None] * j[None, :])  # (G, L)
    L = len(j)
    sb, sbb = basis.sum(1), (basis * basis).sum(1)  # (G,)
    det = L * sbb - sb * sb  # (G,)
    ok = det > 1e-12 * L * L
    sy = y.sum(1)  # (m,)
    syy = (y * y).sum(1)
    sby = y @ basis.T  # (m, G)
    with np.errstate(divide="ignore", invalid="ignore"):
        U = (sbb[None, :] * sy[:, None] - sb[None, :] * sby) / det[None, :]
        V = (L * sby - sb[None, :] * sy[:, None]) / det[None, :]
        rss = syy[:, None] - U * sy[:, None] - V * sby
    rss = np.where(ok[None, :], rss, np.inf)
    g = np.argmin(rss, axis=1)
    rows = np.arange(len(y))
    t_best, l_best = th.ravel()[g], la.ravel()[g]
    u, v = U[rows, g], V[rows, g]
    return rss[rows, g], u + v, u + v * np.cos(t_best) * np.exp(-l_best)


def _per_track(C: np.ndarray, counts: np.ndarray, dt: float, exposure_s: float):
    """Per-track, per-axis sigma^2 (n, d) um^2 and the misfit of the motion's model (n, d): its
    residual variance over the sampling variance of the covariances (about 1 when the model
    follows the motion)."""
    n, L1, d = C.shape
    j = np.arange(2, L1, dtype=np.float64)
    y = np.transpose(C[:, 2:, :], (0, 2, 1)).reshape(n * d, L1 - 2)
    rss, c0, c1 = _motion_fit(y, j)
    # sampling variance of one covariance of N displacements: about C(0)^2 / N (Bartlett)
    samp = (C[:, 0, :] ** 2 / counts[:, None]).reshape(n * d)
    misfit = rss / (len(j) - 4) / samp
    r0 = C[:, 0, :].reshape(n * d) - c0  # 2 s2 + 2 D (dt - te/3)
    r1 = C[:, 1, :].reshape(n * d) - c1  # -s2 + D te / 3
    te = exposure_s
    # solve [[2, 2 (dt - te/3)], [-1, te/3]] [s2, D] = [r0, r1]
    a, b = 2.0 * (dt - te / 3.0), te / 3.0
    det = 2.0 * b + a
    s2 = (b * r0 - a * r1) / det
    return s2.reshape(n, d), misfit.reshape(n, d)


def estimate_noise(tracks, *, exposure_s: float = 0.0, rng=None, **units) -> Noise:
    """Estimate the localisation noise per axis from the tracks (the module docstring gives the
    method, its assumptions and its limits).

    Parameters
    ----------
    tracks : tracks table (see :func:`microswim.analysis.as_tracks`), 2D or 3D.
    exposure_s : the camera's exposure, s (0: not known; the estimate then carries the blur).
    rng : numpy Generator for the bootstrap (default seeded 0: the same tracks, the same error).

    Returns :class:`Noise` with ``source = "estimated"``: NaN per axis with a ``reason`` when no
    track is long enough or the frame rate is too low for the helix.
    """
    if not (math.isfinite(exposure_s) and exposure_s >= 0):
        raise AnalysisInputError(f"exposure = {exposure_s}: must be a finite number >= 0 (s)")
    C, counts, dt = displacement_covariances(tracks, **units)
    dims = C.shape[2]
    nan = (math.nan,) * dims

    def missing(reason, n=0):
        return Noise(nan, nan, exposure_s=float(exposure_s), source="estimated", reason=reason, n_tracks=n)

    if np.isfinite(dt) and exposure_s > dt * (1 + 1e-9):
        raise AnalysisInputError(f"exposure = {exposure_s:g} s is longer than the frame interval ({dt:g} s)")
    use = (counts >= MIN_DISPLACEMENTS) & np.all(np.isfinite(C), axis=(1, 2))
    if not use.any():
        return missing(f"no track has {MIN_DISPLACEMENTS} or more displacements without gaps at every lag")
    s2, misfit = _per_track(C[use], counts[use], dt, exposure_s)
    resolved = np.all(misfit <= MAX_MISFIT, axis=1)
    if np.mean(~resolved) > MAX_UNRESOLVED:
        return missing(
            f"the motion of {np.mean(~resolved):.0%} of the tracks changes within fewer than "
            f"{MIN_FRAMES_PER_TURN:g} frames a turn at {1 / dt:.3g} frames/s (at most {MAX_UNRESOLVED:.0%} allowed): "
            "the noise cannot be told from the helix at this frame rate; give it (noise)",
            int(len(resolved)),
        )
    s2 = s2[resolved]
    rng = np.random.default_rng(0) if rng is None else rng
    n = len(s2)
    est = np.median(s2, axis=0)
    boot = np.array([np.median(s2[rng.integers(0, n, n)], axis=0) for _ in range(N_BOOTSTRAP)])
    err2 = boot.std(axis=0, ddof=1) if n > 1 else np.full(dims, np.nan)
    sig = np.sqrt(np.maximum(est, 0.0))
    # the error of sigma from that of sigma^2 (delta method), bounded near 0 by sqrt(err2)
    err = np.where(sig > np.sqrt(err2), err2 / (2 * np.maximum(sig, 1e-300)), np.sqrt(err2))
    return Noise(
        tuple(float(s) for s in sig),
        tuple(float(e) for e in err),
        exposure_s=float(exposure_s),
        source="estimated",
        n_tracks=n,
    )
