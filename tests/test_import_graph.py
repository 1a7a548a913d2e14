"""The package's import graph has no circle, runs down the floors, and imports sit at the top of modules.

Every ``import`` and ``from ... import`` in every module of ``src/microswim`` (at the top or
inside a function) is an edge from that module to the module it names (``from pkg import name``
counts as an import of ``pkg.name`` when that is a module, else of ``pkg``). Importing ``a.b``
also runs ``a/__init__``, but that implicit edge is not counted: package ``__init__`` files only
re-export. A circle in this graph fails the test with the modules on it, and so does an edge from
a package of :data:`FLOORS` to one on a higher floor, with the edge.
"""

from __future__ import annotations

import ast
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"
PKG = SRC / "microswim"

#: the floors of the package, low to high: a module may import from its own floor and the floors
#: below, never from one above (docs/architecture.md's package table is in this order). The
#: package's own ``__init__`` (its version, the public API imported on first use) is on the
#: ground floor by itself: ``"microswim"`` matches that module alone, not the package's modules.
FLOORS = (
    ("microswim", "microswim.base", "microswim.memory", "microswim.numerics"),
    ("microswim.config",),
    ("microswim.model",),
    ("microswim.engine",),
    ("microswim.io",),
    ("microswim.runner", "microswim.observation", "microswim.viewer"),
    ("microswim.analysis",),
    ("microswim.plots",),
    ("microswim.posterior",),
    ("microswim.sweep",),
    ("microswim.calibration",),
    ("microswim.studies",),
    ("microswim.cli", "microswim.__main__", "microswim.schema", "microswim.scenario_reference"),
)

#: imports inside functions, each for a measured start-up cost (see the comment at each): the
#: module imported on first use only
LAZY_OK = {
    ("microswim.engine.setup", "microswim.engine.driver"),
    ("microswim.engine.setup", "microswim.engine.reference"),
    ("microswim.cli", "microswim.io"),
    ("microswim.analysis.cli", "microswim.io"),
    ("microswim.cli", "microswim.runner"),
    ("microswim.cli", "microswim.plots"),
    ("microswim.calibration.cli", "microswim.calibration.inference"),
    ("microswim.calibration.cli", "microswim.calibration.spec"),
    ("microswim.studies.cli", "microswim.studies.runner"),
    # reproduce --posterior: 1 s more at import than the runner (measured), not for plain reproductions
    ("microswim.studies.cli", "microswim.studies.posterior"),
}


def module_name(path: Path) -> str:
    parts = list(path.relative_to(SRC).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def modules() -> dict[str, Path]:
    return {module_name(p): p for p in PKG.rglob("*.py")}


def imports(path: Path, known: dict) -> list[tuple[str, bool]]:
    """(imported module, at top level?) for every import of the file."""
    name = module_name(path)
    is_pkg = path.name == "__init__.py"
    tree = ast.parse(path.read_text(), str(path))
    top = set(map(id, tree.body))
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = name.split(".") if is_pkg else name.split(".")[:-1]
                base = base[: len(base) - (node.level - 1)] if node.level > 1 else base
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            targets = [f"{mod}.{a.name}" if f"{mod}.{a.name}" in known else mod for a in node.names]
        else:
            continue
        for t in targets:
            if t.split(".")[0] == "microswim":
                out.append((t, id(node) in top or _in_type_checking(tree, node)))
    return out


def _in_type_checking(tree, node) -> bool:
    for n in tree.body:
        if isinstance(n, ast.If) and "TYPE_CHECKING" in ast.unparse(n.test):
            if any(node is m for m in ast.walk(n)):
                return True
    return False


def graph():
    known = modules()
    g = {m: set() for m in known}
    lazy = set()
    for m, p in known.items():
        for t, at_top in imports(p, known):
            while t not in known and "." in t:
                t = t.rsplit(".", 1)[0]
            if t in known and t != m:
                g[m].add(t)
                if not at_top:
                    lazy.add((m, t))
    return g, lazy


def find_cycle(g):
    colour, stack = {}, []

    def visit(u):
        colour[u] = 1
        stack.append(u)
        for v in sorted(g[u]):
            if colour.get(v) == 1:
                return stack[stack.index(v) :] + [v]
            if v not in colour:
                c = visit(v)
                if c:
                    return c
        colour[u] = 2
        stack.pop()
        return None

    for u in sorted(g):
        if u not in colour:
            c = visit(u)
            if c:
                return c
    return None


def floor_of(module: str, floors=FLOORS) -> tuple[int, str] | None:
    """``(index of the floor, package)`` of ``module`` in ``floors`` (None for a package not listed)."""
    for i, packages in enumerate(floors):
        for p in packages:
            if module == p or (p != "microswim" and module.startswith(p + ".")):
                return i, p
    return None


def upward_edges(g, floors=FLOORS) -> list[str]:
    """Every edge ``a -> b`` of ``g`` from a floor to a higher one, as text."""
    out = []
    for a in sorted(g):
        fa = floor_of(a, floors)
        for b in sorted(g[a]):
            fb = floor_of(b, floors)
            if fa is not None and fb is not None and fb[0] > fa[0]:
                out.append(f"{a} -> {b} ({fa[1]} imports {fb[1]}, a floor above it)")
    return out


def test_no_import_circle():
    g, _ = graph()
    assert len(g) > 40
    cycle = find_cycle(g)
    assert cycle is None, "import circle: " + " -> ".join(cycle)


def test_the_cycle_finder_finds_one():
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": set()}) is None


def test_imports_at_the_top():
    _, lazy = graph()
    assert sorted(lazy - LAZY_OK) == []


def test_imports_run_down_the_floors():
    g, _ = graph()
    assert any(m.startswith("microswim.posterior.") for m in g)
    edges = upward_edges(g)
    assert edges == [], "imports up the floors:\n" + "\n".join(edges)


def test_every_module_has_a_floor():
    g, _ = graph()
    assert sorted(m for m in g if floor_of(m) is None) == []


def test_the_floor_check_finds_an_upward_edge():
    floors = (("low",), ("mid", "side"), ("high",))
    g = {"low.a": {"mid.b"}, "mid.b": {"low.a", "side.c"}, "side.c": set(), "high": {"low.a"}, "other": {"high"}}
    assert upward_edges(g, floors) == ["low.a -> mid.b (low imports mid, a floor above it)"]
    assert floor_of("lowly", floors) is None and floor_of("side.c.d", floors) == (1, "side")
    assert floor_of("microswim.io") == floor_of("microswim.io.read") != floor_of("microswim")
