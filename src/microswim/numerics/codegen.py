"""How LLVM compiles the kernels: the loop vectoriser's interleave count.

The kernels' vectorised passes (kernels.py) evaluate long dependent chains per cell: the
degree-13 polynomial of vecmath's exp, the log and sin/cos polynomials, SplitMix64. Left to
itself, LLVM's loop vectoriser runs one SIMD vector of cells per iteration (interleave count 1
on the CPUs measured here), and an iteration then waits on the latency of its own chain: on an
AMD Zen 1 core (256-bit ops split into two 128-bit halves, a 192-entry reorder buffer) the
out-of-order window holds little more than one iteration. Interleaving four independent vectors
per iteration lets their chains overlap. It changes no result: every cell's arithmetic is the
same operations in the same order (no floating-point reduction is vectorised without
reassociation, which the kernels never allow), so the numbers are bit-identical
(``tests/test_ext_default_unchanged.py``); only the schedule changes. Measured with
``benchmarks/bench_interleave.py`` (docs/performance.md).

LLVM takes the setting as a process-wide command-line option, read by every compilation after
it is set: numba code of the user's in the same process is compiled with it too (it is a
performance setting only). numba's on-disk cache keeps what was compiled: a changed setting
takes effect on a fresh compile (a new ``NUMBA_CACHE_DIR``, or a cleared
``__pycache__`` folders under ``src/microswim``).

Environment: ``MICROSWIM_VECTOR_INTERLEAVE`` = the count (default 4; 0 leaves LLVM's own choice).
"""

from __future__ import annotations

import os
import warnings

DEFAULT_INTERLEAVE = 4
ENV = "MICROSWIM_VECTOR_INTERLEAVE"


def interleave_count(environ=os.environ) -> int:
    """The interleave count asked for: ``MICROSWIM_VECTOR_INTERLEAVE`` if set, else 4; 0 = LLVM's choice.

    A value that is not a whole number from 0 to 16 is reported (a warning) and the default used."""
    raw = environ.get(ENV, "").strip()
    if not raw:
        return DEFAULT_INTERLEAVE
    try:
        count = int(raw)
    except ValueError:
        count = -1
    if not 0 <= count <= 16:
        warnings.warn(
            f"{ENV}={raw!r} is not a whole number from 0 (LLVM's choice) to 16 (vectors per loop iteration); "
            f"using {DEFAULT_INTERLEAVE}",
            RuntimeWarning,
            stacklevel=2,
        )
        return DEFAULT_INTERLEAVE
    return count


def _apply() -> int:
    count = interleave_count()
    if count:
        try:
            import llvmlite.binding as llvm

            # LLVM parses this like a command line; an option given twice in one process is refused
            # (the first value stays), so set it once per process, here, at import
            llvm.set_option("microswim", f"-force-vector-interleave={count}")
        except (ImportError, AttributeError) as err:  # a speed setting only: never a reason not to run
            warnings.warn(
                f"could not set LLVM's interleave count ({err}); the kernels run slower", RuntimeWarning, stacklevel=2
            )
            return 0
    return count


INTERLEAVE = _apply()
