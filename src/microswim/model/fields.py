"""Chemical (ligand) fields, as a named record the kernels read: :class:`Ligand`.

A field is a :class:`Ligand`: its ``kind`` code and the parameters of every kind, each named and
with its unit (those of the other kinds are left at their defaults). It is one flat record of
scalars, the same numba type for every kind, so that one compiled kernel serves them all (tested).
It is flat because numba's parallel loops expand a record argument into its fields one level deep
(a record inside a record does not compile in a ``prange`` body). A grid field's values travel
beside it, as the array ``grid`` (:func:`encode_grid`; a 2 x 2 x 2 dummy for the other kinds),
like the kernels' other arrays: passed in, never read from a record inside the loop (where its
reference count would be touched at every iteration and the threads serialise on it). Names
shared by kinds mean the same thing in each (``low``: the concentration at the origin;
``origin``, ``direction``, ``center``, ``background``, ``start_time``); vectors are three scalars
``name_x, name_y, name_z``.

Paper kinds (MODEL.md s. 4):

    UNIFORM      L = low                                       (gradient 0)
    LINEAR       L = max(0, low + gradient d . (x - origin))

Extension kinds (docs/extensions.md), which may depend on time t (s, the start of the step):

    EXPONENTIAL  L = low exp(inverse_length d . (x - origin))
    GAUSSIAN     L = background + peak exp(-|x - center|^2 / (2 sigma^2))
    STEP         L = before (t < step_time), after
    RAMP         L = start + rate (tc - start_time), or start exp(rate (tc - start_time)) when
                 ``exponential``; tc = min(max(t, start_time), end_time)
    GRID         trilinear in ``grid`` (n_x, n_y, n_z), point (i, j, k) at origin + (i, j, k) spacing,
                 clamped to its edges
    DIFFUSING    L = background + source_rate / (4 pi diffusion r) erfc(r / sqrt(4 diffusion (t - start_time))),
                 r = max(|x - center|, radius); background before start_time

The paper's two kinds go through :func:`ligand` (branch-free, vectorised in the kernels); the
kernels test once per call whether the field is an extension one (:func:`is_general`) and then
use :func:`ligand_at` (compiled, scalars); the NumPy reference uses :func:`ligand_array`, a
separate array implementation of the same formulas (tested equal).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit
from numba.extending import register_jitable

from ..config import (
    DiffusingSourceField,
    ExponentialField,
    GaussianField,
    GridField,
    LinearField,
    RampField,
    Scenario,
    StepField,
    UniformField,
)

UNIFORM = 0
LINEAR = 1
EXPONENTIAL = 2
GAUSSIAN = 3
STEP = 4
RAMP = 5
GRID = 6
DIFFUSING = 7


class Ligand(NamedTuple):
    """The ligand field the cells feel: its kind code and each kind's parameters (module docs)."""

    kind: int  # UNIFORM ... DIFFUSING
    # UNIFORM, LINEAR, EXPONENTIAL: the value at the origin, the slope, the unit direction d
    low: float = 0.0  # mM, at the origin (a uniform field's concentration)
    gradient: float = 0.0  # mM/um along d (LINEAR)
    inverse_length: float = 0.0  # 1/um, 1 / the signed e-folding length along d (EXPONENTIAL)
    direction_x: float = 0.0
    direction_y: float = 0.0
    direction_z: float = 0.0
    # LINEAR, EXPONENTIAL: where L = low; GRID: the position of grid point (0, 0, 0); um
    origin_x: float = 0.0
    origin_y: float = 0.0
    origin_z: float = 0.0
    # GAUSSIAN, DIFFUSING
    background: float = 0.0  # mM, far from the peak, or besides the source
    center_x: float = 0.0  # um, the peak or the source
    center_y: float = 0.0
    center_z: float = 0.0
    peak: float = 0.0  # mM above the background (GAUSSIAN)
    sigma: float = 1.0  # um, the peak's standard deviation (GAUSSIAN)
    # STEP
    before: float = 0.0  # mM, for t < step_time
    after: float = 0.0  # mM, from step_time on
    step_time: float = 0.0  # s
    # RAMP (start_time also DIFFUSING's switch-on)
    start: float = 0.0  # mM, before and at start_time
    rate: float = 0.0  # mM/s (linear ramp) or 1/s (exponential ramp)
    start_time: float = 0.0  # s
    end_time: float = math.inf  # s, the ramp holds its value after it
    exponential: bool = False  # the exponential ramp
    # GRID
    spacing_x: float = 1.0  # um
    spacing_y: float = 1.0
    spacing_z: float = 1.0
    n_x: float = 2.0  # grid points along x (the grid array's shape, as floats)
    n_y: float = 2.0
    n_z: float = 2.0
    # DIFFUSING
    source_rate: float = 0.0  # Q, mM um^3/s (1 mM um^3 = 1 amol)
    diffusion: float = 1.0  # D, um^2/s
    radius: float = 0.0  # um, r is clamped to at least this


def _floats(**values) -> dict:
    return {k: (bool(v) if k == "exponential" else float(v)) for k, v in values.items()}


def _vector(name: str, v) -> dict:
    return {f"{name}_x": v[0], f"{name}_y": v[1], f"{name}_z": v[2]}


def make_ligand(kind: int, **parameters) -> Ligand:
    """A :class:`Ligand` of ``kind`` with the given parameters (floats; the rest at their defaults)."""
    return Ligand(int(kind), **_floats(**parameters))


def uniform_ligand(concentration: float) -> Ligand:
    """A uniform field of ``concentration`` mM."""
    return make_ligand(UNIFORM, low=concentration)


def encode_field(scenario: Scenario) -> Ligand:
    """The scenario's ligand field as a :class:`Ligand` (gradients in mM/um)."""
    f = scenario.environment.ligand
    box = scenario.environment.box
    corner = box.low if box is not None else (0.0, 0.0, 0.0)
    if isinstance(f, UniformField):
        return uniform_ligand(f.concentration)
    if isinstance(f, (LinearField, ExponentialField)):
        along = {**_vector("direction", f.direction), **_vector("origin", f.origin if f.origin is not None else corner)}
        if isinstance(f, LinearField):
            return make_ligand(LINEAR, low=f.low, gradient=f.gradient * 1e-3, **along)  # mM/mm -> mM/um
        return make_ligand(EXPONENTIAL, low=f.low, inverse_length=1.0 / f.length, **along)
    if isinstance(f, GaussianField):
        return make_ligand(GAUSSIAN, background=f.background, peak=f.peak, sigma=f.sigma, **_vector("center", f.center))
    if isinstance(f, StepField):
        return make_ligand(STEP, before=f.before, after=f.after, step_time=f.time)
    if isinstance(f, RampField):
        end = math.inf if f.end_time is None else f.end_time
        return make_ligand(
            RAMP,
            start=f.start,
            rate=f.rate,
            start_time=f.start_time,
            end_time=end,
            exponential=f.shape == "exponential",
        )
    if isinstance(f, GridField):
        n = f.array().shape
        return make_ligand(
            GRID, **_vector("origin", f.origin), **_vector("spacing", f.spacing), n_x=n[0], n_y=n[1], n_z=n[2]
        )
    if isinstance(f, DiffusingSourceField):
        return make_ligand(
            DIFFUSING,
            background=f.background,
            source_rate=f.rate,
            diffusion=f.diffusion,
            radius=f.radius,
            start_time=f.start_time,
            **_vector("center", f.center),
        )
    raise TypeError(f"unknown field {type(f).__name__}")  # pragma: no cover - config admits only the kinds above


def encode_grid(scenario: Scenario) -> np.ndarray:
    """The (nx, ny, nz) array of a grid field (mM), else a 2 x 2 x 2 dummy of zeros."""
    f = scenario.environment.ligand
    return np.ascontiguousarray(f.array(), dtype=np.float64) if isinstance(f, GridField) else np.zeros((2, 2, 2))


@register_jitable
def is_general(field):
    """Whether the field is an extension kind (read through ligand_at / ligand_array, with the time)."""
    return field.kind >= EXPONENTIAL


@register_jitable
def ligand(field, x, y, z):
    """Ligand concentration (mM) of a UNIFORM or LINEAR field at lab positions x, y, z (um); arrays
    or, compiled, scalars.

    Uniform and linear fields share one branch-free formula (a uniform field is the linear one
    with gradient 0), so that the kernels' loops over it vectorise.
    """
    return linear_at(*linear_parameters(field), x, y, z)


@register_jitable
def linear_parameters(field):
    """A UNIFORM or LINEAR field's (low, gradient, d_x, d_y, d_z, origin_x, origin_y, origin_z), as
    :func:`linear_at` takes them (mM, mM/um, unit vector, um)."""
    f = field
    return f.low, f.gradient, f.direction_x, f.direction_y, f.direction_z, f.origin_x, f.origin_y, f.origin_z


@register_jitable
def linear_at(low, gradient, dx, dy, dz, ox, oy, oz, x, y, z):
    """max(0, low + gradient d.(x - o)): :func:`ligand` from its parameters as scalars (mM, mM/um, unit
    d, um), for the kernels' vectorised passes (eight locals bound before the loop)."""
    s = dx * (x - ox) + dy * (y - oy) + dz * (z - oz)
    return np.maximum(0.0, low + gradient * s)


@register_jitable
def _along(f, x, y, z):
    """d . (x - origin), um."""
    return f.direction_x * (x - f.origin_x) + f.direction_y * (y - f.origin_y) + f.direction_z * (z - f.origin_z)


@register_jitable
def _squared_distance(f, x, y, z):
    """|x - center|^2, um^2."""
    return (x - f.center_x) ** 2 + (y - f.center_y) ** 2 + (z - f.center_z) ** 2


@register_jitable
def _ramp(f, t):
    """A RAMP field's concentration at time t (mM)."""
    tc = min(max(t, f.start_time), f.end_time) - f.start_time
    if f.exponential:
        return f.start * math.exp(f.rate * tc)
    return max(0.0, f.start + f.rate * tc)


@register_jitable
def _axis_weight(x, o, h, n):
    """Grid cell index i (0 <= i <= n - 2) and weight f in [0, 1] of coordinate x (clamped to the grid)."""
    g = min(max((x - o) / h, 0.0), n - 1.0)
    i = min(int(math.floor(g)), int(n) - 2)
    return i, g - i


@register_jitable
def ligand_at(field, grid, x, y, z, t):
    """Ligand concentration (mM) at one lab point (um) and time t (s), any kind (compiled, scalars);
    ``grid`` is the grid field's array (:func:`encode_grid`)."""
    f = field
    kind = f.kind
    if kind <= LINEAR:
        return max(0.0, f.low + f.gradient * _along(f, x, y, z))
    if kind == EXPONENTIAL:
        return f.low * math.exp(f.inverse_length * _along(f, x, y, z))
    if kind == GAUSSIAN:
        return f.background + f.peak * math.exp(-_squared_distance(f, x, y, z) / (2.0 * f.sigma * f.sigma))
    if kind == STEP:
        return f.before if t < f.step_time else f.after
    if kind == RAMP:
        return _ramp(f, t)
    if kind == GRID:
        i, fx = _axis_weight(x, f.origin_x, f.spacing_x, f.n_x)
        j, fy = _axis_weight(y, f.origin_y, f.spacing_y, f.n_y)
        k, fz = _axis_weight(z, f.origin_z, f.spacing_z, f.n_z)
        c00 = grid[i, j, k] * (1.0 - fx) + grid[i + 1, j, k] * fx
        c10 = grid[i, j + 1, k] * (1.0 - fx) + grid[i + 1, j + 1, k] * fx
        c01 = grid[i, j, k + 1] * (1.0 - fx) + grid[i + 1, j, k + 1] * fx
        c11 = grid[i, j + 1, k + 1] * (1.0 - fx) + grid[i + 1, j + 1, k + 1] * fx
        return (c00 * (1.0 - fy) + c10 * fy) * (1.0 - fz) + (c01 * (1.0 - fy) + c11 * fy) * fz
    # DIFFUSING
    tau = t - f.start_time
    if tau <= 0.0:
        return f.background
    r = max(math.sqrt(_squared_distance(f, x, y, z)), f.radius)
    return f.background + f.source_rate / (4.0 * math.pi * f.diffusion * r) * math.erfc(
        r / math.sqrt(4.0 * f.diffusion * tau)
    )


def ligand_array(field, grid, x, y, z, t):
    """Ligand concentration (mM) at arrays of lab points (um) and one time t (s), any kind (NumPy)."""
    from scipy.special import erfc

    x, y, z = np.asarray(x, float), np.asarray(y, float), np.asarray(z, float)
    f = field
    kind = f.kind
    if kind <= LINEAR:
        return ligand(f, x, y, z)
    if kind == EXPONENTIAL:
        return f.low * np.exp(f.inverse_length * _along(f, x, y, z))
    if kind == GAUSSIAN:
        return f.background + f.peak * np.exp(-_squared_distance(f, x, y, z) / (2.0 * f.sigma * f.sigma))
    if kind == STEP:
        return np.full(x.shape, f.before if t < f.step_time else f.after)
    if kind == RAMP:
        return np.full(x.shape, _ramp(f, t))
    if kind == GRID:
        idx, wts = [], []
        for c, o, h, n in (
            (x, f.origin_x, f.spacing_x, f.n_x),
            (y, f.origin_y, f.spacing_y, f.n_y),
            (z, f.origin_z, f.spacing_z, f.n_z),
        ):
            g = np.clip((c - o) / h, 0.0, n - 1.0)
            i = np.minimum(np.floor(g).astype(np.int64), int(n) - 2)
            idx.append(i)
            wts.append(g - i)
        (i, j, k), (fx, fy, fz) = idx, wts
        out = np.zeros(x.shape)
        for di, wx in ((0, 1.0 - fx), (1, fx)):
            for dj, wy in ((0, 1.0 - fy), (1, fy)):
                for dk, wz in ((0, 1.0 - fz), (1, fz)):
                    out += grid[i + di, j + dj, k + dk] * wx * wy * wz
        return out
    tau = t - f.start_time
    if tau <= 0.0:
        return np.full(x.shape, f.background)
    r = np.maximum(np.sqrt(_squared_distance(f, x, y, z)), f.radius)
    return f.background + f.source_rate / (4.0 * math.pi * f.diffusion * r) * erfc(
        r / math.sqrt(4.0 * f.diffusion * tau)
    )


def field_values(field, grid, x, y, z, t):
    """Ligand (mM) at arrays of points and time t: :func:`ligand` for the paper's kinds (unchanged),
    else :func:`ligand_array`."""
    return ligand_array(field, grid, x, y, z, t) if is_general(field) else ligand(field, x, y, z)


@njit(cache=True)
def ligand_points(field, grid, x, y, z, t):
    """:func:`microswim.model.fields.ligand_at` (any field kind, as the kernels evaluate it) at 1-D
    float64 arrays of points x, y, z (um) and time t (s): mM."""
    out = np.empty(x.size)
    for i in range(x.size):
        out[i] = ligand_at(field, grid, x[i], y[i], z[i], t)
    return out


def initial_ligand(field, grid, x, y, z, t=0.0):
    """Ligand (mM) at 1-D arrays of points for the initial state: the paper's uniform and linear
    fields by :func:`microswim.model.fields.ligand` (arithmetic only), the extension fields by the
    kernels' own :func:`microswim.model.fields.ligand_at`, compiled (the C library's exp; NumPy's
    ``ligand_array`` would use NumPy's)."""
    if not is_general(field):
        return ligand(field, x, y, z)
    return ligand_points(
        field,
        grid,
        np.ascontiguousarray(x, float),
        np.ascontiguousarray(y, float),
        np.ascontiguousarray(z, float),
        float(t),
    )
