"""The plain NumPy reference of the time step, beside the numba kernels.

One step at a time over the whole population with array operations (per-bead sums with
``np.bincount``); the same physics functions and the same counter-based random numbers as
the kernels, so the two agree to rounding, noise included. Slow; for tests and for reading.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..model.fields import field_values
from ..model.mobility import screw_motion
from ..model.pathway import (
    activity_from_energy,
    leaving_rate,
    ligand_energy,
    methylation_rate,
    mixed_energy,
    spend_hazard,
)
from ..model.propulsion import RUN, TUMBLE, cross, nominal, wobble
from ..model.rotations import perpendicular_basis, quat_mul, quat_normalize, quat_rotate, turn
from ..model.walls import EVENT_RELEASE, HELD, NONE, STUCK, apply_walls
from ..numerics.rng import SLOT_EXTRA, SLOT_FORCE, SLOT_SWITCH, SLOT_TORQUE, counter, normal_pair, uniform
from .options import active, numpy_hooks
from .state import EVENT_DTYPE, FreeCells, FreeGroups, Params, Pathway, Propulsion, State, Swimmers


class SwimmerStep(NamedTuple):
    """What the reference's swimmer step offers an option's NumPy hook at a place (the kernel's places,
    the kernel's quantities): ``hook(step, record)`` returns the step with the fields it changes
    replaced (``step._replace(force=...)``), or the step itself. Fields the step has not reached are None."""

    params: Params
    sw: Swimmers  # the state's own record (a hook may turn its frames e, u, w in place)
    step: int  # the step's index
    t0: float  # its start time, s
    slot: int | None = None  # wobble: the column of the normals, 0 the force's, 2 the torque's
    z1: np.ndarray | None = None  # wobble: (B,) this step's wobble normals of that column
    z2: np.ndarray | None = None
    Q: np.ndarray | None = None  # load on: (S, 4) the beads' orientations at the start of the step
    force: np.ndarray | None = None  # load on: (S, 3) lab-frame force on each bead, pN
    torque: np.ndarray | None = None  # load on: (S, 3) lab-frame torque about its centre, pN um
    fac: np.ndarray | None = None  # mobility on: (S, 9) hydro.wall_factors' columns; None: the bare bead's
    v: np.ndarray | None = None  # velocity on: (S, 3) lab-frame velocity, um/s
    om: np.ndarray | None = None  # velocity on: (S, 3) lab-frame angular velocity, rad/s
    mobile: np.ndarray | None = None  # velocity on: (S,) bool, not held by a wall
    d: np.ndarray | None = None  # kick: (S, 3) the screw motion's displacement, um
    qn: np.ndarray | None = None  # kick: (S, 4) the orientations after it


class FreeStep(NamedTuple):
    """What the reference's free-cell step offers an option's hook at ``move`` (after the swimming move)."""

    params: Params
    fr: FreeCells  # the state's own record (a hook moves fr.pos in place)
    groups: FreeGroups  # each cell's group constants (one row per cell)
    step: int
    stuck: np.ndarray  # the cells stuck to a wall (indices): they slide along it only


def _draw(start, step, slot):
    # an array: wrapping uint64 arithmetic, no scalar overflow warning
    return uniform(start, np.full(1, counter(step, slot)))


def _pathway(m, motor, a, hazard, start, L, p: Pathway, dt, step):
    """Vectorised pathway step in place; returns the mask of run->tumble switches."""
    if p.mixed:  # mixed Tar/Tsr cluster (extension)
        lig = mixed_energy(L, p.K_i, p.K_a, p.w_tsr, p.K_i_tsr, p.K_a_tsr)
    else:
        lig = ligand_energy(L, p.K_i, p.K_a)
    ai = activity_from_energy(m, lig, p.N, p.alpha, p.m0)
    a[:] = ai
    m += dt * methylation_rate(ai, p.K_R, p.K_B)
    hazard[:] = spend_hazard(hazard, leaving_rate(p.beta * ai, motor, p.omega0, p.g0, p.g1, p.K_D), dt)
    switch = hazard <= 0.0
    hazard[switch] = -np.log(_draw(start[switch], step, SLOT_SWITCH))
    motor[switch] = 1 - motor[switch]
    return switch & (motor == TUMBLE)


def _release(trap, release, trap_face, t0, dt, offset):
    done = (trap == STUCK) & (t0 >= release - 0.5 * dt)
    trap[done] = NONE
    return done, [(t0, int(b) + offset, int(trap_face[b]), EVENT_RELEASE) for b in np.flatnonzero(done)]


def _step_swimmers(p: Params, state: State, step: int, opts: tuple) -> list:
    """One step of the microswimmers, with the active options' NumPy code at the kernel's places."""
    sw = state.swimmers
    hooks = lambda place: numpy_hooks(opts, state, place)  # noqa: E731
    dt = p.dt
    t0 = step * dt
    at = SwimmerStep(p, sw, step, t0)
    _, events = _release(sw.trap, sw.release, sw.trap_face, t0, dt, 0)
    owner = sw.owner
    S = len(sw.radius)
    q = sw.quat[owner]
    lab = np.stack(quat_rotate(q[:, 0], q[:, 1], q[:, 2], q[:, 3], sw.sense[:, 0], sw.sense[:, 1], sw.sense[:, 2]), 1)
    lab = lab + sw.pos[owner]
    L = field_values(p.ligand, p.ligand_grid, lab[:, 0], lab[:, 1], lab[:, 2], t0)
    _pathway(sw.m, sw.motor, sw.a, sw.hazard, sw.start, L, p.pathway, dt, step)
    prop = Propulsion.from_columns(sw.prop[owner])  # each cell's
    fmag, tsig = nominal(sw.motor, prop.f_run, prop.f_tumble, prop.t_run, prop.t_tumble)
    e, u, w = sw.e, sw.u, sw.w

    def directions(slot, rel):
        z1, z2 = normal_pair(_draw(sw.start, step, slot), _draw(sw.start, step, slot + 1))
        wob = at._replace(slot=slot - SLOT_FORCE, z1=z1, z2=z2)
        for hook, rec in hooks("wobble"):  # e.g. Ornstein-Uhlenbeck wobbles
            wob = hook(wob, rec)
        z1, z2 = wob.z1, wob.z2
        d = wobble(e[:, 0], e[:, 1], e[:, 2], u[:, 0], u[:, 1], u[:, 2], w[:, 0], w[:, 1], w[:, 2], z1, z2, rel)
        return np.where((rel > 0)[:, None], np.stack(d, 1), e)

    df = directions(SLOT_FORCE, prop.osc_f) * fmag[:, None]
    dtq = directions(SLOT_TORQUE, prop.osc_t) * tsig[:, None]
    torque = np.stack(cross(sw.r[:, 0], sw.r[:, 1], sw.r[:, 2], df[:, 0], df[:, 1], df[:, 2]), 1) + dtq
    F = np.stack([np.bincount(owner, df[:, k], minlength=S) for k in range(3)], 1)
    T = np.stack([np.bincount(owner, torque[:, k], minlength=S) for k in range(3)], 1)
    for hook, rec in hooks("frames"):  # e.g. the tumble swivel
        at = hook(at, rec)
    mobile = sw.trap == NONE
    Q = sw.quat
    force = np.stack(quat_rotate(Q[:, 0], Q[:, 1], Q[:, 2], Q[:, 3], F[:, 0], F[:, 1], F[:, 2]), 1)
    torque = np.stack(quat_rotate(Q[:, 0], Q[:, 1], Q[:, 2], Q[:, 3], T[:, 0], T[:, 1], T[:, 2]), 1)
    at = at._replace(Q=Q, force=force, torque=torque)
    for hook, rec in hooks("load"):  # lab-frame forces and torques on the beads, e.g. magnetic
        at = hook(at, rec)
    v = at.force * sw.mu_t[:, None]
    om = at.torque * sw.mu_r[:, None]
    for hook, rec in hooks("mobility"):  # the mobility's factors, e.g. the walls'
        at = hook(at, rec)
    fac = at.fac
    if fac is not None:
        v = v * fac[:, 0:3]
        om = om * fac[:, 6:9]
    at = at._replace(v=v, om=om, mobile=mobile)
    for hook, rec in hooks("velocity"):  # e.g. the cluster mobility, soft flagella
        at = hook(at, rec)
    v, om = at.v, at.om
    motion = screw_motion(v[:, 0], v[:, 1], v[:, 2], om[:, 0], om[:, 1], om[:, 2], dt)
    at = at._replace(d=np.stack(motion[:3], 1), qn=np.stack(quat_normalize(*quat_mul(*motion[3:], *Q.T)), 1))
    for hook, rec in hooks("kick"):  # e.g. Brownian kicks after the screw motion
        at = hook(at, rec)
    d, qn = at.d, at.qn
    sw.pos[mobile] += d[mobile]
    sw.quat[mobile] = qn[mobile]
    if p.has_box:
        first = sw.start[sw.offsets[:-1]]
        u_res = _draw(first, step, SLOT_EXTRA)
        pos = sw.pos.copy()
        moved = apply_walls(
            pos,
            None,
            sw.radius,
            sw.trap,
            sw.trap_face,
            sw.release,
            (step + 1) * dt,
            p.low,
            p.high,
            *p.walls_swim,
            u_res,
        )
        # a held bead did not move this step, so walls leave it where it is
        sw.pos[:] = pos
        events += [((step + 1) * dt, b, f, c) for b, f, c in moved]
    return events


def _step_free(p: Params, state: State, step: int, offset: int, opts: tuple) -> list:
    fr = state.free
    dt = p.dt
    t0 = step * dt
    done, events = _release(fr.trap, fr.release, fr.trap_face, t0, dt, offset)
    if done.any():
        axis = fr.trap_face[done] // 2
        rows = np.flatnonzero(done)
        low_face = fr.trap_face[done] % 2 == 0
        h = np.abs(fr.e[rows, axis])
        fr.e[rows, axis] = np.where(low_face, h, -h)
    L = field_values(p.ligand, p.ligand_grid, fr.pos[:, 0], fr.pos[:, 1], fr.pos[:, 2], t0)
    tumbled = _pathway(fr.m, fr.motor, fr.a, fr.hazard, fr.start, L, p.pathway, dt, step)
    g = p.groups._make(c[fr.group] for c in p.groups)  # each cell's group constants
    e = fr.e
    # tumble: turn by a folded-normal angle about a uniform azimuth
    z1, _ = normal_pair(_draw(fr.start, step, SLOT_TORQUE), _draw(fr.start, step, SLOT_TORQUE + 1))
    theta = np.abs(g.angle_mean + g.angle_sd * z1) % (2 * np.pi)
    theta = np.where(theta > np.pi, 2 * np.pi - theta, theta)
    phi = 2 * np.pi * _draw(fr.start, step, SLOT_EXTRA)
    b = perpendicular_basis(e[:, 0], e[:, 1], e[:, 2])
    turned = np.stack(turn(e[:, 0], e[:, 1], e[:, 2], *b, np.cos(theta), np.sin(theta), np.cos(phi), np.sin(phi)), 1)
    e[tumbled] = turned[tumbled]
    # rotational diffusion while running: a fixed angle about a random azimuth (engine._free_group)
    running = fr.motor == RUN
    phi = 2 * np.pi * _draw(fr.start, step, SLOT_FORCE)
    b = perpendicular_basis(e[:, 0], e[:, 1], e[:, 2])
    diffused = np.stack(turn(e[:, 0], e[:, 1], e[:, 2], *b, g.diff_cos, g.diff_sin, np.cos(phi), np.sin(phi)), 1)
    e[:] = np.where((running & (g.D_r > 0))[:, None], diffused, e)
    e /= np.linalg.norm(e, axis=1, keepdims=True)
    speed = np.where(running, g.v_run, g.v_tumble)
    d = speed[:, None] * e * dt
    stuck = np.flatnonzero(fr.trap == STUCK)
    d[stuck, fr.trap_face[stuck] // 2] = 0.0
    d[fr.trap == HELD] = 0.0
    fr.pos[:] += d
    at = FreeStep(p, fr, g, step, stuck)
    for hook, rec in numpy_hooks(opts, state, "move"):  # e.g. Brownian kicks
        at = hook(at, rec)
    if p.has_box:
        u_res = _draw(fr.start, step, SLOT_EXTRA + 1)
        moved = apply_walls(
            fr.pos,
            fr.e,
            np.zeros(len(fr.m)),
            fr.trap,
            fr.trap_face,
            fr.release,
            (step + 1) * dt,
            p.low,
            p.high,
            *p.walls_free,
            u_res,
        )
        events += [((step + 1) * dt, b + offset, f, c) for b, f, c in moved]
    return events


def advance_numpy(params: Params, state: State, n_steps: int) -> np.ndarray:
    """Reference of :func:`microswim.engine.kernels.advance_numba`: n_steps steps from state.step."""
    events = []
    swimmer_opts, free_opts = active("swimmer", params, state), active("free", params, state)
    for k in range(n_steps):
        step = state.step + k
        if len(state.swimmers.radius):
            events += _step_swimmers(params, state, step, swimmer_opts)
        if len(state.free.m):
            events += _step_free(params, state, step, len(state.swimmers.radius), free_opts)
    return np.array(events, dtype=EVENT_DTYPE) if events else np.empty(0, EVENT_DTYPE)
