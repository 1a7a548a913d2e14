"""The interactive 3D viewer: one self-contained HTML file (plotly, plotly.js embedded; no server,
no network) with the trajectories, the beads to scale with their cells, a time slider and a play
button (plotly frames), the box walls and the gradient direction.

Traces (in this order; the frames restyle the animated ones only):

====  ===========  =========  =====================================================================
  #   name         animated   what
====  ===========  =========  =====================================================================
  0   tracks       no         every drawn body's path over the drawn frames (NaN between bodies)
  1   walls        no         the box edges (empty without a box)
  2   gradient     no         a line up the ligand gradient (empty without one)
  3   gradient tip no         a cone at its head
  4   beads        yes        a mesh of the bead spheres, radius to scale
  5   cells        yes        a segment per cell, ``CELL_LENGTH`` um, coloured by motor state/activity
  6   bodies       yes        a marker per body (free cell: its state; bead: mean of its cells)
====  ===========  =========  =====================================================================
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import plotly.graph_objects as go

from .scene import (
    CELL_LENGTH,
    GRADIENT_COLOR,
    RUN_COLOR,
    TRACK_POINTS,
    TUMBLE_COLOR,
    Scene,
    arrow_for,
    body_values,
    bounds,
    box_edges,
    icosphere,
    pick_evenly,
    polyline,
    sphere_mesh,
)

BEAD_COLOR = "#b0b0b0"  # plotly shades the sphere meshes itself (the movie's flat beads are lighter)
TRACK_COLOR = "#8c8c8c"
WALL_COLOR = "#404040"
DIV_ID = "microswim-view"
ANIMATED = (4, 5, 6)


def sphere_level(n_beads: int) -> int:
    """Mesh refinement of the beads (``scene.icosphere``): finer for few beads, coarser for many
    (the file holds every vertex of every frame)."""
    return 2 if n_beads <= 10 else (1 if n_beads <= 100 else 0)


def _f32(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float32)


def value_range(scene: Scene) -> tuple[float, float]:
    """The values the colour scale spans: 0 (run) to 1 (tumble), or the range of the recorded activity."""
    if scene.color == "motor":
        return 0.0, 1.0
    v = scene.cell_value[np.isfinite(scene.cell_value)]
    lo, hi = (float(v.min()), float(v.max())) if v.size else (0.0, 1.0)
    return (lo - 0.05, hi + 0.05) if hi <= lo else (lo, hi)


def quantize(values: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """Colour values as uint8 levels 0..255 over [lo, hi] (a quarter of the bytes of float32 in the
    file; 256 colours are more than a colour scale shows); NaN as 0."""
    q = np.round(255.0 * (np.nan_to_num(values, nan=lo) - lo) / (hi - lo))
    return np.clip(q, 0, 255).astype(np.uint8)


def color_axis(scene: Scene) -> dict:
    """The colour scale of the cells and body markers over the levels of :func:`quantize`: run blue /
    tumble red, or viridis over the range of the recorded activity, the colour bar in real values."""
    if scene.color == "motor":
        return dict(
            colorscale=[[0.0, RUN_COLOR], [1.0, TUMBLE_COLOR]],
            cmin=0,
            cmax=255,
            colorbar=dict(title=dict(text="motor"), tickvals=[0, 255], ticktext=["run", "tumble"], len=0.5),
        )
    lo, hi = value_range(scene)
    ticks = np.linspace(lo, hi, 5)
    return dict(
        colorscale="Viridis",
        cmin=0,
        cmax=255,
        colorbar=dict(
            title=dict(text="kinase activity"),
            tickvals=[float(v) for v in quantize(ticks, lo, hi)],
            ticktext=[f"{v:.3g}" for v in ticks],
            len=0.5,
        ),
    )


def frame_arrays(scene: Scene, unit_verts: np.ndarray, faces: np.ndarray, cell_length: float = CELL_LENGTH) -> dict:
    """The animated data of every drawn frame, float32 coordinates and uint8 colour levels
    (:func:`quantize`; F the frames):

    ``bead_verts`` (F, Nb V, 3) um and ``bead_faces`` (Nb F', 3) of the bead spheres (Nb beads);
    ``cell_points`` (F, 3 C, 3) um, the cells as a NaN-separated polyline, and ``cell_colors`` (F, 3 C);
    ``body_points`` (F, N, 3) um and ``body_colors`` (F, N)."""
    beads = np.flatnonzero(scene.radius > 0)
    verts, tri = sphere_mesh(scene.position[:, beads], scene.radius[beads], unit_verts, faces)
    seg = scene.segments(cell_length)
    n_frames = len(scene.time)
    lo, hi = value_range(scene)
    if seg is None:
        cell_points = np.zeros((n_frames, 0, 3))
        cell_colors = np.zeros((n_frames, 0))
    else:
        cell_points = polyline(seg)
        cell_colors = np.repeat(scene.cell_value, 3, axis=1)
    return dict(
        bead_verts=_f32(verts),
        bead_faces=tri.astype(np.int32),
        cell_points=_f32(cell_points),
        cell_colors=quantize(cell_colors, lo, hi),
        body_points=_f32(scene.position),
        body_colors=quantize(body_values(scene.cell_value, scene.cell_body, len(scene.bodies)), lo, hi),
    )


#: bytes in the file per animated frame: float32 x, y, z per bead vertex, 3 points per cell (x, y,
#: z and a colour level), x, y, z and a level per body; base64 (4/3) and some JSON around it
def frame_bytes(n_bead_verts: int, n_cells: int, n_bodies: int) -> int:
    return int(4 / 3 * (12 * n_bead_verts + 3 * 13 * n_cells + 13 * n_bodies)) + 600


def frames_within(max_mb: float, n_beads: int, n_cells: int, n_bodies: int, n_track_points: int) -> int:
    """How many animated frames fit a page of ``max_mb`` MB: plotly.js (4.8 MB), the tracks
    (float32 x, y, z per point) and :func:`frame_bytes` per frame; at least 2."""
    n_verts = len(icosphere(sphere_level(n_beads))[0]) * n_beads
    fixed = 4.9e6 + 16 * n_track_points + 2e5
    return max(2, int((max_mb * 1e6 - fixed) // frame_bytes(n_verts, n_cells, n_bodies)))


def _xyz(p: np.ndarray) -> dict:
    return dict(x=p[:, 0], y=p[:, 1], z=p[:, 2])


def animated_traces(arrays: dict, k: int, cax: dict, first: bool, labels: list[str] | None = None) -> list:
    """The traces 4, 5, 6 at frame ``k``; ``first``: with their static parts (faces, style, the
    bodies' hover ``labels``)."""
    beads = _xyz(arrays["bead_verts"][k])
    cells = _xyz(arrays["cell_points"][k])
    bodies = _xyz(arrays["body_points"][k])
    if not first:
        return [
            go.Mesh3d(**beads),
            go.Scatter3d(**cells, line=dict(color=arrays["cell_colors"][k])),
            go.Scatter3d(**bodies, marker=dict(color=arrays["body_colors"][k])),
        ]
    f = arrays["bead_faces"]
    scale = {key: cax[key] for key in ("colorscale", "cmin", "cmax")}
    return [
        go.Mesh3d(
            **beads,
            i=f[:, 0],
            j=f[:, 1],
            k=f[:, 2],
            color=BEAD_COLOR,
            flatshading=False,
            name="beads",
            hoverinfo="skip",
            showlegend=True,
        ),
        go.Scatter3d(
            **cells,
            mode="lines",
            line=dict(color=arrays["cell_colors"][k], width=5, showscale=True, **cax),
            name="cells",
            hoverinfo="skip",
            showlegend=False,  # (the colour bar says it; a legend entry cannot show a per-point colour)
            connectgaps=False,
        ),
        go.Scatter3d(
            **bodies,
            mode="markers",
            marker=dict(color=arrays["body_colors"][k], size=3, **scale),
            text=labels,
            hovertemplate="%{text}<br>x %{x:.1f}, y %{y:.1f}, z %{z:.1f} um<extra></extra>",
            name="bodies",
            showlegend=False,
        ),
    ]


def build_figure(scene: Scene, cell_length: float = CELL_LENGTH, frame_ms: int = 50) -> go.Figure:
    """The viewer figure of ``scene``: static traces, animated traces at the first frame, one plotly
    frame per drawn frame (named by its index), a slider over time and play/pause buttons;
    ``frame_ms`` the time per frame when playing (ms)."""
    lo, hi = bounds(scene)
    n_beads = int((scene.radius > 0).sum())
    arrays = frame_arrays(scene, *icosphere(sphere_level(n_beads)), cell_length=cell_length)
    cax = color_axis(scene)

    # one polyline per body through its drawn positions, NaN between bodies
    gap = np.full((len(scene.bodies), 1, 3), np.nan)
    track_pts = np.concatenate([scene.track.transpose(1, 0, 2), gap], axis=1).reshape(-1, 3)
    walls = polyline(box_edges(*scene.box)) if scene.box is not None else np.zeros((0, 3))
    arrow = arrow_for(scene, lo, hi)
    static = [
        go.Scatter3d(
            **_xyz(_f32(track_pts)),
            mode="lines",
            line=dict(color=TRACK_COLOR, width=2),
            opacity=0.6 if len(scene.bodies) <= 20 else 0.3,
            name="tracks",
            hoverinfo="skip",
        ),
        go.Scatter3d(**_xyz(walls), mode="lines", line=dict(color=WALL_COLOR, width=3), name="walls", hoverinfo="skip"),
    ]
    if arrow is not None:
        tail, head = arrow
        d = head - tail
        tip = 0.15 * d
        static += [
            go.Scatter3d(
                **_xyz(np.array([tail, head - tip])),
                mode="lines+text",
                text=["ligand gradient", ""],
                textposition="top center",
                line=dict(color=GRADIENT_COLOR, width=8),
                name="gradient",
                hoverinfo="skip",
            ),
            go.Cone(
                x=[head[0] - tip[0]],
                y=[head[1] - tip[1]],
                z=[head[2] - tip[2]],
                u=[tip[0]],
                v=[tip[1]],
                w=[tip[2]],
                anchor="tail",
                sizemode="raw",
                sizeref=1.0,
                colorscale=[[0, GRADIENT_COLOR], [1, GRADIENT_COLOR]],
                showscale=False,
                name="gradient tip",
                hoverinfo="skip",
            ),
        ]
    else:
        empty = dict(x=[], y=[], z=[])
        static += [
            go.Scatter3d(**empty, mode="lines", name="gradient", showlegend=False),
            go.Cone(**empty, u=[], v=[], w=[], showscale=False, name="gradient tip", showlegend=False),
        ]
    labels = [f"{'microswimmer' if kind == 0 else 'free bacterium'} {b}" for b, kind in zip(scene.bodies, scene.kind)]
    data = static + animated_traces(arrays, 0, cax, first=True, labels=labels)

    frames = [
        go.Frame(data=animated_traces(arrays, k, cax, first=False), traces=list(ANIMATED), name=str(k))
        for k in range(len(scene.time))
    ]
    steps = [
        dict(
            method="animate",
            label=f"{t:.2f} s",
            args=[[str(k)], dict(mode="immediate", frame=dict(duration=0, redraw=True), transition=dict(duration=0))],
        )
        for k, t in enumerate(scene.time)
    ]
    n_cells = len(scene.cells)
    nb = len(scene.bodies)
    head = (
        f"{scene.title}: {nb} {'body' if nb == 1 else 'bodies'}, {n_cells} {'cell' if n_cells == 1 else 'cells'}, "
        f"t = {scene.time[0]:g} to {scene.time[-1]:g} s in {len(scene.time)} frames"
    )
    notes = "; ".join(scene.notes) if scene.notes else "all bodies and frames shown"
    span = hi - lo
    ratio = span / span.max()
    axis = dict(showbackground=True, backgroundcolor="#f3f3f3", gridcolor="#dddddd", zeroline=False)
    fig = go.Figure(data=data, frames=frames)
    fig.update_layout(
        title=dict(text=f"{head}<br><sup>{notes}</sup>", x=0.02, xanchor="left"),
        scene=dict(
            xaxis=dict(range=[lo[0], hi[0]], title=dict(text="x (um)"), **axis),
            yaxis=dict(range=[lo[1], hi[1]], title=dict(text="y (um)"), **axis),
            zaxis=dict(range=[lo[2], hi[2]], title=dict(text="z (um)"), **axis),
            aspectmode="manual",
            aspectratio=dict(x=ratio[0], y=ratio[1], z=ratio[2]),
        ),
        uirevision="keep",
        margin=dict(l=0, r=0, t=70, b=0),
        legend=dict(x=0.01, y=0.9),
        updatemenus=[
            dict(
                type="buttons",
                direction="left",
                x=0.02,
                y=0.02,
                xanchor="left",
                yanchor="bottom",
                pad=dict(r=10, t=10),
                showactive=False,
                buttons=[
                    dict(
                        label="Play",
                        method="animate",
                        args=[
                            None,
                            dict(
                                frame=dict(duration=frame_ms, redraw=True),
                                fromcurrent=True,
                                transition=dict(duration=0),
                            ),
                        ],
                    ),
                    dict(
                        label="Pause",
                        method="animate",
                        args=[[None], dict(frame=dict(duration=0, redraw=False), mode="immediate")],
                    ),
                ],
            )
        ],
        sliders=[
            dict(
                active=0,
                x=0.16,
                len=0.82,
                y=0.02,
                yanchor="bottom",
                steps=steps,
                currentvalue=dict(prefix="t = ", visible=True, font=dict(size=14, color="#222")),
                font=dict(color="rgba(0,0,0,0)"),  # one label per frame: only the current one is shown
                ticklen=0,
                minorticklen=0,
            )
        ],
    )
    return fig


def plan_frames(ds, max_bodies: int, max_frames: int, max_mb: float) -> tuple[int, str | None]:
    """The number of animated frames for a page of at most about ``max_mb`` MB (:func:`frames_within`)
    from the sizes of a result dataset, and a note for the page when that, not ``max_frames``, bounds it."""
    n_t = ds.sizes["time"]
    bodies = pick_evenly(ds.sizes["body"], max_bodies)
    n_beads = int((ds["body_radius"].values[bodies] > 0).sum())
    n_cells = int(np.isin(ds["bacterium_body"].values, bodies).sum())
    want = min(max_frames, n_t)
    track = len(bodies) * min(n_t, max(want, TRACK_POINTS // max(1, len(bodies))))
    fit = frames_within(max_mb, n_beads, n_cells, len(bodies), track)
    if fit >= want:
        return want, None
    return fit, f"frames limited to {fit} to keep the page near {max_mb:g} MB (--max-mb)"


def write_view(scene: Scene, out: str | Path, cell_length: float = CELL_LENGTH, frame_ms: int = 50) -> Path:
    """Write the viewer of ``scene`` as one self-contained HTML file (plotly.js embedded)."""
    out = Path(out)
    fig = build_figure(scene, cell_length=cell_length, frame_ms=frame_ms)
    html = fig.to_html(
        include_plotlyjs=True,
        full_html=True,
        auto_play=False,
        div_id=DIV_ID,
        config=dict(responsive=True, displaylogo=False),
        post_script=QUIET_INTERRUPTED_ANIMATION,
    )
    out.write_text(_BDATA.sub(_unescape_slash, html), encoding="utf-8")
    return out


# Pause (or a slider move) during Play makes plotly.js reject the running animation's promise with
# no reason, and its own button handler leaves that unhandled: "Uncaught (in promise) undefined" in
# the console on every pause. That one rejection (reason undefined) is marked handled; any other
# error still reaches the console.
QUIET_INTERRUPTED_ANIMATION = (
    "window.addEventListener('unhandledrejection', function (e) { if (e.reason === undefined) e.preventDefault(); });"
)


# plotly writes "/" as "\u002f" in the page's JSON (so that no "</script>" can end its script
# early): in the base64 of the arrays, a sixth of the page. Base64 holds no "<", so there it is undone.
_BDATA = re.compile(r'"bdata":"[^"]*"')  # (a '"' in a title is written \", never "bdata":")


def _unescape_slash(m: re.Match) -> str:
    return m.group(0).replace("\\u002f", "/")
