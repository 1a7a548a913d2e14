"""The documentation site builds with warnings as errors (a broken link, a missing reference, a
tutorial that raises), its generated scenario reference covers every field with a unit, and the
lint configuration passes."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from microswim import config, scenario_reference
from microswim.analysis import measures

ROOT = Path(__file__).resolve().parents[1]


def test_scenario_reference_covers_every_field_with_its_unit():
    page = scenario_reference.markdown()
    for model in scenario_reference.models():
        assert f"## {model.__name__}" in page
        for name in model.model_fields:
            assert f"| `{name}` |" in page, (model.__name__, name)
    missing = [
        (m.__name__, r["name"])
        for m in scenario_reference.models()
        for r in scenario_reference.rows(m)
        if ("float" in r["type"] or "int" in r["type"]) and not r["unit"]
    ]
    assert missing == [], f"numeric fields whose description gives no unit: {missing}"
    assert config.Scenario in scenario_reference.models() and config.Pathway in scenario_reference.models()


def test_measures_reference_covers_every_key_with_its_unit():
    """The measures page is generated from the registry: every key, vector and statistic with its unit."""
    page = measures.markdown()
    for m in measures.REGISTRY.values():
        assert f"## {m.name}" in page
        for k, u in {**m.keys, **m.vectors}.items():
            assert f"| `{k}`" in page and f"| {u} |" in page, (m.name, k)
        for s in (*m.statistics, *m.vectors):
            assert f"| `{s}` | {measures.UNITS.get(s) or m.vectors[s]} | {m.name} |" in page, s
    for k, u in measures.COMMON_KEYS.items():
        assert f"| `{k}` | {u} |" in page


def test_unit_of_reads_the_description():
    assert scenario_reference.unit_of("bead radius, um") == "um"
    assert scenario_reference.unit_of("viscosity eta, pN s/um^2 (water: 1e-3)") == "pN s/um^2"
    assert scenario_reference.unit_of("time step, s") == "s"
    assert scenario_reference.unit_of("number of bacteria per bead") == "1"
    assert scenario_reference.unit_of("free text") == ""


def test_lint_passes():
    """ruff's lint (pycodestyle, pyflakes, isort, complexity C901 <= 15 with the exceptions listed in
    pyproject.toml) and its formatter's check, over the whole tree."""
    out = subprocess.run([sys.executable, "-m", "ruff", "check", "."], cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-2000:]
    fmt = subprocess.run(
        [sys.executable, "-m", "ruff", "format", "--check", "."], cwd=ROOT, capture_output=True, text=True
    )
    assert fmt.returncode == 0, fmt.stdout[-3000:] + fmt.stderr[-2000:]


@pytest.mark.slow
def test_site_builds_strict(tmp_path):
    env = {**os.environ, "NO_MKDOCS_2_WARNING": "1", "MPLBACKEND": "Agg"}
    out = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(tmp_path / "site")],
        cwd=ROOT,
        capture_output=True,
        text=True,
        env=env,
    )
    assert out.returncode == 0, out.stderr[-5000:]
    site = tmp_path / "site"
    for page in (
        "index.html",
        "getting-started.html",
        "reference/scenario.html",
        "reference/measures.html",
        "api.html",
        "tutorials/first_microswimmer.html",
        "reproduction/REPORT.html",
        "architecture.html",
    ):
        assert (site / page).is_file(), page
    tut = (site / "tutorials" / "swarm_channel.html").read_text()
    assert "reversal bias" in tut and "data:image/png;base64" in tut  # executed: its figures are in the page
    assert "| `radius` |" not in (site / "reference" / "scenario.html").read_text()  # rendered as a table
