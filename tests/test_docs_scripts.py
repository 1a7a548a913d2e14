"""The scripts behind the numbers of docs/extensions.md import (their runs take minutes; the
names they use from the package must still exist)."""

import importlib
import sys
from pathlib import Path

import pytest

SCRIPTS = Path(__file__).resolve().parents[1] / "docs" / "scripts"


@pytest.mark.parametrize("name", sorted(p.stem for p in SCRIPTS.glob("*.py")))
def test_docs_script_imports(name, monkeypatch):
    monkeypatch.syspath_prepend(str(SCRIPTS))
    module = importlib.import_module(name)
    assert callable(module.main)
    sys.modules.pop(name, None)


def test_calibrated_study_tables_read_the_committed_reports(monkeypatch):
    """The figure tables of docs/calibration/REPORT.md's calibrated study come from two
    reproduction folders; on the committed as-printed report against itself both columns agree
    and the speed exponent is the one fig7c records."""
    import json

    monkeypatch.syspath_prepend(str(SCRIPTS))
    study = importlib.import_module("calibrated_study")
    rep = SCRIPTS.parents[1] / "docs" / "reproduction"
    lines = study.figure_tables(rep, rep)
    text = "\n".join(lines)
    for fig in ("fig7a", "fig7b", "fig7c"):
        assert f"**{fig}**" in text
    assert "| reorientation mode, deg |" in text
    s = json.loads((rep / "fig7c" / "summary.json").read_text())
    k = f"{s['speed_exponent']:.2f}"
    assert f"k = {k} as printed, {k} calibrated" in text
    sys.modules.pop("calibrated_study", None)
