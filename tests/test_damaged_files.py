"""Damaged and foreign files given to info, export, plot, analyze and run --resume: one line
saying what the file is and what is wrong, exit status 2, no traceback, the file unchanged and nothing written."""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
import warnings

import h5py
import numpy as np
import pytest
import xarray as xr
from click.testing import CliRunner

from microswim.cli import main
from microswim.config import scenario_from_dict
from microswim.io import partial_path
from microswim.runner import run_scenario

SMALL = {
    "name": "damaged-test",
    "simulation": {"duration": 1.0, "dt": 0.01, "record_interval": 0.1, "seed": 4},
    "environment": {"box": {"high": [40.0, 40.0, 20.0]}},
    "microswimmers": [{"count": 3, "radius": 1.5, "bacteria": 2}],
    "free_bacteria": [{"count": 4}],
}


@pytest.fixture(scope="module")
def good(tmp_path_factory):
    return run_scenario(scenario_from_dict(SMALL), tmp_path_factory.mktemp("good") / "good.nc", progress=False)


def _older(path):  # a result from before frames_committed (format 0 of this test's invention)
    with h5py.File(path, "a") as f:
        del f.attrs["frames_committed"]
        del f.attrs["result_format"]


def _newer(path):
    with h5py.File(path, "a") as f:
        f.attrs["result_format"] = np.array([99], np.int64)


def _no_step(path):  # resumable files need the checkpoint's step
    with h5py.File(path, "a") as f:
        del f["checkpoint"].attrs["step"]


def _damaged_frames(path):
    with h5py.File(path, "a") as f:
        f.attrs["frames_committed"] = np.array([10_000], np.int64)


def make(kind: str, good, d):
    """The damaged or foreign file ``kind`` in ``d``, and a fragment its error must contain."""
    p = d / f"{kind}.nc"
    data = good.read_bytes()
    if kind == "zero":
        p.write_bytes(b"")
        return p, "is empty (0 bytes"
    if kind.startswith("truncated"):
        frac = {"truncated_head": 0.001, "truncated_half": 0.5, "truncated_tail": 0.999}[kind]
        p.write_bytes(data[: max(1, int(len(data) * frac))])
        return p, "damaged HDF5 file (truncated:"
    if kind == "random":
        p.write_bytes(np.random.default_rng(7).bytes(20_000))
        return p, "not an HDF5/netCDF-4 file"
    if kind == "text":
        p.write_text("time,x,y\n0,1,2\n")
        return p, "is a text file"
    if kind == "netcdf3":
        p.write_bytes(b"CDF\x01" + bytes(60))
        return p, "netCDF-3 (classic)"
    if kind == "other_hdf5":
        with h5py.File(p, "w") as f:
            f["images"] = np.zeros((3, 4, 4))
            f.attrs["instrument"] = "microscope"
        return p, "an HDF5 file from another program (no scenario_toml attribute; it holds images)"
    if kind == "other_netcdf":
        xr.Dataset({"temperature": ("x", np.arange(5.0))}).to_netcdf(p, engine="h5netcdf")
        return p, "a netCDF-4 file from another program"
    shutil.copy(good, p)
    if kind == "older":
        _older(p)
        return p, "older or damaged format (microswim"
    if kind == "newer":
        _newer(p)
        return p, "newer format (99"
    if kind == "bad_frames":
        _damaged_frames(p)
        return p, "says 10000 frames are committed but holds 11"
    raise AssertionError(kind)


KINDS = [
    "zero",
    "truncated_head",
    "truncated_half",
    "truncated_tail",
    "random",
    "text",
    "netcdf3",
    "other_hdf5",
    "other_netcdf",
    "older",
    "newer",
    "bad_frames",
]
COMMANDS = {
    "info": lambda p, d: ["info", str(p)],
    "export": lambda p, d: ["export", str(p), "-o", str(d / "tracks.csv")],
    "plot": lambda p, d: ["plot", str(p), "-o", str(d / "tracks.png")],
    "resume": lambda p, d: ["run", "--resume", str(p), "--no-progress"],
    "analyze": lambda p, d: ["analyze", str(p), "-o", str(d / "analysis"), "--no-plots"],
}


def _digest(p):
    return hashlib.sha256(p.read_bytes()).hexdigest()


@pytest.mark.parametrize("kind", KINDS)
def test_damaged_or_foreign_file_is_one_clear_line(kind, good, tmp_path):
    path, fragment = make(kind, good, tmp_path)
    before = _digest(path)
    cli = CliRunner()
    for name, args in COMMANDS.items():
        r = cli.invoke(main, args(path, tmp_path))
        expected = 2
        assert r.exit_code == expected, (name, r.output)
        assert isinstance(r.exception, SystemExit), (name, r.exception)  # not an uncaught exception
        lines = r.output.strip().splitlines()
        assert len(lines) == 1 and lines[0].lower().startswith("error: "), (name, r.output)
        assert fragment in lines[0] and str(path) in lines[0], (name, lines[0])
        assert "Traceback" not in r.output
        assert _digest(path) == before, name  # nothing overwritten
        assert not partial_path(path).exists()
    for out in ("tracks.csv", "tracks.png", "analysis"):
        assert not (tmp_path / out).exists(), out


def test_resume_of_a_checkpoint_without_its_step(good, tmp_path):
    p = tmp_path / "nostep.nc"
    shutil.copy(good, p)
    _no_step(p)
    before = _digest(p)
    r = CliRunner().invoke(main, ["run", "--resume", str(p), "--no-progress"])
    assert r.exit_code == 2 and "its checkpoint has no step" in r.output, r.output
    assert _digest(p) == before


def test_a_real_process_prints_no_traceback(good, tmp_path):
    """The same through a real ``microswim`` process (stderr, exit status), for two kinds."""
    for kind in ("truncated_half", "other_netcdf"):
        path, fragment = make(kind, good, tmp_path)
        for args in (["info", str(path)], ["run", "--resume", str(path), "--no-progress"]):
            proc = subprocess.run(
                [sys.executable, "-m", "microswim", *args], capture_output=True, text=True, timeout=120
            )
            assert proc.returncode == 2, proc.stderr
            assert proc.stderr.strip().count("\n") == 0 and fragment in proc.stderr, proc.stderr
            assert "Traceback" not in proc.stderr


def test_the_good_file_still_reads(good):
    """The control: the same commands accept the undamaged file."""
    r = CliRunner().invoke(main, ["info", str(good)])
    assert r.exit_code == 0 and "status:            complete" in r.output


FLIPS = int(os.environ.get("MICROSWIM_FUZZ_FLIPS", "24"))


def test_bit_flipped_result_files_give_a_result_or_one_clear_line(good, tmp_path):
    """A good result file with 1-8 bits flipped at random places (seeded; the HDF5 superblock and
    object headers included): info and analyze either read it (a flip in the data gives other
    numbers, a valid result) or say in one line what is wrong (exit status 2 for a damaged file, 1 for
    analyze's named error on tracks it cannot use, e.g. a position of 1e77 um); never a traceback."""
    rng = np.random.default_rng(13)
    data = bytearray(good.read_bytes())
    cli = CliRunner()
    outcomes = {0: 0, 2: 0}
    for case in range(FLIPS):
        b = bytearray(data)
        for _ in range(int(rng.integers(1, 9))):
            i = int(rng.integers(0, len(b) if case % 2 else min(len(b), 4096)))  # every other case: the metadata
            b[i] ^= 1 << int(rng.integers(0, 8))
        p = tmp_path / f"flip{case}.nc"
        p.write_bytes(bytes(b))
        for args in (["info", str(p)], ["analyze", str(p), "-o", str(tmp_path / f"a{case}"), "--no-plots"]):
            with warnings.catch_warnings():  # a flipped exponent bit in the data makes huge positions, whose
                warnings.simplefilter("ignore", RuntimeWarning)  # fits overflow: a (garbage) result, as asked
                r = cli.invoke(main, args)
            # 2: a damaged file (info, analyze); 1: analyze's named error for tracks it cannot use
            assert r.exit_code in (0, 1, 2), (case, args[0], r.output[-2000:], r.exception)
            assert r.exception is None or isinstance(r.exception, SystemExit), (case, args[0], repr(r.exception))
            assert "Traceback" not in r.output
            if r.exit_code:
                lines = r.output.strip().splitlines()
                assert lines and lines[-1].lower().startswith("error"), (case, args[0], r.output)
            outcomes[r.exit_code] = outcomes.get(r.exit_code, 0) + 1
    assert sum(outcomes.values()) == 2 * FLIPS
