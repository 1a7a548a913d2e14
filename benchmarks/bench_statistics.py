"""Track statistics on a simulated motion-study track set: the helix segmentation, helix fits
and reorientation angles, compiled (``engine="numba"``, the default) against the NumPy/SciPy
reference (``engine="numpy"``), alone and inside ``analyze``. Prints a table: tracks per second
and ms per track, best of ``--repeats`` (CPU time of this process, one thread), after a
warm-up call (numba compiles once and caches on disk).

    python benchmarks/bench_statistics.py            # examples/motion_study_fig3.toml: 90 tracks of 15 s
    python benchmarks/bench_statistics.py --quick    # 20 tracks of 5 s, the reference once

``analyze`` has no ``engine`` switch of its own: the benchmark runs it with ``segment_canonical``
(its helix and tumbles measures' segmentation) bound to the engine of the row (patched in
``microswim.analysis.measures`` for that call only).
It also checks that both give the same segments and events.
"""

from __future__ import annotations

import argparse
import functools
import platform
import time
from unittest import mock


def cpu_name() -> str:
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def best_of(fn, repeats):
    best, out = float("inf"), None
    for _ in range(repeats):
        t0 = time.process_time()
        out = fn()
        best = min(best, time.process_time() - t0)
    return best, out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="20 tracks of 5 s; the reference timed once")
    ap.add_argument("--repeats", type=int, default=5, help="repeats of the fast path (best is shown)")
    ap.add_argument("--scenario", default="examples/motion_study_fig3.toml")
    args = ap.parse_args()
    import numba
    import numpy as np

    numba.set_num_threads(1)
    from microswim.analysis import analyze, measures
    from microswim.analysis.helix import segment_canonical, segment_tracks
    from microswim.analysis.reorientation import angles_between_segments
    from microswim.config import load_scenario
    from microswim.io import tracks_table
    from microswim.runner import simulate

    sc = load_scenario(args.scenario)
    if args.quick:
        sim = sc.simulation.model_copy(update={"duration": 5.0})
        ms = sc.microswimmers[0].model_copy(update={"count": 20})
        sc = sc.model_copy(update={"simulation": sim, "microswimmers": (ms,)})
    t0 = time.perf_counter()
    tracks = tracks_table(simulate(sc))
    t_sim = time.perf_counter() - t0
    n = int(tracks["particle"].nunique())
    duration = float(tracks.groupby("particle")["t"].agg(np.ptp).mean())

    def seg(engine):
        segs, ev = segment_tracks(tracks, engine=engine)
        return segs, ev, angles_between_segments(segs, ev)

    def full(engine):
        with mock.patch.object(measures, "segment_canonical", functools.partial(segment_canonical, engine=engine)):
            return analyze(tracks, what="msd,speed,helix,tumbles", plots_on=False)

    seg("numba")  # compile or load the kernels
    ref_repeats = 1
    rows = []
    t_ref, (rs, re, ra) = best_of(lambda: seg("numpy"), ref_repeats)
    t_fast, (fs, fe, fa) = best_of(lambda: seg("numba"), args.repeats)
    rows.append(("segment_tracks + angles", t_ref, t_fast))
    a_ref, res_ref = best_of(lambda: full("numpy"), ref_repeats)
    a_fast, res_fast = best_of(lambda: full("numba"), args.repeats)
    rows.append(("analyze(msd,speed,helix,tumbles)", a_ref, a_fast))

    keys = ["particle", "piece", "segment", "n_points", "t_start_s", "t_end_s"]
    same = fs[keys].equals(rs[keys]) and fe.drop(columns="score_deg").equals(re.drop(columns="score_deg"))
    rel = np.abs(fs["radius_um"].to_numpy() - rs["radius_um"].to_numpy()) / rs["radius_um"].to_numpy()
    wp = ((rs["turns"] >= 1) & (rs["radius_um"] > rs["rms_um"])).to_numpy()

    print(
        f"# bench_statistics: {cpu_name()}, one thread; numba {numba.__version__}, Python {platform.python_version()}"
    )
    print(
        f"# {args.scenario}{' (--quick)' if args.quick else ''}: {n} tracks of {duration:.1f} s, "
        f"{len(tracks)} frames, {len(rs)} helical segments, {len(re)} events "
        f"(simulated in {t_sim:.2f} s wall)"
    )
    print(f"# CPU time, best of {args.repeats} (fast) / {ref_repeats} (reference)")
    print(f"{'':34s} {'reference':>22s}   {'fast':>22s}   {'speed-up':>8s}")
    print(f"{'':34s} {'tracks/s':>10s} {'ms/track':>11s}   {'tracks/s':>10s} {'ms/track':>11s}")
    for name, tr, tf in rows:
        print(f"{name:34s} {n / tr:10.1f} {1e3 * tr / n:11.2f}   {n / tf:10.1f} {1e3 * tf / n:11.3f}   {tr / tf:7.0f}x")
    dang = np.abs(fa["angle_deg"].to_numpy() - ra["angle_deg"].to_numpy())
    dang = dang[np.isfinite(dang)]
    print(
        f"# reorientation angles: |fast - reference| median {np.median(dang):.1e} deg, "
        f"{np.mean(dang <= 1e-3):.3f} within 1e-3 deg, {int(np.sum(dang > 1))} of {len(dang)} "
        f"differ by more than 1 deg (next to segments of less than a turn)"
    )
    print(
        f"# same segments and events: {same}; radius within 1e-6 of the reference: "
        f"{np.mean(rel[wp] <= 1e-6):.3f} of {wp.sum()} well-posed segments (a turn or more, "
        f"radius > rms), {np.mean(rel <= 1e-6):.3f} of all; headline numbers: helix radius "
        f"{res_fast['helix_radius_um']:.6g} vs {res_ref['helix_radius_um']:.6g} um, angle mode "
        f"{res_fast['angle_mode_deg']:.6g} vs {res_ref['angle_mode_deg']:.6g} deg"
    )


if __name__ == "__main__":
    main()
