"""Best-of-five time of one kernel call for one population: the A/B tool behind the README's
table of speed changes (run it on two checkouts, e.g. ``PYTHONPATH=old/src`` against this one,
alternately, on the same machine).

    python benchmarks/bench_step.py swarm 1000 36 --threads 2     # 1000 beads of 36 cells, channel, dt 2 ms
    python benchmarks/bench_step.py free 1000000 --threads 2      # free cells in the channel, dt 10 ms
"""

from __future__ import annotations

import argparse
import time


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("kind", choices=["swarm", "free"])
    ap.add_argument("count", type=int, help="beads (swarm) or cells (free)")
    ap.add_argument("bacteria", type=int, nargs="?", default=5, help="bacteria per bead (swarm)")
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args()
    import numba

    numba.set_num_threads(args.threads)
    from microswim.config import scenario_from_dict
    from microswim.engine import advance, init

    channel = {"box": {"high": [500.0, 500.0, 250.0], "walls": {"x_low": "trap", "x_high": "trap"}},
               "ligand": {"kind": "linear", "gradient": 0.1}}
    if args.kind == "swarm":
        dt, steps, n_bact = 0.002, 50, args.count * args.bacteria
        agents = {"microswimmers": [{"count": args.count, "radius": 1.5, "bacteria": args.bacteria}]}
    else:
        dt, steps, n_bact = 0.01, 10, args.count
        agents = {"free_bacteria": [{"count": args.count}]}
    sc = scenario_from_dict({"simulation": {"duration": 1.0, "dt": dt, "record_interval": 0.1, "seed": 1}, "environment": channel, **agents})
    params, state = init(sc)
    advance(params, state, steps)  # compile or load, warm up
    best = float("inf")
    for _ in range(5):
        t = time.perf_counter()
        advance(params, state, steps)
        best = min(best, time.perf_counter() - t)
    print(f"{args.kind} {args.count}{'x' + str(args.bacteria) if args.kind == 'swarm' else ''}, {args.threads} thread(s): "
          f"{best / (steps * n_bact) * 1e9:.1f} ns per bacterium-step, {steps * n_bact / best:.3e} bacterium-steps/s")


if __name__ == "__main__":
    main()
