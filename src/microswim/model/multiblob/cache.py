"""The cache of solved mobilities: a geometry (bead radius, attachment points and axes, body sizes,
resolution, viscosity) is solved once per process; least recently used entries go first."""

from __future__ import annotations

from collections import OrderedDict

import numpy as np

from .algebra import ClusterMobility

_CACHE: OrderedDict = OrderedDict()
CACHE_SIZE = 100_000
_STATS = {"hits": 0, "misses": 0}


def cache_info() -> dict:
    """{"hits", "misses", "size"} of the mobility cache."""
    return {**_STATS, "size": len(_CACHE)}


def clear_cache() -> None:
    """Empty the mobility cache (and its counts)."""
    _CACHE.clear()
    _STATS.update(hits=0, misses=0)


def key(R, r, e, eta, sizes, res) -> tuple:
    """The cache key of a geometry: rounded (1e-9 um, 1e-12 in the axes), -0.0 folded into 0.0 by the + 0.0."""
    return (
        round(float(R), 12),
        round(float(eta), 15),
        tuple(round(float(v), 12) for v in sizes),
        tuple(res),
        (np.round(r, 9) + 0.0).tobytes(),
        (np.round(e, 12) + 0.0).tobytes(),
    )


def lookup(k: tuple, recent: bool = True) -> ClusterMobility | None:
    """The cached mobility of key k, counted as a hit (and made the most recent if ``recent``); None,
    not counted, if it is not cached."""
    hit = _CACHE.get(k)
    if hit is not None:
        count_hit()
        if recent:
            _CACHE.move_to_end(k)
    return hit


def count_hit() -> None:
    """Count a hit: a geometry solved once for several beads."""
    _STATS["hits"] += 1


def store(k: tuple, out: ClusterMobility) -> None:
    """Keep a solved mobility (a miss), dropping the least recently used beyond CACHE_SIZE."""
    _STATS["misses"] += 1
    _CACHE[k] = out
    if len(_CACHE) > CACHE_SIZE:
        _CACHE.popitem(last=False)
