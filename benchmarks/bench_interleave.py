"""A/B of LLVM's loop interleave count (microswim.numerics.codegen): kernel time per bacterium-step with the
vectoriser's own choice (MICROSWIM_VECTOR_INTERLEAVE=0) and with the counts given, alternating,
each setting compiled afresh in its own numba cache directory. Results are bit-identical
(tests/test_ext_default_unchanged.py runs with the default); only the time changes.

    python benchmarks/bench_interleave.py                 # counts 0 and 4, 1 thread, two rounds
    python benchmarks/bench_interleave.py --counts 0 2 4 8 --rounds 3 --threads 2
    python benchmarks/bench_interleave.py --smoke --counts 4 --rounds 1   # the plumbing only (seconds)

``--smoke`` runs tiny cases, each timed once, in the package's own numba cache instead of fresh ones:
nothing is compiled afresh, so every count runs the code already cached (its numbers mean nothing).
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
CASES = [["swarm", "1000", "36"], ["swarm", "100", "5"], ["free", "200000"]]
SMOKE = [["swarm", "20", "5"], ["free", "1000"]]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--counts", type=int, nargs="+", default=[0, 4])
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--smoke", action="store_true", help="tiny cases in the cache already there: the plumbing only")
    args = ap.parse_args()
    cases = SMOKE if args.smoke else CASES
    best: dict[tuple[str, int], float] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(args.rounds):
            for count in args.counts:
                env = {**os.environ, "MICROSWIM_VECTOR_INTERLEAVE": str(count)}
                if not args.smoke:
                    env["NUMBA_CACHE_DIR"] = str(Path(tmp) / f"il{count}")
                for case in cases:
                    out = subprocess.run(
                        [sys.executable, str(HERE / "bench_step.py"), *case, "--threads", str(args.threads)]
                        + ["--smoke"] * args.smoke,
                        env=env,
                        capture_output=True,
                        text=True,
                        check=True,
                    ).stdout
                    ns = float(re.search(r"([\d.]+) ns per bacterium-step", out).group(1))
                    key = (" ".join(case), count)
                    best[key] = min(best.get(key, float("inf")), ns)
    print(f"ns per bacterium-step, best of {args.rounds}, {args.threads} thread(s); interleave 0 = LLVM's choice")
    print(f"{'case':18s}" + "".join(f"{'il=' + str(c):>10s}" for c in args.counts) + "   speed-up of each over il=0")
    for case in cases:
        name = " ".join(case)
        row = [best[(name, c)] for c in args.counts]
        base = best.get((name, 0), row[0])
        print(f"{name:18s}" + "".join(f"{v:10.1f}" for v in row) + "   " + " ".join(f"{base / v:.2f}x" for v in row))


if __name__ == "__main__":
    main()
