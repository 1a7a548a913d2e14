"""Reading a calibration's posterior back (issue 25): the committed calibrated study, a parquet file,
folders that hold no finished calibration, bad weights, and the draws by weight."""

from __future__ import annotations

import json
import math
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from microswim.posterior import (
    PosteriorError,
    check_draws,
    draw_particles,
    load_posterior,
    posterior_from_arrays,
    weighted_quantile,
)

CALIBRATED = Path(__file__).resolve().parents[2] / "docs" / "calibration" / "calibrated" / "paper_speed_mode"


@pytest.fixture(scope="module")
def calibrated():
    return load_posterior(CALIBRATED)


def test_the_calibrated_study_is_read_from_its_database(calibrated):
    """The committed folder keeps abc.db, not posterior.parquet: its last generation, read back,
    gives summary.json's medians and 90% intervals to rounding."""
    summary = json.loads((CALIBRATED / "summary.json").read_text())
    assert not (CALIBRATED / "posterior.parquet").exists()
    p = calibrated
    assert p.names == tuple(summary["parameters"]) and p.n == 200 and p.n_distinct == 200
    assert p.weights.sum() == pytest.approx(1.0) and (p.weights > 0).all()
    for j, name in enumerate(p.names):
        e = summary["parameters"][name]
        assert p.median()[j] == pytest.approx(e["median"], rel=1e-12)
        q05, q95 = weighted_quantile(p.values[:, j], p.weights, [0.05, 0.95])
        assert (q05, q95) == pytest.approx((e["q05"], e["q95"]), rel=1e-12)
    assert p.base == json.loads((CALIBRATED / "calibration.json").read_text())["base"]
    assert p.units["microswimmers.0.propulsion.run_force"] == "pN"


def test_a_parquet_file_and_a_folder_with_it_agree(calibrated, tmp_path):
    df = pd.DataFrame({n: calibrated.values[:, j] for j, n in enumerate(calibrated.names)})
    df["weight"], df["distance"], df["generation"] = calibrated.weights, 0.5, 4
    folder = tmp_path / "cal"
    folder.mkdir()
    for name in ("calibration.json", "summary.json"):
        shutil.copy(CALIBRATED / name, folder / name)
    df.to_parquet(folder / "posterior.parquet", index=False)
    for src in (folder, folder / "posterior.parquet"):
        p = load_posterior(src)
        assert p.names == calibrated.names and p.base == calibrated.base
        np.testing.assert_array_equal(p.values, calibrated.values)
        np.testing.assert_allclose(p.weights, calibrated.weights, rtol=1e-15)
        assert p.fingerprint() == calibrated.fingerprint()


def test_folders_without_a_finished_calibration_are_refused(tmp_path):
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(PosteriorError, match="holds no finished calibration.*calibration.json or summary.json"):
        load_posterior(empty)
    running = tmp_path / "running"  # started: calibration.json and abc.db, no summary.json yet
    running.mkdir()
    shutil.copy(CALIBRATED / "calibration.json", running)
    shutil.copy(CALIBRATED / "abc.db", running)
    with pytest.raises(PosteriorError, match="no readable summary.json: the calibration was never run there"):
        load_posterior(running)
    optuna = tmp_path / "optuna"
    shutil.copytree(running, optuna)
    (optuna / "summary.json").write_text(json.dumps({"method": "optuna", "parameters": {}}))
    with pytest.raises(PosteriorError, match="method 'optuna': a point estimate, no posterior"):
        load_posterior(optuna)
    lost = tmp_path / "lost"  # finished, but its posterior and database are gone
    lost.mkdir()
    for name in ("calibration.json", "summary.json"):
        shutil.copy(CALIBRATED / name, lost)
    with pytest.raises(PosteriorError, match="neither posterior.parquet nor abc.db"):
        load_posterior(lost)
    with pytest.raises(PosteriorError, match="no such folder or file"):
        load_posterior(tmp_path / "nowhere")
    (tmp_path / "p.csv").write_text("a,weight\n1,1\n")
    with pytest.raises(PosteriorError, match="a calibration folder or a .parquet file"):
        load_posterior(tmp_path / "p.csv")


def test_bad_tables_and_weights_are_named(tmp_path):
    pd.DataFrame({"microswimmers.0.radius": [1.0]}).to_parquet(tmp_path / "a.parquet")
    with pytest.raises(PosteriorError, match="no 'weight' column"):
        load_posterior(tmp_path / "a.parquet")
    with pytest.raises(PosteriorError, match="no parameter column"):
        posterior_from_arrays([], np.zeros((2, 0)), [1, 1])
    with pytest.raises(PosteriorError, match="weights must be finite and >= 0"):
        posterior_from_arrays(["microswimmers.0.radius"], [[1.0], [2.0]], [1, -1])
    with pytest.raises(PosteriorError, match="every particle has weight 0"):
        posterior_from_arrays(["microswimmers.0.radius"], [[1.0], [2.0]], [0, 0])
    with pytest.raises(PosteriorError, match="not finite"):
        posterior_from_arrays(["microswimmers.0.radius"], [[1.0], [math.nan]], [1, 1])
    with pytest.raises(PosteriorError, match="is not a dotted path"):
        posterior_from_arrays(["microswimmers..radius"], [[1.0]], [1])
    p = posterior_from_arrays(["microswimmers[0].radius"], [[1.0], [3.0]], [1, 3])
    assert p.names == ("microswimmers.0.radius",) and list(p.weights) == [0.25, 0.75]


def test_draws_follow_the_weights_and_never_take_a_zero_weight():
    """Weights 0, 1, 0, 3, 0: 20000 draws never take a zero-weight particle, and take particle 3 a
    fraction 0.75 of the time within 4 binomial standard errors."""
    w = np.array([0.0, 1.0, 0.0, 3.0, 0.0])
    k = draw_particles(w / w.sum(), 20_000, seed=7)
    assert set(np.unique(k)) == {1, 3}
    assert abs(np.mean(k == 3) - 0.75) < 4 * math.sqrt(0.75 * 0.25 / 20_000)
    # the first draws of a seed do not depend on how many are asked for; another seed, other draws
    assert list(draw_particles(w, 10, 7)) == list(k[:10])
    assert list(draw_particles(w, 50, 8)) != list(k[:50])
    # one particle of positive weight, at either end
    assert set(draw_particles(np.array([1.0, 0.0, 0.0]), 500, 1)) == {0}
    assert set(draw_particles(np.array([0.0, 0.0, 1.0]), 500, 1)) == {2}


def test_more_draws_than_distinct_particles_must_be_asked_for():
    p = posterior_from_arrays(["a.b"], [[1.0], [1.0], [2.0], [3.0]], [1, 1, 1, 0])
    assert p.n == 4 and p.n_distinct == 2  # a repeated row counts once, a zero-weight one not at all
    assert check_draws(p, 2, allow_repeats=False) is None
    with pytest.raises(PosteriorError, match="--draws 3 is more than the 2 distinct particle.*--allow-repeats"):
        check_draws(p, 3, allow_repeats=False)
    assert "(--allow-repeats)" in check_draws(p, 3, allow_repeats=True)
