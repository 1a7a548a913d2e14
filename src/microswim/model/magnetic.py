"""Magnetic steering (extension, docs/extensions.md): a body-fixed moment in a uniform field.

Units: moment m in pN um / mT (1 pN um / mT = 1e-15 A m^2 = 1e-15 J/T), field B in mT, so the
torque m x B is in pN um. The field (config.MagneticField) is

    B(t) = B_static + B_rot (cos(2 pi f t) u + sin(2 pi f t) w)

with (u, w) the basis of the plane perpendicular to the rotation axis from
rotations.perpendicular_basis (so u x w = axis), held by the option's record
(:class:`MagneticArrays`: ``B_static``, ``B_rotating``, ``frequency``, ``rotation_u``,
``rotation_w``). The torque on a bead is added to the lab-frame torque of its bacteria before the
rotational mobility (engine step 3), with B at the start of the step.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba.extending import register_jitable

from ..config import MagneticField
from .option import KernelCode, Option, scalar, var
from .propulsion import cross
from .rotations import perpendicular_basis, quat_rotate


@register_jitable
def field_at(B_static, B_rotating, frequency, u, w, t):
    """B(t) = B_static + B_rotating (cos(2 pi f t) u + sin(2 pi f t) w), mT, as three components
    (B_static, u, w: (3,) arrays; B_rotating mT, frequency Hz, t s)."""
    c = B_rotating * np.cos(2.0 * np.pi * frequency * t)
    s = B_rotating * np.sin(2.0 * np.pi * frequency * t)
    return (
        B_static[0] + c * u[0] + s * w[0],
        B_static[1] + c * u[1] + s * w[1],
        B_static[2] + c * u[2] + s * w[2],
    )


def relaxation_angle(theta0, mB, mu_r, t):
    """Analytic angle between moment and a static field, no other torque (overdamped):
    d theta/dt = -mu_r m B sin(theta), so tan(theta/2) = tan(theta0/2) exp(-mu_r m B t)."""
    return 2.0 * np.arctan(np.tan(0.5 * theta0) * np.exp(-mu_r * mB * np.asarray(t)))


class MagneticArrays(NamedTuple):
    """The magnetic option's record."""

    mag: var("(S, 3)", "pN um / mT", "body-frame magnetic moment of each bead (0 without)")
    B_static: var("(3,)", "mT", "the static part of the field (0 without a field)")
    B_rotating: scalar("mT", "the rotating part's amplitude")
    frequency: scalar("Hz", "the rotating part's frequency f")
    rotation_u: var("(3,)", "1", "the unit vector along which the rotating part points at t = 0")
    rotation_w: var("(3,)", "1", "the unit vector it points along a quarter turn later (u x w = the axis)")


def build(scenario, params, sw, layout) -> MagneticArrays:
    moments = [g.magnetic_moment or (0.0, 0.0, 0.0) for g in layout.swimmer_groups]
    return MagneticArrays(mag=layout.per_bead(moments, (3,)), **encode_magnetic(scenario.environment.magnetic_field))


def encode_magnetic(field: MagneticField | None) -> dict:
    """The field's part of :class:`MagneticArrays`, by name (zeros without a field)."""
    if field is None:
        return dict(B_static=np.zeros(3), B_rotating=0.0, frequency=0.0, rotation_u=np.zeros(3), rotation_w=np.zeros(3))
    ax = np.asarray(field.axis, float)
    basis = perpendicular_basis(ax[0], ax[1], ax[2])
    return dict(
        B_static=np.asarray(field.static, float),
        B_rotating=float(field.amplitude),
        frequency=float(field.frequency),
        rotation_u=np.array(basis[:3], float),
        rotation_w=np.array(basis[3:], float),
    )


def _field(rec: MagneticArrays, t):
    """B(t) of the option's record, mT."""
    return field_at(rec.B_static, rec.B_rotating, rec.frequency, rec.rotation_u, rec.rotation_w, t)


def _numpy_load(step, rec):
    """Reference: the torque (R m) x B(t) added to the beads' lab-frame torques (S, 3)."""
    Q = step.Q
    mlab = quat_rotate(Q[:, 0], Q[:, 1], Q[:, 2], Q[:, 3], rec.mag[:, 0], rec.mag[:, 1], rec.mag[:, 2])
    return step._replace(torque=step.torque + np.stack(cross(*mlab, *_field(rec, step.t0)), 1))


def _kernel_step(t0, B_static, B_rotating, frequency, rotation_u, rotation_w):
    """Kernel, each step: the field B(t0), handed on to the beads."""
    Bx, By, Bz = field_at(B_static, B_rotating, frequency, rotation_u, rotation_w, t0)
    return Bx, By, Bz


def _kernel_load(s, qw, qx, qy, qz, mag, Bx, By, Bz, Tlx, Tly, Tlz):
    """Kernel, each mobile bead: the torque (R m) x B added to its lab-frame torque."""
    mx, my, mz = quat_rotate(qw, qx, qy, qz, mag[s, 0], mag[s, 1], mag[s, 2])
    tx, ty, tz = cross(mx, my, mz, Bx, By, Bz)
    Tlx, Tly, Tlz = Tlx + tx, Tly + ty, Tlz + tz
    return Tlx, Tly, Tlz


OPTION = Option(
    name="magnetic",
    summary="magnetic steering: the torque (R m) x B(t) of a body-fixed moment m in a uniform field B(t)",
    record=MagneticArrays,
    build=build,
    swimmer=KernelCode(
        active=lambda params, rec: bool(rec.mag.any()),
        places={"step": _kernel_step, "load": _kernel_load},
    ),
    numpy={"load": _numpy_load},
    prefix="mag",
)
