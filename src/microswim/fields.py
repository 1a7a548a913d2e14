"""Chemical (ligand) fields, encoded as a small float array the kernels can read.

A field is described by ``fpar`` (float64, length FIELD_SIZE):

    fpar[0]    kind code (UNIFORM = 0, LINEAR = 1)
    fpar[1]    uniform: concentration, mM;  linear: L_low, mM
    fpar[2]    linear: gradient, mM/um
    fpar[3:6]  linear: unit direction d
    fpar[6:9]  linear: origin x0, um

Linear: L(x) = max(0, L_low + g d . (x - x0)), never below zero (MODEL.md s. 4).
To add a field: give it a code, encode it in :func:`encode_field`, add its branch to
:func:`ligand` (written with ufuncs so it serves arrays and, compiled, scalars).
"""

from __future__ import annotations

import numpy as np
from numba.extending import register_jitable

from .config import LinearField, Scenario, UniformField

UNIFORM = 0
LINEAR = 1
FIELD_SIZE = 9


def encode_field(scenario: Scenario) -> np.ndarray:
    """The scenario's ligand field as ``fpar`` (see module docs)."""
    f = scenario.environment.ligand
    fpar = np.zeros(FIELD_SIZE)
    if isinstance(f, UniformField):
        fpar[0] = UNIFORM
        fpar[1] = f.concentration
    elif isinstance(f, LinearField):
        box = scenario.environment.box
        origin = f.origin if f.origin is not None else (box.low if box is not None else (0.0, 0.0, 0.0))
        fpar[0] = LINEAR
        fpar[1] = f.low
        fpar[2] = f.gradient * 1e-3  # mM/mm -> mM/um
        fpar[3:6] = f.direction
        fpar[6:9] = origin
    else:  # pragma: no cover - config admits only the kinds above
        raise TypeError(f"unknown field {type(f).__name__}")
    return fpar


@register_jitable
def ligand(fpar, x, y, z):
    """Ligand concentration (mM) at lab positions x, y, z (um); arrays or, compiled, scalars.

    Uniform and linear fields share one branch-free formula (a uniform field is the linear one
    with gradient 0), so that the kernels' loops over it vectorise.
    """
    s = fpar[3] * (x - fpar[6]) + fpar[4] * (y - fpar[7]) + fpar[5] * (z - fpar[8])
    return np.maximum(0.0, fpar[1] + fpar[2] * s)
