"""The engine: ``init(scenario) -> (params, state)`` and ``advance(params, state, n_steps)``.

``advance`` runs the time loop between two recording points inside one compiled numba kernel
(:mod:`microswim.engine.kernels`, backend ``"numba"``) or in the plain NumPy reference
(:mod:`microswim.engine.reference`, backend ``"numpy"``); both update the state in place, draw the same
counter-based random numbers (:mod:`microswim.numerics.rng`) and return the same wall events.

Order of one step of length dt, for every bacterium then every body:

1. a sticky-held body whose residence time is over is released;
2. each bacterium senses L at its lab position, computes a(m, L), steps m by Euler
   (dm = dt (K_R (1 - a) - K_B a)) and spends k dt of its switching hazard, switching when
   the hazard is used up (the law of switching with probability 1 - exp(-k dt) per step);
3. microswimmers: the force and torque of every attached cell in its new state (with the
   oscillation) are summed in the body frame (Eq. 1-2), turned into v and omega (Eq. 3-4),
   and the bead moves by the exact screw motion over dt and rotates by exp(omega dt);
   free cells: a run->tumble switch turns the heading by a tumble angle, a running cell's
   heading turns by the rotational-diffusion angle, and the cell moves by speed * e * dt;
4. walls.
"""

from __future__ import annotations

import math

import numpy as np

from ..config import FreeBacteria, Microswimmers, Scenario, ScenarioError, StartRegion
from ..config import Walls as WallsConfig
from ..model import pathway as pw
from ..model.bodies import axis_basis, explicit_attachment, random_attachment
from ..model.brownian import body_streams, thermal_energy
from ..model.fields import encode_field, encode_grid, initial_ligand
from ..model.mobility import rotational_mobility, translational_mobility
from ..model.multiblob.geometry import attachment_without_overlap
from ..model.option import Layout
from ..model.rotations import random_quaternions, rotate
from ..model.walls import STICKY, encode_box, encode_walls
from ..numerics import libm
from ..numerics.rng import run_key, stream_start
from .options import build_options
from .state import Box, FreeCells, FreeGroups, Params, Pathway, State, Swimmers, WallRules


def pathway_record(scenario: Scenario) -> Pathway:
    """The scenario's pathway constants (the paper's Tar cluster by default; a mixed Tar/Tsr
    cluster, an extension, has w_tsr > 0, see pathway.mixed_energy)."""
    p = scenario.pathway
    N, K_i, K_a, w, K_i2, K_a2 = p.cluster()
    return Pathway(
        *map(float, (N, p.alpha, p.m0, K_i, K_a, p.K_R, p.K_B, p.beta, p.omega0, p.g0, p.g1, p.K_D, w, K_i2, K_a2))
    )


def make_params(scenario: Scenario) -> Params:
    sim = scenario.simulation
    box = scenario.environment.box
    has_box, low, high = encode_box(box)
    if box is not None:
        walls_swim = WallRules(*encode_walls(box.walls))
        walls_free = WallRules(*encode_walls(box.free_bacteria_walls or box.walls))
    else:
        walls_swim = walls_free = WallRules(*encode_walls(WallsConfig()))  # unused without a box
    # shortest hold on a sticky wall (for an exponential one, a tenth of its mean): sizes the event buffers
    holds = [r if d == 0 else 0.1 * r for walls in (walls_swim, walls_free) for c, r, d in zip(*walls) if c == STICKY]
    res_min = min(holds or [math.inf])
    kT = thermal_energy(scenario.fluid.temperature)
    rows = [_free_group(g, sim.dt, kT, scenario.fluid.viscosity) for g in scenario.free_bacteria]
    n_fields = len(FreeGroups._fields)
    groups = FreeGroups(*np.array(rows or np.zeros((0, n_fields))).reshape(-1, n_fields).T.copy())
    return Params(
        dt=sim.dt,
        key=run_key(sim.seed),
        pathway=pathway_record(scenario),
        ligand=encode_field(scenario),
        ligand_grid=encode_grid(scenario),
        box=Box(has_box, low, high),
        walls_swim=walls_swim,
        walls_free=walls_free,
        groups=groups,
        shortest_hold=res_min,
    )


def _free_group(g: FreeBacteria, dt: float, kT: float, eta: float) -> list[float]:
    """One group's FreeGroups values, in its field order. Rotational diffusion turns the heading
    each running step by the fixed angle theta = arccos(exp(-2 D_r dt)) about a uniformly random
    azimuth, so that the heading correlation decays exactly as <e(t).e(0)> = exp(-2 D_r t) at the
    step times. Brownian cells (extension) diffuse with D = kT / (6 pi eta a)."""
    theta = math.acos(math.exp(-2.0 * g.rotational_diffusion * dt))
    D = kT * translational_mobility(eta, g.brownian_radius) if g.brownian else 0.0
    return [
        g.run_speed,
        g.tumble_speed,
        g.rotational_diffusion,
        math.radians(g.tumble_angle_mean_deg),
        math.radians(g.tumble_angle_sd_deg),
        math.cos(theta),
        math.sin(theta),
        D,
    ]


def _positions(rng, spec, n: int, low, high, margin: float) -> np.ndarray:
    if spec is None:
        spec = "random" if np.isfinite(low).all() else (0.0, 0.0, 0.0)
    if isinstance(spec, StartRegion):  # uniform in a box, or in a ball (radius R u^(1/3), isotropic direction)
        if spec.low is not None:
            return rng.uniform(np.asarray(spec.low, float), np.asarray(spec.high, float), size=(n, 3))
        u = rng.normal(size=(n, 3))
        u /= np.linalg.norm(u, axis=1, keepdims=True)
        r = spec.radius * rng.random(n) ** (1.0 / 3.0)
        return np.asarray(spec.center, float) + r[:, None] * u
    if spec == "random":
        return rng.uniform(low + margin, high - margin, size=(n, 3))
    arr = np.asarray(spec, float)
    return np.broadcast_to(arr, (n, 3)).copy() if arr.ndim == 1 else arr.copy()


def _mixed(L, K_i, K_a, w, K_i2, K_a2):
    return pw.mixed_energy(L, K_i, K_a, w, K_i2, K_a2)


_adapted_methylation = libm.elementwise(pw.adapted_methylation, 7)
_mixed_energy = libm.elementwise(_mixed, 6)
_tumble_bias = libm.elementwise(pw.tumble_bias, 4)


def _initial_pathway(
    rng, params: Params, L: np.ndarray, initial_motor: np.ndarray, locked: np.ndarray
) -> tuple[np.ndarray, ...]:
    """Adapted methylation (a = a0 at the local L), motor states (stationary draw, or fixed),
    activity a0 and the switching hazard left, Exp(1) (see pathway.spend_hazard).

    Mutants (``locked``, extension): the motor of a smooth or tumbly cell is fixed by
    ``initial_motor`` and its hazard is +inf, so that it never switches (inf - k dt = inf)."""
    p = params.pathway
    a0 = pw.adapted_activity(p.K_R, p.K_B)
    # the transcendental parts through libm: the same bits on every machine (see libm.py)
    if p.mixed:  # mixed receptor cluster (extension)
        lig = _mixed_energy(L, p.K_i, p.K_a, p.w_tsr, p.K_i_tsr, p.K_a_tsr)
        m = p.m0 + (lig - math.log(1.0 / a0 - 1.0) / p.N) / p.alpha
    else:
        m = _adapted_methylation(L, p.N, p.alpha, p.m0, p.K_i, p.K_a, a0)
    bias = _tumble_bias(p.beta * a0, p.g0, p.g1, p.K_D)
    drawn = (rng.random(L.shape) < bias).astype(np.int8)
    motor = np.where(initial_motor < 0, drawn, initial_motor).astype(np.int8)
    hazard = -libm.log1p(-rng.random(L.shape))  # -ln(1 - U), U in [0, 1): Exp(1)
    hazard[locked] = np.inf
    return m, motor, np.full(L.shape, a0), hazard


_MOTOR_CODE = {"stationary": -1, "run": 0, "tumble": 1}
_STRAIN_MOTOR = {"smooth": 0, "tumbly": 1}


def _motor_codes(g, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Initial motor codes and the locked mask of n cells of group g (mutant strains lock the motor)."""
    code = _STRAIN_MOTOR.get(g.strain, _MOTOR_CODE[g.initial_motor])
    return np.full(n, code), np.full(n, g.strain in _STRAIN_MOTOR)


def _cluster_attachment(rng, n: int, g: Microswimmers) -> tuple[np.ndarray, np.ndarray]:
    """n random attachments of cells whose bodies (``g.cell_shape``) do not overlap (random sequential
    addition); a bead too full for them is a ScenarioError naming the group's fields."""
    shape = g.cell_shape
    try:
        return attachment_without_overlap(
            rng,
            n,
            g.radius,
            shape.length,
            shape.width,
            shape.bundle_length,
            shape.bundle_width,
            math.radians(g.tilt_max_deg),
        )
    except RuntimeError as err:
        raise ScenarioError(
            f"microswimmers (radius {g.radius} um, bacteria {g.bacteria}, mobility = 'cluster'): {err}; allowed: fewer "
            "or smaller cells (cells.length, cells.width), or a larger bead"
        ) from None


def _init_swimmers(rng, scenario: Scenario, params: Params) -> tuple[Swimmers, Layout]:
    """The core record of the microswimmers, and where each bead and cell comes from (for the
    options' records). The set-up draws come from ``rng`` in a fixed order (positions, orientations
    and attachments group by group, then the pathway's), so a seed gives the same population."""
    eta = scenario.fluid.viscosity
    pos, quat, radius, prop, counts, r, e, init_motor, locked = [], [], [], [], [], [], [], [], []
    mu_t, mu_r, shared = [], [], []
    for g in scenario.microswimmers:
        g: Microswimmers
        pos.append(_positions(rng, g.position, g.count, params.low, params.high, g.radius))
        still = np.tile([1.0, 0, 0, 0], (g.count, 1))
        quat.append(random_quaternions(rng, g.count) if g.orientation == "random" else still)
        radius.append(np.full(g.count, g.radius))
        mu_t.append(np.full(g.count, translational_mobility(eta, g.radius) / g.drag_factor_translation))
        mu_r.append(np.full(g.count, rotational_mobility(eta, g.radius) / g.drag_factor_rotation))
        p = g.propulsion
        # columns F_RUN ... OSC_T (state.Propulsion's fields)
        row = [p.run_force, p.tumble_force, p.run_torque, p.tumble_torque, p.force_oscillation, p.torque_oscillation]
        prop.append(np.tile(row, (g.count, 1)))
        if isinstance(g.bacteria, int):
            n = np.full(g.count, g.bacteria)
        else:
            n = rng.integers(g.bacteria[0], g.bacteria[1] + 1, g.count)
        counts.append(n)
        for k in n:
            if g.attachment == "explicit":
                ri, ei = explicit_attachment(g.points, g.axes, g.radius, rng)
            elif g.mobility == "cluster":  # the cells' bodies are solid: drawn so that none overlaps another
                ri, ei = _cluster_attachment(rng, int(k), g)
            else:
                ri, ei = random_attachment(rng, int(k), g.radius, math.radians(g.tilt_max_deg))
            r.append(ri)
            e.append(ei)
        code, lock = _motor_codes(g, int(n.sum()))
        init_motor.append(code)
        locked.append(lock)
        shared.append(np.full(int(n.sum()), g.signalling == "shared"))
    S = sum(g.count for g in scenario.microswimmers)
    cat = lambda xs, shape: np.concatenate(xs) if xs else np.zeros(shape)  # noqa: E731
    pos, quat, radius = cat(pos, (0, 3)), cat(quat, (0, 4)), cat(radius, (0,))
    counts = cat(counts, (0,)).astype(np.int64)
    offsets = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    r, e = cat(r, (0, 3)), cat(e, (0, 3))
    u, w = axis_basis(e) if len(e) else (np.zeros((0, 3)), np.zeros((0, 3)))
    owner = np.repeat(np.arange(S), counts)
    # shared signalling (extension): every cell of the bead senses at its centre, so that all its
    # copies of the pathway start equal and stay equal (one m, a, CheY-P per bead)
    sense = np.where(cat(shared, (0,)).astype(bool)[:, None], 0.0, r) if len(r) else r
    lab = pos[owner] + rotate(quat[owner], sense) if len(r) else np.zeros((0, 3))
    L = initial_ligand(params.ligand, params.ligand_grid, lab[:, 0], lab[:, 1], lab[:, 2])
    m, motor, a, hazard = _initial_pathway(
        rng, params, L, cat(init_motor, (0,)).astype(np.int64), cat(locked, (0,)).astype(bool)
    )
    sw = Swimmers(
        pos=pos,
        quat=quat,
        radius=radius,
        mu_t=cat(mu_t, (0,)),
        mu_r=cat(mu_r, (0,)),
        prop=cat(prop, (0, 6)),
        offsets=offsets,
        trap=np.zeros(S, np.int8),
        trap_face=np.zeros(S, np.int8),
        release=np.zeros(S),
        bstart=np.zeros(S, np.uint64),
        r=r,
        e=e,
        u=u,
        w=w,
        sense=np.ascontiguousarray(sense),
        m=m,
        motor=motor,
        a=a,
        hazard=hazard,
        start=np.zeros(len(m), np.uint64),
    )
    bead_group = np.repeat(np.arange(len(scenario.microswimmers)), [g.count for g in scenario.microswimmers])
    layout = Layout(tuple(scenario.microswimmers), bead_group.astype(np.int64), bead_group[owner].astype(np.int64))
    return sw, layout


def _init_free(rng, scenario: Scenario, params: Params) -> FreeCells:
    pos, e, group, init_motor, locked = [], [], [], [], []
    for gi, g in enumerate(scenario.free_bacteria):
        g: FreeBacteria
        pos.append(_positions(rng, g.position, g.count, params.low, params.high, 0.0))
        d = rng.standard_normal((g.count, 3))
        e.append(d / np.linalg.norm(d, axis=1, keepdims=True))
        group.append(np.full(g.count, gi, np.int16))
        code, lock = _motor_codes(g, g.count)
        init_motor.append(code)
        locked.append(lock)
    F = sum(g.count for g in scenario.free_bacteria)
    cat = lambda xs, shape, dt=float: np.concatenate(xs) if xs else np.zeros(shape, dt)  # noqa: E731
    pos = cat(pos, (0, 3))
    L = initial_ligand(params.ligand, params.ligand_grid, pos[:, 0], pos[:, 1], pos[:, 2])
    m, motor, a, hazard = _initial_pathway(
        rng, params, L, cat(init_motor, (0,), np.int64).astype(np.int64), cat(locked, (0,), bool)
    )
    return FreeCells(
        pos=pos,
        e=cat(e, (0, 3)),
        group=cat(group, (0,), np.int16),
        trap=np.zeros(F, np.int8),
        trap_face=np.zeros(F, np.int8),
        release=np.zeros(F),
        m=m,
        motor=motor,
        a=a,
        hazard=hazard,
        start=np.zeros(F, np.uint64),
        bstart=np.zeros(F, np.uint64),
    )


def init(scenario: Scenario) -> tuple[Params, State]:
    """Build the run's constants and its state at t = 0 from a validated scenario.

    All set-up randomness (designs, positions, orientations, motor states) comes from
    ``numpy.random.default_rng(seed)``; the time loop's from the counter-based streams.
    """
    params = make_params(scenario)
    rng = np.random.default_rng(scenario.simulation.seed)
    sw, layout = _init_swimmers(rng, scenario, params)
    fr = _init_free(rng, scenario, params)
    streams = np.arange(len(sw.m) + len(fr.m), dtype=np.uint64)
    starts = stream_start(params.key, streams)
    sw.start[:] = starts[: len(sw.m)]
    fr.start[:] = starts[len(sw.m) :]
    S = len(sw.radius)
    sw.bstart[:] = body_streams(params.key, 0, S)
    fr.bstart[:] = body_streams(params.key, S, len(fr.m))
    return params, State(sw, fr, 0, build_options(scenario, params, sw, layout))


_BACKENDS: dict = {}  # name -> advance function, imported on first use (the kernels compile or load then)


def _load_backend(backend: str):
    if backend == "numba":
        from .driver import advance_numba as run
    elif backend == "numpy":
        from .reference import advance_numpy as run
    else:
        raise ValueError(f"backend must be 'numba' or 'numpy', got {backend!r}")
    _BACKENDS[backend] = run
    return run


def advance(params: Params, state: State, n_steps: int, backend: str = "numba") -> np.ndarray:
    """Advance ``state`` by ``n_steps`` steps of params.dt, in place; return wall events.

    Events: structured array with fields time (s), body (global index), face (0-5), code
    (walls.EVENT_TRAP / EVENT_RELEASE), sorted by (time, body).
    """
    run = _BACKENDS.get(backend) or _load_backend(backend)
    events = run(params, state, n_steps)
    state.step += n_steps
    if len(events) > 1:
        events.sort(order=("time", "body", "code"))  # a trap and its release can share a time: trap first
    return events
