"""The memory this process may still use, for the checks that refuse a run too large for the machine
(the runner's population check, the cluster mobility's dense solve)."""

from __future__ import annotations

import os
from pathlib import Path


def available_memory() -> float | None:
    """Bytes this process may still use: MemAvailable, or less under a cgroup limit."""
    avail = None
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemAvailable:"):
                avail = float(line.split()[1]) * 1024
    except OSError:
        try:
            avail = float(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
        except (ValueError, OSError, AttributeError):
            pass
    for limit, used in (
        ("/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory.current"),
        ("/sys/fs/cgroup/memory/memory.limit_in_bytes", "/sys/fs/cgroup/memory/memory.usage_in_bytes"),
    ):
        try:
            lim = Path(limit).read_text().strip()
            if lim != "max" and float(lim) < 1e18:
                left = float(lim) - float(Path(used).read_text().strip())
                avail = left if avail is None else min(avail, left)
            break
        except (OSError, ValueError):
            continue
    return avail
