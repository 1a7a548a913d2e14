"""Where the time of a single swimmer goes: the kernel call itself, the kernel per step, and
the Python driver (``engine.advance``) per recording interval.

    python benchmarks/bench_call_cost.py [--bacteria 3] [--steps 100]
"""

from __future__ import annotations

import argparse
import time

import numba

from microswim.config import scenario_from_dict
from microswim.engine import advance, init


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bacteria", type=int, default=3)
    ap.add_argument(
        "--steps", type=int, default=100, help="steps per call (100 = one 0.1 s recording interval at 1 ms)"
    )
    args = ap.parse_args()
    numba.set_num_threads(1)
    sc = scenario_from_dict(
        {
            "simulation": {"duration": 1.0, "dt": 0.001},
            "microswimmers": [{"count": 1, "radius": 1.1, "bacteria": args.bacteria}],
        }
    )
    params, state = init(sc)
    advance(params, state, 1)
    call = state.scratch["swimmer_call"]  # the driver's PreparedCall: the kernel's entry point and its arguments
    kernel, static = call.entry, call.args
    a = [0, state.step, *static]

    def per_call(fn, n, reps):
        t = time.perf_counter()
        for _ in range(reps):
            fn(n)
        return (time.perf_counter() - t) / reps

    def call(n):
        a[0] = n
        kernel(*a)

    empty = per_call(call, 0, 3000)
    full = per_call(call, args.steps, 500)
    driver = per_call(lambda n: advance(params, state, n), args.steps, 500)
    print(f"one bead, {args.bacteria} bacteria, {args.steps} steps per call, 1 thread")
    print(f"kernel call with 0 steps:          {empty * 1e6:8.1f} us")
    print(f"kernel, per step:                  {(full - empty) / args.steps * 1e9:8.1f} ns")
    print(f"engine.advance overhead per call:  {(driver - full) * 1e6:8.1f} us")
    print(f"bacterium-steps per second:        {args.bacteria * args.steps / driver:8.3e}")


if __name__ == "__main__":
    main()
