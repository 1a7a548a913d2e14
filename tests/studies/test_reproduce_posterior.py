"""``microswim reproduce ... --posterior DIR`` (issue 25): a draw is the --preset of its values at
its seed, bit for bit; the folder resumes; bad input is refused before anything runs."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner

from microswim.posterior import DEFAULT_DRAWS, DEFAULT_REPLICATES, PosteriorError, load_posterior, posterior_from_arrays
from microswim.studies import fig7c
from microswim.studies.cli import reproduce
from microswim.studies.posterior import draw_preset, figure_table, reproduce_posterior
from microswim.studies.presets import load_preset

CALIBRATED = Path(__file__).resolve().parents[2] / "docs" / "calibration" / "calibrated" / "paper_speed_mode"


def point_posterior(folder: Path) -> Path:
    """FOLDER/posterior.parquet: three particles at the calibrated study's best point, with the
    study's calibration.json beside it (so a draw is the study's base with the best values)."""
    best = json.loads((CALIBRATED / "summary.json").read_text())["best"]["params"]
    folder.mkdir(parents=True, exist_ok=True)
    df = pd.DataFrame({k: [v] * 3 for k, v in best.items()})
    df["weight"] = [1.0, 2.0, 1.0]
    df.to_parquet(folder / "posterior.parquet", index=False)
    shutil.copy(CALIBRATED / "calibration.json", folder)
    return folder / "posterior.parquet"


def test_a_draw_is_the_preset_of_its_values_bit_for_bit(tmp_path):
    """A posterior concentrated on the best point: each draw's preset is best.toml's, and draw d's
    figure equals `reproduce --preset best.toml --seed S+d`, number for number."""
    pq = point_posterior(tmp_path / "post")
    post = load_posterior(pq)
    a = {k: v for k, v in draw_preset(post, post.particle(0), "d0").items() if k != "_source"}
    b = {k: v for k, v in load_preset(CALIBRATED / "best.toml").items() if k != "_source"}
    assert a == b
    cli = CliRunner()
    out = tmp_path / "p"
    args = ["fig7c", "--quick", "-o", str(out), "--seed", "3", "--workers", "1"]
    r = cli.invoke(reproduce, [*args, "--posterior", str(pq), "--draws", "2", "--replicates", "1", "--allow-repeats"])
    assert r.exit_code == 0, r.output + repr(r.exception)
    r = cli.invoke(reproduce, ["fig7c", "--quick", "-o", str(tmp_path / "b"), "--seed", "4", "--workers", "1",
                               "--preset", str(CALIBRATED / "best.toml")])  # fmt: skip
    assert r.exit_code == 0, r.output
    d1 = json.loads((out / "draws" / "d001" / "fig7c" / "summary.json").read_text())
    ref = json.loads((tmp_path / "b" / "fig7c" / "summary.json").read_text())
    for k in fig7c.KEYS:
        assert d1[k] == ref[k], k
    d0 = json.loads((out / "draws" / "d000" / "fig7c" / "summary.json").read_text())
    assert d0["seed"] == 3 and d0["cmc"] != d1["cmc"]  # draw 0 at seed 3, another seed's numbers
    rec = json.loads((out / "fig7c" / "posterior.json").read_text())
    assert rec["draws"] == 2 and rec["median_runs"] == 1
    assert rec["blocks"][0]["design"] == "bacteria" and "cmc" in rec["blocks"][0]["observables"]
    assert (out / "fig7c" / "posterior.png").stat().st_size > 10_000
    report = (out / "REPORT.md").read_text()
    assert "--posterior" in report and "P(row > column)" in report and "## fig7c" in report
    # the same command again: every reproduction is found done, nothing runs
    again = cli.invoke(
        reproduce, [*args, "--posterior", str(pq), "--draws", "2", "--replicates", "1", "--allow-repeats"]
    )
    assert again.exit_code == 0 and "fig7c:" not in again.output and "draw 0" not in again.output


def test_bad_input_is_refused_before_anything_runs(tmp_path):
    cli = CliRunner()
    out = tmp_path / "o"

    def call(*args, code=1):
        r = cli.invoke(reproduce, ["fig7c", "--quick", "-o", str(out), *args])
        assert r.exit_code == code and "Traceback" not in r.output, r.output
        assert not out.exists()
        return r.output

    pq = point_posterior(tmp_path / "post")
    assert "more than the 1 distinct particle(s)" in call("--posterior", str(pq), "--draws", "2")
    assert "give --preset or --posterior, not both" in call("--posterior", str(pq), "--preset", "x", code=2)
    assert "go with --posterior" in call("--draws", "2", code=2)
    (tmp_path / "empty").mkdir()
    assert "holds no finished calibration" in call("--posterior", str(tmp_path / "empty"))
    other = tmp_path / "other.parquet"
    pd.DataFrame({"microswimmers.0.radius": [1.0, 2.0], "weight": [1, 1]}).to_parquet(other)
    assert "'microswimmers.0.radius' is not one the studies' bead groups take" in call("--posterior", str(other))
    neg = posterior_from_arrays(["microswimmers.0.propulsion.run_force"], [[-0.2]], [1], "neg")
    with pytest.raises(
        PosteriorError,
        match=r"(?s)posterior neg draw 0 \(particle 0\): invalid scenario:.*run_force: Input should be greater",
    ):
        reproduce_posterior(["fig7c"], out, neg, draws=1, quick=True)
    assert not out.exists()


def test_a_folder_of_another_plan_is_refused(tmp_path):
    pq = point_posterior(tmp_path / "post")
    out = tmp_path / "o"
    out.mkdir()
    (out / "posterior.json").write_text(json.dumps({"identity": "another"}))
    with pytest.raises(PosteriorError, match="holds a posterior reproduction of another posterior"):
        reproduce_posterior(["fig7c"], out, load_posterior(pq), draws=1, quick=True)


def test_figure_table_takes_the_varying_headline_numbers():
    def summary(cmc, k):
        return {"bacteria": [1, 5], "cmc": cmc, "cmc_err": [0.1, 0.1], "speed_um_s": [5.0, 11.0],
                "travel_speed_um_s": [4.0, 9.0], "speed_exponent": k}  # fmt: skip

    runs = [("draw", 0, summary([0.3, 0.4], 0.5)), ("draw", 1, summary([0.2, None], 0.6)),
            ("median", 0, summary([0.25, 0.35], 0.5))]  # fmt: skip
    (key, values, table, names), (none, _, single, scalars) = figure_table(fig7c, runs)
    assert (key, values, names, none, scalars) == ("bacteria", [1, 5], ["cmc"], None, ["speed_exponent"])
    assert list(table.columns) == ["point", "bacteria", "kind", "draw", "replicate", "status", "cmc"]
    assert len(table) == 6 and np.isnan(table["cmc"].iloc[3]) and list(single["speed_exponent"]) == [0.5, 0.6, 0.5]


def test_the_defaults_are_stated_in_the_help():
    out = " ".join(CliRunner().invoke(reproduce, ["--help"]).output.split())
    assert f"(default {DEFAULT_DRAWS})" in out and f"(default {DEFAULT_REPLICATES})" in out
