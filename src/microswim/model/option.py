"""What a physical option is: one unit that declares its state, its set-up and its code in both backends.

An option (magnetic steering, Brownian motion, soft flagella, ...; docs/extensions.md) lives in its
model module as one :class:`Option`, registered by one line in ``engine/options.py``:

* ``record``: a NamedTuple class of its arrays (each field a ``state.var(...)`` with its shape, unit
  and whether it is checkpointed), built once per run by ``build``;
* ``swimmer`` / ``free``: its code in the numba kernels, as :class:`KernelCode`: one plain Python
  function per place of the template (``engine/kernels.py`` declares the places and the names each
  offers), whose arguments are the names it reads there: the kernel's, its record's fields, and
  the names its functions at earlier places returned; it returns the kernel names it writes and
  the names it hands on. ``engine/compose.py`` inlines the bodies of the active options' functions
  at their places, with the option's own names prefixed, so an option off leaves the compiled step
  without its code (the paper's model when every option is off); with ``active(params, record)``
  the run decides whether its kernel carries the code;
* ``numpy``: its code in the NumPy reference, one function per place, each ``hook(step, record) ->
  step`` on the reference's step record (``engine/reference.py`` calls them at the same places), so
  the two backends stay side by side in one module.

The places and the names they offer are listed in ``docs/architecture.md`` ("Options once"),
generated from ``engine/kernels.py``'s declarations.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cache
from typing import Annotated, Any, Callable, NamedTuple, get_type_hints

import numpy as np


class Var(NamedTuple):
    """What a state array is, declared once on its field (``Annotated[np.ndarray, Var(...)]``), as
    jax-md marks static fields on the field itself: io's checkpoint loops and the docs follow it."""

    shape: str  # in the record's row counts: S beads, B attached cells, F free cells
    unit: str  # "1" for numbers without one
    doc: str
    dynamic: bool = False  # changes during a run: written to every checkpoint and restored on resume
    # dynamic only while an option moves the cell frames (Option.moves_frames): a checkpoint written
    # without such an option may lack it, and the freshly initialised value is then right
    frames: bool = False


def var(shape: str, unit: str, doc: str, **flags) -> Any:
    """The annotation of a state array: ``pos: var("(S, 3)", "um", "bead centre", dynamic=True)``."""
    return Annotated[np.ndarray, Var(shape, unit, doc, **flags)]


def scalar(unit: str, doc: str) -> Any:
    """The annotation of a constant number of a record: ``frequency: scalar("Hz", "rotation rate")``."""
    return Annotated[float, Var("()", unit, doc)]


@cache
def variables(record: type) -> dict[str, Var]:
    """The declared :class:`Var` of each field of a state record (a NamedTuple class), in field order."""
    hints = get_type_hints(record, include_extras=True)
    return {name: next(m for m in hints[name].__metadata__ if isinstance(m, Var)) for name in record._fields}


def checkpointed(record: type) -> tuple[str, ...]:
    """The record's dynamic fields: what a checkpoint holds."""
    return tuple(name for name, v in variables(record).items() if v.dynamic)


class Layout(NamedTuple):
    """Where each body and cell of a run comes from, for an option's ``build``."""

    swimmer_groups: tuple  # the scenario's microswimmer groups (config.Microswimmers)
    bead_group: np.ndarray  # (S,) int: each bead's group
    cell_group: np.ndarray  # (B,) int: each attached cell's group

    def per_bead(self, values, shape: tuple = ()) -> np.ndarray:
        """(S, *shape) float: one value of the given shape per group, in group order, at each bead."""
        return np.asarray(values, float).reshape(-1, *shape)[self.bead_group]

    def per_cell(self, values) -> np.ndarray:
        """(B,) float: one value per group, in group order, at each attached cell."""
        return np.asarray(values, float).reshape(-1)[self.cell_group]


@dataclass(frozen=True)
class KernelCode:
    """An option's code in one kernel. ``places`` maps a place of the template to a function: its
    arguments are the names it reads there (the kernel's names the place offers, its record's fields,
    and names its functions at earlier places of the kernel returned), its body the code, and its
    ``return`` the names it writes (kernel names the place lets it write) or hands on to later
    places (names of its own). Globals it uses come from its module (imported there, so that ruff
    checks them). ``engine/compose.py`` inlines the body; the record's fields it reads are bound
    before the parallel loop (an array read from a record inside the step loop would touch its
    reference count there)."""

    places: dict[str, Callable]
    active: Callable  # (params, record) -> bool: whether this run's kernel carries the code


@dataclass(frozen=True)
class Option:
    """One physical option (see the module docs)."""

    name: str  # the key of State.options and of the kernels' names
    summary: str  # one line, for the docs
    record: type  # NamedTuple class of its arrays
    build: Callable  # (scenario, params, swimmers, layout) -> record (swimmers: the core state.Swimmers)
    swimmer: KernelCode | None = None
    free: KernelCode | None = None
    # place -> the reference's function hook(step, record) -> step (engine/reference.py's step records)
    numpy: dict[str, Callable] = field(default_factory=dict)
    # the option turns the attached cells' frames (e, u, w): they are written back and checkpointed.
    # Its swimmer code's active() must then read the record alone (params None): a checkpoint is
    # read and written where no Params is at hand (engine.options.checkpointed_arrays; tested)
    moves_frames: bool = False
    # the prefix of its names in a composed kernel (its record's fields and its code's own names:
    # ``clu_M``), so that they clash with no other's; default: its name
    prefix: str = ""

    @property
    def names_prefix(self) -> str:
        """The prefix of the option's names in a composed kernel (``prefix``, else ``name``)."""
        return self.prefix or self.name
