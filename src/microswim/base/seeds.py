"""Independent seeds from one root seed."""

from __future__ import annotations

import numpy as np

__all__ = ["spawn_seeds"]


def spawn_seeds(root: int, n: int, key: int | None = None) -> list[int]:
    """``n`` independent 63-bit seeds from ``numpy.random.SeedSequence(root).spawn(n)`` (with
    ``key``: ``SeedSequence(root, spawn_key=(key,))``, a family apart from the plain one). Seed
    ``i`` does not depend on ``n``."""
    ss = np.random.SeedSequence(int(root), spawn_key=() if key is None else (int(key),))
    return [int(c.generate_state(1, dtype=np.uint64)[0] >> np.uint64(1)) for c in ss.spawn(n)]
