"""One running bacterium with the noise off: the exact helix of MODEL.md s. 1; Stokes speeds."""

import numpy as np
import pytest
from conftest import run_steps, scenario

from microswim.model.mobility import helix_of, rotational_mobility, translational_mobility
from microswim.model.rotations import rotate

ETA = 1e-3
QUIET = {"force_oscillation": 0.0, "torque_oscillation": 0.0}
FROZEN = {"omega0": 0.0}  # no switching


def single(R=1.1, propulsion=None, dt=1e-3, axis=(0.0, 1.0, 0.2), point=(1.0, 0.0, 0.0)):
    # an explicit design: axis given (any direction; tangent one for the standard helix)
    return scenario(
        simulation={"duration": 2.0, "dt": dt},
        pathway=FROZEN,
        microswimmers=[
            {
                "count": 1,
                "radius": R,
                "bacteria": 1,
                "attachment": "explicit",
                "points": [point],
                "axes": [axis],
                "orientation": "random",
                "initial_motor": "run",
                "propulsion": {**QUIET, **(propulsion or {})},
            }
        ],
    )


def expected_motion(sc, state0):
    """Lab-frame v and omega at t = 0 from the closed form F = f e, T = tau e + r x f e."""
    g = sc.microswimmers[0]
    p = g.propulsion
    sw = state0.swimmers
    r, e = sw.r[0], sw.e[0]
    F = p.run_force * e
    T = p.run_torque * e + np.cross(r, F)
    v = rotate(sw.quat[0], F) * translational_mobility(ETA, g.radius)
    om = rotate(sw.quat[0], T) * rotational_mobility(ETA, g.radius)
    return v, om


def helix_positions(x0, v, om, t):
    """Exact helix: x(t) = x0 + v_par t + [sin(wt) v_perp + (1 - cos(wt)) (k x v_perp)] / w."""
    w = np.linalg.norm(om)
    k = om / w
    vpar = (v @ k) * k
    vperp = v - vpar
    wt = w * t[:, None]
    return x0 + vpar * t[:, None] + (np.sin(wt) * vperp + (1 - np.cos(wt)) * np.cross(k, vperp)) / w


@pytest.mark.parametrize("dt", [1e-3, 1e-2])
def test_exact_helix(dt):
    sc = single(axis=(0.0, 1.0, 0.0), dt=dt)
    from microswim.engine import init

    _, s0 = init(sc)
    v, om = expected_motion(sc, s0)
    x0 = s0.swimmers.pos[0].copy()
    n = int(round(1.0 / dt))
    _, _, _, frames = run_steps(sc, n, record_every=max(1, n // 100))
    t = np.arange(len(frames)) * dt * max(1, n // 100)
    want = helix_positions(x0, v, om, t)
    assert np.abs(frames[:, 0] - want).max() < 1e-9
    # the closed-form numbers for the paper's cell on a 2.2 um bead
    h = helix_of(v, om)
    f, tau, R = 0.3, 0.7, 1.1
    assert h["angular_speed"] == pytest.approx(np.hypot(tau, R * f) / (8 * np.pi * ETA * R**3), rel=1e-12)
    assert np.linalg.norm(v) == pytest.approx(f / (6 * np.pi * ETA * R), rel=1e-12)
    assert h["radius"] > 0 and h["pitch"] > 0  # run torque along +e: right-handed helix


def test_helix_radius_pitch_from_track():
    """The simulated track's radius, pitch and angular speed equal the closed form."""
    sc = single(axis=(0.0, 0.6, 0.8))
    from microswim.engine import init

    _, s0 = init(sc)
    v, om = expected_motion(sc, s0)
    h = helix_of(v, om)
    _, _, _, frames = run_steps(sc, 2000, record_every=1)
    x = frames[:, 0]
    k = om / np.linalg.norm(om)
    along = x @ k
    perp = x - along[:, None] * k
    vperp = v - (v @ k) * k
    centre = perp[0] + np.cross(k, vperp) / h["angular_speed"]  # the axis, from x(0) and v(0)
    turns = int(np.floor(h["angular_speed"] * 2.0 / (2 * np.pi)))
    m = int(round(turns * 2 * np.pi / h["angular_speed"] / 1e-3))
    radius = np.linalg.norm(perp - centre, axis=1)
    assert radius == pytest.approx(np.full_like(radius, h["radius"]), rel=1e-6)
    assert (along[m] - along[0]) / turns == pytest.approx(h["pitch"], rel=2e-3)  # m is whole steps, not whole turns


def test_circle_without_motor_torque():
    """No motor torque: T = r x f e is perpendicular to v, so the pitch is 0 and the track a circle."""
    sc = single(propulsion={"run_torque": 0.0}, axis=(0.0, 1.0, 0.0))
    from microswim.engine import init

    _, s0 = init(sc)
    v, om = expected_motion(sc, s0)
    h = helix_of(v, om)
    assert abs(h["pitch"]) < 1e-12
    _, _, _, frames = run_steps(sc, 2000, record_every=10)
    x = frames[:, 0]
    k = om / np.linalg.norm(om)
    assert np.ptp(x @ k) < 1e-9  # stays in one plane
    c = x.mean(axis=0)
    # radius |v|/|omega| = (f/6 pi eta R)/(R f/8 pi eta R^3) = 4 R / 3
    assert h["radius"] == pytest.approx(4 * 1.1 / 3, rel=1e-12)
    assert np.linalg.norm(x - c, axis=1).max() < 2 * h["radius"] + 1e-9


@pytest.mark.parametrize("n", [1, 2, 4])
def test_stokes_speed_aligned_cells(n):
    """n cells on the equator all pushing along +z: speed n f / (6 pi eta R), spin n tau / (8 pi eta R^3)."""
    ang = 2 * np.pi * np.arange(n) / n
    pts = [(float(np.cos(a)), float(np.sin(a)), 0.0) for a in ang]
    R = 1.5
    sc = scenario(
        simulation={"duration": 1.0},
        pathway=FROZEN,
        microswimmers=[
            {
                "count": 1,
                "radius": R,
                "bacteria": n,
                "attachment": "explicit",
                "points": pts,
                "axes": [(0.0, 0.0, 1.0)] * n,
                "orientation": "identity",
                "initial_motor": "run",
                "propulsion": QUIET,
            }
        ],
    )
    if n == 1:
        return  # one off-centre cell is a helix, tested above
    _, st, _, frames = run_steps(sc, 500, record_every=500)
    disp = frames[-1, 0] - frames[0, 0]
    assert disp[:2] == pytest.approx([0.0, 0.0], abs=1e-9)
    assert disp[2] / 0.5 == pytest.approx(n * 0.3 / (6 * np.pi * ETA * R), rel=1e-12)
    # spin about z by n tau/(8 pi eta R^3) * t
    x_axis = rotate(st.swimmers.quat[0], np.array([1.0, 0.0, 0.0]))
    angle = np.arctan2(x_axis[1], x_axis[0])
    want = n * 0.7 / (8 * np.pi * ETA * R**3) * 0.5
    assert np.angle(np.exp(1j * (angle - want))) == pytest.approx(0.0, abs=1e-8)


def test_tumbling_cell_pushes_nothing():
    """A tumbling cell (force 0, torque -0.4 e) only spins the bead, about -e."""
    sc = scenario(
        pathway=FROZEN,
        microswimmers=[
            {
                "count": 1,
                "radius": 1.1,
                "bacteria": 1,
                "attachment": "explicit",
                "points": [(1.0, 0, 0)],
                "axes": [(0, 1.0, 0)],
                "orientation": "identity",
                "initial_motor": "tumble",
                "propulsion": QUIET,
            }
        ],
    )
    _, st, _, frames = run_steps(sc, 100, record_every=100)
    assert np.abs(frames[-1, 0] - frames[0, 0]).max() < 1e-12
    q = st.swimmers.quat[0]
    axis = q[1:] / np.linalg.norm(q[1:])
    assert axis == pytest.approx([0.0, -1.0, 0.0], abs=1e-12)
