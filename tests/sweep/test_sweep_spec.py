"""Sweep files: validation errors name the axis or field; grid, zip and grouped axes; seeds."""

import math
import tomllib
from pathlib import Path

import numpy as np
import pytest
from sweep_helpers import BASE, sweep_dict

from microswim.analysis import MEASURES
from microswim.analysis.measures import UNITS
from microswim.base.paths import PathError, canonical, parse_path, set_path
from microswim.sweep import OBSERVABLES, SweepError, load_sweep, spawn_seeds, sweep_from_dict
from microswim.sweep.spec import with_overrides

EXAMPLES = Path(__file__).parents[2] / "examples" / "sweeps"


def _error(**kw):
    with pytest.raises(SweepError) as e:
        sweep_from_dict(sweep_dict(**kw), source="s.toml")
    return str(e.value)


def test_paths_parse_both_spellings():
    assert parse_path("microswimmers[0].radius") == ("microswimmers", 0, "radius")
    assert canonical("microswimmers[0].radius") == canonical("microswimmers.0.radius") == "microswimmers.0.radius"
    d = {"microswimmers": [{"radius": 1.0}]}
    set_path(d, "pathway.K_R", 0.01)
    set_path(d, "microswimmers[0].radius", 2.0)
    assert d == {"microswimmers": [{"radius": 2.0}], "pathway": {"K_R": 0.01}}
    with pytest.raises(PathError, match="index 1 is out of range"):
        set_path(d, "microswimmers.1.radius", 1.0)
    with pytest.raises(PathError, match="not a dotted path"):
        parse_path("a..b")


@pytest.mark.parametrize(
    "axes, expected",
    [
        (
            {"microswimmers.0.radiuss": [1.0]},
            ["axis 'microswimmers.0.radiuss'", "microswimmers[0].radiuss: unknown key", "allowed here:", "radius"],
        ),
        ({"microswimmers[3].radius": [1.0]}, ["axis 'microswimmers.3.radius'", "index 3 is out of range"]),
        ({"microswimmers.0.radius": [1.0, -2.0]}, ["axis 'microswimmers.0.radius' = -2.0", "greater than 0"]),
        ({"microswimmers.0.radius": [40.0]}, ["axis 'microswimmers.0.radius' = 40.0", "does not fit in the box"]),
        ({"simulation.duration.x": [1.0]}, ["axis 'simulation.duration.x'", "is a value"]),
        (
            {"environment.ligand.gradient": {"start": 1.0, "stop": 2.0}},
            ['axes."environment.ligand.gradient"', "exactly one of 'num'"],
        ),
        (
            {"environment.ligand.gradient": {"start": 0.0, "stop": 2.0, "num": 3, "log": True}},
            ["log = true needs start > 0"],
        ),
        ({"environment.ligand.gradient": {"start": 2.0, "stop": 1.0, "step": 0.5}}, ["stop (1.0) must be >= start"]),
        (
            {"environment.ligand.gradient": {"start": 1.0, "stop": 2.0, "num": 0}},
            ["num: Input should be greater than or equal to 1"],
        ),
        ({"environment.ligand.gradient": {"values": [1.0], "num": 2}}, ["either 'values' or a range"]),
        ({"microswimmers[0].radius": {"start": 1.0}}, ['axes."microswimmers[0].radius": an axis needs']),
        ({"microswimmers[0].radius": 3.0}, ['axes."microswimmers[0].radius": an axis is a list of values or a table']),
        (
            {"environment.ligand.gradient": {"values": [1.0], "spacing": 2}},
            ['axes."environment.ligand.gradient".spacing: unknown key', "allowed here: values, start"],
        ),
    ],
)
def test_bad_axis_is_named(axes, expected):
    msg = _error(axes=axes)
    for part in expected:
        assert part in msg, msg


def test_bad_top_level_keys_and_observables():
    msg = _error(replicate=3)
    assert "replicate: unknown key; allowed here:" in msg and "replicates" in msg
    assert "replicates: Input should be greater than or equal to 1" in _error(replicates=0)
    assert "unknown observable(s) ['cmc']" in _error(observables=["cmc"])
    assert "mode: Input should be 'grid' or 'zip'" in _error(mode="product")
    base = dict(BASE, environment={})
    assert "observable 'cmc_steady' needs a channel" in _error(base=base)
    assert "base scenario of s.toml" in _error(base={**BASE, "fluid": {"viscosity": -1}})


def test_every_point_validated_before_running():
    # a value valid alone but invalid in combination is caught up front, naming the point's values
    msg = _error(axes={"microswimmers.0.attachment": ["random", "explicit"]})
    assert "axis 'microswimmers.0.attachment' = 'explicit'" in msg and "needs both 'points' and 'axes'" in msg


def test_grid_zip_and_groups():
    a = {"microswimmers.0.radius": [1.0, 1.5, 2.0], "microswimmers.0.bacteria": [1, 2, 3]}
    grid = sweep_from_dict(sweep_dict(axes=a, replicates=2))
    assert len(grid.points) == 3 * 3 * 2
    assert {(p.params["microswimmers.0.radius"], p.params["microswimmers.0.bacteria"]) for p in grid.points} == {
        (r, b) for r in (1.0, 1.5, 2.0) for b in (1, 2, 3)
    }
    zipped = sweep_from_dict(sweep_dict(axes=a, replicates=2, mode="zip"))
    assert len(zipped.points) == 3 * 2
    assert [p.params for p in zipped.points[::2]] == [
        {"microswimmers.0.radius": r, "microswimmers.0.bacteria": b} for r, b in [(1.0, 1), (1.5, 2), (2.0, 3)]
    ]
    grouped = {k: {"values": v, "group": "size"} for k, v in a.items()}
    grouped["environment.ligand.gradient"] = [0.01, 0.1]
    g = sweep_from_dict(sweep_dict(axes=grouped, replicates=1))
    assert len(g.points) == 3 * 2
    assert all(
        p.params["microswimmers.0.bacteria"] == [1, 2, 3][[1.0, 1.5, 2.0].index(p.params["microswimmers.0.radius"])]
        for p in g.points
    )
    with pytest.raises(SweepError, match=r"zipped axes \(mode = 'zip'\) must have the same number of values"):
        sweep_from_dict(sweep_dict(axes={**a, "microswimmers.0.bacteria": [1, 2]}, mode="zip"))


def test_ranges():
    ax = {
        "microswimmers.0.bacteria": {"start": 1, "stop": 4, "step": 1, "integer": True},
        "environment.ligand.gradient": {"start": 0.001, "stop": 10.0, "num": 5, "log": True},
    }
    sw = sweep_from_dict(sweep_dict(axes=ax, replicates=1))
    plan = sw.plan()["axes"]
    assert plan["microswimmers.0.bacteria"]["values"] == [1, 2, 3, 4]
    assert all(isinstance(v, int) for v in plan["microswimmers.0.bacteria"]["values"])
    assert plan["environment.ligand.gradient"]["values"] == pytest.approx([1e-3, 1e-2, 1e-1, 1.0, 10.0])
    lin = sweep_from_dict(sweep_dict(axes={"microswimmers.0.tilt_max_deg": {"start": 0, "stop": 1, "step": 0.1}}))
    assert len(lin.plan()["axes"]["microswimmers.0.tilt_max_deg"]["values"]) == 11


def test_seeds_spawned_distinct_recorded_reproducible():
    sw = sweep_from_dict(sweep_dict(replicates=3))
    seeds = [p.seed for p in sw.points]
    assert len(seeds) == 4 * 3 and len(set(seeds)) == len(seeds)
    # child i * replicates + r of SeedSequence(root).spawn(n), as a 63-bit integer
    kids = np.random.SeedSequence(11).spawn(len(seeds))
    assert seeds == [int(k.generate_state(1, np.uint64)[0] >> np.uint64(1)) for k in kids]
    assert seeds == spawn_seeds(11, len(seeds)) and all(0 <= s < 2**63 for s in seeds)
    assert [p.scenario.simulation.seed for p in sw.points] == seeds
    assert [q["seed"] for q in sw.plan()["points"]] == seeds
    again = sweep_from_dict(sweep_dict(replicates=3))
    assert [p.seed for p in again.points] == seeds
    assert [p.identity for p in again.points] == [p.identity for p in sw.points]
    other = sweep_from_dict(sweep_dict(replicates=3, seed=12))
    assert not set(p.seed for p in other.points) & set(seeds)
    assert len({p.identity for p in sw.points}) == len(seeds)


def test_load_sweep_file_with_relative_base(tmp_path):
    (tmp_path / "base.toml").write_text(
        "[simulation]\nduration = 1.0\ndt = 0.01\n[environment.box]\nhigh = [60.0, 60.0, 30.0]\n"
        "[[microswimmers]]\ncount = 2\n"
    )
    (tmp_path / "s.toml").write_text('base = "base.toml"\n[axes]\n"microswimmers[0].bacteria" = [1, 2]\n')
    sw = load_sweep(tmp_path / "s.toml", replicates=2)
    assert len(sw.points) == 4 and sw.axes == ["microswimmers.0.bacteria"]
    with pytest.raises(SweepError, match="sweep file not found"):
        load_sweep(tmp_path / "nope.toml")
    (tmp_path / "bad.toml").write_text('base = "missing.toml"\n')
    with pytest.raises(SweepError, match="scenario file not found"):
        load_sweep(tmp_path / "bad.toml")
    (tmp_path / "bad2.toml").write_text("base = \n")
    with pytest.raises(SweepError, match="invalid TOML"):
        load_sweep(tmp_path / "bad2.toml")


def test_overrides_shrink_a_sweep():
    d = with_overrides(
        sweep_dict(), set_base={"microswimmers.0.count": 1, "simulation.duration": 0.5}, replicates=1, max_values=1
    )
    sw = sweep_from_dict(d)
    assert len(sw.points) == 1
    assert sw.base.microswimmers[0].count == 1 and sw.base.simulation.duration == 0.5


@pytest.mark.parametrize("name", ["fig7a_gradient", "fig7b_diameter", "fig7c_bacteria"])
def test_shipped_sweeps_validate_at_full_size(name):
    sw = load_sweep(EXAMPLES / f"{name}.toml")
    base = sw.base
    assert base.environment.box.high == (500.0, 500.0, 250.0)
    walls = base.environment.box.walls
    assert walls.x_low.rule == walls.x_high.rule == "trap"
    assert {walls.y_low.rule, walls.y_high.rule, walls.z_low.rule, walls.z_high.rule} == {"reflect"}
    assert sw.spec.replicates >= 3 and "cmc_steady" in sw.spec.observables


def test_fig7_axes_follow_the_paper():
    a = load_sweep(EXAMPLES / "fig7a_gradient.toml").plan()["axes"]["environment.ligand.gradient"]["values"]
    assert a[0] == pytest.approx(0.001) and a[-1] == pytest.approx(10.0)
    assert np.allclose(np.diff(np.log10(a)), np.log10(a[1] / a[0]))  # log-spaced
    b = load_sweep(EXAMPLES / "fig7b_diameter.toml")
    for p in b.points:
        d = 2 * p.params["microswimmers.0.radius"]
        assert p.params["microswimmers.0.bacteria"] == round(math.pi * d * d / 7)  # 1 per 7 um^2
    c = load_sweep(EXAMPLES / "fig7c_bacteria.toml")
    assert c.base.microswimmers[0].radius == 1.5 and c.base.environment.ligand.gradient == 0.1
    assert sorted({p.params["microswimmers.0.bacteria"] for p in c.points}) == list(range(1, 11))
    assert tomllib.loads((EXAMPLES / "fig7a_gradient.toml").read_text())["base"]["microswimmers"][0]["radius"] == 1.5


def test_observables_are_analysis_summary_names():
    assert set(OBSERVABLES) <= set(UNITS)  # named as the analysis summary names them
    assert set(OBSERVABLES.values()) <= set(MEASURES)
    for name in (
        "cmc_steady",
        "speed_mean_um_s",
        "diffusion_um2_s",
        "tau_R_s",
        "speed_ballistic_um_s",
        "reversal_bias",
        "drift_um_s",
    ):
        assert name in OBSERVABLES
