"""Result files: one self-describing netCDF-4 (HDF5) file per run, written as the run goes.

xarray (``open_result``), h5py, netCDF tools and MATLAB (``ncread``/``h5read``) read it.

Dimensions: ``time`` (unlimited), ``body``, ``bacterium``, ``xyz`` (3), ``quat`` (4), ``event``
(unlimited). Bodies are the microswimmer beads then the free cells; bacteria the attached
cells then the free cells.

=====================  =========================  ==========================================
variable               dims                       meaning (unit)
=====================  =========================  ==========================================
time                   time                       simulated time (s)
position               time, body, xyz            bead centre / cell position (um)
orientation            time, body, quat           unit quaternion (w, x, y, z), body -> lab;
                                                  a free cell's is the shortest arc x -> heading
motor_state            time, bacterium            0 = run, 1 = tumble
activity               time, bacterium            kinase activity a of the last step
methylation            time, bacterium            methylation level m
body_kind              body                       0 = microswimmer, 1 = free bacterium
body_radius            body                       bead radius (um); 0 for free cells
bacterium_body         bacterium                  body each bacterium belongs to
attachment, cell_axis  bacterium, xyz             body-frame attachment point (um) and axis
event_time/body/...    event                      wall events: trap (1) or release (2), face 0-5
=====================  =========================  ==========================================

Which of position ... methylation are present is set by ``simulation.record``. Attributes:
``scenario_toml`` (the full scenario), ``seed``, ``dt``, ``record_interval``, ``duration``,
``microswim_version``, ``status`` (running / interrupted / complete), ``frames_committed``;
with a box ``box_low``/``box_high``; for a linear field ``ligand_direction``.

The group ``checkpoint`` holds the full dynamic state at the last committed frame, so that
``microswim run --resume`` continues exactly (the random numbers are counter-based).
"""

from __future__ import annotations

import time as _time
from pathlib import Path

import h5netcdf
import numpy as np

from . import __version__
from .config import LinearField, Scenario, scenario_from_toml
from .engine import EVENT_DTYPE
from .rotations import shortest_arc_into
from .state import DYNAMIC, DYNAMIC_OPTIONAL, State

KIND_SWIMMER, KIND_FREE = 0, 1


class ResultError(ValueError):
    """A result file that cannot be read or resumed; the message is meant for the user."""


def _chunks(n_items: int, k: int | None) -> tuple[int, ...]:
    n = max(1, min(n_items, 1 << 16))
    inner = n * (k or 1)
    ct = max(1, min(64, (1 << 17) // inner))
    return (ct, n) if k is None else (ct, n, k)


def frame(state: State, record: tuple[str, ...]) -> dict[str, np.ndarray]:
    """The recorded variables of the current state (copies)."""
    sw, fr = state.swimmers, state.free
    out = {}
    if "position" in record:
        out["position"] = np.concatenate([sw.pos, fr.pos])
    if "orientation" in record:
        q = np.empty((len(sw.quat) + len(fr.e), 4))
        q[: len(sw.quat)] = sw.quat
        if len(fr.e):  # (a parallel call costs microseconds even on no rows)
            shortest_arc_into(fr.e, q[len(sw.quat):])  # = shortest_arc(fr.e), compiled and parallel
        out["orientation"] = q
    if "motor_state" in record:
        out["motor_state"] = np.concatenate([sw.motor, fr.motor])
    if "activity" in record:
        out["activity"] = np.concatenate([sw.a, fr.a]).astype(np.float32)
    if "methylation" in record:
        out["methylation"] = np.concatenate([sw.m, fr.m]).astype(np.float32)
    return out


_VARS = {
    "position": (("body", "xyz"), "f8", "um", "bead centre or free cell position"),
    "orientation": (("body", "quat"), "f8", "1", "unit quaternion (w, x, y, z), body frame to lab frame"),
    "motor_state": (("bacterium",), "i1", "1", "motor state: 0 run, 1 tumble"),
    "activity": (("bacterium",), "f4", "1", "kinase activity a"),
    "methylation": (("bacterium",), "f4", "1", "receptor methylation level m"),
}


class ResultWriter:
    """Appends frames to a result file; flushes frames, events and a checkpoint together.

    Use :meth:`create` for a new run and :meth:`reopen` to resume one.
    """

    def __init__(self, f: h5netcdf.File, scenario: Scenario, flush_seconds: float):
        self.f = f
        self.scenario = scenario
        self.record = scenario.simulation.record
        self.flush_seconds = flush_seconds
        self._frames: list[tuple[float, dict]] = []
        self._events: list[np.ndarray] = []
        self._last_flush = _time.monotonic()

    # -- creation ---------------------------------------------------------------------------
    @classmethod
    def create(cls, path: Path, scenario: Scenario, state: State, flush_seconds: float = 5.0) -> "ResultWriter":
        f = h5netcdf.File(path, "w")
        sw, fr = state.swimmers, state.free
        nb, nbac = state.n_bodies, state.n_bacteria
        f.dimensions = {"time": None, "body": nb, "bacterium": nbac, "xyz": 3, "quat": 4, "event": None}
        v = f.create_variable("time", ("time",), "f8")
        v.attrs.update(units="s", long_name="simulated time")
        for name, data, units, long in (
            ("xyz", np.arange(3), "1", "x, y, z"),
            ("quat", np.arange(4), "1", "w, x, y, z"),
        ):
            var = f.create_variable(name, (name,), "i4", data=data)
            var.attrs.update(units=units, long_name=long)
        static = {
            "body_kind": (("body",), np.concatenate([np.full(len(sw.radius), KIND_SWIMMER), np.full(len(fr.m), KIND_FREE)]).astype(np.int8), "1", "0 microswimmer, 1 free bacterium"),
            "body_radius": (("body",), np.concatenate([sw.radius, np.zeros(len(fr.m))]), "um", "bead radius"),
            "bacterium_body": (("bacterium",), np.concatenate([sw.owner, len(sw.radius) + np.arange(len(fr.m))]).astype(np.int64), "1", "index of the body a bacterium belongs to"),
            "attachment": (("bacterium", "xyz"), np.concatenate([sw.r, np.zeros((len(fr.m), 3))]), "um", "attachment point, body frame"),
            "cell_axis": (("bacterium", "xyz"), np.concatenate([sw.e, np.tile([1.0, 0, 0], (len(fr.m), 1))]), "1", "cell axis, body frame"),
        }
        for name, (dims, data, units, long) in static.items():
            var = f.create_variable(name, dims, data=data)
            var.attrs.update(units=units, long_name=long)
        for name in scenario.simulation.record:
            dims, dtype, units, long = _VARS[name]
            n = nb if dims[0] == "body" else nbac
            var = f.create_variable(name, ("time",) + dims, dtype, chunks=_chunks(n, 3 if len(dims) == 2 and dims[1] == "xyz" else (4 if len(dims) == 2 else None)))
            var.attrs.update(units=units, long_name=long)
        for name, dtype, units in (("event_time", "f8", "s"), ("event_body", "i8", "1"), ("event_face", "i1", "1"), ("event_code", "i1", "1")):
            var = f.create_variable(name, ("event",), dtype, chunks=(4096,))
            var.attrs["units"] = units
        f.variables["event_face"].attrs["long_name"] = "0 x_low, 1 x_high, 2 y_low, 3 y_high, 4 z_low, 5 z_high"
        f.variables["event_code"].attrs["long_name"] = "1 trapped, 2 released"
        sim = scenario.simulation
        attrs = {
            "title": f"microswim run: {scenario.name}",
            "Conventions": "CF-1.8",
            "microswim_version": __version__,
            "scenario_toml": scenario.to_toml(),
            "seed": sim.seed,
            "dt": sim.dt,
            "record_interval": sim.record_interval,
            "duration": sim.duration,
            "status": "running",
            "frames_committed": 0,
            "events_committed": 0,
        }
        box = scenario.environment.box
        if box is not None:
            attrs["box_low"] = np.array(box.low)
            attrs["box_high"] = np.array(box.high)
        lig = scenario.environment.ligand
        attrs["ligand_kind"] = lig.kind
        if isinstance(lig, LinearField):
            attrs["ligand_direction"] = np.array(lig.direction)
            attrs["ligand_gradient_mM_per_mm"] = lig.gradient
        f.attrs.update(attrs)
        f.create_group("checkpoint")
        w = cls(f, scenario, flush_seconds)
        w.append(state, np.empty(0, EVENT_DTYPE))
        w.flush(state)
        return w

    @classmethod
    def reopen(cls, path: Path, flush_seconds: float = 5.0) -> "ResultWriter":
        """Open an interrupted run for appending, dropping anything after the last committed frame."""
        f = _open(path, "a")
        try:
            scenario = scenario_from_toml(str(f.attrs["scenario_toml"]), source=f"{path} (scenario_toml)")
            n = int(f.attrs["frames_committed"])
            ne = int(f.attrs["events_committed"])
            f.resize_dimension("time", n)
            f.resize_dimension("event", ne)
        except Exception:
            f.close()
            raise
        return cls(f, scenario, flush_seconds)

    def restore(self, state: State) -> State:
        """Overwrite the dynamic parts of a freshly initialised ``state`` from the checkpoint."""
        g = self.f["checkpoint"]
        for kind, obj in (("Swimmers", state.swimmers), ("FreeCells", state.free)):
            for name in DYNAMIC[kind]:
                key = f"{kind}_{name}"
                target = getattr(obj, name)
                if key not in g.variables and name in DYNAMIC_OPTIONAL[kind] and not state.swimmers.soft.any():
                    continue  # constant without soft flagella: the freshly initialised value is right
                if key not in g.variables or g.variables[key].shape != target.shape:
                    version = self.f.attrs.get("microswim_version", "unknown")
                    raise ResultError(
                        f"{self.f.filename}: its checkpoint lacks '{key}' (written by microswim {version}); "
                        f"this version cannot resume it: run the scenario again"
                    )
                target[...] = g.variables[key][...]
        state.step = int(g.attrs["step"])
        return state

    # -- appending --------------------------------------------------------------------------
    def append(self, state: State, events: np.ndarray) -> None:
        self._frames.append((state.step * self.scenario.simulation.dt, frame(state, self.record)))
        if len(events):
            self._events.append(events)

    def maybe_flush(self, state: State) -> None:
        if _time.monotonic() - self._last_flush >= self.flush_seconds:
            self.flush(state)

    def flush(self, state: State, status: str | None = None) -> None:
        """Write the buffered frames and events, then the checkpoint of ``state`` (the last frame's)."""
        f = self.f
        if self._frames:
            n0 = int(f.dimensions["time"].size)
            n1 = n0 + len(self._frames)
            f.resize_dimension("time", n1)
            f.variables["time"][n0:n1] = [t for t, _ in self._frames]
            for name in self.record:
                f.variables[name][n0:n1] = np.stack([fr[name] for _, fr in self._frames])
            self._frames.clear()
        if self._events:
            ev = np.concatenate(self._events)
            e0 = int(f.dimensions["event"].size)
            e1 = e0 + len(ev)
            f.resize_dimension("event", e1)
            for k in ("time", "body", "face", "code"):
                f.variables[f"event_{k}"][e0:e1] = ev[k]
            self._events.clear()
        write_checkpoint(f["checkpoint"], state)
        f.attrs["frames_committed"] = int(f.dimensions["time"].size)
        f.attrs["events_committed"] = int(f.dimensions["event"].size)
        if status:
            f.attrs["status"] = status
        f.flush()
        self._last_flush = _time.monotonic()

    def close(self) -> None:
        self.f.close()


def write_checkpoint(g, state: State) -> None:
    """Store the dynamic state (and the step) in the group ``g``, replacing what was there."""
    for kind, obj in (("Swimmers", state.swimmers), ("FreeCells", state.free)):
        for name in DYNAMIC[kind]:
            key = f"{kind}_{name}"
            data = getattr(obj, name)
            if key in g.variables and g.variables[key].shape == data.shape:
                g.variables[key][...] = data
            else:
                dims = tuple(f"{key}_d{i}" for i in range(data.ndim))
                for d, n in zip(dims, data.shape):
                    if d not in g.dimensions:
                        g.dimensions[d] = n
                g.create_variable(key, dims, data=data)
    g.attrs["step"] = int(state.step)


def _open(path: Path, mode: str) -> h5netcdf.File:
    path = Path(path)
    if not path.exists():
        raise ResultError(f"result file not found: {path}")
    try:
        f = h5netcdf.File(path, mode)
    except OSError as e:
        raise ResultError(f"cannot open {path} as a microswim result (netCDF-4/HDF5): {e}") from None
    if "scenario_toml" not in f.attrs:
        f.close()
        raise ResultError(f"{path} is not a microswim result file (no scenario_toml attribute)")
    return f


def open_result(path: str | Path):
    """The result file as an ``xarray.Dataset`` (frames beyond the last committed one dropped)."""
    import xarray as xr

    with _open(Path(path), "r"):
        pass
    ds = xr.open_dataset(path, engine="h5netcdf")
    n = int(ds.attrs.get("frames_committed", ds.sizes["time"]))
    ne = int(ds.attrs.get("events_committed", ds.sizes.get("event", 0)))
    return ds.isel(time=slice(0, n), event=slice(0, ne))


def result_scenario(ds) -> Scenario:
    return scenario_from_toml(str(ds.attrs["scenario_toml"]), source="result file")


def tracks_table(ds):
    """Body trajectories as a trackpy-style table: columns particle, frame, t, x, y, z (um, s)."""
    import pandas as pd

    pos = ds["position"].values  # (T, B, 3)
    T, B, _ = pos.shape
    t = ds["time"].values
    return pd.DataFrame(
        {
            "particle": np.tile(np.arange(B), T),
            "frame": np.repeat(np.arange(T), B),
            "t": np.repeat(t, B),
            "x": pos[:, :, 0].ravel(),
            "y": pos[:, :, 1].ravel(),
            "z": pos[:, :, 2].ravel(),
        }
    ).sort_values(["particle", "frame"], kind="stable").reset_index(drop=True)


def export_tracks(ds, out: str | Path) -> Path:
    """Write :func:`tracks_table` as CSV or Parquet, chosen by the file's suffix."""
    out = Path(out)
    table = tracks_table(ds)
    if out.suffix.lower() == ".csv":
        table.to_csv(out, index=False)
    elif out.suffix.lower() in (".parquet", ".pq"):
        table.to_parquet(out, index=False)
    else:
        raise ResultError(f"track table must end in .csv or .parquet, got {out.name}")
    return out


__all__ = ["ResultWriter", "ResultError", "open_result", "tracks_table", "export_tracks", "frame"]
