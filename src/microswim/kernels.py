"""The fast path: numba kernels that run many steps between two recording points.

One kernel per kind of body, parallel over bodies (``prange``). Each body's steps run in
order inside one iteration and every random number is a counter-based draw (rng.py), so the
result does not depend on the number of threads. The physics is the same source as the
NumPy reference (pathway.py, rotations.py, mobility.py, propulsion.py, fields.py are
``register_jitable``); what differs is the loop structure, the reductions and the walls.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .engine import EVENT_DTYPE
from .fields import ligand
from .mobility import screw_displacement
from .pathway import activity, methylation_rate, switch_probability, switching_rates
from .propulsion import TUMBLE, cross, wobble
from .rng import SLOT_EXTRA, SLOT_FORCE, SLOT_SWITCH, SLOT_TORQUE, SLOTS, normal_pair, uniform
from .rotations import perpendicular_basis, quat_from_rotvec, quat_mul, quat_normalize, quat_rotate, turn
from .state import (
    F_RUN, F_TUMBLE, G_ANGLE_MEAN, G_ANGLE_SD, G_DR, G_V_RUN, G_V_TUMBLE, OSC_F, OSC_T, P_ALPHA, P_BETA, P_G0, P_G1, P_KA,
    P_KB, P_KD, P_KI, P_KR, P_M0, P_N, P_OMEGA0, T_RUN, T_TUMBLE, Params, State,
)
from .walls import EVENT_RELEASE, EVENT_TRAP, EXPONENTIAL, HELD, NONE, REFLECT, STICKY, STUCK, TRAP

_NSLOT = np.uint64(SLOTS)
_OPTS = dict(cache=True, nogil=True, error_model="numpy")


@njit(**_OPTS)
def _pathway_step(i, m, motor, a, start, L, ppar, dt, c):
    """Sense L, update a and m (Euler), maybe switch the motor of bacterium i. Returns True on run->tumble."""
    ai = activity(m[i], L, ppar[P_N], ppar[P_ALPHA], ppar[P_M0], ppar[P_KI], ppar[P_KA])
    a[i] = ai
    m[i] += dt * methylation_rate(ai, ppar[P_KR], ppar[P_KB])
    k_plus, k_minus = switching_rates(ppar[P_BETA] * ai, ppar[P_OMEGA0], ppar[P_G0], ppar[P_G1], ppar[P_KD])
    rate = k_plus if motor[i] == TUMBLE else k_minus
    if uniform(start[i], c + np.uint64(SLOT_SWITCH)) <= switch_probability(rate, dt):
        motor[i] = 1 - motor[i]
        return motor[i] == TUMBLE
    return False


@njit(**_OPTS)
def _log_event(b, t, face, code, ev_t, ev_face, ev_code, ev_n):
    k = ev_n[b]
    if k < ev_t.shape[1]:
        ev_t[b, k] = t
        ev_face[b, k] = face
        ev_code[b, k] = code
    ev_n[b] = k + 1


@njit(**_OPTS)
def _walls(b, p, hd, radius, low, high, rules, res, dist, trap, trap_face, release, t, u_res, ev_t, ev_face, ev_code, ev_n, free_cell):
    """Apply the six faces to body b at position p (3-array, in place); hd the heading (free cells)."""
    for axis in range(3):
        for side in range(2):
            face = 2 * axis + side
            if side == 0:
                bound = low[axis] + radius
                out = p[axis] < bound
            else:
                bound = high[axis] - radius
                out = p[axis] > bound
            if not out:
                continue
            if trap[b] != NONE:
                p[axis] = bound
                continue
            rule = rules[face]
            if rule == REFLECT:
                x = 2.0 * bound - p[axis]
                p[axis] = min(max(x, low[axis] + radius), high[axis] - radius)
                if free_cell:
                    hd[axis] = -hd[axis]
            else:
                p[axis] = bound
                trap[b] = HELD if rule == TRAP else STUCK
                trap_face[b] = face
                if rule == STICKY:
                    release[b] = t + (-res[face] * math.log(u_res) if dist[face] == EXPONENTIAL else res[face])
                _log_event(b, t, face, EVENT_TRAP, ev_t, ev_face, ev_code, ev_n)


@njit(parallel=True, **_OPTS)
def advance_swimmers(n_steps, step0, dt, ppar, fpar, has_box, low, high, rules, res, dist,
                     pos, quat, mu_t, mu_r, radius, prop, offsets, trap, trap_face, release,
                     r, e, u, w, m, motor, a, start, ev_t, ev_face, ev_code, ev_n):
    """Advance S microswimmers by n_steps (see engine.py for the order of a step)."""
    S = pos.shape[0]
    for s in prange(S):
        p = pos[s].copy()
        qw, qx, qy, qz = quat[s, 0], quat[s, 1], quat[s, 2], quat[s, 3]
        fr, ft, tr, tt, osc_f, osc_t = prop[s, F_RUN], prop[s, F_TUMBLE], prop[s, T_RUN], prop[s, T_TUMBLE], prop[s, OSC_F], prop[s, OSC_T]
        i0, i1 = offsets[s], offsets[s + 1]
        for k in range(n_steps):
            step = step0 + k
            t0 = step * dt
            c = np.uint64(step) * _NSLOT
            if trap[s] == STUCK and t0 >= release[s] - 0.5 * dt:
                trap[s] = NONE
                _log_event(s, t0, trap_face[s], EVENT_RELEASE, ev_t, ev_face, ev_code, ev_n)
            Fx = Fy = Fz = 0.0
            Tx = Ty = Tz = 0.0
            for i in range(i0, i1):
                lx, ly, lz = quat_rotate(qw, qx, qy, qz, r[i, 0], r[i, 1], r[i, 2])
                L = ligand(fpar, p[0] + lx, p[1] + ly, p[2] + lz)
                _pathway_step(i, m, motor, a, start, L, ppar, dt, c)
                if motor[i] == TUMBLE:
                    fmag, tsig = ft, -tt
                else:
                    fmag, tsig = fr, tr
                if fmag > 0.0:
                    dx, dy, dz = e[i, 0], e[i, 1], e[i, 2]
                    if osc_f > 0.0:
                        z1, z2 = normal_pair(uniform(start[i], c + np.uint64(SLOT_FORCE)), uniform(start[i], c + np.uint64(SLOT_FORCE + 1)))
                        dx, dy, dz = wobble(dx, dy, dz, u[i, 0], u[i, 1], u[i, 2], w[i, 0], w[i, 1], w[i, 2], z1, z2, osc_f)
                    Fx += fmag * dx
                    Fy += fmag * dy
                    Fz += fmag * dz
                    cx, cy, cz = cross(r[i, 0], r[i, 1], r[i, 2], fmag * dx, fmag * dy, fmag * dz)
                    Tx += cx
                    Ty += cy
                    Tz += cz
                if tsig != 0.0:
                    dx, dy, dz = e[i, 0], e[i, 1], e[i, 2]
                    if osc_t > 0.0:
                        z1, z2 = normal_pair(uniform(start[i], c + np.uint64(SLOT_TORQUE)), uniform(start[i], c + np.uint64(SLOT_TORQUE + 1)))
                        dx, dy, dz = wobble(dx, dy, dz, u[i, 0], u[i, 1], u[i, 2], w[i, 0], w[i, 1], w[i, 2], z1, z2, osc_t)
                    Tx += tsig * dx
                    Ty += tsig * dy
                    Tz += tsig * dz
            if trap[s] != NONE:
                continue
            vx, vy, vz = quat_rotate(qw, qx, qy, qz, Fx, Fy, Fz)
            ox, oy, oz = quat_rotate(qw, qx, qy, qz, Tx, Ty, Tz)
            vx, vy, vz = mu_t[s] * vx, mu_t[s] * vy, mu_t[s] * vz
            ox, oy, oz = mu_r[s] * ox, mu_r[s] * oy, mu_r[s] * oz
            ddx, ddy, ddz = screw_displacement(vx, vy, vz, ox, oy, oz, dt)
            p[0] += ddx
            p[1] += ddy
            p[2] += ddz
            dw, dxq, dyq, dzq = quat_from_rotvec(ox * dt, oy * dt, oz * dt)
            qw, qx, qy, qz = quat_normalize(*quat_mul(dw, dxq, dyq, dzq, qw, qx, qy, qz))
            if has_box:
                _walls(s, p, p, radius[s], low, high, rules, res, dist, trap, trap_face, release, (step + 1) * dt,
                       uniform(start[i0], c + np.uint64(SLOT_EXTRA)), ev_t, ev_face, ev_code, ev_n, False)
        pos[s, 0], pos[s, 1], pos[s, 2] = p[0], p[1], p[2]
        quat[s, 0], quat[s, 1], quat[s, 2], quat[s, 3] = qw, qx, qy, qz


@njit(parallel=True, **_OPTS)
def advance_free(n_steps, step0, dt, ppar, fpar, has_box, low, high, rules, res, dist, gpar,
                 pos, hd, group, trap, trap_face, release, m, motor, a, start, ev_t, ev_face, ev_code, ev_n):
    """Advance F free bacteria by n_steps (see engine.py for the order of a step)."""
    F = pos.shape[0]
    for b in prange(F):
        p = pos[b].copy()
        h = hd[b].copy()
        g = group[b]
        v_run, v_tumble, Dr = gpar[g, G_V_RUN], gpar[g, G_V_TUMBLE], gpar[g, G_DR]
        ang_mean, ang_sd = gpar[g, G_ANGLE_MEAN], gpar[g, G_ANGLE_SD]
        sigma = math.sqrt(2.0 * Dr * dt)
        for k in range(n_steps):
            step = step0 + k
            t0 = step * dt
            c = np.uint64(step) * _NSLOT
            if trap[b] == STUCK and t0 >= release[b] - 0.5 * dt:
                trap[b] = NONE
                f = trap_face[b]
                ax = f // 2
                h[ax] = abs(h[ax]) if f % 2 == 0 else -abs(h[ax])
                _log_event(b, t0, f, EVENT_RELEASE, ev_t, ev_face, ev_code, ev_n)
            L = ligand(fpar, p[0], p[1], p[2])
            if _pathway_step(b, m, motor, a, start, L, ppar, dt, c):
                z1, z2 = normal_pair(uniform(start[b], c + np.uint64(SLOT_TORQUE)), uniform(start[b], c + np.uint64(SLOT_TORQUE + 1)))
                theta = abs(ang_mean + ang_sd * z1) % (2.0 * math.pi)
                if theta > math.pi:
                    theta = 2.0 * math.pi - theta
                phi = 2.0 * math.pi * uniform(start[b], c + np.uint64(SLOT_EXTRA))
                ux, uy, uz, wx, wy, wz = perpendicular_basis(h[0], h[1], h[2])
                h[0], h[1], h[2] = turn(h[0], h[1], h[2], ux, uy, uz, wx, wy, wz, math.cos(theta), math.sin(theta), math.cos(phi), math.sin(phi))
            if motor[b] == TUMBLE:
                speed = v_tumble
            else:
                speed = v_run
                if sigma > 0.0:
                    z1, z2 = normal_pair(uniform(start[b], c + np.uint64(SLOT_FORCE)), uniform(start[b], c + np.uint64(SLOT_FORCE + 1)))
                    th = sigma * math.sqrt(z1 * z1 + z2 * z2)
                    ux, uy, uz, wx, wy, wz = perpendicular_basis(h[0], h[1], h[2])
                    h[0], h[1], h[2] = turn(h[0], h[1], h[2], ux, uy, uz, wx, wy, wz, math.cos(th), sigma * np.sinc(th / math.pi), z1, z2)
            nrm = 1.0 / math.sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2])
            h[0] *= nrm
            h[1] *= nrm
            h[2] *= nrm
            if trap[b] == HELD:
                continue
            dx, dy, dz = speed * h[0] * dt, speed * h[1] * dt, speed * h[2] * dt
            if trap[b] == STUCK:
                ax = trap_face[b] // 2
                if ax == 0:
                    dx = 0.0
                elif ax == 1:
                    dy = 0.0
                else:
                    dz = 0.0
            p[0] += dx
            p[1] += dy
            p[2] += dz
            if has_box:
                _walls(b, p, h, 0.0, low, high, rules, res, dist, trap, trap_face, release, (step + 1) * dt,
                       uniform(start[b], c + np.uint64(SLOT_EXTRA + 1)), ev_t, ev_face, ev_code, ev_n, True)
        pos[b, 0], pos[b, 1], pos[b, 2] = p[0], p[1], p[2]
        hd[b, 0], hd[b, 1], hd[b, 2] = h[0], h[1], h[2]


def _collect(ev_t, ev_face, ev_code, ev_n, offset: int) -> np.ndarray:
    lost = int(np.maximum(ev_n - ev_t.shape[1], 0).sum())
    if lost:
        import warnings

        warnings.warn(f"{lost} wall events did not fit the event buffer and were not logged", RuntimeWarning, stacklevel=3)
    n = np.minimum(ev_n, ev_t.shape[1])
    rows = np.repeat(np.arange(len(n)), n)
    cols = np.concatenate([np.arange(k) for k in n]) if len(n) else np.zeros(0, int)
    out = np.empty(len(rows), EVENT_DTYPE)
    out["time"] = ev_t[rows, cols]
    out["body"] = rows + offset
    out["face"] = ev_face[rows, cols]
    out["code"] = ev_code[rows, cols]
    return out


def advance_numba(params: Params, state: State, n_steps: int) -> np.ndarray:
    """Run both kernels for n_steps from state.step; return the wall events (unsorted)."""
    sw, fr = state.swimmers, state.free
    out = []
    K = params.event_slots
    if len(sw.radius):
        S = len(sw.radius)
        ev_t, ev_face, ev_code, ev_n = np.zeros((S, K)), np.zeros((S, K), np.int8), np.zeros((S, K), np.int8), np.zeros(S, np.int64)
        rules, res, dist = params.walls_swim
        advance_swimmers(n_steps, state.step, params.dt, params.ppar, params.fpar, params.has_box, params.low, params.high,
                         rules, res, dist, sw.pos, sw.quat, sw.mu_t, sw.mu_r, sw.radius, sw.prop, sw.offsets, sw.trap,
                         sw.trap_face, sw.release, sw.r, sw.e, sw.u, sw.w, sw.m, sw.motor, sw.a, sw.start,
                         ev_t, ev_face, ev_code, ev_n)
        out.append(_collect(ev_t, ev_face, ev_code, ev_n, 0))
    if len(fr.m):
        F = len(fr.m)
        # a free cell logs few events per chunk; keep the buffer small (memory per cell)
        ev_t, ev_face, ev_code, ev_n = np.zeros((F, K)), np.zeros((F, K), np.int8), np.zeros((F, K), np.int8), np.zeros(F, np.int64)
        rules, res, dist = params.walls_free
        advance_free(n_steps, state.step, params.dt, params.ppar, params.fpar, params.has_box, params.low, params.high,
                     rules, res, dist, params.gpar, fr.pos, fr.e, fr.group, fr.trap, fr.trap_face, fr.release, fr.m,
                     fr.motor, fr.a, fr.start, ev_t, ev_face, ev_code, ev_n)
        out.append(_collect(ev_t, ev_face, ev_code, ev_n, len(sw.radius)))
    return np.concatenate(out) if out else np.empty(0, EVENT_DTYPE)
