"""Reading a result back: the dataset, its scenario, its tracks table and their export."""

from __future__ import annotations

from pathlib import Path

import h5netcdf
import numpy as np

from ..config import Scenario, scenario_from_toml
from .check import _hdf5_reason, check_result_file
from .layout import ResultError


def _open(path: Path, mode: str) -> h5netcdf.File:
    path = Path(path)
    check_result_file(path)
    try:
        return h5netcdf.File(path, mode)
    except Exception as e:  # noqa: BLE001
        raise ResultError(
            f"cannot open {path} as a microswim result (netCDF-4/HDF5): {_hdf5_reason(e, path.stat().st_size)}"
        ) from None


def open_result(path: str | Path):
    """The result file as an ``xarray.Dataset`` (frames beyond the last committed one dropped).

    A file that is not a readable result raises :class:`ResultError` saying what it is."""
    import xarray as xr  # lazy: 0.30 s at import (measured), not needed to write a result

    check_result_file(path)
    try:
        ds = xr.open_dataset(path, engine="h5netcdf")
    except Exception as e:  # noqa: BLE001
        raise ResultError(
            f"cannot open {path} as a microswim result: xarray cannot read it as netCDF-4 "
            f"({' '.join(str(e).split())[:200]})"
        ) from None
    n = int(ds.attrs.get("frames_committed", ds.sizes["time"]))
    ne = int(ds.attrs.get("events_committed", ds.sizes.get("event", 0)))
    return ds.isel(time=slice(0, n), event=slice(0, ne))


def result_scenario(ds) -> Scenario:
    return scenario_from_toml(str(ds.attrs["scenario_toml"]), source="result file")


def tracks_table(ds):
    """Body trajectories as a trackpy-style table: columns particle, frame, t, x, y, z (um, s)."""
    import pandas as pd  # lazy: 0.20 s at import (measured), not needed to write a result

    pos = ds["position"].values  # (T, B, 3)
    T, B, _ = pos.shape
    t = ds["time"].values
    return (
        pd.DataFrame(
            {
                "particle": np.tile(np.arange(B), T),
                "frame": np.repeat(np.arange(T), B),
                "t": np.repeat(t, B),
                "x": pos[:, :, 0].ravel(),
                "y": pos[:, :, 1].ravel(),
                "z": pos[:, :, 2].ravel(),
            }
        )
        .sort_values(["particle", "frame"], kind="stable")
        .reset_index(drop=True)
    )


def export_tracks(ds, out: str | Path) -> Path:
    """Write :func:`tracks_table` as CSV or Parquet, chosen by the file's suffix."""
    out = Path(out)
    if out.suffix.lower() not in (".csv", ".parquet", ".pq"):
        raise ResultError(f"track table must end in .csv or .parquet, got {out.name}")
    if "position" not in ds:
        raise ResultError("the result has no recorded positions (simulation.record): no tracks to export")
    table = tracks_table(ds)
    if out.suffix.lower() == ".csv":
        table.to_csv(out, index=False)
    elif out.suffix.lower() in (".parquet", ".pq"):
        table.to_parquet(out, index=False)
    else:
        raise ResultError(f"track table must end in .csv or .parquet, got {out.name}")
    return out
