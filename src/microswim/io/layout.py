"""The result file's layout: its format version, the variables and their creation, the frame of a state."""

from __future__ import annotations

import h5netcdf
import numpy as np

from .. import __version__
from ..config import LinearField, Scenario
from ..engine.state import State
from ..model.rotations import shortest_arc_into

KIND_SWIMMER, KIND_FREE = 0, 1


#: version of the file layout, in the attribute ``result_format`` (absent in files before it)
RESULT_FORMAT = 2


class ResultError(ValueError):
    """A result file that cannot be read or resumed; the message is meant for the user."""


def frame_chunks(n_items: int, k: int | None) -> tuple[int, ...]:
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
            shortest_arc_into(fr.e, q[len(sw.quat) :])  # = shortest_arc(fr.e), compiled and parallel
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


def _create_layout(f: h5netcdf.File, scenario: Scenario, state: State) -> None:
    """Dimensions, static variables, empty record variables and attributes of a new result."""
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
        "body_kind": (
            ("body",),
            np.concatenate([np.full(len(sw.radius), KIND_SWIMMER), np.full(len(fr.m), KIND_FREE)]).astype(np.int8),
            "1",
            "0 microswimmer, 1 free bacterium",
        ),
        "body_radius": (("body",), np.concatenate([sw.radius, np.zeros(len(fr.m))]), "um", "bead radius"),
        "bacterium_body": (
            ("bacterium",),
            np.concatenate([sw.owner, len(sw.radius) + np.arange(len(fr.m))]).astype(np.int64),
            "1",
            "index of the body a bacterium belongs to",
        ),
        "attachment": (
            ("bacterium", "xyz"),
            np.concatenate([sw.r, np.zeros((len(fr.m), 3))]),
            "um",
            "attachment point, body frame",
        ),
        "cell_axis": (
            ("bacterium", "xyz"),
            np.concatenate([sw.e, np.tile([1.0, 0, 0], (len(fr.m), 1))]),
            "1",
            "cell axis, body frame",
        ),
    }
    for name, (dims, data, units, long) in static.items():
        var = f.create_variable(name, dims, data=data)
        var.attrs.update(units=units, long_name=long)
    for name in scenario.simulation.record:
        dims, dtype, units, long = _VARS[name]
        n = nb if dims[0] == "body" else nbac
        var = f.create_variable(
            name,
            ("time",) + dims,
            dtype,
            chunks=frame_chunks(n, 3 if len(dims) == 2 and dims[1] == "xyz" else (4 if len(dims) == 2 else None)),
        )
        var.attrs.update(units=units, long_name=long)
    for name, dtype, units in (
        ("event_time", "f8", "s"),
        ("event_body", "i8", "1"),
        ("event_face", "i1", "1"),
        ("event_code", "i1", "1"),
    ):
        var = f.create_variable(name, ("event",), dtype, chunks=(4096,))
        var.attrs["units"] = units
    f.variables["event_face"].attrs["long_name"] = "0 x_low, 1 x_high, 2 y_low, 3 y_high, 4 z_low, 5 z_high"
    f.variables["event_code"].attrs["long_name"] = "1 trapped, 2 released"
    sim = scenario.simulation
    attrs = {
        "title": f"microswim run: {scenario.name}",
        "Conventions": "CF-1.8",
        "microswim_version": __version__,
        "result_format": RESULT_FORMAT,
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


def _attr_text(v) -> str:
    v = np.asarray(v).ravel()
    v = v[0] if v.size else ""
    return v.decode() if isinstance(v, bytes) else str(v)
