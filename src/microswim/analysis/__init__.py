"""Trajectory analysis: functions of tracks alone (simulated or experimental)."""
