"""A pydantic validation error as a message for the user: each field's place in the file, what is
wrong with it, and for an unknown key the keys allowed there."""

from __future__ import annotations

import json
from typing import Any, Callable

from pydantic import BaseModel, ValidationError

__all__ = ["allowed_keys", "error_text", "union_tag"]

#: the sections whose second place is a key the user wrote (a dotted path into a scenario), not a
#: field: ``axes."environment.ligand.gradient".values``
KEYED_SECTIONS = ("axes", "params", "parameters")


def union_tag(part: Any) -> bool:
    """Whether a place in a pydantic error's location is the name of a union's branch that pydantic
    adds (``'str'``, ``'int'``, ``'list[any]'``, ``'tuple[int,int]'``), not a key of the file."""
    return isinstance(part, str) and (part in ("bool", "int", "float", "str") or "[" in part)


def allowed_keys(model: type[BaseModel], loc: tuple) -> list[str] | None:
    """Walk ``loc`` (a pydantic error's location) through the tree of ``model``'s fields; the field
    names of the record that holds the last place, or None where the walk leaves the records."""
    m: Any = model
    for part in loc[:-1]:
        if isinstance(part, int):
            continue
        if not (isinstance(m, type) and issubclass(m, BaseModel)) or part not in m.model_fields:
            return None
        m = _first_model(m.model_fields[part].annotation)
    if isinstance(m, type) and issubclass(m, BaseModel):
        return list(m.model_fields)
    return None


def _first_model(ann: Any) -> Any:
    if isinstance(ann, type) and issubclass(ann, BaseModel):
        return ann
    for arg in getattr(ann, "__args__", ()) or ():
        found = _first_model(arg)
        if found is not None:
            return found
    return None


def error_text(
    err: ValidationError,
    source: str,
    what: str,
    allowed: dict[tuple, list[str]] | Callable[[tuple], list[str] | None],
    *,
    drop: Callable[[Any], bool] = union_tag,
    keyed: tuple[str, ...] = KEYED_SECTIONS,
    brackets: bool = False,
) -> str:
    """``invalid WHAT SOURCE:`` and one line per error, ``  place: message``.

    allowed : the keys allowed in each record, for an unknown key's line: a dict from a location
        without its last place (``("axes", "*")`` for any key of a keyed section) to the names, or
        a function of the location (:func:`allowed_keys` of the file's root record).
    drop : the places of a location that are not the file's (the branch names of unions).
    keyed : the sections whose second place is a key the user wrote (:data:`KEYED_SECTIONS`).
    brackets : write list indices as ``[0]`` (``microswimmers[0].radius``), else ``.0``.

    A value the user gave is quoted after the message (``(got 3)``) unless the message quotes it;
    repeated lines (a union's branches) are written once, in order."""
    lines = []
    for e in err.errors():
        raw = e["loc"]
        is_keyed = len(raw) >= 2 and raw[0] in keyed  # loc[1] is a user's dotted path
        loc = raw[:2] + tuple(p for p in raw[2:] if not drop(p)) if is_keyed else tuple(p for p in raw if not drop(p))
        if is_keyed:
            where = f"{loc[0]}.{json.dumps(loc[1])}" + "".join(f".{p}" for p in loc[2:])
            key = (loc[0], "*", *loc[2:-1])
        else:
            if brackets:
                where = ".".join(f"[{p}]" if isinstance(p, int) else str(p) for p in loc).replace(".[", "[")
            else:
                where = ".".join(str(p) for p in loc)
            where = where or "(top level)"
            key = loc[:-1]
        if e["type"] == "extra_forbidden":
            keys = allowed(loc) if callable(allowed) else allowed.get(key)
            msg = "unknown key" + (f"; allowed here: {', '.join(keys)}" if keys else "")
        else:
            msg = e["msg"].removeprefix("Value error, ")
            if "input" in e and not isinstance(e["input"], dict) and e["type"] != "missing" and "got " not in msg:
                msg += f" (got {e['input']!r})"
        lines.append(f"  {where}: {msg}")
    return f"invalid {what} {source}:\n" + "\n".join(dict.fromkeys(lines))
