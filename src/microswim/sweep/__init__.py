"""Parameter sweeps and design optimisation over the simulator.

- :mod:`.spec`: sweep files (TOML): a base scenario, axes over its fields (grid or zipped),
  replicates with seeds spawned from one root seed; every point validated up front.
- :mod:`.runner`: :func:`run_sweep` on a local process pool or a Dask cluster, one point
  file per finished run (resumable), then ``results.parquet`` / ``results.csv``.
- :mod:`.observables`: the numbers collected, by the analysis summary's names.
- :mod:`.plots`: each observable against each axis, mean and s.d. over replicates.
- :mod:`.optimize`: an Optuna study over a design space, maximising a chemotaxis observable
  subject to a minimum speed.
- :mod:`.cli`: ``microswim sweep`` and ``microswim optimize``.
"""

from ..base.seeds import spawn_seeds
from .observables import OBSERVABLES, compute_observables
from .runner import SweepResult, results_table, run_point, run_sweep
from .spec import Axis, Point, Sweep, SweepError, SweepSpec, load_sweep, sweep_from_dict

__all__ = [
    "OBSERVABLES",
    "Axis",
    "Point",
    "Sweep",
    "SweepError",
    "SweepResult",
    "SweepSpec",
    "compute_observables",
    "load_sweep",
    "results_table",
    "run_point",
    "run_sweep",
    "spawn_seeds",
    "sweep_from_dict",
]
