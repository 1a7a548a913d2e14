"""Best-of-five time of one kernel call for one population: the A/B tool behind docs/performance.md's
table of speed changes (run it on two checkouts, e.g. ``PYTHONPATH=old/src`` against this one,
alternately, on the same machine).

    python benchmarks/bench_step.py swarm 1000 36 --threads 2     # 1000 beads of 36 cells, channel, dt 2 ms
    python benchmarks/bench_step.py free 1000000 --threads 2      # free cells in the channel, dt 10 ms
    python benchmarks/bench_step.py single 1 3                    # one bead of 3 cells, open fluid (call cost)
    python benchmarks/bench_step.py motion 90                     # the motion study: 90 beads of 1-3 cells
    python benchmarks/bench_step.py --suite [--quick]             # all cases on 1 and 2 threads, and the scaling
    python benchmarks/bench_step.py --suite --smoke               # tiny cases, one short repeat: the plumbing only
    python benchmarks/bench_step.py --cluster                     # the cluster mobility against the sphere's

``--suite`` prints one line per case: ns per bacterium-step on 1 and 2 threads and their ratio
(the thread scaling; a kernel whose threads serialise shows about 1.0). ``--quick`` uses smaller
populations (under a minute once the kernels are compiled); ``--smoke`` tiny ones, each timed once
over a few calls (seconds; its numbers mean nothing: tests/test_benchmarks.py runs it).
"""

from __future__ import annotations

import argparse
import time

CHANNEL = {
    "box": {"high": [500.0, 500.0, 250.0], "walls": {"x_low": "trap", "x_high": "trap"}},
    "ligand": {"kind": "linear", "gradient": 0.1},
}
SUITE = [("swarm", 1000, 36), ("swarm", 100, 5), ("single", 1, 3), ("motion", 90, 0), ("free", 1000000, 0)]
QUICK = [("swarm", 300, 36), ("swarm", 100, 5), ("single", 1, 3), ("motion", 90, 0), ("free", 100000, 0)]
SMOKE = [("swarm", 20, 5), ("single", 1, 3), ("motion", 9, 0), ("free", 1000, 0)]


CLUSTER = [("swarm", 100, 5), ("single", 1, 3), ("motion", 90, 0)]  # cases whose cells fit on their beads


def case(kind: str, count: int, bacteria: int, mobility: str = "sphere"):
    """(scenario, steps per call, bacteria) of one case (``mobility``: the swimmers' mobility option)."""
    from microswim.config import scenario_from_dict

    env, rec = CHANNEL, 0.1
    if kind == "swarm":
        dt, steps, n_bact = 0.002, 50, count * bacteria
        agents = {"microswimmers": [{"count": count, "radius": 1.5, "bacteria": bacteria}]}
    elif kind == "single":
        env, dt, steps, n_bact = {}, 0.002, 50, count * bacteria
        agents = {"microswimmers": [{"count": count, "radius": 1.1, "bacteria": bacteria}]}
    elif kind == "motion":  # studies/fig3.py's motion study: a frame every 0.01 s
        env, dt, steps, n_bact = {}, 0.002, 5, None
        agents = {"microswimmers": [{"count": count, "radius": 1.1, "bacteria": [1, 3]}]}
    else:
        dt, steps, n_bact = 0.01, 10, count
        agents = {"free_bacteria": [{"count": count}]}
    for group in agents.get("microswimmers", ()):
        group["mobility"] = mobility
    sim = {"duration": 1.0, "dt": dt, "record_interval": rec, "seed": 1}
    return scenario_from_dict({"simulation": sim, "environment": env, **agents}), steps, n_bact


def time_case(
    kind: str,
    count: int,
    bacteria: int,
    threads: int,
    repeats: int = 5,
    mobility: str = "sphere",
    budget: float = 2e6,
) -> float:
    """Best time of one call (advance over one recording interval), ns per bacterium-step; each
    timed repeat makes calls of about ``budget`` bacterium-steps in all."""
    import numba

    from microswim.engine import advance, init

    numba.set_num_threads(threads)
    sc, steps, n_bact = case(kind, count, bacteria, mobility)
    params, state = init(sc)
    n_bact = n_bact or len(state.swimmers.m) + len(state.free.m)
    advance(params, state, steps)  # compile or load, warm up
    calls = max(1, int(budget // (steps * n_bact)))  # a few ms per timed repeat at least (by default)
    best = float("inf")
    for _ in range(repeats):
        t = time.perf_counter()
        for _ in range(calls):
            advance(params, state, steps)
        best = min(best, (time.perf_counter() - t) / calls)
    return best / (steps * n_bact) * 1e9


def label(kind: str, count: int, bacteria: int) -> str:
    return f"{kind} {count}" + (f"x{bacteria}" if kind in ("swarm", "single") else "")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("kind", nargs="?", choices=["swarm", "free", "single", "motion"])
    ap.add_argument("count", type=int, nargs="?", default=1000, help="beads (swarm, single, motion) or cells (free)")
    ap.add_argument("bacteria", type=int, nargs="?", default=5, help="bacteria per bead (swarm, single)")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--suite", action="store_true", help="all cases, on 1 and 2 threads")
    ap.add_argument("--cluster", action="store_true", help="the cluster mobility against the sphere's, 1 thread")
    ap.add_argument("--quick", action="store_true", help="with --suite: smaller populations")
    ap.add_argument(
        "--smoke", action="store_true", help="one short repeat per timing; with --suite: tiny populations (seconds)"
    )
    args = ap.parse_args()
    timing = {"repeats": 1, "budget": 2e4} if args.smoke else {}
    if args.cluster:
        for kind, count, bacteria in CLUSTER:  # alternated: sphere, cluster, sphere, cluster
            runs = {m: [] for m in ("sphere", "cluster")}
            for _ in range(2):
                for m in runs:
                    runs[m].append(time_case(kind, count, bacteria, 1, mobility=m, **timing))
            sphere, cluster = min(runs["sphere"]), min(runs["cluster"])
            print(
                f"{label(kind, count, bacteria):16s} sphere {sphere:8.1f} ns  cluster {cluster:8.1f} ns  "
                f"ratio {cluster / sphere:.2f}",
                flush=True,
            )
        return
    if not args.suite:
        if args.kind is None:
            ap.error("a kind, or --suite")
        ns = time_case(args.kind, args.count, args.bacteria, args.threads, **timing)
        print(
            f"{label(args.kind, args.count, args.bacteria)}, {args.threads} thread(s): "
            f"{ns:.1f} ns per bacterium-step, {1e9 / ns:.3e} bacterium-steps/s"
        )
        return
    for kind, count, bacteria in SMOKE if args.smoke else QUICK if args.quick else SUITE:
        one, two = (time_case(kind, count, bacteria, t, **timing) for t in (1, 2))
        print(
            f"{label(kind, count, bacteria):16s} 1 thread {one:8.1f} ns  2 threads {two:8.1f} ns  "
            f"scaling {one / two:.2f}",
            flush=True,
        )


if __name__ == "__main__":
    main()
