"""Compiled twin of the helix segmentation and helix fits of :mod:`.helix` (numba): the steps
of the ``"numba"`` engine (``HELIX_ENGINES["numba"]`` in :mod:`.helix`, the default of
``segment_tracks``), with the signatures of the ``"numpy"`` reference's steps.

The same definitions as the NumPy/SciPy reference in :mod:`.helix`, in compiled loops; the
constants and columns of both are in :mod:`.helix_constants`:

* :func:`estimate_periods`: the reference's :func:`.helix.estimate_period` of many pieces, those
  of one length in one batched real FFT (SciPy, not numba: the transforms
  ``scipy.signal.correlate(method="fft")`` makes, the same sizes, so the same numbers).
* :func:`window_scores`: the change score (angle between the least-variance axes of the
  chords before and after every frame boundary, degrees) and the gain (residual sums of
  squares, joint window less the two halves) of :func:`.helix._window_axes`, from the same
  prefix sums. The least eigenpair of each 3x3 covariance: Rayleigh-quotient iteration
  from the previous window's eigenvector (cubic convergence; checked to be the least
  eigenvalue), else a cyclic Jacobi eigen-solver (:func:`eig3_min`), instead of
  ``np.linalg.eigh``: they agree to rounding, and the thresholded results (peaks of the
  gain, score >= min_angle_deg) are the same. A left window is the right window of the
  boundary W frames earlier (the same sums), so it is solved once.
* :func:`split_piece`: :func:`.helix._split_piece` on one piece in one compiled call (the
  period given): median frame step, lags, chord speeds and pauses, the active frames' chords,
  :func:`window_scores`, the peaks of the gain at least W frames apart
  (:func:`find_peaks_distance`, scipy's ``find_peaks(x, distance=W)``: local maxima with
  plateaus, then the highest first, removing lower ones within W), the score threshold,
  snapping to a pause within half a window, the segments less ``trim`` frames at each end:
  the same segments and events (tests).
* :func:`fit_segments`: :func:`.helix.fit_helix` on many segments in one call (the kernel
  :func:`fit_segments_counted`, which also counts the profile evaluations): the straight
  and at-rest branches, the axis start (chord covariances, the quarter-turn lag), the
  algebraic start's omega (Kasa circle fit, unwrapped phase, line fits; closed forms instead
  of ``lstsq``/``polyfit``) in the reference's frame (:func:`_frame`), and the
  variable-projection fit of :mod:`.helix` (its module docstring has the
  equations): the profile f(omega) from the sums of :func:`_vp_sums` (one pass over the points
  per omega: sum t^k cos, sum t^k sin, sum t^k X cos, sum t^k X sin, k = 0, 1, 2), the axis at
  each omega the global minimum of a quadratic on the unit sphere (:func:`_sphere_min`: a
  secular equation in the eigenbasis of a 3 x 3 matrix), f' by the envelope theorem and f''
  as the Schur complement of the analytic 3 x 3 Hessian of the projected cost
  (:func:`_vp_cost`); the same march, bracket, hops and stopping rules as the reference, with
  Newton's method kept inside the bracket where the reference runs ``brentq`` on f' (the
  same root). The linear parameters in closed form, the rms residual by a direct pass (no
  cancellation: noise-free helices give it at rounding).

  cos and sin of the phase on a regular time grid: advanced by the rotation of one frame,
  exact values every 32 points (rounding below 1e-14); the moment sums reassociated
  (``fastmath`` reassoc/contract: SIMD), which moves them by rounding only.

Output rows of :func:`fit_segments` are the :class:`.helix.HelixFit` fields in
:data:`.helix_constants.FIT_FIELDS` order.
"""

from __future__ import annotations

import numba
import numpy as np
from scipy import fft as sp_fft

from .helix_constants import FIT_FIELDS, MARCH, MAX_HOPS, NEWTON_RTOL, STRAIGHT_RTOL, VP_MAXEV

__all__ = [
    "eig3_min",
    "estimate_periods",
    "find_peaks_distance",
    "fit_segments",
    "fit_segments_counted",
    "split_piece",
    "window_scores",
]

_DEG = 180.0 / np.pi
_NFIT = len(FIT_FIELDS)


def estimate_periods(T, POS, lo, hi):
    """:func:`.helix.estimate_period` of the pieces T[lo[j]:hi[j]], POS[lo[j]:hi[j]] (regular
    grids, no gaps; POS (N, 3)): pieces of one length share one batched real FFT (the same 1-D
    transforms as the reference's ``scipy.signal.correlate``, so the same numbers; tested).
    Returns (J,) periods, s (NaN where none)."""
    out = np.full(len(lo), np.nan)
    n = hi - lo - 1  # chords per piece
    for m in np.unique(n[n >= 12]):
        idx = np.flatnonzero(n == m)
        a0 = lo[idx[0]]
        if np.array_equal(lo[idx], a0 + (m + 1) * np.arange(len(idx))):  # back to back: views
            t = T[a0 : a0 + len(idx) * (m + 1)].reshape(len(idx), m + 1)
            pos = POS[a0 : a0 + len(idx) * (m + 1)].reshape(len(idx), m + 1, POS.shape[1])
        else:
            rows = lo[idx, None] + np.arange(m + 1)[None, :]  # (G, m + 1)
            t, pos = T[rows], POS[rows]
        c = (pos[:, 1:] - pos[:, :-1]) / (t[:, 1:] - t[:, :-1])[:, :, None]
        c = c - c.mean(axis=1, keepdims=True)
        k = m // 4 + 1
        if m // 4 <= 2:
            continue
        nfft = sp_fft.next_fast_len(2 * m - 1, True)
        c = np.ascontiguousarray(c.transpose(0, 2, 1))  # (G, 3, m): transforms on the last axis
        spec = sp_fft.rfft(c, nfft, axis=-1) * sp_fft.rfft(c[:, :, ::-1], nfft, axis=-1)
        corr = sp_fft.irfft(spec, nfft, axis=-1)[:, :, m - 1 : m - 1 + k]
        acf = (corr[:, 0] + corr[:, 1] + corr[:, 2]) / np.arange(m, m - k, -1)
        is_min = (acf[:, 1:-1] < acf[:, :-2]) & (acf[:, 1:-1] < acf[:, 2:])
        is_min[:, :1] = False  # lags >= 2 frames
        has = is_min.any(axis=1)
        first = np.argmax(is_min, axis=1) + 1
        dt = np.median(np.diff(t, axis=1), axis=1)
        out[idx[has]] = 2.0 * first[has] * dt[has]
    return out


@numba.njit(cache=True)
def eig3_min(a00, a01, a02, a11, a12, a22, work, warm=False):
    """Least eigenvalue and its unit eigenvector of the symmetric 3x3 matrix
    [[a00, a01, a02], [a01, a11, a12], [a02, a12, a22]]: cyclic Jacobi rotations.

    ``work`` is a (2, 3, 3) scratch array: the matrix and the accumulated rotations V.
    ``warm``: start from the V left in work[1] by the previous call (the eigenvectors of
    a nearby matrix: Jacobi then needs one sweep or two); else from the identity.
    Returns (lambda, v0, v1, v2).
    """
    A = work[0]
    V = work[1]
    if not warm:
        for i in range(3):
            for j in range(3):
                V[i, j] = 1.0 if i == j else 0.0
    else:  # re-orthonormalise the start (Gram-Schmidt; the third column is the cross product)
        nrm = np.sqrt(V[0, 0] ** 2 + V[1, 0] ** 2 + V[2, 0] ** 2)
        for i in range(3):
            V[i, 0] /= nrm
        d = V[0, 0] * V[0, 1] + V[1, 0] * V[1, 1] + V[2, 0] * V[2, 1]
        for i in range(3):
            V[i, 1] -= d * V[i, 0]
        nrm = np.sqrt(V[0, 1] ** 2 + V[1, 1] ** 2 + V[2, 1] ** 2)
        for i in range(3):
            V[i, 1] /= nrm
        V[0, 2] = V[1, 0] * V[2, 1] - V[2, 0] * V[1, 1]
        V[1, 2] = V[2, 0] * V[0, 1] - V[0, 0] * V[2, 1]
        V[2, 2] = V[0, 0] * V[1, 1] - V[1, 0] * V[0, 1]
    # A = V^T M V
    M00, M01, M02, M11, M12, M22 = a00, a01, a02, a11, a12, a22
    for i in range(3):
        x0 = M00 * V[0, i] + M01 * V[1, i] + M02 * V[2, i]
        x1 = M01 * V[0, i] + M11 * V[1, i] + M12 * V[2, i]
        x2 = M02 * V[0, i] + M12 * V[1, i] + M22 * V[2, i]
        for j in range(i, 3):
            A[i, j] = V[0, j] * x0 + V[1, j] * x1 + V[2, j] * x2
            A[j, i] = A[i, j]
    for _sweep in range(60):
        if A[0, 1] == 0.0 and A[0, 2] == 0.0 and A[1, 2] == 0.0:
            break
        for k in range(3):
            p = 0 if k < 2 else 1
            q = 1 if k == 0 else 2
            apq = A[p, q]
            if apq == 0.0:
                continue
            app = A[p, p]
            aqq = A[q, q]
            g = 100.0 * abs(apq)
            if abs(app) + g == abs(app) and abs(aqq) + g == abs(aqq):
                A[p, q] = 0.0  # below the rounding of both diagonal elements
                A[q, p] = 0.0
                continue
            h = aqq - app
            if abs(h) + g == abs(h):
                t = apq / h
            else:
                theta = 0.5 * h / apq
                t = 1.0 / (abs(theta) + np.sqrt(theta * theta + 1.0))
                if theta < 0.0:
                    t = -t
            c = 1.0 / np.sqrt(t * t + 1.0)
            s = t * c
            A[p, p] = app - t * apq
            A[q, q] = aqq + t * apq
            A[p, q] = 0.0
            A[q, p] = 0.0
            r = 3 - p - q
            arp = A[r, p]
            arq = A[r, q]
            A[r, p] = c * arp - s * arq
            A[p, r] = A[r, p]
            A[r, q] = s * arp + c * arq
            A[q, r] = A[r, q]
            for i in range(3):
                vip = V[i, p]
                viq = V[i, q]
                V[i, p] = c * vip - s * viq
                V[i, q] = s * vip + c * viq
    k = 0
    if A[1, 1] < A[k, k]:
        k = 1
    if A[2, 2] < A[k, k]:
        k = 2
    return A[k, k], V[0, k], V[1, k], V[2, k]


@numba.njit(cache=True)
def _rqi_min(c00, c01, c02, c11, c12, c22, v):
    """Least eigenpair of the symmetric 3x3 matrix by Rayleigh-quotient iteration from the
    unit vector v (the eigenvector of a nearby matrix), the inverse iteration written with
    the adjugate of (M - sigma I) (no division by a near-zero determinant). Returns
    (lambda, v0, v1, v2, ok); ok False if it did not converge or the eigenvalue found is
    not the least one (then the caller falls back to Jacobi)."""
    x0, x1, x2 = v[0], v[1], v[2]
    ok = False
    for _it in range(8):
        y0 = c00 * x0 + c01 * x1 + c02 * x2
        y1 = c01 * x0 + c11 * x1 + c12 * x2
        y2 = c02 * x0 + c12 * x1 + c22 * x2
        sg = x0 * y0 + x1 * y1 + x2 * y2
        b00 = c00 - sg
        b11 = c11 - sg
        b22 = c22 - sg
        j00 = b11 * b22 - c12 * c12  # adjugate of B = M - sigma I (symmetric)
        j11 = b00 * b22 - c02 * c02
        j22 = b00 * b11 - c01 * c01
        j01 = c02 * c12 - c01 * b22
        j02 = c01 * c12 - c02 * b11
        j12 = c01 * c02 - b00 * c12
        z0 = j00 * x0 + j01 * x1 + j02 * x2
        z1 = j01 * x0 + j11 * x1 + j12 * x2
        z2 = j02 * x0 + j12 * x1 + j22 * x2
        nz = np.sqrt(z0 * z0 + z1 * z1 + z2 * z2)
        if not (nz > 0.0 and nz < np.inf):
            break
        z0 /= nz
        z1 /= nz
        z2 /= nz
        d = z0 * x0 + z1 * x1 + z2 * x2
        if d < 0.0:
            z0, z1, z2, d = -z0, -z1, -z2, -d
        x0, x1, x2 = z0, z1, z2
        if 1.0 - d <= 1e-12:  # converged to ~1e-6 rad: cubic convergence, one more step
            if ok:
                break
            ok = True
        else:
            ok = False
    if not ok:
        return 0.0, x0, x1, x2, False
    y0 = c00 * x0 + c01 * x1 + c02 * x2
    y1 = c01 * x0 + c11 * x1 + c12 * x2
    y2 = c02 * x0 + c12 * x1 + c22 * x2
    lam = x0 * y0 + x1 * y1 + x2 * y2
    # the least one? the other two eigenvalues have sum s and product p
    tr = c00 + c11 + c22
    m2 = c00 * c11 - c01 * c01 + c00 * c22 - c02 * c02 + c11 * c22 - c12 * c12
    s = tr - lam
    p = m2 - lam * s
    least = 2.0 * lam <= s and lam * lam - s * lam + p >= -1e-13 * tr * tr
    return lam, x0, x1, x2, least


@numba.njit(cache=True)
def _window(S1, S2, lo, hi, need, work, out, row):
    """Oriented least-variance axis (out[row, :3]) and residual sum of squares
    (out[row, 3]) of the chords lo..hi-1 from the prefix sums; NaN if too few.
    The eigenpair: Rayleigh-quotient iteration from the previous window's eigenvector of
    the sequence (work[2, 1], flag work[2, 0, 0]), Jacobi where that fails or at a start."""
    cnt = float(hi - lo)
    if not cnt >= need:
        for k in range(4):
            out[row, k] = np.nan
        work[2, 0, 0] = 0.0  # the next one starts cold
        return
    m0 = (S1[hi, 0] - S1[lo, 0]) / cnt
    m1 = (S1[hi, 1] - S1[lo, 1]) / cnt
    m2 = (S1[hi, 2] - S1[lo, 2]) / cnt
    c00 = (S2[hi, 0] - S2[lo, 0]) / cnt - m0 * m0
    c01 = (S2[hi, 1] - S2[lo, 1]) / cnt - m0 * m1
    c02 = (S2[hi, 2] - S2[lo, 2]) / cnt - m0 * m2
    c11 = (S2[hi, 3] - S2[lo, 3]) / cnt - m1 * m1
    c12 = (S2[hi, 4] - S2[lo, 4]) / cnt - m1 * m2
    c22 = (S2[hi, 5] - S2[lo, 5]) / cnt - m2 * m2
    ok = False
    if work[2, 0, 0] != 0.0:
        lam, v0, v1, v2, ok = _rqi_min(c00, c01, c02, c11, c12, c22, work[2, 1])
    if not ok:
        lam, v0, v1, v2 = eig3_min(c00, c01, c02, c11, c12, c22, work)
    work[2, 0, 0] = 1.0
    work[2, 1, 0] = v0
    work[2, 1, 1] = v1
    work[2, 1, 2] = v2
    if v0 * m0 + v1 * m1 + v2 * m2 < 0.0:
        v0, v1, v2 = -v0, -v1, -v2
    out[row, 0] = v0
    out[row, 1] = v1
    out[row, 2] = v2
    out[row, 3] = lam * cnt


@numba.njit(cache=True)
def window_scores(c, W, L):
    """Change score (degrees) and gain at every frame boundary: the compiled
    :func:`.helix._window_axes` (all chords usable) followed by the angle between the
    left and right axes and rss_joint - rss_left - rss_right, NaN -> 0.

    c : (n, 3) lag-L chord velocities.  Returns score, gain, each (n + L + 1,).
    """
    n = c.shape[0]
    S1 = np.zeros((n + 1, 3))
    S2 = np.zeros((n + 1, 6))
    for j in range(n):
        x, y, z = c[j, 0], c[j, 1], c[j, 2]
        S1[j + 1, 0] = S1[j, 0] + x
        S1[j + 1, 1] = S1[j, 1] + y
        S1[j + 1, 2] = S1[j, 2] + z
        S2[j + 1, 0] = S2[j, 0] + x * x
        S2[j + 1, 1] = S2[j, 1] + x * y
        S2[j + 1, 2] = S2[j, 2] + x * z
        S2[j + 1, 3] = S2[j, 3] + y * y
        S2[j + 1, 4] = S2[j, 4] + y * z
        S2[j + 1, 5] = S2[j, 5] + z * z
    m = n + L + 1
    need = float(max(3, (W - L + 1) // 2))
    wr = np.zeros((3, 3, 3))  # Jacobi scratch and warm-start flag (work[2, 0, 0]) per sequence
    wj = np.zeros((3, 3, 3))
    wl = np.zeros((3, 3, 3))
    right = np.empty((m, 4))
    joint = np.empty((m, 4))
    left0 = np.empty((max(W, 0), 4))  # left windows that start before chord 0
    for i in range(m):
        _window(S1, S2, min(i, n), min(i + W - L + 1, n), need, wr, right, i)
        _window(S1, S2, min(max(i - W, 0), n), min(i + W - L + 1, n), need, wj, joint, i)
    for i in range(min(W, m)):
        _window(S1, S2, 0, min(max(i - L + 1, 0), n), need, wl, left0, i)
    score = np.zeros(m)
    gain = np.zeros(m)
    for i in range(m):
        lf = left0[i] if i < W else right[i - W]  # the same window, the same sums
        rt = right[i]
        d = lf[0] * rt[0] + lf[1] * rt[1] + lf[2] * rt[2]
        if not np.isnan(d):
            score[i] = np.arccos(min(max(d, -1.0), 1.0)) * _DEG
        gv = joint[i, 3] - lf[3] - rt[3]
        if not np.isnan(gv):
            gain[i] = gv
    return score, gain


# ---------------------------------------------------------------- helix fits


@numba.njit(cache=True)
def _chord_moments(t, pos, lag):
    """Mean and biased covariance (np.cov(c.T, bias=True)) of the lag chords."""
    n = t.shape[0] - lag
    mean = np.zeros(3)
    cs = np.empty((n, 3))
    for j in range(n):
        dtj = t[j + lag] - t[j]
        for k in range(3):
            cs[j, k] = (pos[j + lag, k] - pos[j, k]) / dtj
            mean[k] += cs[j, k]
    for k in range(3):
        mean[k] /= n
    cov = np.zeros((3, 3))
    for j in range(n):
        x0 = cs[j, 0] - mean[0]
        x1 = cs[j, 1] - mean[1]
        x2 = cs[j, 2] - mean[2]
        cov[0, 0] += x0 * x0
        cov[0, 1] += x0 * x1
        cov[0, 2] += x0 * x2
        cov[1, 1] += x1 * x1
        cov[1, 2] += x1 * x2
        cov[2, 2] += x2 * x2
    f = 1.0 / n
    for i in range(3):
        for j in range(i, 3):
            cov[i, j] *= f
            cov[j, i] = cov[i, j]
    return mean, cov


@numba.njit(cache=True)
def _oriented_axis(mean, cov, work):
    _lam, a0, a1, a2 = eig3_min(cov[0, 0], cov[0, 1], cov[0, 2], cov[1, 1], cov[1, 2], cov[2, 2], work)
    if a0 * mean[0] + a1 * mean[1] + a2 * mean[2] < 0.0:
        a0, a1, a2 = -a0, -a1, -a2
    return np.array([a0, a1, a2])


@numba.njit(cache=True)
def _frame(a):
    """A unit u normal to the unit axis a, and w = a x u (right-handed u, w, a)."""
    k = 0
    if abs(a[1]) < abs(a[k]):
        k = 1
    if abs(a[2]) < abs(a[k]):
        k = 2
    e = np.zeros(3)
    e[k] = 1.0
    d = a[k]
    u = e - d * a
    u /= np.sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2])
    w = np.array([a[1] * u[2] - a[2] * u[1], a[2] * u[0] - a[0] * u[2], a[0] * u[1] - a[1] * u[0]])
    return u, w


@numba.njit(cache=True)
def _frame_into(a, u, w):
    """:func:`_frame` into u, w (no allocation)."""
    k = 0
    if abs(a[1]) < abs(a[k]):
        k = 1
    if abs(a[2]) < abs(a[k]):
        k = 2
    d = a[k]
    for i in range(3):
        u[i] = (1.0 if i == k else 0.0) - d * a[i]
    nrm = np.sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2])
    for i in range(3):
        u[i] /= nrm
    w[0] = a[1] * u[2] - a[2] * u[1]
    w[1] = a[2] * u[0] - a[0] * u[2]
    w[2] = a[0] * u[1] - a[1] * u[0]


@numba.njit(cache=True)
def _line_fit(t, y):
    """Slope and intercept of the least-squares line y = s t + b (np.polyfit(t, y, 1))."""
    n = t.shape[0]
    tm = 0.0
    ym = 0.0
    for j in range(n):
        tm += t[j]
        ym += y[j]
    tm /= n
    ym /= n
    stt = 0.0
    sty = 0.0
    for j in range(n):
        stt += (t[j] - tm) * (t[j] - tm)
        sty += (t[j] - tm) * (y[j] - ym)
    s = sty / stt
    return s, ym - s * tm


@numba.njit(cache=True)
def _min_norm_2x2(a, b, c, y0, y1):
    """Minimum-norm least-squares solution of the singular symmetric system
    [[a, b], [b, c]] x = (y0, y1): the pseudo-inverse, 1 / lambda on the one nonzero
    eigenvalue lambda = a + c (the other is 0), zero for the zero matrix."""
    lam = a + c
    if lam <= 0.0:
        return 0.0, 0.0
    if a >= c:  # the eigenvector of lambda: (a, b) or (b, c), whichever is longer
        vx, vy = a, b
    else:
        vx, vy = b, c
    nrm = np.sqrt(vx * vx + vy * vy)
    vx /= nrm
    vy /= nrm
    k = (vx * y0 + vy * y1) / lam
    return k * vx, k * vy


@numba.njit(cache=True)
def _algebraic(t, pos, a, u, w):
    """The reference's _algebraic in the frame (u, w, a): Kasa circle fit in the plane
    normal to a, unwrapped phase and axial line fits. Returns radius, centre (3,),
    phi0, omega, v_par."""
    n = t.shape[0]
    mean = np.zeros(3)
    for j in range(n):
        for k in range(3):
            mean[k] += pos[j, k]
    for k in range(3):
        mean[k] /= n
    p = np.empty(n)
    q = np.empty(n)
    z = np.empty(n)
    for j in range(n):
        r0 = pos[j, 0] - mean[0]
        r1 = pos[j, 1] - mean[1]
        r2 = pos[j, 2] - mean[2]
        p[j] = r0 * u[0] + r1 * u[1] + r2 * u[2]
        q[j] = r0 * w[0] + r1 * w[1] + r2 * w[2]
        z[j] = r0 * a[0] + r1 * a[1] + r2 * a[2]
    # Kasa: least squares of 2 p cp + 2 q cq + k = p^2 + q^2 (k eliminated with the means)
    pm = 0.0
    qm = 0.0
    sm = 0.0
    for j in range(n):
        pm += p[j]
        qm += q[j]
        sm += p[j] * p[j] + q[j] * q[j]
    pm /= n
    qm /= n
    sm /= n
    spp = 0.0
    spq = 0.0
    sqq = 0.0
    sps = 0.0
    sqs = 0.0
    for j in range(n):
        dp = p[j] - pm
        dq = q[j] - qm
        ds = p[j] * p[j] + q[j] * q[j] - sm
        spp += dp * dp
        spq += dp * dq
        sqq += dq * dq
        sps += dp * ds
        sqs += dq * ds
    det = spp * sqq - spq * spq
    if det != 0.0:
        cp = 0.5 * (sqq * sps - spq * sqs) / det
        cq = 0.5 * (spp * sqs - spq * sps) / det
    else:  # points on a line (or one point) in the plane: the minimum-norm solution, as lstsq gives one
        cp, cq = _min_norm_2x2(spp, spq, sqq, 0.5 * sps, 0.5 * sqs)
    kk = sm - 2.0 * cp * pm - 2.0 * cq * qm
    radius = np.sqrt(max(kk + cp * cp + cq * cq, 0.0))
    # unwrapped polar angle about the centre (np.unwrap, discont = pi)
    phi = np.empty(n)
    prev = np.arctan2(q[0] - cq, p[0] - cp)
    phi[0] = prev
    corr = 0.0
    for j in range(1, n):
        cur = np.arctan2(q[j] - cq, p[j] - cp)
        dd = cur - prev
        if abs(dd) >= np.pi:  # (np.unwrap corrects only these)
            ddmod = np.mod(dd + np.pi, 2.0 * np.pi) - np.pi
            if ddmod == -np.pi and dd > 0.0:
                ddmod = np.pi
            corr += ddmod - dd
        phi[j] = cur + corr
        prev = cur
    omega, phi0 = _line_fit(t, phi)
    v_par, z0 = _line_fit(t, z)
    centre = mean + cp * u + cq * w + z0 * a
    return radius, centre, phi0, omega, v_par


# ------------------------------------------------- variable projection (the fit's core)


@numba.njit(cache=True)
def _trig(tc, om, dt_reg, cs):
    """cs[j] = (cos omega t_j, sin omega t_j): on a regular grid (``dt_reg`` > 0) advanced by
    the rotation of one step between exact values every 32 points (rounding below 1e-14);
    else exact at every point."""
    n = tc.shape[0]
    if dt_reg == 0.0:
        for j in range(n):
            cs[0, j] = np.cos(om * tc[j])
            cs[1, j] = np.sin(om * tc[j])
        return
    cd = np.cos(om * dt_reg)
    sd = np.sin(om * dt_reg)
    C = 1.0
    S = 0.0
    for j in range(n):
        if (j & 31) == 0:
            C = np.cos(om * tc[j])
            S = np.sin(om * tc[j])
        else:
            C, S = C * cd - S * sd, S * cd + C * sd
        cs[0, j] = C
        cs[1, j] = S


@numba.njit(cache=True, fastmath={"reassoc", "contract"})
def _moment_sums(tc, XT, cs, order, s, P):
    """The sums of :func:`_vp_sums` from the cosines and sines cs (2, n) and the positions XT
    (3, n); reassociated (SIMD) sums: they differ from sequential ones by rounding."""
    n = tc.shape[0]
    for k in range(order + 1):
        a0 = a1 = 0.0
        p0 = p1 = p2 = q0 = q1 = q2 = 0.0
        for j in range(n):
            tk = 1.0
            if k == 1:
                tk = tc[j]
            elif k == 2:
                tk = tc[j] * tc[j]
            C = tk * cs[0, j]
            S = tk * cs[1, j]
            a0 += C
            a1 += S
            p0 += XT[0, j] * C
            p1 += XT[1, j] * C
            p2 += XT[2, j] * C
            q0 += XT[0, j] * S
            q1 += XT[1, j] * S
            q2 += XT[2, j] * S
        s[k, 0] = a0
        s[k, 1] = a1
        P[k, 0, 0], P[k, 0, 1], P[k, 0, 2] = p0, p1, p2
        P[k, 1, 0], P[k, 1, 1], P[k, 1, 2] = q0, q1, q2


@numba.njit(cache=True)
def _vp_sums(tc, XT, om, dt_reg, order, s, P, cs):
    """The omega-dependent sums of the projected cost: s[k] = (sum t^k cos omega t,
    sum t^k sin omega t) and P[k] = (sum t^k X cos omega t, sum t^k X sin omega t) for
    k = 0 .. order (s: (3, 2), P: (3, 2, 3)); XT (3, n) the positions X transposed; cs (2, n)
    scratch.
    cos, sin by :func:`_trig`."""
    _trig(tc, om, dt_reg, cs)
    _moment_sums(tc, XT, cs, order, s, P)


@numba.njit(cache=True)
def _dot(x, y):
    return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]


@numba.njit(cache=True)
def _triple(a, x, y):
    """a . (x cross y)."""
    return a[0] * (x[1] * y[2] - x[2] * y[1]) + a[1] * (x[2] * y[0] - x[0] * y[2]) + a[2] * (x[0] * y[1] - x[1] * y[0])


@numba.njit(cache=True)
def _vp_cost(n, Sxx, mt, Stt, a, u, w, s, P, want, g, H):
    """The projected cost F(a, omega) = Sxx - (a.m_t)^2 / S_tt - kappa Gamma (module
    docstring) from the sums of :func:`_vp_sums`; ``want`` 2 (sums to order 2): its gradient
    g (3,) and Hessian H (3, 3) in the local parameters (e1, e2, omega), the axis rotated by
    e1 u + e2 w; 1 (sums to order 1): g[2] = dF/domega only; 0: F only.
    Returns inf where n^2 - |E|^2 <= 1e-12 n^2 (omega ~ 0: no circle)."""
    Ec, Es = s[0, 0], s[0, 1]
    D = n * n - Ec * Ec - Es * Es
    if not D > 1e-12 * n * n:
        return np.inf
    kap = n / D
    Pc, Ps = P[0, 0], P[0, 1]
    am = _dot(a, mt)
    aP = _dot(a, Pc)
    aS = _dot(a, Ps)
    h0 = _triple(a, Pc, Ps)
    Gam = _dot(Pc, Pc) + _dot(Ps, Ps) - aP * aP - aS * aS + 2.0 * h0
    F = Sxx - am * am / Stt - kap * Gam
    if not want:
        return F
    # omega derivatives of the sums: Pc' = -P1s, Ps' = P1c, Pc'' = -P2c, Ps'' = -P2s (E alike)
    Ec1, Es1 = -s[1, 1], s[1, 0]
    D1 = -2.0 * (Ec * Ec1 + Es * Es1)
    k1 = -n * D1 / (D * D)
    Pc1 = -P[1, 1]
    Ps1 = P[1, 0]
    aP1 = _dot(a, Pc1)
    aS1 = _dot(a, Ps1)
    h1 = _triple(a, Pc1, Ps) + _triple(a, Pc, Ps1)
    G1 = 2.0 * (_dot(Pc, Pc1) - aP * aP1 + _dot(Ps, Ps1) - aS * aS1 + h1)
    g[2] = -k1 * Gam - kap * G1
    if want == 1:  # dF/domega only (the sums to order 1)
        return F
    Ec2, Es2 = -s[2, 0], -s[2, 1]
    D2 = -2.0 * (Ec1 * Ec1 + Es1 * Es1 + Ec * Ec2 + Es * Es2)
    k2 = -n * D2 / (D * D) + 2.0 * n * D1 * D1 / (D * D * D)
    Pc2 = -P[2, 0]
    Ps2 = -P[2, 1]
    aP2 = _dot(a, Pc2)
    aS2 = _dot(a, Ps2)
    h2 = _triple(a, Pc2, Ps) + 2.0 * _triple(a, Pc1, Ps1) + _triple(a, Pc, Ps2)
    G2 = 2.0 * (
        _dot(Pc1, Pc1)
        - aP1 * aP1
        + _dot(Pc, Pc2)
        - aP * aP2
        + _dot(Ps1, Ps1)
        - aS1 * aS1
        + _dot(Ps, Ps2)
        - aS * aS2
        + h2
    )
    # the axis: gradient ga and Hessian Ha of F in the ambient a (fixed omega); the local
    # directions d1 = -w (rotation about u), d2 = u (about w); second order of the rotation
    # -|e|^2 a / 2
    mu_ = -_dot(w, mt)
    mw_ = _dot(u, mt)
    Pu = -_dot(w, Pc)
    Pw = _dot(u, Pc)
    Su = -_dot(w, Ps)
    Sw = _dot(u, Ps)
    # h0 = a.(Pc x Ps): gradient Pc x Ps, its components along d1, d2
    x0 = Pc[1] * Ps[2] - Pc[2] * Ps[1]
    x1 = Pc[2] * Ps[0] - Pc[0] * Ps[2]
    x2 = Pc[0] * Ps[1] - Pc[1] * Ps[0]
    hu = -(w[0] * x0 + w[1] * x1 + w[2] * x2)
    hw = u[0] * x0 + u[1] * x1 + u[2] * x2
    ga_a = -2.0 * am * am / Stt + 2.0 * kap * (aP * aP + aS * aS - h0)
    g[0] = -2.0 * am * mu_ / Stt + 2.0 * kap * (aP * Pu + aS * Su - hu)
    g[1] = -2.0 * am * mw_ / Stt + 2.0 * kap * (aP * Pw + aS * Sw - hw)
    H[0, 0] = -2.0 * mu_ * mu_ / Stt + 2.0 * kap * (Pu * Pu + Su * Su) - ga_a
    H[1, 1] = -2.0 * mw_ * mw_ / Stt + 2.0 * kap * (Pw * Pw + Sw * Sw) - ga_a
    H[0, 1] = -2.0 * mu_ * mw_ / Stt + 2.0 * kap * (Pu * Pw + Su * Sw)
    H[1, 0] = H[0, 1]
    # mixed: d/domega of ga . d_k
    P1u = -_dot(w, Pc1)
    P1w = _dot(u, Pc1)
    S1u = -_dot(w, Ps1)
    S1w = _dot(u, Ps1)
    y0 = Pc1[1] * Ps[2] - Pc1[2] * Ps[1] + Pc[1] * Ps1[2] - Pc[2] * Ps1[1]
    y1 = Pc1[2] * Ps[0] - Pc1[0] * Ps[2] + Pc[2] * Ps1[0] - Pc[0] * Ps1[2]
    y2 = Pc1[0] * Ps[1] - Pc1[1] * Ps[0] + Pc[0] * Ps1[1] - Pc[1] * Ps1[0]
    h1u = -(w[0] * y0 + w[1] * y1 + w[2] * y2)
    h1w = u[0] * y0 + u[1] * y1 + u[2] * y2
    H[0, 2] = 2.0 * k1 * (aP * Pu + aS * Su - hu) + 2.0 * kap * (aP1 * Pu + aP * P1u + aS1 * Su + aS * S1u - h1u)
    H[1, 2] = 2.0 * k1 * (aP * Pw + aS * Sw - hw) + 2.0 * kap * (aP1 * Pw + aP * P1w + aS1 * Sw + aS * S1w - h1w)
    H[2, 0] = H[0, 2]
    H[2, 1] = H[1, 2]
    H[2, 2] = -k2 * Gam - 2.0 * k1 * G1 - kap * G2
    return F


@numba.njit(cache=True)
def _vp_linear(tc, X, XT, cs, u, w, a, om, dt_reg, mt, Stt):
    """The linear parameters at (a, omega) in closed form and the residual sum of squares
    by a direct pass (no cancellation: exact helices give rms at rounding).
    Returns (cost, v, R)."""
    n = float(tc.shape[0])
    s = np.empty((3, 2))
    P = np.empty((3, 2, 3))
    _vp_sums(tc, XT, om, dt_reg, 0, s, P, cs)
    Ec, Es = s[0, 0], s[0, 1]
    D = n * n - Ec * Ec - Es * Es
    Pc, Ps = P[0, 0], P[0, 1]
    Zr = _dot(u, Pc) + _dot(w, Ps)
    Zi = _dot(w, Pc) - _dot(u, Ps)
    A = n * Zr / D
    B = n * Zi / D
    cu = -(Ec * Zr - Es * Zi) / D
    cw = -(Ec * Zi + Es * Zr) / D
    v = _dot(a, mt) / Stt
    cost = 0.0
    for j in range(tc.shape[0]):  # cs: cos, sin at omega (from _vp_sums)
        t = tc[j]
        C = cs[0, j]
        S = cs[1, j]
        x0, x1, x2 = X[j, 0], X[j, 1], X[j, 2]
        eu = cu + A * C - B * S - (x0 * u[0] + x1 * u[1] + x2 * u[2])
        ew = cw + A * S + B * C - (x0 * w[0] + x1 * w[1] + x2 * w[2])
        ea = v * t - (x0 * a[0] + x1 * a[1] + x2 * a[2])
        cost += eu * eu + ew * ew + ea * ea
    return cost, v, np.sqrt(A * A + B * B)


@numba.njit(cache=True)
def _sphere_min(M00, M01, M02, M11, M12, M22, b, work, a):
    """a = argmin over unit vectors of a^T M a - 2 b.a (M symmetric 3x3), the global minimum
    (into a (3,)): a = (M - lambda I)^-1 b with lambda below M's least eigenvalue m0 and
    |a| = 1. In M's eigenbasis (eigenvalues m_i, b's components beta_i) x = m0 - lambda is the
    root of psi(x) = 1 / |a(x)| - 1, |a(x)|^2 = sum beta_i^2 / (m_i - m0 + x)^2, increasing
    and concave in x: Newton from x = |beta_0| (psi <= 0 there) rises to it monotonically.
    The hard case (beta_0 = 0 and |a(0)| < 1): a = a(0) + tau v_0, tau >= 0 with |a| = 1.
    The eigen-decomposition: :func:`eig3_min`'s Jacobi rotations (work (3, 3, 3); from the
    eigenvectors of the previous call where work[2, 2, 0] == 1: a nearby omega's matrix)."""
    eig3_min(M00, M01, M02, M11, M12, M22, work, work[2, 2, 0] == 1.0)
    work[2, 2, 0] = 1.0
    A = work[0]
    V = work[1]
    i0, i1, i2 = 0, 1, 2  # ascending order of the eigenvalues
    if A[i1, i1] < A[i0, i0]:
        i0, i1 = i1, i0
    if A[i2, i2] < A[i1, i1]:
        i1, i2 = i2, i1
    if A[i1, i1] < A[i0, i0]:
        i0, i1 = i1, i0
    m0 = A[i0, i0]
    d1 = A[i1, i1] - m0
    d2 = A[i2, i2] - m0
    be0 = V[0, i0] * b[0] + V[1, i0] * b[1] + V[2, i0] * b[2]
    be1 = V[0, i1] * b[0] + V[1, i1] * b[1] + V[2, i1] * b[2]
    be2 = V[0, i2] * b[0] + V[1, i2] * b[1] + V[2, i2] * b[2]
    x = abs(be0)
    y1 = y2 = 0.0
    if x == 0.0:
        y1 = be1 / d1 if d1 > 0.0 else 0.0
        y2 = be2 / d2 if d2 > 0.0 else 0.0
    if x == 0.0 and not (be1 == 0.0 and be2 == 0.0) and y1 * y1 + y2 * y2 < 1.0:  # hard case
        tau = np.sqrt(1.0 - y1 * y1 - y2 * y2)
        for k in range(3):
            a[k] = tau * V[k, i0] + y1 * V[k, i1] + y2 * V[k, i2]
        return
    if x == 0.0 and be1 == 0.0 and be2 == 0.0:  # b = 0: the least eigenvector
        for k in range(3):
            a[k] = V[k, i0]
        return
    for _it in range(100):
        r0 = be0 / x
        r1 = be1 / (d1 + x)
        r2 = be2 / (d2 + x)
        q = r0 * r0 + r1 * r1 + r2 * r2
        nrm = np.sqrt(q)
        dq = -2.0 * (r0 * r0 / x + r1 * r1 / (d1 + x) + r2 * r2 / (d2 + x))  # d|a|^2 / dx
        psi = 1.0 / nrm - 1.0
        dpsi = -0.5 * dq / (q * nrm)
        step = -psi / dpsi
        if not step > 0.0:
            break
        x += step
        if step <= 4.4e-16 * x:
            break
    r0 = be0 / x
    r1 = be1 / (d1 + x)
    r2 = be2 / (d2 + x)
    nrm = np.sqrt(r0 * r0 + r1 * r1 + r2 * r2)
    for k in range(3):
        a[k] = (r0 * V[k, i0] + r1 * V[k, i1] + r2 * V[k, i2]) / nrm


@numba.njit(cache=True)
def _profile(tc, XT, cs, om, dt_reg, Sxx, mt, Stt, s, P, a, u, w, g, H, work, order):
    """The profile f(omega) = min over unit axes a of the projected cost F(a, omega): the
    axis a (the global minimum, :func:`_sphere_min`) with its frame (u, w) into a, u, w,
    and f, f' (envelope: dF/domega at a; ``order`` >= 1) and f'' (the Schur complement of the
    axis block of F's Hessian; ``order`` 2). Returns (f, f', f''), 0 for those not asked for;
    inf where omega ~ 0."""
    n = float(tc.shape[0])
    _vp_sums(tc, XT, om, dt_reg, order, s, P, cs)
    Ec, Es = s[0, 0], s[0, 1]
    Dn = n * n - Ec * Ec - Es * Es
    if not Dn > 1e-12 * n * n:
        return np.inf, 0.0, 0.0
    kap = n / Dn
    Pc, Ps = P[0, 0], P[0, 1]
    # F = Sxx - kappa (|Pc|^2 + |Ps|^2) + a^T M a - 2 b.a with
    # M = kappa (Pc Pc^T + Ps Ps^T) - m_t m_t^T / S_tt and b = kappa Pc x Ps
    M00 = kap * (Pc[0] * Pc[0] + Ps[0] * Ps[0]) - mt[0] * mt[0] / Stt
    M01 = kap * (Pc[0] * Pc[1] + Ps[0] * Ps[1]) - mt[0] * mt[1] / Stt
    M02 = kap * (Pc[0] * Pc[2] + Ps[0] * Ps[2]) - mt[0] * mt[2] / Stt
    M11 = kap * (Pc[1] * Pc[1] + Ps[1] * Ps[1]) - mt[1] * mt[1] / Stt
    M12 = kap * (Pc[1] * Pc[2] + Ps[1] * Ps[2]) - mt[1] * mt[2] / Stt
    M22 = kap * (Pc[2] * Pc[2] + Ps[2] * Ps[2]) - mt[2] * mt[2] / Stt
    b = work[2, 0]
    b[0] = kap * (Pc[1] * Ps[2] - Pc[2] * Ps[1])
    b[1] = kap * (Pc[2] * Ps[0] - Pc[0] * Ps[2])
    b[2] = kap * (Pc[0] * Ps[1] - Pc[1] * Ps[0])
    _sphere_min(M00, M01, M02, M11, M12, M22, b, work, a)
    _frame_into(a, u, w)
    F = _vp_cost(n, Sxx, mt, Stt, a, u, w, s, P, order, g, H)
    if order < 2:
        return F, g[2] if order == 1 else 0.0, 0.0
    det = H[0, 0] * H[1, 1] - H[0, 1] * H[0, 1]
    f2 = H[2, 2]
    if det > 0.0:
        f2 -= (H[1, 1] * H[0, 2] * H[0, 2] - 2.0 * H[0, 1] * H[0, 2] * H[1, 2] + H[0, 0] * H[1, 2] * H[1, 2]) / det
    return F, g[2], f2


@numba.njit(cache=True)
def _descend(tc, XT, cs, om0, dt_reg, dt_med, Sxx, mt, Stt, a, u, w, maxev):
    """The local minimum of the profile f(omega) (even in omega; searched on omega > 0)
    downhill from |omega0|: march in steps of MARCH pi / max|t| (a tenth of the spacing of
    the profile's side lobes; f and f' there) until f rises or f' changes sign, then the
    root of f' in that bracket: a secant step, then Newton's method (f'') kept inside the
    bracket of f''s sign change (bisection where a step leaves it). a, u, w: the axis and
    frame at the result. Returns (f, omega, evaluations)."""
    s = np.empty((3, 2))
    P = np.empty((3, 2, 3))
    g = np.empty(3)
    H = np.empty((3, 3))
    work = np.zeros((3, 3, 3))
    half = max(abs(tc[0]), abs(tc[tc.shape[0] - 1]))
    delta = MARCH * np.pi / half
    om_max = np.pi / dt_med if dt_med > 0.0 else np.inf  # (Nyquist)
    cur = max(abs(om0), delta)
    fcur, dcur, _c = _profile(tc, XT, cs, cur, dt_reg, Sxx, mt, Stt, s, P, a, u, w, g, H, work, 1)
    nfev = 1
    last = cur  # where a, u, w were last evaluated
    step = -delta if dcur > 0.0 else delta  # downhill
    lo = hi = cur
    dlo = dhi = 0.0
    while nfev < maxev:
        nxt = cur + step
        if not (nxt > 0.5 * delta and nxt < om_max):
            break
        fn, dn, _c = _profile(tc, XT, cs, nxt, dt_reg, Sxx, mt, Stt, s, P, a, u, w, g, H, work, 1)
        nfev += 1
        last = nxt
        if fn >= fcur or dn * step > 0.0:  # f rose, or f' changed sign: a bracket
            if step > 0.0:
                lo, dlo, hi, dhi = cur, dcur, nxt, dn
            else:
                lo, dlo, hi, dhi = nxt, dn, cur, dcur
            break
        cur, fcur, dcur = nxt, fn, dn
    x = cur
    fx = fcur
    if lo < hi and dlo < 0.0 and dhi > 0.0:  # the root of f' inside the bracket
        xn = lo - dlo * (hi - lo) / (dhi - dlo)  # secant
        if not (xn > lo and xn < hi):
            xn = 0.5 * (lo + hi)
        while nfev < maxev:
            x = xn
            fx, dx, cx = _profile(tc, XT, cs, x, dt_reg, Sxx, mt, Stt, s, P, a, u, w, g, H, work, 2)
            nfev += 1
            last = x
            if dx == 0.0 or hi - lo <= NEWTON_RTOL * hi:
                break
            if dx < 0.0:
                lo = x
            else:
                hi = x
            xn = x - dx / cx if cx > 0.0 else 0.5 * (lo + hi)
            if not (xn > lo and xn < hi):
                xn = 0.5 * (lo + hi)
            if abs(xn - x) <= NEWTON_RTOL * x:
                break
    if last != x:
        fx, _d, _c = _profile(tc, XT, cs, x, dt_reg, Sxx, mt, Stt, s, P, a, u, w, g, H, work, 0)
        nfev += 1
    return fx, x, nfev


@numba.njit(cache=True)
def _search(tc, XT, cs, om0, dt_reg, dt_med, Sxx, mt, Stt, a, u, w, maxev):
    """:func:`_descend` from |omega0|, then from the profile's value one side-lobe spacing
    (pi / max|t|) above and below the minimum found, where that is lower (at most
    MAX_HOPS times). a, u, w: the axis and frame at the result. Returns (f, omega,
    evaluations)."""
    s = np.empty((3, 2))
    P = np.empty((3, 2, 3))
    g = np.empty(3)
    H = np.empty((3, 3))
    work = np.zeros((3, 3, 3))
    ab = np.empty(3)
    ub = np.empty(3)
    wb = np.empty(3)
    half = max(abs(tc[0]), abs(tc[tc.shape[0] - 1]))
    lobe = np.pi / half
    om_max = np.pi / dt_med if dt_med > 0.0 else np.inf
    f, om, nfev = _descend(tc, XT, cs, om0, dt_reg, dt_med, Sxx, mt, Stt, a, u, w, maxev)
    for _hop in range(MAX_HOPS):
        best = f
        start = 0.0
        for sgn in (1.0, -1.0):
            y = om + sgn * lobe
            if not (y > 0.5 * MARCH * lobe and y < om_max):
                continue
            fy, _d, _c = _profile(tc, XT, cs, y, dt_reg, Sxx, mt, Stt, s, P, ab, ub, wb, g, H, work, 0)
            nfev += 1
            if fy < best:
                best = fy
                start = y
        if start == 0.0:
            break
        f, om, ne = _descend(tc, XT, cs, start, dt_reg, dt_med, Sxx, mt, Stt, a, u, w, maxev)
        nfev += ne
    return f, om, nfev


@numba.njit(cache=True)
def _refine_vp(t, pos, axis, dt_med, out):
    """The reference's _refine: the projected cost minimised over (axis, omega) from the
    algebraic start (:func:`_varpro`), the linear parameters in closed form; the HelixFit
    fields into out (15,). Returns the number of cost evaluations."""
    n = t.shape[0]
    tm = 0.0
    for j in range(n):
        tm += t[j]
    tm /= n
    tc = t - tm
    u0, w0 = _frame(axis)
    om = _algebraic(tc, pos, axis, u0, w0)[3]
    pm = np.zeros(3)
    for j in range(n):
        for k in range(3):
            pm[k] += pos[j, k]
    pm /= n
    X = pos - pm
    Sxx = 0.0
    Stt = 0.0
    mt = np.zeros(3)
    for j in range(n):
        Stt += tc[j] * tc[j]
        for k in range(3):
            Sxx += X[j, k] * X[j, k]
            mt[k] += tc[j] * X[j, k]
    dt_reg = dt_med  # a regular grid (to 1e-11 of the step)?
    for j in range(n - 1):
        if not abs((t[j + 1] - t[j]) - dt_reg) <= 1e-11 * dt_reg:
            dt_reg = 0.0
            break
    a = np.empty(3)
    u = np.empty(3)
    w = np.empty(3)
    XT = np.ascontiguousarray(X.T)
    cs = np.empty((2, n))
    _f, om, nfev = _search(tc, XT, cs, om, dt_reg, dt_med, Sxx, mt, Stt, a, u, w, VP_MAXEV)
    cost, v, R = _vp_linear(tc, X, XT, cs, u, w, a, om, dt_reg, mt, Stt)
    if v < 0.0:  # travel opposite to the chord-oriented axis: only for near-circles
        a = -a
        v = -v
        om = -om
    W = abs(om)
    out[0], out[1], out[2] = a[0], a[1], a[2]
    out[3] = R
    out[4] = 2.0 * np.pi * v / W if W else np.inf
    out[5] = W
    out[6] = W / (2.0 * np.pi)
    is_circle = v <= 1e-9 * R * W
    out[7] = 0.0 if is_circle else np.sign(om)
    out[8] = v
    out[9] = np.hypot(v, R * W)
    out[10] = W * (t[n - 1] - t[0]) / (2.0 * np.pi)
    out[11] = np.sqrt(cost / n)
    out[12] = t[0]
    out[13] = t[n - 1]
    out[14] = n
    return nfev


@numba.njit(cache=True)
def fit_one(t, pos, out, work):
    """:func:`.helix.fit_helix` of one segment (N >= 4), fields into out (15,).
    Returns the number of profile evaluations of the variable-projection search (0: straight or at
    rest)."""
    n = t.shape[0]
    mean, cov = _chord_moments(t, pos, 1)
    tr = cov[0, 0] + cov[1, 1] + cov[2, 2]
    m2 = mean[0] * mean[0] + mean[1] * mean[1] + mean[2] * mean[2]
    scale = max(m2, tr, 1e-300)
    if tr <= STRAIGHT_RTOL * scale:  # a straight segment
        mn = np.sqrt(m2)
        out[3] = 0.0
        out[4] = np.inf
        out[5] = 0.0
        out[6] = 0.0
        out[7] = 0.0
        out[10] = 0.0
        out[12] = t[0]
        out[13] = t[n - 1]
        out[14] = n
        if not mn > 0.0:  # at rest: no axis
            out[0] = out[1] = out[2] = np.nan
            out[8] = out[9] = out[11] = 0.0
            return 0
        ax = mean / mn
        z = np.empty(n)
        ss = 0.0
        for j in range(n):
            r0 = pos[j, 0] - pos[0, 0]
            r1 = pos[j, 1] - pos[0, 1]
            r2 = pos[j, 2] - pos[0, 2]
            z[j] = r0 * ax[0] + r1 * ax[1] + r2 * ax[2]
            e0 = r0 - z[j] * ax[0]
            e1 = r1 - z[j] * ax[1]
            e2 = r2 - z[j] * ax[2]
            ss += e0 * e0 + e1 * e1 + e2 * e2
        v_par = _line_fit(t, z)[0]
        out[0], out[1], out[2] = ax[0], ax[1], ax[2]
        out[8] = v_par
        out[9] = abs(v_par)
        out[11] = np.sqrt(ss / n)
        return 0
    axis = _oriented_axis(mean, cov, work)
    u, w = _frame(axis)
    omega0 = _algebraic(t, pos, axis, u, w)[3]
    dts = np.empty(n - 1)
    for j in range(n - 1):
        dts[j] = t[j + 1] - t[j]
    dt = np.median(dts)
    lag = np.rint(np.pi / 2.0 / max(abs(omega0) * dt, 1e-12))
    lag = int(min(max(lag, 1.0), float((n - 1) // 3)))
    if lag > 1:  # quarter-turn chords: the same axial component, less noise
        mean, cov = _chord_moments(t, pos, lag)
        axis = _oriented_axis(mean, cov, work)
    return _refine_vp(t, pos, axis, dt, out)


@numba.njit(cache=True)
def fit_segments_counted(t, pos, starts, stops):
    """:func:`.helix.fit_helix` of the segments t[starts[k]:stops[k]] (each >= 4 points).

    Returns (K, 15) float64 rows of :data:`.helix_constants.FIT_FIELDS` and (K,) numbers of
    function evaluations of the profile search (0 for straight and resting segments)."""
    K = starts.shape[0]
    out = np.empty((K, _NFIT))
    iters = np.zeros(K, dtype=np.int64)
    work = np.empty((2, 3, 3))
    for k in range(K):
        a, b = starts[k], stops[k]
        iters[k] = fit_one(t[a:b], pos[a:b], out[k], work)
    return out, iters


def fit_segments(T, POS, starts, stops):
    """The engine's step: :func:`.helix.fit_helix` of the segments T[starts[k]:stops[k]],
    POS[starts[k]:stops[k]] (each >= 4 points; float64 T (N,), POS (N, 3), int64 starts,
    stops), in one compiled call. Returns (K, 15) float64 rows of
    :data:`.helix_constants.FIT_FIELDS` (:func:`fit_segments_counted` without the counts)."""
    return fit_segments_counted(T, POS, starts, stops)[0]


# ------------------------------------------------------------ segmentation of one piece


@numba.njit(cache=True)
def _local_maxima(x):
    """scipy.signal._peak_finding_utils._local_maxima_1d: indices of the local maxima of x
    (the middle of a plateau, rounded down)."""
    n = x.shape[0]
    out = np.empty(max(n // 2, 1), dtype=np.int64)
    m = 0
    i = 1
    i_max = n - 1
    while i < i_max:
        if x[i - 1] < x[i]:
            i_ahead = i + 1
            while i_ahead < i_max and x[i_ahead] == x[i]:
                i_ahead += 1
            if x[i_ahead] < x[i]:
                out[m] = (i + i_ahead - 1) // 2
                m += 1
                i = i_ahead
        i += 1
    return out[:m]


@numba.njit(cache=True)
def find_peaks_distance(x, distance):
    """``scipy.signal.find_peaks(x, distance=distance)[0]``: the local maxima, then, highest
    first, every lower one closer than ``distance`` samples removed (scipy's
    _select_by_peak_distance; ties in height in the order of a stable sort)."""
    peaks = _local_maxima(x)
    k = peaks.shape[0]
    d = np.ceil(distance)
    keep = np.ones(k, dtype=np.bool_)
    order = np.argsort(x[peaks], kind="mergesort")
    for i in range(k - 1, -1, -1):
        j = order[i]
        if not keep[j]:
            continue
        q = j - 1
        while q >= 0 and peaks[j] - peaks[q] < d:
            keep[q] = False
            q -= 1
        q = j + 1
        while q < k and peaks[q] - peaks[j] < d:
            keep[q] = False
            q += 1
    return peaks[keep]


@numba.njit(cache=True)
def _chords(t, pos, idx, lag, out):
    """(pos[idx[j + lag]] - pos[idx[j]]) / (t[j + lag] - t[j]) into out (n - lag, 3)."""
    for j in range(out.shape[0]):
        dtj = t[j + lag] - t[j]
        for k in range(3):
            out[j, k] = (pos[idx[j + lag], k] - pos[idx[j], k]) / dtj


@numba.njit(cache=True)
def split_piece(t, pos, period, min_angle_deg, pause_fraction, trim):
    """:func:`.helix._split_piece` compiled (the same signature): the same
    steps (median frame step, lags, chord speeds and pauses, the active frames' chords,
    :func:`window_scores`, :func:`find_peaks_distance`, the score threshold, snapping to a
    pause within half a window, segments less ``trim`` frames at each end). Returns
    segments (K, 2) int64 (start, stop) and events (E, 3) (t_s, t_end_s, score_deg)."""
    n = t.shape[0]
    if n < 12:
        if n >= 4:
            seg = np.empty((1, 2), dtype=np.int64)
            seg[0, 0] = 0
            seg[0, 1] = n
            return seg, np.empty((0, 3))
        return np.empty((0, 2), dtype=np.int64), np.empty((0, 3))
    dts = np.empty(n - 1)
    for j in range(n - 1):
        dts[j] = t[j + 1] - t[j]
    dt = np.median(dts)
    if np.isfinite(period):
        P = int(np.rint(period / dt))
    else:
        P = n // 4
    L = max(1, int(np.rint(P / 4)))
    W = P + L
    allidx = np.arange(n)
    c = np.empty((n - L, 3))
    _chords(t, pos, allidx, L, c)
    speed = np.empty(n - L)
    for j in range(n - L):
        speed[j] = np.sqrt(c[j, 0] * c[j, 0] + c[j, 1] * c[j, 1] + c[j, 2] * c[j, 2])
    thr = pause_fraction * np.median(speed)
    paused = np.zeros(n, dtype=np.bool_)
    for j in range(n - L):
        paused[L // 2 + j] = speed[j] < thr
    active = np.flatnonzero(~paused)
    na = active.shape[0]
    if na < 2 * L + 8:
        seg = np.empty((1, 2), dtype=np.int64)
        seg[0, 0] = 0
        seg[0, 1] = n
        return seg, np.empty((0, 3))
    ta = np.empty(na)
    for j in range(na):
        ta[j] = t[0] + dt * j
    ca = np.empty((na - L, 3))
    _chords(ta, pos, active, L, ca)
    W = min(max(W, L + 4), max(L + 4, na // 2))
    score, gain = window_scores(ca, W, L)
    pk = find_peaks_distance(gain, W)
    sel = np.empty(pk.shape[0], dtype=np.int64)
    m = 0
    for p in pk:
        if score[p] >= min_angle_deg and p > 0 and p < na:
            sel[m] = p
            m += 1
    peaks = sel[:m]
    ncut = 0
    cuts = np.empty(na, dtype=np.int64)
    for j in range(na - 1):
        if active[j + 1] - active[j] > 1:
            cuts[ncut] = j + 1
            ncut += 1
    if ncut > 0 and m > 0:  # snap to a pause within half a window (the first nearest cut)
        for i in range(m):
            best = 0
            for q in range(1, ncut):
                if abs(peaks[i] - cuts[q]) < abs(peaks[i] - cuts[best]):
                    best = q
            if abs(peaks[i] - cuts[best]) <= W // 2:
                peaks[i] = cuts[best]
        peaks = np.unique(peaks)
        m = peaks.shape[0]
    ev = np.empty((m, 3))
    edges = np.empty(2 * m + 2, dtype=np.int64)
    edges[0] = 0
    for i in range(m):
        p = peaks[i]
        lo = active[p - 1] + 1
        hi = active[p] - 1
        if hi < lo:  # no pause: the boundary is a frame
            lo = hi = active[p]
        edges[2 * i + 1] = lo
        edges[2 * i + 2] = hi
        ev[i, 0] = t[lo]
        ev[i, 1] = t[hi]
        ev[i, 2] = score[p]
    edges[2 * m + 1] = n - 1
    seg = np.empty((m + 1, 2), dtype=np.int64)
    for i in range(m + 1):
        a = edges[2 * i]
        b = edges[2 * i + 1]
        seg[i, 0] = a + trim if a > 0 else a
        seg[i, 1] = (b - trim if b < n - 1 else b) + 1
    return seg, ev
