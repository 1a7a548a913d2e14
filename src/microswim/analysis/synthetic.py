"""Synthetic tracks with known answers, for testing and scoring the measures.

Like trackpy's ``artificial.py``: every generator returns a tracks table
(columns ``particle, frame, t, x, y, z``; um, s) and, where there is one, the
ground truth. Positions are exact at the sample times (no time-stepping error);
``noise_um`` adds independent Gaussian positional noise (um, per coordinate).
Randomness comes only from the ``rng`` argument (a numpy Generator).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy.spatial.transform import Rotation

from ..model.helix_kinematics import propulsion_kinematics

__all__ = [
    "helix_positions",
    "persistent_random_walk",
    "propelled_helix_track",
    "reorienting_helical_tracks",
    "straight_tracks",
    "table",
    "telegraph_tracks",
]


def table(positions, dt, *, particles=None, noise_um=0.0, rng=None):
    """Tracks table from stacked positions.

    Parameters
    ----------
    positions : list of (N_i, d) arrays, um, sampled every ``dt`` s from t = 0.
    dt : frame interval, s.
    particles : identifiers (default 0..n-1).
    noise_um : standard deviation of Gaussian noise added to each coordinate, um.
    """
    particles = range(len(positions)) if particles is None else particles
    parts = []
    for p, pos in zip(particles, positions):
        pos = np.asarray(pos, dtype=np.float64)
        if noise_um:
            pos = pos + rng.normal(0.0, noise_um, pos.shape)
        frame = np.arange(len(pos))
        d = dict(zip("xyz", pos.T))
        parts.append(pd.DataFrame({"particle": p, "frame": frame, "t": frame * dt, **d}))
    return pd.concat(parts, ignore_index=True)


def _unit(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


def _perp(a):
    """A unit vector perpendicular to unit vector a."""
    trial = np.eye(3)[np.argmin(np.abs(a))]
    return _unit(np.cross(a, trial))


def straight_tracks(n_tracks, n_frames, dt, speed_um_s, rng, *, dims=3):
    """Straight lines at constant speed in uniformly random directions.

    MSD(t) = v^2 t^2 exactly. Returns a tracks table.
    """
    dirs = rng.normal(size=(n_tracks, dims))
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    t = np.arange(n_frames) * dt
    starts = rng.uniform(-50, 50, (n_tracks, dims))
    return table([s + speed_um_s * t[:, None] * u for s, u in zip(starts, dirs)], dt)


def persistent_random_walk(n_tracks, n_frames, dt, speed_um_s, tau_s, rng, *, dims=3):
    """Run-and-tumble walk with uniformly random new directions.

    Runs at constant speed v (um/s) end at the events of a Poisson process of
    rate 1/tau; each new direction is uniform on the sphere (circle in 2D), so
    <v(0).v(t)> = v^2 exp(-t/tau) and MSD(t) = 2 v^2 tau^2 (t/tau - 1 + e^{-t/tau})
    exactly, D = v^2 tau / dims (Lovely and Dahlquist 1975). Sampled exactly at
    t = k dt, k < n_frames.
    """
    T = (n_frames - 1) * dt
    t = np.arange(n_frames) * dt
    out = []
    for _ in range(n_tracks):
        n_ev = rng.poisson(T / tau_s * 1.2 + 10) + 1
        ev = np.concatenate([[0.0], np.cumsum(rng.exponential(tau_s, n_ev))])
        while ev[-1] < T:
            ev = np.concatenate([ev, ev[-1] + np.cumsum(rng.exponential(tau_s, n_ev))])
        u = rng.normal(size=(len(ev), dims))
        u /= np.linalg.norm(u, axis=1, keepdims=True)
        vel = speed_um_s * u
        corner = np.vstack([np.zeros(dims), np.cumsum(vel[:-1] * np.diff(ev)[:, None], axis=0)])
        k = np.searchsorted(ev, t, side="right") - 1
        out.append(corner[k] + vel[k] * (t - ev[k])[:, None])
    return table(out, dt)


def helix_positions(t, radius_um, pitch_um, frequency_hz, *, axis=(0, 0, 1), handedness=1, phase=0.0, origin=(0, 0, 0)):
    """Points of an exact circular helix, (N, 3) um.

    ``r(t) = o + (p f t) a + R [c(t) - c(0)]``, ``c(t) = cos(h w t + phase) u +
    sin(h w t + phase) (a x u)``, w = 2 pi f, u a unit vector perpendicular to the
    axis a, h = +1 (right-handed: anticlockwise about a while advancing along a)
    or -1. Speed ``sqrt((p f)^2 + (2 pi f R)^2)``; r(0) = o.
    """
    a = _unit(axis)
    u = _perp(a)
    w = np.cross(a, u)
    t = np.asarray(t, dtype=np.float64)[:, None]
    ang = handedness * 2 * np.pi * frequency_hz * t + phase
    circ = np.cos(ang) * u + np.sin(ang) * w - (np.cos(phase) * u + np.sin(phase) * w)
    return np.asarray(origin, dtype=np.float64) + pitch_um * frequency_hz * t * a + radius_um * circ


def _rotating_path(t, v, omega):
    """Path of a body whose lab velocity v rotates about constant omega: exact."""
    t = np.asarray(t, dtype=np.float64)[:, None]
    w = np.linalg.norm(omega)
    if w == 0:
        return v * t
    n = omega / w
    v_par = (v @ n) * n
    v_perp = v - v_par
    return v_par * t + (np.sin(w * t) * v_perp + (1 - np.cos(w * t)) * np.cross(n, v_perp)) / w


def propelled_helix_track(
    t, force_pN, torque_pN_um, radius_um, viscosity, *, rng=None, r_body=None, e_body=None, rotation=None
):
    """Centre path of a sphere driven by one running bacterium (MODEL.md section 1).

    Body frame: F = f e, T = tau e + r x (f e), |r| = R, e . r = 0;
    v = F / (6 pi eta R), omega = T / (8 pi eta R^3), both constant in the body
    frame, so the lab velocity rotates about the fixed lab omega and the path is
    the exact helix ``x(t) = (v.n) n t + [sin(w t) v_perp + (1 - cos(w t)) n x v_perp] / w``.

    Parameters
    ----------
    t : (N,) times, s.  force_pN : f, pN.  torque_pN_um : tau, pN um.
    radius_um : R, um.  viscosity : eta, pN s / um^2.
    r_body, e_body : attachment point and axis (defaults (R, 0, 0), (0, 1, 0)).
    rotation : scipy Rotation body -> lab (default: random if rng, else identity).

    Returns (positions (N, 3) um, kinematics dict from
    :func:`microswim.model.helix_kinematics.propulsion_kinematics`, in the lab frame).
    """
    r_body = np.array([radius_um, 0.0, 0.0]) if r_body is None else np.asarray(r_body, float)
    e_body = np.array([0.0, 1.0, 0.0]) if e_body is None else np.asarray(e_body, float)
    if rotation is None:
        rotation = Rotation.random(random_state=rng) if rng is not None else Rotation.identity()
    kin = propulsion_kinematics(force_pN, torque_pN_um, radius_um, viscosity, r_body, e_body)
    v, omega = rotation.apply(kin["v"]), rotation.apply(kin["omega"])
    kin = {**kin, "v": v, "omega": omega}
    return _rotating_path(t, v, omega), kin


def reorienting_helical_tracks(
    n_tracks,
    duration_s,
    dt,
    rng,
    *,
    radius_um=1.0,
    pitch_um=6.0,
    frequency_hz=2.0,
    handedness=1,
    segment_min_s=2.0,
    segment_mean_s=2.0,
    angle_range_deg=(30.0, 150.0),
    pause_s=0.0,
    noise_um=0.0,
):
    """Tracks made of helical segments joined by abrupt reorientations.

    Each segment lasts ``segment_min_s + Exp(segment_mean_s)`` s and is an exact
    helix (:func:`helix_positions`) of the given radius (um), pitch (um),
    frequency (Hz) and handedness, random phase. At each reorientation the axis
    turns by an angle drawn uniformly from ``angle_range_deg`` about a uniformly
    random direction perpendicular to it; the body then rests for ``pause_s`` s
    (a tumble) and sets off on the new helix. Positions are continuous.

    Returns
    -------
    tracks : tracks table (um, s), ``n_tracks`` particles, frames every ``dt`` s.
    events : DataFrame ``particle, t_s`` (start of the interruption, s),
        ``t_end_s`` (end of the pause, s), ``angle_deg`` (angle between the
        oriented helix axes before and after).
    """
    t = np.arange(int(round(duration_s / dt)) + 1) * dt
    positions, events = [], []
    for p in range(n_tracks):
        axis = _unit(rng.normal(size=3))
        start, origin = -rng.uniform(0, segment_mean_s), rng.uniform(-20, 20, 3)
        pos = np.empty((len(t), 3))
        while start < t[-1]:
            end = start + segment_min_s + rng.exponential(segment_mean_s)
            sel = (t >= start) & (t < end)
            phase = rng.uniform(0, 2 * np.pi)
            pos[sel] = helix_positions(
                t[sel] - start,
                radius_um,
                pitch_um,
                frequency_hz,
                axis=axis,
                handedness=handedness,
                phase=phase,
                origin=origin,
            )
            origin = helix_positions(
                [end - start],
                radius_um,
                pitch_um,
                frequency_hz,
                axis=axis,
                handedness=handedness,
                phase=phase,
                origin=origin,
            )[0]
            rest = (t >= end) & (t < end + pause_s)
            pos[rest] = origin
            theta = np.deg2rad(rng.uniform(*angle_range_deg))
            psi = rng.uniform(0, 2 * np.pi)
            u = _perp(axis)
            turn = np.cos(psi) * u + np.sin(psi) * np.cross(axis, u)
            new_axis = Rotation.from_rotvec(theta * turn).apply(axis)
            if end + pause_s < t[-1] and end > t[0]:
                events.append((p, end, end + pause_s, np.rad2deg(theta)))
            axis, start = new_axis, end + pause_s
        positions.append(pos)
    tracks = table(positions, dt, noise_um=noise_um, rng=rng)
    ev = pd.DataFrame(events, columns=["particle", "t_s", "t_end_s", "angle_deg"])
    return tracks, ev


def telegraph_tracks(n_tracks, n_frames, dt, speed_um_s, rate_up_hz, rate_down_hz, rng, *, start_x_um=0.0):
    """1D run-and-reverse motion along x (y = z = 0) with heading-dependent rates.

    Velocity +v or -v; a run heading +x (up) reverses at rate ``rate_up_hz``,
    one heading -x at ``rate_down_hz`` (exponential run times). Exact at the
    sample times. True reversal bias (r_down - r_up) / (r_down + r_up).
    """
    T = (n_frames - 1) * dt
    t = np.arange(n_frames) * dt
    out = []
    for _ in range(n_tracks):
        h = rng.choice([1.0, -1.0])
        ev, heads = [0.0], [h]
        while ev[-1] < T:
            ev.append(ev[-1] + rng.exponential(1.0 / (rate_up_hz if h > 0 else rate_down_hz)))
            h = -h
            heads.append(h)
        ev, vel = np.array(ev), speed_um_s * np.array(heads)
        corner = np.concatenate([[start_x_um], start_x_um + np.cumsum(vel[:-1] * np.diff(ev))])
        k = np.searchsorted(ev, t, side="right") - 1
        x = corner[k] + vel[k] * (t - ev[k])
        out.append(np.column_stack([x, np.zeros_like(x), np.zeros_like(x)]))
    return table(out, dt)
