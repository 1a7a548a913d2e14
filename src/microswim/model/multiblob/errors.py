"""The named errors of the multiblob mobility (the cluster mobility): each is a ValueError whose message
names the field, what is wrong with it and what is allowed, raised before any blob matrix is built."""

from __future__ import annotations


class ClusterError(ValueError):
    """A swimmer geometry or resolution the cluster mobility refuses; the message is meant for the user."""


class ClusterGeometryError(ClusterError):
    """Attachment points, axes or body sizes that are not a valid swimmer (shapes, units, signs)."""


class CellOverlapError(ClusterError):
    """Bodies of one swimmer (cell bodies, bundles, the bead) that reach into each other beyond contact.

    ``pairs`` lists them as (kind, i, j) with i, j the bacterium indices on the bead (j = -1: the bead)."""

    def __init__(self, message: str, pairs: list[tuple[str, int, int]]):
        super().__init__(message)
        self.pairs = pairs


class ResolutionError(ClusterError):
    """A resolution that cannot reach the stated accuracy (or is not a resolution at all)."""


class ClusterMemoryError(ClusterError):
    """A geometry whose dense blob matrix would not fit in the memory available."""
