"""TrackMate's files (XML and spots CSV) read as the known tracks they were written from, in
the file's own units or the caller's; 2D decided from POSITION_Z; one named error for each
bad file, in Python, in ``microswim analyze`` and in a calibration's [targets.tracks]."""

from __future__ import annotations

import json
import warnings

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner

from microswim.analysis import AnalysisInputError, as_tracks, synthetic
from microswim.analysis.cli import analyze as analyze_cli
from microswim.analysis.trackmate import (
    TrackFileWarning,
    read_track_file,
    read_trackmate_spots_csv,
    read_trackmate_xml,
)
from microswim.analysis.tracks import TrackFileError
from microswim.calibration import CalibrationError, calibration_from_dict
from microswim.calibration.spec import TracksTarget, read_tracks

DT = 0.05  # s
SPEED = 10.0  # um/s
TRACK_IDS = [3, 7, 12, 20, 21]
#: spots in no track (x, y, z um; frame): TrackMate's unlinked detections
LOOSE = [((1.0, 2.0, 3.0), 0), ((4.0, 5.0, 6.0), 5)]


@pytest.fixture(scope="module")
def known():
    """Straight 3D tracks at SPEED of different lengths and start frames, one with a gap; the
    canonical table (um, s) they must read back as."""
    tr = synthetic.straight_tracks(5, 40, DT, SPEED, np.random.default_rng(5))
    keep = (tr["frame"] >= tr["particle"] * 3) & (tr["frame"] < 40 - tr["particle"] * 4)
    keep &= ~((tr["particle"] == 1) & tr["frame"].isin([10, 11]))  # a gap
    tr = tr[keep].copy()
    tr["particle"] = np.asarray(TRACK_IDS)[tr["particle"].to_numpy()]
    return as_tracks(tr)


def _spots(tracks, loose=LOOSE, flat=False):
    """Rows (spot ID, TRACK_ID or None, x, y, z um, frame) of ``tracks`` and the loose spots."""
    rows = [
        (100 + i, int(r.particle), r.x, r.y, 0.0 if flat else r.z, int(r.frame))
        for i, r in enumerate(tracks.itertuples())
    ]
    rows += [(900 + i, None, *(p[:2]), 0.0 if flat else p[2], f) for i, (p, f) in enumerate(loose)]
    return rows


def write_xml(
    path, tracks, *, space="nm", time="ms", scale=(1e3, 1e3), flat=False, filtered=None, drop=(), loose=LOOSE, dt=DT
):
    """A TrackMate XML file of ``tracks`` (um, s) written in ``space`` / ``time`` units (``scale``:
    file units per um and per s); ``drop``: spot attributes left out."""
    rows = _spots(tracks, loose, flat)
    by_frame = {}
    for sid, _, x, y, z, f in rows:
        attrs = {
            "ID": sid,
            "name": f"ID{sid}",
            "QUALITY": 1.0,
            "POSITION_X": x * scale[0],
            "POSITION_Y": y * scale[0],
            "POSITION_Z": z * scale[0],
            "POSITION_T": f * dt * scale[1],
            "FRAME": f,
            "RADIUS": 0.5,
            "VISIBILITY": 1,
        }
        a = " ".join(f'{k}="{v!r}"' for k, v in attrs.items() if k not in drop)
        by_frame.setdefault(f, []).append(f"        <Spot {a} />")
    spots = "\n".join(
        f'      <SpotsInFrame frame="{f}">\n' + "\n".join(s) + "\n      </SpotsInFrame>"
        for f, s in sorted(by_frame.items())
    )
    tracks_xml = []
    for tid in dict.fromkeys(r[1] for r in rows if r[1] is not None):
        ids = [r[0] for r in rows if r[1] == tid]
        edges = "".join(
            f'<Edge SPOT_SOURCE_ID="{a}" SPOT_TARGET_ID="{b}" LINK_COST="1.0" />' for a, b in zip(ids[:-1], ids[1:])
        )
        tracks_xml.append(f'      <Track name="Track_{tid}" TRACK_ID="{tid}" NUMBER_SPOTS="{len(ids)}">{edges}</Track>')
    kept = (
        ""
        if filtered is None
        else ("    <FilteredTracks>" + "".join(f'<TrackID TRACK_ID="{t}" />' for t in filtered) + "</FilteredTracks>\n")
    )
    path.write_text(
        f"""<?xml version="1.0" encoding="UTF-8"?>
<TrackMate version="7.11.1">
  <Log>made by a test</Log>
  <Model spatialunits="{space}" timeunits="{time}">
    <FeatureDeclarations />
    <AllSpots nspots="{len(rows)}">
{spots}
    </AllSpots>
    <AllTracks>
{chr(10).join(tracks_xml)}
    </AllTracks>
{kept}  </Model>
  <Settings><ImageData filename="movie.tif" timeinterval="{dt * scale[1]}" /></Settings>
</TrackMate>
""",
        encoding="utf-8",
    )
    return path


def write_csv(path, tracks, *, units=("nm", "ms"), scale=(1e3, 1e3), flat=False, columns=None, header_rows=True):
    """TrackMate's spots CSV of ``tracks`` (TrackMate 7 layout: three more header rows, the last
    with the units; ``header_rows=False``: the older one-row header)."""
    cols = columns or [
        "LABEL",
        "ID",
        "TRACK_ID",
        "QUALITY",
        "POSITION_X",
        "POSITION_Y",
        "POSITION_Z",
        "POSITION_T",
        "FRAME",
        "RADIUS",
    ]
    names = {
        "LABEL": ("Label", "Label", ""),
        "ID": ("Spot ID", "Spot ID", ""),
        "TRACK_ID": ("Track ID",) * 2 + ("",),
        "QUALITY": ("Quality", "Quality", "(quality)"),
        "POSITION_X": ("X", "X", f"({units[0]})"),
        "POSITION_Y": ("Y", "Y", f"({units[0]})"),
        "POSITION_Z": ("Z", "Z", f"({units[0]})"),
        "POSITION_T": ("T", "T", f"({units[1]})"),
        "FRAME": ("Frame", "Frame", ""),
        "RADIUS": ("Radius", "R", f"({units[0]})"),
    }
    lines = [",".join(cols)]
    if header_rows:
        lines += [",".join(names[c][i] for c in cols) for i in range(3)]
    for sid, tid, x, y, z, f in _spots(tracks, flat=flat):
        v = {
            "LABEL": f"ID{sid}",
            "ID": sid,
            "TRACK_ID": "" if tid is None else tid,
            "QUALITY": 1.0,
            "POSITION_X": repr(x * scale[0]),
            "POSITION_Y": repr(y * scale[0]),
            "POSITION_Z": repr(z * scale[0]),
            "POSITION_T": repr(f * DT * scale[1]),
            "FRAME": f,
            "RADIUS": 0.5,
        }
        lines.append(",".join(str(v[c]) for c in cols))
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def assert_same(got, want, dims=("x", "y", "z")):
    assert got.attrs["dims"] == tuple(dims)
    assert list(got.columns) == ["particle", "frame", "t", *dims]
    np.testing.assert_array_equal(got["particle"].to_numpy(), want["particle"].to_numpy())
    np.testing.assert_array_equal(got["frame"].to_numpy(), want["frame"].to_numpy())
    for c in ("t", *dims):
        np.testing.assert_allclose(got[c].to_numpy(), want[c].to_numpy(), rtol=1e-12, atol=1e-12, err_msg=c)
    np.testing.assert_allclose(got.attrs["frame_interval_s"], DT, rtol=1e-12)


# ------------------------------------------------------------------------------ reading back the known tracks
def test_xml_in_nm_and_ms_reads_back_the_known_tracks(known, tmp_path):
    path = write_xml(tmp_path / "t.xml", known)
    with pytest.warns(TrackFileWarning, match=r"dropped 2 of \d+ spots that are in no track"):
        got = read_trackmate_xml(path)
    assert_same(got, known)
    src = got.attrs["source"]
    assert src["file_length_unit"] == "nm" and src["file_time_unit"] == "ms"
    assert src["units_from"] == {"length": "file", "time": "file"} and src["dims_from"].startswith("3D")


def test_spots_csv_with_the_units_rows_reads_back_the_known_tracks(known, tmp_path):
    path = write_csv(tmp_path / "spots.csv", known)
    with pytest.warns(TrackFileWarning, match=r"dropped 2 of \d+ spots with no TRACK_ID"):
        got = read_trackmate_spots_csv(path)
    assert_same(got, known)
    with pytest.warns(TrackFileWarning):
        assert_same(read_track_file(path), known)  # detected by its columns


@pytest.mark.parametrize(
    "space, time, scale", [("micron", "sec", (1, 1)), ("µm", "s", (1, 1)), ("mm", "min", (1e-3, 1 / 60))]
)
def test_trackmate_unit_names(known, tmp_path, space, time, scale):
    with pytest.warns(TrackFileWarning):
        got = read_track_file(write_xml(tmp_path / "t.xml", known, space=space, time=time, scale=scale))
    assert_same(got, known)


def test_units_given_override_the_files(known, tmp_path):
    path = write_xml(tmp_path / "t.xml", known)  # nm, ms
    with pytest.warns(TrackFileWarning):
        got = read_track_file(path, length_unit="um", time_unit=1e-3)
    np.testing.assert_allclose(got["x"], known["x"] * 1e3, rtol=1e-12)
    np.testing.assert_allclose(got["t"], known["t"], rtol=1e-12, atol=1e-12)
    assert got.attrs["source"]["units_from"] == {"length": "caller", "time": "caller"}


def test_old_csv_without_units_rows_is_um_and_s_with_a_warning(known, tmp_path):
    path = write_csv(tmp_path / "old.csv", known, scale=(1, 1), header_rows=False)
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        got = read_track_file(path)
    msgs = [str(w.message) for w in rec]
    assert any("no units in the file: positions taken as um and times taken as s" in m for m in msgs), msgs
    assert_same(got, known)
    with pytest.warns(TrackFileWarning, match="dropped"):  # units given: no guess to warn about
        assert_same(
            read_track_file(write_csv(tmp_path / "nm.csv", known, header_rows=False), length_unit="nm", time_unit="ms"),
            known,
        )


def test_filtered_tracks_keep_only_those(known, tmp_path):
    path = write_xml(tmp_path / "t.xml", known, filtered=[3, 12, 21])
    with pytest.warns(TrackFileWarning, match=r"spots of 2 track\(s\) not in FilteredTracks"):
        got = read_track_file(path)
    assert_same(got.reset_index(drop=True), as_tracks(known[known["particle"].isin([3, 12, 21])]))


# ------------------------------------------------------------------------------ 2D: decided from POSITION_Z
def test_two_d_when_z_is_zero_or_missing(known, tmp_path):
    flat = as_tracks(known.drop(columns="z"))
    with pytest.warns(TrackFileWarning):
        got = read_track_file(write_xml(tmp_path / "flat.xml", known, flat=True))
    assert_same(got, flat, dims=("x", "y"))
    assert got.attrs["source"]["dims_from"] == "2D: POSITION_Z is 0 for every spot"
    cols = ["LABEL", "ID", "TRACK_ID", "POSITION_X", "POSITION_Y", "POSITION_T", "FRAME"]
    with pytest.warns(TrackFileWarning):
        got = read_track_file(write_csv(tmp_path / "noz.csv", known, columns=cols))
    assert_same(got, flat, dims=("x", "y"))
    assert got.attrs["source"]["dims_from"] == "2D: no POSITION_Z"


# ------------------------------------------------------------------------------ one named error each
def test_missing_columns_are_named_with_what_is_needed(known, tmp_path):
    path = write_csv(tmp_path / "bad.csv", known, columns=["LABEL", "ID", "TRACK_ID", "POSITION_X", "RADIUS"])
    with pytest.raises(AnalysisInputError) as e:
        read_track_file(path)
    msg = str(e.value)
    assert "lacks column(s) ['POSITION_Y', 'POSITION_T or FRAME']" in msg
    assert "it needs TRACK_ID, POSITION_X, POSITION_Y and POSITION_T or FRAME (POSITION_Z optional)" in msg
    path = write_xml(tmp_path / "bad.xml", known, drop=("POSITION_Y",))
    with pytest.raises(
        AnalysisInputError,
        match=r"the spots lack attribute\(s\) \['POSITION_Y'\]; needed: Spot "
        r"attributes ID, POSITION_X, POSITION_Y and POSITION_T or FRAME",
    ):
        read_track_file(path)


def test_tracks_table_instead_of_spots_gets_a_hint(tmp_path):
    path = tmp_path / "tracks.csv"
    pd.DataFrame({"LABEL": ["Track_0"], "TRACK_ID": [0], "TRACK_DURATION": [3.0], "TRACK_X_LOCATION": [1.0]}).to_csv(
        path, index=False
    )
    with pytest.raises(AnalysisInputError, match="tracks or edges table: export the spots table"):
        read_track_file(path)


def test_pixels_frames_splits_and_bad_values(known, tmp_path):
    with pytest.raises(AnalysisInputError, match=r"positions are in pixels .* give the pixel size as the length unit"):
        read_track_file(write_xml(tmp_path / "px.xml", known, space="pixel", scale=(1, 1e3)))
    with pytest.warns(TrackFileWarning):  # the pixel size given: read
        assert_same(read_track_file(tmp_path / "px.xml", length_unit=1.0), known)
    path = write_xml(tmp_path / "fr.xml", known, time="frame", scale=(1e3, 1 / DT))
    with pytest.raises(AnalysisInputError, match="times are in frames .* give frame_interval"):
        read_track_file(path)
    with pytest.warns(TrackFileWarning):
        assert_same(read_track_file(path, frame_interval=DT), known)
    with pytest.raises(AnalysisInputError, match="unknown length unit 'furlong' in the file"):
        read_track_file(write_xml(tmp_path / "f.xml", known, space="furlong"))
    split = known.copy()
    split.loc[split.index[3], "frame"] = split.loc[split.index[2], "frame"]  # two spots of track 3 at one frame
    with pytest.raises(AnalysisInputError, match=r"track 3 has more than one spot at POSITION_T = .*split or merge"):
        read_track_file(write_xml(tmp_path / "split.xml", split))
    path = write_csv(tmp_path / "text.csv", known)
    lines = path.read_text().splitlines()
    lines[5] = lines[5].replace(lines[5].split(",")[4], "oops", 1)
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(AnalysisInputError, match=r"POSITION_X = 'oops' is not a number at line 6"):
        read_track_file(path)


def test_damaged_or_foreign_files_are_track_file_errors(known, tmp_path):
    path = write_xml(tmp_path / "t.xml", known)
    cut = tmp_path / "cut.xml"
    cut.write_text(path.read_text()[:500])
    with pytest.raises(TrackFileError, match=f"cannot read TrackMate XML {cut}"):
        read_track_file(cut)
    other = tmp_path / "other.xml"
    other.write_text("<svg><g/></svg>")
    with pytest.raises(TrackFileError, match=r"not a TrackMate XML file: its root element is <svg>"):
        read_track_file(other)
    with pytest.raises(TrackFileError, match="is not a track file"):
        read_track_file(tmp_path / "tracks.txt")


# ------------------------------------------------------------------------------ microswim analyze
def test_cli_analyze_reads_a_trackmate_xml(known, tmp_path):
    path = write_xml(tmp_path / "movie.xml", known)
    out = tmp_path / "out"
    res = CliRunner().invoke(analyze_cli, [str(path), "--what", "msd,speed", "-o", str(out), "--no-plots"])
    assert res.exit_code == 0, res.output
    assert "warning: " in res.output and "dropped 2 of" in res.output
    doc = json.loads((out / "summary.json").read_text())
    assert doc["n_tracks"] == 5 and abs(doc["frame_interval_s"] - DT) < 1e-12
    assert abs(doc["speed_mean_um_s"] - SPEED) < 1e-9  # nm and ms read as such: 10 um/s
    assert abs(doc["speed_ballistic_um_s"] - SPEED) < 1e-6


def test_cli_trackmate_errors_are_one_clean_line(known, tmp_path):
    runner = CliRunner()
    bad = write_csv(tmp_path / "bad.csv", known, columns=["TRACK_ID", "POSITION_X", "FRAME"])
    res = runner.invoke(analyze_cli, [str(bad), "-o", str(tmp_path / "o")])
    assert res.exit_code == 1 and "lacks column(s) ['POSITION_Y']" in res.output, res.output  # as for a trackpy table
    assert "Traceback" not in res.output and isinstance(res.exception, SystemExit)
    assert not (tmp_path / "o").exists()  # before anything runs
    cut = tmp_path / "cut.xml"
    cut.write_text(write_xml(tmp_path / "t.xml", known).read_text()[:300])
    res = runner.invoke(analyze_cli, [str(cut), "-o", str(tmp_path / "o")])
    assert res.exit_code == 2 and "cannot read TrackMate XML" in res.output  # a damaged file, as for results
    assert len(res.output.strip().splitlines()) == 1
    flat = write_xml(tmp_path / "flat.xml", known, flat=True)
    res = runner.invoke(analyze_cli, [str(flat), "--what", "tumbles", "-o", str(tmp_path / "o")])
    assert res.exit_code == 1 and "cannot compute tumbles: needs 3D tracks (x, y, z)" in res.output
    res = runner.invoke(analyze_cli, [str(flat), "-o", str(tmp_path / "o2"), "--no-plots"])
    assert res.exit_code == 0, res.output
    summary = json.loads((tmp_path / "o2" / "summary.json").read_text())
    assert summary["measures"] == ["msd", "speed", "turning", "reversal"]


def test_cli_trackpy_tables_are_read_as_before(known, tmp_path):
    # no units given: um and s, as before; given: applied
    path = tmp_path / "tracks.csv"
    scaled = known.assign(t=known["t"] * 1e3, x=known["x"] * 1e3, y=known["y"] * 1e3, z=known["z"] * 1e3)
    scaled.to_csv(path, index=False)
    runner = CliRunner()
    res = runner.invoke(analyze_cli, [str(path), "--what", "speed", "-o", str(tmp_path / "a"), "--no-plots"])
    assert res.exit_code == 0, res.output
    assert abs(json.loads((tmp_path / "a" / "summary.json").read_text())["speed_mean_um_s"] - SPEED) < 1e-9
    res = runner.invoke(
        analyze_cli,
        [
            str(path),
            "--what",
            "speed",
            "-o",
            str(tmp_path / "b"),
            "--no-plots",
            "--length-unit",
            "nm",
            "--time-unit",
            "ms",
        ],
    )
    assert res.exit_code == 0, res.output
    assert abs(json.loads((tmp_path / "b" / "summary.json").read_text())["speed_mean_um_s"] - SPEED) < 1e-9


# ------------------------------------------------------------------------------ calibrate's [targets.tracks]
def test_calibration_reads_trackmate_targets_in_their_own_units(known, tmp_path):
    path = write_csv(tmp_path / "spots.csv", known)
    with pytest.warns(TrackFileWarning):
        assert_same(read_tracks(path, TracksTarget(file="spots.csv")), known)  # nm, ms from the file
    with pytest.warns(TrackFileWarning):
        got = read_tracks(path, TracksTarget(file="spots.csv", length_unit="um"))  # written: overrides
    np.testing.assert_allclose(got["x"], known["x"] * 1e3, rtol=1e-12)
    bad = write_csv(tmp_path / "bad.csv", known, columns=["TRACK_ID", "POSITION_X", "POSITION_T"])
    with pytest.raises(
        CalibrationError,
        match=r"targets.tracks.file .*bad.csv: TrackMate spots CSV .* lacks "
        r"column\(s\) \['POSITION_Y'\]",
    ):
        read_tracks(bad, TracksTarget(file="bad.csv"))


def test_calibration_file_with_a_trackmate_target(tmp_path):
    # 6 straight 2D tracks of 101 frames at 100 frames/s in nm and ms, as a base scenario records them
    tr = synthetic.straight_tracks(6, 101, 0.01, SPEED, np.random.default_rng(1), dims=2).assign(z=0.0)
    write_xml(tmp_path / "movie.xml", as_tracks(tr), flat=True, loose=[], dt=0.01)
    base = {
        "simulation": {"duration": 5.0, "dt": 0.001, "record_interval": 0.01, "seed": 1, "record": ["position"]},
        "microswimmers": [{"count": 5, "radius": 1.1, "bacteria": 1}],
    }
    cal = {
        "name": "c",
        "base": base,
        "statistics": ["speed_mean_um_s"],
        "parameters": {"microswimmers.0.propulsion.run_force": {"prior": "uniform", "low": 0.1, "high": 0.6}},
        "targets": {"tracks": {"file": "movie.xml", "bootstrap": 20}},
    }
    c = calibration_from_dict(cal, source="cal.toml", folder=tmp_path)
    assert c.target_values["speed_mean_um_s"] == pytest.approx(SPEED, rel=1e-9) and c.data.dims == 2
    cal["statistics"] = ["speed_mean_um_s", "helix_radius_um"]
    with pytest.raises(CalibrationError, match=r"the target tracks are 2D: statistic 'helix_radius_um' needs 3D"):
        calibration_from_dict(cal, source="cal.toml", folder=tmp_path)
