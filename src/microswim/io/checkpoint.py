"""The checkpoint group: the full dynamic state at the last committed frame, for ``--resume``."""

from __future__ import annotations

from ..engine.options import checkpointed_arrays
from ..engine.state import State


def write_checkpoint(g, state: State) -> None:
    """Store the dynamic state (and the step) in the group ``g``, replacing what was there."""
    for key, data, _ in checkpointed_arrays(state):
        if key in g.variables and g.variables[key].shape == data.shape:
            g.variables[key][...] = data
        else:
            dims = tuple(f"{key}_d{i}" for i in range(data.ndim))
            for d, n in zip(dims, data.shape):
                if d not in g.dimensions:
                    g.dimensions[d] = n
            g.create_variable(key, dims, data=data)
    g.attrs["step"] = int(state.step)
