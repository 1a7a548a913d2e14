"""The population's state as a struct of arrays, and the run's constant parameters.

Two kinds of body share the engine:

* microswimmers: S beads with B attached bacteria in all (``offsets`` gives each bead's slice
  of the bacterium arrays, CSR style);
* free bacteria: F cells, each its own body.

Global numbering (result files, random streams): bodies are the S beads then the F free cells;
bacteria are the B attached cells then the F free cells.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from typing import NamedTuple

import numpy as np

#: One wall event of the log: time (s), body index, face (0-5), code (walls.EVENT_*).
EVENT_DTYPE = np.dtype([("time", "f8"), ("body", "i8"), ("face", "i1"), ("code", "i1")])


class Pathway(NamedTuple):
    """The chemotaxis pathway's constants (paper Experimental Section, Eq. 5-8; model/pathway.py),
    one set for every cell.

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


class Walls(NamedTuple):
    """The wall rules of the six faces of the box (order x_low, x_high, y_low, y_high, z_low,
    z_high; model/walls.py); (6,) arrays."""

    rule: np.ndarray  # int64 walls.REFLECT / TRAP / STICKY
    residence: np.ndarray  # float, s: a sticky wall's holding time (fixed), or its mean (exponential)
    distribution: np.ndarray  # int64 walls.FIXED / EXPONENTIAL: the law of a sticky hold


class Box(NamedTuple):
    """The domain (model/walls.py encode_box)."""

    has_box: bool  # False: unbounded (the limits are infinite, no wall pass)
    low: np.ndarray  # (3,) lower corner, um
    high: np.ndarray  # (3,) upper corner, um


# columns of the per-bead propulsion array ``Swimmers.prop`` (S, 6): the fields of Propulsion
F_RUN, F_TUMBLE, T_RUN, T_TUMBLE, OSC_F, OSC_T = range(6)


class Propulsion(NamedTuple):
    """Force and motor torque of an attached bacterium (paper Eq. 1-2, Table 1; model/propulsion.py,
    whose sign convention this follows), one float array each with a row per bacterium (or per
    bead: Swimmers.prop's columns, in this order)."""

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


@dataclass(frozen=True)
class Swimmers:
    """Microswimmers. Body arrays have S rows, bacterium arrays B rows (body frame: r, e, u, w).

    Frozen: the arrays change in place, never by reassignment (the kernels' driver keeps them)."""

    pos: np.ndarray  # (S, 3) bead centre, um
    quat: np.ndarray  # (S, 4) orientation (w, x, y, z), body -> lab
    radius: np.ndarray  # (S,) bead radius R, um
    mu_t: np.ndarray  # (S,) 1/(6 pi eta R), um/(pN s)
    mu_r: np.ndarray  # (S,) 1/(8 pi eta R^3), 1/(pN um s)
    prop: np.ndarray  # (S, 6) force/torque magnitudes and oscillation (see F_RUN...)
    offsets: np.ndarray  # (S + 1,) int64: bead s owns bacteria offsets[s]:offsets[s+1]
    trap: np.ndarray  # (S,) int8 walls.NONE / HELD / STUCK
    trap_face: np.ndarray  # (S,) int8 face index while trapped
    release: np.ndarray  # (S,) s, end of a sticky hold
    r: np.ndarray  # (B, 3) attachment point, body frame, um
    e: np.ndarray  # (B, 3) cell axis (soft flagella: the bundle's current direction), body frame, unit
    u: np.ndarray  # (B, 3) perpendicular basis vector 1
    w: np.ndarray  # (B, 3) perpendicular basis vector 2 (e x u)
    m: np.ndarray  # (B,) methylation level
    motor: np.ndarray  # (B,) int8 0 = run, 1 = tumble
    a: np.ndarray  # (B,) kinase activity of the last step
    hazard: np.ndarray  # (B,) integrated switching hazard left before the next switch
    start: np.ndarray  # (B,) uint64 start state of each bacterium's random stream
    # extensions (docs/extensions.md); constant during a run, derived from the scenario by init
    sense: np.ndarray  # (B, 3) body-frame point where each cell senses the ligand: r, or 0 (shared signalling)
    mag: np.ndarray  # (S, 3) body-frame magnetic moment, pN um / mT (0 without)
    diff_t: np.ndarray  # (S,) translational diffusion coefficient, um^2/s (0 unless Brownian)
    diff_r: np.ndarray  # (S,) rotational diffusion coefficient, rad^2/s (0 unless Brownian)
    bstart: np.ndarray  # (S,) uint64 start state of each bead's own random stream (Brownian kicks)
    osc_rho: np.ndarray  # (B,) OU oscillation: exp(-dt / tau_c) per step (0: white noise, the paper's)
    osc_sig: np.ndarray  # (B,) OU oscillation: sqrt(1 - rho^2) (1: white noise)
    whyd: np.ndarray  # (S,) 1.0 where the bead feels the hydrodynamic wall corrections (hydro.py), else 0.0
    # (B, 4) OU oscillation state: the Gaussian wobble components (force z1, z2; torque z1, z2) of the last step
    osc: np.ndarray
    # (B,) soft flagella: c = 3 dt / (2 L), s/um, a bundle's tan(half angle to the flow) shrinks by
    # exp(-c |g|) per step (0: stiff, the paper's)
    soft: np.ndarray
    # (B,) tumble swivel: s.d. sqrt(2 D dt) of the angle, rad, by which a tumbling cell's frame turns per step
    # about its surface normal (D = propulsion.tumble_swivel_diffusion, rad^2/s; 0: off, the paper's)
    swivel: np.ndarray

    @property
    def owner(self) -> np.ndarray:
        """(B,) index of the bead each attached bacterium belongs to."""
        return np.repeat(np.arange(len(self.radius)), np.diff(self.offsets))


@dataclass(frozen=True)
class FreeCells:
    """Free-swimming bacteria, F rows each."""

    pos: np.ndarray  # (F, 3) position, um
    e: np.ndarray  # (F, 3) heading, unit
    group: np.ndarray  # (F,) int16 the cell's group: its row of Params.groups (FreeGroups)
    trap: np.ndarray  # (F,) int8 walls.NONE / HELD / STUCK
    trap_face: np.ndarray  # (F,) int8 face index while trapped
    release: np.ndarray  # (F,) s, end of a sticky hold
    m: np.ndarray  # (F,) methylation level
    motor: np.ndarray  # (F,) int8 0 = run, 1 = tumble
    a: np.ndarray  # (F,) kinase activity of the last step
    hazard: np.ndarray  # (F,) integrated switching hazard left before the next switch
    start: np.ndarray  # (F,) uint64 start state of each cell's random stream
    bstart: np.ndarray  # (F,) uint64 start state of each cell's body stream (Brownian kicks; extension)


DYNAMIC = {
    "Swimmers": ("pos", "quat", "trap", "trap_face", "release", "m", "motor", "a", "hazard", "osc", "e", "u", "w"),
    "FreeCells": ("pos", "e", "trap", "trap_face", "release", "m", "motor", "a", "hazard"),
}
# dynamic only with soft flagella or the tumble swivel (extensions): a checkpoint written before them may lack these
DYNAMIC_OPTIONAL = {"Swimmers": ("e", "u", "w"), "FreeCells": ()}


@dataclass
class Params:
    """Constants of a run (derived from the scenario by setup.make_params)."""

    dt: float  # time step, s
    key: np.uint64  # run key of the counter-based random numbers
    pathway: Pathway  # the signalling pathway of every cell
    fpar: np.ndarray  # ligand field, see fields.py (kind code, then its parameters)
    box: Box  # the domain
    walls_swim: Walls  # the faces' rules for microswimmers
    walls_free: Walls  # ... and for free cells (the box's free_bacteria_walls, or the same)
    groups: FreeGroups  # swimming constants of each free-cell group
    shortest_hold: float  # s, shortest sticky-wall hold (inf without sticky walls)
    bfield: np.ndarray  # (BFIELD_SIZE,) magnetic field B(t), see magnetic.py (zeros without; extension)
    fgrid: np.ndarray = field(default_factory=lambda: np.zeros((2, 2, 2)))  # (nx, ny, nz) grid field, mM (extension)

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
    swimmers: Swimmers
    free: FreeCells
    step: int = 0  # global step index: time = step * dt
    # arrays derived from the constant parts (per-cell propulsion, work blocks, event buffers),
    # made by the kernels' driver on first use; not part of the state proper (not copied, not saved)
    scratch: dict = field(default_factory=dict, repr=False, compare=False)

    def copy(self) -> "State":
        return State(
            Swimmers(**{f.name: getattr(self.swimmers, f.name).copy() for f in fields(Swimmers)}),
            FreeCells(**{f.name: getattr(self.free, f.name).copy() for f in fields(FreeCells)}),
            self.step,
        )

    @property
    def n_bodies(self) -> int:
        return len(self.swimmers.radius) + len(self.free.m)

    @property
    def n_bacteria(self) -> int:
        return len(self.swimmers.m) + len(self.free.m)
