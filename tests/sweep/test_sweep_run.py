"""Running sweeps: point files, resume, failures, the results table, Dask, plots, the CLI."""

import json

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner
from sweep_helpers import (
    BASE,
    OBS,
    CountingSimulator,
    FailingSimulator,
    InterruptingSimulator,
    interrupted_simulator,
    sweep_dict,
)

from microswim.sweep import SweepError, run_point, run_sweep, sweep_from_dict
from microswim.sweep.cli import sweep as sweep_cli
from microswim.sweep.plots import plot_sweep


@pytest.fixture(scope="module")
def done(tmp_path_factory):
    """A finished 2 x 2 x 2-replicate sweep, run in this process."""
    out = tmp_path_factory.mktemp("sweep")
    sw = sweep_from_dict(sweep_dict())
    return sw, out, run_sweep(sw, out, workers=0, progress=False)


def test_results_table_columns_and_files(done):
    sw, out, res = done
    assert (res.computed, res.skipped, res.failed) == (8, 0, 0)
    df = pd.read_parquet(out / "results.parquet")
    assert list(df.columns) == [
        "microswimmers.0.radius",
        "environment.ligand.gradient",
        "replicate",
        "seed",
        "status",
        *OBS,
        "error",
        "identity",
    ]
    assert len(df) == 8 and set(df["status"]) == {"ok"}
    assert sorted(set(df["microswimmers.0.radius"])) == [1.0, 1.5]
    assert df["environment.ligand.gradient"].tolist()[:4] == pytest.approx([0.01, 0.01, 1.0, 1.0])
    assert df["seed"].tolist() == [p.seed for p in sw.points]
    assert df["speed_mean_um_s"].between(0.5, 60).all()  # 5 bacteria push a 3 um bead at ~ um/s
    csv = pd.read_csv(out / "results.csv")
    assert csv["seed"].tolist() == df["seed"].tolist() and list(csv.columns) == list(df.columns)
    files = sorted((out / "points").glob("*.json"))
    assert len(files) == 8 and {f.stem for f in files} == set(df["identity"])
    rec = json.loads(files[0].read_text())
    for key in ("params", "replicate", "seed", "status", "observables", "error", "scenario", "identity"):
        assert key in rec
    assert rec["scenario"]["simulation"]["seed"] == rec["seed"]
    plan = json.loads((out / "sweep.json").read_text())
    assert [p["seed"] for p in plan["points"]] == df["seed"].tolist()


def test_point_observables_come_from_the_analysis(done):
    from microswim.analysis import analyze
    from microswim.config import scenario_from_dict
    from microswim.runner import simulate

    sw, out, res = done
    row = res.table.iloc[3]
    rec = json.loads((out / "points" / f"{row['identity']}.json").read_text())
    ds = simulate(scenario_from_dict(rec["scenario"]), threads=1)
    ref = analyze(ds, what=["cmc", "speed"], plots_on=False)
    assert row["speed_mean_um_s"] == pytest.approx(ref["speed_mean_um_s"], rel=1e-12)
    assert row["drift_um_s"] == pytest.approx(ref["drift_um_s"], rel=1e-12, nan_ok=True)
    # and the CMC's own definition, on the final frame: mean over agents of (x - x0) / w in [-0.5, 0.5]
    x = ds["position"].values[-1, :, 0]
    assert -0.5 <= np.mean((x - 30.0) / 60.0) <= 0.5


def test_resume_computes_only_missing(done, tmp_path):
    sw, out, res = done
    work = tmp_path / "w"
    import shutil

    shutil.copytree(out, work)
    victim = work / "points" / f"{sw.points[5].identity}.json"
    victim.unlink()
    kept = {f: f.stat().st_mtime_ns for f in (work / "points").glob("*.json")}
    log = tmp_path / "calls.log"
    again = run_sweep(sw, work, workers=0, progress=False, simulator=CountingSimulator(log))
    assert (again.computed, again.skipped) == (1, 7)
    assert log.read_text().split() == [str(sw.points[5].seed)]
    assert victim.exists() and all(f.stat().st_mtime_ns == t for f, t in kept.items())
    pd.testing.assert_frame_equal(again.table, res.table)  # same seed -> same numbers
    # a new observable makes every point due again
    more = sweep_from_dict(sweep_dict(observables=[*OBS, "tau_R_s"]))
    log.unlink()
    assert run_sweep(more, work, workers=0, progress=False, simulator=CountingSimulator(log)).computed == 8


def test_failed_point_recorded_and_sweep_goes_on(tmp_path):
    # in spawned worker processes: the simulator and the points travel by pickle
    sw = sweep_from_dict(sweep_dict(replicates=1))
    res = run_sweep(sw, tmp_path, workers=2, progress=False, simulator=FailingSimulator(1.0))
    t = res.table
    bad = t["microswimmers.0.radius"] == 1.0
    assert res.failed == 2 and (t.loc[bad, "status"] == "failed").all() and (t.loc[~bad, "status"] == "ok").all()
    assert t.loc[bad, "error"].str.contains("FloatingPointError: engine blew up at radius 1.0 um").all()
    assert t.loc[bad, OBS].isna().all().all() and t.loc[~bad, "speed_mean_um_s"].notna().all()
    rec = json.loads((tmp_path / "points" / f"{t.loc[bad, 'identity'].iloc[0]}.json").read_text())
    assert rec["status"] == "failed" and "engine blew up" in rec["error"]
    # failed points are done unless retried
    assert run_sweep(sw, tmp_path, workers=0, progress=False).computed == 0
    retry = run_sweep(sw, tmp_path, workers=0, progress=False, retry_failed=True)
    assert retry.computed == 2 and retry.failed == 0


def test_interrupt_keeps_finished_points(done, tmp_path):
    sw, out, res = done
    with pytest.raises(KeyboardInterrupt):
        run_sweep(sw, tmp_path, workers=0, progress=False, simulator=InterruptingSimulator(3))
    table = pd.read_parquet(tmp_path / "results.parquet")  # written on the way out
    assert table["status"].tolist() == ["ok"] * 3 + ["missing"] * 5
    assert len(list((tmp_path / "points").glob("*.json"))) == 3
    log = tmp_path / "calls.log"
    again = run_sweep(sw, tmp_path, workers=0, progress=False, simulator=CountingSimulator(log))
    assert (again.computed, again.skipped) == (5, 3) and len(log.read_text().split()) == 5
    pd.testing.assert_frame_equal(again.table, res.table)


def test_worker_interruption_travels_back_by_pickle(done, tmp_path):
    import pickle

    from microswim.sweep.runner import PointInterrupted, _task

    sw, out, res = done
    with pytest.raises(PointInterrupted) as e:
        run_point(_task(sw.points[0], OBS), interrupted_simulator)
    assert "interrupted at t = 1.5 s" in str(pickle.loads(pickle.dumps(e.value)))
    with pytest.raises(KeyboardInterrupt):  # the sweep stops; nothing is recorded for the run
        run_sweep(sw, tmp_path, workers=0, progress=False, simulator=interrupted_simulator)
    assert not list((tmp_path / "points").glob("*.json"))


def test_run_point_records_observable_errors():
    sw = sweep_from_dict(sweep_dict(observables=["cmc_steady", "reversal_bias"], replicates=1))
    p = sw.points[0]
    task = {
        "identity": p.identity,
        "index": 0,
        "params": p.params,
        "replicate": 0,
        "seed": p.seed,
        "observables": ["cmc_steady", "reversal_bias"],
        "scenario": p.scenario.to_dict(),
    }
    rec = run_point(task)
    assert rec["status"] == "ok" and set(rec["observables"]) == {"cmc_steady", "reversal_bias"}
    for name, value in rec["observables"].items():
        assert np.isfinite(value) or name in rec["observable_errors"]


def test_sweep_on_dask_local_cluster(done, tmp_path):
    from distributed import Client, LocalCluster

    sw, out, res = done
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=":0") as cluster:
        r1 = run_sweep(sw, tmp_path, scheduler=cluster.scheduler_address, progress=False)
        with Client(cluster) as client:
            (tmp_path / "points" / f"{sw.points[0].identity}.json").unlink()
            r2 = run_sweep(sw, tmp_path, scheduler=client, progress=False)
    assert (r1.computed, r2.computed, r2.skipped) == (8, 1, 7)
    # the same points (seeds) as the local run give the same table
    pd.testing.assert_frame_equal(r2.table, res.table)


def test_plot_writes_pngs(done, tmp_path):
    sw, out, res = done
    paths = plot_sweep(out, tmp_path / "plots")
    assert len(paths) == len(OBS) * 2
    assert {p.name for p in paths} >= {
        "cmc_steady__vs__environment_ligand_gradient.png",
        "speed_mean_um_s__vs__microswimmers_0_radius.png",
    }
    for p in paths:
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and p.stat().st_size > 5000
    with pytest.raises(SweepError, match="not a sweep directory"):
        plot_sweep(tmp_path / "empty")


def test_plot_axes_carry_the_units_of_their_fields(done):
    from microswim.base.paths import field_unit
    from microswim.sweep.plots import _axis_units, read_sweep_dir

    sw, out, _ = done
    plan, _ = read_sweep_dir(out)
    assert _axis_units(plan) == {"microswimmers.0.radius": "um", "environment.ligand.gradient": "mM/mm"}
    for path, unit in [
        ("simulation.dt", "s"),
        ("fluid.viscosity", "pN s / um^2"),
        ("microswimmers.0.propulsion.run_torque", "pN um"),
        ("microswimmers.0.count", None),
        ("microswimmers.0.brownian", None),
        ("microswimmers.3.radius", None),
    ]:
        assert field_unit(sw.base, path) == unit, path


def _write_sweep(path, radius=1.0):
    """A one-point sweep file over the tiny base (dotted axis keys quoted, as users write them)."""
    from microswim.base.toml import dumps_toml

    path.write_text(
        f"""name = "cli"\nreplicates = 1\nseed = 3\nobservables = {json.dumps(OBS)}
[axes]
"microswimmers[0].radius" = [{radius}]
"environment.ligand.gradient" = {{ start = 0.1, stop = 0.1, num = 1 }}
"""
        + dumps_toml({"base": BASE})
    )
    return path


def test_cli_run_shorthand_plot_and_errors(tmp_path):
    f = _write_sweep(tmp_path / "s.toml")
    runner = CliRunner()
    r = runner.invoke(sweep_cli, [str(f), "-o", str(tmp_path / "out"), "--workers", "0", "--no-progress"])
    assert r.exit_code == 0, r.output
    assert "computed 1, already done 0, failed 0" in r.output
    assert (tmp_path / "out" / "results.parquet").exists()
    r = runner.invoke(
        sweep_cli,
        [
            "run",
            str(f),
            "-o",
            str(tmp_path / "out"),
            "--workers",
            "0",
            "--no-progress",
            "--set",
            "simulation.duration=2.0",
        ],
    )
    assert r.exit_code == 0 and "computed 1, already done 0" in r.output  # a new base: new point
    r = runner.invoke(sweep_cli, ["plot", str(tmp_path / "out")])
    assert r.exit_code == 0 and r.output.count("wrote ") == 2 * len(OBS)
    bad = _write_sweep(tmp_path / "bad.toml", radius=-1.0)
    r = runner.invoke(sweep_cli, [str(bad), "-o", str(tmp_path / "o2"), "--workers", "0"])
    assert r.exit_code == 2 and "axis 'microswimmers.0.radius' = -1.0" in r.output
    assert "Traceback" not in r.output and not (tmp_path / "o2").exists()
    r = runner.invoke(sweep_cli, ["plot", str(tmp_path / "nothing")])
    assert r.exit_code == 2 and "not a sweep directory" in r.output
    assert runner.invoke(sweep_cli, ["--help"]).exit_code == 0
