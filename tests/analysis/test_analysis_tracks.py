import numpy as np
import pandas as pd
import pytest

from microswim.analysis import AnalysisInputError, as_tracks, iter_tracks


def _df(n=5, particles=(0, 1)):
    rows = [(p, k * 0.1, k * 1.0, 2.0 * k, -k) for p in particles for k in range(n)]
    return pd.DataFrame(rows, columns=["particle", "t", "x", "y", "z"])


def test_canonical_float64_sorted_and_frames():
    df = _df().sample(frac=1.0, random_state=0)  # shuffled rows
    tr = as_tracks(df)
    assert list(tr.columns) == ["particle", "frame", "t", "x", "y", "z"]
    assert tr["x"].dtype == np.float64
    assert tr["t"].is_monotonic_increasing is False  # sorted by particle, then t
    for _, g in tr.groupby("particle"):
        assert g["t"].is_monotonic_increasing
        assert list(g["frame"]) == list(range(5))
    assert tr.attrs["frame_interval_s"] == pytest.approx(0.1, rel=1e-12)


def test_units_and_frames():
    df = _df().drop(columns="t").assign(frame=lambda d: d.groupby("particle").cumcount())
    tr = as_tracks(df, length_unit="nm", time_unit="ms", frame_interval=20)
    assert tr.loc[1, "x"] == pytest.approx(1e-3)
    assert tr.loc[1, "t"] == pytest.approx(0.02)
    tr = as_tracks(_df(), length_unit=0.5, time_unit=2.0)
    assert tr.loc[1, "y"] == pytest.approx(1.0) and tr.loc[1, "t"] == pytest.approx(0.2)


def test_gap_frames():
    df = _df(10).drop(index=[3, 4])
    trk = next(iter_tracks(df))
    assert list(trk.frame) == [0, 1, 2, 5, 6, 7, 8, 9]
    grid = trk.gridded()
    assert grid.shape == (10, 3) and np.isnan(grid[3:5]).all()


@pytest.mark.parametrize(
    "mutate, words",
    [
        (lambda d: d.iloc[0:0], ["empty"]),
        (lambda d: d.drop(columns="y"), ["'y'"]),
        (lambda d: d.drop(columns="t"), ["t (or frame)"]),
        (lambda d: d.assign(x=d["x"].where(d.index != 7)), ["'x'", "NaN", "particle 1 "]),
        (lambda d: d.assign(z=np.where(d.index == 2, np.inf, d["z"])), ["'z'", "particle 0 "]),
        (lambda d: pd.concat([d, d.iloc[[6]]]), ["particle 1 has", "repeated"]),
        (lambda d: d.assign(t=d["t"] + np.where(d.index == 3, 0.03, 0.0)), ["not on the regular"]),
        (lambda d: d.assign(x="a"), ["'x'", "numeric"]),
        (lambda d: d.drop(columns="t").assign(frame=1), ["frame_interval"]),
    ],
)
def test_bad_input_raises_named(mutate, words):
    with pytest.raises(AnalysisInputError) as err:
        as_tracks(mutate(_df()))
    for w in words:
        assert w in str(err.value)


def test_bad_units():
    with pytest.raises(AnalysisInputError, match="unknown length unit"):
        as_tracks(_df(), length_unit="furlong")
    with pytest.raises(AnalysisInputError, match="positive"):
        as_tracks(_df(), time_unit=-1)
    with pytest.raises(AnalysisInputError, match="DataFrame"):
        as_tracks(np.zeros((3, 4)))


def test_one_point_tracks_are_kept():
    df = pd.concat([_df(1, particles=(7,)), _df(4, particles=(8,))])
    tr = as_tracks(df)
    assert set(tr["particle"]) == {7, 8}
    assert [len(t.t) for t in iter_tracks(tr, min_points=2)] == [4]


def test_error_messages_print_numbers_as_numbers():
    df = pd.DataFrame({"particle": [0, 0, 0], "t": np.array([0.0, 0.2, 0.2]), "x": [0.0, 1, 2], "y": 0.0, "z": 0.0})
    with pytest.raises(AnalysisInputError) as e:
        as_tracks(df)
    assert "repeated time t = 0.2 s" in str(e.value) and "np.float64" not in str(e.value)
