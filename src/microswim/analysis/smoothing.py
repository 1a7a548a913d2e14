"""Rauch-Tung-Striebel smoothing of tracks with a known localisation noise.

Each coordinate of each contiguous piece is one series z_k = x(t_k) + e_k, sampled every dt s,
with e_k independent Gaussian localisation errors of known sd sigma (um). The motion model is
the constant-velocity (integrated random walk) model: the state (x, v) evolves as

    x_{k+1} = x_k + dt v_k + w_x,   v_{k+1} = v_k + w_v,
    Q = q [[dt^3 / 3, dt^2 / 2], [dt^2 / 2, dt]]   (white acceleration of intensity q, um^2/s^3),

observed as z_k = x_k + e_k, R = sigma^2. The Kalman filter and the Rauch-Tung-Striebel
backward pass give E[x_k | z_0..z_{n-1}] (:func:`rts_smooth`, time-varying gains, started from
the first point and the first difference).

The process noise q is the one scale the model leaves open; it is fitted to each series by
maximum likelihood (:func:`fit_process_noise`) on a grid of ``Q_GRID`` (0.25 decades). The
likelihood is that of the steady-state filter's innovations, which for this model are an
ARIMA(0, 2, 2) whitening of the data:

    (1 - B)^2 z_k = (1 + theta_1 B + theta_2 B^2) nu_k,
    theta_1 = k_0 + dt k_1 - 2,  theta_2 = 1 - k_0,  var nu = S = P_00 + sigma^2,

(B the lag operator, (k_0, k_1) the steady-state Kalman gain, P the steady-state predicted
covariance from the Riccati recursion), so each grid point costs one ``scipy.signal.lfilter``
pass. The smoother is then a low-pass filter of the positions with time scale
tau = (sigma^2 / q)^(1/4) (its gain is 1 / (1 + (omega tau)^4) at angular frequency omega for
dt << tau): what sets it is the noise sd against the fitted process noise and the frame interval.

An axis with sigma = 0 is left as it is.

Engines. :func:`steady_state_gain`, :func:`process_noise_log_likelihood` (and
:func:`fit_process_noise` on it) and :func:`rts_smooth` are the plain NumPy/SciPy reference;
:func:`smooth_pieces` runs, by default (``engine="numba"``, :data:`SMOOTHING_ENGINES`), their
compiled twins beside them: :func:`steady_state_gain_fast` (the Riccati recursion per grid point),
:func:`process_noise_log_likelihood_fast` on :func:`innovations` (the ``lfilter`` passes for every
grid point in one compiled call, scipy's direct form II transposed recursion operation for
operation) and :func:`rts_smooth_fast` (:func:`rts_smooth`'s forward and backward passes, the same
expressions in the same order, series side by side in blocks). No operation is reassociated or
fused (no ``fastmath``), so they give the reference's numbers bit for bit
(tests/analysis/test_smoothing_fast.py); for that the sums of squares nu.nu stay NumPy's dot
(OpenBLAS ``ddot``, as the reference's ``nu @ nu``; note that OpenBLAS splits a ``ddot`` of more
than 10 000 terms over its threads, so for series that long both engines' log-likelihoods move in
their last bits with ``OPENBLAS_NUM_THREADS``; the fitted q, a grid point, only at a near-tie).
"""

from __future__ import annotations

import numba
import numpy as np
from scipy import signal

__all__ = [
    "Q_GRID",
    "SMOOTHING_ENGINES",
    "fit_process_noise",
    "fit_process_noise_fast",
    "initial_state",
    "innovations",
    "process_noise_log_likelihood",
    "process_noise_log_likelihood_fast",
    "rts_smooth",
    "rts_smooth_fast",
    "smooth_pieces",
    "steady_state_gain",
    "steady_state_gain_fast",
]

#: Process-noise intensities tried by :func:`fit_process_noise`, um^2/s^3 (1 to 1e6, 0.25 decades).
Q_GRID = np.logspace(0.0, 6.0, 25)


def steady_state_gain(dt, q, r, iters=500):
    """Steady-state Kalman gain (k_0, k_1) and innovation variance S of the constant-velocity
    model (arrays q, r broadcast; um^2/s^3, um^2), by iterating the Riccati recursion."""
    q = np.asarray(q, dtype=np.float64)
    r = np.broadcast_to(np.asarray(r, dtype=np.float64), q.shape)
    q00, q01, q11 = q * dt**3 / 3, q * dt**2 / 2, q * dt
    p00, p01, p11 = r.copy(), np.zeros_like(q), r / dt**2
    for _ in range(iters):
        s = p00 + r
        k0, k1 = p00 / s, p01 / s
        f00, f01, f11 = (1 - k0) * p00, (1 - k0) * p01, p11 - k1 * p01
        p00, p01, p11 = f00 + 2 * dt * f01 + dt * dt * f11 + q00, f01 + dt * f11 + q01, f11 + q11
    s = p00 + r
    return p00 / s, p01 / s, s


@numba.njit(cache=True)
def _riccati(dt, q00, q01, q11, r, p11, iters):
    """:func:`steady_state_gain`'s recursion per grid point, compiled (the same expressions in
    the same order; q00, q01, q11, r and the start p11 = r / dt^2 (G,) formed by NumPy)."""
    G = q00.shape[0]
    k0, k1, S = np.empty(G), np.empty(G), np.empty(G)
    for g in range(G):
        p00, p01, c11 = r[g], 0.0, p11[g]
        for _ in range(iters):
            s = p00 + r[g]
            a, b = p00 / s, p01 / s
            f00, f01, f11 = (1 - a) * p00, (1 - a) * p01, c11 - b * p01
            p00, p01, c11 = f00 + 2 * dt * f01 + dt * dt * f11 + q00[g], f01 + dt * f11 + q01[g], f11 + q11[g]
        s = p00 + r[g]
        k0[g], k1[g], S[g] = p00 / s, p01 / s, s
    return k0, k1, S


def steady_state_gain_fast(dt, q, r, iters=500):
    """:func:`steady_state_gain` compiled (:func:`_riccati`): the same arguments and numbers, bit
    for bit; q (G,) um^2/s^3 and r um^2 broadcast, dt s. Returns (k_0, k_1, S), each (G,)."""
    q = np.asarray(q, dtype=np.float64)
    r = np.broadcast_to(np.asarray(r, dtype=np.float64), q.shape)
    q00, q01, q11 = q * dt**3 / 3, q * dt**2 / 2, q * dt
    flat = [np.ascontiguousarray(x, dtype=np.float64).reshape(-1) for x in (q00, q01, q11, r, r / dt**2)]
    return tuple(x.reshape(q.shape) for x in _riccati(float(dt), *flat, int(iters)))


def process_noise_log_likelihood(z, dt, sigma, grid=Q_GRID, gains=None):
    """The steady-state innovation log-likelihood (G,) of one series z (n,) um (n >= 3), sampled
    every dt s with noise sd sigma um > 0, at each q of ``grid`` (um^2/s^3; module docstring):
    ll = -(nu.nu / S + (n - 2) log S) / 2, nu the ARIMA(0, 2, 2) whitening of z's second
    differences (one ``scipy.signal.lfilter`` pass per grid point).
    ``gains``: :func:`steady_state_gain` (dt, grid, sigma^2) when already computed."""
    z = np.asarray(z, dtype=np.float64)
    d2 = z[2:] - 2.0 * z[1:-1] + z[:-2]
    k0, k1, S = steady_state_gain(dt, grid, sigma**2) if gains is None else gains
    ll = np.empty(len(grid))
    for i in range(len(grid)):
        nu = signal.lfilter([1.0], [1.0, k0[i] + dt * k1[i] - 2.0, 1.0 - k0[i]], d2)
        ll[i] = -0.5 * (nu @ nu / S[i] + len(nu) * np.log(S[i]))
    return ll


def fit_process_noise(z, dt, sigma, grid=Q_GRID, gains=None):
    """Maximum-likelihood q (um^2/s^3) of one series z (n,) um, sampled every dt s with noise sd
    sigma um: the grid point of largest steady-state innovation likelihood
    (:func:`process_noise_log_likelihood`); the grid's last point for n < 8 or sigma = 0.
    ``gains``: :func:`steady_state_gain` (dt, grid, sigma^2) when already computed."""
    z = np.asarray(z, dtype=np.float64)
    if len(z) < 8 or not sigma > 0:
        return float(grid[-1])
    return float(grid[int(np.argmax(process_noise_log_likelihood(z, dt, sigma, grid, gains)))])


@numba.njit(cache=True)
def innovations(z, c1, c2):
    """The innovations of :func:`fit_process_noise` at every grid point, compiled: the second
    differences d_k = z_{k+2} - 2 z_{k+1} + z_k of z (n,) um and, for each grid point g, their
    whitening nu = lfilter([1], [1, c1[g], c2[g]], d), i.e.
    nu_k = d_k - c1[g] nu_{k-1} - c2[g] nu_{k-2} (nu_{-1} = nu_{-2} = 0), with
    c1 = k_0 + dt k_1 - 2, c2 = 1 - k_0 (module docstring).

    The recursion is ``scipy.signal.lfilter``'s (direct form II transposed, the numerator padded
    to [1, 0, 0] and both divided by a_0 = 1), operation for operation, so the same numbers:
    y = Z_0 + b_0 x, Z_0 = Z_1 + x b_1 - y a_1, Z_1 = x b_2 - y a_2 (the products with b_1 = b_2 = 0
    kept: they are what lfilter adds).

    z : (n,) n >= 3.  c1, c2 : (G,).  Returns nu (G, n - 2) um.
    """
    m = z.shape[0] - 2
    G = c1.shape[0]
    d = np.empty(m)
    for k in range(m):
        d[k] = z[k + 2] - 2.0 * z[k + 1] + z[k]
    nu = np.empty((G, m))
    z0 = np.zeros(G)
    z1 = np.zeros(G)
    for k in range(m):  # the grid points' recursions side by side (independent chains)
        x = d[k]
        for g in range(G):
            y = z0[g] + 1.0 * x
            z0[g] = z1[g] + x * 0.0 - y * c1[g]
            z1[g] = x * 0.0 - y * c2[g]
            nu[g, k] = y
    return nu


def process_noise_log_likelihood_fast(z, dt, sigma, grid=Q_GRID, gains=None, log_s=None):
    """:func:`process_noise_log_likelihood` on :func:`innovations` (one compiled pass for all grid
    points instead of one ``lfilter`` call each), the same numbers bit for bit: nu.nu by NumPy's
    dot (``matmul`` of the stacked rows, one ``ddot`` each as ``nu @ nu``), log S element by
    element as there. ``gains`` as there (here from :func:`steady_state_gain_fast`); ``log_s``:
    (G,) those logarithms when already computed (:func:`smooth_pieces`: once per noise value)."""
    z = np.ascontiguousarray(z, dtype=np.float64)
    k0, k1, S = steady_state_gain_fast(dt, grid, sigma**2) if gains is None else gains
    if log_s is None:
        log_s = np.array([np.log(S[i]) for i in range(len(grid))])
    nu = innovations(z, k0 + dt * k1 - 2.0, 1.0 - k0)
    ss = np.matmul(nu[:, None, :], nu[:, :, None])[:, 0, 0]
    return -0.5 * (ss / S + nu.shape[1] * log_s)


def fit_process_noise_fast(z, dt, sigma, grid=Q_GRID, gains=None, log_s=None):
    """:func:`fit_process_noise` on :func:`process_noise_log_likelihood_fast`: the same q
    (um^2/s^3). ``gains``, ``log_s`` as there."""
    z = np.asarray(z, dtype=np.float64)
    if len(z) < 8 or not sigma > 0:
        return float(grid[-1])
    return float(grid[int(np.argmax(process_noise_log_likelihood_fast(z, dt, sigma, grid, gains, log_s)))])


def initial_state(Z, dt, q, r):
    """The prior of the state at k = 0: mean (z_0, (z_1 - z_0) / dt), covariance
    diag(sigma^2, 2 sigma^2 / dt^2 + q dt) (the first difference's error and one step of the
    process noise). Returns (a0, a1, p00, p01, p11), each (S,)."""
    S = Z.shape[1]
    a0 = np.where(np.isfinite(Z[0]), Z[0], 0.0)
    a1 = np.nan_to_num((Z[1] - Z[0]) / dt) if len(Z) > 1 else np.zeros(S)
    return a0, a1, r.copy(), np.zeros(S), 2.0 * r / dt**2 + q * dt


def rts_smooth(Z, dt, q, r):
    """Kalman filter and Rauch-Tung-Striebel smoother of the constant-velocity model, exact
    (time-varying gains; started from the prior of :func:`initial_state`), vectorised over series.

    Hand-written rather than ``pykalman``'s ``KalmanFilter.smooth`` (the reference it is tested
    against, to ~1e-8, tests/analysis/test_segmentation_noise.py) for speed: the 2 x 2 algebra is
    spelled out and every step runs on all S series at once (thousands of pieces and axes in one
    pass), where pykalman filters one series at a time with general matrix products.

    Z : (n, S) series in columns, um; NaN after a series' end (shorter series padded at the end:
        no update there, so the backward pass starts at each series' own last point).
    dt : s.  q : (S,) process noise, um^2/s^3.  r : (S,) noise variance, um^2 (> 0).
    Returns the smoothed positions (n, S) (NaN where Z is).
    """
    Z = np.asarray(Z, dtype=np.float64)
    n, S = Z.shape
    q = np.asarray(q, dtype=np.float64)
    r = np.asarray(r, dtype=np.float64)
    if n == 0:
        return Z.copy()
    q00, q01, q11 = q * dt**3 / 3, q * dt**2 / 2, q * dt
    X0, X1 = np.empty((n, S)), np.empty((n, S))
    F00, F01, F11 = np.empty((n, S)), np.empty((n, S)), np.empty((n, S))
    a0, a1, p00, p01, p11 = initial_state(Z, dt, q, r)
    for k in range(n):
        if k:
            a0 = a0 + dt * a1
            p00, p01, p11 = p00 + 2 * dt * p01 + dt * dt * p11 + q00, p01 + dt * p11 + q01, p11 + q11
        z = Z[k]
        ok = np.isfinite(z)
        s = p00 + r
        k0 = np.where(ok, p00 / s, 0.0)
        k1 = np.where(ok, p01 / s, 0.0)
        nu = np.where(ok, z - a0, 0.0)
        a0, a1 = a0 + k0 * nu, a1 + k1 * nu
        g = np.where(ok, r / s, 1.0)  # 1 - k0, without cancellation
        p00, p01, p11 = g * p00, g * p01, p11 - k1 * p01
        X0[k], X1[k], F00[k], F01[k], F11[k] = a0, a1, p00, p01, p11
    out = np.empty((n, S))
    s0, s1 = X0[-1].copy(), X1[-1].copy()
    out[-1] = s0
    for k in range(n - 2, -1, -1):
        f00, f01, f11 = F00[k], F01[k], F11[k]
        p00, p01, p11 = f00 + 2 * dt * f01 + dt * dt * f11 + q00, f01 + dt * f11 + q01, f11 + q11
        det = p00 * p11 - p01 * p01
        i00, i01, i11 = p11 / det, -p01 / det, p00 / det
        # smoother gain C = P_f F^T P_pred^-1
        m00, m01, m10, m11 = f00 + dt * f01, f01, f01 + dt * f11, f11
        c00, c01 = m00 * i00 + m01 * i01, m00 * i01 + m01 * i11
        c10, c11 = m10 * i00 + m11 * i01, m10 * i01 + m11 * i11
        d0, d1 = s0 - (X0[k] + dt * X1[k]), s1 - X1[k]
        s0, s1 = X0[k] + c00 * d0 + c01 * d1, X1[k] + c10 * d0 + c11 * d1
        out[k] = s0
    out[~np.isfinite(Z)] = np.nan
    return out


#: Series per block of :func:`_rts_kernel` (its filtered states, 5 x n x block float64, in cache).
_RTS_BLOCK = 16


@numba.njit(cache=True)
def _rts_kernel(Z, dt, q00, q01, q11, r, a0, a1, p00, p01, p11):
    """:func:`rts_smooth`'s passes, compiled: the same expressions in the same order per series
    (Z (n, S), n >= 1; the process-noise blocks q00, q01, q11 and r (S,); the prior a0, a1, p00,
    p01, p11 (S,), overwritten). Series are independent: they run in blocks of ``_RTS_BLOCK``
    side by side, so that one block's filtered states stay in cache for the backward pass.
    Returns the smoothed positions (n, S), NaN where Z is."""
    n, S = Z.shape
    B = _RTS_BLOCK
    X0, X1 = np.empty((n, B)), np.empty((n, B))
    F00, F01, F11 = np.empty((n, B)), np.empty((n, B)), np.empty((n, B))
    s0, s1 = np.empty(B), np.empty(B)
    out = np.empty((n, S))
    for j0 in range(0, S, B):
        nb = min(B, S - j0)
        for k in range(n):  # forward: the filter
            for i in range(nb):
                j = j0 + i
                b0, b1, c00, c01, c11 = a0[j], a1[j], p00[j], p01[j], p11[j]
                if k:
                    b0 = b0 + dt * b1
                    c00, c01, c11 = c00 + 2 * dt * c01 + dt * dt * c11 + q00[j], c01 + dt * c11 + q01[j], c11 + q11[j]
                z = Z[k, j]
                ok = np.isfinite(z)
                s = c00 + r[j]
                k0 = c00 / s if ok else 0.0
                k1 = c01 / s if ok else 0.0
                nu = z - b0 if ok else 0.0
                b0, b1 = b0 + k0 * nu, b1 + k1 * nu
                g = r[j] / s if ok else 1.0  # 1 - k0, without cancellation
                c00, c01, c11 = g * c00, g * c01, c11 - k1 * c01
                a0[j], a1[j], p00[j], p01[j], p11[j] = b0, b1, c00, c01, c11
                X0[k, i], X1[k, i], F00[k, i], F01[k, i], F11[k, i] = b0, b1, c00, c01, c11
        for i in range(nb):
            s0[i], s1[i] = X0[n - 1, i], X1[n - 1, i]
            out[n - 1, j0 + i] = s0[i]
        for k in range(n - 2, -1, -1):  # backward: the smoother
            for i in range(nb):
                j = j0 + i
                f00, f01, f11 = F00[k, i], F01[k, i], F11[k, i]
                c00, c01, c11 = f00 + 2 * dt * f01 + dt * dt * f11 + q00[j], f01 + dt * f11 + q01[j], f11 + q11[j]
                det = c00 * c11 - c01 * c01
                i00, i01, i11 = c11 / det, -c01 / det, c00 / det
                # smoother gain C = P_f F^T P_pred^-1
                m00, m01, m10, m11 = f00 + dt * f01, f01, f01 + dt * f11, f11
                g00, g01 = m00 * i00 + m01 * i01, m00 * i01 + m01 * i11
                g10, g11 = m10 * i00 + m11 * i01, m10 * i01 + m11 * i11
                d0, d1 = s0[i] - (X0[k, i] + dt * X1[k, i]), s1[i] - X1[k, i]
                s0[i], s1[i] = X0[k, i] + g00 * d0 + g01 * d1, X1[k, i] + g10 * d0 + g11 * d1
                out[k, j] = s0[i]
    for k in range(n):
        for j in range(S):
            if not np.isfinite(Z[k, j]):
                out[k, j] = np.nan
    return out


def rts_smooth_fast(Z, dt, q, r):
    """:func:`rts_smooth` compiled (:func:`_rts_kernel`; the same arguments, the same numbers bit
    for bit). The process-noise blocks q dt^3 / 3, q dt^2 / 2, q dt and the prior
    (:func:`initial_state`) are formed by NumPy as there (powers by ``**`` on the same scalars).

    Z : (n, S) um, NaN after a series' end.  dt : s.  q : (S,) um^2/s^3.  r : (S,) um^2 (> 0).
    Returns the smoothed positions (n, S) (NaN where Z is).
    """
    Z = np.ascontiguousarray(Z, dtype=np.float64)
    n, S = Z.shape
    q = np.asarray(q, dtype=np.float64)
    r = np.asarray(r, dtype=np.float64)
    if n == 0:
        return Z.copy()
    q00, q01, q11 = q * dt**3 / 3, q * dt**2 / 2, q * dt
    a0, a1, p00, p01, p11 = (np.array(x, dtype=np.float64) for x in initial_state(Z, dt, q, r))
    r = np.ascontiguousarray(np.broadcast_to(r, (S,)))
    return _rts_kernel(
        Z,
        float(dt),
        *(np.ascontiguousarray(np.broadcast_to(x, (S,))) for x in (q00, q01, q11)),
        r,
        a0,
        a1,
        p00,
        p01,
        p11,
    )


def _fit_q_numpy(z, dt, sigma, grid, gains, log_s):
    return fit_process_noise(z, dt, sigma, grid, gains)


#: The smoothing engines of :func:`smooth_pieces` by name, each (steady_state_gain(dt, q, r),
#: fit(z, dt, sigma, grid, gains, log_s) -> q, rts_smooth(Z, dt, q, r)): ``"numba"`` (the compiled
#: twins :func:`steady_state_gain_fast`, :func:`fit_process_noise_fast`, :func:`rts_smooth_fast`;
#: the default) and ``"numpy"`` (the reference: :func:`steady_state_gain`,
#: :func:`fit_process_noise`, :func:`rts_smooth`); the same numbers, bit for bit.
SMOOTHING_ENGINES = {
    "numba": (steady_state_gain_fast, fit_process_noise_fast, rts_smooth_fast),
    "numpy": (steady_state_gain, _fit_q_numpy, rts_smooth),
}


def smooth_pieces(T, POS, lo, hi, noise_um, *, grid=Q_GRID, engine="numba"):
    """RTS-smoothed positions of the contiguous pieces T[lo[j]:hi[j]], POS[lo[j]:hi[j]] (regular
    grids), each axis k with noise sd ``noise_um[k]`` (um; 0: left as it is), q fitted per piece
    and axis (:func:`fit_process_noise`). ``engine``: :data:`SMOOTHING_ENGINES`, ``"numba"`` (the
    compiled twins) or ``"numpy"`` (the reference); the same numbers. Returns (smoothed POS (N, d),
    q (J, d) um^2/s^3, NaN where not smoothed)."""
    gain, fit_q, smooth = SMOOTHING_ENGINES[engine]
    T = np.asarray(T, dtype=np.float64)
    POS = np.asarray(POS, dtype=np.float64)
    lo, hi = np.asarray(lo, np.int64), np.asarray(hi, np.int64)
    noise = np.asarray(noise_um, dtype=np.float64)
    d = POS.shape[1]
    out = POS.copy()
    q = np.full((len(lo), d), np.nan)
    axes = np.flatnonzero(noise > 0)
    todo = np.flatnonzero(hi - lo >= 8)
    if not len(axes) or not len(todo):
        return out, q
    dts = np.array([np.median(np.diff(T[lo[j] : hi[j]])) for j in todo])
    for dt in np.unique(dts):  # one batch per frame interval
        js = todo[dts == dt]
        n = int(np.max(hi[js] - lo[js]))
        Z = np.full((n, len(js) * len(axes)), np.nan)
        qs = np.empty(Z.shape[1])
        rs = np.empty(Z.shape[1])
        # the gains and log S once per noise value (not per piece, nor per axis of equal noise)
        gains, log_s = {}, {}
        for k in axes:
            if noise[k] not in gains:
                gains[noise[k]] = g = gain(dt, grid, noise[k] ** 2)
                log_s[noise[k]] = np.array([np.log(g[2][i]) for i in range(len(grid))])
        for i, j in enumerate(js):
            a, b = lo[j], hi[j]
            for m, k in enumerate(axes):
                col = i * len(axes) + m
                Z[: b - a, col] = POS[a:b, k]
                qs[col] = q[j, k] = fit_q(POS[a:b, k], dt, noise[k], grid, gains[noise[k]], log_s[noise[k]])
                rs[col] = noise[k] ** 2
        sm = smooth(Z, dt, qs, rs)
        for i, j in enumerate(js):
            a, b = lo[j], hi[j]
            out[a:b, axes] = sm[: b - a, i * len(axes) : (i + 1) * len(axes)]
    return out, q
