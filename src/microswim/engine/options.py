"""The registry of physical options: one line per option (its unit is an ``Option`` in its model module).

Order matters only where two options write code at the same place of a kernel (their code runs in
this order) and for the order of their records in the kernel's ``opts`` argument.
"""

from __future__ import annotations

from ..model import brownian, cluster_mobility, flagella, hydro, magnetic, oscillation, sedimentation, tumbles
from ..model.option import Layout, Option, checkpointed, variables
from .state import State

OPTIONS: tuple[Option, ...] = (
    magnetic.OPTION,
    brownian.OPTION,
    oscillation.OPTION,
    hydro.OPTION,
    flagella.OPTION,
    tumbles.OPTION,
    sedimentation.OPTION,
    cluster_mobility.OPTION,
)


def build_options(scenario, params, swimmers, layout: Layout) -> dict:
    """Every registered option's record for this run, by name (an option that is off holds zeros)."""
    return {opt.name: opt.build(scenario, params, swimmers, layout) for opt in OPTIONS}


def active(kind: str, params, state) -> tuple[Option, ...]:
    """The options whose code runs in the ``kind`` ("swimmer" or "free") kernel of this run, in order."""
    out = []
    for opt in OPTIONS:
        code = getattr(opt, kind)
        if code is not None and code.active(params, state.options[opt.name]):
            out.append(opt)
    return tuple(out)


def numpy_hooks(options: tuple[Option, ...], state, place: str) -> list:
    """(function, record) of the active options' NumPy code at one place of the reference, in order."""
    return [(opt.numpy[place], state.options[opt.name]) for opt in options if place in opt.numpy]


def checkpointed_arrays(state: State):
    """(key, array, optional) of every checkpointed array of the state, in a fixed order: the core
    records' dynamic fields, then each option's (keys ``Swimmers_NAME`` / ``FreeCells_NAME``, as
    every checkpoint since the first release has named them). ``optional``: a checkpoint may lack
    it (a frame field while no active option moves the frames: constant in that run)."""
    moving = any(
        opt.moves_frames and opt.swimmer.active(None, state.options[opt.name]) for opt in OPTIONS if opt.swimmer
    )
    out = []
    for kind, rec in (("Swimmers", state.swimmers), ("FreeCells", state.free)):
        for name in checkpointed(type(rec)):
            out.append((f"{kind}_{name}", getattr(rec, name), variables(type(rec))[name].frames and not moving))
    for opt in OPTIONS:
        rec = state.options[opt.name]
        for name in checkpointed(type(rec)):
            out.append((f"Swimmers_{name}", getattr(rec, name), False))
    return out
