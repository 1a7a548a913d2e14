"""Shared pieces of the figure reproductions: the run context, scenario builders for the
paper's two environments, a process pool for independent simulations, trap-aware tracks,
and the plot canvas.

Environments (paper, Experimental Section "Simulation Setup"; MODEL.md section 4):

* unbounded fluid, no gradient: the motion studies (Figures 3, 4);
* the chemotaxis channel: box 500 x 500 x 250 um, linear ligand profile
  L(x) = L_low + g x along x with L_low = 0 mM at x = 0 (the paper prints no L_low; the
  gradient generator's sink channel holds plain buffer), y and z walls reflecting, x walls
  trapping a microswimmer for good and holding a free cell for 3 s (the paper's "a few
  seconds", its ref. 42) while it swims along the wall.

Every simulation of a study gets its own seed, ``Context.seeds``: study seed * 1000 + figure
offset + index, so a figure's result depends on ``--seed`` and not on ``--workers``.
"""

from __future__ import annotations

import math
import os
import time
from concurrent.futures import Executor, ProcessPoolExecutor
from contextlib import contextmanager
from dataclasses import dataclass, field
from multiprocessing import get_context
from pathlib import Path

import numba
import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..analysis import analyze, tracks_from_dataset
from ..base.workers import init_worker
from ..config import scenario_from_dict
from ..model.walls import EVENT_TRAP
from ..runner import simulate

#: Channel size, um (paper: x * y * z = 500 * 500 * 250 um^3).
CHANNEL_HIGH = (500.0, 500.0, 250.0)
#: Channel width along the gradient, um.
CHANNEL_WIDTH = CHANNEL_HIGH[0]
#: Ligand at x = 0, mM (our choice; not in the paper).
L_LOW_MM = 0.0
#: Residence time of a free cell on an x wall, s (paper: "a few seconds").
FREE_WALL_RESIDENCE_S = 3.0
#: Gradients of the CMC-vs-gradient studies (Figures 2c, 7a), mM/mm, spanning the
#: paper's 0.001-10 mM/mm.
GRADIENTS_FULL = (0.001, 0.003, 0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0)
GRADIENTS_QUICK = (0.01, 0.1, 1.0)
#: Default design of the paper's Figure 7 studies: 3 um beads, ~5 bacteria, 0.1 mM/mm.
DEFAULT_RADIUS_UM = 1.5
DEFAULT_GRADIENT = 0.1
#: Surface density of the Figure 7b / S3 designs: one bacterium per 7 um^2 (paper).
AREA_PER_BACTERIUM_UM2 = 7.0

_THREADS: int | None = None  # numba threads per simulation; 1 inside pool workers
#: the parameter preset every bead group takes (:mod:`.presets`); None: the as-printed model.
#: Set for a whole reproduction by :func:`use_preset`, here and in every pool worker.
_PRESET: dict | None = None


def use_preset(preset: dict | None) -> None:
    """Make ``preset`` (:func:`microswim.studies.presets.load_preset`, or None) the parameters
    of every bead group :func:`beads` makes from now on, in this process."""
    global _PRESET
    _PRESET = preset


def _init_worker(preset: dict | None = None) -> None:
    global _THREADS
    _THREADS = 1
    use_preset(preset)


def _with_preset(preset: dict | None, fn, item):
    """In a pool worker: ``fn(item)`` with ``preset`` the parameters of its bead groups (a task
    carries its figure's preset, so that one pool serves reproductions with different presets,
    the draws of ``--posterior``)."""
    use_preset(preset)
    return fn(item)


def make_pool(workers: int, preset: dict | None = None) -> Executor | None:
    """A process pool of ``workers`` (spawned, so numba's threads are never forked; each worker
    takes ``preset`` and ends with this process, :mod:`microswim.base.workers`), or None for
    ``workers <= 1`` (then simulations run here, numba using every core)."""
    if workers <= 1:
        return None
    return ProcessPoolExecutor(
        max_workers=workers,
        mp_context=get_context("spawn"),
        initializer=init_worker,
        # tied to this process first (a reproduction killed with SIGKILL leaves no worker), then the preset
        initargs=(os.getpid(), f"{__name__}:_init_worker", preset),
    )


@dataclass
class Context:
    """What a figure's ``run`` gets: where to write, how big, which seed, which pool."""

    out: Path
    quick: bool
    seed: int
    offset: int  # distinct per figure, so figures draw independent seeds
    executor: Executor | None = None
    sizes: dict = field(default_factory=dict)
    #: the bead groups' parameters (:mod:`.presets`; None: the as-printed model), sent with every task
    preset: dict | None = None
    #: factor on the beads per design point of the channel studies (:mod:`.design`), 0 < f <= 1
    bead_scale: float = 1.0

    def pick(self, full, quick):
        """``quick`` under --quick, else ``full``."""
        return quick if self.quick else full

    def seeds(self, n: int, start: int = 0) -> list[int]:
        """``n`` simulation seeds for this figure."""
        return [self.seed * 1000 + self.offset + start + k for k in range(n)]

    def map(self, fn, items, cost=None) -> list:
        """``[fn(x) for x in items]``, in the pool when there is one; ``cost`` (one number per
        item) sends the dearest first so that the workers finish together."""
        items = list(items)
        if self.executor is None:
            return [fn(x) for x in items]
        order = range(len(items)) if cost is None else np.argsort(-np.asarray(cost, float))
        futures = {int(k): self.executor.submit(_with_preset, self.preset, fn, items[k]) for k in order}
        return [futures[k].result() for k in range(len(items))]

    def path(self, name: str) -> Path:
        return self.out / name


# ------------------------------------------------------------------------------------------
# scenarios
# ------------------------------------------------------------------------------------------
def scenario(
    name,
    *,
    duration,
    dt,
    record_interval,
    seed,
    record=("position",),
    environment=None,
    microswimmers=(),
    free_bacteria=(),
) -> dict:
    """A scenario dict (docs/scenarios.md); times in s."""
    d = {
        "name": name,
        "simulation": {
            "duration": float(duration),
            "dt": float(dt),
            "record_interval": float(record_interval),
            "seed": int(seed),
            "record": list(record),
        },
        "microswimmers": list(microswimmers),
        "free_bacteria": list(free_bacteria),
    }
    if environment is not None:
        d["environment"] = environment
    return d


def channel(gradient_mM_mm: float) -> dict:
    """The chemotaxis channel with L = L_LOW_MM + g x (g in mM/mm) along x (module doc)."""
    sticky = {"rule": "sticky", "residence_time": FREE_WALL_RESIDENCE_S}
    return {
        "box": {
            "low": [0.0, 0.0, 0.0],
            "high": list(CHANNEL_HIGH),
            "walls": {"x_low": "trap", "x_high": "trap"},
            "free_bacteria_walls": {"x_low": sticky, "x_high": sticky},
        },
        "ligand": {"kind": "linear", "low": L_LOW_MM, "gradient": float(gradient_mM_mm), "direction": "x"},
    }


def beads(count: int, radius_um: float, bacteria) -> dict:
    """A group of randomly designed microswimmers: paper Table 1 propulsion (the defaults), or
    the active preset's propulsion and drag (:func:`use_preset`)."""
    d = {"count": int(count), "radius": float(radius_um), "bacteria": bacteria}
    if _PRESET is not None:
        d.update({k: v for k, v in _PRESET.items() if not k.startswith("_")})
    return d


def bacteria_for_diameter(d_um: float) -> int:
    """Bacteria on a bead of diameter d at one per 7 um^2: n = round(pi d^2 / 7) (>= 1)."""
    return max(1, int(round(math.pi * d_um**2 / AREA_PER_BACTERIUM_UM2)))


@contextmanager
def one_thread():
    """Numba on one thread inside the block (for loops of many short ``engine.advance``
    calls, where starting the parallel threads costs more than the work)."""
    old = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        yield
    finally:
        numba.set_num_threads(old)


def simulate_dict(d: dict):
    """Validate and run a scenario dict; an in-memory result ``xarray.Dataset``."""

    return simulate(scenario_from_dict(d), threads=_THREADS)


# ------------------------------------------------------------------------------------------
# results
# ------------------------------------------------------------------------------------------
def trap_times(ds) -> np.ndarray:
    """(body,) time of each body's first wall trap or hold, s (inf if never)."""

    out = np.full(ds.sizes["body"], np.inf)
    if "event_time" in ds and ds.sizes.get("event", 0):
        code = np.asarray(ds["event_code"].values)
        t = np.asarray(ds["event_time"].values)[code == EVENT_TRAP]
        b = np.asarray(ds["event_body"].values)[code == EVENT_TRAP]
        np.minimum.at(out, b, t)
    return out


def free_tracks(tracks: pd.DataFrame, t_trap: np.ndarray) -> pd.DataFrame:
    """The part of each track before its body was trapped on a wall (a trapped bead is
    immobile, so its frames would add zero speeds and spurious reversals)."""
    keep = tracks["t"].to_numpy() < t_trap[tracks["particle"].to_numpy()]
    return tracks[keep].reset_index(drop=True)


def cmc_sem(x_um: np.ndarray) -> float:
    """Standard error over agents of a CMC, sd_i((x_i - x0)/w) / sqrt(N): the sampling error
    of one swarm's CMC (a frozen, all-trapped swarm has no error over time)."""
    x = np.asarray(x_um, float)
    return float(np.std(x / CHANNEL_WIDTH, ddof=1) / np.sqrt(len(x))) if len(x) > 1 else math.nan


def channel_result(ds, *, snapshots_s=(), reversal=False, smoothing_s=1.0) -> dict:
    """What the channel studies keep of one run (small, to send back from a worker).

    Returns dict: ``t_s``, ``cmc`` (CMC(t), scale -0.5..0.5), ``cmc_steady``,
    ``cmc_steady_err``, ``cmc_steady_t_start_s`` (analysis.steady_state; NaN if the run
    never settles),
    ``cmc_final`` and ``cmc_final_sem`` (last frame; :func:`cmc_sem`), ``trapped_final``
    (fraction of bodies on an x wall at the end), ``t_trap_s`` (each body's trap time, s;
    inf if never), ``speed_um_s`` (mean chord speed over the
    recording interval, before trapping), ``x_snapshots`` ({t: x positions, um}) and, with
    ``reversal``, ``rates`` (analysis.reversal_rates of the free parts of the tracks).
    """

    tr = tracks_from_dataset(ds)
    res = analyze(tr, what=["cmc"], box_low=0.0, box_high=CHANNEL_WIDTH, axis="x", up=1, plots_on=False)
    c = res["tables"]["cmc"]
    t = ds["time"].values
    x = ds["position"].values[:, :, 0]
    t_trap = trap_times(ds)
    free = free_tracks(tr, t_trap)
    out = {
        "t_s": c["t_s"].to_numpy(),
        "cmc": c["cmc"].to_numpy(),
        "cmc_steady": res["cmc_steady"],
        "cmc_steady_err": res["cmc_steady_err"],
        "cmc_steady_t_start_s": res["cmc_steady_t_start_s"],
        "cmc_final": float(c["cmc"].iloc[-1]),
        "cmc_final_sem": cmc_sem(x[-1]),
        "trapped_final": float(np.mean(t_trap <= t[-1])),
        "t_trap_s": t_trap,
        "speed_um_s": analyze(free, what=["speed"])["speed_mean_um_s"],
        "x_snapshots": {float(s): x[int(np.argmin(np.abs(t - s)))].copy() for s in snapshots_s},
    }
    if reversal:
        out["rates"] = analyze(free, what=["reversal"], axis="x", up=1, smoothing_s=smoothing_s, plots_on=False)[
            "tables"
        ]["reversal_rates"]
    return out


def finite_min(x) -> float:
    """Smallest finite value (NaN if none), without numpy's all-NaN warning."""
    x = np.asarray(x, float)
    return float(x[np.isfinite(x)].min()) if np.isfinite(x).any() else math.nan


def cmc_value(r: dict) -> float:
    """The CMC a design study reports: the steady-state value (analysis.steady_state), or the
    last frame's when the run has not settled."""
    v = r["cmc_steady"]
    return float(v) if np.isfinite(v) else r["cmc_final"]


def plateau_start(values, cmc, err) -> float:
    """The smallest parameter value whose CMC is within two errors of the largest CMC
    (errors combined in quadrature; a missing error counts as 0)."""
    c, e = np.asarray(cmc, float), np.nan_to_num(np.asarray(err, float))
    k = int(np.nanargmax(c))
    tol = 2 * np.hypot(e, e[k])
    return float(np.asarray(values, float)[np.flatnonzero(c >= c[k] - tol)[0]])


# ------------------------------------------------------------------------------------------
# output
# ------------------------------------------------------------------------------------------
def figure(ncols: int, nrows: int = 1, *, size=(4.2, 3.4)):
    """A matplotlib Figure on an Agg canvas (no pyplot state), ``ncols x nrows`` panels."""

    fig = Figure(figsize=(size[0] * ncols, size[1] * nrows), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def label(ax, letter: str, title: str) -> None:
    """Panel letter and title, like the paper's panels."""
    ax.set_title(f"{letter}) {title}" if letter else title, loc="left", fontsize=10)


def save(fig, ctx: Context) -> Path:
    path = ctx.path("figure.png")
    fig.savefig(path, dpi=110)
    return path


class Timer:
    """Wall-clock seconds since construction."""

    def __init__(self):
        self.t0 = time.perf_counter()

    def __call__(self) -> float:
        return time.perf_counter() - self.t0


def default_workers() -> int:
    return max(1, os.cpu_count() or 1)
