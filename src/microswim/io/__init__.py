"""Result files: one self-describing netCDF-4 (HDF5) file per run, committed as the run goes.

xarray (``open_result``), h5py, netCDF tools and MATLAB (``ncread``/``h5read``) read it.

Dimensions: ``time`` (unlimited), ``body``, ``bacterium``, ``xyz`` (3), ``quat`` (4), ``event``
(unlimited). Bodies are the microswimmer beads then the free cells; bacteria the attached
cells then the free cells.

=====================  =========================  ==========================================
variable               dims                       meaning (unit)
=====================  =========================  ==========================================
time                   time                       simulated time (s)
position               time, body, xyz            bead centre / cell position (um)
orientation            time, body, quat           unit quaternion (w, x, y, z), body -> lab;
                                                  a free cell's is the shortest arc x -> heading
motor_state            time, bacterium            0 = run, 1 = tumble
activity               time, bacterium            kinase activity a of the last step
methylation            time, bacterium            methylation level m
body_kind              body                       0 = microswimmer, 1 = free bacterium
body_radius            body                       bead radius (um); 0 for free cells
bacterium_body         bacterium                  body each bacterium belongs to
attachment, cell_axis  bacterium, xyz             body-frame attachment point (um) and axis
event_time/body/...    event                      wall events: trap (1) or release (2), face 0-5
=====================  =========================  ==========================================

Which of position ... methylation are present is set by ``simulation.record``. Attributes:
``scenario_toml`` (the full scenario), ``seed``, ``dt``, ``record_interval``, ``duration``,
``microswim_version``, ``status`` (running / interrupted / complete / failed: the state turned
non-finite, ``failure`` says where; the checkpoint is then older than the last frame), ``frames_committed``;
with a box ``box_low``/``box_high``; for a linear field ``ligand_direction``.

The group ``checkpoint`` holds the full dynamic state at the last committed frame, so that
``microswim run --resume`` continues exactly (the random numbers are counter-based).
``result_format`` (2; absent in older files, which read as format 1) versions the layout.

Crash safety (:class:`ResultWriter`): the file at its path is never written in place. Each
commit (every few seconds) builds the next version beside it, ``.NAME.partial`` (a copy of the
last one plus the new frames, events and checkpoint, closed by HDF5, fsynced) and renames it over
the file. Whenever a run dies (SIGKILL, out of memory, power), the file is a complete result of
its last commit; ``status`` is still "running" then. :func:`check_result_file` tells damaged or
foreign files from results in one line.

The modules, one step of a result's life each: :mod:`.layout` (the variables, the format
version, a state's frame), :mod:`.writer` (:class:`ResultWriter`, the commits), :mod:`.checkpoint`
(the state for ``--resume``), :mod:`.check` (damaged and foreign files), :mod:`.read`
(:func:`open_result`, :func:`tracks_table`, :func:`export_tracks`). Import them from here,
``microswim.io``: that is the public path.
"""

from .check import check_result_file
from .checkpoint import write_checkpoint
from .layout import KIND_FREE, KIND_SWIMMER, RESULT_FORMAT, ResultError, frame, frame_chunks
from .read import export_tracks, open_result, result_scenario, tracks_table
from .writer import ResultWriteError, ResultWriter, partial_path

__all__ = [
    "KIND_FREE",
    "KIND_SWIMMER",
    "RESULT_FORMAT",
    "ResultWriter",
    "ResultError",
    "ResultWriteError",
    "check_result_file",
    "export_tracks",
    "frame",
    "frame_chunks",
    "open_result",
    "partial_path",
    "result_scenario",
    "tracks_table",
    "write_checkpoint",
]
