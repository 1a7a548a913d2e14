"""The plain NumPy reference of the time step, beside the numba kernels.

One step at a time over the whole population with array operations (per-bead sums with
``np.bincount``); the same physics functions and the same counter-based random numbers as
the kernels, so the two agree to rounding, noise included. Slow; for tests and for reading.
"""

from __future__ import annotations

import numpy as np

from ..model.brownian import kick_normals
from ..model.fields import field_values
from ..model.flagella import attachment_flow, relax_bundle
from ..model.hydro import wall_factors
from ..model.magnetic import field_at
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
from ..model.rotations import perpendicular_basis, quat_from_rotvec, quat_mul, quat_normalize, quat_rotate, turn
from ..model.tumbles import SLOT_SWIVEL, swivel_frame
from ..model.walls import EVENT_RELEASE, HELD, NONE, STUCK, apply_walls
from ..numerics.rng import SLOT_EXTRA, SLOT_FORCE, SLOT_SWITCH, SLOT_TORQUE, counter, normal_pair, uniform
from .state import EVENT_DTYPE, FreeCells, Params, Pathway, Propulsion, State, Swimmers


def _draw(start, step, slot):
    # an array: wrapping uint64 arithmetic, no scalar overflow warning
    return uniform(start, np.full(1, counter(step, slot)))


def _kicks(bstart, step):
    """The six normals of each body's Brownian kick (brownian.kick_normals), as an (n, 6) array."""
    return np.stack(kick_normals(bstart, np.full(1, counter(step, 0))), 1)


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


def _step_swimmers(p: Params, sw: Swimmers, step: int) -> list:
    dt = p.dt
    t0 = step * dt
    _, events = _release(sw.trap, sw.release, sw.trap_face, t0, dt, 0)
    owner = sw.owner
    S = len(sw.radius)
    q = sw.quat[owner]
    lab = np.stack(quat_rotate(q[:, 0], q[:, 1], q[:, 2], q[:, 3], sw.sense[:, 0], sw.sense[:, 1], sw.sense[:, 2]), 1)
    lab = lab + sw.pos[owner]
    L = field_values(p.fpar, p.fgrid, lab[:, 0], lab[:, 1], lab[:, 2], t0)
    _pathway(sw.m, sw.motor, sw.a, sw.hazard, sw.start, L, p.pathway, dt, step)
    prop = Propulsion.from_columns(sw.prop[owner])  # each cell's
    fmag, tsig = nominal(sw.motor, prop.f_run, prop.f_tumble, prop.t_run, prop.t_tumble)
    e, u, w = sw.e, sw.u, sw.w

    ou = sw.osc_rho.any()

    def directions(slot, rel):
        z1, z2 = normal_pair(_draw(sw.start, step, slot), _draw(sw.start, step, slot + 1))
        if ou:  # Ornstein-Uhlenbeck wobbles (extension): z = rho z_last + sqrt(1 - rho^2) xi
            k = slot - SLOT_FORCE  # 0 force, 2 torque
            z1 = sw.osc_rho * sw.osc[:, k] + sw.osc_sig * z1
            z2 = sw.osc_rho * sw.osc[:, k + 1] + sw.osc_sig * z2
            sw.osc[:, k], sw.osc[:, k + 1] = z1, z2
        d = wobble(e[:, 0], e[:, 1], e[:, 2], u[:, 0], u[:, 1], u[:, 2], w[:, 0], w[:, 1], w[:, 2], z1, z2, rel)
        return np.where((rel > 0)[:, None], np.stack(d, 1), e)

    df = directions(SLOT_FORCE, prop.osc_f) * fmag[:, None]
    dtq = directions(SLOT_TORQUE, prop.osc_t) * tsig[:, None]
    torque = np.stack(cross(sw.r[:, 0], sw.r[:, 1], sw.r[:, 2], df[:, 0], df[:, 1], df[:, 2]), 1) + dtq
    F = np.stack([np.bincount(owner, df[:, k], minlength=S) for k in range(3)], 1)
    T = np.stack([np.bincount(owner, torque[:, k], minlength=S) for k in range(3)], 1)
    if sw.swivel.any():  # tumble swivel (extension): a tumbling cell's frame turns about its surface normal
        xi, _ = normal_pair(_draw(sw.start, step, SLOT_SWIVEL), _draw(sw.start, step, SLOT_SWIVEL + 1))
        frame = np.stack(swivel_frame(*sw.r.T, *e.T, *u.T, *w.T, sw.swivel * xi), 1)
        upd = (sw.swivel > 0) & (sw.motor == TUMBLE)
        e[upd], u[upd], w[upd] = frame[upd, 0:3], frame[upd, 3:6], frame[upd, 6:9]
    mobile = sw.trap == NONE
    Q = sw.quat
    v = np.stack(quat_rotate(Q[:, 0], Q[:, 1], Q[:, 2], Q[:, 3], F[:, 0], F[:, 1], F[:, 2]), 1) * sw.mu_t[:, None]
    om = np.stack(quat_rotate(Q[:, 0], Q[:, 1], Q[:, 2], Q[:, 3], T[:, 0], T[:, 1], T[:, 2]), 1)
    if sw.mag.any():  # magnetic torque (R m) x B(t) (extension)
        mlab = quat_rotate(Q[:, 0], Q[:, 1], Q[:, 2], Q[:, 3], sw.mag[:, 0], sw.mag[:, 1], sw.mag[:, 2])
        om = om + np.stack(cross(*mlab, *field_at(p.bfield, t0)), 1)
    om = om * sw.mu_r[:, None]
    wall = p.has_box and sw.whyd.any()
    if wall:  # hydrodynamic wall corrections (extension): diagonal factors at the start of the step
        fac = np.stack(wall_factors(sw.pos[:, 0], sw.pos[:, 1], sw.pos[:, 2], sw.radius, p.low, p.high), 1)
        fac = np.where(sw.whyd[:, None] != 0, fac, np.array([1.0, 1, 1, 0, 0, 0, 1, 1, 1]))
        v = v * fac[:, 0:3]
        om = om * fac[:, 6:9]
    if sw.soft.any():  # soft flagella (extension): each bundle frame turns toward the flow at its attachment point
        vb = quat_rotate(Q[:, 0], -Q[:, 1], -Q[:, 2], -Q[:, 3], v[:, 0], v[:, 1], v[:, 2])
        ob = quat_rotate(Q[:, 0], -Q[:, 1], -Q[:, 2], -Q[:, 3], om[:, 0], om[:, 1], om[:, 2])
        g = attachment_flow(*(c[owner] for c in vb), *(c[owner] for c in ob), sw.r[:, 0], sw.r[:, 1], sw.r[:, 2])
        frame = np.stack(relax_bundle(*e.T, *u.T, *g, sw.soft), 1)
        upd = (sw.soft > 0) & mobile[owner]
        e[upd], u[upd], w[upd] = frame[upd, 0:3], frame[upd, 3:6], frame[upd, 6:9]
    motion = screw_motion(v[:, 0], v[:, 1], v[:, 2], om[:, 0], om[:, 1], om[:, 2], dt)
    d = np.stack(motion[:3], 1)
    dq = motion[3:]
    qn = np.stack(quat_normalize(*quat_mul(*dq, Q[:, 0], Q[:, 1], Q[:, 2], Q[:, 3])), 1)
    if sw.diff_t.any() or sw.diff_r.any():  # Brownian kicks after the screw motion (extension)
        z = _kicks(sw.bstart, step)
        if wall:  # kicks with the local mobility, and the Ito drift kT div(M) dt
            d = (
                d
                + np.sqrt(2.0 * sw.diff_t * dt)[:, None] * np.sqrt(fac[:, 0:3]) * z[:, :3]
                + (sw.diff_t * dt)[:, None] * fac[:, 3:6]
            )
            rv = np.sqrt(2.0 * sw.diff_r * dt)[:, None] * np.sqrt(fac[:, 6:9]) * z[:, 3:]
        else:
            d = d + np.sqrt(2.0 * sw.diff_t * dt)[:, None] * z[:, :3]
            rv = np.sqrt(2.0 * sw.diff_r * dt)[:, None] * z[:, 3:]
        qn = np.stack(quat_normalize(*quat_mul(*quat_from_rotvec(rv[:, 0], rv[:, 1], rv[:, 2]), *qn.T)), 1)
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


def _step_free(p: Params, fr: FreeCells, step: int, offset: int) -> list:
    dt = p.dt
    t0 = step * dt
    done, events = _release(fr.trap, fr.release, fr.trap_face, t0, dt, offset)
    if done.any():
        axis = fr.trap_face[done] // 2
        rows = np.flatnonzero(done)
        low_face = fr.trap_face[done] % 2 == 0
        h = np.abs(fr.e[rows, axis])
        fr.e[rows, axis] = np.where(low_face, h, -h)
    L = field_values(p.fpar, p.fgrid, fr.pos[:, 0], fr.pos[:, 1], fr.pos[:, 2], t0)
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
    if (p.groups.D_brown > 0).any():  # Brownian kicks (extension), masked like the swimming step
        kick = np.sqrt(2.0 * g.D_brown * dt)[:, None] * _kicks(fr.bstart, step)[:, :3]
        kick[stuck, fr.trap_face[stuck] // 2] = 0.0
        kick[fr.trap == HELD] = 0.0
        fr.pos[:] += kick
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
    for k in range(n_steps):
        step = state.step + k
        if len(state.swimmers.radius):
            events += _step_swimmers(params, state.swimmers, step)
        if len(state.free.m):
            events += _step_free(params, state.free, step, len(state.swimmers.radius))
    return np.array(events, dtype=EVENT_DTYPE) if events else np.empty(0, EVENT_DTYPE)
