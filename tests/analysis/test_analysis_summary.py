import json

import numpy as np
import pytest
import xarray as xr

from microswim.analysis import AnalysisInputError, analyze, synthetic

HEADLINE = [
    "speed_ballistic_um_s",
    "diffusion_um2_s",
    "tau_R_s",
    "speed_mean_um_s",
    "helix_radius_um",
    "helix_pitch_um",
    "helix_frequency_hz",
    "reorientation_angles_deg",
    "angle_mode_deg",
    "angle_mean_deg",
]


@pytest.fixture(scope="module")
def helical():
    rng = np.random.default_rng(0)
    return synthetic.reorienting_helical_tracks(8, 12.0, 0.02, rng, noise_um=0.02)


def test_analyze_tracks_writes_summary_and_plots(helical, tmp_path):
    tracks, _ = helical
    res = analyze(tracks, out_dir=tmp_path)
    doc = json.loads((tmp_path / "summary.json").read_text())
    for key in HEADLINE:
        assert key in doc and key in doc["units"]
    assert doc["helix_radius_um"] == pytest.approx(1.0, rel=0.05)
    assert doc["helix_pitch_um"] == pytest.approx(6.0, rel=0.05)
    assert doc["helix_frequency_hz"] == pytest.approx(2.0, rel=0.02)
    assert doc["units"]["diffusion_um2_s"] == "um^2/s"
    assert len(doc["reorientation_angles_deg"]) == res["n_reorientations"]
    for png in ["trajectories.png", "msd.png", "angles_hist.png", "speed_hist.png"]:
        assert (tmp_path / png).stat().st_size > 1000
    assert "cmc_steady" not in doc  # no channel given


def test_analyze_unit_options(helical):
    tracks, _ = helical
    mm = tracks.assign(x=tracks.x / 1e3, y=tracks.y / 1e3, z=tracks.z / 1e3)
    a = analyze(tracks, what="speed")
    b = analyze(mm, what=["speed"], length_unit="mm")
    assert b["speed_mean_um_s"] == pytest.approx(a["speed_mean_um_s"], rel=1e-12)


def test_analyze_requests_it_cannot_meet(helical):
    tracks, _ = helical
    with pytest.raises(AnalysisInputError, match="cmc: needs channel walls"):
        analyze(tracks, what="cmc")
    with pytest.raises(AnalysisInputError, match="sync: needs activity"):
        analyze(tracks, what="sync,msd")
    with pytest.raises(AnalysisInputError, match="unknown measure"):
        analyze(tracks, what="tumble")


def _dataset(rng):
    """A result-file-like Dataset: 6 bodies relaxing up x in a 500 um box, activity."""
    T, B = 400, 6
    t = np.arange(T) * 0.5
    x = 250 + 150 * (1 - np.exp(-t[:, None] / 20)) * rng.uniform(0.5, 1.5, B)
    x = x + rng.normal(0, 2, x.shape)
    pos = np.stack([x, rng.uniform(0, 500, (T, B)), rng.uniform(0, 250, (T, B))], axis=-1)
    body = np.repeat(np.arange(B), 3)
    act = 0.5 + 0.1 * rng.normal(size=(T, B))[:, body] + 0.02 * rng.normal(size=(T, 3 * B))
    return xr.Dataset(
        {
            "position": (("time", "body", "xyz"), pos),
            "activity": (("time", "bacterium"), act),
            "bacterium_body": (("bacterium",), body),
            "body_kind": (("body",), np.zeros(B, dtype=np.int8)),
        },
        coords={"time": t},
        attrs={
            "box_low": np.array([0.0, 0, 0]),
            "box_high": np.array([500.0, 500, 250]),
            "ligand_kind": "linear",
            "ligand_direction": np.array([1.0, 0, 0]),
        },
    )


def test_analyze_dataset_cmc_and_sync(tmp_path):
    ds = _dataset(np.random.default_rng(1))
    res = analyze(ds, what="cmc,sync,speed", out_dir=tmp_path)
    x = ds["position"].values[-1, :, 0]
    assert res["cmc_steady"] == pytest.approx(np.mean((x - 250) / 500), abs=0.05)
    assert 0 <= res["cmc_steady"] <= 0.5
    assert res["sync_within"] > 0.9 and abs(res["sync_between"]) < 0.2
    assert (tmp_path / "cmc.png").exists() and (tmp_path / "activity.png").exists()
    flipped = analyze(ds.assign_attrs(ligand_direction=np.array([-1.0, 0, 0])), what="cmc")
    assert flipped["cmc_steady"] == pytest.approx(-res["cmc_steady"])
