"""Track files as labs export them: TrackMate's XML and spots CSV, and the one reader of track
files that ``microswim analyze`` and ``microswim calibrate`` share (:func:`read_track_file`).

TrackMate (Tinevez et al., Methods 2017; the Fiji tracker) writes

- an XML file, ``<TrackMate><Model spatialunits=".." timeunits="..">``, whose
  ``AllSpots/SpotsInFrame/Spot`` elements carry ``ID``, ``POSITION_X``, ``POSITION_Y``,
  ``POSITION_Z``, ``POSITION_T`` and ``FRAME`` as attributes, and whose
  ``AllTracks/Track[TRACK_ID]/Edge`` elements link spots (``SPOT_SOURCE_ID`` ->
  ``SPOT_TARGET_ID``): a spot's track is the track of an edge that names it.
  ``FilteredTracks/TrackID`` lists the tracks kept by TrackMate's track filters; when it is
  there, only those tracks are read (what TrackMate's own exports do);
- a spots CSV ("Export spots to CSV", or the spots table's "Export to CSV"): one row per spot
  with columns ``TRACK_ID``, ``POSITION_X``, ``POSITION_Y``, ``POSITION_Z`` (optional),
  ``POSITION_T`` and/or ``FRAME`` (other columns are ignored). TrackMate 7 and later write three
  more header rows after the first (feature names, short names, units such as
  ``(micron)``, ``(sec)``); they are detected (rows whose ``POSITION_X`` is not a number) and
  skipped, and the units are read from the units row.

Both readers return the canonical tracks table of :func:`microswim.analysis.as_tracks`
(``particle`` = TrackMate's ``TRACK_ID``; ``frame``, ``t`` in s; ``x, y[, z]`` in um), with
``attrs["source"]``, a dict saying what was read: the format, the file's units, the units used,
how the dimension was decided and how many spots were dropped.

Units: a length or time unit given by the caller (``length_unit``, ``time_unit``: a name of
:data:`~microswim.analysis.tracks.LENGTH_UNITS` / :data:`~microswim.analysis.tracks.TIME_UNITS`
or the size of one unit in um / s) overrides the file's own. Otherwise the file's are used:
TrackMate's names (``micron``, ``µm``, ``um``, ``nm``, ``mm``, ``sec``, ``s``, ``ms``, ``min``,
``h``, ...; :data:`LENGTH_NAMES`, :data:`TIME_NAMES`) are mapped to those tables. ``pixel``
(an image without a spatial calibration) is an error that asks for the pixel size as the length
unit; time unit ``frame`` (no frame interval in the image) takes the spots' ``FRAME`` and needs
``frame_interval``. A spots CSV without a units row is read in um and s, with a warning.

Dimension: the tracks are 2D (``x, y``) when the file has no ``POSITION_Z`` or when
``POSITION_Z`` is exactly 0 for every spot read (TrackMate writes 0 for a 2D image); otherwise
3D. 2D tracks give the measures that need no third dimension (MSD with d = 2, speeds); the
others are named errors of :func:`microswim.analysis.analyze` (:mod:`.measures`).

Spots that are in no track (TrackMate's unlinked spots: no edge names them; an empty
``TRACK_ID`` in the CSV) are dropped, with their count in a :class:`TrackFileWarning`. A track
with two spots at the same time (TrackMate's track splitting or merging) is an error: the
analysis needs one position per track and frame.

Errors: :class:`~microswim.analysis.tracks.TrackFileError` for a file that cannot be read or is
not what it claims; :class:`~microswim.analysis.tracks.AnalysisInputError` for one that lacks a
needed column or attribute (the message names the missing ones and what is needed), or holds
a value that is not a number.
"""

from __future__ import annotations

import re
import warnings
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pandas as pd

from .tracks import LENGTH_UNITS, TIME_UNITS, AnalysisInputError, TrackFileError, as_tracks

__all__ = [
    "LENGTH_NAMES",
    "TIME_NAMES",
    "TRACK_FILE_SUFFIXES",
    "TrackFileWarning",
    "is_trackmate_csv",
    "read_track_file",
    "read_trackmate_spots_csv",
    "read_trackmate_xml",
]

#: TrackMate's length-unit names -> a key of LENGTH_UNITS ("pixel": no calibration, an error)
LENGTH_NAMES = {
    **dict.fromkeys(
        ("um", "µm", "μm", "micron", "microns", "micrometer", "micrometers", "micrometre", "micrometres"), "um"
    ),
    **dict.fromkeys(("nm", "nanometer", "nanometers", "nanometre", "nanometres"), "nm"),
    **dict.fromkeys(("mm", "millimeter", "millimeters", "millimetre", "millimetres"), "mm"),
    **dict.fromkeys(("m", "meter", "meters", "metre", "metres"), "m"),
    **dict.fromkeys(("pixel", "pixels", "px"), "pixel"),
}
#: TrackMate's time-unit names -> a key of TIME_UNITS ("frame": no frame interval, needs one)
TIME_NAMES = {
    **dict.fromkeys(("s", "sec", "secs", "second", "seconds"), "s"),
    **dict.fromkeys(("ms", "msec", "millisecond", "milliseconds"), "ms"),
    **dict.fromkeys(("min", "mins", "minute", "minutes"), "min"),
    **dict.fromkeys(("h", "hr", "hrs", "hour", "hours"), "h"),
    **dict.fromkeys(("frame", "frames"), "frame"),
}

#: suffix -> what :func:`read_track_file` reads from it
TRACK_FILE_SUFFIXES = {
    ".csv": "a track table (particle, t or frame, x, y[, z]) or TrackMate's spots CSV",
    ".parquet": "a track table",
    ".pq": "a track table",
    ".xml": "TrackMate's XML",
}

#: what a TrackMate file must give, for the messages
NEEDED = "TRACK_ID, POSITION_X, POSITION_Y and POSITION_T or FRAME (POSITION_Z optional)"
XML_NEEDED = (
    "Spot attributes ID, POSITION_X, POSITION_Y and POSITION_T or FRAME (POSITION_Z optional), "
    "and Track/Edge elements with SPOT_SOURCE_ID, SPOT_TARGET_ID"
)
#: spot feature -> column of the tracks table
COLUMNS = {"POSITION_X": "x", "POSITION_Y": "y", "POSITION_Z": "z", "POSITION_T": "t", "FRAME": "frame"}


class TrackFileWarning(UserWarning):
    """Something a track reader did that the user should know (spots dropped, units assumed)."""


def _one_line(err) -> str:
    return " ".join(str(err).split())


def _unit_key(name, names, kind, where):
    """The key of ``names`` for the unit string ``name`` of the file (parentheses, case and
    spaces ignored); AnalysisInputError for one that is not known."""
    key = str(name).strip().strip("()").strip()
    found = names.get(key, names.get(key.lower()))
    if found is None:
        flag = "--length-unit" if kind == "length" else "--time-unit"
        raise AnalysisInputError(
            f"{where}: unknown {kind} unit {name!r} in the file; give the {kind} unit yourself "
            f"({kind}_unit, {flag}: one of {sorted(LENGTH_UNITS if kind == 'length' else TIME_UNITS)} "
            f"or the size of one unit in {'um' if kind == 'length' else 's'})"
        )
    return found


def _dims(raw):
    """(raw without an all-zero z, how the dimension was decided)."""
    if "z" not in raw.columns:
        return raw, "2D: no POSITION_Z"
    if (raw["z"] == 0).all():
        return raw.drop(columns="z"), "2D: POSITION_Z is 0 for every spot"
    return raw, "3D: POSITION_Z varies"


def _length_unit(length_unit, file_length, where, notes):
    """The length unit: the caller's, else the file's (pixels refused), else um (noted)."""
    if length_unit is not None:
        return length_unit
    if file_length is None:
        notes.append("positions taken as um")
        return "um"
    lu = _unit_key(file_length, LENGTH_NAMES, "length", where)
    if lu == "pixel":
        raise AnalysisInputError(
            f"{where}: positions are in pixels (the image had no spatial calibration); give the "
            f"pixel size as the length unit (length_unit, --length-unit: um per pixel, e.g. 0.16)"
        )
    return lu


def _time_unit(raw, time_unit, file_time, frame_interval, where, notes):
    """(raw, the time unit): the caller's, else the file's (frames: FRAME and a frame interval), else s."""
    if time_unit is not None:
        return raw, time_unit
    if file_time is None:
        if "t" in raw.columns:
            notes.append("times taken as s")
        return raw, "s"
    tu = _unit_key(file_time, TIME_NAMES, "time", where)
    if tu != "frame":
        return raw, tu
    # POSITION_T counts frames: use FRAME (or it) and a frame interval
    if "frame" not in raw.columns:
        raw = raw.rename(columns={"t": "frame"})
    raw = raw.drop(columns=[c for c in ("t",) if c in raw.columns])
    if frame_interval is None:
        raise AnalysisInputError(
            f"{where}: times are in frames (the image had no frame interval); give "
            f"frame_interval (--frame-interval: time between frames, in s or the time unit)"
        )
    return raw, "s"


def _refuse_splits(raw, where):
    """AnalysisInputError when a track has two spots at one time (TrackMate's split or merge)."""
    when = "t" if "t" in raw.columns else "frame"
    if when not in raw.columns:
        return
    dup = raw.duplicated(["particle", when])
    if dup.any():
        p, v = raw.loc[dup, "particle"].iloc[0], raw.loc[dup, when].iloc[0]
        p = p.item() if isinstance(p, np.generic) else p
        raise AnalysisInputError(
            f"{where}: track {p!r} has more than one spot at {'POSITION_T' if when == 't' else 'FRAME'} = "
            f"{float(v):.10g} (a split or merge; {int(dup.sum())} such spot(s) in all): the analysis needs one "
            f"spot per track and time; turn off track splitting and merging in TrackMate's tracker"
        )


def _finish(raw, where, fmt, file_length, file_time, length_unit, time_unit, frame_interval, dropped):
    """The canonical tracks table of the raw TrackMate spots ``raw`` (particle, x, y[, z][, t][,
    frame] in the file's units): units resolved, dimension decided, splits refused."""
    notes = []
    raw, dims_from = _dims(raw)
    lu = _length_unit(length_unit, file_length, where, notes)
    raw, tu = _time_unit(raw, time_unit, file_time, frame_interval, where, notes)
    if notes:
        warnings.warn(
            f"{where}: no units in the file: {' and '.join(notes)} (give length_unit / time_unit otherwise)",
            TrackFileWarning,
            stacklevel=3,
        )
    _refuse_splits(raw, where)
    if dropped:
        warnings.warn(f"{where}: dropped {'; '.join(dropped)}", TrackFileWarning, stacklevel=3)
    out = as_tracks(raw, length_unit=lu, time_unit=tu, frame_interval=frame_interval)

    def origin(given, found):
        return "caller" if given is not None else ("file" if found is not None else "assumed")

    out.attrs["source"] = {
        "format": fmt,
        "file_length_unit": file_length,
        "file_time_unit": file_time,
        "units_from": {"length": origin(length_unit, file_length), "time": origin(time_unit, file_time)},
        "dims_from": dims_from,
        "dropped": list(dropped),
    }
    return out


def _numbers(values, name, where, label):
    """float64 of the strings ``values`` (None or "" missing); AnalysisInputError naming the first
    value that is not a number (``label(i)`` says where row i is)."""
    s = pd.Series(values, dtype=object)
    num = pd.to_numeric(s, errors="coerce")
    bad = num.isna().to_numpy()
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        v = s.iloc[i]
        what = "is missing" if v is None or str(v).strip() == "" else f"= {v!r} is not a number"
        raise AnalysisInputError(f"{where}: {name} {what} at {label(i)} ({int(bad.sum())} such value(s) in all)")
    return num.to_numpy(dtype=np.float64)


def _particles(ids):
    """Track identifiers as int64 when they all are integers (TrackMate's), else as given."""
    num = pd.to_numeric(pd.Series(ids, dtype=object), errors="coerce")
    if num.notna().all() and np.all(num == np.round(num)):
        return num.to_numpy().astype(np.int64)
    return np.asarray(ids, dtype=object)


# ---------------------------------------------------------------------------------------- XML
def _tracked(ids, track_of, filtered):
    """(TRACK_ID per spot (object array, None outside tracks), the mask of spots kept (in a track
    and, when the file has FilteredTracks, in one of them), what was dropped in words)."""
    n = len(ids)
    tid = np.array([track_of.get(i) for i in ids], dtype=object)
    keep = np.array([t is not None for t in tid])
    dropped = []
    if not keep.all():
        dropped.append(f"{int((~keep).sum())} of {n} spots that are in no track")
    if filtered is not None:
        kept = np.array([t in filtered for t in tid]) & keep
        if (keep & ~kept).any():
            nt = len({t for t, k, f in zip(tid, keep, kept) if k and not f})
            dropped.append(f"{int((keep & ~kept).sum())} spots of {nt} track(s) not in FilteredTracks")
        keep = kept
    return tid, keep, dropped


class _XmlSpots:
    """The spots, their tracks and the Model's units of a TrackMate XML file, gathered from the
    ``start`` and ``end`` events of :func:`xml.etree.ElementTree.iterparse` (elements cleared as
    they are read, so that big files stream)."""

    def __init__(self, path):
        self.path = path
        self.ids, self.feats = [], {k: [] for k in COLUMNS}
        self.track_of = {}  # spot ID -> TRACK_ID of an edge naming it
        self.filtered = None  # TRACK_IDs of FilteredTracks, when the element is there
        self.model = self.track = self.root = None
        self.inside = {"AllSpots": False, "AllTracks": False, "FilteredTracks": False}
        self.seen_spots = False

    def start(self, elem):
        tag = elem.tag
        if self.root is None:
            self.root = tag
            if tag != "TrackMate":
                raise TrackFileError(
                    f"{self.path} is not a TrackMate XML file: its root element is <{tag}>, not <TrackMate>"
                )
        elif tag == "Model":
            self.model = dict(elem.attrib)
        elif tag in self.inside:
            self.inside[tag] = True
            self.seen_spots |= tag == "AllSpots"
            if tag == "FilteredTracks":
                self.filtered = set()
        elif tag == "Track" and self.inside["AllTracks"]:
            self.track = elem.get("TRACK_ID")

    def end(self, elem):
        tag = elem.tag
        if tag == "Spot" and self.inside["AllSpots"]:
            self.ids.append(elem.get("ID"))
            for k, v in self.feats.items():
                v.append(elem.get(k))
            elem.clear()
        elif tag == "Edge" and self.track is not None:
            for key in ("SPOT_SOURCE_ID", "SPOT_TARGET_ID"):
                sid = elem.get(key)
                if sid is not None:
                    self.track_of[sid] = self.track
            elem.clear()
        elif tag == "Track":
            self.track = None
            elem.clear()
        elif tag == "TrackID" and self.inside["FilteredTracks"] and elem.get("TRACK_ID") is not None:
            self.filtered.add(elem.get("TRACK_ID"))
        elif tag == "SpotsInFrame":
            elem.clear()
        elif tag in self.inside:
            self.inside[tag] = False


def read_trackmate_xml(path, *, length_unit=None, time_unit=None, frame_interval=None):
    """Tracks of a TrackMate XML file (see the module docstring), in um and s.

    Parameters
    ----------
    path : the ``.xml`` file TrackMate saved (read incrementally, for big files).
    length_unit : str or float, optional
        Unit of the positions, overriding the Model's ``spatialunits`` (names of
        :data:`~microswim.analysis.tracks.LENGTH_UNITS` or um per unit).
    time_unit : str or float, optional
        Unit of ``POSITION_T`` and ``frame_interval``, overriding the Model's ``timeunits``
        (names of :data:`~microswim.analysis.tracks.TIME_UNITS` or s per unit).
    frame_interval : float, optional
        Time between frames (time unit; s when the file's time unit is ``frame``): needed when
        the times are in frames; otherwise it fixes the frame interval ``as_tracks`` would infer.

    Returns
    -------
    pandas.DataFrame
        Canonical tracks table (``particle`` = TRACK_ID; ``frame``, ``t`` in s, ``x, y[, z]`` in
        um) with ``attrs["source"]`` (see the module docstring).

    Raises
    ------
    TrackFileError : not XML, or not a TrackMate file (no ``TrackMate/Model/AllSpots``).
    AnalysisInputError : spots lacking a needed attribute, values that are not numbers, no spot
        in a track, pixel units, a split or merging track, or what :func:`as_tracks` refuses.
    """
    path = Path(path)
    where = f"TrackMate XML {path}"
    x = _XmlSpots(path)
    try:
        for event, elem in ET.iterparse(str(path), events=("start", "end")):
            (x.start if event == "start" else x.end)(elem)
    except ET.ParseError as err:
        raise TrackFileError(f"cannot read {where}: {_one_line(err)}") from None
    except OSError as err:
        raise TrackFileError(f"cannot read {where}: {_one_line(err)}") from None
    if x.model is None or not x.seen_spots:
        raise TrackFileError(f"{path} is not a TrackMate XML file: it has no Model/AllSpots element")
    ids, feats, track_of, filtered, model = x.ids, x.feats, x.track_of, x.filtered, x.model
    n = len(ids)
    if n == 0:
        raise AnalysisInputError(f"{where}: no spots (AllSpots is empty)")

    present = {k for k, v in feats.items() if any(x is not None for x in v)}
    missing = [
        k
        for k in ("ID", "POSITION_X", "POSITION_Y")
        if not (any(i is not None for i in ids) if k == "ID" else k in present)
    ]
    if not present & {"POSITION_T", "FRAME"}:
        missing.append("POSITION_T or FRAME")
    if missing:
        raise AnalysisInputError(f"{where}: the spots lack attribute(s) {missing}; needed: {XML_NEEDED}")
    if not track_of:
        raise AnalysisInputError(
            f"{where}: no spot is in a track ({n} spots, no Track/Edge links them); needed: {XML_NEEDED}"
        )

    tid, keep, dropped = _tracked(ids, track_of, filtered)
    if not keep.any():
        raise AnalysisInputError(f"{where}: no spot is left in a track that FilteredTracks keeps")
    idx = np.flatnonzero(keep)
    ids_kept = [ids[i] for i in idx]

    def label(i):
        return f"spot ID {ids_kept[i]!r}"

    raw = pd.DataFrame({"particle": _particles(tid[idx])})
    for k, col in COLUMNS.items():
        if k in present:
            raw[col] = _numbers([feats[k][i] for i in idx], k, where, label)
    return _finish(
        raw,
        where,
        "TrackMate XML",
        model.get("spatialunits"),
        model.get("timeunits"),
        length_unit,
        time_unit,
        frame_interval,
        dropped,
    )


# ---------------------------------------------------------------------------------------- CSV
def _is_number(v) -> bool:
    try:
        float(v)
    except (TypeError, ValueError):
        return False
    return str(v).strip() != ""


def is_trackmate_csv(path) -> bool:
    """Whether the CSV file's header names TrackMate's spot columns (``TRACK_ID`` or
    ``POSITION_X``); False for a file pandas cannot read (the reader then says why)."""
    try:
        cols = pd.read_csv(path, nrows=0).columns
    except Exception:  # noqa: BLE001 - read again by the caller, which names the problem
        return False
    return "TRACK_ID" in cols or "POSITION_X" in cols


def read_trackmate_spots_csv(path, *, length_unit=None, time_unit=None, frame_interval=None):
    """Tracks of TrackMate's spots CSV (see the module docstring), in um and s.

    Parameters
    ----------
    path : the ``.csv`` file (columns TRACK_ID, POSITION_X, POSITION_Y, optional POSITION_Z,
        POSITION_T and/or FRAME; any others ignored; TrackMate 7's three extra header rows
        detected and skipped).
    length_unit, time_unit : str or float, optional
        Units of the positions and of POSITION_T / ``frame_interval``, overriding the units row
        (see :func:`read_trackmate_xml`); without either, a file with no units row is read in
        um and s (with a :class:`TrackFileWarning`).
    frame_interval : float, optional
        Time between frames (time unit): needed for a file with FRAME and no POSITION_T, or with
        times in frames.

    Returns
    -------
    pandas.DataFrame: the canonical tracks table, ``attrs["source"]`` as for the XML.

    Raises
    ------
    TrackFileError : a file pandas cannot read.
    AnalysisInputError : missing columns (all of them named, with what is needed), values that
        are not numbers, no spot in a track, pixel units, a split or merging track, or what
        :func:`as_tracks` refuses.
    """
    path = Path(path)
    where = f"TrackMate spots CSV {path}"
    try:
        head = pd.read_csv(path, nrows=4, dtype=str, keep_default_na=False)
    except Exception as err:  # noqa: BLE001 - a damaged or foreign file: one line, no traceback
        raise TrackFileError(f"cannot read track table {path}: {_one_line(err)}") from None
    cols = list(head.columns)
    missing = [c for c in ("TRACK_ID", "POSITION_X", "POSITION_Y") if c not in cols]
    if "POSITION_T" not in cols and "FRAME" not in cols:
        missing.append("POSITION_T or FRAME")
    if missing:
        hint = (
            " (this looks like TrackMate's tracks or edges table: export the spots table)"
            if "TRACK_ID" in cols and "POSITION_X" not in cols
            else ""
        )
        raise AnalysisInputError(f"{where} lacks column(s) {missing}; it needs {NEEDED}{hint}; it has {cols}")
    extra = 0
    for v in head["POSITION_X"].tolist()[:3]:  # header rows: a POSITION_X that is text, not a number
        if _is_number(v) or not str(v).strip():
            break
        extra += 1
    units = None
    rows = [head.iloc[i] for i in range(extra)]
    paren = [r for r in rows if re.fullmatch(r"\(.*\)", str(r["POSITION_X"]).strip())]
    if paren:
        units = paren[0]
    elif extra == 3:
        units = rows[2]

    def unit_of(col):
        v = str(units[col]).strip() if units is not None and col in cols else ""
        return v or None

    file_length, file_time = unit_of("POSITION_X"), unit_of("POSITION_T")

    use = [c for c in ("TRACK_ID", *COLUMNS) if c in cols]
    try:
        df = pd.read_csv(path, skiprows=range(1, extra + 1), usecols=use, dtype=str, keep_default_na=False)
    except Exception as err:  # noqa: BLE001
        raise TrackFileError(f"cannot read track table {path}: {_one_line(err)}") from None
    if len(df) == 0:
        raise AnalysisInputError(f"{where}: no spots (no rows after the header)")
    tid = df["TRACK_ID"].str.strip()
    keep = ~tid.str.lower().isin(["", "none", "nan"]).to_numpy()
    dropped = [f"{int((~keep).sum())} of {len(df)} spots with no TRACK_ID (in no track)"] if not keep.all() else []
    if not keep.any():
        raise AnalysisInputError(f"{where}: no spot has a TRACK_ID ({len(df)} spots, none in a track)")
    lines = np.flatnonzero(keep) + 2 + extra  # 1-based file lines of the kept rows

    def label(i):
        return f"line {lines[i]}"

    raw = pd.DataFrame({"particle": _particles(tid[keep].tolist())})
    for k, col in COLUMNS.items():
        if k in cols:
            raw[col] = _numbers(df.loc[keep, k].tolist(), k, where, label)
    return _finish(
        raw, where, "TrackMate spots CSV", file_length, file_time, length_unit, time_unit, frame_interval, dropped
    )


# ---------------------------------------------------------------------------------------- any track file
def read_track_file(path, *, length_unit=None, time_unit=None, frame_interval=None):
    """The tracks of a track file, in canonical form (um, s): what ``microswim analyze`` and a
    calibration's ``[targets.tracks]`` read.

    Parameters
    ----------
    path : ``.csv`` (a trackpy-layout table, or TrackMate's spots CSV when its header has
        ``TRACK_ID`` or ``POSITION_X``), ``.parquet`` / ``.pq`` (a trackpy-layout table) or
        ``.xml`` (TrackMate).
    length_unit, time_unit : str or float, optional
        Units of the file (see :func:`microswim.analysis.as_tracks`); they override a TrackMate
        file's own. None: a TrackMate file's own, and um and s for a trackpy-layout table.
    frame_interval : float, optional
        Time between frames (time unit), for a table with frames and no times.

    Returns
    -------
    pandas.DataFrame: the canonical tracks table of :func:`microswim.analysis.as_tracks`
    (``attrs["frame_interval_s"]``, ``attrs["dims"]``; ``attrs["source"]`` for TrackMate).

    Raises
    ------
    TrackFileError : an unknown suffix or a file that cannot be read.
    AnalysisInputError : a table the analysis cannot use (the message names what is wrong).
    """
    path = Path(path)
    suffix = path.suffix.lower()
    units = {"length_unit": length_unit, "time_unit": time_unit, "frame_interval": frame_interval}
    if suffix == ".xml":
        return read_trackmate_xml(path, **units)
    if suffix == ".csv" and is_trackmate_csv(path):
        return read_trackmate_spots_csv(path, **units)
    if suffix not in TRACK_FILE_SUFFIXES:
        raise TrackFileError(
            f"{path.name} is not a track file: expected a track table (.csv, .parquet) or "
            f"a TrackMate file (.xml, or its spots .csv)"
        )
    try:
        df = pd.read_csv(path) if suffix == ".csv" else pd.read_parquet(path)
    except Exception as err:  # noqa: BLE001 - a damaged or foreign file: one line, no traceback
        raise TrackFileError(f"cannot read track table {path}: {_one_line(err)}") from None
    return as_tracks(
        df,
        length_unit="um" if length_unit is None else length_unit,
        time_unit="s" if time_unit is None else time_unit,
        frame_interval=frame_interval,
    )
