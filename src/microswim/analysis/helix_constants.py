"""Constants and columns of the helix analysis, written once for both engines.

The NumPy/SciPy reference (:mod:`.helix`) and its compiled twin (:mod:`.helix_fast`) both import
these names, so the two engines use the same thresholds and search rules and give their results
in the same columns. Neither module defines them again.
"""

from __future__ import annotations

__all__ = [
    "EVENT_COLUMNS",
    "EVENT_FIELDS",
    "FIT_COLUMNS",
    "FIT_FIELDS",
    "MARCH",
    "MAX_HOPS",
    "NEWTON_RTOL",
    "SEGMENT_COLUMNS",
    "STRAIGHT_RTOL",
    "VP_MAXEV",
]

#: Relative spread of the chord velocities below which a segment counts as straight (the
#: trace of their covariance against max(|mean|^2, trace)).
STRAIGHT_RTOL = 1e-9

#: The variable-projection search over omega (the :mod:`.helix` docstring, step 4): march in
#: steps of MARCH pi / max|t - mean t| (a tenth of the profile's side-lobe spacing); the root of
#: f' to NEWTON_RTOL (relative); at most MAX_HOPS hops to a lower side lobe; at most VP_MAXEV
#: profile evaluations per descent.
MARCH = 0.1
NEWTON_RTOL = 1e-14
MAX_HOPS = 4
VP_MAXEV = 200

#: One row of an engine's ``fit_segments``: the :class:`.helix.HelixFit` fields, the axis
#: first as three components.
FIT_FIELDS = (
    "axis_x",
    "axis_y",
    "axis_z",
    "radius_um",
    "pitch_um",
    "omega_rad_s",
    "frequency_hz",
    "handedness",
    "axial_speed_um_s",
    "speed_um_s",
    "turns",
    "rms_um",
    "t_start_s",
    "t_end_s",
    "n_points",
)
#: The fit columns of the segments table, in the order of ``HelixFit.as_dict()`` (the axis last).
FIT_COLUMNS = FIT_FIELDS[3:] + FIT_FIELDS[:3]
#: Columns of ``segment_tracks``' segments table.
SEGMENT_COLUMNS = ("particle", "piece", "segment", *FIT_COLUMNS)
#: One row of an engine's ``split_piece`` events: an interruption's start and end, s, and the
#: peak change score, degrees.
EVENT_FIELDS = ("t_s", "t_end_s", "score_deg")
#: Columns of ``segment_tracks``' events table.
EVENT_COLUMNS = ("particle", "piece", *EVENT_FIELDS, "before", "after")
