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
