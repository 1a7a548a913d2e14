"""Before/after benchmark of two revisions: ``bench_step.py --suite --quick`` on each in turn.

    python benchmarks/alternate.py BEFORE AFTER [--rounds 20]     # e.g. 705214f HEAD
    python benchmarks/alternate.py HEAD .                         # this checkout's edits against HEAD
    python benchmarks/alternate.py . . --rounds 1 --smoke         # bench_step's tiny suite: the plumbing only

Each revision is checked out in a temporary git worktree (removed at the end) and run with its
own ``src`` first on the path (``.`` is this checkout as it stands, uncommitted edits included:
no worktree, and its kernels already compiled); the two alternate, round after round, so that a change in the
machine's load falls on both. Prints, per case and thread count, the best of the rounds (ns per
bacterium-step) and the ratio after / before (docs/performance.md, "Options composed into the
kernels"). Run it on a quiet machine: on a shared one single cases move by 20 % either way.
"""

from __future__ import annotations

import argparse
import collections
import os
import re
import signal
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LINE = re.compile(r"(.+?)\s+1 thread\s+([\d.]+) ns\s+2 threads\s+([\d.]+) ns")


def run_suite(tree: Path, size: str = "--quick") -> dict:
    """{(case, threads): ns per bacterium-step} of one ``--suite --quick`` (or ``size``) run of ``tree``."""
    env = dict(os.environ, PYTHONPATH=str(tree / "src"))
    out = subprocess.run(
        [sys.executable, str(tree / "benchmarks" / "bench_step.py"), "--suite", size],
        env=env,
        cwd=tree,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    found = {}
    for m in map(LINE.match, out.splitlines()):
        if m:
            found[(m[1].strip(), 1)], found[(m[1].strip(), 2)] = float(m[2]), float(m[3])
    return found


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("before", help="a revision, or . for this checkout as it stands")
    ap.add_argument("after", help="a revision, or . for this checkout as it stands")
    ap.add_argument("--rounds", type=int, default=20)
    ap.add_argument(
        "--smoke", action="store_true", help="bench_step.py --suite --smoke (tiny cases; revisions that have it)"
    )
    args = ap.parse_args()
    size = "--smoke" if args.smoke else "--quick"
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))  # a kill still removes the worktrees
    best = collections.defaultdict(lambda: float("inf"))
    with tempfile.TemporaryDirectory() as tmp:
        trees, added = {}, []
        try:
            for name in ("before", "after"):
                if getattr(args, name) == ".":
                    trees[name] = ROOT
                    continue
                tree = Path(tmp) / name
                add = ["git", "-C", str(ROOT), "worktree", "add", "--detach", str(tree), getattr(args, name)]
                done = subprocess.run(add, capture_output=True, text=True)
                if done.returncode:
                    sys.exit(f"{name} = {getattr(args, name)!r}: not a revision here ({done.stderr.strip()})")
                trees[name] = tree
                added.append(tree)
            for r in range(args.rounds):
                for name, tree in trees.items():
                    for key, ns in run_suite(tree, size).items():
                        best[(name, *key)] = min(best[(name, *key)], ns)
                print(f"round {r + 1} of {args.rounds}", file=sys.stderr, flush=True)
        finally:
            for tree in added:
                subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(tree)], check=False)
    cases = dict.fromkeys(case for (_, case, _) in best)
    print(f"| case | 1 thread {args.before} / {args.after} | 2 threads {args.before} / {args.after} |")
    print("|---|---|---|")
    for case in cases:
        pairs = [(best["before", case, t], best["after", case, t]) for t in (1, 2)]
        cells = [f"{x:.1f} / {y:.1f} ({y / x:.2f})" for x, y in pairs]
        print(f"| {case} | {cells[0]} | {cells[1]} |")


if __name__ == "__main__":
    main()
