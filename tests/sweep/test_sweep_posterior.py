"""Sweeps over a calibration's posterior (issue 25): the same draws and seeds at every design point,
replicates at the posterior median, bands, paired differences, resume, Dask and the errors.

The cases are built so that what each test checks must hold: with the translational drag factor
f as an axis, every translation of a run is divided by f at the same seed and parameters (the
reproduce tests show it exactly for fig3), so the mean speed at f = 1.5 is exactly the one at
f = 1 over 1.5, draw by draw."""

from __future__ import annotations

import copy
import json
import math

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner
from scipy import stats
from sweep_helpers import CountingSimulator, InterruptingSimulator

from microswim.config import point_scenario
from microswim.posterior import (
    DEFAULT_DRAWS,
    PosteriorError,
    band,
    design_points,
    draws_matrix,
    noise_split,
    paired_difference,
    posterior_from_arrays,
    predictive_summary,
    select_point,
)
from microswim.runner import simulate
from microswim.sweep import SweepError, run_sweep, sweep_from_dict
from microswim.sweep.cli import sweep as sweep_cli
from microswim.sweep.observables import compute_observables
from microswim.sweep.posterior import posterior_sweep
from microswim.sweep.spec import with_overrides

#: 3 beads of 3 um with 5 bacteria in open fluid, 3 s at dt 0.01 (about 0.1 s a run)
OPEN = {
    "name": "tiny_open",
    "simulation": {"duration": 3.0, "dt": 0.01, "record_interval": 0.1, "record": ["position"]},
    "microswimmers": [{"count": 3, "radius": 1.5, "bacteria": 5}],
}
SPEED = "speed_mean_um_s"
FORCE = "microswimmers.0.propulsion.run_force"
DRAG = "microswimmers.0.drag_factor_translation"


def sweep_dict(axis=DRAG, values=(1.0, 1.5), replicates=2, seed=5):
    return {
        "name": "posterior_sweep",
        "base": copy.deepcopy(OPEN),
        "seed": seed,
        "replicates": replicates,
        "observables": [SPEED],
        "axes": {axis: list(values)},
    }


def spread_posterior(path=FORCE, lo=0.15, hi=0.45, n=30):
    """n particles evenly over [lo, hi] with equal weights."""
    return posterior_from_arrays([path], np.linspace(lo, hi, n)[:, None], np.ones(n), "spread")


def run(sw, tmp_path, name="out", **kw):
    return run_sweep(sw, tmp_path / name, workers=0, progress=False, **kw)


# ------------------------------------------------------------------------------ item 3: the four cases
def test_a_concentrated_posterior_is_the_point_itself(tmp_path):
    """All particles at theta: each draw's run is the scenario --set theta gives at that draw's seed
    (the same identity, so the same numbers bit for bit), and the mean over draws agrees with
    replicates of --set theta on their own seeds to the noise of the seeds."""
    theta = {FORCE: 0.25, "microswimmers.0.drag_factor_rotation": 2.0}
    post = posterior_from_arrays(list(theta), np.tile(list(theta.values()), (3, 1)), [1, 2, 3], "one point")
    d = sweep_dict(axis="microswimmers.0.radius", values=(1.0, 1.5), replicates=1)
    sw = posterior_sweep(d, post, 10, allow_repeats=True)
    assert sw.posterior["n_distinct"] == 1 and "--allow-repeats" in sw.posterior["warning"]
    res = run(sw, tmp_path)
    plain = sweep_from_dict(with_overrides(d, set_base=theta, replicates=10))
    for p in sw.points:  # the --set theta scenario of the point, at the draw's seed: the same, seed included
        assert point_scenario(plain.base.to_dict(), p.params, p.seed, "").identity() == p.identity
    # one of them simulated again on its own (the --set theta scenario at that seed): bit for bit
    p0 = sw.points[3]
    sc = point_scenario(plain.base.to_dict(), p0.params, p0.seed, "")
    alone = compute_observables(simulate(sc, threads=1), [SPEED])[0][SPEED]
    assert alone == res.table.loc[res.table["identity"] == p0.identity, SPEED].item()
    # to the noise of the seeds: |mean_posterior - mean_plain| <= 4 s.e. of the difference
    ref = run(plain, tmp_path, "plain").table
    for i in (0, 1):
        a = res.table[(res.table["point"] == i) & (res.table["kind"] == "draw")][SPEED].to_numpy()
        b = ref[ref["microswimmers.0.radius"] == [1.0, 1.5][i]][SPEED].to_numpy()
        se = math.sqrt(a.var(ddof=1) / len(a) + b.var(ddof=1) / len(b))
        assert abs(a.mean() - b.mean()) <= 4 * se, (i, a.mean(), b.mean(), se)


def test_two_separated_modes_give_a_band_that_covers_both(tmp_path):
    """Half the weight near f = 1, half near f = 3 (speeds a factor ~3 apart): the 90% band over
    draws reaches from the slow mode's runs to the fast mode's, at every design point."""
    f = np.r_[np.linspace(1.0, 1.05, 20), np.linspace(3.0, 3.05, 20)]
    post = posterior_from_arrays([DRAG], f[:, None], np.ones(40), "two modes")
    sw = posterior_sweep(sweep_dict(axis="microswimmers.0.radius", values=(1.0, 1.5)), post, 24)
    res = run(sw, tmp_path)
    draws = res.table[res.table["kind"] == "draw"]
    fast = draws[DRAG] < 2
    # both modes drawn (each at least twice: P(fewer) = 2 * 25 / 2**24 < 1e-5 with equal weights)
    assert fast.groupby(draws["point"]).sum().min() >= 2 and (~fast).groupby(draws["point"]).sum().min() >= 2
    summary = predictive_summary(res.table, ["microswimmers.0.radius"], [SPEED])
    for i, r in summary.iterrows():
        here = draws["point"] == r["point"]
        slow_med, fast_med = draws[here & ~fast][SPEED].median(), draws[here & fast][SPEED].median()
        assert fast_med > 2 * slow_med  # well separated
        assert r["q05"] <= slow_med and r["q95"] >= fast_med, r.to_dict()


def test_paired_differences_spread_less_than_unpaired_ones(tmp_path):
    """Axis f = 1 and 1.5 over a posterior in run force: at the same draw and seed y_B = y_A / 1.5
    exactly, so Cov(y_A, y_B) > 0 and Var(A - B) = Var(A) / 9 < Var(A) + Var(B) = Var(A) (1 + 1/2.25).
    The same difference from an unpaired design (B from a second sweep, other draws and seeds)
    spreads more, as the formula's sd_unpaired says."""
    post = spread_posterior()
    res = run(posterior_sweep(sweep_dict(), post, 12), tmp_path)
    m = draws_matrix(res.table, SPEED)
    np.testing.assert_allclose(m[1].to_numpy(), m[0].to_numpy() / 1.5, rtol=1e-9)
    pd_ = paired_difference(res.table, 0, 1, SPEED)
    d = (m[0] - m[1]).to_numpy()
    assert pd_["n"] == 12 and pd_["mean"] == pytest.approx(d.mean()) and pd_["p_a_gt_b"] == 1.0
    assert pd_["sd_paired"] == pytest.approx(np.std(m[0].to_numpy(), ddof=1) / 3, rel=1e-9)
    assert pd_["sd_paired"] < pd_["sd_unpaired"] / 2
    other = run(posterior_sweep(sweep_dict(seed=99), post, 12), tmp_path, "other")
    unpaired = m[0].to_numpy() - draws_matrix(other.table, SPEED)[1].to_numpy()
    assert np.std(d, ddof=1) < np.std(unpaired, ddof=1)


def test_draws_are_taken_by_weight(tmp_path):
    """Particles of weight 0 are never drawn; the draws' particles and seeds are in the plan."""
    post = posterior_from_arrays([FORCE], [[0.1], [0.2], [0.3], [0.4]], [0, 1, 0, 1], "w")
    sw = posterior_sweep(sweep_dict(), post, 2)
    assert set(sw.posterior["particles"]) <= {1, 3}
    big = posterior_sweep(sweep_dict(), post, 400, allow_repeats=True)
    k = np.array(big.posterior["particles"])
    assert set(k) == {1, 3} and abs(np.mean(k == 1) - 0.5) < 4 * math.sqrt(0.25 / 400)
    vals = {p.sample["values"][FORCE] for p in big.points if p.sample["kind"] == "draw"}
    assert vals == {0.2, 0.4}


# ------------------------------------------------------------------------------ item 2: noise and parameters
def test_noise_is_set_apart_from_the_parameters(tmp_path):
    """A point posterior: the spread over draws is noise alone, so sd^2 / sd_noise^2 lies within the
    F(D - 1, R - 1) distribution's 99.8% range. A wide posterior in drag, f over [1, 8]: the speed
    goes like 1/f, an s.d. over draws of about a quarter of the speed at f = 1, against a noise
    (3 beads: about 25% of the speed, measured) at the median f = 4.5 of 0.25 / 4.5 of it: the
    parameters dominate by far."""
    point = posterior_from_arrays([FORCE], [[0.3]] * 2, [1, 1], "point")
    res = run(posterior_sweep(sweep_dict(replicates=8), point, 16, allow_repeats=True), tmp_path)
    s = predictive_summary(res.table, [DRAG], [SPEED])
    lo, hi = stats.f.ppf([0.001, 0.999], 15, 7)
    for _, r in s.iterrows():
        assert r["n"] == 16 and r["n_median"] == 8
        assert lo <= (r["sd"] / r["sd_noise"]) ** 2 <= hi, r.to_dict()
    wide = posterior_from_arrays([DRAG], np.linspace(1, 8, 20)[:, None], np.ones(20), "wide")
    res = run(posterior_sweep(sweep_dict(axis="microswimmers.0.radius", replicates=8), wide, 16), tmp_path, "w")
    s = predictive_summary(res.table, ["microswimmers.0.radius"], [SPEED])
    assert (s["noise_share"] < 0.5).all() and (s["sd_param"] > s["sd_noise"]).all(), s.to_dict("records")


def test_noise_split_and_band_by_hand():
    assert noise_split(5.0, 3.0) == (4.0, pytest.approx(0.36))
    assert noise_split(2.0, 3.0) == (0.0, 1.0)  # more noise than spread: the parameters add nothing seen
    assert all(math.isnan(x) for x in noise_split(2.0, math.nan))
    b = band([1.0, 2.0, 3.0, 4.0, math.nan])
    assert b["n"] == 4 and b["mean"] == 2.5 and b["median"] == 2.5
    assert b["q05"] == pytest.approx(1.15) and b["q95"] == pytest.approx(3.85)
    assert band([])["n"] == 0 and math.isnan(band([1.0])["sd"])


# ------------------------------------------------------------------------------ resumable, Dask, more draws
def test_interrupted_resumed_and_extended(tmp_path):
    """Ctrl-C keeps the finished runs; the same command computes only the rest; more draws
    compute only the new ones (the first draws of a seed do not depend on how many)."""
    post = spread_posterior()
    sw = posterior_sweep(sweep_dict(replicates=1), post, 4)
    with pytest.raises(KeyboardInterrupt):
        run(sw, tmp_path, simulator=InterruptingSimulator(3))
    log = tmp_path / "seeds.log"
    r = run(sw, tmp_path, simulator=CountingSimulator(log))
    assert (r.computed, r.skipped) == (len(sw.points) - 3, 3)
    more = posterior_sweep(sweep_dict(replicates=1), post, 6)
    assert more.posterior["particles"][:4] == sw.posterior["particles"]
    r = run(more, tmp_path, simulator=CountingSimulator(log))
    assert r.computed == 2 * 2 and set(r.table["status"]) == {"ok"}
    assert (tmp_path / "out" / "POSTERIOR.md").exists() and (tmp_path / "out" / "pairs.csv").exists()


def test_posterior_sweep_on_dask(tmp_path):
    from distributed import LocalCluster

    sw = posterior_sweep(sweep_dict(replicates=1), spread_posterior(), 3)
    local = run(sw, tmp_path, "local")
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=":0") as cluster:
        dask = run_sweep(sw, tmp_path / "dask", scheduler=cluster.scheduler_address, progress=False)
    pd.testing.assert_frame_equal(dask.table, local.table)


# ------------------------------------------------------------------------------ item 5: bad input
def test_posterior_paths_must_exist_in_the_base():
    for path, why in [
        ("microswimmers.0.propulsion.run_forc", "has no field 'run_forc' (its fields: run_force"),
        ("microswimmers.1.radius", "has 1 group(s) in the base scenario; index 1 is out of range"),
        ("environment.ligand.gradient", "has no field 'gradient'"),
    ]:
        post = posterior_from_arrays([path], [[0.3]], [1], "bad")
        with pytest.raises(SweepError, match="not a field of the base scenario") as e:
            posterior_sweep(sweep_dict(), post, 1)
        assert path in str(e.value) and why in str(e.value)
    with pytest.raises(SweepError, match="set the same field"):
        posterior_sweep(sweep_dict(), posterior_from_arrays([DRAG], [[2.0]], [1]), 1)
    with pytest.raises(SweepError, match="posterior parameter 'microswimmers.0.propulsion.run_force' = -1.0"):
        posterior_sweep(sweep_dict(), posterior_from_arrays([FORCE], [[-1.0]], [1]), 1)
    with pytest.raises(PosteriorError, match="--allow-repeats"):
        posterior_sweep(sweep_dict(), posterior_from_arrays([FORCE], [[0.2], [0.2], [0.3]], [1, 1, 1]), 3)


def _files(tmp_path, post=None):
    from microswim.base.toml import dumps_toml

    d = sweep_dict(replicates=1)
    spec = tmp_path / "s.toml"
    spec.write_text(
        dumps_toml({k: v for k, v in d.items() if k not in ("base", "axes")})
        + "\n[axes]\n"
        + "".join(f'"{k}" = {json.dumps(v)}\n' for k, v in d["axes"].items())
        + dumps_toml({"base": d["base"]})
    )
    post = post or spread_posterior(n=5)
    pq = tmp_path / "posterior.parquet"
    pd.DataFrame({**{p: post.values[:, j] for j, p in enumerate(post.names)}, "weight": post.weights}).to_parquet(pq)
    return spec, pq


def test_cli_refuses_bad_input_before_anything_runs(tmp_path):
    spec, pq = _files(tmp_path)
    cli = CliRunner()

    def call(*args):
        r = cli.invoke(sweep_cli, [str(spec), "-o", str(tmp_path / "o"), "--workers", "0", "--no-progress", *args])
        assert r.exit_code == 2 and "Traceback" not in r.output, r.output
        assert not (tmp_path / "o").exists()
        return r.output

    (tmp_path / "empty").mkdir()
    assert "holds no finished calibration" in call("--posterior", str(tmp_path / "empty"))
    assert "no such folder or file" in call("--posterior", str(tmp_path / "nowhere"))
    assert "more than the 5 distinct particle(s)" in call("--posterior", str(pq), "--draws", "6")
    assert "go with --posterior" in call("--draws", "3")
    out = call("--posterior", str(pq), "--draws", "2", "--compare", "drag_factor_translation=2", "point=0")
    assert "matches 0 design points" in out and "point=1: drag_factor_translation = 1.5" in out
    (tmp_path / "b").mkdir()
    _, bad = _files(tmp_path / "b", posterior_from_arrays(["microswimmers.0.radiuss"], [[1.0]], [1]))
    assert "'microswimmers.0.radiuss' is not a field" in call("--posterior", str(bad), "--draws", "1")


def test_cli_posterior_run_compare_and_plot(tmp_path):
    spec, pq = _files(tmp_path)
    cli = CliRunner()
    out = tmp_path / "o"
    r = cli.invoke(
        sweep_cli,
        [str(spec), "-o", str(out), "--workers", "0", "--no-progress", "--posterior", str(pq), "--draws", "5",
         "--allow-repeats", "--compare", "drag_factor_translation=1", "microswimmers.0.drag_factor_translation=1.5"],
    )  # fmt: skip
    assert r.exit_code == 0, r.output
    assert "2 points x (5 posterior draws + 1 runs at the posterior median)" in r.output
    assert "P(A > B)" in r.output and "| 1 +- 0 |" in r.output  # A = B * 1.5 at every draw
    for name in ("predictive.csv", "predictive.parquet", "pairs.csv", "POSTERIOR.md", "compare.md"):
        assert (out / name).stat().st_size > 100, name
    pred = pd.read_csv(out / "predictive.csv")
    assert list(pred["n"]) == [5, 5] and set(pred["observable"]) == {SPEED}
    text = (out / "POSTERIOR.md").read_text()
    assert "5 draws by weight (seed 5)" in text and "Paired differences of speed_mean_um_s" in text
    r = cli.invoke(sweep_cli, ["plot", str(out)])
    assert r.exit_code == 0 and "speed_mean_um_s__vs__microswimmers_0_drag_factor_translation.png" in r.output
    r = cli.invoke(sweep_cli, ["compare", str(out), "point=1", "point=0"])
    assert r.exit_code == 0 and "| 0 +- 0 |" in r.output
    r = cli.invoke(sweep_cli, ["compare", str(out), "point=1", "drag_factor_translation=1.5"])
    assert r.exit_code == 2 and "both name design point 1" in r.output
    assert f"(default {DEFAULT_DRAWS})" in cli.invoke(sweep_cli, ["run", "--help"]).output


def test_select_point_names():
    pts = pd.DataFrame(
        {"microswimmers.0.radius": [1.0, 1.0, 2.5], "environment.ligand.gradient": [0.1, 1.0, 0.1]}, index=[0, 1, 2]
    )
    assert select_point(pts, "radius=2.5") == 2
    assert select_point(pts, "radius=1,gradient=1.0") == 1
    assert select_point(pts, "microswimmers.0.radius=1.0, environment.ligand.gradient=0.1") == 0
    assert select_point(pts, "point=1") == 1
    with pytest.raises(PosteriorError, match="matches 2 design points"):
        select_point(pts, "radius=1")
    with pytest.raises(PosteriorError, match="matches no axis"):
        select_point(pts, "count=3")
    with pytest.raises(PosteriorError, match="no point 7"):
        select_point(pts, "point=7")
    table = pd.DataFrame({"point": [0, 0, 1], "microswimmers.0.radius": [1.0, 1.0, 2.0]})
    assert design_points(table, ["microswimmers.0.radius"]).to_dict("index") == {
        0: {"microswimmers.0.radius": 1.0},
        1: {"microswimmers.0.radius": 2.0},
    }
