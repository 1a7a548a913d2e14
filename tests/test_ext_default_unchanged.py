"""With every extension option off, a seed gives bit-identical results to the engine before them.

The reference values in ``tests/test_ext_default_unchanged.npz`` are the results of the engine
as it was before the extensions (commit 75c75e7), recorded by running this file as a script
with that commit's ``src`` first on ``sys.path``:

    .venv/bin/python tests/test_ext_default_unchanged.py --regenerate

Do not regenerate them to make this test pass: a difference means the default model changed.

They were first recorded on an AVX-512 machine, where NumPy's float64 log1p, exp, sin and cos
are its own SIMD code, and some initial hazards came out an ulp away from the C library's: the
file then failed on AVX2 machines. The initial state now uses the C library's functions
(``microswim.libm``), like the kernels, and the file was recorded again from 75c75e7 on an AVX2
machine, where NumPy's functions are the C library's (so that commit's results there are the
ones the engine now gives everywhere). The NumPy reference backend still uses NumPy's ufuncs in
every step, so its results are compared to rounding (the discrete state exactly); the numba
backend's bit for bit.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))
from conftest import scenario  # noqa: E402
from microswim.engine import advance, init  # noqa: E402

DATA = Path(__file__).with_suffix(".npz")

CASES = {
    "channel": dict(
        simulation={"duration": 1.0, "dt": 0.002, "seed": 21},
        environment={
            "box": {"low": [0, 0, 0], "high": [40.0, 40.0, 25.0],
                    "walls": {"x_low": "trap", "x_high": {"rule": "sticky", "residence_time": 0.1}},
                    "free_bacteria_walls": {"x_low": {"rule": "sticky", "residence_time": 0.05, "residence_distribution": "exponential"}, "x_high": "trap"}},
            "ligand": {"kind": "linear", "gradient": 5.0, "low": 0.02},
        },
        microswimmers=[{"count": 25, "radius": 1.5, "bacteria": [1, 8], "tilt_max_deg": 10.0},
                       {"count": 5, "radius": 2.5, "bacteria": 3, "propulsion": {"torque_oscillation": 0.0}}],
        free_bacteria=[{"count": 300}, {"count": 20, "run_speed": 5.0, "tumble_speed": 1.0}],
    ),
    "open": dict(
        simulation={"duration": 1.0, "dt": 0.001, "seed": 4},
        environment={"ligand": {"kind": "uniform", "concentration": 0.1}},
        microswimmers=[{"count": 40, "radius": 1.1, "bacteria": [1, 3]}],
        free_bacteria=[{"count": 10}],
    ),
}
FIELDS = {"swimmers": ("pos", "quat", "m", "a", "motor", "hazard", "trap", "release"),
          "free": ("pos", "e", "m", "a", "motor", "hazard", "trap", "release")}


def run_case(name: str, backend: str, steps: int) -> dict[str, np.ndarray]:
    params, st = init(scenario(**CASES[name]))
    events = [advance(params, st, 50 if backend == "numba" else steps, backend) for _ in range(steps // 50 if backend == "numba" else 1)]
    out = {f"{part}.{f}": getattr(getattr(st, part), f).copy() for part, names in FIELDS.items() for f in names}
    ev = np.concatenate(events)
    for k in ev.dtype.names:
        out[f"events.{k}"] = ev[k].copy()
    return out


RUNS = [(name, backend, steps) for name in CASES for backend, steps in (("numba", 300), ("numpy", 60))]


@pytest.mark.parametrize("name,backend,steps", RUNS, ids=[f"{n}-{b}" for n, b, _ in RUNS])
def test_default_model_is_bit_identical_to_before_the_extensions(name, backend, steps):
    want = np.load(DATA)
    got = run_case(name, backend, steps)
    for k, v in got.items():
        ref = want[f"{name}-{backend}-{k}"]
        if backend == "numpy" and v.dtype.kind == "f":  # NumPy's ufuncs differ by an ulp between CPUs
            np.testing.assert_allclose(v, ref, rtol=1e-12, atol=1e-12, err_msg=f"{name} {backend} {k}")
        else:
            np.testing.assert_array_equal(v, ref, err_msg=f"{name} {backend} {k}")


if __name__ == "__main__" and "--regenerate" in sys.argv:
    arrays = {f"{n}-{b}-{k}": v for n, b, s in RUNS for k, v in run_case(n, b, s).items()}
    np.savez_compressed(DATA, **arrays)
    print(f"wrote {DATA} ({len(arrays)} arrays)")
