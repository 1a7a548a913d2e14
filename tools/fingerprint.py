"""Bit-for-bit fingerprint of the engine: the state after short runs, to compare two revisions.

    python tools/fingerprint.py OUT.npz            # record this checkout's fingerprint
    python tools/fingerprint.py --compare A.npz B.npz

Runs, in both backends: every ligand field kind (swimmers and free cells in a box), and the
option scenario of ``tests/test_ext_engine.py`` with each physical option alone (the cluster
mobility with Brownian motion and sedimentation), none and all on. Saves every state array (and
the wall events) by name. ``--compare`` lists the arrays that differ (exit 1) or says that all
are equal. To compare two revisions, record one in each (a git
worktree of the other, with its ``src`` first on PYTHONPATH). This is how a restructuring was
shown to leave every result unchanged (docs/performance.md, the ninth session's note).
"""

from __future__ import annotations

import argparse
import copy
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
BOX = {"low": [0, 0, 0], "high": [200, 200, 100]}
FIELDS = {
    "uniform": {"kind": "uniform", "concentration": 0.2},
    "linear": {"kind": "linear", "low": 0.05, "gradient": 0.5, "direction": "x"},
    "exponential": {"kind": "exponential_profile", "low": 0.05, "length": 80.0},
    "gaussian": {"kind": "gaussian", "background": 0.01, "peak": 0.3, "center": [100, 100, 50], "sigma": 40.0},
    "step": {"kind": "step", "before": 0.0, "after": 0.01, "time": 0.3},
    "ramp": {"kind": "ramp", "shape": "exponential", "start": 0.1, "rate": 0.5, "start_time": 0.1, "end_time": 0.6},
    "grid": {
        "kind": "grid",
        "values": np.random.default_rng(1).uniform(0, 0.5, (3, 4, 2)).tolist(),
        "spacing": [100.0, 66.0, 100.0],
    },
    "diffusing": {
        "kind": "diffusing_source",
        "rate": 500.0,
        "diffusion": 500.0,
        "center": [100, 100, 50],
        "radius": 2.0,
        "background": 0.01,
    },
}
OPTION_PATCHES = {
    "brownian": {"brownian": True},
    "magnetic": {"magnetic_moment": [0.3, 0, 0.1]},
    "wallhyd": {"wall_hydrodynamics": True, "brownian": True},
    "soft": {"propulsion": {"flagella": "soft", "bundle_length": 4.0}},
    "ou": {"propulsion": {"oscillation_correlation_time": 0.03}},
    "swivel": {"propulsion": {"tumble_swivel_diffusion": 5.0}},
    "cluster": {
        "mobility": "cluster",
        "bacteria": [1, 4],
        "brownian": True,
        "density": "pmma",
        "drag_factor_translation": 1.0,
        "drag_factor_rotation": 1.0,
    },
}


def scenarios():
    """(name, scenario sections, dt) of every run of the fingerprint (``tests`` on the path)."""
    from test_ext_engine import ON

    for name, field in FIELDS.items():
        cells = {"microswimmers": [{"count": 6}], "free_bacteria": [{"count": 60}]}
        yield f"field-{name}", {"environment": {"ligand": field, "box": BOX}, **cells}, 0.01
    yield "options-all", ON, None
    base = copy.deepcopy(ON)
    g0 = base["microswimmers"][0]
    for k in ("brownian", "magnetic_moment", "wall_hydrodynamics", "signalling"):
        g0.pop(k, None)
    base["microswimmers"] = [dict(g0, propulsion={}), base["microswimmers"][2]]
    base["free_bacteria"] = [{"count": 50}]
    base["environment"] = {k: v for k, v in base["environment"].items() if k != "magnetic_field"}
    yield "options-none", base, None
    for name, patch in OPTION_PATCHES.items():
        v = copy.deepcopy(base)
        v["microswimmers"][0].update(patch)
        if name == "magnetic":
            v["environment"]["magnetic_field"] = ON["environment"]["magnetic_field"]
        if name == "brownian":
            v["free_bacteria"] = [{"count": 50, "brownian": True}]
        yield f"options-{name}", v, None


def record(out: Path) -> int:
    sys.path.insert(0, str(ROOT / "tests"))  # the tests' scenario helper and option scenario
    from conftest import scenario

    from microswim.engine import advance, init

    arrays = {}
    for name, sections, dt in scenarios():
        sections = copy.deepcopy(sections)
        if dt:
            sections["simulation"] = {**sections.get("simulation", {}), "duration": 1.0, "dt": dt}
        for backend in ("numba", "numpy"):
            params, st = init(scenario(**sections))
            ev = np.concatenate([advance(params, st, 40, backend) for _ in range(2)])
            for part, rec in (("swimmers", st.swimmers), ("free", st.free)):
                for field, value in rec._asdict().items():
                    if isinstance(value, np.ndarray):
                        arrays[f"{name}/{backend}/{part}/{field}"] = value
            for field in ev.dtype.names:
                arrays[f"{name}/{backend}/events/{field}"] = ev[field]
    np.savez(out, **arrays)
    print(f"{len(arrays)} arrays -> {out}")
    return 0


def compare(a: Path, b: Path) -> int:
    missing = [str(p) for p in (a, b) if not p.is_file()]
    if missing:
        print(f"no fingerprint file: {', '.join(missing)} (record one with: python tools/fingerprint.py OUT.npz)")
        return 2
    A, B = np.load(a), np.load(b)
    only = sorted(set(A.files) ^ set(B.files))
    differ = [k for k in sorted(set(A.files) & set(B.files)) if not np.array_equal(A[k], B[k], equal_nan=True)]
    for k in only:
        print(f"in one file only: {k}")
    for k in differ:
        print(f"differs: {k}")
    if not only and not differ:
        print(f"all {len(A.files)} arrays equal, bit for bit")
    return 1 if only or differ else 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", nargs="?", type=Path, help="the .npz to write")
    ap.add_argument("--compare", nargs=2, type=Path, metavar=("A", "B"))
    args = ap.parse_args()
    if args.compare:
        return compare(*args.compare)
    if args.out is None:
        ap.error("give OUT.npz to record, or --compare A B")
    return record(args.out)


if __name__ == "__main__":
    sys.exit(main())
