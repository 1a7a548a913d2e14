"""docs/architecture.md against the code where it names code: its package table lists every package
and top-level module of ``src/microswim`` once, in the order of the import floors
(``tests/test_import_graph.py``'s ``FLOORS``); the options, their places and the observation stages
are checked beside their registries (tests/test_options.py, tests/observation/test_stages.py)."""

from __future__ import annotations

import re
from pathlib import Path

from test_import_graph import FLOORS, floor_of

ROOT = Path(__file__).resolve().parents[1]
PKG = ROOT / "src" / "microswim"
DOC = ROOT / "docs" / "architecture.md"


def table_rows() -> list[list[str]]:
    """The code names of each row's first column in the package table, in order: ``microswim``
    for the package's ``__init__``, else ``microswim.NAME`` (``*/cli.py`` left out)."""
    text = DOC.read_text()
    table = text[text.index("| package | owns | depends on |") : text.index("## The path of a step")]
    rows = []
    for line in table.strip().splitlines()[2:]:
        first = line.split("|")[1]
        names = [n.rstrip("/") for n in re.findall(r"`([^`]+)`", first) if "*" not in n and n != "__init__"]
        rows.append(["microswim" if n == "microswim" else f"microswim.{n}" for n in names])
    return rows


def code_units() -> set[str]:
    """Every package and top-level module of src/microswim, as module names."""
    out = {"microswim"}
    for p in PKG.iterdir():
        if p.is_dir() and (p / "__init__.py").exists():
            out.add(f"microswim.{p.name}")
        elif p.suffix == ".py" and p.name != "__init__.py":
            out.add(f"microswim.{p.stem}")
    return out


def test_the_package_table_lists_every_package_once():
    listed = [n for row in table_rows() for n in row]
    assert len(listed) == len(set(listed)), "a package listed twice"
    assert sorted(set(listed) - code_units()) == [], "the table names a package that does not exist"
    assert sorted(code_units() - set(listed)) == [], "a package missing from the table"


def test_the_package_table_runs_down_the_floors():
    floors = [max(floor_of(n)[0] for n in row) for row in table_rows()]
    assert floors == sorted(floors), f"rows out of the floors' order: {list(zip(table_rows(), floors))}"
    assert len(FLOORS) == len(set(floors))  # every floor has a row
