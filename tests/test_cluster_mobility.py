"""The cluster mobility (``model/multiblob``, issue 24): the multiblob drag of a bead with its cells.

Every accuracy test compares with an exact solution of the Stokes equations, at the default
resolution unless it says otherwise, with the issue's tolerances: 1 % for the lone sphere
(6 pi eta R, 8 pi eta R^3), 2 % for Perrin's spheroid and for the two touching spheres (Stimson and
Jeffery 1926 along their line of centres; Goldman, Cox and Brenner 1966 broadside). The sphere's grid
has two numbers matched to its two drags, so that test checks the match and the code path; the
spheroid's grid has three fitted to four drags (one left as a check), and the doublet is an
independent test of the interactions at contact. Where there is no exact value (a bead with its
cells), the default resolution is compared with a finer one.
"""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from microswim.model import mobility
from microswim.model.bodies import random_attachment
from microswim.model.multiblob import (
    DEFAULT_RESOLUTION,
    CellOverlapError,
    ClusterError,
    ClusterGeometryError,
    ClusterMemoryError,
    Resolution,
    ResolutionError,
    cache_info,
    checks,
    clear_cache,
    cluster_mobilities,
    cluster_mobility,
    grids,
    resolution,
    shift,
    solver,
)
from microswim.model.multiblob.geometry import attachment_without_overlap, find_overlaps, place_cells
from microswim.model.multiblob.rpy import rpy_matrix, rpy_matrix_numpy

ETA = 1e-3  # 1 cP in pN s/um^2
ROOT = Path(__file__).resolve().parents[1]
#: two equal touching spheres moving together: each sphere's drag / 6 pi eta a. Along the line of
#: centres: Stimson and Jeffery, Proc. R. Soc. A 111, 110 (1926). Broadside, not rotating (a rigid
#: doublet translating): Goldman, Cox and Brenner, Chem. Eng. Sci. 21, 1151 (1966), their bispherical
#: series (Eq. 3.57) summed here at alpha = 0.005 (a gap of 2.5e-5 radii), 0.72466.
STIMSON_JEFFERY = 0.645
GOLDMAN_COX_BRENNER = 0.7247
SIZES = dict(cell_length=2.5, cell_width=0.88, bundle_length=0.0, bundle_width=0.4)


def scaled(M):
    """M / sqrt(M_ii M_jj): compares every entry with the scale of its row and column."""
    d = np.sqrt(np.diag(M))
    return M / np.outer(d, d)


def geometry(seed, n, R, **kw):
    return attachment_without_overlap(np.random.default_rng(seed), n, R, 2.5, 0.88, **kw)


# ------------------------------------------------------------------------------------- the RPY kernel


def test_rpy_numba_equals_numpy_with_overlaps_and_unequal_radii():
    rng = np.random.default_rng(3)
    x = rng.uniform(0, 2, (80, 3))
    x[5] = x[4] + 0.01  # nearly on top of each other (one inside the other for unequal radii)
    a = rng.uniform(0.05, 0.6, 80)
    ref = rpy_matrix_numpy(x, a, ETA)
    M, M32 = rpy_matrix(x, a, ETA, single=True)
    assert np.abs(M - ref).max() <= 1e-13 * np.abs(ref).max()
    assert np.abs(M32 - ref).max() <= 1e-6 * np.abs(ref).max()
    assert np.allclose(M, M.T, rtol=0, atol=1e-14 * np.abs(ref).max())
    assert np.linalg.eigvalsh(ref).min() > 0  # positive definite though blobs overlap


def test_rpy_far_field_and_self_terms():
    """Far apart, the RPY block tends to the Oseen tensor 1/(8 pi eta r) (I + rr); on the diagonal 1/(6 pi eta a)."""
    x = np.array([[0.0, 0, 0], [100.0, 0, 0]])
    M = rpy_matrix_numpy(x, np.array([0.5, 0.2]), ETA)
    assert M[0, 0] == pytest.approx(1 / (6 * math.pi * ETA * 0.5), rel=1e-14)
    assert M[0, 3] == pytest.approx(2 / (8 * math.pi * ETA * 100), rel=1e-4)
    assert M[1, 4] == pytest.approx(1 / (8 * math.pi * ETA * 100), rel=1e-4)


# ---------------------------------------------------------------------------------- exact lone bodies


@pytest.mark.parametrize("rings", [7, 9, 13])
def test_lone_sphere_within_one_percent(rings):
    R = 1.1
    x, a = grids.sphere_grid(R, rings)
    Z = grids.resistance(x, np.full(len(x), a), ETA)
    assert np.allclose(np.diag(Z)[:3] / (6 * math.pi * ETA * R), 1, atol=grids.SPHERE_TOLERANCE)
    assert np.allclose(np.diag(Z)[3:] / (8 * math.pi * ETA * R**3), 1, atol=grids.SPHERE_TOLERANCE)
    # matched: the averages over the three axes to the root finder's precision; the grid's own
    # translation-rotation coupling (a sphere has none) is below 0.1 % of the scale
    assert np.trace(Z[:3, :3]) / 3 / (6 * math.pi * ETA * R) == pytest.approx(1, abs=1e-9)
    assert np.trace(Z[3:, 3:]) / 3 / (8 * math.pi * ETA * R**3) == pytest.approx(1, abs=1e-9)
    assert np.abs(scaled(Z)[:3, 3:]).max() < 1e-3


def test_perrin_against_the_reference_values():
    """REFERENCE.md's numbers at 1 mPa s: a 2.5 x 1 um body 1.23e-8 and 1.47e-8 N s/m, 6.1e-21 and 1.49e-20
    N m s (1 N s/m = 1e6 pN s/um; 1 N m s = 1e18 pN um s); the sphere's limit."""
    F_par, F_perp, T_ax, T_perp = grids.perrin(1.25, 0.5, ETA)
    assert F_par == pytest.approx(1.23e-2, abs=0.005e-2)
    assert F_perp == pytest.approx(1.47e-2, abs=0.005e-2)
    assert T_ax == pytest.approx(6.1e-3, abs=0.05e-3)
    assert T_perp == pytest.approx(1.49e-2, abs=0.005e-2)
    near = grids.perrin(1.0 + 1e-5, 1.0, ETA)  # e = 4.5e-3: the formulas, close to the sphere
    sphere = grids.perrin(1.0, 1.0, ETA)
    assert np.allclose(near, sphere, rtol=1e-4)
    assert np.allclose(sphere, [6 * math.pi * ETA] * 2 + [8 * math.pi * ETA] * 2, rtol=1e-15)


@pytest.mark.parametrize(
    "length,width,rings",
    [(2.5, 0.88, None), (2.0, 1.0, None), (3.0, 1.0, None), (3.5, 0.8, None), (1.5, 1.5, None), (2.5, 0.88, 4)],
)
def test_cell_body_against_perrin_within_two_percent(length, width, rings):
    res = resolution.resolve(Resolution(cell_rings=rings), length, width)
    x, a, err = grids.spheroid_grid(length / 2, width / 2, res.cell_rings, res.cell_points)
    Z = grids.resistance(x, np.full(len(x), a), ETA)
    got = np.array([Z[0, 0], (Z[1, 1] + Z[2, 2]) / 2, Z[3, 3], (Z[4, 4] + Z[5, 5]) / 2])
    rel = got / grids.perrin(length / 2, width / 2, ETA) - 1
    assert np.abs(rel).max() <= grids.SPHEROID_TOLERANCE
    assert np.abs(rel).max() == pytest.approx(err, abs=1e-9)  # the grid's stated error is its error
    if rings is None:  # the automatic ring count: the fewest within 1 %
        assert err <= resolution.AUTO_CELL_TOLERANCE
        if res.cell_rings > 2:
            assert (
                grids.spheroid_match(round(length / width, 9), res.cell_rings - 1, 3)[3]
                > resolution.AUTO_CELL_TOLERANCE
            )


def test_touching_spheres_through_the_cluster_path():
    """A bead of radius 1 um with one spherical 'cell' of diameter 2 um lying on it: two equal touching
    spheres. About the middle of the doublet, each sphere's drag along the line of centres is 0.645
    (Stimson-Jeffery), broadside 0.7247 (Goldman-Cox-Brenner), of Stokes's, within 2 %."""
    m = cluster_mobility(1.0, [[1.0, 0, 0]], [[0, 1.0, 0]], eta=ETA, cell_length=2.0, cell_width=2.0)
    Z = np.linalg.inv(shift(m.M, [1.0, 0, 0]))
    stokes = 6 * math.pi * ETA * 1.0
    assert Z[0, 0] / (2 * stokes) == pytest.approx(STIMSON_JEFFERY, rel=0.02)
    assert Z[1, 1] / (2 * stokes) == pytest.approx(GOLDMAN_COX_BRENNER, rel=0.02)
    assert Z[2, 2] / (2 * stokes) == pytest.approx(GOLDMAN_COX_BRENNER, rel=0.02)
    assert np.linalg.norm(m.center - [1.0, 0, 0]) < 0.01  # its centre of mobility: the middle


@pytest.mark.parametrize("rings", [7, 9])
def test_touching_equal_bead_grids(rings):
    """The same doublet from two copies of the bead's grid, one turned so the poles do not meet."""
    x, a = grids.sphere_grid(1.0, rings)
    X = np.concatenate([x + [1.0, 0, 0], x[:, [1, 2, 0]] - [1.0, 0, 0]])
    Z = grids.resistance(X, np.full(len(X), a), ETA)
    stokes = 6 * math.pi * ETA
    assert Z[0, 0] / (2 * stokes) == pytest.approx(STIMSON_JEFFERY, rel=0.02)
    assert Z[1, 1] / (2 * stokes) == pytest.approx(GOLDMAN_COX_BRENNER, rel=0.02)


# ----------------------------------------------------------------------------------- a bead's matrix


def test_bead_without_cells_is_the_sphere_formula_exactly():
    for R in (0.5, 1.1, 5.5):
        m = cluster_mobility(R, np.zeros((0, 3)), np.zeros((0, 3)), eta=ETA)
        mt, mr = mobility.translational_mobility(ETA, R), mobility.rotational_mobility(ETA, R)
        assert np.array_equal(m.M, np.diag([mt, mt, mt, mr, mr, mr]))  # bit for bit
        assert np.array_equal(m.center, np.zeros(3)) and m.blobs == 0
        assert np.array_equal(m.sqrt @ m.sqrt.T, m.M) or np.allclose(m.sqrt @ m.sqrt.T, m.M, rtol=1e-15)


@pytest.mark.parametrize(
    "seed,n,R,kw",
    [(1, 1, 1.1, {}), (2, 3, 1.1, {}), (3, 5, 1.5, {}), (4, 3, 1.5, {"bundle_length": 7.3, "bundle_width": 0.4})],
)
def test_symmetric_positive_definite_with_its_factor_and_centre(seed, n, R, kw):
    r, e = geometry(seed, n, R, **kw)
    m = cluster_mobility(R, r, e, eta=ETA, **kw)
    # the raw resistance K^T M^-1 K before symmetrising: symmetric to rounding
    sizes = dict(cell_length=2.5, cell_width=0.88, bundle_length=0.0, bundle_width=0.4) | kw
    x, a = solver.blob_model(R, r, e, resolution=DEFAULT_RESOLUTION, **sizes)
    Mb, M32 = rpy_matrix(x, a, ETA, single=True)
    K = grids.rigid_matrix(x)
    Z = K.T @ solver._solve_blobs(Mb, M32, K)
    assert np.abs(scaled(Z) - scaled(Z).T).max() < 1e-10
    assert np.linalg.eigvalsh(m.M).min() > 0
    assert np.allclose(m.sqrt @ m.sqrt.T, m.M, rtol=1e-12, atol=0) and np.allclose(m.sqrt, np.tril(m.sqrt))
    # the centre of mobility makes the coupling symmetric; shifting back gives M again
    c = m.M_center[3:, :3]
    assert np.abs(c - c.T).max() <= 1e-9 * np.abs(c).max()
    assert np.allclose(scaled(shift(m.M_center, -m.center)), scaled(m.M), atol=1e-10)
    # the cells add drag: every diagonal mobility is below the bare sphere's
    assert np.all(np.diag(m.M) < np.diag(solver.sphere_mobility(R, ETA).M))


def test_mixed_precision_solve_equals_float64():
    r, e = geometry(5, 12, 2.5)
    x, a = solver.blob_model(
        2.5, r, e, cell_length=2.5, cell_width=0.88, bundle_length=0, bundle_width=0.4, resolution=DEFAULT_RESOLUTION
    )
    M, M32 = rpy_matrix(x, a, ETA, single=True)
    K = grids.rigid_matrix(x)
    Y = solver._solve_blobs(M, M32, K)
    Y64 = np.linalg.solve(M, K)
    assert np.abs(K.T @ Y - K.T @ Y64).max() <= 1e-12 * np.abs(K.T @ Y64).max()


def test_rotating_the_geometry_rotates_the_matrix():
    """N(Q r, Q e) = diag(Q, Q) N(r, e) diag(Q, Q)^T, to the discretisation's anisotropy: the bead's grid
    stays put in the body frame while the cells turn, which the bound of 0.5 % of the diagonal scale covers."""
    r, e = geometry(6, 3, 1.5)
    rng = np.random.default_rng(0)
    Q, _ = np.linalg.qr(rng.standard_normal((3, 3)))
    Q *= np.sign(np.linalg.det(Q))
    M0 = cluster_mobility(1.5, r, e, eta=ETA).M
    M1 = cluster_mobility(1.5, r @ Q.T, e @ Q.T, eta=ETA).M
    D = np.kron(np.eye(2), Q)
    dev = np.abs(scaled(M1) - scaled(D @ M0 @ D.T)).max()
    assert dev < 0.005
    assert dev > 0  # it is a discretisation (a test that passed by comparing one matrix with itself would not)


@pytest.mark.parametrize("seed,n,R", [(7, 3, 1.1), (8, 5, 1.5)])
def test_default_resolution_within_one_percent_of_a_fine_one(seed, n, R):
    """No exact value for a bead with cells: the default against a resolution with about twice the blobs
    (docs/mobility.md tabulates more, up to 54 cells on an 11 um bead)."""
    r, e = geometry(seed, n, R, bundle_length=7.3, bundle_width=0.4)
    kw = dict(eta=ETA, bundle_length=7.3, bundle_width=0.4)
    coarse = cluster_mobility(R, r, e, **kw)
    fine = cluster_mobility(R, r, e, resolution=Resolution(1.0, 6, 6), **kw)
    bodies = dict(cell_length=2.5, cell_width=0.88, bundle_length=0.0, bundle_width=0.4)  # bundles: a fixed chain
    n_coarse = solver.blob_count(R, n, resolution=DEFAULT_RESOLUTION, **bodies)
    assert solver.blob_count(R, n, resolution=Resolution(1.0, 6, 6), **bodies) > 1.8 * n_coarse
    d = np.sqrt(np.diag(fine.M))
    assert (np.abs(coarse.M - fine.M) / np.outer(d, d)).max() < 0.01


def test_batched_equals_one_by_one_and_the_cache():
    clear_cache()
    r1, e1 = geometry(9, 2, 1.1)
    r2, e2 = geometry(10, 4, 1.5)
    R = np.array([1.1, 0.8, 1.5])
    offsets = np.array([0, 2, 2, 6])
    out = cluster_mobilities(R, offsets, np.vstack([r1, r2]), np.vstack([e1, e2]), eta=ETA)
    assert out.M.shape == (3, 6, 6) and out.center.shape == (3, 3) and out.sqrt.shape == (3, 6, 6)
    assert cache_info()["misses"] == 2  # the bare bead is the formula, not a solve
    assert np.array_equal(out.M[0], cluster_mobility(1.1, r1, e1, eta=ETA).M)  # from the cache (a hit)
    assert np.array_equal(out.M[1], solver.sphere_mobility(0.8, ETA).M)
    assert np.array_equal(out.M_center[2], cluster_mobility(1.5, r2, e2, eta=ETA).M_center)
    assert cache_info()["hits"] == 2 and cache_info()["misses"] == 2  # the same geometry is solved once
    again = cluster_mobilities(R, offsets, np.vstack([r1, r2]), np.vstack([e1, e2]), eta=ETA, threads=1)
    assert np.array_equal(again.M, out.M) and cache_info()["misses"] == 2
    assert list(out.blobs) == [
        cluster_mobility(1.1, r1, e1, eta=ETA).blobs,
        0,
        cluster_mobility(1.5, r2, e2, eta=ETA).blobs,
    ]
    cluster_mobility(1.1, r1, e1, eta=2 * ETA)  # another viscosity: another solve
    assert cache_info()["misses"] == 3
    # one BLAS thread a solve, beads in parallel: the same bits on any number of threads
    rs, es = zip(*(geometry(20 + k, 4, 1.5) for k in range(4)))
    runs = []
    for threads in (1, 2):
        clear_cache()
        runs.append(cluster_mobilities(1.5, np.arange(5) * 4, np.vstack(rs), np.vstack(es), eta=ETA, threads=threads))
    assert np.array_equal(runs[0].M, runs[1].M) and np.array_equal(runs[0].sqrt, runs[1].sqrt)


# ------------------------------------------------------------------------------------------- geometry


def test_cells_lie_on_the_bead_touching_it():
    R = 1.5
    r, e = random_attachment(np.random.default_rng(1), 20, R, tilt_max=0.4)
    c = place_cells(R, r, e, 2.5, 0.88)
    A, B = 1.25, 0.44
    from microswim.model.multiblob.geometry import cell_frames

    Q = cell_frames(e)
    th, ph = np.meshgrid(np.linspace(0, np.pi, 181), np.linspace(0, 2 * np.pi, 120))
    local = np.stack([A * np.cos(th), B * np.sin(th) * np.cos(ph), B * np.sin(th) * np.sin(ph)], -1).reshape(-1, 3)
    for i in range(len(r)):
        d = np.linalg.norm(c[i] + local @ Q[i].T, axis=1).min()
        assert d == pytest.approx(R, abs=2e-3 * B)  # touching, not inside, not lifted off
    r0, e0 = random_attachment(np.random.default_rng(2), 5, R)  # tangent: centre right above r, one half-width up
    assert np.allclose(place_cells(R, r0, e0, 2.5, 0.88), r0 * (R + B) / R)


def test_contact_is_allowed_and_overlap_is_named():
    R, W = 2.0, 0.88
    B = W / 2
    # two parallel cells (axes along z) side by side on the equator: centres 2 (R + B) sin(phi) apart
    phi = math.asin(W / (2 * (R + B)))
    for scale, overlapping in ((1.0, False), (0.9, True)):
        p = phi * scale
        r = R * np.array([[math.cos(p), math.sin(p), 0], [math.cos(p), -math.sin(p), 0]])
        e = np.array([[0, 0, 1.0], [0, 0, 1.0]])
        assert bool(find_overlaps(R, r, e, 2.5, W)) == overlapping
    with pytest.raises(CellOverlapError, match="cell bodies 0 and 1") as err:
        cluster_mobility(R, r, e, eta=ETA)
    assert err.value.pairs == [("cell-cell", 0, 1)]
    assert cluster_mobility(R, r, e, eta=ETA, overlap="allow").blobs > 0  # merged on request


def test_bundle_into_the_bead_and_random_attachment_overlaps():
    R = 5.5
    rh = np.array([[1.0, 0, 0]])
    t = 0.5  # tilted outward on a big bead: the line of its axis passes nearest the bead behind its rear
    e = np.array([[math.sin(t), 0, math.cos(t)]])
    with pytest.raises(CellOverlapError, match="bundle 0 and the bead"):
        cluster_mobility(R, R * rh, e, eta=ETA, bundle_length=7.3)
    cluster_mobility(R, R * rh, e, eta=ETA)  # without the bundle the tilted cell is fine
    # random attachment at Figure 7b's density overlaps; the sequential placement does not
    r, e = random_attachment(np.random.default_rng(0), 54, 5.5)
    assert len(find_overlaps(5.5, r, e, 2.5, 0.88)) > 5
    r, e = attachment_without_overlap(np.random.default_rng(0), 54, 5.5, 2.5, 0.88)
    assert find_overlaps(5.5, r, e, 2.5, 0.88) == []
    assert np.allclose(np.linalg.norm(r, axis=1), 5.5) and np.allclose(np.einsum("ij,ij->i", r, e), 0, atol=1e-12)


# --------------------------------------------------------------------------------------------- errors


def test_errors_are_named_value_errors_raised_before_any_solve(monkeypatch):
    def no_solve(*a, **k):
        raise AssertionError("a blob matrix was built")

    monkeypatch.setattr(solver, "rpy_matrix", no_solve)
    r, e = geometry(11, 3, 1.1)
    cases = [
        (dict(resolution=Resolution(cell_rings=1)), ResolutionError, "resolution.cell_rings = 1"),
        (dict(resolution=Resolution(cell_points=2)), ResolutionError, "resolution.cell_points = 2"),
        (dict(resolution=Resolution(bead_spacing=5.0)), ResolutionError, "resolution.bead_spacing = 5.0"),
        (dict(resolution=(3.0, 3, 3)), ResolutionError, "is not a Resolution"),
        # a filamentous cell that 3 rings cannot reach within 2 % (Perrin); more rings can (below)
        (dict(cell_length=6.4, cell_width=0.8, resolution=Resolution(cell_rings=3)), ResolutionError, "within 5.6 %"),
        (dict(cell_length=30.0, cell_width=0.5), ResolutionError, r"cell_rings = None \(automatic\)"),
        (dict(memory_bytes=1e5), ClusterMemoryError, "GiB of memory is available"),
        (dict(cell_length=0.5), ClusterGeometryError, "cell_length = 0.5"),
        (dict(bundle_length=-1.0), ClusterGeometryError, "bundle_length = -1.0"),
        (dict(overlap="merge"), ClusterGeometryError, "overlap = 'merge'"),
    ]
    for kw, err, text in cases:
        with pytest.raises(err, match=text if "\\" in text else text.replace("(", r"\(").replace(".", r"\.")):
            cluster_mobility(1.1, r, e, eta=ETA, **kw)
        assert issubclass(err, ClusterError) and issubclass(err, ValueError)
    with pytest.raises(ClusterGeometryError, match="from the bead centre"):
        cluster_mobility(1.1, 2 * r, e, eta=ETA)
    with pytest.raises(ClusterGeometryError, match="not unit vectors"):
        cluster_mobility(1.1, r, 2 * e, eta=ETA)
    with pytest.raises(ClusterGeometryError, match="point into the bead"):
        cluster_mobility(1.1, r, -r / 1.1, eta=ETA)
    with pytest.raises(ClusterGeometryError, match="3 attachment points but 2 axes"):
        cluster_mobility(1.1, r, e[:2], eta=ETA)
    # in a batch, every bead is checked before the first solve; the error names the bead
    bad = np.array([[1.5, 0, 0], [1.5, 0, 0]]), np.array([[0, 1.0, 0], [0, 0, 1.0]])
    with pytest.raises(CellOverlapError, match="bead 1: "):
        cluster_mobilities([1.1, 1.5], [0, 3, 5], np.vstack([r, bad[0]]), np.vstack([e, bad[1]]), eta=ETA)
    with pytest.raises(ClusterMemoryError, match=r"\(2 solved at once\)"):
        r2, e2 = geometry(12, 3, 1.1)
        need = checks.matrix_bytes(cluster_blobs := solver.blob_count(1.1, 3, **SIZES, resolution=DEFAULT_RESOLUTION))
        assert cluster_blobs > 0
        cluster_mobilities(
            1.1, [0, 3, 6], np.vstack([r, r2]), np.vstack([e, e2]), eta=ETA, threads=2, memory_bytes=1.5 * need
        )


def test_longer_cells_need_more_rings():
    m = cluster_mobility(
        1.5,
        [[1.5, 0, 0]],
        [[0, 1.0, 0]],
        eta=ETA,
        cell_length=6.4,
        cell_width=0.8,
        resolution=Resolution(cell_rings=8, cell_points=4),
    )
    assert m.blobs > 0


def test_benchmark_runs(tmp_path):
    out = subprocess.run(
        [
            sys.executable,
            str(ROOT / "benchmarks" / "bench_cluster_setup.py"),
            "--beads",
            "3",
            "--cells",
            "5",
            "--radius",
            "1.5",
        ],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=600,
    )
    assert out.returncode == 0, out.stderr[-3000:]
    assert "| 3 | 5 | 1.5 |" in out.stdout and "CPU:" in out.stdout
