"""TOML input files: read with named errors, and written (the standard library reads TOML but
does not write it)."""

from __future__ import annotations

import json
import tomllib
from pathlib import Path
from typing import Any

__all__ = ["dumps_toml", "read_toml"]


def read_toml(path: str | Path, what: str, error: type[Exception] = ValueError) -> dict[str, Any]:
    """Parse the TOML file ``path`` (a ``what`` file: "sweep", "calibration", ...); raise ``error``
    naming the file if it is missing, unreadable or not TOML."""
    path = Path(path)
    try:
        return tomllib.loads(path.read_text())
    except FileNotFoundError:
        raise error(f"{what} file not found: {path}") from None
    except OSError as e:
        raise error(f"cannot read {what} file {path}: {e.strerror}") from None
    except tomllib.TOMLDecodeError as e:
        raise error(f"invalid TOML in {path}: {e}") from None


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(f"cannot write {type(v).__name__} to TOML")


def dumps_toml(data: dict[str, Any], prefix: str = "") -> str:
    """Write a nested dict of tables, arrays of tables and plain values as TOML."""
    out: list[str] = []
    plain = {k: v for k, v in data.items() if not _is_table(v) and not _is_table_array(v)}
    for k, v in plain.items():
        out.append(f"{k} = {_toml_value(v)}")
    for k, v in data.items():
        name = f"{prefix}{k}"
        if _is_table(v):
            out.append(f"\n[{name}]")
            out.append(dumps_toml(v, prefix=name + "."))
        elif _is_table_array(v):
            for item in v:
                out.append(f"\n[[{name}]]")
                out.append(dumps_toml(item, prefix=name + "."))
    return "\n".join(s for s in out if s != "")


def _is_table(v: Any) -> bool:
    return isinstance(v, dict)


def _is_table_array(v: Any) -> bool:
    return isinstance(v, (list, tuple)) and len(v) > 0 and all(isinstance(x, dict) for x in v)
