"""Magnetic steering (extension): with propulsion off a body-fixed moment relaxes onto a static field
as tan(theta/2) = tan(theta0/2) exp(-m B t / (8 pi eta R^3)), and follows a rotating field below the
step-out frequency with the lag sin(phi) = 2 pi f / (m B mu_r)."""

import math

import numpy as np
from conftest import scenario

from microswim.engine import advance, init
from microswim.model.magnetic import relaxation_angle
from microswim.model.rotations import rotate

OFF = {"run_force": 0.0, "tumble_force": 0.0, "run_torque": 0.0, "tumble_torque": 0.0}
R, M, B = 1.1, 0.05, 2.0  # um, pN um / mT, mT
MU_R = 1.0 / (8 * math.pi * 1e-3 * R**3)


def _beads(field, thetas):
    groups = [
        {
            "count": 1,
            "radius": R,
            "orientation": "identity",
            "propulsion": OFF,
            "magnetic_moment": [M * math.cos(t), M * math.sin(t), 0.0],
        }
        for t in thetas
    ]
    return scenario(
        simulation={"duration": 2.0, "dt": 5e-4, "seed": 0}, environment={"magnetic_field": field}, microswimmers=groups
    )


def _moment_lab(st):
    return rotate(st.swimmers.quat, st.options["magnetic"].mag)


def test_moment_relaxes_onto_a_static_field_as_the_analytic_solution():
    thetas = np.radians([20.0, 90.0, 150.0, 179.0])
    params, st = init(_beads({"static": [B, 0.0, 0.0]}, thetas))
    for t in (0.05, 0.1, 0.2, 0.4):
        advance(params, st, int(round((t - st.step * params.dt) / params.dt)))
        m = _moment_lab(st)
        got = np.arccos(np.clip(m[:, 0] / M, -1, 1))
        np.testing.assert_allclose(got, relaxation_angle(thetas, M * B, MU_R, t), atol=2e-3)
        np.testing.assert_allclose(m[:, 2], 0.0, atol=1e-12)  # stays in the plane of m and B


def test_moment_follows_a_rotating_field_with_the_analytic_lag():
    wc = M * B * MU_R  # rad/s, the step-out angular frequency
    f = 0.5 * wc / (2 * math.pi)
    params, st = init(_beads({"amplitude": B, "frequency": f, "axis": "z"}, [0.0]))
    rec = st.options["magnetic"]
    advance(params, st, int(round(5.0 / params.dt)))  # relaxes to the locked lag at rate wc cos(phi) = 2.6 /s
    t = st.step * params.dt
    u, w = rec.rotation_u, rec.rotation_w
    Bdir = math.cos(2 * math.pi * f * t) * u + math.sin(2 * math.pi * f * t) * w
    m = _moment_lab(st)[0] / M
    lag = math.atan2(np.dot(np.cross(m, Bdir), [0, 0, 1]), np.dot(m, Bdir))
    assert abs(lag - math.asin(2 * math.pi * f / wc)) < 5e-3, lag
