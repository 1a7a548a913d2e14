"""The driver of the numba backend: each run's kernel call made once, then one call per recording interval.

``advance_numba(params, state, n_steps)`` runs the swimmer kernel and the free-cell kernel
(composed for the run's active options by :mod:`microswim.engine.compose`) and collects the wall
events they logged.
"""

from __future__ import annotations

from typing import NamedTuple

import numba
import numpy as np

from . import compose, kernels, options
from .kernels import Events, FreeCall, SwimmerCall
from .state import EVENT_DTYPE, Params, Propulsion, State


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


def _event_buffer(state: State, key: str, n: int, K: int) -> Events:
    """The event buffers of n bodies with room for K events each, kept with the state (the same
    record while it is large enough; the kernels zero the counts)."""
    buf = state.scratch.get(key)
    if buf is None or buf.time.shape[1] < K:
        buf = state.scratch[key] = Events(
            np.zeros((n, K)), np.zeros((n, K), np.int8), np.zeros((n, K), np.int8), np.zeros(n, np.int64)
        )
    return buf


def _swimmer_call(params: Params, state: State, ev: Events) -> tuple:
    """The swimmer kernel of this run's active options (compose.py) and its arguments after
    (n_steps, step0), a :class:`SwimmerCall`: fixed for a run (the state's arrays are updated in
    place, never replaced: its records are immutable). The serial kernel serves one block or one
    thread (numba's thread count when the run's first step is taken)."""
    sw = state.swimmers
    blocks = kernels.swimmer_blocks(sw.offsets)
    opts = options.active("swimmer", params, state)
    kernel = compose.kernel("swimmer", opts, parallel=len(blocks) > 2 and numba.get_num_threads() > 1)
    return kernel, SwimmerCall(
        dt=float(params.dt),
        ligand=params.ligand,
        ligand_grid=params.ligand_grid,
        path=params.pathway,
        box=params.box,
        walls=params.walls_swim,
        sw=sw,
        prop=Propulsion.from_columns(sw.prop[sw.owner]),
        blocks=blocks,
        ev=ev,
        opts=tuple(state.options[opt.name] for opt in opts),
    )


def _free_call(params: Params, state: State, ev: Events) -> tuple:
    """The free-cell kernel and its arguments after (n_steps, step0), a :class:`FreeCall`, as
    :func:`_swimmer_call`."""
    fr = state.free
    bsize = kernels.block_target(len(fr.m))
    opts = options.active("free", params, state)
    kernel = compose.kernel("free", opts, parallel=len(fr.m) > bsize and numba.get_num_threads() > 1)
    return kernel, FreeCall(
        dt=float(params.dt),
        ligand=params.ligand,
        ligand_grid=params.ligand_grid,
        path=params.pathway,
        box=params.box,
        walls=params.walls_free,
        groups=params.groups,
        fr=fr,
        ev=ev,
        bsize=bsize,
        opts=tuple(state.options[opt.name] for opt in opts),
    )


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
