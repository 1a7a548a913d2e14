"""What the viewer and the movie draw, as plain arrays read from a result file.

Pure functions on NumPy arrays (no drawing library here): quaternion rotation, the lab-frame
segments of the cells, sphere meshes, the box wireframe, even subsampling of bodies and frames,
and :func:`load_scene`, which reads the part of a result dataset that is drawn.

Units: positions and lengths in um, times in s. Quaternions are (w, x, y, z), unit, body -> lab
(the layout of ``microswim.io``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..config import CellShape, ExponentialField, LinearField
from ..io import ResultError, result_scenario
from ..model import rotations

#: length of the segment drawn for a cell (um): the cell body's length of the cluster mobility
#: (config.CellShape, 2.5 um: E. coli)
CELL_LENGTH = CellShape().length
COLOR_MODES = ("motor", "activity")
#: the colours the view and the movie share: a running and a tumbling cell, the gradient's arrow
RUN_COLOR = "#1f77b4"  # blue
TUMBLE_COLOR = "#d62728"  # red
GRADIENT_COLOR = "#2ca02c"  # green


class ViewError(ResultError):
    """A result that cannot be drawn as asked; the message is meant for the user (one line)."""


def pick_evenly(n: int, k: int) -> np.ndarray:
    """Indices of ``min(n, k)`` items spread evenly over ``range(n)``, first and last included (int64)."""
    if n <= 0 or k <= 0:
        return np.zeros(0, dtype=np.int64)
    if n <= k:
        return np.arange(n, dtype=np.int64)
    if k == 1:
        return np.zeros(1, dtype=np.int64)
    return np.unique(np.round(np.linspace(0, n - 1, k)).astype(np.int64))


def quat_rotate(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Rotate vectors ``v`` (..., 3) by unit quaternions ``q`` (..., 4) = (w, x, y, z); shapes broadcast.

    v' = v + 2 w (u x v) + 2 u x (u x v), u = (x, y, z): the body -> lab rotation of ``microswim.io``.
    """
    q = np.moveaxis(np.asarray(q, dtype=np.float64), -1, 0)
    v = np.moveaxis(np.asarray(v, dtype=np.float64), -1, 0)
    return np.stack(np.broadcast_arrays(*rotations.quat_rotate(*q, *v)), axis=-1)


def cell_segments(
    position: np.ndarray,
    orientation: np.ndarray,
    cell_body: np.ndarray,
    attachment: np.ndarray,
    cell_axis: np.ndarray,
    length: float = CELL_LENGTH,
) -> np.ndarray:
    """Lab-frame segments of the cells, (T, C, 2, 3) um: [..., 0, :] the attachment point, [..., 1, :]
    the point ``length`` um behind it along the cell axis (the cell pushes along +axis, its body and
    flagella trail along -axis).

    position (T, B, 3) um and orientation (T, B, 4) of the bodies; cell_body (C,) the body (index
    into B) of each cell; attachment (C, 3) um and cell_axis (C, 3) unit in the body frame. A free
    cell has attachment 0 and axis x, its orientation turning x onto its heading.
    """
    q = orientation[:, cell_body]  # (T, C, 4)
    start = position[:, cell_body] + quat_rotate(q, attachment[None])
    axis = quat_rotate(q, cell_axis[None])
    return np.stack([start, start - length * axis], axis=2)


def polyline(segments: np.ndarray) -> np.ndarray:
    """Segments (..., S, 2, 3) as one polyline (..., 3 S, 3) with a NaN point after each segment
    (a gap: plotly and matplotlib draw no line through NaN)."""
    gap = np.full(segments.shape[:-2] + (1, 3), np.nan)
    return np.concatenate([segments, gap], axis=-2).reshape(segments.shape[:-3] + (-1, 3))


def icosphere(level: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """A unit sphere mesh: vertices (V, 3) and triangles (F, 3) int; level 0: the icosahedron
    (12 vertices, 20 faces), each level splits every face in four (level 1: 42, 80; level 2: 162, 320)."""
    p = (1.0 + 5.0**0.5) / 2.0
    v = [(-1, p, 0), (1, p, 0), (-1, -p, 0), (1, -p, 0), (0, -1, p), (0, 1, p)]
    v += [(0, -1, -p), (0, 1, -p), (p, 0, -1), (p, 0, 1), (-p, 0, -1), (-p, 0, 1)]
    verts = [np.array(x, dtype=float) / np.linalg.norm(x) for x in v]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4)]
    faces += [(11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9)]
    faces += [(4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    for _ in range(level):
        cache: dict[tuple[int, int], int] = {}

        def mid(a: int, b: int) -> int:
            key = (min(a, b), max(a, b))
            if key not in cache:
                m = verts[a] + verts[b]
                verts.append(m / np.linalg.norm(m))
                cache[key] = len(verts) - 1
            return cache[key]

        new = []
        for a, b, c in faces:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            new += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = new
    return np.array(verts), np.array(faces, dtype=np.int64)


def sphere_mesh(
    centres: np.ndarray, radii: np.ndarray, unit_verts: np.ndarray, faces: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Spheres of ``radii`` (N,) um at ``centres`` (..., N, 3) um as one mesh: vertices (..., N V, 3)
    and triangles (N F, 3) (indices into the N V vertices; the same for every leading index)."""
    nv = len(unit_verts)
    verts = centres[..., :, None, :] + radii[:, None, None] * unit_verts[None]  # (..., N, V, 3)
    tri = faces[None] + nv * np.arange(len(radii))[:, None, None]
    return verts.reshape(centres.shape[:-2] + (-1, 3)), tri.reshape(-1, 3)


def box_edges(low, high) -> np.ndarray:
    """The 12 edges of the box [low, high] (um) as segments (12, 2, 3)."""
    lo, hi = np.asarray(low, dtype=float), np.asarray(high, dtype=float)
    corners = np.array([[(hi if (i >> k) & 1 else lo)[k] for k in range(3)] for i in range(8)])
    edges = [(i, i | (1 << k)) for i in range(8) for k in range(3) if not (i >> k) & 1]
    return np.array([[corners[a], corners[b]] for a, b in edges])


def gradient_direction(scenario) -> np.ndarray | None:
    """Unit vector (3,) up the ligand gradient of a linear or exponential field, else None."""
    lig = scenario.environment.ligand
    if isinstance(lig, LinearField):
        sign = np.sign(lig.gradient)
    elif isinstance(lig, ExponentialField):
        sign = np.sign(lig.length)
    else:
        return None
    if sign == 0:
        return None
    d = sign * np.asarray(lig.direction, dtype=float)
    return d / np.linalg.norm(d)


def body_values(cell_value: np.ndarray, cell_body: np.ndarray, n_bodies: int) -> np.ndarray:
    """The mean over each body's cells of ``cell_value`` (T, C): (T, n_bodies); NaN for a body without cells.
    For the motor state it is the fraction of a bead's cells tumbling."""
    T = cell_value.shape[0]
    total = np.zeros((T, n_bodies))
    np.add.at(total, (slice(None), cell_body), cell_value)
    count = np.bincount(cell_body, minlength=n_bodies).astype(float)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(count > 0, total / count, np.nan)


@dataclass
class Scene:
    """The drawn part of a result. N bodies (of ``n_bodies_total``), C cells of those bodies, F frames
    (of ``n_frames_total``)."""

    title: str
    time: np.ndarray  #: (F,) s
    frames: np.ndarray  #: (F,) indices into the file's time
    n_frames_total: int
    bodies: np.ndarray  #: (N,) indices into the file's bodies
    n_bodies_total: int
    position: np.ndarray  #: (F, N, 3) um
    orientation: np.ndarray | None  #: (F, N, 4) (w, x, y, z), or None when not recorded
    kind: np.ndarray  #: (N,) 0 microswimmer, 1 free bacterium
    radius: np.ndarray  #: (N,) um (0 for free cells)
    cells: np.ndarray  #: (C,) indices into the file's bacteria
    cell_body: np.ndarray  #: (C,) index into the N drawn bodies
    attachment: np.ndarray  #: (C, 3) um, body frame
    cell_axis: np.ndarray  #: (C, 3) body frame
    color: str  #: "motor" or "activity"
    cell_value: np.ndarray  #: (F, C) motor state 0/1 or kinase activity
    track: np.ndarray  #: (Ft, N, 3) um, the paths drawn as lines: all frames, or Ft evenly spread (Ft >= F)
    track_time: np.ndarray  #: (Ft,) s
    box: tuple[np.ndarray, np.ndarray] | None  #: (low, high) um
    gradient: np.ndarray | None  #: (3,) unit vector up the gradient
    notes: list[str] = field(default_factory=list)  #: what was subsampled or left out

    def segments(self, length: float = CELL_LENGTH) -> np.ndarray | None:
        """:func:`cell_segments` of the drawn cells, (F, C, 2, 3) um; None without orientations."""
        if self.orientation is None:
            return None
        return cell_segments(self.position, self.orientation, self.cell_body, self.attachment, self.cell_axis, length)


#: most track points (bodies x frames) drawn: the tracks use more frames than the animation up to it
TRACK_POINTS = 400_000


def load_scene(
    ds, color: str = "motor", max_bodies: int = 1000, max_frames: int = 200, frames: np.ndarray | None = None
) -> Scene:
    """Read what is drawn from a result dataset (``microswim.io.open_result``): up to ``max_bodies``
    bodies and ``max_frames`` frames, both spread evenly (or the sorted frame indices ``frames``);
    ``color`` the variable the cells are coloured by ("motor": motor_state, "activity": kinase
    activity). The tracks take up to ``TRACK_POINTS`` // bodies frames (at least those animated).
    Raises :class:`ViewError`."""
    if color not in COLOR_MODES:
        raise ViewError(f"unknown colour {color!r}: use one of {', '.join(COLOR_MODES)}")
    if "position" not in ds:
        raise ViewError("the result has no recorded positions (simulation.record): nothing to draw")
    var = {"motor": "motor_state", "activity": "activity"}[color]
    if var not in ds:
        recorded = ", ".join(v for v in ("position", "orientation", "motor_state", "activity") if v in ds)
        raise ViewError(
            f"cannot colour by {color}: {var} was not recorded (simulation.record has {recorded}); "
            f"add {var!r} to simulation.record or choose another colour"
        )
    n_t = ds.sizes["time"]
    if n_t == 0:
        raise ViewError("the result has no recorded frames yet")
    n_b = ds.sizes["body"]
    frames = pick_evenly(n_t, max_frames) if frames is None else np.asarray(frames, dtype=np.int64)
    bodies = pick_evenly(n_b, max_bodies)
    owner = ds["bacterium_body"].values.astype(np.int64)
    cells = np.flatnonzero(np.isin(owner, bodies))
    cell_body = np.searchsorted(bodies, owner[cells])
    sub = {"time": frames, "body": bodies}
    position = ds["position"].isel(sub).values.astype(np.float64)
    track_frames = pick_evenly(n_t, max(len(frames), TRACK_POINTS // max(1, len(bodies))))
    if len(track_frames) <= len(frames):
        track, track_frames = position, frames
    else:
        track = ds["position"].isel(time=track_frames, body=bodies).values.astype(np.float64)
    orientation = ds["orientation"].isel(sub).values.astype(np.float64) if "orientation" in ds else None
    cell_value = ds[var].isel(time=frames, bacterium=cells).values.astype(np.float64)
    notes = []
    if len(bodies) < n_b:
        notes.append(f"{len(bodies)} of {n_b} bodies shown (evenly spread; --max-bodies)")
    if len(frames) < n_t:
        notes.append(f"{len(frames)} of {n_t} frames shown (evenly spread; --max-frames)")
    if orientation is None:
        notes.append("orientation not recorded: cells not drawn")
    sc = result_scenario(ds)
    box = None
    if sc.environment.box is not None:
        box = (np.asarray(sc.environment.box.low, dtype=float), np.asarray(sc.environment.box.high, dtype=float))
    return Scene(
        title=str(ds.attrs.get("title", f"microswim run: {sc.name}")),
        time=ds["time"].values[frames].astype(np.float64),
        frames=frames,
        n_frames_total=n_t,
        bodies=bodies,
        n_bodies_total=n_b,
        position=position,
        orientation=orientation,
        kind=ds["body_kind"].values[bodies].astype(np.int64),
        radius=ds["body_radius"].values[bodies].astype(np.float64),
        cells=cells,
        cell_body=cell_body,
        attachment=ds["attachment"].values[cells].astype(np.float64),
        cell_axis=ds["cell_axis"].values[cells].astype(np.float64),
        color=color,
        cell_value=cell_value,
        track=track,
        track_time=ds["time"].values[track_frames].astype(np.float64),
        box=box,
        gradient=gradient_direction(sc),
        notes=notes,
    )


def bounds(scene: Scene, margin: float = 0.05) -> tuple[np.ndarray, np.ndarray]:
    """Axis ranges (low (3,), high (3,)) um: the box if there is one, else the drawn bodies with
    their radius and a cell length, widened by ``margin`` of the largest side; never flat."""
    if scene.box is not None:
        lo, hi = scene.box
    else:
        pad = float(scene.radius.max(initial=0.0)) + CELL_LENGTH
        lo = np.nanmin(scene.position.reshape(-1, 3), axis=0) - pad
        hi = np.nanmax(scene.position.reshape(-1, 3), axis=0) + pad
    side = float(np.max(hi - lo))
    side = side if side > 0 else 1.0
    lo = lo - margin * side
    hi = hi + margin * side
    # keep every side at least 2 % of the largest, so that a flat run still shows
    short = (hi - lo) < 0.02 * side
    mid = (hi + lo) / 2
    lo = np.where(short, mid - 0.01 * side, lo)
    hi = np.where(short, mid + 0.01 * side, hi)
    return lo, hi


def arrow_for(scene: Scene, lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """Where the gradient arrow is drawn: (tail (3,), head (3,)) um, a quarter of the largest side
    long, near a corner of the drawn region (the low one along a component that is >= 0, the high
    one along a negative one) and, across the gradient, just outside the box on its high side (in
    the margin of :func:`bounds`; the side plotly's default camera looks from), so that the bodies
    and tracks do not hide it; None without a gradient."""
    if scene.gradient is None:
        return None
    d = scene.gradient
    side = float(np.max(hi - lo))
    length = 0.25 * side
    inner_lo, inner_hi = scene.box if scene.box is not None else (lo + 0.05 * side, hi - 0.05 * side)
    along = np.where(d >= 0, inner_lo + 0.1 * (inner_hi - inner_lo), inner_hi - 0.1 * (inner_hi - inner_lo))
    across = inner_hi + 0.03 * side
    tail = np.where(np.abs(d) >= 0.5, along, across)
    return tail, tail + length * d
