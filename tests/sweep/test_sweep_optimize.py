"""Design optimisation: study files, a few trials, resuming from the study's own storage."""

import copy
import json

import optuna
import pandas as pd
import pytest
from click.testing import CliRunner
from sweep_helpers import BASE

from microswim.sweep import SweepError
from microswim.sweep.cli import optimize as optimize_cli
from microswim.sweep.optimize import run_study, study_from_dict, trial_seeds


def _base():
    # 6 s in a 60 um channel: every bead ends on an x wall, so the CMC reaches a steady state
    b = copy.deepcopy(BASE)
    b["simulation"]["duration"] = 6.0
    b["microswimmers"][0]["count"] = 4
    return b


def study_dict(**kw):
    d = {
        "name": "tiny_study",
        "base": _base(),
        "n_trials": 3,
        "seed": 5,
        "sampler": "random",
        "objective": "cmc_steady",
        "constraint": {"observable": "speed_mean_um_s", "min": 5.0},
        "params": {
            "microswimmers.0.radius": {"low": 0.75, "high": 2.0, "log": True},
            "microswimmers[0].bacteria": {"low": 2, "high": 8, "int": True},
            "environment.ligand.gradient": {"low": 0.01, "high": 1.0, "log": True},
        },
    }
    d.update(kw)
    return d


@pytest.mark.parametrize(
    "change, expected",
    [
        (
            {"params": {"microswimmers.0.radiuss": {"low": 1.0, "high": 2.0}}},
            ["parameter 'microswimmers.0.radiuss'", "unknown key"],
        ),
        (
            {"params": {"microswimmers.0.radius": {"low": 2.0, "high": 1.0}}},
            ['params."microswimmers.0.radius"', "high (1.0) must exceed low"],
        ),
        ({"params": {"microswimmers.0.radius": {"low": 1.0, "high": 40.0}}}, ["= 40.0", "does not fit in the box"]),
        (
            {"params": {"microswimmers.0.radius": {"low": 1.0, "hi": 2.0}}},
            ['params."microswimmers.0.radius".hi: unknown key', "allowed here: low, high, log, step, int, choices"],
        ),
        ({"objective": "cmc"}, ["unknown observable(s) ['cmc']"]),
        (
            {"constraint": {"observable": "speed_mean_um_s", "max": 3}},
            ["constraint.max: unknown key", "constraint.min: Field required"],
        ),
        ({"trials": 3}, ["trials: unknown key; allowed here:", "n_trials"]),
    ],
)
def test_bad_study_is_named(change, expected):
    with pytest.raises(SweepError) as e:
        study_from_dict(study_dict(**change), source="st.toml")
    for part in expected:
        assert part in str(e.value), str(e.value)


def test_optimize_runs_trials_and_resumes(tmp_path):
    st = study_from_dict(study_dict())
    r1 = run_study(st, tmp_path, workers=0, progress=False)
    assert (r1.evaluated, r1.total, len(r1.trials)) == (3, 3, 3)
    db = optuna.load_study(study_name="tiny_study", storage=f"sqlite:///{tmp_path / 'study.db'}")
    first = [(t.number, t.params, t.state.name) for t in db.trials]
    # seeds recorded per trial; runs recorded as point files
    assert [t.user_attrs["seeds"] for t in db.trials] == [trial_seeds(5, n, 1) for n in range(3)]
    assert len(list((tmp_path / "points").glob("*.json"))) == 3
    # resume: the same three trials are kept, two more are added
    r2 = run_study(st, tmp_path, workers=0, progress=False, n_trials=5)
    db = optuna.load_study(study_name="tiny_study", storage=f"sqlite:///{tmp_path / 'study.db'}")
    assert [(t.number, t.params, t.state.name) for t in db.trials][:3] == first
    assert (r2.evaluated, len(db.trials)) == (5, 5)
    assert len(list((tmp_path / "points").glob("*.json"))) == 5
    assert run_study(st, tmp_path, workers=0, progress=False, n_trials=5).evaluated == 5  # nothing to do
    assert len(optuna.load_study(study_name="tiny_study", storage=f"sqlite:///{tmp_path / 'study.db'}").trials) == 5
    trials = pd.read_csv(tmp_path / "trials.csv")
    assert list(trials.columns[:7]) == [
        "number",
        "state",
        "microswimmers.0.radius",
        "microswimmers.0.bacteria",
        "environment.ligand.gradient",
        "cmc_steady",
        "speed_mean_um_s",
    ]
    assert (trials["feasible"] == (trials["speed_mean_um_s"] >= 5.0)).all()
    assert trials["microswimmers.0.bacteria"].between(2, 8).all()
    best = json.loads((tmp_path / "best.json").read_text())
    ok = trials[(trials["state"] == "COMPLETE") & trials["feasible"]]
    assert len(best["designs"]) == min(len(ok), 5)
    if len(ok):
        assert best["designs"][0]["cmc_steady"] == pytest.approx(ok["cmc_steady"].max())
        assert all(d["speed_mean_um_s"] >= 5.0 for d in best["designs"])
    assert (tmp_path / "tradeoff.png").read_bytes()[:4] == b"\x89PNG"
    # constraint values reach Optuna (feasible when <= 0)
    for t in db.trials:
        if t.state.name == "COMPLETE":
            assert t.constraints["speed_mean_um_s"] == pytest.approx(5.0 - t.user_attrs["speed_mean_um_s"])


def test_interrupted_trial_is_retried(tmp_path):
    st = study_from_dict(study_dict(n_trials=1))
    storage = f"sqlite:///{tmp_path / 'study.db'}"
    ost = optuna.create_study(study_name="tiny_study", storage=storage, direction="maximize")
    stale = ost.ask({p: prm.distribution() for p, prm in st.spec.params.items()})  # left RUNNING
    res = run_study(st, tmp_path, workers=0, progress=False)
    trials = optuna.load_study(study_name="tiny_study", storage=storage).trials
    assert trials[0].state.name == "FAIL" and trials[1].params == stale.params
    assert trials[1].user_attrs["retry_of"] == 0 and res.evaluated == 1


def test_optimize_cli_with_tpe(tmp_path):
    from microswim.base.toml import dumps_toml

    f = tmp_path / "study.toml"
    f.write_text(
        'name = "cli_study"\nn_trials = 2\nseed = 1\nsampler = "tpe"\n'
        '[constraint]\nobservable = "speed_mean_um_s"\nmin = 1.0\n'
        '[params]\n"microswimmers.0.tilt_max_deg" = { low = 0.0, high = 30.0 }\n'
        '"microswimmers.0.bacteria" = { choices = [3, 6] }\n' + dumps_toml({"base": _base()})
    )
    r = CliRunner().invoke(
        optimize_cli,
        [
            str(f),
            "-o",
            str(tmp_path / "out"),
            "--workers",
            "0",
            "--no-progress",
            "--set",
            "microswimmers.0.count=3",
            "--replicates",
            "1",
        ],
    )
    assert r.exit_code == 0, r.output
    assert "2/2 trials evaluated" in r.output
    recs = [json.loads(p.read_text()) for p in (tmp_path / "out" / "points").glob("*.json")]
    assert len(recs) == 2 and all(r["scenario"]["microswimmers"][0]["count"] == 3 for r in recs)  # --set
    for name in ("study.db", "trials.csv", "best.json", "best.csv", "tradeoff.png"):
        assert (tmp_path / "out" / name).exists()
    f.write_text(f.read_text().replace("min = 1.0", "min = 1.0\nmax = 2.0"))
    r = CliRunner().invoke(optimize_cli, [str(f), "-o", str(tmp_path / "o2")])
    assert r.exit_code == 2 and "constraint.max: unknown key" in r.output
