"""The population's state as a struct of arrays, and the run's constant parameters.

Two kinds of body share the engine:

* microswimmers: S beads with B attached bacteria in all (``offsets`` gives each bead's slice
  of the bacterium arrays, CSR style);
* free bacteria: F cells, each its own body.

Global numbering (result files, random streams): bodies are the S beads then the F free cells;
bacteria are the B attached cells then the F free cells.

Three records here share their names with scenario sections of :mod:`microswim.config`:
``Pathway``, ``Box`` and ``Propulsion``. Each is that section encoded for the kernels (numbers
and arrays in the kernels' units, one row per cell for ``Propulsion``), built from it only by
:mod:`.setup`; the shared name says they are one concept, and code uses one of the two per
module (config's before ``init``, these after it). ``WallRules`` is not named ``Walls``: it
holds per-face codes, not the faces' sections.
"""

import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from ..model.fields import Ligand
from ..model.option import Var, checkpointed, var, variables  # noqa: F401  (the records' declarations)

#: One wall event of the log: time (s), body index, face (0-5), code (walls.EVENT_*).
EVENT_DTYPE = np.dtype([("time", "f8"), ("body", "i8"), ("face", "i1"), ("code", "i1")])


class Pathway(NamedTuple):
    """The chemotaxis pathway's constants (paper Experimental Section, Eq. 5-8; model/pathway.py),
    one set for every cell: config.Pathway encoded (module docs).

    Floats; the kernels read them by name. Symbols as in MODEL.md and :mod:`microswim.model.pathway`."""

    N: float  # receptors per MWC cluster (dimensionless): a = 1 / (1 + exp(N F)), Eq. 6
    alpha: float  # free energy per methyl group, kT: F = alpha (m0 - m) + ligand energy, Eq. 5
    m0: float  # methylation level at which the methyl part of F vanishes (methyl groups per receptor)
    K_i: float  # ligand dissociation constant of the inactive receptor (Tar), mM
    K_a: float  # ligand dissociation constant of the active receptor (Tar), mM
    K_R: float  # methylation rate (CheR), 1/s: dm/dt = K_R (1 - a) - K_B a, Eq. 7
    K_B: float  # demethylation rate (CheB), 1/s
    beta: float  # CheY-P per unit kinase activity, uM: Yp = beta a
    omega0: float  # motor switching attempt rate, 1/s: k = omega0 exp(+-dG), Eq. 8
    g0: float  # motor free-energy constant, kT: dG = g0/4 - (g1/2) Yp / (Yp + K_D)
    g1: float  # motor free-energy gain, kT
    K_D: float  # CheY-P dissociation constant of the motor, uM
    w_tsr: float  # mixed Tar/Tsr cluster (extension): Tsr fraction w; 0 for one species (the paper's)
    K_i_tsr: float  # mixed cluster: K_i' of Tsr, mM (1 and unused when w_tsr = 0)
    K_a_tsr: float  # mixed cluster: K_a' of Tsr, mM (1 and unused when w_tsr = 0)

    @property
    def mixed(self) -> bool:
        """A mixed receptor cluster (extension): the ligand energy is pathway.mixed_energy."""
        return self.w_tsr > 0.0


class FreeGroups(NamedTuple):
    """The swimming constants of the free-cell groups (scenario ``free_bacteria``), one (G,) float
    array each, row g for group g (FreeCells.group); setup._free_group derives them."""

    v_run: np.ndarray  # swimming speed while running, um/s
    v_tumble: np.ndarray  # swimming speed while tumbling, um/s
    D_r: np.ndarray  # rotational diffusion coefficient while running, rad^2/s (0: straight runs)
    angle_mean: np.ndarray  # tumble angle, mean of the normal folded to [0, pi], rad
    angle_sd: np.ndarray  # tumble angle, s.d. of that normal, rad
    diff_cos: np.ndarray  # cos(theta), theta = arccos(exp(-2 D_r dt)) the per-step rotational-diffusion turn
    diff_sin: np.ndarray  # sin(theta) of that turn
    D_brown: np.ndarray  # translational diffusion coefficient, um^2/s (0 unless Brownian, an extension)


class WallRules(NamedTuple):
    """The wall rules of the six faces of the box, encoded for the kernels (order x_low, x_high,
    y_low, y_high, z_low, z_high; model/walls.py encode_walls); (6,) arrays. Not config.Walls,
    the scenario's section they are encoded from."""

    rule: np.ndarray  # int64 walls.REFLECT / TRAP / STICKY
    residence: np.ndarray  # float, s: a sticky wall's holding time (fixed), or its mean (exponential)
    distribution: np.ndarray  # int64 walls.HOLD_FIXED / HOLD_EXPONENTIAL: the law of a sticky hold


class Box(NamedTuple):
    """The domain: config.Box encoded by model/walls.py encode_box (module docs)."""

    has_box: bool  # False: unbounded (the limits are infinite, no wall pass)
    low: np.ndarray  # (3,) lower corner, um
    high: np.ndarray  # (3,) upper corner, um


# columns of the per-bead propulsion array ``Swimmers.prop`` (S, 6): the fields of Propulsion
F_RUN, F_TUMBLE, T_RUN, T_TUMBLE, OSC_F, OSC_T = range(6)


class Propulsion(NamedTuple):
    """Force and motor torque of an attached bacterium (paper Eq. 1-2, Table 1; model/propulsion.py,
    whose sign convention this follows), one float array each with a row per bacterium (or per
    bead: Swimmers.prop's columns, in this order): config.Propulsion encoded (module docs)."""

    f_run: np.ndarray  # propulsive force while running, pN, along the cell axis e
    f_tumble: np.ndarray  # propulsive force while tumbling, pN
    t_run: np.ndarray  # motor reaction torque on the body while running, pN um, along +e
    t_tumble: np.ndarray  # its magnitude while tumbling, pN um, applied along -e (the motor reverses)
    osc_f: np.ndarray  # RMS of the force direction's perpendicular wobble relative to |f| (0: none)
    osc_t: np.ndarray  # the same for the torque direction (0: none)

    @classmethod
    def from_columns(cls, prop: np.ndarray) -> "Propulsion":
        """From an (n, 6) array with the columns F_RUN ... OSC_T (Swimmers.prop, or its rows per cell)."""
        return cls(*(np.ascontiguousarray(prop[:, k]) for k in (F_RUN, F_TUMBLE, T_RUN, T_TUMBLE, OSC_F, OSC_T)))


class Swimmers(NamedTuple):
    """Microswimmers: S beads with B attached bacteria in all (body frame: r, e, u, w). The swimmer
    kernel takes this record itself; the options' arrays are in their own records
    (:attr:`State.options`).

    Immutable: the arrays change in place, never by reassignment (the kernels' driver keeps them).
    Built by name (``Swimmers(**arrays)``), never by position."""

    pos: var("(S, 3)", "um", "bead centre", dynamic=True)
    quat: var("(S, 4)", "1", "orientation (w, x, y, z), body -> lab", dynamic=True)
    radius: var("(S,)", "um", "bead radius R")
    mu_t: var("(S,)", "um/(pN s)", "translational mobility 1/(6 pi eta R) (over a drag factor)")
    mu_r: var("(S,)", "1/(pN um s)", "rotational mobility 1/(8 pi eta R^3) (over a drag factor)")
    prop: var("(S, 6)", "pN, pN um, 1", "force/torque magnitudes and oscillation (columns F_RUN ... OSC_T)")
    offsets: var("(S + 1,)", "1", "int64: bead s owns the bacteria offsets[s]:offsets[s + 1]")
    trap: var("(S,)", "1", "int8 walls.NONE / HELD / STUCK", dynamic=True)
    trap_face: var("(S,)", "1", "int8 face index while trapped", dynamic=True)
    release: var("(S,)", "s", "end of a sticky hold", dynamic=True)
    bstart: var("(S,)", "1", "uint64 start state of each bead's own random stream (Brownian kicks)")
    r: var("(B, 3)", "um", "attachment point, body frame")
    e: var("(B, 3)", "1", "cell axis (a moving frame: the bundle's direction), body frame", dynamic=True, frames=True)
    u: var("(B, 3)", "1", "perpendicular basis vector 1", dynamic=True, frames=True)
    w: var("(B, 3)", "1", "perpendicular basis vector 2 (e x u)", dynamic=True, frames=True)
    sense: var("(B, 3)", "um", "body-frame point where the cell senses the ligand: r, or 0 (shared signalling)")
    m: var("(B,)", "1", "methylation level", dynamic=True)
    motor: var("(B,)", "1", "int8 0 = run, 1 = tumble", dynamic=True)
    a: var("(B,)", "1", "kinase activity of the last step", dynamic=True)
    hazard: var("(B,)", "1", "integrated switching hazard left before the next switch", dynamic=True)
    start: var("(B,)", "1", "uint64 start state of each bacterium's random stream")

    @property
    def owner(self) -> np.ndarray:
        """(B,) index of the bead each attached bacterium belongs to."""
        return np.repeat(np.arange(len(self.radius)), np.diff(self.offsets))


class FreeCells(NamedTuple):
    """Free-swimming bacteria, F rows each; the free-cell kernel takes this record itself."""

    pos: var("(F, 3)", "um", "position", dynamic=True)
    e: var("(F, 3)", "1", "heading, unit", dynamic=True)
    group: var("(F,)", "1", "int16 the cell's group: its row of Params.groups (FreeGroups)")
    trap: var("(F,)", "1", "int8 walls.NONE / HELD / STUCK", dynamic=True)
    trap_face: var("(F,)", "1", "int8 face index while trapped", dynamic=True)
    release: var("(F,)", "s", "end of a sticky hold", dynamic=True)
    m: var("(F,)", "1", "methylation level", dynamic=True)
    motor: var("(F,)", "1", "int8 0 = run, 1 = tumble", dynamic=True)
    a: var("(F,)", "1", "kinase activity of the last step", dynamic=True)
    hazard: var("(F,)", "1", "integrated switching hazard left before the next switch", dynamic=True)
    start: var("(F,)", "1", "uint64 start state of each cell's random stream")
    bstart: var("(F,)", "1", "uint64 start state of each cell's body stream (Brownian kicks)")


def copy_record(record):
    """A copy of a record of arrays (and scalars), field by field."""
    return record._make(x.copy() if isinstance(x, np.ndarray) else x for x in record)


@dataclass
class Params:
    """Constants of a run (derived from the scenario by setup.make_params)."""

    dt: float  # time step, s
    key: np.uint64  # run key of the counter-based random numbers
    pathway: Pathway  # the signalling pathway of every cell
    ligand: Ligand  # the ligand field (model/fields.py)
    box: Box  # the domain
    walls_swim: WallRules  # the faces' rules for microswimmers
    walls_free: WallRules  # ... and for free cells (the box's free_bacteria_walls, or the same)
    groups: FreeGroups  # swimming constants of each free-cell group
    shortest_hold: float  # s, shortest sticky-wall hold (inf without sticky walls)
    ligand_grid: np.ndarray = field(default_factory=lambda: np.zeros((2, 2, 2)))  # (nx, ny, nz) mM of a grid field

    @property
    def has_box(self) -> bool:
        return self.box.has_box

    @property
    def low(self) -> np.ndarray:
        return self.box.low

    @property
    def high(self) -> np.ndarray:
        return self.box.high

    def event_slots(self, n_steps: int) -> int:
        """Events one body can log in n_steps: a trap and a release per hold, plus a trap.

        Exact for fixed holds; for exponential holds (sized at a tenth of the mean) an overflow
        is possible and is reported with a warning.
        """
        if not math.isfinite(self.shortest_hold):
            return 2
        return 4 + 2 * int(np.ceil(n_steps * self.dt / self.shortest_hold))


@dataclass
class State:
    """The population at one step: the core records, and each physical option's own record (its
    arrays, constant or dynamic, declared in its model module; engine/options.py), by option name."""

    swimmers: Swimmers
    free: FreeCells
    step: int = 0  # global step index: time = step * dt
    options: dict = field(default_factory=dict)  # option name -> its record (engine.options.OPTIONS)
    # arrays derived from the constant parts (per-cell propulsion, work blocks, event buffers),
    # made by the kernels' driver on first use; not part of the state proper (not copied, not saved)
    scratch: dict = field(default_factory=dict, repr=False, compare=False)

    def copy(self) -> "State":
        options = {name: copy_record(rec) for name, rec in self.options.items()}
        return State(copy_record(self.swimmers), copy_record(self.free), self.step, options)

    @property
    def n_bodies(self) -> int:
        return len(self.swimmers.radius) + len(self.free.m)

    @property
    def n_bacteria(self) -> int:
        return len(self.swimmers.m) + len(self.free.m)
