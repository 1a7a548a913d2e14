"""`microswim reproduce`: every figure at --quick sizes writes its figure, its summary with
the figure's numbers and REPORT.md; results follow the seed, not the number of workers."""

from __future__ import annotations

import json
import math

import pytest
from click.testing import CliRunner

from microswim.studies import common, report, runner
from microswim.studies.cli import reproduce

COMMON_KEYS = ("figure", "seed", "quick", "sizes", "wall_time_s", "workers")


@pytest.fixture(scope="module")
def quick_all(tmp_path_factory):
    out = tmp_path_factory.mktemp("repro")
    res = CliRunner().invoke(reproduce, ["all", "--quick", "-o", str(out), "--seed", "3", "--workers", "2"])
    assert res.exit_code == 0, res.output + repr(res.exception)
    return out, res.output


@pytest.mark.parametrize("name", runner.FIGURES)
def test_each_figure_has_its_files_and_numbers(quick_all, name):
    out, _ = quick_all
    assert (out / name / "figure.png").stat().st_size > 10_000
    s = json.loads((out / name / "summary.json").read_text())
    missing = [k for k in (*runner.module(name).KEYS, *COMMON_KEYS) if k not in s]
    assert not missing, f"{name} summary lacks {missing}"
    assert s["figure"] == name and s["seed"] == 3 and s["quick"] is True
    assert s["sizes"], "sizes simulated are stated"
    nullable = getattr(runner.module(name), "QUICK_NULLABLE", ())
    for k in runner.module(name).KEYS:
        assert s[k] is not None or k in nullable, f"{name}: {k} is null"


def test_report_lists_every_figure_beside_the_paper(quick_all):
    out, output = quick_all
    text = (out / "REPORT.md").read_text()
    for name in runner.FIGURES:
        assert f"## {name}:" in text and f"({name}/figure.png)" in text
        assert name in output
    assert text.count("| quantity | reproduction | paper: simulation |") == len(runner.FIGURES)
    assert "--quick" in text


def test_quick_numbers_are_physical(quick_all):
    out, _ = quick_all
    load = lambda n: json.loads((out / n / "summary.json").read_text())  # noqa: E731
    f3 = load("fig3")
    assert 5 < f3["speed_ballistic_um_s"] < 40 and f3["tau_R_s"] > 0
    assert 0 <= load("fig4")["angle_mode_deg"] <= 180
    for n in ("fig2", "fig7a", "fig7b", "fig7c"):
        assert all(-0.5 <= c <= 0.5 for c in load(n)["cmc"])
    s2 = load("figS2")
    assert s2["adaptation_time_s"] == pytest.approx(s2["adaptation_time_predicted_s"], rel=0.05)
    assert s2["dose_half_uM"] == pytest.approx(s2["dose_half_predicted_uM"], rel=0.05)
    assert load("fig6")["sync_within"] > load("fig6")["sync_between"]
    assert load("figS4")["response_ratio"] > 1


def test_results_depend_on_the_seed_not_the_workers(tmp_path):
    a = runner.reproduce(["fig3"], tmp_path / "a", quick=True, seed=5, workers=1)["fig3"]
    b = runner.reproduce(["fig3"], tmp_path / "b", quick=True, seed=5, workers=2)["fig3"]
    c = runner.reproduce(["fig3"], tmp_path / "c", quick=True, seed=6, workers=1)["fig3"]
    for k in ("speed_ballistic_um_s", "diffusion_um2_s", "tau_R_s"):
        assert a[k] == b[k]
    assert a["speed_ballistic_um_s"] != c["speed_ballistic_um_s"]


def test_cli_rejects_an_unknown_figure(tmp_path):
    res = CliRunner().invoke(reproduce, ["fig9", "-o", str(tmp_path)])
    assert res.exit_code == 2 and "fig9" in res.output


def test_bacteria_per_diameter_is_one_per_7_um2():
    assert [common.bacteria_for_diameter(d) for d in (1.0, 2.0, 3.0, 9.0)] == [1, 2, 4, 36]


def test_seeds_are_distinct_across_figures():
    def ctx(name):
        return common.Context(out=None, quick=True, seed=1, offset=100 * (runner.FIGURES.index(name) + 1))

    seeds = [s for n in runner.FIGURES for s in ctx(n).seeds(20)]
    assert len(set(seeds)) == len(seeds)


def test_verdicts():
    assert report.compare(10.5, 10.0).startswith("agrees")
    assert report.compare(20.0, 10.0) == "differs (x2 the paper's)"
    assert report.compare(math.nan, 1.0) == "not computed"
    assert report.trend([0.3, 0.2, 0.21, 0.1], rising=False, tol=0.02)
    assert not report.trend([0.1, 0.2, 0.3], rising=False)
    assert report.fmt(None) == "n/a" and report.fmt(3.14159, 2) == "3.14"


def test_a_preset_reaches_every_bead_group_and_is_reported(quick_all, tmp_path):
    """--preset: the bead groups take the preset's drag. Doubling the translational drag halves
    every translation of the same draws exactly (rotations and pathways are untouched in open
    fluid), so fig3's ballistic speed halves, D quarters and tau_R stays, against the as-printed
    run of the same seed; the summary and REPORT.md name the preset."""
    out, _ = quick_all
    preset = tmp_path / "double_drag.toml"
    preset.write_text(
        'name = "double_drag"\n[simulation]\nduration = 1.0\ndt = 0.001\n'
        "[[microswimmers]]\ncount = 1\ndrag_factor_translation = 2.0\n"
    )
    res = CliRunner().invoke(
        reproduce,
        ["fig3", "--quick", "-o", str(tmp_path / "p"), "--seed", "3", "--workers", "2", "--preset", str(preset)],
    )
    assert res.exit_code == 0, res.output + repr(res.exception)
    a = json.loads((out / "fig3" / "summary.json").read_text())
    b = json.loads((tmp_path / "p" / "fig3" / "summary.json").read_text())
    assert a["preset"] is None and b["preset"] == str(preset)
    assert b["speed_ballistic_um_s"] == pytest.approx(a["speed_ballistic_um_s"] / 2, rel=1e-9)
    assert b["diffusion_um2_s"] == pytest.approx(a["diffusion_um2_s"] / 4, rel=1e-6)
    assert b["tau_R_s"] == pytest.approx(a["tau_R_s"], rel=1e-4)
    text = (tmp_path / "p" / "REPORT.md").read_text()
    assert f"**Preset `{preset}`**" in text and f"preset `{preset}`" in text
    assert "Nothing was tuned" not in text
    assert "Nothing was tuned" in (out / "REPORT.md").read_text()


def test_an_unknown_preset_is_one_clear_error_before_anything_runs(tmp_path):
    res = CliRunner().invoke(reproduce, ["fig3", "--quick", "-o", str(tmp_path / "o"), "--preset", "no_such"])
    assert res.exit_code == 1 and "Traceback" not in res.output
    assert "preset 'no_such': no such file" in res.output and "paper_calibrated" in res.output
    assert not (tmp_path / "o").exists()


def test_the_shipped_calibrated_preset_is_labelled_and_not_a_default():
    """examples/presets/paper_calibrated.toml: a valid scenario whose header gives its data, method
    and posterior; its parameters differ from the as-printed defaults, which stay as they are."""
    from microswim.config import Propulsion
    from microswim.studies.presets import PRESET_DIR, load_preset

    p = load_preset("paper_calibrated")
    assert p["_source"] == "paper_calibrated"
    head = (PRESET_DIR / "paper_calibrated.toml").read_text().split("\nname = ")[0]
    for word in ("Data", "Method", "Posterior", "90% interval", "ABC-SMC", "never a default"):
        assert word in head, word
    assert p["propulsion"]["tumble_swivel_diffusion"] > 0 and p["drag_factor_translation"] > 1
    d = Propulsion()
    assert (d.run_force, d.run_torque, d.tumble_torque, d.tumble_swivel_diffusion) == (0.3, 0.7, 0.4, 0.0)
    assert common._PRESET is None and "propulsion" not in common.beads(3, 1.5, 5)
