"""Synchrony of kinase activity among the bacteria on one microswimmer.

Measure (this package's, for the paper's Figure 6 and Figure S3; Zhuang, Park
and Sitti 2017 show the traces but print no number): the Pearson correlation
coefficient of the activity traces a_i(t), a_j(t) of two bacteria over time,

    rho_ij = cov_t(a_i, a_j) / (sd_t(a_i) sd_t(a_j)),

averaged over all pairs on the same swimmer (``sync_within``) and over all
pairs on different swimmers (``sync_between``). Bacteria that share a swimmer
sense the same ligand history, so sync_within -> 1 for small beads; sync_between
is the baseline (about 0 in a uniform field, positive if all swimmers see a
common trend, e.g. the start-up transient: cut it with ``t_min_s``). Constant
traces have no correlation: their pairs are left out and counted in
``n_constant``.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .tracks import AnalysisInputError

__all__ = ["kinase_synchrony", "pairwise_correlation"]


def pairwise_correlation(activity):
    """Pearson correlation matrix of activity traces.

    Parameters
    ----------
    activity : (T, n) array: T times, n bacteria (dimensionless activity a).

    Returns (n, n) float64; rows and columns of constant traces are NaN.
    """
    a = np.asarray(activity, dtype=np.float64)
    if a.ndim != 2:
        raise AnalysisInputError(f"activity must have shape (time, bacterium), got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise AnalysisInputError("activity has NaN or infinite values")
    z = a - a.mean(axis=0)
    sd = np.sqrt(np.mean(z * z, axis=0))
    live = sd > 1e-12 * np.maximum(1.0, np.abs(a).max(axis=0))
    out = np.full((a.shape[1], a.shape[1]), np.nan)
    zl = z[:, live] / sd[live]
    out[np.ix_(live, live)] = zl.T @ zl / len(a)
    return out


def kinase_synchrony(activity, bacterium_body, *, t=None, t_min_s=None):
    """Mean pairwise activity correlation within and between microswimmers.

    Parameters
    ----------
    activity : (T, n) kinase activity a in [0, 1] (time, bacterium).
    bacterium_body : (n,) int, the swimmer (body) index of each bacterium.
    t : (T,) times, s (needed with ``t_min_s``).
    t_min_s : use only times t >= t_min_s (drop the initial transient).

    Returns
    -------
    dict: ``sync_within``, ``sync_between`` (mean correlations; NaN without
    such pairs), ``n_pairs_within``, ``n_pairs_between``, ``n_constant``
    (constant traces left out), ``per_body`` (DataFrame ``body, n_bacteria,
    sync_within``, for synchrony against bead size).
    """
    a = np.asarray(activity, dtype=np.float64)
    body = np.asarray(bacterium_body)
    if a.ndim != 2 or body.shape != (a.shape[1],):
        raise AnalysisInputError(
            f"activity (time, bacterium) {a.shape} and bacterium_body (bacterium,) {body.shape} do not match"
        )
    if t_min_s is not None:
        if t is None:
            raise AnalysisInputError("t_min_s needs the times t")
        a = a[np.asarray(t, dtype=np.float64) >= t_min_s]
    if len(a) < 3:
        raise AnalysisInputError(f"need at least 3 time samples, got {len(a)}")
    r = pairwise_correlation(a)
    i, j = np.triu_indices(len(body), k=1)
    rij = r[i, j]
    live = np.isfinite(rij)
    same = body[i] == body[j]

    def mean(sel):
        return float(rij[sel].mean()) if sel.any() else float("nan")

    per = []
    for b in np.unique(body):
        sel = live & same & (body[i] == b)
        per.append((b, int((body == b).sum()), mean(sel)))
    return {
        "sync_within": mean(live & same),
        "sync_between": mean(live & ~same),
        "n_pairs_within": int((live & same).sum()),
        "n_pairs_between": int((live & ~same).sum()),
        "n_constant": int((~np.isfinite(np.diag(r))).sum()),
        "per_body": pd.DataFrame(per, columns=["body", "n_bacteria", "sync_within"]),
    }
