"""Evidential FastSLAM (Fig. 4.2): resampling, rule equivalences, and the reduction to probabilistic FastSLAM."""

import numpy as np
import pytest

import ebf
from data_generators import sonar_world as SW
from ebf import gridmap as G
from ebf import slam as L
from ebf import sonar as S
from ebf.motion import sample_motion


@pytest.fixture(scope="module")
def small_run():
    return SW.simulate(1, seed=3, resolution=0.5).truncated(14)


def test_resample_indices_distribution():
    rng = np.random.default_rng(0)
    w = np.array([0.1, 0.0, 0.6, 0.3])
    n = 20_000
    for method in ("multinomial", "low_variance"):
        counts = np.bincount(np.concatenate([L.resample_indices(w, rng, method) for _ in range(n // 4)]), minlength=4)
        freq = counts / counts.sum()
        assert counts[1] == 0
        assert np.all(np.abs(freq - w) < 5 * np.sqrt(w * (1 - w) / counts.sum()) + 1e-12)
    # systematic resampling keeps each particle floor(K w) or ceil(K w) times
    c = np.bincount(L.resample_indices(np.array([0.26, 0.24, 0.5]), rng, "low_variance"), minlength=3)
    assert c.tolist() in ([1, 0, 2], [0, 1, 2], [1, 1, 1], [1, 0, 2])
    with pytest.raises(ebf.EBFError):
        L.resample_indices(np.zeros(3), rng)
    assert L.effective_sample_size([1, 1, 1, 1]) == pytest.approx(4)


def test_resampling_copies_only_duplicated_maps():
    grid = G.GridSpec((5, 6), 1.0)
    s = L.EvidentialFastSLAM(grid, 6, "conjunctive", np.random.default_rng(1))
    rng = np.random.default_rng(2)
    s.maps[:] = rng.dirichlet([1] * 4, size=s.maps.shape[:2])
    s.poses[:] = rng.normal(size=(6, 3))
    before_maps, before_poses = s.maps.copy(), s.poses.copy()
    drawn = np.array([2, 2, 2, 0, 5, 0])
    parents = s._resample(drawn)
    assert s.copies == 6 - len(set(drawn.tolist()))  # 3 copies, not 6
    np.testing.assert_array_equal(s.maps, before_maps[parents])
    np.testing.assert_array_equal(s.poses, before_poses[parents])
    assert sorted(parents.tolist()) == sorted(drawn.tolist())
    # survivors keep their slots
    assert parents[0] == 0 and parents[2] == 2 and parents[5] == 5


def test_conjunctive_and_dempster_give_identical_trajectories(small_run):
    a = L.run_slam(small_run, 5, "conjunctive", np.random.default_rng(7))
    b = L.run_slam(small_run, 5, "dempster", np.random.default_rng(7))
    np.testing.assert_array_equal(a.estimates, b.estimates)
    np.testing.assert_array_equal(a.path, b.path)
    np.testing.assert_allclose(G.normalized_cells(a.map), b.map, atol=1e-10)
    assert a.map[..., G.EMPTY].max() > 0.05 and b.map[..., G.EMPTY].max() == 0


@pytest.mark.parametrize("rule", ["conjunctive", "yager", "cautious", "bayesian"])
def test_never_observed_cells_stay_at_the_prior(small_run, rule):
    s = L.EvidentialFastSLAM(small_run.grid, 3, rule, np.random.default_rng(4), start=small_run.poses[0])
    seen = np.zeros(small_run.grid.n_cells, bool)
    for i in range(len(small_run.scans)):
        s.predict(small_run.controls_before(i))
        c = S.sonar_cones(s.poses, s.mounts, s.grid, s.sonar)
        seen[c.cells[c.valid]] = True
        s.correct(small_run.scans[i])
    prior = G.bayesian_prior_map(1)[0] if rule == "bayesian" else G.vacuous_map(1)[0]
    maps = s.maps[:, :-1]
    assert np.all(maps[:, ~seen] == prior)
    assert seen.sum() > 20
    if rule == "bayesian":
        assert np.all(maps[..., G.THETA] == 0) and np.all(maps[..., G.EMPTY] == 0)
    else:
        assert np.all(np.abs(maps.sum(-1) - 1) < 1e-9) and maps.min() >= 0


def test_reduction_to_probabilistic_fastslam(small_run):
    """Sect. 4.1: with Bayesian maps and inverse models, evidential FastSLAM is probabilistic FastSLAM.

    The reference below is a plain occupancy-grid FastSLAM written from the probabilistic textbook
    recipe, cell by cell: log-odds map updates with the (pignistic) inverse model, and weights that
    are the expected first-hit likelihood over independent cells, mixed with random readings.
    """
    K, sonar = 4, S.SonarModel()
    rng_a, rng_b = np.random.default_rng(11), np.random.default_rng(11)
    slam = L.EvidentialFastSLAM(small_run.grid, K, "bayesian", rng_a, start=small_run.poses[0])
    M = small_run.grid.n_cells
    logodds = np.zeros((K, M))
    poses = np.tile(small_run.poses[0], (K, 1))
    for i in range(len(small_run.scans)):
        slam.predict(small_run.controls_before(i))
        w_evidential = slam.correct(small_run.scans[i])
        # --- the probabilistic reference, same random numbers
        for u in small_run.controls_before(i):
            poses = sample_motion(poses, u, small_run.dt, slam.motion, rng_b)
        cones = S.sonar_cones(poses, slam.mounts, slam.grid, sonar)
        weights = np.ones(K)
        new = logodds.copy()
        for k in range(K):
            for b, z in enumerate(small_run.scans[i]):
                cells = cones.cells[k, b][cones.valid[k, b]]
                mu = cones.mu[k, b][cones.valid[k, b]]
                brg = cones.bearing[k, b][cones.valid[k, b]]
                p = 1 / (1 + np.exp(-logodds[k, cells]))
                like, none_before = 0.0, 1.0
                for pi, m in zip(p, mu):  # expected first-hit likelihood
                    like += none_before * pi * np.exp(-0.5 * ((z - m) / sonar.sigma_z) ** 2)
                    none_before *= 1 - pi
                like += none_before * (z >= sonar.z_max)
                weights[k] *= (1 - sonar.eps_r) * like + sonar.eps_r
                inv = S.inverse_model(np.array(z), mu, sonar)
                inv = S.discount_cells(inv, S.border_discount(brg, sonar))
                p_inv = inv[:, G.OCC] + inv[:, G.THETA] / 2
                new[k, cells] += np.log(p_inv / (1 - p_inv))
        logodds = new
        np.testing.assert_allclose(w_evidential, weights, rtol=1e-9)
        drawn = L.resample_indices(weights, rng_b)
        # the particle set is a multiset; arrange it as the filter does (survivors keep their slot,
        # duplicates fill the slots of particles not drawn, in order) so the next noise draws match
        counts = np.bincount(drawn, minlength=K)
        slots = np.arange(K)
        slots[counts == 0] = np.repeat(np.arange(K), np.maximum(counts - 1, 0))
        assert sorted(slots.tolist()) == sorted(drawn.tolist())
        poses, logodds = poses[slots], logodds[slots]
        np.testing.assert_array_equal(slam.poses, poses)
        np.testing.assert_allclose(slam.maps[:, :-1, G.OCC], 1 / (1 + np.exp(-logodds)), atol=1e-9)


def test_bad_arguments():
    g = G.GridSpec((4, 4), 1.0)
    with pytest.raises(ebf.EBFError, match="unknown combination rule"):
        L.EvidentialFastSLAM(g, 3, "mean", np.random.default_rng(0))
    with pytest.raises(ebf.EBFError, match="Generator"):
        L.EvidentialFastSLAM(g, 3, "dempster", 0)
    s = L.EvidentialFastSLAM(g, 3, "dempster", np.random.default_rng(0))
    with pytest.raises(ebf.EBFError, match="one reading per sonar"):
        s.correct(np.ones(3))


def test_map_accuracy_counts_observed_cells():
    truth = np.array([[True, False], [False, False]])
    m = G.vacuous_map((2, 2))
    m[0, 0] = [0, 0.9, 0, 0.1]
    m[0, 1] = [0, 0, 0.8, 0.2]
    m[1, 0] = [0, 0.7, 0.1, 0.2]
    acc = L.map_accuracy(m, truth)
    assert acc["observed_cells"] == 3 and acc["accuracy"] == pytest.approx(2 / 3)
    assert acc["occupied_hit_rate"] == 1 and acc["free_hit_rate"] == 0.5
