"""The drag of a whole swimmer from its shape by the rigid multiblob method: each bead's 6x6 mobility
with its attached cells (issue 24; the engine's option that uses it is ``model/cluster_mobility.py``).

A pure package: geometry in, matrices out, for the engine to call at set-up. The bead (a sphere of radius
R), the bodies of its attached cells (prolate spheroids of a stated length and width lying on the bead at
their attachment points, along their axes) and optionally their flagellar bundles (slender bodies behind
them) are one rigid body; its mobility is computed by the rigid multiblob method with the
Rotne-Prager-Yamakawa blob mobility (Balboa Usabiaga et al. 2016), every body's grid matched to its exact
drag alone (Broms, Sandberg and Tornberg 2023). Units are the engine's: um, pN, pN um, um/s, rad/s,
eta in pN s/um^2 (1 cP = 1e-3).

- :func:`cluster_mobility` (one bead) and :func:`cluster_mobilities` (S beads, CSR offsets) return
  :class:`ClusterMobility`: M (6, 6), body frame, (v, omega) of the bead centre from (F, T about it);
  the centre of mobility and the mobility about it; the lower Cholesky factor of M;
- :class:`Resolution` and :data:`DEFAULT_RESOLUTION`; the sizes' defaults :data:`CELL_LENGTH`,
  :data:`CELL_WIDTH`, :data:`BUNDLE_WIDTH`, :data:`ECOLI_BUNDLE_LENGTH` (sources in :mod:`.solver`);
- the named errors (:mod:`.errors`), all ValueErrors raised before anything is built.

Modules: :mod:`.solver` (the API and the dense solve), :mod:`.cache` (each geometry solved once),
:mod:`.algebra` (a 6x6 mobility's reference point, centre of mobility, canonical form), :mod:`.checks`
and :mod:`.resolution` (the inputs' checks, the grids' fineness), :mod:`.rpy` (the blob mobility, NumPy
reference and numba), :mod:`.grids` (the bodies' blob grids and their matched parameters, Perrin's
drags), :mod:`.geometry` (placement, overlaps). The method, its accuracy and convergence tables and its
cost are in ``docs/mobility.md``.
"""

from .algebra import ClusterMobilities, ClusterMobility, center_of_mobility, shift, sphere_mobility
from .cache import cache_info, clear_cache
from .errors import CellOverlapError, ClusterError, ClusterGeometryError, ClusterMemoryError, ResolutionError
from .resolution import DEFAULT_RESOLUTION, Resolution
from .solver import BUNDLE_WIDTH, CELL_LENGTH, CELL_WIDTH, ECOLI_BUNDLE_LENGTH, cluster_mobilities, cluster_mobility

__all__ = [
    "BUNDLE_WIDTH",
    "CELL_LENGTH",
    "CELL_WIDTH",
    "DEFAULT_RESOLUTION",
    "ECOLI_BUNDLE_LENGTH",
    "CellOverlapError",
    "ClusterError",
    "ClusterGeometryError",
    "ClusterMemoryError",
    "ClusterMobilities",
    "ClusterMobility",
    "Resolution",
    "ResolutionError",
    "cache_info",
    "center_of_mobility",
    "clear_cache",
    "cluster_mobilities",
    "cluster_mobility",
    "shift",
    "sphere_mobility",
]
