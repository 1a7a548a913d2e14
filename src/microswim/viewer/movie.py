"""The movie of a run: matplotlib frames (object API: ``Figure`` + ``FigureCanvasAgg``, no pyplot)
written as mp4 by ffmpeg (the binary in the ``imageio-ffmpeg`` wheel) or as a gif by Pillow.

A projection onto a plane (xy, xz, yz: beads drawn to scale as circles, cells as segments) or a
3D view; cells coloured run/tumble (or by kinase activity), a clock, the box and the gradient
direction. Video frames are spread over the run at ``fps`` for a ``duration`` of video or a
``speed`` (simulated seconds per video second); positions between recorded frames are linearly
interpolated (orientations too, normalised), the motor state taken from the nearest record.
"""

from __future__ import annotations

import os
from dataclasses import replace
from pathlib import Path

import imageio_ffmpeg
import numpy as np
from matplotlib import colormaps
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import EllipseCollection, LineCollection
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import FancyArrowPatch, Rectangle
from mpl_toolkits.mplot3d import Axes3D  # noqa: F401  (registers the "3d" projection)
from mpl_toolkits.mplot3d.art3d import Line3DCollection
from PIL import Image

from ..base.progress import progress_bar
from .scene import CELL_LENGTH, GRADIENT_COLOR, RUN_COLOR, TUMBLE_COLOR, Scene, ViewError, bounds, box_edges, load_scene

PROJECTIONS = {"xy": (0, 1), "xz": (0, 2), "yz": (1, 2), "3d": None}
SUFFIXES = (".mp4", ".gif")
BEAD_FACE = "#c8c8c8"  # flat discs, lighter than the view's shaded spheres
BEAD_EDGE = "#606060"
TRACK_COLOR = "#b0b0b0"
DEFAULT_DURATION = 10.0  # s of video when neither a duration nor a speed is given


class MovieError(ViewError):
    """A movie that cannot be made as asked (one line for the user)."""


def check_request(out: str | Path, projection: str, fps: float, size: tuple[int, int]) -> None:
    """Refuse a bad output suffix, projection, frame rate or picture size (:class:`MovieError`)."""
    suffix = Path(out).suffix.lower()
    if suffix not in SUFFIXES:
        raise MovieError(f"a movie is written as .mp4 or .gif, not {Path(out).name!r}")
    if projection not in PROJECTIONS:
        raise MovieError(f"unknown projection {projection!r}: use one of {', '.join(PROJECTIONS)}")
    if not fps > 0:
        raise MovieError(f"--fps must be positive, got {fps}")
    w, h = size
    if w < 64 or h < 64 or w % 2 or h % 2:
        raise MovieError(f"picture size {w}x{h}: both sides must be even and at least 64 pixels")
    folder = Path(out).resolve().parent
    if not folder.is_dir():
        raise MovieError(f"{out}: the folder {folder} does not exist")
    if not os.access(folder, os.W_OK):
        raise MovieError(f"{out}: the folder {folder} is not writable")


def video_times(
    t_start: float, t_end: float, fps: float, duration: float | None = None, speed: float | None = None
) -> np.ndarray:
    """Simulated times (s) of the video frames, (K,): from ``t_start`` every ``speed / fps`` s up to
    ``t_end`` (speed: simulated s per video s, 1 = real time), or, given a ``duration`` of video (s),
    K = round(duration fps) frames spread from ``t_start`` to ``t_end``. Neither: 10 s of video."""
    if duration is not None and speed is not None:
        raise MovieError("give --duration or --speed, not both")
    span = float(t_end - t_start)
    if speed is not None:
        if not speed > 0:
            raise MovieError(f"--speed must be positive, got {speed}")
        k = int(np.floor(span * fps / speed + 1e-9)) + 1
        return t_start + np.arange(k) * (speed / fps)
    duration = DEFAULT_DURATION if duration is None else duration
    if not duration > 0:
        raise MovieError(f"--duration must be positive, got {duration}")
    k = max(1, int(round(duration * fps)))
    return np.linspace(t_start, t_end, k) if k > 1 else np.array([float(t_start)])


def frame_weights(
    time: np.ndarray, t: np.ndarray, interpolate: bool = True
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For each video time ``t`` (K,) the recorded frames around it in ``time`` (T,) increasing:
    (i0, i1, w) with value = (1 - w) value[i0] + w value[i1]; ``interpolate`` False: the nearest
    frame (w = 0)."""
    i1 = np.clip(np.searchsorted(time, t, side="left"), 0, len(time) - 1)
    i0 = np.clip(i1 - 1, 0, len(time) - 1)
    i0 = np.where(time[i1] <= t, i1, i0)  # exact hits and the ends
    dt = time[i1] - time[i0]
    w = np.where(dt > 0, (t - time[i0]) / np.where(dt > 0, dt, 1.0), 0.0)
    w = np.clip(w, 0.0, 1.0)
    if not interpolate:
        i0 = np.where(w > 0.5, i1, i0)
        i1 = i0
        w = np.zeros_like(w)
    return i0, i1, w


def resample(scene: Scene, t: np.ndarray, interpolate: bool = True) -> Scene:
    """``scene`` at the video times ``t`` (K,): positions (and orientations, renormalised, the sign
    of the later quaternion matched) interpolated linearly between recorded frames, the cell values
    (motor state, activity) of the nearest frame."""
    i0, i1, w = frame_weights(scene.time, t, interpolate)
    wp = w[:, None, None]
    pos = (1 - wp) * scene.position[i0] + wp * scene.position[i1]
    quat = None
    if scene.orientation is not None:
        q0, q1 = scene.orientation[i0], scene.orientation[i1]
        q1 = np.where(np.sum(q0 * q1, axis=-1, keepdims=True) < 0, -q1, q1)
        quat = (1 - wp) * q0 + wp * q1
        quat /= np.linalg.norm(quat, axis=-1, keepdims=True)
    near = np.where(w > 0.5, i1, i0)
    return replace(
        scene,
        time=np.asarray(t, dtype=float),
        frames=scene.frames[near],
        position=pos,
        orientation=quat,
        cell_value=scene.cell_value[near],
    )


def _colors(values: np.ndarray, color: str, vmin: float, vmax: float, cmap) -> np.ndarray:
    if color == "motor":
        return np.where(values[:, None] > 0.5, _rgba(TUMBLE_COLOR), _rgba(RUN_COLOR))
    return cmap((values - vmin) / (vmax - vmin if vmax > vmin else 1.0))


def _rgba(hex_color: str) -> np.ndarray:
    return np.array(to_rgba(hex_color))


class MovieFigure:
    """One matplotlib figure whose artists are updated frame by frame (:meth:`draw` returns the
    picture, (h, w, 3) uint8)."""

    def __init__(self, scene: Scene, projection: str, size: tuple[int, int], cell_length: float = CELL_LENGTH):
        self.scene, self.projection, self.cell_length = scene, projection, cell_length
        self.size = size
        dpi = 100
        self.fig = Figure(figsize=(size[0] / dpi, size[1] / dpi), dpi=dpi)
        self.canvas = FigureCanvasAgg(self.fig)
        self.cmap = colormaps["viridis"]
        v = scene.cell_value[np.isfinite(scene.cell_value)]
        self.vmin, self.vmax = (float(v.min()), float(v.max())) if v.size else (0.0, 1.0)
        lo, hi = bounds(scene, margin=0.03)
        self.beads = np.flatnonzero(scene.radius > 0)
        few = len(scene.bodies) <= 20
        self.track_lw, self.track_alpha = (0.6, 1.0) if few else (0.4, 0.45)  # (many tracks: fainter)
        self.free = np.flatnonzero(scene.radius <= 0)
        nb = len(scene.bodies)
        title = f"{scene.title}: {nb} {'body' if nb == 1 else 'bodies'}"
        if len(scene.bodies) < scene.n_bodies_total:
            title += f" (of {scene.n_bodies_total})"
        self.fig.suptitle(title, fontsize=11)
        if projection == "3d":
            self._init_3d(lo, hi)
        else:
            self._init_2d(lo, hi, PROJECTIONS[projection])
        self.clock = self.fig.text(0.02, 0.02, "", fontsize=12, family="monospace")
        handles = [Line2D([], [], color=RUN_COLOR, lw=2, label="run"), Line2D([], [], color=TUMBLE_COLOR, lw=2)]
        handles[1].set_label("tumble")
        if scene.color == "motor":
            self.fig.legend(handles=handles, loc="upper right", fontsize=9, frameon=False)
        else:
            self.fig.text(
                0.98,
                0.02,
                f"cells: kinase activity {self.vmin:.2f} (purple) to {self.vmax:.2f} (yellow)",
                ha="right",
                fontsize=9,
            )

    # ---- 2D ----
    def _init_2d(self, lo, hi, axes):
        a, b = axes
        self.axes = axes
        ax = self.ax = self.fig.add_subplot(1, 1, 1)
        ax.set_xlim(lo[a], hi[a])
        ax.set_ylim(lo[b], hi[b])
        ax.set_aspect("equal")
        ax.set_xlabel(f"{'xyz'[a]} (um)")
        ax.set_ylabel(f"{'xyz'[b]} (um)")
        sc = self.scene
        if sc.box is not None:
            blo, bhi = sc.box
            ax.add_patch(
                Rectangle((blo[a], blo[b]), bhi[a] - blo[a], bhi[b] - blo[b], fill=False, lw=1.5, ec="#404040")
            )
        self.track_art = LineCollection([], colors=TRACK_COLOR, lw=self.track_lw, alpha=self.track_alpha, zorder=1)
        ax.add_collection(self.track_art)
        r2 = 2 * sc.radius[self.beads]
        self.bead_art = EllipseCollection(
            r2,
            r2,
            np.zeros(len(self.beads)),
            units="xy",
            offsets=np.zeros((len(self.beads), 2)),
            offset_transform=ax.transData,
            facecolors=BEAD_FACE,
            edgecolors=BEAD_EDGE,
            linewidths=0.5,
            zorder=3,
        )
        ax.add_collection(self.bead_art)
        self.cell_art = LineCollection([], lw=2.0, zorder=4)
        ax.add_collection(self.cell_art)
        self.free_art = ax.scatter([], [], s=8, zorder=5)
        d = None if sc.gradient is None else np.array([sc.gradient[a], sc.gradient[b]])
        self._arrow_2d(d)

    def _arrow_2d(self, d):
        if d is None:
            return
        n = float(np.hypot(*d))
        ax = self.ax
        if n < 0.1:
            ax.text(0.98, 0.02, "gradient: out of the plane", transform=ax.transAxes, ha="right", color=GRADIENT_COLOR)
            return
        d = d / n
        tail = np.array([0.86, 0.88]) - 0.06 * d
        ax.add_patch(
            FancyArrowPatch(
                tail,
                tail + 0.12 * d,
                transform=ax.transAxes,
                arrowstyle="-|>",
                mutation_scale=18,
                color=GRADIENT_COLOR,
                lw=2.5,
                zorder=6,
            )
        )
        ax.text(0.86, 0.80, "gradient", transform=ax.transAxes, ha="center", color=GRADIENT_COLOR, fontsize=9)

    # ---- 3D ----
    def _init_3d(self, lo, hi):
        ax = self.ax = self.fig.add_subplot(1, 1, 1, projection="3d")
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_zlim(lo[2], hi[2])
        ax.set_box_aspect(hi - lo)
        ax.set_xlabel("x (um)")
        ax.set_ylabel("y (um)")
        ax.set_zlabel("z (um)")
        sc = self.scene
        if sc.box is not None:
            ax.add_collection3d(Line3DCollection(box_edges(*sc.box), colors="#404040", lw=1.0))
        self.track_art = Line3DCollection(
            list(sc.track[:2].transpose(1, 0, 2)), colors=TRACK_COLOR, lw=self.track_lw, alpha=self.track_alpha
        )
        ax.add_collection3d(self.track_art)
        # beads as points (a 3D scatter has no size in data units): about their size at this view
        span = float(np.max(hi - lo))
        px = 0.7 * min(self.size) * sc.radius[self.beads] / span  # radius, pixels
        pt = px * 72.0 / self.fig.dpi  # points (scatter sizes are points squared)
        b0 = sc.position[0, self.beads]
        self.bead_art = ax.scatter(
            b0[:, 0],
            b0[:, 1],
            b0[:, 2],
            s=np.maximum(4.0, (2 * pt) ** 2),
            c=BEAD_FACE,
            edgecolors=BEAD_EDGE,
            depthshade=False,
        )
        seg0 = sc.segments(self.cell_length)
        seg0 = seg0[0] if seg0 is not None and seg0.shape[1] else np.zeros((1, 2, 3)) + lo  # (not empty for mplot3d)
        self.cell_art = Line3DCollection(list(seg0), lw=2.0)
        ax.add_collection3d(self.cell_art)
        f0 = sc.position[0, self.free]
        self.free_art = ax.scatter(f0[:, 0], f0[:, 1], f0[:, 2], s=8, depthshade=False)
        if sc.gradient is not None:
            tail = lo + 0.1 * (hi - lo)
            d = 0.25 * span * sc.gradient
            ax.quiver(*tail, *d, color=GRADIENT_COLOR, lw=2.5, arrow_length_ratio=0.25)
            ax.text(*(tail + 1.1 * d), "gradient", color=GRADIENT_COLOR, fontsize=9)

    # ---- one frame ----
    def draw(self, k: int) -> np.ndarray:
        sc = self.scene
        pos = sc.position[k]
        values = sc.cell_value[k]
        seg = None
        if sc.orientation is not None:
            seg = replace(sc, position=sc.position[k : k + 1], orientation=sc.orientation[k : k + 1]).segments(
                self.cell_length
            )[0]
        cell_colors = _colors(values, sc.color, self.vmin, self.vmax, self.cmap)
        free_cells = np.flatnonzero(np.isin(sc.cell_body, self.free))
        free_colors = cell_colors[free_cells] if len(free_cells) else np.zeros((0, 4))
        # the paths so far (the recorded track points up to now, then the current position)
        j = int(np.searchsorted(sc.track_time, sc.time[k], side="right"))
        trail = np.concatenate([sc.track[:j], pos[None]], axis=0).transpose(1, 0, 2)  # (N, j + 1, 3)
        if self.projection == "3d":
            self.track_art.set_segments(list(trail))
            p = pos[self.beads]
            self.bead_art._offsets3d = (p[:, 0], p[:, 1], p[:, 2])
            if seg is not None:
                self.cell_art.set_segments(seg)
                self.cell_art.set_color(cell_colors)
            f = pos[sc.cell_body[free_cells]]
            self.free_art._offsets3d = (f[:, 0], f[:, 1], f[:, 2])
            self.free_art.set_color(free_colors)
        else:
            a, b = self.axes
            self.track_art.set_segments(list(trail[:, :, [a, b]]))
            self.bead_art.set_offsets(pos[self.beads][:, [a, b]])
            if seg is not None:
                self.cell_art.set_segments(seg[:, :, [a, b]])
                self.cell_art.set_color(cell_colors)
            self.free_art.set_offsets(pos[sc.cell_body[free_cells]][:, [a, b]] if len(free_cells) else np.zeros((0, 2)))
            self.free_art.set_color(free_colors)
        self.clock.set_text(f"t = {sc.time[k]:.2f} s")
        self.canvas.draw()
        rgba = np.asarray(self.canvas.buffer_rgba())
        return np.ascontiguousarray(rgba[..., :3])


def write_movie(
    ds,
    out: str | Path,
    *,
    projection: str = "xy",
    color: str = "motor",
    fps: float = 20.0,
    duration: float | None = None,
    speed: float | None = None,
    size: tuple[int, int] = (960, 720),
    max_bodies: int = 1000,
    interpolate: bool = True,
    cell_length: float = CELL_LENGTH,
    progress: bool = True,
) -> dict:
    """Write the movie of a result dataset to ``out`` (.mp4 or .gif); return what was written:
    ``frames``, ``size`` (w, h), ``fps``, ``speed`` (simulated s per video s), ``path``."""
    out = Path(out)
    check_request(out, projection, fps, size)
    if "position" not in ds:
        raise MovieError("the result has no recorded positions (simulation.record): nothing to draw")
    time = ds["time"].values
    if len(time) == 0:
        raise MovieError("the result has no recorded frames yet")
    t = video_times(float(time[0]), float(time[-1]), fps, duration, speed)
    i0, i1, _ = frame_weights(time, t, interpolate)
    need = np.unique(np.concatenate([i0, i1]))
    scene = load_scene(ds, color=color, max_bodies=max_bodies, frames=need)
    scene = resample(scene, t, interpolate)
    movie = MovieFigure(scene, projection, size, cell_length)
    w, h = size
    bar = progress_bar(total=len(t), unit="frame", desc=f"movie {out.name}", disable=not progress)
    # written beside the target and renamed over it at the end: a failed movie leaves no half file
    part = out.with_name(f".{out.stem}.partial{out.suffix}")
    try:
        if out.suffix.lower() == ".mp4":
            writer = imageio_ffmpeg.write_frames(
                str(part),
                (w, h),
                fps=fps,
                codec="libx264",
                pix_fmt_in="rgb24",
                pix_fmt_out="yuv420p",
                macro_block_size=2,
                ffmpeg_log_level="error",
                quality=7,
            )
            writer.send(None)
            try:
                for k in range(len(t)):
                    writer.send(movie.draw(k))
                    bar.update()
            except OSError as e:  # ffmpeg stopped: it could not open or write the file
                reason = e.strerror or "broken pipe"
                raise MovieError(f"{out}: ffmpeg could not write the movie there ({reason})") from None
            finally:
                try:
                    writer.close()
                except OSError:
                    pass
        else:
            pictures = []
            for k in range(len(t)):
                pictures.append(Image.fromarray(movie.draw(k)).quantize(colors=128, method=Image.Quantize.MEDIANCUT))
                bar.update()
            pictures[0].save(
                part,
                format="GIF",
                save_all=True,
                append_images=pictures[1:],
                duration=max(20, int(round(1000 / fps))),
                loop=0,
            )
        os.replace(part, out)
    finally:
        bar.close()
        part.unlink(missing_ok=True)
    span = float(time[-1] - time[0])
    used_speed = speed if speed is not None else (span * fps / (len(t) - 1) if len(t) > 1 else 0.0)
    notes = [n for n in scene.notes if "frames shown" not in n]
    return dict(path=out, frames=len(t), size=(w, h), fps=fps, speed=used_speed, notes=notes)
