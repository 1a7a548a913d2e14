"""How finely the multiblob method discretises each body (:class:`Resolution`), the coarsest it accepts,
and the automatic ring count of a cell body's grid (:func:`resolve`)."""

from __future__ import annotations

from typing import NamedTuple

from . import grids
from .errors import ResolutionError


class Resolution(NamedTuple):
    """How finely each body is discretised (see :mod:`.grids`).

    bead_spacing: target blob spacing on the bead, in cell widths (the bead gets at least 7 rings,
    46 blobs); cell_rings, cell_points: the cell body's grid (rings x points blobs and the two poles);
    cell_rings None (the default): the fewest rings, from 2, whose matched grid reaches Perrin's four drags
    of the cell's shape within 1 % (2 for E. coli's 2.5 x 0.88 um: 8 blobs; 3 up to an aspect ratio of
    about 5);
    bundle_spacing: largest blob spacing along a bundle, in bundle widths (1: touching blobs)."""

    bead_spacing: float = 3.0
    cell_rings: int | None = None
    cell_points: int = 3


DEFAULT_RESOLUTION = Resolution()
#: a resolution coarser than these is refused (ResolutionError): the convergence table of
#: docs/mobility.md shows the error growing past 1 % beyond them
MAX_BEAD_SPACING = 3.0
MIN_CELL_RINGS = 2
MIN_CELL_POINTS = 3
#: the automatic ring count's target (Perrin's drags) and its search's end
AUTO_CELL_TOLERANCE = 0.01
MAX_AUTO_RINGS = 12


def resolve(res: Resolution, cell_length: float, cell_width: float) -> Resolution:
    """The resolution checked, with its automatic ring count (cell_rings None) decided for this cell shape.

    Raises ResolutionError for a field out of range or a cell grid that misses Perrin's drags by more
    than 2 %."""
    if not isinstance(res, Resolution):
        raise ResolutionError(f"resolution: {res!r} is not a Resolution; allowed: Resolution(...)")
    if not (0 < res.bead_spacing <= MAX_BEAD_SPACING):
        raise ResolutionError(
            f"resolution.bead_spacing = {res.bead_spacing} cell widths: too coarse to keep the cluster's "
            f"mobility within 1 % (docs/mobility.md); allowed: 0 < bead_spacing <= {MAX_BEAD_SPACING}"
        )
    aspect = round(cell_length / cell_width, 9)
    if int(res.cell_points) != res.cell_points or res.cell_points < MIN_CELL_POINTS:
        raise ResolutionError(
            f"resolution.cell_points = {res.cell_points}: too coarse for a cell body; allowed: a whole number "
            f">= {MIN_CELL_POINTS}"
        )
    if res.cell_rings is None:
        for rings in range(MIN_CELL_RINGS, MAX_AUTO_RINGS + 1):
            if grids.spheroid_match(aspect, rings, int(res.cell_points))[3] <= AUTO_CELL_TOLERANCE:
                return res._replace(cell_rings=rings, cell_points=int(res.cell_points))
        raise ResolutionError(
            f"resolution.cell_rings = None (automatic): no grid of up to {MAX_AUTO_RINGS} rings of "
            f"{res.cell_points} points reaches Perrin's drags of a {cell_length} x {cell_width} um spheroid "
            f"within {100 * AUTO_CELL_TOLERANCE:.0f} %; allowed: more cell_points, or cell_rings given"
        )
    if int(res.cell_rings) != res.cell_rings or res.cell_rings < MIN_CELL_RINGS:
        raise ResolutionError(
            f"resolution.cell_rings = {res.cell_rings}: too coarse for a cell body; allowed: a whole number "
            f">= {MIN_CELL_RINGS}"
        )
    err = grids.spheroid_match(aspect, int(res.cell_rings), int(res.cell_points))[3]
    if err > grids.SPHEROID_TOLERANCE:
        raise ResolutionError(
            f"resolution.cell_rings = {res.cell_rings}, cell_points = {res.cell_points}: the cell body's grid "
            f"reaches Perrin's drags of a {cell_length} x {cell_width} um spheroid only within {100 * err:.1f} %; "
            f"allowed: a grid within {100 * grids.SPHEROID_TOLERANCE:.0f} % (more rings or points, or "
            "cell_rings = None to choose them)"
        )
    return res._replace(cell_rings=int(res.cell_rings), cell_points=int(res.cell_points))
