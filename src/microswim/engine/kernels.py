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
named records (state.py's Pathway, Box, Walls, FreeGroups, Propulsion and this module's Env,
Beads, Cells, FreeArrays, Events and options), built once per run by :func:`_swimmer_call` and
:func:`_free_call`. The kernels read the records' fields by name into locals before the parallel
loop; inside it, the block work arrays' rows are named constants (GEO_*, FT_*, PH_*, ...).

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

import numba
import numpy as np
from numba import njit, prange

from ..model.brownian import kick_normals
from ..model.fields import UNIFORM, is_general, ligand_at, linear_at
from ..model.flagella import attachment_flow, relax_bundle
from ..model.hydro import wall_factors
from ..model.magnetic import field_at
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
from ..model.rotations import perpendicular_basis, quat_from_rotvec, quat_mul, quat_normalize, quat_rotate, turn
from ..model.tumbles import SLOT_SWIVEL, swivel_frame
from ..model.walls import EVENT_RELEASE, EVENT_TRAP, EXPONENTIAL, HELD, NONE, REFLECT, STICKY, STUCK, TRAP
from ..numerics import codegen  # noqa: F401  (sets LLVM's interleave count before the kernels compile)
from ..numerics.rng import SLOT_EXTRA, SLOT_FORCE, SLOT_SWITCH, SLOT_TORQUE, SLOTS, normal_pair, uniform
from ..numerics.vecmath import sincos_2pi, vexp, vlog
from .state import EVENT_DTYPE, Box, FreeGroups, Params, Pathway, Propulsion, State, Walls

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
                    release[b] = t + (-res[face] * math.log(u_res) if dist[face] == EXPONENTIAL else res[face])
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


class Env(NamedTuple):
    """The run's time step and the fields the cells feel (Params' own arrays)."""

    dt: float  # time step, s
    fpar: np.ndarray  # ligand field (fields.py: kind code, then its parameters)
    fgrid: np.ndarray  # (nx, ny, nz) grid field, mM (extension; a dummy otherwise)
    bfield: np.ndarray  # magnetic field B(t) (magnetic.py; extension, zeros without)


class Events(NamedTuple):
    """Wall-event buffers of n bodies with room for K events each (the kernels zero ``n``)."""

    time: np.ndarray  # (n, K) float: time of the event, s
    face: np.ndarray  # (n, K) int8: face 0-5 (state.Walls' order)
    code: np.ndarray  # (n, K) int8: walls.EVENT_TRAP / EVENT_RELEASE
    n: np.ndarray  # (n,) int64: events body b logged in the call (may exceed K: lost, warned)


class Beads(NamedTuple):
    """The microswimmers' bead arrays the kernel reads or updates (state.Swimmers' arrays, S rows)."""

    pos: np.ndarray  # (S, 3) bead centre, um (updated)
    quat: np.ndarray  # (S, 4) orientation (w, x, y, z), body -> lab (updated)
    radius: np.ndarray  # (S,) bead radius R, um
    mu_t: np.ndarray  # (S,) translational mobility 1/(6 pi eta R), um/(pN s)
    mu_r: np.ndarray  # (S,) rotational mobility 1/(8 pi eta R^3), 1/(pN um s)
    trap: np.ndarray  # (S,) int8 walls.NONE / HELD / STUCK (updated)
    trap_face: np.ndarray  # (S,) int8 face while trapped (updated)
    release: np.ndarray  # (S,) end of a sticky hold, s (updated)
    mag: np.ndarray  # (S, 3) body-frame magnetic moment, pN um / mT (extension)
    diff_t: np.ndarray  # (S,) translational diffusion coefficient, um^2/s (extension)
    diff_r: np.ndarray  # (S,) rotational diffusion coefficient, rad^2/s (extension)
    bstart: np.ndarray  # (S,) uint64 start state of each bead's random stream (Brownian kicks)
    whyd: np.ndarray  # (S,) 1.0 where the bead feels the walls' hydrodynamics (extension), else 0.0
    offsets: np.ndarray  # (S + 1,) int64: bead s owns the cells offsets[s]:offsets[s + 1]
    blocks: np.ndarray  # int64 bead boundaries of the work blocks (swimmer_blocks)


class Cells(NamedTuple):
    """The attached bacteria's arrays (state.Swimmers' arrays, B rows; body frame)."""

    r: np.ndarray  # (B, 3) attachment point, um
    e: np.ndarray  # (B, 3) cell axis, unit (soft flagella: the bundle's direction, updated)
    u: np.ndarray  # (B, 3) perpendicular basis vector 1 (updated with e)
    w: np.ndarray  # (B, 3) perpendicular basis vector 2, e x u (updated with e)
    sense: np.ndarray  # (B, 3) point where the cell senses the ligand, um: r, or 0 (shared signalling)
    m: np.ndarray  # (B,) methylation level (updated)
    motor: np.ndarray  # (B,) int8 0 = run, 1 = tumble (updated)
    a: np.ndarray  # (B,) kinase activity of the last step (updated)
    hazard: np.ndarray  # (B,) switching hazard left before the next switch (updated)
    start: np.ndarray  # (B,) uint64 start state of each cell's random stream
    osc_rho: np.ndarray  # (B,) OU wobble: exp(-dt / tau_c) per step (extension; 0: white noise)
    osc_sig: np.ndarray  # (B,) OU wobble: sqrt(1 - rho^2)
    osc: np.ndarray  # (B, 4) OU wobble state: force z1, z2, torque z1, z2 (updated)
    soft: np.ndarray  # (B,) soft flagella rate c = 3 dt / (2 L), s/um (extension; 0: stiff)
    swivel: np.ndarray  # (B,) tumble swivel: s.d. sqrt(2 D dt) of a step's turn about r / |r|, rad (extension; 0: off)


class SwimmerOptions(NamedTuple):
    """Which extensions the swimmer kernel runs (each tested once per bead or per step)."""

    magnetic: bool  # torque (R m) x B(t) of the moments Beads.mag in Env.bfield
    brownian: bool  # thermal kicks with Beads.diff_t, diff_r from the streams Beads.bstart
    ou: bool  # Ornstein-Uhlenbeck wobbles z <- rho z + sig xi (Cells.osc_rho, osc_sig, osc)
    wallhyd: bool  # hydrodynamic wall corrections (hydro.py) where Beads.whyd is set
    soft: bool  # soft flagella: the bundle frames (e, u, w) turn toward their local flow
    swivel: bool  # tumble swivel: a tumbling cell's frame (e, u, w) turns about its surface normal (Cells.swivel)


class FreeArrays(NamedTuple):
    """The free cells' arrays (state.FreeCells', F rows)."""

    pos: np.ndarray  # (F, 3) position, um (updated)
    e: np.ndarray  # (F, 3) heading, unit (updated)
    group: np.ndarray  # (F,) int16 row of the FreeGroups record
    trap: np.ndarray  # (F,) int8 walls.NONE / HELD / STUCK (updated)
    trap_face: np.ndarray  # (F,) int8 face while trapped (updated)
    release: np.ndarray  # (F,) end of a sticky hold, s (updated)
    m: np.ndarray  # (F,) methylation level (updated)
    motor: np.ndarray  # (F,) int8 0 = run, 1 = tumble (updated)
    a: np.ndarray  # (F,) kinase activity of the last step (updated)
    hazard: np.ndarray  # (F,) switching hazard left (updated)
    start: np.ndarray  # (F,) uint64 start state of each cell's random stream
    bstart: np.ndarray  # (F,) uint64 start state of each cell's body stream (Brownian kicks)


class FreeOptions(NamedTuple):
    brownian: bool  # thermal kicks (a group with D_brown > 0; extension)
    bsize: int  # cells per work block (block_target)


class SwimmerCall(NamedTuple):
    """The swimmer kernel's arguments after (n_steps, step0): the argument list, written once."""

    env: Env
    path: Pathway
    box: Box
    walls: Walls
    beads: Beads
    cells: Cells
    prop: Propulsion  # per attached cell
    ev: Events
    opts: SwimmerOptions


class FreeCall(NamedTuple):
    """The free-cell kernel's arguments after (n_steps, step0)."""

    env: Env
    path: Pathway
    box: Box
    walls: Walls
    groups: FreeGroups
    cells: FreeArrays
    ev: Events
    opts: FreeOptions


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
# draw slots 1-3 of a body stream in a step (slot 0 is c itself): the uniforms of the free cells'
# three translational kick normals, as brownian.kick_normals draws its z0, z1, z2
_KICK_U1, _KICK_U2, _KICK_U3 = np.uint64(1), np.uint64(2), np.uint64(3)


@njit(**_OPTS)
def _linear_field(fpar):
    """The linear field's parameters (fields.linear_at; fpar[1:9] in fields.encode_field's layout)
    as eight scalars, for the vectorised ligand pass."""
    return fpar[1], fpar[2], fpar[3], fpar[4], fpar[5], fpar[6], fpar[7], fpar[8]


@njit(**_OPTS)
def _uniform_energy(path, fpar):
    """The ligand energy of a uniform field of fpar[1] mM (every cell's, when the field is uniform)."""
    if path.w_tsr > 0.0:
        return mixed_energy(fpar[1], path.K_i, path.K_a, path.w_tsr, path.K_i_tsr, path.K_a_tsr)
    return ligand_energy(fpar[1], path.K_i, path.K_a)


BLOCK = 256  # bacteria per batch: the unit of parallel work and of the vectorised passes
NORMALS_BATCH = 64  # at least this many wobble draws per vectorised Box-Muller pass (several steps of a small block)


@njit(parallel=True, **_OPTS)
def advance_swimmers(n_steps, step0, env, path, box, walls, beads, cells, prop, ev, opts):
    """Advance S microswimmers by n_steps (see setup.py for the order of a step).

    Records (:class:`SwimmerCall`): ``env`` dt and fields, ``path`` the pathway, ``box`` and
    ``walls`` the domain, ``beads`` and ``cells`` the state, ``prop`` each cell's propulsion,
    ``ev`` the event buffers, ``opts`` the extensions (docs/extensions.md), each behind a flag
    tested once per bead, off by default: ``magnetic``: the torque (R m) x B(t) of the moments
    ``beads.mag`` in the field ``env.bfield``; ``brownian``: thermal kicks with the diffusion
    coefficients ``beads.diff_t``, ``diff_r`` from the bead streams ``bstart``; ``ou``: the wobble
    normals become Ornstein-Uhlenbeck, z <- rho z + sig xi, with the state ``cells.osc``; ``soft``:
    soft flagella, each bundle frame (e, u, w) turns toward its local flow at the rate
    ``cells.soft`` (flagella.py) and is written back at the end of the call; ``swivel``: a
    tumbling cell's frame turns about its surface normal by ``cells.swivel`` times a normal draw
    per step (tumbles.py), also written back; ``cells.sense`` the
    body-frame sensing points (r, or 0 for shared signalling).

    Work is split into blocks of whole beads (``beads.blocks``: bead boundaries, about
    :func:`block_target` bacteria each: BLOCK, fewer in a small population), fixed by the
    population, not by the thread count. Within a block each step runs
    passes over contiguous arrays that vectorise (the linear field at each cell, the pathway, the
    random draws and Box-Muller, for several steps at once in small blocks, the oscillated forces
    and torques, with vecmath's exp/log/sincos), then a scalar pass over the beads.
    """
    # The records' fields as plain locals, read by name here, outside the parallel loop: an array
    # taken from a record inside the step loop touches its reference count there, and the threads
    # then serialise on it (see the module docs); the loops below are those of the flat signature.
    dt, fpar, fgrid, bfield = env.dt, env.fpar, env.fgrid, env.bfield
    N, alpha, m0, K_i, K_a = path.N, path.alpha, path.m0, path.K_i, path.K_a
    K_R, K_B, beta, omega0, g0, g1, K_D = path.K_R, path.K_B, path.beta, path.omega0, path.g0, path.g1, path.K_D
    w_tsr, K_i_tsr, K_a_tsr = path.w_tsr, path.K_i_tsr, path.K_a_tsr
    has_box, low, high = box.has_box, box.low, box.high
    rules, res, dist = walls.rule, walls.residence, walls.distribution
    pos, quat, radius, mu_t, mu_r = beads.pos, beads.quat, beads.radius, beads.mu_t, beads.mu_r
    trap, trap_face, release, offsets, blocks = beads.trap, beads.trap_face, beads.release, beads.offsets, beads.blocks
    mag, diff_t, diff_r, bstart, whyd = beads.mag, beads.diff_t, beads.diff_r, beads.bstart, beads.whyd
    r, e, u, w, sense = cells.r, cells.e, cells.u, cells.w, cells.sense
    m, motor, a, hazard, start = cells.m, cells.motor, cells.a, cells.hazard, cells.start
    osc_rho, osc_sig, osc, soft, swivel = cells.osc_rho, cells.osc_sig, cells.osc, cells.soft, cells.swivel
    f_run, f_tumble, t_run, t_tumble = prop.f_run, prop.f_tumble, prop.t_run, prop.t_tumble
    osc_fr, osc_tq = prop.osc_f, prop.osc_t
    ev_t, ev_face, ev_code, ev_n = ev.time, ev.face, ev.code, ev.n
    magnetic, brownian, ou, wallhyd, soft_any = opts.magnetic, opts.brownian, opts.ou, opts.wallhyd, opts.soft
    swivel_any = opts.swivel
    uniform_field, general_field, mixed = fpar[0] == UNIFORM, is_general(fpar), w_tsr > 0.0
    lig0 = _uniform_energy(path, fpar)
    f1, f2, f3, f4, f5, f6, f7, f8 = _linear_field(fpar)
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
        osz, rho_b, sig_b = osc[b0:b1].copy(), osc_rho[b0:b1].copy(), osc_sig[b0:b1].copy()
        sk = soft[b0:b1].copy()
        sv = swivel[b0:b1].copy()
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
                        L = ligand_at(fpar, fgrid, pos[s, 0] + lx, pos[s, 1] + ly, pos[s, 2] + lz, t0)
                        lig[i - b0] = mixed_energy(L, K_i, K_a, w_tsr, K_i_tsr, K_a_tsr)
            elif general_field:  # extension fields: any kind, at the time t0
                for s in range(s0, s1):
                    qw, qx, qy, qz = quat[s, 0], quat[s, 1], quat[s, 2], quat[s, 3]
                    for i in range(offsets[s], offsets[s + 1]):
                        lx, ly, lz = quat_rotate(qw, qx, qy, qz, sense[i, 0], sense[i, 1], sense[i, 2])
                        L = ligand_at(fpar, fgrid, pos[s, 0] + lx, pos[s, 1] + ly, pos[s, 2] + lz, t0)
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
            # pass 2'' (extension): Ornstein-Uhlenbeck wobbles, z = rho z_last + sqrt(1 - rho^2) xi
            # (Cells.osc's four columns are zz's four rows, in the same order)
            if ou:
                for q in range(nb):
                    rq, sq_ = rho_b[q], sig_b[q]
                    for c4 in range(ZZ_ROWS):
                        zq = rq * osz[q, c4] + sq_ * zz[c4, zo + q]
                        zz[c4, zo + q] = zq
                        osz[q, c4] = zq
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
            # pass 2''' (extension): tumble swivel, a tumbling cell's frame turns about its surface
            # normal by sqrt(2 D dt) xi (tumbles.py), after this step's force and torque, for the next
            if swivel_any:
                for q in range(nb):
                    if mo[q] == TUMBLE and sv[q] > 0.0:
                        xi, _ = normal_pair(
                            uniform(st[q], c + np.uint64(SLOT_SWIVEL)), uniform(st[q], c + np.uint64(SLOT_SWIVEL + 1))
                        )
                        (
                            geo[GEO_E, q],
                            geo[GEO_E + 1, q],
                            geo[GEO_E + 2, q],
                            geo[GEO_U, q],
                            geo[GEO_U + 1, q],
                            geo[GEO_U + 2, q],
                            geo[GEO_W, q],
                            geo[GEO_W + 1, q],
                            geo[GEO_W + 2, q],
                        ) = swivel_frame(
                            geo[GEO_R, q],
                            geo[GEO_R + 1, q],
                            geo[GEO_R + 2, q],
                            geo[GEO_E, q],
                            geo[GEO_E + 1, q],
                            geo[GEO_E + 2, q],
                            geo[GEO_U, q],
                            geo[GEO_U + 1, q],
                            geo[GEO_U + 2, q],
                            geo[GEO_W, q],
                            geo[GEO_W + 1, q],
                            geo[GEO_W + 2, q],
                            sv[q] * xi,
                        )
            # pass 3: the beads
            Bx = By = Bz = 0.0
            if magnetic:
                Bx, By, Bz = field_at(bfield, t0)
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
                vx, vy, vz = quat_rotate(qw, qx, qy, qz, Fx, Fy, Fz)
                ox, oy, oz = quat_rotate(qw, qx, qy, qz, Tx, Ty, Tz)
                if magnetic:
                    mx, my, mz = quat_rotate(qw, qx, qy, qz, mag[s, 0], mag[s, 1], mag[s, 2])
                    tx, ty, tz = cross(mx, my, mz, Bx, By, Bz)
                    ox, oy, oz = ox + tx, oy + ty, oz + tz
                # wall hydrodynamics (extension): diagonal mobility factors at the start of the step (1 without)
                wfx = wfy = wfz = gfx = gfy = gfz = 1.0
                dfx = dfy = dfz = 0.0
                if wallhyd and whyd[s] != 0.0:
                    wfx, wfy, wfz, dfx, dfy, dfz, gfx, gfy, gfz = wall_factors(
                        pos[s, 0], pos[s, 1], pos[s, 2], radius[s], low, high
                    )
                vx, vy, vz = mu_t[s] * wfx * vx, mu_t[s] * wfy * vy, mu_t[s] * wfz * vz
                ox, oy, oz = mu_r[s] * gfx * ox, mu_r[s] * gfy * oy, mu_r[s] * gfz * oz
                if soft_any:  # soft flagella (extension): bundles turn toward the flow at their attachment points
                    bvx, bvy, bvz = quat_rotate(qw, -qx, -qy, -qz, vx, vy, vz)
                    bwx, bwy, bwz = quat_rotate(qw, -qx, -qy, -qz, ox, oy, oz)
                    for q in range(offsets[s] - b0, offsets[s + 1] - b0):
                        if sk[q] > 0.0:
                            gx, gy, gz = attachment_flow(
                                bvx, bvy, bvz, bwx, bwy, bwz, geo[GEO_R, q], geo[GEO_R + 1, q], geo[GEO_R + 2, q]
                            )
                            (
                                geo[GEO_E, q],
                                geo[GEO_E + 1, q],
                                geo[GEO_E + 2, q],
                                geo[GEO_U, q],
                                geo[GEO_U + 1, q],
                                geo[GEO_U + 2, q],
                                geo[GEO_W, q],
                                geo[GEO_W + 1, q],
                                geo[GEO_W + 2, q],
                            ) = relax_bundle(
                                geo[GEO_E, q],
                                geo[GEO_E + 1, q],
                                geo[GEO_E + 2, q],
                                geo[GEO_U, q],
                                geo[GEO_U + 1, q],
                                geo[GEO_U + 2, q],
                                gx,
                                gy,
                                gz,
                                sk[q],
                            )
                ddx, ddy, ddz, dw, dxq, dyq, dzq = screw_motion(vx, vy, vz, ox, oy, oz, dt)
                px, py, pz = pos[s, 0] + ddx, pos[s, 1] + ddy, pos[s, 2] + ddz
                quat[s, 0], quat[s, 1], quat[s, 2], quat[s, 3] = quat_normalize(
                    *quat_mul(dw, dxq, dyq, dzq, qw, qx, qy, qz)
                )
                if brownian:
                    z0, z1, z2, z3, z4, z5 = kick_normals(bstart[s], c)
                    kt, kr = math.sqrt(2.0 * diff_t[s] * dt), math.sqrt(2.0 * diff_r[s] * dt)
                    # Ito drift kT div(M) dt of the position-dependent mobility (0 without walls' hydrodynamics)
                    px = px + kt * math.sqrt(wfx) * z0 + diff_t[s] * dfx * dt
                    py = py + kt * math.sqrt(wfy) * z1 + diff_t[s] * dfy * dt
                    pz = pz + kt * math.sqrt(wfz) * z2 + diff_t[s] * dfz * dt
                    bw, bx, by, bz = quat_from_rotvec(
                        kr * math.sqrt(gfx) * z3, kr * math.sqrt(gfy) * z4, kr * math.sqrt(gfz) * z5
                    )
                    quat[s, 0], quat[s, 1], quat[s, 2], quat[s, 3] = quat_normalize(
                        *quat_mul(bw, bx, by, bz, quat[s, 0], quat[s, 1], quat[s, 2], quat[s, 3])
                    )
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
        osc[b0:b1] = osz
        if soft_any or swivel_any:  # the frames moved (soft flagella, tumble swivel): write them back
            for q in range(nb):
                for d in range(3):
                    e[b0 + q, d] = geo[GEO_E + d, q]
                    u[b0 + q, d] = geo[GEO_U + d, q]
                    w[b0 + q, d] = geo[GEO_W + d, q]
    return _count(ev_n)


@njit(parallel=True, **_OPTS)
def advance_free(n_steps, step0, env, path, box, walls, groups, cells, ev, opts):
    """Advance F free bacteria by n_steps (see setup.py for the order of a step).

    Records (:class:`FreeCall`): ``env`` dt and fields, ``path`` the pathway, ``box`` and ``walls``
    the domain, ``groups`` the swimming constants per group, ``cells`` the state, ``ev`` the event
    buffers, ``opts`` (``brownian``, an extension, and ``bsize``).

    Blocks of ``opts.bsize`` cells (:func:`block_target`); per step a vectorised pass for the pathway,
    a scalar pass for the (rare) switches and tumble turns, a vectorised pass for rotational
    diffusion and the move, (with ``brownian``: a vectorised pass of thermal kicks from the body
    streams ``cells.bstart``) and a scalar pass for the cells that reached a wall. Each block works
    on private copies of its cells' state, positions and headings as component rows (``ph``: x, y,
    z, then the heading's x, y, z), written back at the end of the call.
    """
    # the records' fields as plain locals, outside the parallel loop (see advance_swimmers)
    dt, fpar, fgrid = env.dt, env.fpar, env.fgrid
    N, alpha, m0, K_i, K_a = path.N, path.alpha, path.m0, path.K_i, path.K_a
    K_R, K_B, beta, omega0, g0, g1, K_D = path.K_R, path.K_B, path.beta, path.omega0, path.g0, path.g1, path.K_D
    w_tsr, K_i_tsr, K_a_tsr = path.w_tsr, path.K_i_tsr, path.K_a_tsr
    has_box, low, high = box.has_box, box.low, box.high
    rules, res, dist = walls.rule, walls.residence, walls.distribution
    v_run, v_tumble, D_r = groups.v_run, groups.v_tumble, groups.D_r
    angle_mean, angle_sd = groups.angle_mean, groups.angle_sd
    diff_cos, diff_sin, D_brown = groups.diff_cos, groups.diff_sin, groups.D_brown
    pos, hd, group = cells.pos, cells.e, cells.group
    trap, trap_face, release = cells.trap, cells.trap_face, cells.release
    m, motor, a, hazard, start, bstart = cells.m, cells.motor, cells.a, cells.hazard, cells.start, cells.bstart
    ev_t, ev_face, ev_code, ev_n = ev.time, ev.face, ev.code, ev.n
    brownian, bsize = opts.brownian, opts.bsize
    uniform_field, general_field, mixed = fpar[0] == UNIFORM, is_general(fpar), w_tsr > 0.0
    lig0 = _uniform_energy(path, fpar)
    f1, f2, f3, f4, f5, f6, f7, f8 = _linear_field(fpar)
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
        bst = bstart[b0:b1].copy()
        ph = np.empty((PH_ROWS, nb))
        for q in range(nb):
            ev_n[b0 + q] = 0
            for d in range(3):
                ph[PH_POS + d, q] = pos[b0 + q, d]
                ph[PH_HEAD + d, q] = hd[b0 + q, d]
        lig = np.full(nb, lig0)
        # each cell's swimming constants as rows (constant during the call; no gathers in the loops)
        cp = np.empty((CP_ROWS, nb))
        kick = np.empty(nb)  # Brownian step s.d. sqrt(2 D dt), um
        for q in range(nb):
            g = group[b0 + q]
            kick[q] = math.sqrt(2.0 * D_brown[g] * dt)
            cp[CP_V_RUN, q] = v_run[g]
            cp[CP_V_TUMBLE, q] = v_tumble[g]
            cp[CP_DIFFUSES, q] = 1.0 if D_r[g] > 0.0 else 0.0
            cp[CP_COS, q] = diff_cos[g]
            cp[CP_SIN, q] = diff_sin[g]
        az = np.empty((AZ_ROWS, nb))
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
                    L = ligand_at(fpar, fgrid, ph[PH_POS, q], ph[PH_POS + 1, q], ph[PH_POS + 2, q], t0)
                    lig[q] = mixed_energy(L, K_i, K_a, w_tsr, K_i_tsr, K_a_tsr)
            elif general_field:  # extension fields: any kind, at the time t0
                for q in range(nb):
                    L = ligand_at(fpar, fgrid, ph[PH_POS, q], ph[PH_POS + 1, q], ph[PH_POS + 2, q], t0)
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
            # pass 2'': Brownian kicks (extension; vectorised), held cells stay, stuck ones slide
            if brownian:
                for q in range(nb):
                    sq = bst[q]
                    rad = math.sqrt(-2.0 * vlog(uniform(sq, c)))
                    sn, cs = sincos_2pi(uniform(sq, c + _KICK_U1))
                    rad2 = math.sqrt(-2.0 * vlog(uniform(sq, c + _KICK_U2)))
                    _, cs2 = sincos_2pi(uniform(sq, c + _KICK_U3))
                    tq = tr[q]
                    kq = kick[q] * np.float64(tq != HELD)
                    ax = tf[q] // 2
                    stuck = tq == STUCK
                    ph[PH_POS, q] += kq * rad * cs * np.float64(not (stuck and ax == 0))
                    ph[PH_POS + 1, q] += kq * rad * sn * np.float64(not (stuck and ax == 1))
                    ph[PH_POS + 2, q] += kq * rad2 * cs2 * np.float64(not (stuck and ax == 2))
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


def _collect(ev_t, ev_face, ev_code, ev_n, offset: int) -> np.ndarray:
    lost = int(np.maximum(ev_n - ev_t.shape[1], 0).sum())
    if lost:
        import warnings

        warnings.warn(
            f"{lost} wall events did not fit the event buffer and were not logged", RuntimeWarning, stacklevel=3
        )
    n = np.minimum(ev_n, ev_t.shape[1])
    rows = np.repeat(np.arange(len(n)), n)
    cols = np.arange(len(rows)) - np.repeat(np.cumsum(n) - n, n)
    out = np.empty(len(rows), EVENT_DTYPE)
    out["time"] = ev_t[rows, cols]
    out["body"] = rows + offset
    out["face"] = ev_face[rows, cols]
    out["code"] = ev_code[rows, cols]
    return out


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


def _event_buffer(state: State, key: str, n: int, K: int) -> Events:
    """The event buffers of n bodies with room for K events each, kept with the state (the same
    record while it is large enough; the kernels zero the counts)."""
    buf = state.scratch.get(key)
    if buf is None or buf.time.shape[1] < K:
        buf = state.scratch[key] = Events(
            np.zeros((n, K)), np.zeros((n, K), np.int8), np.zeros((n, K), np.int8), np.zeros(n, np.int64)
        )
    return buf


def _env(params: Params) -> Env:
    return Env(float(params.dt), params.fpar, params.fgrid, params.bfield)


def _swimmer_call(params: Params, state: State, ev: Events) -> tuple:
    """The swimmer kernel and its arguments after (n_steps, step0), a :class:`SwimmerCall`: fixed
    for a run (the state's arrays are updated in place, never replaced: its dataclasses are frozen).
    The serial kernel serves one block or one thread (numba's thread count when the run's first
    step is taken)."""
    sw = state.swimmers
    blocks = swimmer_blocks(sw.offsets)
    kernel = advance_swimmers if len(blocks) > 2 and numba.get_num_threads() > 1 else advance_swimmers_serial
    beads = Beads(
        sw.pos,
        sw.quat,
        sw.radius,
        sw.mu_t,
        sw.mu_r,
        sw.trap,
        sw.trap_face,
        sw.release,
        sw.mag,
        sw.diff_t,
        sw.diff_r,
        sw.bstart,
        sw.whyd,
        sw.offsets,
        blocks,
    )
    cells = Cells(
        sw.r,
        sw.e,
        sw.u,
        sw.w,
        sw.sense,
        sw.m,
        sw.motor,
        sw.a,
        sw.hazard,
        sw.start,
        sw.osc_rho,
        sw.osc_sig,
        sw.osc,
        sw.soft,
        sw.swivel,
    )
    opts = SwimmerOptions(
        magnetic=bool(sw.mag.any()),
        brownian=bool(sw.diff_t.any() or sw.diff_r.any()),
        ou=bool(sw.osc_rho.any()),
        wallhyd=bool(params.has_box and sw.whyd.any()),
        soft=bool(sw.soft.any()),
        swivel=bool(sw.swivel.any()),
    )
    return kernel, SwimmerCall(
        _env(params),
        params.pathway,
        params.box,
        params.walls_swim,
        beads,
        cells,
        Propulsion.from_columns(sw.prop[sw.owner]),
        ev,
        opts,
    )


def _free_call(params: Params, state: State, ev: Events) -> tuple:
    """The free-cell kernel and its arguments after (n_steps, step0), a :class:`FreeCall`, as
    :func:`_swimmer_call`."""
    fr = state.free
    bsize = block_target(len(fr.m))
    kernel = advance_free if len(fr.m) > bsize and numba.get_num_threads() > 1 else advance_free_serial
    cells = FreeArrays(
        fr.pos, fr.e, fr.group, fr.trap, fr.trap_face, fr.release, fr.m, fr.motor, fr.a, fr.hazard, fr.start, fr.bstart
    )
    opts = FreeOptions(brownian=bool((params.groups.D_brown > 0).any()), bsize=bsize)
    return kernel, FreeCall(_env(params), params.pathway, params.box, params.walls_free, params.groups, cells, ev, opts)


def _entry_point(kernel, args: tuple):
    """The compiled entry point of ``kernel`` for these argument types, which skips numba's type
    dispatch (about 1 us of the 5 us a call costs; it matters for one swimmer, called every 0.1 s
    of simulated time); the dispatcher itself where numba does not expose it."""
    try:
        return kernel.overloads[tuple(kernel.typeof_pyval(a) for a in args)].entry_point
    except (AttributeError, KeyError, TypeError):
        return kernel


_NO_EVENTS = np.empty(0, EVENT_DTYPE)  # shared (read-only) result of a call that logged nothing
_NO_EVENTS.flags.writeable = False


class PreparedCall(NamedTuple):
    """A kernel call made ready once per run and kept in ``state.scratch``: the parameters and event
    buffer it was made for (a new one of either makes it again), the compiled entry point and its
    arguments after ``(n_steps, step)``."""

    params: Params
    events: Events
    entry: object
    args: tuple


def _run(params: Params, state: State, n_steps: int, key: str, n: int, make, offset: int) -> np.ndarray:
    ev = _event_buffer(state, key + "_events", n, params.event_slots(n_steps))
    cached = state.scratch.get(key + "_call")
    if cached is None or cached.params is not params or cached.events is not ev:  # once per run (or a grown buffer)
        kernel, args = make(params, state, ev)
        logged = kernel(int(n_steps), int(state.step), *args)  # compiles or loads the kernel for these types
        entry = _entry_point(kernel, (int(n_steps), int(state.step), *args))
        state.scratch[key + "_call"] = PreparedCall(params, ev, entry, args)
    else:
        logged = cached.entry(int(n_steps), int(state.step), *cached.args)
    if logged:
        return _collect(*ev, offset)
    return _NO_EVENTS


def advance_numba(params: Params, state: State, n_steps: int) -> np.ndarray:
    """Run both kernels for n_steps from state.step; return the wall events (unsorted)."""
    S, F = len(state.swimmers.radius), len(state.free.m)
    if S and not F:
        return _run(params, state, n_steps, "swimmer", S, _swimmer_call, 0)
    if F and not S:
        return _run(params, state, n_steps, "free", F, _free_call, 0)
    out = [
        _run(params, state, n_steps, "swimmer", S, _swimmer_call, 0),
        _run(params, state, n_steps, "free", F, _free_call, S),
    ]
    return np.concatenate(out)
