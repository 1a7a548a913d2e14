import numpy as np
import pandas as pd
import pytest

from microswim.analysis import angle_mode, match_events, reorientations, synthetic


@pytest.mark.parametrize("noise, pause", [(0.0, 0.0), (0.05, 0.2), (0.1, 0.3)])
def test_scored_against_ground_truth(noise, pause):
    """Precision and recall >= 0.9 and angle errors of a few degrees for
    helices (R 1 um, pitch 6 um, 2 Hz; 25 frames per turn) with noise up to
    10 % of the radius. Events within 1 s of a track end are not scored."""
    rng = np.random.default_rng(10)
    T = 20.0
    tracks, truth = synthetic.reorienting_helical_tracks(30, T, 0.02, rng, noise_um=noise, pause_s=pause)
    found = reorientations(tracks)

    def inside(d):
        return d[(d["t_s"] > 1.0) & (d["t_s"] < T - 1.0)]

    truth, found = inside(truth), inside(found)
    score = match_events(found, truth, tolerance_s=0.3 + pause)
    assert len(truth) > 100
    assert score["precision"] >= 0.9
    assert score["recall"] >= 0.9
    err = np.abs(score["pairs"]["angle_detected_deg"] - score["pairs"]["angle_true_deg"])
    assert np.median(err) < 1.0 + 30 * noise
    assert np.quantile(err, 0.9) < 5.0 + 60 * noise


def test_no_events_on_one_helix():
    rng = np.random.default_rng(11)
    t = np.arange(1000) * 0.02
    pos = [synthetic.helix_positions(t, 1.0, 6.0, 2.0, axis=rng.normal(size=3)) for _ in range(5)]
    found = reorientations(synthetic.table(pos, 0.02, noise_um=0.05, rng=rng))
    assert len(found) == 0


def test_match_events_counts():
    truth = pd.DataFrame({"particle": [0, 0, 1], "t_s": [1.0, 5.0, 2.0], "angle_deg": [10, 20, 30]})
    found = pd.DataFrame({"particle": [0, 0, 0, 1], "t_s": [1.1, 4.0, 5.05, 9.0], "angle_deg": [11, 0, 19, 0]})
    s = match_events(found, truth, tolerance_s=0.2)
    assert s["precision"] == pytest.approx(2 / 4)
    assert s["recall"] == pytest.approx(2 / 3)
    assert list(s["pairs"]["angle_detected_deg"]) == [11, 19]


def test_angle_mode():
    rng = np.random.default_rng(12)
    x = rng.normal(80, 20, 4000)
    # KDE mode of n normal samples: error far below 3 degrees for n = 4000
    assert abs(angle_mode(x) - 80) < 3
    assert np.isnan(angle_mode([]))
    assert angle_mode([42.0, 42.0, np.nan]) == 42.0
