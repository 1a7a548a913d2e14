"""Dotted paths into a scenario dict: ``environment.ligand.gradient``, ``microswimmers.0.radius``
(``microswimmers[0].radius`` is accepted too).

A path names one field of the scenario. List items (the ``[[microswimmers]]`` and
``[[free_bacteria]]`` groups) are addressed by their index, which must exist in the base
scenario; tables missing from the base (e.g. ``pathway`` left at its defaults) are created.
"""

from __future__ import annotations

import re
from typing import Any

from pydantic import BaseModel

__all__ = [
    "PathError",
    "parse_path",
    "canonical",
    "canonical_keys",
    "set_path",
    "scenario_location",
    "resolve_field",
    "field_unit",
]

_PART = re.compile(r"[A-Za-z_][A-Za-z0-9_]*|\d+")


class PathError(ValueError):
    """A dotted path that is malformed or does not lead to a field of the base scenario."""


def parse_path(path: str) -> tuple[str | int, ...]:
    """Split ``a.b[0].c`` or ``a.b.0.c`` into ``("a", "b", 0, "c")``."""
    text = re.sub(r"\[(\d+)\]", r".\1", path.strip())
    parts = text.split(".")
    if not path.strip() or not all(_PART.fullmatch(p) for p in parts):
        raise PathError(f"{path!r} is not a dotted path (expected e.g. 'microswimmers.0.radius')")
    return tuple(int(p) if p.isdigit() else p for p in parts)


def canonical(path: str) -> str:
    """The canonical spelling of a path, dots only: ``microswimmers.0.radius``."""
    return ".".join(str(p) for p in parse_path(path))


def canonical_keys(mapping: dict[str, Any], what: str) -> dict[str, Any]:
    """``mapping`` with its keys (dotted paths) in canonical spelling; ``ValueError`` naming the
    ``what`` ("axis", "parameter") for a malformed path or one given twice."""
    out: dict[str, Any] = {}
    for path, value in mapping.items():
        try:
            key = canonical(path)
        except PathError as e:
            raise ValueError(f"{what} {path!r}: {e}") from None
        if key in out:
            raise ValueError(f"{what} {path!r} is given twice (as {key!r})")
        out[key] = value
    return out


def scenario_location(path: str) -> str:
    """The path as :mod:`microswim.config` error messages spell it: ``microswimmers[0].radius``."""
    return ".".join(f"[{p}]" if isinstance(p, int) else p for p in parse_path(path)).replace(".[", "[")


def set_path(data: dict[str, Any], path: str, value: Any) -> None:
    """Set ``value`` at ``path`` in the nested dict ``data`` (in place).

    Missing tables are created; a list index must exist. Raises :class:`PathError`
    naming the part that does not resolve.
    """
    parts = parse_path(path)
    node: Any = data
    for k, part in enumerate(parts):
        where = canonical(".".join(str(p) for p in parts[:k])) if k else "the scenario"
        last = k == len(parts) - 1
        if isinstance(part, int):
            if not isinstance(node, list):
                raise PathError(f"{where} is not a list of groups, so it has no item {part}")
            if part >= len(node):
                raise PathError(f"{where} has {len(node)} group(s) in the base scenario; index {part} is out of range")
        elif not isinstance(node, dict):
            raise PathError(f"{where} is a value ({node!r}), not a table, so it has no field {part!r}")
        if last:
            node[part] = value
        elif isinstance(part, str) and part not in node:
            node[part] = [] if isinstance(parts[k + 1], int) else {}
            node = node[part]
        else:
            node = node[part]


# the unit of a field is the first of these after a comma in its description ("bead radius R, um (...)")
_UNIT = re.compile(
    r",\s*(pN s / um\^2|pN um / mT|pN um|pN|mM/um|mM/mm|mM|uM|um\^2/s|rad\^2/s|um/s|1/s|um|mT|Hz|K"
    r"|degrees|s)(?=$|[\s(;:,])"
)


def resolve_field(scenario, path: str) -> tuple[BaseModel, str, Any]:
    """The field at ``path`` of a validated scenario: ``(the model holding it, its name, its
    value)``. Raises :class:`PathError` naming the part that does not resolve (an index past the
    groups, a field the model does not have, with the fields it has)."""
    node: Any = scenario
    parent, name = None, None
    parts = parse_path(path)
    for k, part in enumerate(parts):
        where = canonical(".".join(str(p) for p in parts[:k])) if k else "the scenario"
        if isinstance(part, int):
            if not isinstance(node, (list, tuple)):
                raise PathError(f"{where} is not a list of groups, so it has no item {part}")
            if part >= len(node):
                raise PathError(f"{where} has {len(node)} group(s) in the base scenario; index {part} is out of range")
            node = node[part]
            continue
        if not isinstance(node, BaseModel):
            what = "not set" if node is None else "a value"
            raise PathError(f"{where} is {what} in the base scenario, so it has no field {part!r}")
        fields = type(node).model_fields
        if part not in fields:
            raise PathError(f"{where} has no field {part!r} (its fields: {', '.join(fields)})")
        parent, name = node, part
        node = getattr(node, part)
    if parent is None:
        raise PathError(f"{path!r} names a group, not a field")
    return parent, name, node


def field_unit(scenario, path: str) -> str | None:
    """The unit of the field at ``path`` of a validated scenario, read from its description
    (``"um"`` for ``microswimmers.0.radius``); None for a dimensionless, boolean or text field or
    a path that does not resolve."""
    try:
        parent, name, node = resolve_field(scenario, path)
    except PathError:
        return None
    if isinstance(node, (bool, str, BaseModel)):
        return None
    m = _UNIT.search(type(parent).model_fields[name].description or "")
    return m.group(1) if m else None
