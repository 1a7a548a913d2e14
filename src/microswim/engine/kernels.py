"""The fast path: numba kernels that run many steps between two recording points.

One kernel per kind of body, parallel over bodies (``prange``). Each body's steps run in
order inside one iteration and every random number is a counter-based draw (rng.py), so the
result does not depend on the number of threads. The physics is the same source as the
NumPy reference (pathway.py, rotations.py, mobility.py, propulsion.py, fields.py are
``register_jitable``; the ligand energy and the activity of the batched passes are pathway.py's
``ligand_energy_v`` and ``activity_from_energy_v``, the same source as the reference's
``ligand_energy`` and ``activity_from_energy`` with vecmath's log and exp); what differs is the
loop structure, the reductions and the walls.

Arguments: ``(n_steps, step0, *call)``, ``call`` a :class:`SwimmerCall` or :class:`FreeCall` of
named records (state.py's Pathway, Box, WallRules, FreeGroups, Propulsion, Swimmers, FreeCells,
this module's Events, and the active options' records), built once per run by
driver.py. These two functions are templates: engine/compose.py writes each run's kernel from
them and its active options' code (``# @option: PLACE`` lines, declared with the names each place
offers in :data:`SWIMMER_PLACES` and :data:`FREE_PLACES`). The kernels read the records'
fields by name into locals before the parallel loop; inside it, the block work arrays' rows are
named constants (GEO_*, FT_*, PH_*, ...).

What keeps them fast (each measured; see docs/performance.md): within a block every pass loops
from 0 over private arrays (component rows) so that LLVM vectorises it; a loop with many output
rows does not vectorise and is split; helpers called in the step loops take scalars, never
arrays (an array argument touches its reference count in every iteration, and the threads then
serialise on it). Names inside a ``prange`` body matter: reusing the ``prange`` index as an inner
loop variable, and once reusing an earlier inner loop's variable, made the threads run no faster
than one, silently, with unchanged results; ``benchmarks/bench_engine.py`` and
``benchmarks/bench_step.py --suite`` print the thread scaling: check it after editing a kernel.
"""

from __future__ import annotations

import math
import types
from typing import NamedTuple

import numpy as np
from numba import njit, prange

from ..model.fields import UNIFORM, Ligand, is_general, ligand_at, linear_at, linear_parameters
from ..model.mobility import screw_motion
from ..model.pathway import (
    activity_from_energy_v,
    ligand_energy,
    ligand_energy_v,
    methylation_rate,
    mixed_energy,
    motor_free_energy,
)
from ..model.propulsion import TUMBLE, cross, wobble
from ..model.rotations import perpendicular_basis, quat_mul, quat_normalize, quat_rotate, turn
from ..model.walls import EVENT_RELEASE, EVENT_TRAP, HELD, HOLD_EXPONENTIAL, NONE, REFLECT, STICKY, STUCK, TRAP
from ..numerics import codegen  # noqa: F401  (sets LLVM's interleave count before the kernels compile)
from ..numerics.rng import SLOT_EXTRA, SLOT_FORCE, SLOT_SWITCH, SLOT_TORQUE, SLOTS, normal_pair, uniform
from ..numerics.vecmath import sincos_2pi, vexp, vlog
from .state import Box, FreeCells, FreeGroups, Pathway, Propulsion, Swimmers, WallRules

_NSLOT = np.uint64(SLOTS)
_OPTS = dict(cache=True, nogil=True, error_model="numpy")


@njit(**_OPTS)
def _log_event(b, t, face, code, ev_t, ev_face, ev_code, ev_n):
    k = ev_n[b]
    if k < ev_t.shape[1]:
        ev_t[b, k] = t
        ev_face[b, k] = face
        ev_code[b, k] = code
    ev_n[b] = k + 1


@njit(**_OPTS)
def _walls(
    b,
    p,
    hd,
    radius,
    low,
    high,
    rules,
    res,
    dist,
    trap,
    trap_face,
    release,
    t,
    u_res,
    ev_t,
    ev_face,
    ev_code,
    ev_n,
    free_cell,
):
    """Apply the six faces to body b at position p (3 scalars); hd the heading (free cells).

    Returns the new position and heading as two 3-tuples."""
    px, py, pz = p
    hx, hy, hz = hd
    for axis in range(3):
        for side in range(2):
            face = 2 * axis + side
            x = px if axis == 0 else (py if axis == 1 else pz)
            if side == 0:
                bound = low[axis] + radius
                out = x < bound
            else:
                bound = high[axis] - radius
                out = x > bound
            if not out:
                continue
            flip = False
            if trap[b] != NONE:
                x = bound
            elif rules[face] == REFLECT:
                x = min(max(2.0 * bound - x, low[axis] + radius), high[axis] - radius)
                flip = free_cell
            else:
                x = bound
                trap[b] = HELD if rules[face] == TRAP else STUCK
                trap_face[b] = face
                if rules[face] == STICKY:
                    release[b] = t + (-res[face] * math.log(u_res) if dist[face] == HOLD_EXPONENTIAL else res[face])
                _log_event(b, t, face, EVENT_TRAP, ev_t, ev_face, ev_code, ev_n)
            if axis == 0:
                px = x
                hx = -hx if flip else hx
            elif axis == 1:
                py = x
                hy = -hy if flip else hy
            else:
                pz = x
                hz = -hz if flip else hz
    return (px, py, pz), (hx, hy, hz)


@njit(**_OPTS)
def _count(ev_n):
    """Events the kernel logged in all (the driver skips collecting when there are none)."""
    n = 0
    for b in range(ev_n.shape[0]):
        n += ev_n[b]
    return n


class Events(NamedTuple):
    """Wall-event buffers of n bodies with room for K events each (the kernels zero ``n``)."""

    time: np.ndarray  # (n, K) float: time of the event, s
    face: np.ndarray  # (n, K) int8: face 0-5 (state.Walls' order)
    code: np.ndarray  # (n, K) int8: walls.EVENT_TRAP / EVENT_RELEASE
    n: np.ndarray  # (n,) int64: events body b logged in the call (may exceed K: lost, warned)


class SwimmerCall(NamedTuple):
    """The swimmer kernel's arguments after (n_steps, step0): the argument list, written once."""

    dt: float  # time step, s
    ligand: Ligand  # the ligand field (model/fields.py; a record of scalars, so the parallel loops can take it)
    ligand_grid: np.ndarray  # (nx, ny, nz) mM of a grid field (fields.encode_grid; a dummy otherwise)
    path: Pathway
    box: Box
    walls: WallRules
    sw: Swimmers  # the state's own record, updated in place
    prop: Propulsion  # per attached cell
    blocks: np.ndarray  # int64 bead boundaries of the work blocks (swimmer_blocks)
    ev: Events
    opts: tuple  # the active options' records, in the order of engine/options.py (compose.py)


class FreeCall(NamedTuple):
    """The free-cell kernel's arguments after (n_steps, step0)."""

    dt: float  # time step, s
    ligand: Ligand  # the ligand field (model/fields.py; a record of scalars, so the parallel loops can take it)
    ligand_grid: np.ndarray  # (nx, ny, nz) mM of a grid field (fields.encode_grid; a dummy otherwise)
    path: Pathway
    box: Box
    walls: WallRules
    groups: FreeGroups
    fr: FreeCells  # the state's own record, updated in place
    ev: Events
    bsize: int  # cells per work block (block_target)
    opts: tuple  # the active options' records (compose.py)


# Rows of the blocks' work arrays. Each block keeps its cells' constants and intermediates as the
# rows of a few 2-D arrays ("component rows"): a loop over a row is contiguous and vectorises, and
# one array costs the vectoriser one runtime alias check where a record of 21 separate arrays
# would cost 21 (measured: many distinct arrays stop the vectoriser). So these are named row
# constants, not a record's fields; a vector's y and z rows follow its x row (+1, +2).
GEO_E, GEO_U, GEO_W, GEO_R = 0, 3, 6, 9  # geo: the cell axis e, basis u, w, attachment point r (body frame)
GEO_F_RUN, GEO_F_TUMBLE, GEO_T_RUN, GEO_T_TUMBLE, GEO_OSC_F, GEO_OSC_T = range(12, 18)  # geo: Propulsion's fields
GEO_SENSE = 18  # geo: the sensing point (body frame, um)
GEO_ROWS = 21
BP_QW, BP_QX, BP_QY, BP_QZ, BP_X, BP_Y, BP_Z = range(7)  # bp: each cell's bead pose (quaternion, centre)
BP_ROWS = 7
FT_F, FT_T, FT_ROWS = 0, 3, 6  # ft: each cell's force (pN) and torque (pN um), body frame
ZZ_F, ZZ_T, ZZ_ROWS = 0, 2, 4  # zz: the wobble normals (z1, z2) of the force, then of the torque
PH_POS, PH_HEAD, PH_ROWS = 0, 3, 6  # ph: a free cell's position (um) and heading
CP_V_RUN, CP_V_TUMBLE, CP_DIFFUSES, CP_COS, CP_SIN = range(5)  # cp: a free cell's swimming constants
CP_ROWS = 5
AZ_SIN, AZ_COS, AZ_ROWS = 0, 1, 2  # az: sin and cos of the rotational-diffusion azimuth


@njit(**_OPTS)
def _uniform_energy(path, ligand):
    """The ligand energy of a uniform field (every cell's, when the field is uniform)."""
    L = ligand.low
    if path.w_tsr > 0.0:
        return mixed_energy(L, path.K_i, path.K_a, path.w_tsr, path.K_i_tsr, path.K_a_tsr)
    return ligand_energy(L, path.K_i, path.K_a)


BLOCK = 256  # bacteria per batch: the unit of parallel work and of the vectorised passes
NORMALS_BATCH = 64  # at least this many wobble draws per vectorised Box-Muller pass (several steps of a small block)


# ------------------------------------------------------------------------------------------ places
# Where an option's code goes in the two templates below, and which of the kernel's names it may use
# there. An option's code at a place is a Python function whose arguments are the names it reads
# (model/option.py); engine/compose.py inlines its body at the place's ``# @option: NAME`` line and
# refuses a name the place does not offer, an assignment to one it does not let the code write, and
# a clash. tests/test_options.py holds these declarations against the templates' source (every name
# bound before its place) and against the table of docs/architecture.md, which is generated from them.


class Place(NamedTuple):
    """One place of a template kernel (its ``# @option: NAME`` line) and the names an option may use there.

    The code sees the names of the kernel's levels up to ``level`` (:class:`KernelPlaces`), and
    ``reads``; ``writes`` are the names it may assign (a scalar local such as ``Flx``) or write into
    (an array such as ``geo``), and read. Its own record's arrays it may always write into."""

    name: str
    level: str  # the loop it sits in: one of its KernelPlaces' levels
    where: str  # when it runs, for the docs
    reads: tuple[str, ...] = ()
    writes: tuple[str, ...] = ()


class KernelPlaces(NamedTuple):
    """The places of one template kernel, in the order of its source, and its levels: the loops the
    places sit in, outermost first, each with the names bound there that an option may read."""

    kernel: str  # "swimmer" or "free"
    levels: tuple[tuple[str, tuple[str, ...]], ...]  # (level, names), outermost first
    places: tuple[Place, ...]

    def place(self, name: str) -> Place | None:
        """The place called ``name`` (None if the kernel has none)."""
        return next((p for p in self.places if p.name == name), None)

    def readable(self, place: Place) -> frozenset:
        """Every kernel name an option's code may read at ``place``: its levels' names, reads and writes."""
        names = set(place.reads) | set(place.writes)
        for level, level_names in self.levels:
            names |= set(level_names)
            if level == place.level:
                break
        return frozenset(names)


_LOAD = ("Flx", "Fly", "Flz", "Tlx", "Tly", "Tlz")  # the bead's lab-frame force (pN) and torque (pN um)
_FACTORS = ("wfx", "wfy", "wfz", "gfx", "gfy", "gfz", "dfx", "dfy", "dfz")  # its mobility factors and slopes
_VELOCITY = ("vx", "vy", "vz", "ox", "oy", "oz")  # its lab-frame velocity (um/s) and angular velocity (rad/s)

SWIMMER_PLACES = KernelPlaces(
    kernel="swimmer",
    levels=(
        (
            "call",
            (
                *("n_steps", "step0", "dt", "ligand", "ligand_grid", "path", "box", "walls", "sw", "prop"),
                *("has_box", "low", "high", "pos", "quat", "radius", "mu_t", "mu_r", "trap", "offsets"),
                *("r", "e", "u", "w", "sense", "m", "motor", "a", "start"),
            ),
        ),
        (
            "block",
            (
                *("s0", "s1", "b0", "b1", "nb", "mm", "aa", "hh", "mo", "st", "geo", "ft", "zz", "KB"),
                *("GEO_E", "GEO_U", "GEO_W", "GEO_R", "GEO_SENSE", "FT_F", "FT_T", "ZZ_F", "ZZ_T", "ZZ_ROWS"),
            ),
        ),
        ("step", ("k", "step", "t0", "c")),
        ("bead", ("s", "qw", "qx", "qy", "qz")),
    ),
    places=(
        Place("setup", "call", "before the parallel loop"),
        Place("block", "block", "each block of cells, before its steps"),
        Place("wobble", "step", "after the step's wobble normals, `zz[:, zo:zo + nb]`", ("zo",), ("zz",)),
        Place("frames", "step", "after the cells' forces and torques `ft` (body frame)", (), ("geo",)),
        Place("step", "step", "each step, before the beads"),
        Place("load", "bead", "each mobile bead: its lab-frame load", (), _LOAD),
        Place("mobility", "bead", "its mobility factors: `wf*`, `gf*` (1) and `df*` (0)", _LOAD, _FACTORS),
        Place("velocity", "bead", "its lab-frame velocities", _LOAD + _FACTORS, (*_VELOCITY, "geo")),
        Place(
            "kick",
            "bead",
            "after the screw motion: its new position `p*` and `quat[s]`",
            _LOAD + _FACTORS + _VELOCITY,
            ("px", "py", "pz", "quat"),
        ),
        Place("writeback", "block", "each block, after its steps", (), ("e", "u", "w")),
    ),
)

FREE_PLACES = KernelPlaces(
    kernel="free",
    levels=(
        (
            "call",
            (
                *("n_steps", "step0", "dt", "ligand", "ligand_grid", "path", "box", "walls", "groups", "fr"),
                *("bsize", "has_box", "low", "high", "pos", "hd", "group", "trap", "m", "motor", "a", "start"),
            ),
        ),
        ("block", ("b0", "b1", "nb", "mm", "aa", "mo", "st", "tr", "tf", "ph", "PH_POS", "PH_HEAD")),
        ("step", ("k", "step", "t0", "c")),
    ),
    places=(
        Place("setup", "call", "before the parallel loop"),
        Place("block", "block", "each block of cells, before its steps"),
        Place("move", "step", "each step, after the swimming move (positions and headings in `ph`)", (), ("ph",)),
    ),
)


def frames_writeback(nb, b0, e, u, w, geo, GEO_E, GEO_U, GEO_W):
    """The kernel's own code at the swimmer kernel's ``writeback`` place while an active option moves
    the cells' frames (``Option.moves_frames``): the block's frames written back (engine/compose.py)."""
    for q in range(nb):
        for d in range(3):
            e[b0 + q, d] = geo[GEO_E + d, q]
            u[b0 + q, d] = geo[GEO_U + d, q]
            w[b0 + q, d] = geo[GEO_W + d, q]


@njit(parallel=True, **_OPTS)
def advance_swimmers(n_steps, step0, dt, ligand, ligand_grid, path, box, walls, sw, prop, blocks, ev, opts):
    """Advance S microswimmers by n_steps (see setup.py for the order of a step).

    The template of the paper's model (engine/compose.py): ``# @option: PLACE`` lines are where a
    physical option's code goes (model/option.py; :data:`SWIMMER_PLACES` declares the places and the
    names each offers); with every option off this function runs as it is.

    Records (:class:`SwimmerCall`): ``dt`` (s), ``ligand`` the field and ``ligand_grid`` a grid
    field's array, ``path`` the pathway, ``box`` and ``walls`` the domain, ``sw`` the state's own
    record (updated in place), ``prop`` each cell's propulsion, ``blocks`` the work blocks, ``ev``
    the event buffers, ``opts`` the active options' records (read by their code only).
    ``sw.sense`` holds the body-frame sensing points (r, or 0 for shared signalling).

    Work is split into blocks of whole beads (``blocks``: bead boundaries, about
    :func:`block_target` bacteria each: BLOCK, fewer in a small population), fixed by the
    population, not by the thread count. Within a block each step runs
    passes over contiguous arrays that vectorise (the linear field at each cell, the pathway, the
    random draws and Box-Muller, for several steps at once in small blocks, the oscillated forces
    and torques, with vecmath's exp/log/sincos), then a scalar pass over the beads.
    """
    # The records' fields as plain locals, read by name here, outside the parallel loop: an array
    # taken from a record inside the step loop touches its reference count there, and the threads
    # then serialise on it (see the module docs); the loops below are those of the flat signature.
    N, alpha, m0, K_i, K_a = path.N, path.alpha, path.m0, path.K_i, path.K_a
    K_R, K_B, beta, omega0, g0, g1, K_D = path.K_R, path.K_B, path.beta, path.omega0, path.g0, path.g1, path.K_D
    w_tsr, K_i_tsr, K_a_tsr = path.w_tsr, path.K_i_tsr, path.K_a_tsr
    has_box, low, high = box.has_box, box.low, box.high
    rules, res, dist = walls.rule, walls.residence, walls.distribution
    pos, quat, radius, mu_t, mu_r = sw.pos, sw.quat, sw.radius, sw.mu_t, sw.mu_r
    trap, trap_face, release, offsets = sw.trap, sw.trap_face, sw.release, sw.offsets
    r, e, u, w, sense = sw.r, sw.e, sw.u, sw.w, sw.sense
    m, motor, a, hazard, start = sw.m, sw.motor, sw.a, sw.hazard, sw.start
    f_run, f_tumble, t_run, t_tumble = prop.f_run, prop.f_tumble, prop.t_run, prop.t_tumble
    osc_fr, osc_tq = prop.osc_f, prop.osc_t
    ev_t, ev_face, ev_code, ev_n = ev.time, ev.face, ev.code, ev.n
    # @option: setup
    uniform_field, general_field, mixed = ligand.kind == UNIFORM, is_general(ligand), w_tsr > 0.0
    lig0 = _uniform_energy(path, ligand)
    f1, f2, f3, f4, f5, f6, f7, f8 = linear_parameters(ligand)
    for j in prange(blocks.shape[0] - 1):
        s0, s1 = blocks[j], blocks[j + 1]
        b0, b1 = offsets[s0], offsets[s1]
        nb = b1 - b0
        for s in range(s0, s1):
            ev_n[s] = 0
        lig = np.full(nb, lig0)
        # views of the block: loops indexed from 0 over views vectorise, offset loops do not
        # private copies of the block's state, written back at the end: views of the shared
        # arrays would make both threads update the same reference counts in the step loop
        mm, aa, hh = m[b0:b1].copy(), a[b0:b1].copy(), hazard[b0:b1].copy()
        mo, st = motor[b0:b1].copy(), start[b0:b1].copy()
        # constant during the call: the geometry and propulsion of each cell as the rows of one
        # array (component-contiguous), and the per-cell force/torque as the rows of another;
        # strided loads and many distinct arrays (runtime alias checks) stop the vectoriser
        geo = np.empty((GEO_ROWS, nb))  # e, u, w, r, the six propulsion constants, the sensing point
        for q in range(nb):
            for d in range(3):
                geo[GEO_E + d, q] = e[b0 + q, d]
                geo[GEO_U + d, q] = u[b0 + q, d]
                geo[GEO_W + d, q] = w[b0 + q, d]
                geo[GEO_R + d, q] = r[b0 + q, d]
                geo[GEO_SENSE + d, q] = sense[b0 + q, d]
            geo[GEO_F_RUN, q] = f_run[b0 + q]
            geo[GEO_F_TUMBLE, q] = f_tumble[b0 + q]
            geo[GEO_T_RUN, q] = t_run[b0 + q]
            geo[GEO_T_TUMBLE, q] = t_tumble[b0 + q]
            geo[GEO_OSC_F, q] = osc_fr[b0 + q]
            geo[GEO_OSC_T, q] = osc_tq[b0 + q]
        bp = np.empty((BP_ROWS, nb))  # each cell's bead pose in the step (quaternion, centre), for the ligand pass
        ft = np.empty((FT_ROWS, nb))
        # the wobble normals of KB steps at a time: one vectorised pass over KB * nb draws, so that
        # small blocks (a single swimmer) vectorise across steps instead of across cells
        KB = max(1, min(n_steps, (NORMALS_BATCH + nb - 1) // nb))
        zz = np.empty((ZZ_ROWS, KB * nb))
        stf = np.empty(KB * nb, np.uint64)  # the stream of each draw, tiled over the batch's steps
        cf = np.empty(KB * nb, np.uint64)  # the draw counter of each draw's step
        for kb in range(KB):
            for q in range(nb):
                stf[kb * nb + q] = st[q]
        # @option: block
        for k in range(n_steps):
            step = step0 + k
            t0 = step * dt
            c = np.uint64(step) * _NSLOT
            # pass 0: releases, and the ligand at each cell's lab position
            for s in range(s0, s1):
                if trap[s] == STUCK and t0 >= release[s] - 0.5 * dt:
                    trap[s] = NONE
                    _log_event(s, t0, trap_face[s], EVENT_RELEASE, ev_t, ev_face, ev_code, ev_n)
            if mixed and not uniform_field:  # mixed receptor cluster (extension), any field kind
                for s in range(s0, s1):
                    qw, qx, qy, qz = quat[s, 0], quat[s, 1], quat[s, 2], quat[s, 3]
                    for i in range(offsets[s], offsets[s + 1]):
                        lx, ly, lz = quat_rotate(qw, qx, qy, qz, sense[i, 0], sense[i, 1], sense[i, 2])
                        L = ligand_at(ligand, ligand_grid, pos[s, 0] + lx, pos[s, 1] + ly, pos[s, 2] + lz, t0)
                        lig[i - b0] = mixed_energy(L, K_i, K_a, w_tsr, K_i_tsr, K_a_tsr)
            elif general_field:  # extension fields: any kind, at the time t0
                for s in range(s0, s1):
                    qw, qx, qy, qz = quat[s, 0], quat[s, 1], quat[s, 2], quat[s, 3]
                    for i in range(offsets[s], offsets[s + 1]):
                        lx, ly, lz = quat_rotate(qw, qx, qy, qz, sense[i, 0], sense[i, 1], sense[i, 2])
                        L = ligand_at(ligand, ligand_grid, pos[s, 0] + lx, pos[s, 1] + ly, pos[s, 2] + lz, t0)
                        lig[i - b0] = ligand_energy_v(L, K_i, K_a)
            elif not uniform_field:  # the linear field: each cell's bead pose as rows, then one vectorised pass
                for s in range(s0, s1):
                    qw, qx, qy, qz = quat[s, 0], quat[s, 1], quat[s, 2], quat[s, 3]
                    px, py, pz = pos[s, 0], pos[s, 1], pos[s, 2]
                    for q in range(offsets[s] - b0, offsets[s + 1] - b0):
                        bp[BP_QW, q], bp[BP_QX, q], bp[BP_QY, q], bp[BP_QZ, q] = qw, qx, qy, qz
                        bp[BP_X, q], bp[BP_Y, q], bp[BP_Z, q] = px, py, pz
                for q in range(nb):
                    lx, ly, lz = quat_rotate(
                        bp[BP_QW, q],
                        bp[BP_QX, q],
                        bp[BP_QY, q],
                        bp[BP_QZ, q],
                        geo[GEO_SENSE, q],
                        geo[GEO_SENSE + 1, q],
                        geo[GEO_SENSE + 2, q],
                    )
                    L = linear_at(f1, f2, f3, f4, f5, f6, f7, f8, bp[BP_X, q] + lx, bp[BP_Y, q] + ly, bp[BP_Z, q] + lz)
                    lig[q] = ligand_energy_v(L, K_i, K_a)
            # pass 1: the pathway (vectorised). Written out here and in advance_free on purpose: a
            # shared helper taking the arrays (even inline="always") brings reference counting into
            # the step loop, and the threads then serialise on it (measured: 2 threads = 1 thread);
            # the formulas are pathway.py's, on scalars
            for q in range(nb):
                ai = activity_from_energy_v(mm[q], lig[q], N, alpha, m0)
                aa[q] = ai
                mm[q] += dt * methylation_rate(ai, K_R, K_B)
            # the hazard in a loop of its own: the chain m -> a -> m of the next step is the latency
            # bound of a small block, and its cells' chains overlap better without the second exp
            for q in range(nb):
                dG = motor_free_energy(beta * aa[q], g0, g1, K_D)
                hh[q] -= dt * omega0 * vexp((2.0 * mo[q] - 1.0) * dG)
            # pass 1': switches (rare)
            for q in range(nb):
                if hh[q] <= 0.0:
                    hh[q] = -math.log(uniform(st[q], c + np.uint64(SLOT_SWITCH)))
                    mo[q] = 1 - mo[q]
            # pass 2: Box-Muller normals of the force and torque wobbles of this and the next KB - 1
            # steps (vectorised; the draws are counter-based, so they do not depend on the state)
            kk = k % KB
            zo = kk * nb  # this step's columns of zz
            if kk == 0:
                nk = min(KB, n_steps - k)
                nj = nk * nb
                for kq in range(nk):  # (not jj // nb: a 64-bit division per draw cost more than the draws)
                    ck = np.uint64(step + kq) * _NSLOT
                    for q in range(nb):
                        cf[kq * nb + q] = ck
                for jj in range(nj):
                    sq, cj = stf[jj], cf[jj]
                    rad = math.sqrt(-2.0 * vlog(uniform(sq, cj + np.uint64(SLOT_FORCE))))
                    sn, cs = sincos_2pi(uniform(sq, cj + np.uint64(SLOT_FORCE + 1)))
                    zz[ZZ_F, jj] = rad * cs
                    zz[ZZ_F + 1, jj] = rad * sn
                    rad = math.sqrt(-2.0 * vlog(uniform(sq, cj + np.uint64(SLOT_TORQUE))))
                    sn, cs = sincos_2pi(uniform(sq, cj + np.uint64(SLOT_TORQUE + 1)))
                    zz[ZZ_T, jj] = rad * cs
                    zz[ZZ_T + 1, jj] = rad * sn
            # @option: wobble
            # pass 2': the oscillated force, then the torque, of every cell, body frame (two loops: one
            # with six output rows does not vectorise)
            for q in range(nb):
                tb = np.float64(mo[q])  # 0 run, 1 tumble: blends, not branches
                fmag = (1.0 - tb) * geo[GEO_F_RUN, q] + tb * geo[GEO_F_TUMBLE, q]
                osc_f = geo[GEO_OSC_F, q]
                ex, ey, ez = geo[GEO_E, q], geo[GEO_E + 1, q], geo[GEO_E + 2, q]
                dx, dy, dz = wobble(
                    ex,
                    ey,
                    ez,
                    geo[GEO_U, q],
                    geo[GEO_U + 1, q],
                    geo[GEO_U + 2, q],
                    geo[GEO_W, q],
                    geo[GEO_W + 1, q],
                    geo[GEO_W + 2, q],
                    zz[ZZ_F, zo + q],
                    zz[ZZ_F + 1, zo + q],
                    osc_f,
                )
                kf = np.float64(osc_f == 0.0)  # no oscillation: exactly e
                ft[FT_F, q] = fmag * (kf * ex + (1.0 - kf) * dx)
                ft[FT_F + 1, q] = fmag * (kf * ey + (1.0 - kf) * dy)
                ft[FT_F + 2, q] = fmag * (kf * ez + (1.0 - kf) * dz)
            for q in range(nb):
                tb = np.float64(mo[q])
                tsig = (1.0 - tb) * geo[GEO_T_RUN, q] - tb * geo[GEO_T_TUMBLE, q]
                osc_t = geo[GEO_OSC_T, q]
                ex, ey, ez = geo[GEO_E, q], geo[GEO_E + 1, q], geo[GEO_E + 2, q]
                qx, qy, qz = wobble(
                    ex,
                    ey,
                    ez,
                    geo[GEO_U, q],
                    geo[GEO_U + 1, q],
                    geo[GEO_U + 2, q],
                    geo[GEO_W, q],
                    geo[GEO_W + 1, q],
                    geo[GEO_W + 2, q],
                    zz[ZZ_T, zo + q],
                    zz[ZZ_T + 1, zo + q],
                    osc_t,
                )
                kt = np.float64(osc_t == 0.0)
                cx, cy, cz = cross(
                    geo[GEO_R, q], geo[GEO_R + 1, q], geo[GEO_R + 2, q], ft[FT_F, q], ft[FT_F + 1, q], ft[FT_F + 2, q]
                )
                ft[FT_T, q] = cx + tsig * (kt * ex + (1.0 - kt) * qx)
                ft[FT_T + 1, q] = cy + tsig * (kt * ey + (1.0 - kt) * qy)
                ft[FT_T + 2, q] = cz + tsig * (kt * ez + (1.0 - kt) * qz)
            # @option: frames
            # pass 3: the beads
            # @option: step
            for s in range(s0, s1):
                Fx = Fy = Fz = Tx = Ty = Tz = 0.0
                for q in range(offsets[s] - b0, offsets[s + 1] - b0):
                    Fx += ft[FT_F, q]
                    Fy += ft[FT_F + 1, q]
                    Fz += ft[FT_F + 2, q]
                    Tx += ft[FT_T, q]
                    Ty += ft[FT_T + 1, q]
                    Tz += ft[FT_T + 2, q]
                if trap[s] != NONE:
                    continue
                qw, qx, qy, qz = quat[s, 0], quat[s, 1], quat[s, 2], quat[s, 3]
                # the lab-frame load on the bead: force Fl and torque Tl (about its centre)
                Flx, Fly, Flz = quat_rotate(qw, qx, qy, qz, Fx, Fy, Fz)
                Tlx, Tly, Tlz = quat_rotate(qw, qx, qy, qz, Tx, Ty, Tz)
                # @option: load
                # the bead's mobility factors: 1 (the bare bead's), the place for an option to change them;
                # with dF/dx (0 here), the drift an option's Brownian kick needs where they vary in space
                wfx = wfy = wfz = gfx = gfy = gfz = 1.0
                dfx = dfy = dfz = 0.0  # noqa: F841  (read by the options' code, e.g. brownian)
                # @option: mobility
                vx, vy, vz = mu_t[s] * wfx * Flx, mu_t[s] * wfy * Fly, mu_t[s] * wfz * Flz
                ox, oy, oz = mu_r[s] * gfx * Tlx, mu_r[s] * gfy * Tly, mu_r[s] * gfz * Tlz
                # @option: velocity
                ddx, ddy, ddz, dw, dxq, dyq, dzq = screw_motion(vx, vy, vz, ox, oy, oz, dt)
                px, py, pz = pos[s, 0] + ddx, pos[s, 1] + ddy, pos[s, 2] + ddz
                quat[s, 0], quat[s, 1], quat[s, 2], quat[s, 3] = quat_normalize(
                    *quat_mul(dw, dxq, dyq, dzq, qw, qx, qy, qz)
                )
                # @option: kick
                R = radius[s]
                if has_box and not (
                    low[0] + R <= px <= high[0] - R
                    and low[1] + R <= py <= high[1] - R
                    and low[2] + R <= pz <= high[2] - R
                ):
                    u_res = uniform(start[offsets[s]], c + np.uint64(SLOT_EXTRA))
                    (px, py, pz), _ = _walls(
                        s,
                        (px, py, pz),
                        (0.0, 0.0, 0.0),
                        R,
                        low,
                        high,
                        rules,
                        res,
                        dist,
                        trap,
                        trap_face,
                        release,
                        (step + 1) * dt,
                        u_res,
                        ev_t,
                        ev_face,
                        ev_code,
                        ev_n,
                        False,
                    )
                pos[s, 0], pos[s, 1], pos[s, 2] = px, py, pz
        m[b0:b1] = mm
        a[b0:b1] = aa
        hazard[b0:b1] = hh
        motor[b0:b1] = mo
        # @option: writeback
    return _count(ev_n)


@njit(parallel=True, **_OPTS)
def advance_free(n_steps, step0, dt, ligand, ligand_grid, path, box, walls, groups, fr, ev, bsize, opts):
    """Advance F free bacteria by n_steps (see setup.py for the order of a step).

    A template, as :func:`advance_swimmers` (Brownian kicks, for example, go at ``move``).

    Records (:class:`FreeCall`): ``dt`` (s), ``ligand`` the field and ``ligand_grid`` a grid field's
    array, ``path`` the pathway, ``box`` and ``walls`` the domain, ``groups`` the swimming constants
    per group, ``fr`` the state's own record, ``ev`` the event buffers, ``bsize`` the block size,
    ``opts`` the active options' records.

    Blocks of ``bsize`` cells (:func:`block_target`); per step a vectorised pass for the pathway,
    a scalar pass for the (rare) switches and tumble turns, a vectorised pass for rotational
    diffusion and the move, the options' code at ``move``, and a scalar pass for the cells that
    reached a wall. Each block works
    on private copies of its cells' state, positions and headings as component rows (``ph``: x, y,
    z, then the heading's x, y, z), written back at the end of the call.
    """
    # the records' fields as plain locals, outside the parallel loop (see advance_swimmers)
    N, alpha, m0, K_i, K_a = path.N, path.alpha, path.m0, path.K_i, path.K_a
    K_R, K_B, beta, omega0, g0, g1, K_D = path.K_R, path.K_B, path.beta, path.omega0, path.g0, path.g1, path.K_D
    w_tsr, K_i_tsr, K_a_tsr = path.w_tsr, path.K_i_tsr, path.K_a_tsr
    has_box, low, high = box.has_box, box.low, box.high
    rules, res, dist = walls.rule, walls.residence, walls.distribution
    v_run, v_tumble, D_r = groups.v_run, groups.v_tumble, groups.D_r
    angle_mean, angle_sd = groups.angle_mean, groups.angle_sd
    diff_cos, diff_sin = groups.diff_cos, groups.diff_sin
    pos, hd, group = fr.pos, fr.e, fr.group
    trap, trap_face, release = fr.trap, fr.trap_face, fr.release
    m, motor, a, hazard, start = fr.m, fr.motor, fr.a, fr.hazard, fr.start
    ev_t, ev_face, ev_code, ev_n = ev.time, ev.face, ev.code, ev.n
    # @option: setup
    uniform_field, general_field, mixed = ligand.kind == UNIFORM, is_general(ligand), w_tsr > 0.0
    lig0 = _uniform_energy(path, ligand)
    f1, f2, f3, f4, f5, f6, f7, f8 = linear_parameters(ligand)
    F = pos.shape[0]
    for j in prange((F + bsize - 1) // bsize):
        b0 = j * bsize
        b1 = min(F, b0 + bsize)
        nb = b1 - b0
        # private copies of the block's state (written back at the end): loops over them, indexed
        # from 0, vectorise, and the threads share no reference counts in the step loop
        mm, aa, hz_ = m[b0:b1].copy(), a[b0:b1].copy(), hazard[b0:b1].copy()
        mo, st = motor[b0:b1].copy(), start[b0:b1].copy()
        tr, tf, rl = trap[b0:b1].copy(), trap_face[b0:b1].copy(), release[b0:b1].copy()
        ph = np.empty((PH_ROWS, nb))
        for q in range(nb):
            ev_n[b0 + q] = 0
            for d in range(3):
                ph[PH_POS + d, q] = pos[b0 + q, d]
                ph[PH_HEAD + d, q] = hd[b0 + q, d]
        lig = np.full(nb, lig0)
        # each cell's swimming constants as rows (constant during the call; no gathers in the loops)
        cp = np.empty((CP_ROWS, nb))
        for q in range(nb):
            g = group[b0 + q]
            cp[CP_V_RUN, q] = v_run[g]
            cp[CP_V_TUMBLE, q] = v_tumble[g]
            cp[CP_DIFFUSES, q] = 1.0 if D_r[g] > 0.0 else 0.0
            cp[CP_COS, q] = diff_cos[g]
            cp[CP_SIN, q] = diff_sin[g]
        az = np.empty((AZ_ROWS, nb))
        # @option: block
        for k in range(n_steps):
            step = step0 + k
            t0 = step * dt
            c = np.uint64(step) * _NSLOT
            # pass 0: releases from sticky walls (heading turned away from the wall)
            for q in range(nb):
                if tr[q] == STUCK and t0 >= rl[q] - 0.5 * dt:
                    tr[q] = NONE
                    f = tf[q]
                    ax = PH_HEAD + f // 2
                    ph[ax, q] = abs(ph[ax, q]) if f % 2 == 0 else -abs(ph[ax, q])
                    _log_event(b0 + q, t0, f, EVENT_RELEASE, ev_t, ev_face, ev_code, ev_n)
            # pass 1: the ligand energy and the pathway (vectorised)
            if mixed and not uniform_field:  # mixed receptor cluster (extension), any field kind
                for q in range(nb):
                    L = ligand_at(ligand, ligand_grid, ph[PH_POS, q], ph[PH_POS + 1, q], ph[PH_POS + 2, q], t0)
                    lig[q] = mixed_energy(L, K_i, K_a, w_tsr, K_i_tsr, K_a_tsr)
            elif general_field:  # extension fields: any kind, at the time t0
                for q in range(nb):
                    L = ligand_at(ligand, ligand_grid, ph[PH_POS, q], ph[PH_POS + 1, q], ph[PH_POS + 2, q], t0)
                    lig[q] = ligand_energy_v(L, K_i, K_a)
            elif not uniform_field:
                for q in range(nb):
                    L = linear_at(f1, f2, f3, f4, f5, f6, f7, f8, ph[PH_POS, q], ph[PH_POS + 1, q], ph[PH_POS + 2, q])
                    lig[q] = ligand_energy_v(L, K_i, K_a)
            for q in range(nb):
                ai = activity_from_energy_v(mm[q], lig[q], N, alpha, m0)
                aa[q] = ai
                mm[q] += dt * methylation_rate(ai, K_R, K_B)
                dG = motor_free_energy(beta * ai, g0, g1, K_D)
                hz_[q] -= dt * omega0 * vexp((2.0 * mo[q] - 1.0) * dG)
            # pass 1': switches, and the turn of a run -> tumble switch (rare)
            for q in range(nb):
                if hz_[q] > 0.0:
                    continue
                hz_[q] = -math.log(uniform(st[q], c + np.uint64(SLOT_SWITCH)))
                mo[q] = 1 - mo[q]
                if mo[q] != TUMBLE:
                    continue
                g = group[b0 + q]
                z1, _ = normal_pair(
                    uniform(st[q], c + np.uint64(SLOT_TORQUE)), uniform(st[q], c + np.uint64(SLOT_TORQUE + 1))
                )
                theta = abs(angle_mean[g] + angle_sd[g] * z1) % (2.0 * math.pi)
                if theta > math.pi:
                    theta = 2.0 * math.pi - theta
                phi = 2.0 * math.pi * uniform(st[q], c + np.uint64(SLOT_EXTRA))
                hx, hy, hz = ph[PH_HEAD, q], ph[PH_HEAD + 1, q], ph[PH_HEAD + 2, q]
                ux, uy, uz, wx, wy, wz = perpendicular_basis(hx, hy, hz)
                ph[PH_HEAD, q], ph[PH_HEAD + 1, q], ph[PH_HEAD + 2, q] = turn(
                    hx, hy, hz, ux, uy, uz, wx, wy, wz, math.cos(theta), math.sin(theta), math.cos(phi), math.sin(phi)
                )
            # pass 2: azimuths of the rotational-diffusion turns (vectorised)
            for q in range(nb):
                az[AZ_SIN, q], az[AZ_COS, q] = sincos_2pi(uniform(st[q], c + np.uint64(SLOT_FORCE)))
            # pass 2': rotational diffusion while running, renormalise, move
            for q in range(nb):
                hx, hy, hz = ph[PH_HEAD, q], ph[PH_HEAD + 1, q], ph[PH_HEAD + 2, q]
                tb = np.float64(mo[q])  # 0 run, 1 tumble: blends, not branches
                ux, uy, uz, wx, wy, wz = perpendicular_basis(hx, hy, hz)
                nx, ny, nz = turn(
                    hx, hy, hz, ux, uy, uz, wx, wy, wz, cp[CP_COS, q], cp[CP_SIN, q], az[AZ_COS, q], az[AZ_SIN, q]
                )
                kd = (1.0 - tb) * cp[CP_DIFFUSES, q]
                hx, hy, hz = kd * nx + (1.0 - kd) * hx, kd * ny + (1.0 - kd) * hy, kd * nz + (1.0 - kd) * hz
                nrm = 1.0 / math.sqrt(hx * hx + hy * hy + hz * hz)
                hx, hy, hz = hx * nrm, hy * nrm, hz * nrm
                ph[PH_HEAD, q], ph[PH_HEAD + 1, q], ph[PH_HEAD + 2, q] = hx, hy, hz
                tq = tr[q]
                speed = ((1.0 - tb) * cp[CP_V_RUN, q] + tb * cp[CP_V_TUMBLE, q]) * np.float64(tq != HELD) * dt
                ax = tf[q] // 2
                stuck = tq == STUCK
                ph[PH_POS, q] += speed * hx * np.float64(not (stuck and ax == 0))
                ph[PH_POS + 1, q] += speed * hy * np.float64(not (stuck and ax == 1))
                ph[PH_POS + 2, q] += speed * hz * np.float64(not (stuck and ax == 2))
            # @option: move
            # pass 3: walls, for the cells outside the box's interior
            if not has_box:
                continue
            for q in range(nb):
                px, py, pz = ph[PH_POS, q], ph[PH_POS + 1, q], ph[PH_POS + 2, q]
                if low[0] <= px <= high[0] and low[1] <= py <= high[1] and low[2] <= pz <= high[2]:
                    continue
                heading = (ph[PH_HEAD, q], ph[PH_HEAD + 1, q], ph[PH_HEAD + 2, q])
                u_res = uniform(st[q], c + np.uint64(SLOT_EXTRA + 1))
                (px, py, pz), (hx, hy, hz) = _walls(
                    q,
                    (px, py, pz),
                    heading,
                    0.0,
                    low,
                    high,
                    rules,
                    res,
                    dist,
                    tr,
                    tf,
                    rl,
                    (step + 1) * dt,
                    u_res,
                    ev_t[b0:b1],
                    ev_face[b0:b1],
                    ev_code[b0:b1],
                    ev_n[b0:b1],
                    True,
                )
                ph[PH_POS, q], ph[PH_POS + 1, q], ph[PH_POS + 2, q] = px, py, pz
                ph[PH_HEAD, q], ph[PH_HEAD + 1, q], ph[PH_HEAD + 2, q] = hx, hy, hz
        for q in range(nb):
            for d in range(3):
                pos[b0 + q, d] = ph[PH_POS + d, q]
                hd[b0 + q, d] = ph[PH_HEAD + d, q]
        m[b0:b1] = mm
        a[b0:b1] = aa
        hazard[b0:b1] = hz_
        motor[b0:b1] = mo
        trap[b0:b1] = tr
        trap_face[b0:b1] = tf
        release[b0:b1] = rl
    return _count(ev_n)


MIN_BLOCK = 32  # the smallest block a small population is cut into
SMALL_BLOCKS = 4  # ... and into about this many (an even number: two threads share them evenly)


def block_target(n_bacteria: int) -> int:
    """Bacteria per block (whole beads, or free cells): BLOCK, or for a population under 4 BLOCK
    about a quarter of it (at least MIN_BLOCK), so that two threads have blocks to share (the
    motion study's 90 beads of 1-3 cells, 181 cells, ran as one block, on one thread whatever the
    thread count; docs/performance.md: 2 threads 9.2e6 -> 1.39e7 bacterium-steps/s, 1 thread 8%
    slower). A function of the population only, never of the thread count; results do not depend
    on it (every cell's arithmetic and draws are the same in any block)."""
    return int(min(BLOCK, max(MIN_BLOCK, -(-n_bacteria // SMALL_BLOCKS))))


def swimmer_blocks(offsets: np.ndarray, target: int | None = None) -> np.ndarray:
    """Bead boundaries of blocks of whole beads with about ``target`` bacteria each (default
    :func:`block_target` of the population)."""
    if target is None:
        target = block_target(int(offsets[-1]))
    counts = np.diff(offsets)
    bounds = [0]
    acc = 0
    for s, n in enumerate(counts):
        if acc and acc + n > target:
            bounds.append(s)
            acc = 0
        acc += n
    bounds.append(len(counts))
    return np.array(bounds, dtype=np.int64)


def _renamed(fn, name: str):
    """A copy of the Python function fn under another name. numba's on-disk cache names its files
    after the function's qualified name and first line, not its compile flags: a serial compile of
    the same function would share the parallel one's cache entry, and whichever was compiled last
    would then be loaded for both (a swarm ran on one thread after a single-swimmer run)."""
    g = types.FunctionType(fn.__code__, fn.__globals__, name, fn.__defaults__, fn.__closure__)
    g.__qualname__ = name
    g.__doc__ = fn.__doc__
    return g


# the same kernels without threads, for populations of one block and for one thread (no thread
# start-up per call; LLVM also optimises the serial loop better: ~20% faster on one thread)
advance_swimmers_serial = njit(**_OPTS)(_renamed(advance_swimmers.py_func, "advance_swimmers_serial"))
advance_free_serial = njit(**_OPTS)(_renamed(advance_free.py_func, "advance_free_serial"))
