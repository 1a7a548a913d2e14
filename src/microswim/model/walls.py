"""Walls of the box, encoded as arrays for the kernels, and their NumPy reference.

For each of the six faces (order ``config.FACES``: x_low, x_high, y_low, y_high, z_low, z_high):
a rule code, a residence time (s) and a residence distribution code. An agent of contact
radius r (the bead radius; 0 for a free cell) touches the low x face when x < low_x + r.

    REFLECT  mirror the coordinate back inside (x -> 2 (low_x + r) - x); a free cell's heading
             is reflected too (e_x -> -e_x).
    TRAP     put the agent on the wall and hold it there for good.
    STICKY   hold it on the wall for a residence time (fixed, or exponential with that mean):
             a free cell keeps swimming along the wall (the normal component of its step is
             dropped), a microswimmer is immobile. On release a free cell's heading is turned
             to point away from the wall.

Trap state per body: ``trap`` = NONE / HELD (for good) / STUCK (until ``release`` time),
``trap_face`` = the face index.
"""

from __future__ import annotations

import numpy as np

from ..config import FACES, Box, Walls

NONE, HELD, STUCK = 0, 1, 2
REFLECT, TRAP, STICKY = 0, 1, 2
HOLD_FIXED, HOLD_EXPONENTIAL = 0, 1  # the law of a sticky hold (not fields.EXPONENTIAL, a field kind)
_RULES = {"reflect": REFLECT, "trap": TRAP, "sticky": STICKY}

# events written to the result file
EVENT_TRAP, EVENT_RELEASE = 1, 2


def encode_walls(walls: Walls) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(rule codes int64 (6,), residence times float (6,), distribution codes int64 (6,))."""
    rules = np.array([_RULES[getattr(walls, f).rule] for f in FACES], dtype=np.int64)
    res = np.array([getattr(walls, f).residence_time or 0.0 for f in FACES])
    dist = np.array(
        [HOLD_EXPONENTIAL if getattr(walls, f).residence_distribution == "exponential" else HOLD_FIXED for f in FACES],
        dtype=np.int64,
    )
    return rules, res, dist


def encode_box(box: Box | None) -> tuple[bool, np.ndarray, np.ndarray]:
    """(has_box, low (3,), high (3,)); an unbounded domain has infinite limits."""
    if box is None:
        return False, np.full(3, -np.inf), np.full(3, np.inf)
    return True, np.array(box.low, float), np.array(box.high, float)


def residence_time(res, dist, u):
    """Holding time on a sticky wall from a uniform u in (0, 1]: fixed, or -res ln(u)."""
    return np.where(dist == HOLD_EXPONENTIAL, -res * np.log(u), res)


def apply_walls(pos, heading, radius, trap, trap_face, release, t, low, high, rules, res, dist, u_res):
    """NumPy reference of one wall pass after a move, in place.

    pos (B, 3) um; heading (B, 3) unit vectors or None (microswimmers); radius (B,) um;
    trap, trap_face (B,) int8; release (B,) s; t the time at the end of the step (s);
    u_res (B,) uniforms for exponential residence times. Returns the list of events
    (body, face, code) in face order, the order the kernel finds them.
    """
    events = []
    free = trap == NONE
    for axis in range(3):
        for side in (0, 1):
            face = 2 * axis + side
            bound = low[axis] + radius if side == 0 else high[axis] - radius
            out = (pos[:, axis] < bound) if side == 0 else (pos[:, axis] > bound)
            held = out & ~free  # already on a wall: stays inside the box
            pos[held, axis] = bound[held]
            hit = out & free
            if not hit.any():
                continue
            rule = rules[face]
            if rule == REFLECT:
                pos[hit, axis] = np.clip(
                    2 * bound[hit] - pos[hit, axis], low[axis] + radius[hit], high[axis] - radius[hit]
                )
                if heading is not None:
                    heading[hit, axis] = -heading[hit, axis]
            else:
                pos[hit, axis] = bound[hit]
                trap[hit] = HELD if rule == TRAP else STUCK
                trap_face[hit] = face
                if rule == STICKY:
                    release[hit] = t + residence_time(res[face], dist[face], u_res[hit])
                free = free & ~hit
                events.extend((int(b), face, EVENT_TRAP) for b in np.flatnonzero(hit))
    return events
