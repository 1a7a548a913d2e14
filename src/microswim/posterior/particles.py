"""A calibration's posterior, read back: the weighted particles of a finished ABC-SMC calibration.

:func:`load_posterior` reads the folder ``microswim calibrate -o DIR`` wrote, or its
``posterior.parquet`` alone, into a :class:`Posterior`: one row per particle, one column per
calibrated scenario field (its dotted path, in the field's unit), a weight per particle. A folder
whose ``posterior.parquet`` is missing but whose ``abc.db`` holds the finished run (the committed
calibrated study keeps only the database) is read from the database's last generation, as
:func:`microswim.calibration.inference.abc_posterior` does. :func:`weighted_quantile` gives the
quantiles of a weighted sample (the calibration's summary and :meth:`Posterior.median`). Every
reason a posterior cannot be used is a :class:`PosteriorError` naming the file and what would do.
"""

from __future__ import annotations

import hashlib
import json
import logging
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ..base.paths import PathError, canonical

__all__ = [
    "Posterior",
    "PosteriorError",
    "load_posterior",
    "posterior_from_arrays",
    "weighted_quantile",
    "quiet_pyabc",
    "META_COLUMNS",
]

#: columns of ``posterior.parquet`` that are not parameters
META_COLUMNS = ("weight", "distance", "generation")


class PosteriorError(ValueError):
    """A posterior that cannot be used (no finished calibration, bad weights, too many draws), or a
    design point of a posterior run named wrongly; the message is meant for the user."""


def weighted_quantile(x, w, q):
    """Quantiles ``q`` of the weighted sample (x, w): the inverse of the weighted empirical CDF
    at the mid-points of each sample's weight (linear between them)."""
    x, w = np.asarray(x, dtype=np.float64), np.asarray(w, dtype=np.float64)
    order = np.argsort(x)
    x, w = x[order], w[order]
    c = (np.cumsum(w) - 0.5 * w) / w.sum()
    return np.interp(q, c, x)


def quiet_pyabc() -> None:
    """pyabc's loggers at WARNING (each generation otherwise logs its progress at INFO)."""
    for name in (
        "ABC",
        "ABC.History",
        "ABC.Population",
        "ABC.Distance",
        "ABC.Epsilon",
        "ABC.Sampler",
        "ABC.Adaptation",
        "ABC.Predictor",
        "ABC.Transition",
        "Redis-Worker",
    ):
        logging.getLogger(name).setLevel(logging.WARNING)


@dataclass(frozen=True)
class Posterior:
    """The weighted particles of a calibration.

    names : (p,) dotted scenario paths of the calibrated fields (canonical spelling).
    values : (n, p) float array, particle ``i``'s value of field ``j`` in that field's unit.
    weights : (n,) float array, >= 0, summing to 1.
    source : the path as the user gave it (for messages and reports).
    base : the calibration's base scenario as a dict (``calibration.json``), or None when only a
        parquet file was given and no ``calibration.json`` lies beside it.
    units : path -> unit of the field (``summary.json``; None where dimensionless or unknown).
    """

    names: tuple[str, ...]
    values: np.ndarray
    weights: np.ndarray
    source: str
    base: dict | None = None
    units: dict | None = None

    @property
    def n(self) -> int:
        """Number of particles (rows), zero-weight ones included."""
        return int(self.values.shape[0])

    @property
    def n_distinct(self) -> int:
        """Number of distinct parameter vectors among the particles of positive weight."""
        return int(len(np.unique(self.values[self.weights > 0], axis=0)))

    def median(self) -> np.ndarray:
        """(p,) the weighted median of each parameter alone (``summary.json``'s ``median``); the
        vector need not be a particle, nor lie where the posterior is dense on a ridge."""
        return np.array(
            [float(weighted_quantile(self.values[:, j], self.weights, 0.5)) for j in range(len(self.names))]
        )

    def particle(self, i: int) -> dict[str, float]:
        """Particle ``i`` as path -> value."""
        return {p: float(v) for p, v in zip(self.names, self.values[i])}

    def fingerprint(self) -> str:
        """A short hash of the names, values and weights (which posterior a study used)."""
        h = hashlib.sha256(json.dumps(list(self.names)).encode())
        h.update(np.ascontiguousarray(self.values, dtype=np.float64).tobytes())
        h.update(np.ascontiguousarray(self.weights, dtype=np.float64).tobytes())
        return h.hexdigest()[:16]


def posterior_from_arrays(names, values, weights, source: str = "(arrays)", base=None, units=None) -> Posterior:
    """A validated :class:`Posterior` from a list of paths, an (n, p) array and (n,) weights
    (normalised here). Raises :class:`PosteriorError` for a malformed path, a shape mismatch,
    a value that is not finite, a negative or non-finite weight, or weights summing to 0."""
    try:
        names = tuple(canonical(str(p)) for p in names)
    except PathError as e:
        raise PosteriorError(f"posterior {source}: parameter column {e}") from None
    if not names:
        raise PosteriorError(f"posterior {source}: no parameter column (only {', '.join(META_COLUMNS)})")
    if len(set(names)) != len(names):
        raise PosteriorError(f"posterior {source}: a parameter is given twice ({', '.join(names)})")
    values = np.asarray(values, dtype=np.float64).reshape(-1, len(names))
    weights = np.asarray(weights, dtype=np.float64).ravel()
    if values.shape[0] == 0:
        raise PosteriorError(f"posterior {source}: it holds no particle")
    if weights.shape[0] != values.shape[0]:
        raise PosteriorError(f"posterior {source}: {weights.shape[0]} weights for {values.shape[0]} particles")
    bad = [names[j] for j in range(len(names)) if not np.isfinite(values[:, j]).all()]
    if bad:
        raise PosteriorError(f"posterior {source}: parameter(s) {', '.join(bad)} hold values that are not finite")
    if not np.isfinite(weights).all() or (weights < 0).any():
        raise PosteriorError(f"posterior {source}: weights must be finite and >= 0")
    if weights.sum() <= 0:
        raise PosteriorError(f"posterior {source}: every particle has weight 0")
    return Posterior(names, values, weights / weights.sum(), str(source), base, units)


def _read_json(path: Path) -> dict | None:
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return None


def _from_table(df: pd.DataFrame, source: str, base, units) -> Posterior:
    if "weight" not in df.columns:
        raise PosteriorError(f"posterior {source}: no 'weight' column (columns: {', '.join(map(str, df.columns))})")
    names = [c for c in df.columns if c not in META_COLUMNS]
    try:
        values = df[names].to_numpy(dtype=np.float64)
    except (TypeError, ValueError):
        raise PosteriorError(f"posterior {source}: the parameter columns must hold numbers") from None
    return posterior_from_arrays(names, values, df["weight"].to_numpy(), source, base, units)


def _from_abc_db(folder: Path, calibration: dict, source: str) -> pd.DataFrame:
    """The last generation of ``folder/abc.db`` as a posterior table (abc_posterior's columns)."""
    import pyabc  # lazy: 1.7 s at import (measured), needed only where posterior.parquet is missing

    quiet_pyabc()
    names = list(calibration.get("spec", {}).get("parameters", {}))
    h = pyabc.History("sqlite:///" + str((folder / "abc.db").resolve()))
    if h.n_populations == 0:
        raise PosteriorError(f"posterior {source}: abc.db holds no finished generation")
    df, w = h.get_distribution(m=0, t=h.max_t)
    return pd.DataFrame({**{p: df[f"p{i}"].to_numpy() for i, p in enumerate(names)}, "weight": w})


def _folder_table(folder: Path, source: str) -> tuple[pd.DataFrame, dict | None, dict | None]:
    """The posterior table of a calibration folder, its base scenario and the fields' units."""
    calibration = _read_json(folder / "calibration.json")
    summary = _read_json(folder / "summary.json")
    if calibration is None or summary is None:
        missing = [n for n, d in (("calibration.json", calibration), ("summary.json", summary)) if d is None]
        raise PosteriorError(
            f"{source} holds no finished calibration (no readable {' or '.join(missing)}: "
            "the calibration was never run there, was interrupted or is still running); give the folder "
            "`microswim calibrate CALIB.toml -o DIR` wrote when it finished, or its posterior.parquet"
        )
    if summary.get("method") != "abc":
        raise PosteriorError(
            f"{source} holds a calibration with method {summary.get('method')!r}: a point estimate, no posterior; "
            f'use its best point (--preset {source}/best.toml) or calibrate with method = "abc"'
        )
    units = {p: e.get("unit") for p, e in summary.get("parameters", {}).items()}
    base = calibration.get("base")
    if (folder / "posterior.parquet").is_file():
        try:
            return pd.read_parquet(folder / "posterior.parquet"), base, units
        except (OSError, ValueError) as e:
            raise PosteriorError(f"posterior {source}/posterior.parquet cannot be read: {e}") from None
    if (folder / "abc.db").is_file():
        return _from_abc_db(folder, calibration, source), base, units
    raise PosteriorError(f"{source} holds no posterior: neither posterior.parquet nor abc.db is there")


def load_posterior(path: str | Path) -> Posterior:
    """The posterior of a finished ABC calibration: its output folder, or a ``posterior.parquet``.

    A folder needs ``calibration.json`` and ``summary.json`` (written when the calibration
    finished) and ``posterior.parquet`` or ``abc.db``; a parquet file needs a ``weight`` column
    and one column per parameter (``distance`` and ``generation`` are ignored), and takes the
    base scenario from a ``calibration.json`` beside it if there is one. Raises
    :class:`PosteriorError` naming what is missing.
    """
    p = Path(path)
    source = str(path)
    if p.is_dir():
        df, base, units = _folder_table(p, source)
    elif p.is_file():
        if p.suffix != ".parquet":
            raise PosteriorError(f"posterior {source}: expected a calibration folder or a .parquet file")
        try:
            df = pd.read_parquet(p)
        except (OSError, ValueError) as e:
            raise PosteriorError(f"posterior {source} cannot be read as parquet: {e}") from None
        calibration = _read_json(p.parent / "calibration.json")
        base = calibration.get("base") if calibration else None
        units = None
    else:
        raise PosteriorError(f"posterior {source}: no such folder or file")
    return _from_table(df, source, base, units)
