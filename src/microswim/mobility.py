"""Stokes mobility of a sphere and the exact screw motion of a rigid body (paper Eq. 3-4).

Units: viscosity eta in pN s/um^2, radius R in um, force pN, torque pN um, velocity um/s,
angular velocity rad/s.
"""

from __future__ import annotations

import numpy as np
from numba.extending import register_jitable


@register_jitable
def translational_mobility(eta, R):
    """v = F / (6 pi eta R): mobility 1 / (6 pi eta R), um/(pN s) (paper Eq. 3)."""
    return 1.0 / (6.0 * np.pi * eta * R)


@register_jitable
def rotational_mobility(eta, R):
    """omega = T / (8 pi eta R^3): mobility 1 / (8 pi eta R^3), 1/(pN um s) (paper Eq. 4)."""
    return 1.0 / (8.0 * np.pi * eta * R**3)


@register_jitable
def screw_displacement(vx, vy, vz, wx, wy, wz, dt):
    """Displacement over dt of a body whose body-frame velocity is constant while it spins at omega.

    The lab velocity turns with the body, v(s) = exp(s [omega]x) v, so the exact displacement is

        d = dt [A v + B dt (omega x v) + C dt^2 omega (omega . v)],
        A = sin(th)/th, B = (1 - cos(th))/th^2, C = (1 - A)/th^2, th = |omega| dt.

    This makes a bacterium with constant force and torque trace its helix exactly, at any dt.
    """
    th2 = (wx * wx + wy * wy + wz * wz) * dt * dt
    th = np.sqrt(th2)
    A = np.sinc(th / np.pi)
    half = np.sinc(th / (2.0 * np.pi))
    B = 0.5 * half * half
    C = (1.0 - A) / np.maximum(th2, 1e-300)
    cx = wy * vz - wz * vy
    cy = wz * vx - wx * vz
    cz = wx * vy - wy * vx
    wv = (wx * vx + wy * vy + wz * vz) * C * dt * dt
    return (
        dt * (A * vx + B * dt * cx + wv * wx),
        dt * (A * vy + B * dt * cy + wv * wy),
        dt * (A * vz + B * dt * cz + wv * wz),
    )


def helix_of(v: np.ndarray, omega: np.ndarray) -> dict[str, float]:
    """Closed-form helix of a body moving at constant body-frame v and omega (MODEL.md s. 1).

    v, omega: lab-frame 3-vectors at one instant (um/s, rad/s). Returns the angular speed
    |omega| (rad/s), the pitch 2 pi (v . w)/|omega| (um, signed: > 0 right-handed), the radius
    |v - (v . w) w| / |omega| (um) and the speed along the axis (um/s), w = omega/|omega|.
    """
    v = np.asarray(v, float)
    omega = np.asarray(omega, float)
    wn = float(np.linalg.norm(omega))
    w = omega / wn
    along = float(v @ w)
    return {
        "angular_speed": wn,
        "pitch": 2 * np.pi * along / wn,
        "radius": float(np.linalg.norm(v - along * w)) / wn,
        "axial_speed": along,
    }
