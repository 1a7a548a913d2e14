"""Engine benchmark: bacterium-steps per second of the full model, on 1 and 2 threads.

Full model: pathway, oscillation noise, switching, the 500 x 500 x 250 um channel with its
walls (x walls trap microswimmers; sticky 3 s for free cells), a 0.1 mM/mm gradient along x,
and recording every 0.1 s (a frame of positions and orientations copied out each interval).

    python benchmarks/bench_engine.py            # table (a few minutes)
    python benchmarks/bench_engine.py --quick    # smaller cases, under a minute
    python benchmarks/bench_engine.py --smoke    # tiny cases, seconds: the plumbing only (tests/test_benchmarks.py)
    python benchmarks/bench_engine.py --json     # the same as a list of records
    python benchmarks/bench_engine.py --plot scaling.png   # cost against swimmers and bacteria per swimmer

Cases: swarms of 100 x 5 and 1000 x 36 in the channel, one swimmer of 3 cells in open fluid, the
motion study as the reproduction runs it (90 beads of 1-3 cells, a frame every 0.01 s), a
million free cells in the channel, the naive reference, and the scalar floor of this CPU
(floor.py: what the step's exp/log/sin/cos/sqrt and uniforms cost as libm calls, one value at a
time), with the kernels' one-thread cost in units of it.

Each case runs in a fresh subprocess per thread count (numba's thread count and the
compile-time measurement need a fresh process). ``compile_s`` is the time of the first
kernel call minus that of a warm one: with the on-disk cache warm it is loading, not
compiling. ``peak_memory_mb`` is the peak of traced (NumPy) allocations during a separate pass of the same
steps (tracing slows allocation, so it is not timed);
``state_bytes_per_bacterium`` counts the state arrays only: the core records (swimmers, free cells)
and the records of the options that are on (the oscillation, in the full model); the records of
the options that are off are allocated too, holding zeros (``off_option_bytes_per_bacterium`` in
the JSON). Machines here are shared and noisy: compare ratios within one run.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
CHANNEL = {
    "box": {
        "high": [500.0, 500.0, 250.0],
        "walls": {"x_low": "trap", "x_high": "trap"},
        "free_bacteria_walls": {
            "x_low": {"rule": "sticky", "residence_time": 3.0},
            "x_high": {"rule": "sticky", "residence_time": 3.0},
        },
    },
    "ligand": {"kind": "linear", "gradient": 0.1},
}


def case_scenario(kind: str, swimmers: int, bacteria: int, dt: float) -> dict:
    """``kind``: swarm (channel), single (open fluid), motion (the motion study as the reproduction
    runs it, studies/fig3.py: beads of 1-3 bacteria together, open fluid, a frame every 0.01 s), free."""
    sim = {
        "duration": 1.0,
        "dt": dt,
        "record_interval": 0.01 if kind == "motion" else 0.1,
        "seed": 1,
        "record": ["position", "orientation"],
    }
    if kind == "motion":
        return {
            "simulation": sim,
            "environment": {},
            "microswimmers": [{"count": swimmers, "radius": 1.1, "bacteria": [1, 3]}],
        }
    if kind == "free":
        return {"simulation": sim, "environment": CHANNEL, "free_bacteria": [{"count": swimmers}]}
    env = CHANNEL if kind == "swarm" else {}
    return {
        "simulation": sim,
        "environment": env,
        "microswimmers": [{"count": swimmers, "radius": 1.5 if kind == "swarm" else 1.1, "bacteria": bacteria}],
    }


def worker(spec: dict) -> dict:
    """Run one case in this process (called in a subprocess)."""
    import tracemalloc

    import numba
    import numpy as np

    numba.set_num_threads(spec["threads"])
    from microswim.config import scenario_from_dict
    from microswim.engine import advance, init
    from microswim.engine.options import active
    from microswim.io import frame

    sc = scenario_from_dict(case_scenario(spec["kind"], spec["swimmers"], spec["bacteria"], spec["dt"]))
    params, state = init(sc)
    spr = sc.simulation.steps_per_record
    t = time.perf_counter()
    advance(params, state, 1)
    first = time.perf_counter() - t
    t = time.perf_counter()
    advance(params, state, 1)
    warm = time.perf_counter() - t
    steps = spec["steps"]

    def loop(record: bool) -> float:
        done = 0
        t = time.perf_counter()
        while done < steps:
            n = min(spr, steps - done)
            advance(params, state, n)
            if record:
                frame(state, sc.simulation.record)
            done += n
        return time.perf_counter() - t

    el = loop(True)
    bare = loop(False)  # the same steps without copying frames out
    tracemalloc.start()  # peak memory in a pass of its own: tracing slows every allocation
    loop(True)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    nb = state.n_bacteria

    def nbytes(records) -> int:  # named tuples of arrays (and scalars)
        return sum(x.nbytes for rec in records for x in rec if isinstance(x, np.ndarray))

    on = {opt.name for kind in ("swimmer", "free") for opt in active(kind, params, state)}
    state_bytes = nbytes((state.swimmers, state.free, *(state.options[name] for name in on)))
    off_bytes = nbytes(rec for name, rec in state.options.items() if name not in on)
    return {
        "case": spec["case"],
        "threads": spec["threads"],
        "swimmers": spec["swimmers"] if spec["kind"] != "free" else 0,
        "bacteria_per_swimmer": 0
        if spec["kind"] == "free"
        else (nb / spec["swimmers"] if spec["kind"] == "motion" else spec["bacteria"]),
        "free_bacteria": spec["swimmers"] if spec["kind"] == "free" else 0,
        "steps": steps,
        "bacterium_steps_per_s": nb * steps / el,
        "ns_per_bacterium_step": el / (nb * steps) * 1e9,
        "wall_s": el,
        "wall_s_no_recording": bare,
        "peak_memory_mb": peak / 2**20,
        "compile_s": max(0.0, first - warm),
        "state_bytes_per_bacterium": state_bytes / nb,
        "options_on": sorted(on),
        "off_option_bytes_per_bacterium": off_bytes / nb,
        "bacteria": nb,
    }


def naive_worker(spec: dict) -> dict:
    sys.path.insert(0, str(HERE))
    from naive import naive_swarm

    t = time.perf_counter()
    naive_swarm(spec["swimmers"], spec["bacteria"], spec["steps"])
    el = time.perf_counter() - t
    nb = spec["swimmers"] * spec["bacteria"]
    return {
        "case": "naive",
        "threads": 1,
        "swimmers": spec["swimmers"],
        "bacteria_per_swimmer": spec["bacteria"],
        "free_bacteria": 0,
        "steps": spec["steps"],
        "bacterium_steps_per_s": nb * spec["steps"] / el,
        "ns_per_bacterium_step": el / (nb * spec["steps"]) * 1e9,
        "wall_s": el,
        "wall_s_no_recording": el,
        "peak_memory_mb": float("nan"),
        "compile_s": 0.0,
        "state_bytes_per_bacterium": float("nan"),
    }


def floor_worker(spec: dict) -> list[dict]:
    """The scalar floor of the model on this CPU (floor.py), as two records (imported before numba)."""
    import floor

    t = floor.measure()
    nan = float("nan")
    return [
        {
            "case": case,
            "threads": 1,
            "swimmers": 0,
            "bacteria_per_swimmer": 0,
            "free_bacteria": 0,
            "steps": 0,
            "bacterium_steps_per_s": 1e9 / t[key],
            "ns_per_bacterium_step": t[key],
            "wall_s": nan,
            "wall_s_no_recording": nan,
            "peak_memory_mb": nan,
            "compile_s": 0.0,
            "state_bytes_per_bacterium": nan,
            "libm_ns_per_call": {k: v for k, v in t.items() if "floor" not in k},
        }
        for case, key in (
            ("scalar_floor_swimmer", "floor_swimmer_bacterium_step"),
            ("scalar_floor_free", "floor_free_cell_step"),
        )
    ]


def run_isolated(spec: dict) -> dict:
    env = {**os.environ, "NUMBA_NUM_THREADS": str(max(2, spec["threads"]))}
    fn = spec.get("fn", "worker")
    code = (
        f"import json, sys; sys.path.insert(0, {str(HERE)!r}); import bench_engine as b; "
        f"print(json.dumps(b.{fn}(json.loads(sys.argv[1]))))"
    )
    out = subprocess.run([sys.executable, "-c", code, json.dumps(spec)], capture_output=True, text=True, env=env)
    if out.returncode:
        raise RuntimeError(out.stderr)
    return json.loads(out.stdout.strip().splitlines()[-1])


#: the smoke run's cases (``--smoke``): a swarm and free cells, tiny, in the channel
SMOKE = [("swarm_20x5", "swarm", 20, 5, 0.002, 100), ("free_channel_1000", "free", 1000, 0, 0.01, 20)]
#: the cases whose thread scaling and floor ratio are checked: (full or quick run, smoke run)
LARGE = {"swarm": ("swarm_1000x36", "swarm_20x5"), "free": ("free_channel_1e6", "free_channel_1000")}


def cases(quick: bool, smoke: bool = False) -> list[dict]:
    k = 0.1 if quick else 1.0
    main = [
        ("swarm_100x5", "swarm", 100, 5, 0.002, int(5000 * k)),
        ("swarm_1000x36", "swarm", 1000, 36, 0.002, int(300 * k)),
        ("single_swimmer_1x3", "single", 1, 3, 0.001, int(100000 * k)),
        ("motion_study_90x1-3", "motion", 90, 2, 0.001, int(10000 * k)),
        ("free_channel_1e6", "free", 1_000_000 if not quick else 200_000, 0, 0.01, 100 if not quick else 30),
    ]
    if smoke:
        main = SMOKE
    out = []
    for name, kind, s, n, dt, steps in main:
        for threads in (1, 2):
            out.append(
                {"case": name, "kind": kind, "swimmers": s, "bacteria": n, "dt": dt, "steps": steps, "threads": threads}
            )
    return out


def scaling_cases(quick: bool, smoke: bool = False) -> list[dict]:
    out = []
    budget = 2e6 if quick else 2e7  # bacterium-steps per point
    if smoke:
        return [
            {"case": f"scale_{axis}_{s}x{n}", "kind": "swarm", "swimmers": s, "bacteria": n, "dt": 0.002}
            | {"steps": 50, "threads": 2, "axis": axis}
            for axis, s, n in (("swimmers", 10, 5), ("bacteria", 10, 2))
        ]
    for s in [1, 10, 100, 1000, 10000] if quick else [1, 10, 100, 1000, 10000, 100000]:
        out.append(
            {
                "case": f"scale_swimmers_{s}x5",
                "kind": "swarm",
                "swimmers": s,
                "bacteria": 5,
                "dt": 0.002,
                "steps": max(50, int(budget / (5 * s))),
                "threads": 2,
                "axis": "swimmers",
            }
        )
    for n in [1, 2, 5, 10, 20, 50]:
        out.append(
            {
                "case": f"scale_bacteria_1000x{n}",
                "kind": "swarm",
                "swimmers": 1000,
                "bacteria": n,
                "dt": 0.002,
                "steps": max(50, int(budget / (1000 * n))),
                "threads": 2,
                "axis": "bacteria",
            }
        )
    return out


def table(rows: list[dict]) -> str:
    head = (
        f"{'case':26s} {'thr':>3s} {'bacteria':>9s} {'bact-steps/s':>13s} {'ns/b-step':>10s} {'peak MB':>8s} "
        f"{'compile s':>9s} {'B/bact':>7s} {'x naive':>8s}"
    )
    lines = [head, "-" * len(head)]
    naive = next((r for r in rows if r["case"] == "naive"), None)
    for r in rows:
        nb = r.get("bacteria", r["swimmers"] * r["bacteria_per_swimmer"] + r["free_bacteria"])
        speedup = r["bacterium_steps_per_s"] / naive["bacterium_steps_per_s"] if naive else float("nan")
        lines.append(
            f"{r['case']:26s} {r['threads']:3d} {nb:9d} {r['bacterium_steps_per_s']:13.3e} "
            f"{r['ns_per_bacterium_step']:10.1f} "
            f"{r['peak_memory_mb']:8.1f} {r['compile_s']:9.2f} {r['state_bytes_per_bacterium']:7.0f} {speedup:8.0f}"
        )
    return "\n".join(lines)


def plot(rows: list[dict], out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, key, xlabel in (
        (axes[0], "swimmers", "swimmers (5 bacteria each)"),
        (axes[1], "bacteria_per_swimmer", "bacteria per swimmer (1000 swimmers)"),
    ):
        sel = [r for r in rows if r.get("axis") == ("swimmers" if key == "swimmers" else "bacteria")]
        ax.plot([r[key] for r in sel], [r["bacterium_steps_per_s"] for r in sel], "o-")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("bacterium-steps per second (2 threads)")
        ax.grid(True, which="both", alpha=0.3)
    fig.suptitle("microswim engine: full model, channel, gradient, recording every 0.1 s")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def scaling_check(rows: list[dict], large: tuple[str, str] = (LARGE["swarm"][0], LARGE["free"][0])) -> str:
    """2-thread over 1-thread throughput of the ``large`` cases (a swarm, free cells), flagged below
    1.3x: a kernel whose parallel loop numba quietly ran serially (it happened) shows up here, not in
    the tests."""
    by = {(r["case"], r["threads"]): r["bacterium_steps_per_s"] for r in rows}
    parts = []
    for case in large:
        if (case, 1) in by and (case, 2) in by:
            x = by[(case, 2)] / by[(case, 1)]
            parts.append(f"{case} {x:.2f}x" + ("  <- NOT SCALING" if x < 1.3 else ""))
    return "2 threads / 1 thread: " + ", ".join(parts)


def floor_check(rows: list[dict], large: tuple[str, str] = (LARGE["swarm"][0], LARGE["free"][0])) -> str:
    """One thread against the scalar floor of this CPU (floor.py): below 1 is faster than any scalar code.
    ``large``: the swarm and the free cells to compare (the 100 x 5 swarm too, where it ran)."""
    by = {(r["case"], r["threads"]): r["ns_per_bacterium_step"] for r in rows}
    parts = []
    for case, floor in (
        (large[0], "scalar_floor_swimmer"),
        ("swarm_100x5", "scalar_floor_swimmer"),
        (large[1], "scalar_floor_free"),
    ):
        if (case, 1) in by and (floor, 1) in by:
            parts.append(f"{case} {by[(case, 1)] / by[(floor, 1)]:.2f}")
    return "1 thread / scalar floor (libm calls alone, floor.py): " + ", ".join(parts)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="small cases, under a minute")
    ap.add_argument("--smoke", action="store_true", help="tiny cases, a few seconds: the plumbing only")
    ap.add_argument("--json", action="store_true", help="print a JSON list of records instead of a table")
    ap.add_argument("--plot", type=Path, help="also measure the scaling and plot it to this PNG")
    args = ap.parse_args()
    rows = [run_isolated(c) for c in cases(args.quick, args.smoke)]
    naive_steps = 10 if args.smoke else 40 if args.quick else 200
    rows.append(run_isolated({"fn": "naive_worker", "swimmers": 10, "bacteria": 5, "steps": naive_steps, "threads": 1}))
    rows += run_isolated({"fn": "floor_worker", "threads": 1})
    if args.plot:
        scale = [dict(run_isolated(c), axis=c["axis"]) for c in scaling_cases(args.quick, args.smoke)]
        rows += scale
        plot(scale, args.plot)
    if args.json:
        print(json.dumps(rows, indent=1))
    else:
        large = tuple(LARGE[k][1 if args.smoke else 0] for k in ("swarm", "free"))
        print(table(rows))
        print("\n" + scaling_check(rows, large))
        print(floor_check(rows, large))
        free = [r for r in rows if r["case"] == "free_channel_1e6" and r["threads"] == 2]
        if free and not args.quick:
            r = free[0]
            print(
                f"\none simulated second (100 steps of 10 ms) of {r['free_bacteria']:,} free bacteria in the "
                f"channel: {r['wall_s']:.2f} s wall "
                f"on 2 threads with a frame every 0.1 s, {r['wall_s_no_recording']:.2f} s without recording"
            )


if __name__ == "__main__":
    main()
