"""Fuzz: the sonar models, evidential FastSLAM and the sonar simulator (ebf.slam.sonar, ebf.slam.fastslam,
data_generators.sonar_world).

Valid random inputs must satisfy the models' identities (closed form = recursion = brute force,
inverse model = GBT oracle, masses sum to 1, plausibilities in [ε_r, 1]); invalid ones (NaN, inf,
negative, wrong shapes and dtypes, strings, bools, out-of-range indices, K = 0) must raise an
``ebf.EBFError`` subclass — never another exception, never NaN.
"""

import functools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import ebf
from conftest import FUZZ_EXAMPLES, assert_no_nan, call_rejecting, fuzz
from data_generators import sonar_world as SW

COVERS = {
    "ebf.slam.SonarModel", "ebf.slam.cause_plausibility", "ebf.slam.max_range_plausibility", "ebf.slam.causes",
    "ebf.slam.forward_plausibility", "ebf.slam.importance_weight", "ebf.slam.importance_weight_recursive",
    "ebf.slam.importance_weight_brute_force", "ebf.slam.importance_weight_kernel", "ebf.slam.inverse_model",
    "ebf.slam.inverse_model_kernel", "ebf.slam.inverse_model_by_gbt", "ebf.slam.border_discount",
    "ebf.slam.discount_cells",
    "ebf.slam.SlamRun", "ebf.slam.EvidentialFastSLAM", "ebf.slam.TiledMaps", "ebf.slam.SlamResult", "ebf.slam.run_slam",
    "ebf.slam.slam_repetition", "ebf.slam.position_errors", "ebf.slam.map_accuracy", "ebf.slam.covered_cells",
    "ebf.slam.map_from_known_poses", "ebf.slam.scan_plausibility", "ebf.slam.LocalizationProfile",
    "ebf.slam.localization_profile", "ebf.slam.lineage_counts", "ebf.slam.ProfileVertex", "ebf.slam.ProfileGain",
    "data_generators.sonar_world.World", "data_generators.sonar_world.OdometryError",
    "data_generators.sonar_world.world1", "data_generators.sonar_world.world2", "data_generators.sonar_world.make_world",
    "data_generators.sonar_world.rasterize", "data_generators.sonar_world.follow_waypoints",
    "data_generators.sonar_world.simulate_scans", "data_generators.sonar_world.simulate",
    "data_generators.sonar_world.load_run", "data_generators.sonar_world.main",
}

BAD_NUMBERS = [np.nan, np.inf, -np.inf, -1.0, "3", True, None, 1e308]
EXTREMES = st.sampled_from([0.0, 1e-300, 1e-12, 0.5, 1.0 - 1e-12, 1.0])


@functools.lru_cache(maxsize=1)
def small_run() -> ebf.slam.SlamRun:
    return SW.simulate(1, seed=3, resolution=0.5).truncated(6)


def models():
    return st.builds(ebf.slam.SonarModel, sigma_z=st.floats(0.05, 1.0), eps_r=st.floats(0.0, 0.5),
                     z_max=st.just(8.0), pi_c=st.floats(0.0, 0.9), cause_prior=st.sampled_from(ebf.slam.CAUSE_PRIORS))


@st.composite
def cones(draw, max_cells=8):
    n = draw(st.integers(1, max_cells))
    mu = np.sort(np.array(draw(st.lists(st.floats(0.1, 7.5), min_size=n, max_size=n))))
    w = np.array(draw(st.lists(st.lists(st.one_of(EXTREMES, st.floats(0, 1)), min_size=4, max_size=4), min_size=n, max_size=n)))
    w = w + 1e-9
    cells = w / w.sum(axis=1, keepdims=True)
    z = draw(st.one_of(st.floats(0.0, 8.0), st.sampled_from([0.0, 8.0])))
    return z, cells, mu


# -- sonar models: valid inputs --------------------------------------------------------------------

@fuzz
@given(cones(), models())
def test_weights_agree_and_stay_in_range(cone, model):
    z, cells, mu = cone
    closed = float(ebf.slam.importance_weight(np.array(z), cells, mu, model))
    rec = ebf.slam.importance_weight_recursive(z, cells, mu, model)
    assert model.eps_r - 1e-12 <= closed <= 1 + 1e-12
    assert abs(closed - rec) < 1e-10
    if len(mu) <= 6:
        assert abs(closed - ebf.slam.importance_weight_brute_force(z, cells, mu, model)) < 1e-10
    n = ebf.slam.normalized_cells(cells)
    l = ebf.slam.cause_plausibility(z, mu, model.sigma_z)
    kernel = ebf.slam.importance_weight_kernel(np.array(z), l, n[:, 1], n[:, 2], n[:, 3], model)
    assert abs(float(kernel) - closed) < 1e-12
    # a categorical map: the weight is the forward model (4.40)
    subsets = [int(s) for s in np.argmax(cells[:, 1:], axis=1) + 1]
    cat = np.zeros_like(cells)
    cat[np.arange(len(mu)), [{1: 1, 2: 2, 3: 3}[s] for s in subsets]] = 1.0
    fwd = float(ebf.slam.forward_plausibility(np.array(z), subsets, mu, model))
    assert abs(float(ebf.slam.importance_weight(np.array(z), cat, mu, model)) - fwd) < 1e-10
    assert ebf.slam.causes(subsets)[-1] <= len(mu)
    assert float(ebf.slam.max_range_plausibility(z, model.z_max)) == float(z >= model.z_max)


@fuzz
@given(cones(max_cells=6), models())
def test_inverse_model_is_the_gbt(cone, model):
    z, _, mu = cone
    fast = ebf.slam.inverse_model(np.array(z), mu, model)
    assert_no_nan(fast)
    np.testing.assert_allclose(fast.sum(-1), 1, atol=1e-12)
    assert np.all(fast >= -1e-12) and np.all(fast[:, 3] >= model.eps_r - 1e-9)
    np.testing.assert_allclose(fast, ebf.slam.inverse_model_by_gbt(z, mu, model), atol=1e-9)
    l = ebf.slam.cause_plausibility(z, mu, model.sigma_z)
    occ, free = ebf.slam.inverse_model_kernel(np.array(z), l, model, np.ones_like(l))
    np.testing.assert_allclose(occ, fast[:, 1], atol=1e-12)
    np.testing.assert_allclose(free, fast[:, 2], atol=1e-12)


@fuzz
@given(st.lists(st.floats(-3.2, 3.2), min_size=1, max_size=10), st.floats(0, 1), models())
def test_border_discount_and_discounting(bearings, rate, model):
    a = ebf.slam.border_discount(np.array(bearings), model)
    assert np.all((a >= 0) & (a <= model.border_discount + 1e-12))
    cells = ebf.slam.vacuous_map(len(bearings))
    cells[:, 1], cells[:, 3] = 0.7, 0.3
    d = ebf.slam.discount_cells(cells, np.full(len(bearings), rate))
    np.testing.assert_allclose(d.sum(-1), 1, atol=1e-12)
    np.testing.assert_allclose(d[:, 1], 0.7 * (1 - rate), atol=1e-12)


# -- sonar models: invalid inputs ------------------------------------------------------------------

@fuzz
@given(st.sampled_from(BAD_NUMBERS), st.sampled_from(["sigma_z", "eps_r", "z_max", "pi_c", "half_angle",
                                                        "border_start", "border_discount", "cause_prior"]))
def test_sonar_model_rejects_bad_parameters(bad, name):
    if name == "cause_prior":
        bad = "somewhere" if bad is None else bad
    if bad == 1e308 and name in ("sigma_z", "z_max"):
        bad = -1.0
    ok, _ = call_rejecting(ebf.slam.SonarModel, **{name: bad})
    assert not ok


@fuzz
@given(st.sampled_from([np.nan, np.inf, -1.0, "a", True]), st.integers(0, 12))
def test_sonar_functions_reject_bad_values(bad, which):
    m = ebf.slam.SonarModel(z_max=8.0)
    mu = np.array([1.0, 2.0, 3.0])
    cells = np.tile([0.0, 0.2, 0.3, 0.5], (3, 1))
    badarr = np.array([1.0, bad, 2.0], dtype=object if isinstance(bad, str) else None) if not isinstance(bad, bool) else np.array([True, False, True])
    calls = [
        lambda: ebf.slam.cause_plausibility(badarr, mu, 0.1),
        lambda: ebf.slam.cause_plausibility(1.0, mu, bad),
        lambda: ebf.slam.max_range_plausibility(badarr, 5.0),
        lambda: ebf.slam.causes([1, bad, 2]),
        lambda: ebf.slam.forward_plausibility(np.array(1.0), [2, 3, 1], badarr, m),
        lambda: ebf.slam.importance_weight(badarr, np.broadcast_to(cells, (3, 3, 4)), mu, m),
        lambda: ebf.slam.importance_weight_recursive(bad, cells, mu, m),
        lambda: ebf.slam.importance_weight_brute_force(1.0, np.where(cells == 0.2, bad, cells) if not isinstance(bad, str) else "cells", mu, m),
        lambda: ebf.slam.importance_weight_kernel(np.array(1.0), badarr, cells[:, 1], cells[:, 2], cells[:, 3], m),
        lambda: ebf.slam.inverse_model(np.array(1.0), badarr, m),
        lambda: ebf.slam.inverse_model_kernel(np.array(1.0), badarr, m),
        lambda: ebf.slam.inverse_model_by_gbt(bad, mu, m),
        lambda: ebf.slam.discount_cells(cells, badarr),
    ]
    ok, _ = call_rejecting(calls[which])
    if which == 3 and bad is True:
        assert not ok
    elif not (bad == np.inf and which in (4, 9)):     # +inf distances are padding (plausibility 0)
        assert not ok, f"call {which} accepted {bad!r}"


def test_sonar_functions_reject_bad_shapes_and_sizes():
    m = ebf.slam.SonarModel(z_max=8.0)
    cells = np.tile([0.0, 0.2, 0.3, 0.5], (3, 1))
    for call in [
        lambda: ebf.slam.forward_plausibility(np.array(1.0), [2, 3], np.array([1.0, 2.0, 3.0]), m),
        lambda: ebf.slam.importance_weight(np.ones(2), np.broadcast_to(cells, (3, 3, 4)), np.ones(3), m),
        lambda: ebf.slam.importance_weight(np.ones(3), cells[:, :3], np.ones(3), m),
        lambda: ebf.slam.importance_weight_recursive(1.0, cells, np.ones(2), m),
        lambda: ebf.slam.importance_weight_recursive(np.ones(2), cells, np.ones(3), m),
        lambda: ebf.slam.importance_weight_recursive(1.0, np.tile(cells[:1], (500, 1)), np.linspace(0, 5, 500), m),
        lambda: ebf.slam.importance_weight_brute_force(1.0, np.tile(cells[:1], (13, 1)), np.linspace(0, 5, 13), m),
        lambda: ebf.slam.inverse_model_by_gbt(1.0, np.linspace(0, 5, 11), m),
        lambda: ebf.slam.inverse_model(np.array(1.0), np.ones(3), m, valid=np.ones(3)),
        lambda: ebf.slam.discount_cells(cells * 2, np.zeros(3)),
        lambda: ebf.slam.border_discount(np.array([np.nan]), m),
        lambda: ebf.slam.importance_weight(np.ones(3), np.broadcast_to(cells, (3, 3, 4)), np.ones(3), "model"),
    ]:
        ok, _ = call_rejecting(call)
        assert not ok


# -- the filter ------------------------------------------------------------------------------------

@settings(fuzz, max_examples=max(6, FUZZ_EXAMPLES // 4))     # whole filter runs: a quarter of the budget
@given(st.integers(1, 4), st.sampled_from(ebf.slam.RULES), st.integers(0, 2**31),
       st.sampled_from(["multinomial", "systematic"]), st.sampled_from([None, 0.5, 1.0]))
def test_filter_on_valid_runs(K, rule, seed, resampling, ess):
    run = small_run()
    keep = {}
    res = ebf.slam.run_slam(run, K, rule, np.random.default_rng(seed), n_scans=3, keep=keep, resampling=resampling,
                            ess_threshold=ess)
    assert_no_nan(res.estimates)
    assert_no_nan(res.map)
    np.testing.assert_allclose(res.map.sum(-1), 1, atol=1e-9)
    np.testing.assert_allclose(res.errors, ebf.slam.position_errors(run.true_scan_poses[:3], res.estimates))
    assert np.all((res.ess >= 1 - 1e-9) & (res.ess <= K + 1e-9))
    lin = ebf.slam.lineage_counts(keep["filter"])
    assert lin[-1] == K and np.all(np.diff(lin) >= 0) and lin[0] >= 1
    again = ebf.slam.slam_repetition(run, K, rule, seed, 3, resampling=resampling, ess_threshold=ess)
    np.testing.assert_array_equal(again.estimates, res.estimates)
    assert isinstance(ebf.slam.SlamResult(rule, res.estimates, res.path, res.errors, res.map, 0.0, 0), ebf.slam.SlamResult)
    f = keep["filter"]
    k = int(np.random.default_rng(seed).integers(K))
    assert f.path(k).shape == (4, 3) and f.map(k).shape == run.grid.shape + (4,)
    store = f.store
    assert isinstance(store, ebf.slam.TiledMaps) and store.dense(k).shape == run.grid.shape + (4,)


@fuzz
@given(st.sampled_from(BAD_NUMBERS + [[0.0, 0.0], np.zeros((2, 3))]), st.integers(0, 11))
def test_filter_rejects_bad_inputs(bad, which):
    run = small_run()
    g = run.grid
    rng = np.random.default_rng(0)
    f = ebf.slam.EvidentialFastSLAM(g, 3, "conjunctive", rng, start=run.poses[0])
    calls = [
        lambda: ebf.slam.EvidentialFastSLAM(g, bad, "conjunctive", rng),
        lambda: ebf.slam.EvidentialFastSLAM(g, 3, "conjunctive", rng, start=(1.0, bad, 0.0)),
        lambda: ebf.slam.EvidentialFastSLAM(g, 3, "conjunctive", rng, dt=bad),
        lambda: ebf.slam.EvidentialFastSLAM(g, 3, "conjunctive", rng, mounts=[0.0, bad]),
        lambda: f.predict(np.array([[0.1, bad]], dtype=object) if isinstance(bad, (str, type(None))) else np.array([[0.1, bad]]) if np.ndim(bad) == 0 else bad),
        lambda: f.correct(np.full(8, bad) if np.ndim(bad) == 0 else bad),
        lambda: f.map(bad if np.ndim(bad) == 0 else 99),
        lambda: f.path(99 if np.ndim(bad) else (bad if not isinstance(bad, float) or not np.isfinite(bad) else -1)),
        lambda: ebf.slam.run_slam(run, 3, "conjunctive", rng, n_scans=bad if np.ndim(bad) == 0 else 0),
        lambda: ebf.slam.position_errors([[0.0, bad]] if np.ndim(bad) == 0 else bad, [[0.0, 0.0]]),
        lambda: ebf.slam.TiledMaps(g, bad if np.ndim(bad) == 0 else 0, [0.0, 0.0, 0.0, 1.0]),
        lambda: ebf.slam.scan_plausibility(ebf.slam.vacuous_map(g.shape), [[1.0, bad, 0.0]] if np.ndim(bad) == 0 else bad,
                                            run.scans[0], g, run.mounts),
    ]
    scalar = np.ndim(bad) == 0
    if not scalar and which in (1, 3, 9, 11):
        return                               # a list inside a list: ragged input (see ebf.validation)
    ok, out = call_rejecting(calls[which])
    # a finite coordinate, however odd, is a valid pose or angle (True inside a list of floats is
    # numpy's 1.0); a huge dt is a valid period; a negative turn rate is a valid control
    valid = scalar and ((which in (1, 3, 9, 11) and (bad in (-1.0, 1e308) or bad is True))
                        or (which == 2 and bad == 1e308) or (which == 4 and (bad == -1.0 or bad is True))
                        or (which in (6, 7) and bad is None))          # None: the most likely particle
    if ok:
        assert valid, f"call {which} accepted {bad!r}"
        assert_no_nan(out)


def test_records_and_profiles_reject_bad_inputs(tmp_path):
    run = small_run()
    r = ebf.slam.run_slam(run, 2, "yager", np.random.default_rng(0), n_scans=3)
    for call in [
        lambda: ebf.slam.SlamResult("mean", r.estimates, r.path, r.errors, r.map, 0.0, 0),
        lambda: ebf.slam.SlamResult("yager", r.estimates, r.path, r.errors * np.nan, r.map, 0.0, 0),
        lambda: ebf.slam.SlamRun(run.controls, run.dt, run.poses, run.scan_steps, run.scans, run.mounts, run.truth,
                                 run.grid, run.segments, np.nan),
        lambda: ebf.slam.SlamRun(run.controls[:, :1], run.dt, run.poses, run.scan_steps, run.scans, run.mounts,
                                 run.truth, run.grid, run.segments, run.z_max),
        lambda: ebf.slam.map_accuracy(r.map, run.truth.astype(int)),
        lambda: ebf.slam.map_accuracy(ebf.slam.vacuous_map(run.grid.shape), run.truth),
        lambda: ebf.slam.map_accuracy(r.map, run.truth, "mean"),
        lambda: ebf.slam.covered_cells([[0.0, np.nan, 0.0]], run.mounts, run.grid),
        lambda: ebf.slam.map_from_known_poses(run, "conjunctive", n_scans=-1),
        lambda: ebf.slam.map_from_known_poses("run"),
        lambda: ebf.slam.localization_profile(run, 0, [1]),
        lambda: ebf.slam.localization_profile(run, 3, [1]),
        lambda: ebf.slam.localization_profile(run, 3, [4], angles=[0.1]),
        lambda: ebf.slam.lineage_counts("filter"),
        lambda: ebf.slam.slam_repetition(run, 2, "yager", -1),
        lambda: ebf.slam.scan_plausibility(np.zeros((2, 2, 4)), [[0.0, 0.0, 0.0]], run.scans[0], run.grid, run.mounts),
    ]:
        ok, _ = call_rejecting(call)
        assert not ok
    # valid: identities of the records
    q = ebf.slam.map_accuracy(r.map, run.truth, "yager")
    assert 0 <= q["balanced_accuracy"] <= 1 and q["observed_cells"] > 0
    seen = ebf.slam.covered_cells(r.path, run.mounts, run.grid)
    assert np.all(r.map[~seen] == [0, 0, 0, 1])
    known = ebf.slam.map_from_known_poses(run, "yager", n_scans=3)
    np.testing.assert_allclose(known.sum(-1), 1, atol=1e-9)
    p = ebf.slam.localization_profile(run, 3, [4, 5], offsets=[-0.5, 0.0, 0.5], angles=[0.0, 0.1])
    assert isinstance(p, ebf.slam.LocalizationProfile) and np.all(p.x[:, 1] == 0) and np.all(p.heading[:, 0] == 0)
    assert_no_nan(p.mean())
    w = ebf.slam.scan_plausibility(known, run.true_scan_poses[3:5], run.scans[3], run.grid, run.mounts, "yager")
    assert np.all((w > 0) & (w <= 1))


# -- the simulator ---------------------------------------------------------------------------------

@fuzz
@given(st.integers(0, 2**31), st.floats(0.0, 0.05), st.floats(0.0, 0.05), st.floats(0.0, 0.01))
def test_simulated_runs_are_valid_records(seed, sv, sw, bw):
    w = SW.make_world(1, 0.5)
    short = SW.World(w.name, w.segments, w.waypoints[:1], w.start, w.grid)     # one waypoint: a short drive
    run = SW.simulate(short, seed=seed, odometry=SW.OdometryError(sv, sw, bw), scan_every=20)
    assert isinstance(run, ebf.slam.SlamRun)
    assert np.all((run.scans >= 0) & (run.scans <= run.z_max)) and run.z_max == ebf.slam.Z_MAX
    assert run.truth.shape == run.grid.shape and run.truth.dtype == bool
    assert_no_nan(run.poses)
    b = run.info["odometry_bias"]
    assert abs(b["s_v"]) <= 10 * sv + 1e-12 and abs(b["b_omega"]) <= 10 * bw + 1e-12
    z = SW.simulate_scans(run.true_scan_poses[:3], short, np.random.default_rng(seed), p_random=0.0, noise=0.0)
    assert np.all((z >= 0) & (z <= ebf.slam.Z_MAX))


@fuzz
@given(st.sampled_from(BAD_NUMBERS), st.integers(0, 9))
def test_simulator_rejects_bad_inputs(bad, which):
    w = SW.make_world(1, 0.5)
    poses = np.array([[5.0, 3.0, 0.0]])
    rng = np.random.default_rng(0)
    calls = [
        lambda: SW.make_world(bad),
        lambda: SW.world1(bad),
        lambda: SW.world2(bad),
        lambda: SW.World("w", [[0.0, 0.0, 1.0, bad]], [[1.0, 1.0]], [0.0, 0.0, 0.0], w.grid),
        lambda: SW.OdometryError(bad),
        lambda: SW.simulate_scans([[5.0, bad, 0.0]], w, rng),
        lambda: SW.simulate_scans(poses, w, rng, rays=bad),
        lambda: SW.simulate_scans(poses, w, rng, noise=bad),
        lambda: SW.simulate(w, seed=bad),
        lambda: SW.follow_waypoints(w, bad),
    ]
    ok, out = call_rejecting(calls[which])
    # huge but finite: a valid number for those parameters; negative coordinates are valid geometry
    valid = (bad == 1e308 and which in (1, 2, 3, 4)) or (which in (3, 5) and (bad == -1.0 or bad is True))
    if ok:
        assert valid, f"call {which} accepted {bad!r}"
        if not isinstance(out, SW.World):
            assert_no_nan(out)


def test_simulator_files_and_cli(tmp_path):
    bad = tmp_path / "x.npz"
    bad.write_text("not a run")
    ok, _ = call_rejecting(SW.load_run, bad)
    assert not ok
    ok, _ = call_rejecting(SW.load_run, tmp_path / "missing.npz")
    assert not ok
    ok, _ = call_rejecting(SW.rasterize, "world")
    assert not ok
    out = tmp_path / "run.npz"
    SW.main(["--world", "1", "--out", str(out), "--seed", "1", "--resolution", "0.5"])
    run = SW.load_run(out)
    assert isinstance(run, ebf.slam.SlamRun)
    assert SW.rasterize(SW.world1(0.5)).shape == run.grid.shape
    with pytest.raises(SystemExit):
        SW.main(["--world", "3", "--out", str(out)])


@fuzz
@given(st.integers(1, 6), st.integers(0, 3), st.floats(-1e6, 1e6), st.integers(0, 2 ** 32 - 1))
def test_profile_vertices_and_gains_never_nan(n_scans, extra, scale, seed):
    """Any profile (flat, convex, huge, one or many scans): vertices inside the range, SE >= 0, gains >= 0."""
    rng = np.random.default_rng(seed)
    offsets = np.linspace(-0.3, 0.3, 3 + 2 * extra)
    angles = np.linspace(-0.1, 0.1, 3 + 2 * extra)
    rows = lambda: scale * rng.normal(size=(n_scans, len(offsets))) * (rng.random() < 0.8)  # noqa: E731 (some all-zero)
    x, y, h = rows(), rows(), rows()
    for r in (x, y, h):
        r -= r[:, [len(offsets) // 2]]
    p = ebf.slam.LocalizationProfile(offsets, angles, x, y, h, np.arange(n_scans))
    if n_scans < 2:
        assert not call_rejecting(p.vertices)[0] and not call_rejecting(p.gains)[0]
        return
    for v, at in zip(p.vertices(), (offsets, offsets, angles)):
        assert isinstance(v, ebf.slam.ProfileVertex) and at.min() <= v.vertex <= at.max()
        assert np.isfinite(v.se) and v.se >= 0
    for g in p.gains():
        assert isinstance(g, ebf.slam.ProfileGain) and g.gain >= 0 and np.isfinite(g.se) and g.se >= 0
