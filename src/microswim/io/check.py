"""Telling a result file from a damaged or foreign one, in one line (:func:`check_result_file`)."""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

import h5py
import numpy as np

from .layout import _VARS, RESULT_FORMAT, ResultError, _attr_text

_HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"


#: what every result file since the first release has (older files lack ``result_format``)
_REQUIRED_ATTRS = ("scenario_toml", "frames_committed", "events_committed", "seed", "dt", "record_interval", "duration")


_REQUIRED_VARS = (
    "time",
    "body_kind",
    "body_radius",
    "bacterium_body",
    "event_time",
    "event_body",
    "event_face",
    "event_code",
)


def _names(items, k: int = 6) -> str:
    items = list(items)
    return ", ".join(items[:k]) + (f" and {len(items) - k} more" if len(items) > k else "") if items else "nothing"


def _hdf5_reason(e: BaseException, size: int) -> str:

    text = " ".join(str(e).split())
    m = re.search(r"eof = (\d+).*stored_eof = (\d+)", text)
    if m:
        return f"truncated: {int(m.group(1))} of its {int(m.group(2))} bytes are there"
    m = re.search(r"\(([^()]*)\)\s*$", text)
    return f"HDF5 says: {m.group(1) if m else text[:160]}; {size} bytes"


def _sniff(path: Path) -> str | None:
    """What a file that is not HDF5 looks like (a phrase), or None if it has HDF5's signature."""
    size = path.stat().st_size
    if size == 0:
        return "is empty (0 bytes; a run killed before its first commit leaves no file at all)"
    with open(path, "rb") as fh:
        head = fh.read(8)
        for offset in (512, 1024, 2048, 4096):  # HDF5 allows a user block before the superblock
            if head == _HDF5_SIGNATURE:
                return None
            fh.seek(offset)
            head = fh.read(8)
        if head == _HDF5_SIGNATURE:
            return None
        fh.seek(0)
        start = fh.read(4096)
    if start[:3] == b"CDF" and start[3:4] in (b"\x01", b"\x02", b"\x05"):
        return "is a netCDF-3 (classic) file, while microswim results are netCDF-4 (HDF5)"
    if start[:4] == b"PAR1":
        return "is a Parquet file (a track table?), while microswim results are netCDF-4 (HDF5)"
    try:
        start.decode("utf-8")
        text = all(c >= 32 or c in (9, 10, 13) for c in start)
    except UnicodeDecodeError:
        text = False
    if text:
        return f"is a text file ({size} bytes), not netCDF-4/HDF5"
    return f"is not an HDF5/netCDF-4 file ({size} bytes without the HDF5 signature)"


def check_result_file(path: str | Path) -> None:
    """Raise :class:`ResultError` with one line saying what ``path`` is and what is wrong,
    unless it is a readable microswim result file. Reads only; never changes the file."""

    path = Path(path)
    if not path.exists():
        raise ResultError(f"result file not found: {path}")
    if path.is_dir():
        raise ResultError(f"{path} is a directory, not a result file")
    what = _sniff(path)
    if what is not None:
        raise ResultError(f"cannot open {path} as a microswim result: it {what}")
    size = path.stat().st_size
    try:
        f = h5py.File(path, "r")
    except Exception as e:  # noqa: BLE001 - any HDF5 failure is the file's
        raise ResultError(
            f"cannot open {path} as a microswim result: it is a damaged HDF5 file ({_hdf5_reason(e, size)})"
        ) from None
    with f:
        try:
            _check_contents(f, path, size)
        except ResultError:
            raise
        except Exception as e:  # noqa: BLE001 - an object of the file that HDF5 cannot read is the file's fault
            raise ResultError(
                f"cannot open {path}: it is a damaged microswim result ({_hdf5_reason(e, size)})"
            ) from None


def _check_contents(f, path: Path, size: int) -> None:
    """The checks of :func:`check_result_file` on the open file ``f``: raises ResultError saying what
    it is and what is wrong."""
    try:
        attrs = set(f.attrs.keys())
        keys = list(f.keys())
    except Exception as e:  # noqa: BLE001
        raise ResultError(
            f"cannot open {path} as a microswim result: it is a damaged HDF5 file ({_hdf5_reason(e, size)})"
        ) from None
    if "scenario_toml" not in attrs:
        netcdf = "_NCProperties" in attrs or any(
            _attr_text(f[k].attrs.get("CLASS", "")) == "DIMENSION_SCALE" for k in keys if isinstance(f[k], h5py.Dataset)
        )
        kind = "a netCDF-4 file" if netcdf else "an HDF5 file"
        raise ResultError(
            f"cannot open {path} as a microswim result: it is {kind} from another program "
            f"(no scenario_toml attribute; it holds {_names(keys)})"
        )
    version = _attr_text(f.attrs.get("microswim_version", "unknown"))
    fmt = f.attrs.get("result_format")
    fmt = int(np.asarray(fmt).ravel()[0]) if fmt is not None else 1
    if fmt > RESULT_FORMAT:
        raise ResultError(
            f"cannot open {path}: it is a microswim result of a newer format ({fmt}, "
            f"microswim {version}); this version reads formats up to {RESULT_FORMAT}: upgrade microswim"
        )
    missing = [a for a in _REQUIRED_ATTRS if a not in attrs] + [v for v in _REQUIRED_VARS if v not in keys]
    if missing:
        raise ResultError(
            f"cannot open {path}: it is a microswim result of an older or damaged format "
            f"(microswim {version}) that lacks {_names(missing)}"
        )
    try:  # the scenario the file holds must be text that parses (a flipped bit may break it)
        tomllib.loads(_attr_text(f.attrs["scenario_toml"]).encode("utf-8").decode("utf-8"))
    except (UnicodeError, tomllib.TOMLDecodeError) as e:
        raise ResultError(
            f"cannot open {path}: it is a damaged microswim result whose scenario_toml attribute is not "
            f"readable TOML ({type(e).__name__}: {' '.join(str(e).split())[:120]})"
        ) from None
    try:
        n = int(np.asarray(f.attrs["frames_committed"]).ravel()[0])
        nt = f["time"].shape[0]
        n_body = f["body_kind"].shape[0]
    except Exception as e:  # noqa: BLE001
        raise ResultError(f"cannot open {path}: it is a damaged microswim result ({_hdf5_reason(e, size)})") from None
    if not 0 <= n <= nt:
        raise ResultError(
            f"cannot open {path}: it is a damaged microswim result that says {n} frames are committed but holds {nt}"
        )
    for name in _VARS:
        if name in keys and (
            f[name].shape[0] < n or (f[name].ndim > 1 and _VARS[name][0][0] == "body" and f[name].shape[1] != n_body)
        ):
            raise ResultError(
                f"cannot open {path}: it is a damaged microswim result whose '{name}' has shape "
                f"{f[name].shape} for {n} frames of {n_body} bodies"
            )
