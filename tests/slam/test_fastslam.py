"""Evidential FastSLAM (Fig. 4.2): resampling, rule equivalences, and the reduction to probabilistic FastSLAM."""

import numpy as np
import pytest

import ebf
from data_generators import sonar_world as SW



from ebf.slam.motion import sample_motion


@pytest.fixture(scope="module")
def small_run():
    return SW.simulate(1, seed=3, resolution=0.5).truncated(14)


def test_resample_indices_distribution():
    rng = np.random.default_rng(0)
    w = np.array([0.1, 0.0, 0.6, 0.3])
    n = 20_000
    for method in ("multinomial", "systematic"):
        counts = np.bincount(np.concatenate([ebf.resample(w, len(w), rng, method) for _ in range(n // 4)]), minlength=4)
        freq = counts / counts.sum()
        assert counts[1] == 0
        assert np.all(np.abs(freq - w) < 5 * np.sqrt(w * (1 - w) / counts.sum()) + 1e-12)
    # systematic resampling keeps each particle floor(K w) or ceil(K w) times
    c = np.bincount(ebf.resample(np.array([0.26, 0.24, 0.5]), len(np.array([0.26, 0.24, 0.5])), rng, "systematic"), minlength=3)
    assert c.tolist() in ([1, 0, 2], [0, 1, 2], [1, 1, 1], [1, 0, 2])
    with pytest.raises(ebf.EBFError):
        ebf.resample(np.zeros(3), len(np.zeros(3)), rng)
    assert ebf.effective_sample_size([1, 1, 1, 1]) == pytest.approx(4)


def test_tiled_maps_share_until_written():
    grid = ebf.slam.GridSpec((5, 6), 1.0)
    store = ebf.slam.TiledMaps(grid, 6, ebf.slam.vacuous_map(1)[0], tile=2)
    assert store.tiles_shape == (3, 3) and store.dense().shape == (6, 5, 6, 4)
    assert np.all(store.dense() == ebf.slam.vacuous_map((6, 5, 6)))          # all maps share the prior tile
    rng = np.random.default_rng(2)
    maps = rng.dirichlet([1] * 4, size=(6, 5, 6))
    store.load(maps)
    np.testing.assert_array_equal(store.dense(), maps)
    np.testing.assert_array_equal(store.dense(3), maps[3])
    drawn = np.array([2, 2, 2, 0, 5, 0])
    store.resample(drawn)
    assert store.copied == 0                                           # resampling copies nothing
    np.testing.assert_array_equal(store.dense(), maps[drawn])
    # map 1 writes cells 0 and 8 (tiles 0 and 1); map 0 writes cell 29 (tile 8); maps 0-2 share all three
    cells = np.array([[29, 0], [0, 8], [0, 0], [0, 0], [0, 0], [0, 0]])
    valid = np.zeros((6, 2), bool)
    valid[0, 0] = valid[1, :] = True
    ent = store.entries(cells, valid)
    assert store.unshare(ent) == 3                                     # one copy per shared tile written
    rows = store.rows(ent, cells, valid)
    pool = store.pool.reshape(-1, 4)
    pool[rows[valid]] = [0.0, 1.0, 0.0, 0.0]
    want = maps[drawn].reshape(6, 30, 4).copy()
    want[0, 29] = want[1, 0] = want[1, 8] = [0.0, 1.0, 0.0, 0.0]
    np.testing.assert_array_equal(store.dense().reshape(6, 30, 4), want)
    # a tile that every map sharing it writes is copied for all but one of them
    both = np.zeros((6, 2), bool)
    both[3, 0] = both[5, 0] = True                                     # maps 3 and 5 share tile 0 of old map 0
    assert store.unshare(store.entries(np.zeros((6, 2), np.int64), both)) == 1
    assert ebf.slam.TiledMaps(grid, 2, ebf.slam.vacuous_map(1)[0], tile=3).n_tiles == 4
    with pytest.raises(ebf.EBFError, match="tile"):
        ebf.slam.TiledMaps(grid, 2, ebf.slam.vacuous_map(1)[0], tile=0)


def test_resampling_moves_particles_without_copying_maps():
    grid = ebf.slam.GridSpec((5, 6), 1.0)
    s = ebf.slam.EvidentialFastSLAM(grid, 6, "conjunctive", np.random.default_rng(1))
    rng = np.random.default_rng(2)
    s.load_maps(rng.dirichlet([1] * 4, size=(6, 30)))
    s.poses[:] = rng.normal(size=(6, 3))
    before_maps, before_poses = s.dense_maps(), s.poses.copy()
    drawn = np.array([2, 2, 2, 0, 5, 0])
    s._resample(drawn)
    assert s.copies == 0
    np.testing.assert_array_equal(s.dense_maps(), before_maps[drawn])
    np.testing.assert_array_equal(s.poses, before_poses[drawn])


def test_conjunctive_and_dempster_give_identical_trajectories(small_run):
    a = ebf.slam.run_slam(small_run, 5, "conjunctive", np.random.default_rng(7))
    b = ebf.slam.run_slam(small_run, 5, "dempster", np.random.default_rng(7))
    np.testing.assert_array_equal(a.estimates, b.estimates)
    np.testing.assert_array_equal(a.path, b.path)
    np.testing.assert_allclose(ebf.slam.normalized_cells(a.map), b.map, atol=1e-10)
    assert a.map[..., ebf.slam.EMPTY].max() > 0.05 and b.map[..., ebf.slam.EMPTY].max() == 0


def test_resampling_only_below_the_ess_threshold(small_run):
    """With ``ess_threshold`` the log weights add up over the steps and the particles are resampled
    (and the sums reset) exactly at the steps where ESS < threshold·K; without it, at every step."""
    K = 6
    for threshold in (None, 0.9, 1e-9):
        s = ebf.slam.EvidentialFastSLAM(small_run.grid, K, "conjunctive", np.random.default_rng(8), start=small_run.poses[0],
                                 mounts=small_run.mounts, dt=small_run.dt, ess_threshold=threshold)
        total, resampled = np.zeros(K), []
        for i in range(len(small_run.scans)):
            s.predict(small_run.controls_before(i))
            w_step = s.correct(small_run.scans[i])
            total = total + np.log(w_step)
            w = np.exp(total - total.max())
            due = threshold is None or ebf.effective_sample_size(w) < threshold * K
            resampled.append(due)
            if not due:  # no resampling: every particle is its own parent
                assert np.array_equal(s.history_parents[-1], np.arange(K))
            else:
                total = np.zeros(K)
            np.testing.assert_allclose(s.log_weights, total, atol=1e-9)
            np.testing.assert_allclose(s.last_weights, w / w.sum(), atol=1e-12)
        if threshold is None:
            assert all(resampled)
        elif threshold == 1e-9:
            assert not any(resampled)  # never: every particle keeps its own lineage
        else:
            assert 0 < sum(resampled) < len(small_run.scans)  # some steps, not all (the test has teeth)


@pytest.mark.parametrize("rule", ["conjunctive", "yager", "cautious", "bayesian"])
def test_never_observed_cells_stay_at_the_prior(small_run, rule):
    s = ebf.slam.EvidentialFastSLAM(small_run.grid, 3, rule, np.random.default_rng(4), start=small_run.poses[0])
    seen = np.zeros(small_run.grid.n_cells, bool)
    for i in range(len(small_run.scans)):
        s.predict(small_run.controls_before(i))
        c = ebf.slam.sonar_cones(s.poses, s.mounts, s.grid, s.sonar)
        seen[c.cells[c.valid]] = True
        s.correct(small_run.scans[i])
    prior = ebf.slam.bayesian_prior_map(1)[0] if rule == "bayesian" else ebf.slam.vacuous_map(1)[0]
    maps = s.dense_maps().reshape(3, -1, 4)
    assert np.all(maps[:, ~seen] == prior)
    assert seen.sum() > 20
    if rule == "bayesian":
        assert np.all(maps[..., ebf.slam.THETA] == 0) and np.all(maps[..., ebf.slam.EMPTY] == 0)
    else:
        assert np.all(np.abs(maps.sum(-1) - 1) < 1e-9) and maps.min() >= 0


def test_reduction_to_probabilistic_fastslam(small_run):
    """Sect. 4.1: with Bayesian maps and inverse models, evidential FastSLAM is probabilistic FastSLAM.

    The reference below is a plain occupancy-grid FastSLAM written from the probabilistic textbook
    recipe, cell by cell: log-odds map updates with the (pignistic) inverse model, and weights that
    are the expected first-hit likelihood over independent cells, mixed with random readings.
    """
    K, sonar = 4, ebf.slam.SonarModel()
    rng_a, rng_b = np.random.default_rng(11), np.random.default_rng(11)
    slam = ebf.slam.EvidentialFastSLAM(small_run.grid, K, "bayesian", rng_a, start=small_run.poses[0])
    M = small_run.grid.n_cells
    logodds = np.zeros((K, M))
    poses = np.tile(small_run.poses[0], (K, 1))
    for i in range(len(small_run.scans)):
        slam.predict(small_run.controls_before(i))
        w_evidential = slam.correct(small_run.scans[i])
        # --- the probabilistic reference, same random numbers
        for u in small_run.controls_before(i):
            poses = sample_motion(poses, u, small_run.dt, slam.motion, rng_b)
        cones = ebf.slam.sonar_cones(poses, slam.mounts, slam.grid, sonar)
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
                inv = ebf.slam.inverse_model(np.array(z), mu, sonar)
                inv = ebf.slam.discount_cells(inv, ebf.slam.border_discount(brg, sonar))
                p_inv = inv[:, ebf.slam.OCC] + inv[:, ebf.slam.THETA] / 2
                new[k, cells] += np.log(p_inv / (1 - p_inv))
        logodds = new
        np.testing.assert_allclose(w_evidential, weights, rtol=1e-9)
        drawn = ebf.resample(weights, len(weights), rng_b)
        poses, logodds = poses[drawn], logodds[drawn]
        np.testing.assert_array_equal(slam.poses, poses)
        np.testing.assert_allclose(slam.dense_maps().reshape(K, M, 4)[..., ebf.slam.OCC], 1 / (1 + np.exp(-logodds)),
                                   atol=1e-9)


@pytest.mark.parametrize("rule", ["conjunctive", "dempster", "yager", "cautious"])
def test_fast_step_equals_the_public_models(small_run, rule):
    """The filter's step (tiles shared until written, cones cut 10 σ_z behind the reading, cones in
    groups, the rules on channels) against a dense filter written with the public functions: full
    cones (sonar_cones), importance_weight, inverse_model + discount_cells and combine_cells."""
    K, sonar = 5, ebf.slam.SonarModel()
    slam = ebf.slam.EvidentialFastSLAM(small_run.grid, K, rule, np.random.default_rng(21), start=small_run.poses[0],
                                chunk_cells=700)   # small groups, so one step runs several of them
    rng = np.random.default_rng(21)
    M = small_run.grid.n_cells
    maps = np.broadcast_to(ebf.slam.vacuous_map(1), (K, M, 4)).copy()
    poses = np.tile(small_run.poses[0], (K, 1))
    copies = 0
    for i in range(len(small_run.scans)):
        slam.predict(small_run.controls_before(i))
        w_fast = slam.correct(small_run.scans[i])
        for u in small_run.controls_before(i):
            poses = sample_motion(poses, u, small_run.dt, slam.motion, rng)
        c = ebf.slam.sonar_cones(poses, slam.mounts, slam.grid, sonar)
        z = np.broadcast_to(np.minimum(small_run.scans[i], sonar.z_max), (K, 8))
        rows = np.arange(K)[:, None, None]
        cells = np.where(c.valid[..., None], maps[rows, c.cells], ebf.slam.vacuous_map(1))
        w = ebf.slam.importance_weight(z, cells, c.mu, sonar, c.valid).prod(axis=1)
        inv = ebf.slam.discount_cells(ebf.slam.inverse_model(z, c.mu, sonar, c.valid),
                               np.where(c.valid, ebf.slam.border_discount(c.bearing, sonar), 1.0))
        new = ebf.slam.combine_cells(cells, inv, rule)
        maps[np.broadcast_to(rows, c.cells.shape)[c.valid], c.cells[c.valid]] = new[c.valid]   # disjoint cones
        np.testing.assert_allclose(w_fast, w, rtol=1e-9)
        drawn = ebf.resample(w, len(w), rng)                 # the filter resamples at the end of its step
        poses, maps = poses[drawn], maps[drawn]
        np.testing.assert_array_equal(slam.poses, poses)
        np.testing.assert_allclose(slam.dense_maps().reshape(K, M, 4), maps, atol=1e-9)
        copies += K - len(set(drawn.tolist()))
    # shared tiles were copied on write, far fewer cells than whole maps for the duplicates
    tile_cells = slam.store.tile ** 2
    assert 0 < slam.copies * tile_cells < copies * M


def test_mapping_with_known_poses_and_scan_plausibility(small_run):
    sonar = ebf.slam.SonarModel()
    m = ebf.slam.map_from_known_poses(small_run, "conjunctive", n_scans=6)
    # the same map by the public functions along the true poses
    M = small_run.grid.n_cells
    want = ebf.slam.vacuous_map(M)
    mounts = ebf.slam.checked_mounts(small_run.mounts, sonar)
    for i in range(6):
        c = ebf.slam.sonar_cones(small_run.true_scan_poses[i][None], mounts, small_run.grid, sonar)
        z = np.minimum(small_run.scans[i], sonar.z_max)[None]
        v = c.valid
        inv = ebf.slam.discount_cells(ebf.slam.inverse_model(z, c.mu, sonar, v), np.where(v, ebf.slam.border_discount(c.bearing, sonar), 1.0))
        want[c.cells[v]] = ebf.slam.conjunctive_cells(want[c.cells[v]], inv[v])
    np.testing.assert_allclose(m.reshape(M, 4), want, atol=1e-9)
    # the weights of a few poses against that fixed map
    poses = small_run.true_scan_poses[6] + np.array([[0, 0, 0], [0.3, 0, 0], [0, -0.4, 0.1]])
    z = np.minimum(small_run.scans[6], sonar.z_max)
    got = ebf.slam.scan_plausibility(m, poses, small_run.scans[6], small_run.grid, small_run.mounts)
    c = ebf.slam.sonar_cones(poses, mounts, small_run.grid, sonar)
    cells = np.where(c.valid[..., None], want[c.cells], ebf.slam.vacuous_map(1))
    ref = ebf.slam.importance_weight(np.broadcast_to(z, (3, 8)), cells, c.mu, sonar, c.valid).prod(axis=1)
    np.testing.assert_allclose(got, ref, rtol=1e-9)
    # and the filter's own weights (tail-cut cones, grouped kernels, tiled maps) from the same map and poses
    s = ebf.slam.EvidentialFastSLAM(small_run.grid, 3, "conjunctive", np.random.default_rng(0), mounts=small_run.mounts)
    s.load_maps(np.broadcast_to(m, (3,) + m.shape))
    s.poses[:] = poses
    np.testing.assert_allclose(got, s.correct(small_run.scans[6], resample=False), rtol=1e-9)


def test_bad_arguments():
    g = ebf.slam.GridSpec((4, 4), 1.0)
    with pytest.raises(ebf.OptionError, match="rule='mean'"):
        ebf.slam.EvidentialFastSLAM(g, 3, "mean", np.random.default_rng(0))
    with pytest.raises(ebf.RandomStateError, match="Generator"):
        ebf.slam.EvidentialFastSLAM(g, 3, "dempster", 0)
    s = ebf.slam.EvidentialFastSLAM(g, 3, "dempster", np.random.default_rng(0))
    with pytest.raises(ebf.ShapeError, match="scan must have shape"):
        s.correct(np.ones(3))


G4 = ebf.slam.GridSpec((20, 20), 0.5)


@pytest.mark.parametrize("kwargs, error, match", [
    ({"start": (np.nan, 0.0, 0.0)}, ebf.ShapeError, "start pose must be finite"),
    ({"start": (np.inf, 0.0, 0.0)}, ebf.ShapeError, "start pose must be finite"),
    ({"start": (0.0, 0.0)}, ebf.ShapeError, "start pose must have shape"),
    ({"dt": -0.1}, ebf.EBFError, "dt must be >"),
    ({"dt": float("nan")}, ebf.EBFError, "dt must be finite"),
    ({"mounts": [0.0, np.nan]}, ebf.ShapeError, "mounts must be finite"),
    ({"K": 0}, ebf.EBFError, r"K \(the number of particles\) must be >= 1"),
    ({"K": 2.5}, ebf.EBFError, r"K \(the number of particles\) must be an integer"),
    ({"ess_threshold": float("nan")}, ebf.EBFError, "ess_threshold must be finite"),
    ({"resampling": "stratified"}, ebf.OptionError, "resampling"),
])
def test_filter_rejects_bad_construction(kwargs, error, match):
    # regression (issue 11): these used to run on silently with NaN poses
    args = {"K": 3, "start": (5.0, 5.0, 0.0)} | kwargs
    with pytest.raises(error, match=match):
        ebf.slam.EvidentialFastSLAM(G4, args.pop("K"), "conjunctive", np.random.default_rng(0), **args)


def test_filter_rejects_bad_controls_and_indices():
    s = ebf.slam.EvidentialFastSLAM(G4, 3, "conjunctive", np.random.default_rng(0), start=(5.0, 5.0, 0.0))
    with pytest.raises(ebf.ShapeError, match=r"controls must have shape \(any, 2\), got \(2, 3\)"):
        s.predict(np.zeros((2, 3)))                       # used to be read as (3, 2)
    with pytest.raises(ebf.ShapeError, match=r"got \(3,\)"):
        s.predict(np.zeros(3))                            # used to crash inside numpy
    with pytest.raises(ebf.ShapeError, match="finite"):
        s.predict([[0.1, np.nan]])
    s.predict(np.zeros((0, 2)))                           # no controls: nothing moves
    assert np.all(s.poses == [5.0, 5.0, 0.0])
    with pytest.raises(ebf.ShapeError, match="finite"):
        s.correct(np.full(8, np.nan))
    with pytest.raises(ebf.ShapeError, match="non-negative"):
        s.correct(-np.ones(8))
    with pytest.raises(ebf.SubsetError, match=r"particle k must lie in \[0, 3\)"):
        s.map(99)                                         # used to be an IndexError
    with pytest.raises(ebf.SubsetError):
        s.path(99)
    with pytest.raises(ebf.SubsetError):
        s.path(-1)                                        # no silent wrap-around to the last particle
    assert s.map(2).shape == (20, 20, 4) and s.path(0).shape == (1, 3)


def test_run_slam_checks_its_run(small_run):
    with pytest.raises(ebf.EBFError, match="SlamRun"):
        ebf.slam.run_slam({"scans": []}, 3, "conjunctive", np.random.default_rng(0))
    with pytest.raises(ebf.EBFError, match="n_scans"):
        ebf.slam.run_slam(small_run, 3, "conjunctive", np.random.default_rng(0), n_scans=0)
    with pytest.raises(ebf.EBFError, match="z_max"):
        ebf.slam.run_slam(small_run, 3, "conjunctive", np.random.default_rng(0), sonar=ebf.slam.SonarModel(z_max=4.0))
    with pytest.raises(ebf.EBFError, match="z_max"):
        ebf.slam.map_from_known_poses(small_run, sonar=ebf.slam.SonarModel(z_max=4.0))


def test_slam_run_record_is_typed_and_read_only(small_run):
    assert isinstance(small_run, ebf.slam.SlamRun) and small_run.z_max == ebf.slam.Z_MAX == ebf.slam.SonarModel().z_max
    with pytest.raises(ValueError):
        small_run.scans[0, 0] = 1.0                       # arrays are read-only
    with pytest.raises(AttributeError):
        small_run.dt = 0.1                                # frozen
    bad = dict(controls=small_run.controls, dt=small_run.dt, poses=small_run.poses, scan_steps=small_run.scan_steps,
               scans=small_run.scans, mounts=small_run.mounts, truth=small_run.truth, grid=small_run.grid,
               segments=small_run.segments, z_max=small_run.z_max)
    with pytest.raises(ebf.ShapeError, match="poses must have shape"):
        ebf.slam.SlamRun(**(bad | {"poses": small_run.poses[:-1]}))
    with pytest.raises(ebf.ShapeError, match="scans must lie in"):
        ebf.slam.SlamRun(**(bad | {"scans": small_run.scans + 10}))
    with pytest.raises(ebf.ShapeError, match="truth"):
        ebf.slam.SlamRun(**(bad | {"truth": small_run.truth.astype(int)}))
    with pytest.raises(ebf.SubsetError):
        small_run.controls_before(99)
    with pytest.raises(ebf.EBFError):
        small_run.truncated(0)


def test_diagnostics_are_recorded(small_run):
    res = ebf.slam.run_slam(small_run, 6, "conjunctive", np.random.default_rng(1))
    n = small_run.n_scans
    assert res.ess.shape == res.log_weight_spread.shape == res.survivors.shape == res.lineages.shape == (n,)
    assert np.all((res.ess >= 1 - 1e-9) & (res.ess <= 6 + 1e-9)) and np.all(res.log_weight_spread >= 0)
    assert np.all((res.survivors >= 1) & (res.survivors <= 6)) and res.survivors[-1] == 6   # last step: no resampling
    # lineages: non-decreasing towards the present, K at the end
    assert np.all(np.diff(res.lineages) >= 0) and res.lineages[-1] == 6


def test_lineage_counts_follow_the_parents():
    s = ebf.slam.EvidentialFastSLAM(G4, 4, "conjunctive", np.random.default_rng(0), start=(5.0, 5.0, 0.0))
    s.history_parents = [np.arange(4), np.array([0, 0, 1, 1]), np.array([2, 3, 2, 2])]
    s.history_poses = [s.poses.copy()] * 3
    # today's particles descend from step-1 particles {2, 3}, which descend from step-0 particle {1}
    assert ebf.slam.lineage_counts(s).tolist() == [1, 2, 4]


def test_slam_repetition_is_identical_serial_threads_processes(small_run):
    from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor
    runs = [(small_run, 4, rule, seed, 8) for rule in ("conjunctive", "yager") for seed in (1, 2)]
    serial = [ebf.slam.slam_repetition(*r) for r in runs]
    with ThreadPoolExecutor(2) as pool:
        threads = ebf.run_repetitions(ebf.slam.slam_repetition, runs, pool)
    with ProcessPoolExecutor(2) as pool:
        procs = ebf.run_repetitions(ebf.slam.slam_repetition, runs, pool)
    for a, b, c in zip(serial, threads, procs):
        np.testing.assert_array_equal(a.estimates, b.estimates)
        np.testing.assert_array_equal(a.estimates, c.estimates)
        np.testing.assert_array_equal(a.map, c.map)
    assert not np.array_equal(serial[0].estimates, serial[1].estimates)    # the seed matters


def test_map_accuracy_counts_observed_cells():
    truth = np.array([[True, False], [False, False]])
    m = ebf.slam.vacuous_map((2, 2))
    m[0, 0] = [0, 0.9, 0, 0.1]
    m[0, 1] = [0, 0, 0.8, 0.2]
    m[1, 0] = [0, 0.7, 0.1, 0.2]
    acc = ebf.slam.map_accuracy(m, truth)
    assert acc["observed_cells"] == 3 and acc["accuracy"] == pytest.approx(2 / 3)
    assert acc["occupied_hit_rate"] == 1 and acc["free_hit_rate"] == 0.5


@pytest.fixture(scope="module")
def world2_run():
    return SW.simulate(2, seed=0)


def test_localization_profile_peaks_at_the_true_pose(world2_run):
    """The check that model and simulator agree (issue 10): against a map built from the true poses, the
    parabola fitted to the scans' log-weights averaged over 20 scans peaks within one cell (15 cm) of
    the true position, beyond three jackknife standard errors, and its heading vertex is within one
    degree up to three standard errors — with the arc cause prior. With the thesis' prior, whose
    walls grow toward the robot, the profiles are flat or peak elsewhere."""
    offsets = np.round(np.arange(-0.3, 0.301, 0.05), 10)
    angles = np.deg2rad(np.arange(-6, 6.01, 0.5))
    probe = range(400, 440, 2)
    arc = ebf.slam.localization_profile(world2_run, 400, probe, offsets, angles, sonar=ebf.slam.SonarModel(cause_prior="arc"))
    vx, vy, vh = arc.vertices()
    assert vx.concave and vy.concave and vh.concave
    assert abs(vx.vertex) + 3 * vx.se <= 0.15 and abs(vy.vertex) + 3 * vy.se <= 0.15
    assert abs(vh.vertex) - 3 * vh.se <= np.deg2rad(1.0)
    px, py, ph = arc.peaks()
    assert abs(px) <= 0.15 + 1e-9 and abs(py) <= 0.15 + 1e-9
    assert arc.x.shape == (20, len(offsets)) and arc.heading.shape == (20, len(angles))
    assert np.all(arc.x[:, offsets == 0] == 0)
    # the mean profile drops by more than half a nat 30 cm away on either side: the scans do separate poses
    mx, my, _ = arc.mean()
    assert mx[[0, -1]].max() < -0.5 and my[[0, -1]].max() < -0.5
    thesis = ebf.slam.localization_profile(world2_run, 400, probe, offsets, angles)
    tx, ty, th = thesis.vertices()
    # no peak at the truth: on some axis the profile has no peak, or peaks more than a cell away (beyond 3 SE)
    assert any(not v.concave or abs(v.vertex) - 3 * v.se > 0.15 for v in (tx, ty))
    tmx, tmy, _ = thesis.mean()
    assert max(tmx[[0, -1]].max(), tmy[[0, -1]].max()) > -0.5       # flat: 30 cm away is about as likely


def test_profile_vertices_and_gains_on_known_profiles():
    offsets = np.round(np.arange(-0.3, 0.301, 0.05), 10)
    angles = np.deg2rad(np.arange(-6, 6.01, 1.0))
    rng = np.random.default_rng(4)
    n = 30

    def rows(at, top, noise):
        base = -20 * (at - top) ** 2 + 20 * (0 - top) ** 2        # 0 at offset 0, as the profiles are
        r = base + noise * rng.normal(size=(n, len(at)))
        return r - r[:, [int(np.flatnonzero(at == 0)[0])]]

    exact = ebf.slam.LocalizationProfile(offsets, angles, rows(offsets, 0.07, 0), rows(offsets, -0.4, 0),
                                         rows(angles, 0.02, 0), np.arange(n))
    vx, vy, vh = exact.vertices()
    assert vx.vertex == pytest.approx(0.07) and vx.se == pytest.approx(0, abs=1e-12) and vx.concave
    assert vy.vertex == pytest.approx(offsets.min()) and vy.concave          # vertex outside the range: clipped
    assert vh.vertex == pytest.approx(0.02)
    gx, _, _ = exact.gains()
    assert gx.offset == pytest.approx(0.05) and gx.gain == pytest.approx(-20 * 0.02 ** 2 + 20 * 0.07 ** 2)
    assert gx.se == pytest.approx(0, abs=1e-12)
    # the jackknife SE is the spread of the vertex over independent sets of scans (within 30 %)
    vertex, se = [], []
    for _ in range(200):
        p = ebf.slam.LocalizationProfile(offsets, angles, rows(offsets, 0.07, 0.3), rows(offsets, 0.0, 0.3),
                                         rows(angles, 0.0, 0.3), np.arange(n))
        v = p.vertices()[0]
        vertex.append(v.vertex)
        se.append(v.se)
    assert np.mean(se) == pytest.approx(np.std(vertex), rel=0.3)
    convex = ebf.slam.LocalizationProfile(offsets, angles, -rows(offsets, 0.1, 0), rows(offsets, 0, 0),
                                          rows(angles, 0, 0), np.arange(n))
    assert not convex.vertices()[0].concave and convex.vertices()[0].vertex in (offsets.min(), offsets.max())
    with pytest.raises(ebf.EBFError, match="two"):
        ebf.slam.LocalizationProfile(offsets, angles, exact.x[:1], exact.y[:1], exact.heading[:1], np.arange(1)).vertices()


def test_localization_profile_rejects_bad_arguments(small_run):
    with pytest.raises(ebf.EBFError, match="after the"):
        ebf.slam.localization_profile(small_run, 5, [3])
    with pytest.raises(ebf.SubsetError):
        ebf.slam.localization_profile(small_run, 5, [99])
    with pytest.raises(ebf.ShapeError, match="contain 0"):
        ebf.slam.localization_profile(small_run, 5, [6], offsets=[0.1, 0.2])
