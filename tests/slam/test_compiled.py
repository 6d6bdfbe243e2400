"""The compiled correction step (ebf.slam.compiled) against the numpy reference kernels.

The numpy kernels are checked against the recursion of Fig. 4.4, the brute-force sum (4.44)-(4.45)
and the GBT oracle of the inverse model in test_sonar.py; here the compiled loop must give the
same weights and maps up to rounding, the same particle trajectories for a fixed seed, and the
same errors on the same bad cells.
"""

import numpy as np
import pytest

import ebf
from data_generators import sonar_world as SW
from ebf.slam import compiled

RULES = ["conjunctive", "dempster", "yager", "dubois_prade", "cautious", "bayesian"]


@pytest.fixture(scope="module")
def run():
    return SW.simulate(2, seed=4, resolution=0.3, scan_every=20).truncated(40)


def _both(run, rule, n, **options):
    out = {}
    for backend in ("numpy", "compiled"):
        f = ebf.slam.EvidentialFastSLAM(run.grid, 12, rule, np.random.default_rng(7), start=run.poses[0],
                                        mounts=run.mounts, dt=run.dt, backend=backend, **options)
        w = np.array([f.step(run.controls_before(i), run.scans[i]) for i in range(n)])
        out[backend] = (f, w)
    return out


@pytest.mark.parametrize("rule", RULES)
def test_compiled_step_equals_numpy_step(run, rule):
    out = _both(run, rule, 40, sonar=ebf.slam.SonarModel(cause_prior="arc"), ess_threshold=0.5)
    (a, wa), (b, wb) = out["numpy"], out["compiled"]
    np.testing.assert_allclose(wb, wa, rtol=1e-12, atol=0)                 # weights (4.41), rounding only
    assert np.array_equal(a.poses, b.poses) and np.array_equal(a.path(), b.path())
    np.testing.assert_allclose(b.store.dense(), a.store.dense(), rtol=0, atol=1e-12)
    assert a.copies == b.copies                                            # the same tiles were copied


@pytest.mark.parametrize("prior, every", [("thesis", True), ("arc", False)])
def test_compiled_step_equals_numpy_step_other_settings(prior, every):
    # a coarse grid whose tiles do not divide it, the robot near the grid's edge (cells outside are
    # cut), a wide cone (the atan2 path for every candidate) and per-step resampling
    world = SW.simulate(1, seed=2, resolution=0.5, scan_every=15).truncated(25)
    grid = ebf.slam.GridSpec((world.grid.shape[0] // 2, world.grid.shape[1] // 2 + 1), world.grid.resolution,
                             (world.poses[0, 0] - 2.1, world.poses[0, 1] - 1.3))
    for sonar, mounts in ((ebf.slam.SonarModel(cause_prior=prior), world.mounts),
                          (ebf.slam.SonarModel(cause_prior=prior, half_angle=np.deg2rad(100.0)), np.array([0.5]))):
        res = {}
        for backend in ("numpy", "compiled"):
            f = ebf.slam.EvidentialFastSLAM(grid, 5, "conjunctive", np.random.default_rng(3), start=world.poses[0],
                                            mounts=mounts, dt=world.dt, sonar=sonar, tile=5, backend=backend,
                                            ess_threshold=None if every else 0.5)
            scans = world.scans[:, :len(mounts)]
            w = np.array([f.step(world.controls_before(i), scans[i]) for i in range(world.n_scans)])
            res[backend] = (f, w)
        (a, wa), (b, wb) = res["numpy"], res["compiled"]
        np.testing.assert_allclose(wb, wa, rtol=1e-12)
        assert np.array_equal(a.path(), b.path())
        np.testing.assert_allclose(b.store.dense(), a.store.dense(), atol=1e-12)


def test_run_slam_backends_give_the_same_run(run):
    a = ebf.slam.run_slam(run, 10, "conjunctive", np.random.default_rng(2), backend="numpy")
    b = ebf.slam.run_slam(run, 10, "conjunctive", np.random.default_rng(2))
    assert np.array_equal(a.estimates, b.estimates) and np.array_equal(a.errors, b.errors)
    assert set(b.timings) == {"predict", "correct", "resample"}
    assert {"cones", "weights", "update"} <= set(a.timings)


def test_pool_grows_when_free_tiles_run_out(run):
    # one free slot only at the start: every cone must wait for the pool to grow, then resume
    f = ebf.slam.EvidentialFastSLAM(run.grid, 30, "conjunctive", np.random.default_rng(1), start=run.poses[0],
                                    mounts=run.mounts, dt=run.dt)
    g = ebf.slam.EvidentialFastSLAM(run.grid, 30, "conjunctive", np.random.default_rng(1), start=run.poses[0],
                                    mounts=run.mounts, dt=run.dt, backend="numpy")
    assert len(f.store.pool) == 4
    for i in range(6):
        wf = f.step(run.controls_before(i), run.scans[i])
        wg = g.step(run.controls_before(i), run.scans[i])
        np.testing.assert_allclose(wf, wg, rtol=1e-12)
    assert len(f.store.pool) > 4 and f.copies == g.copies
    # every map's tiles are its own or shared with the right count
    assert np.array_equal(f.store.ref[1:], np.bincount(f.store.table.ravel(), minlength=len(f.store.ref))[1:])


def test_backend_is_checked(run):
    with pytest.raises(ebf.OptionError, match="backend"):
        ebf.slam.EvidentialFastSLAM(run.grid, 2, "conjunctive", np.random.default_rng(0), backend="gpu")


def _cells(rng, n, conflict=True):
    m = rng.dirichlet(np.ones(4), size=n)
    if not conflict:
        m[:, 0] = 0
        m /= m.sum(axis=1, keepdims=True)
    return m


@pytest.mark.parametrize("rule", RULES)
def test_compiled_combination_equals_the_rules(rule):
    rng = np.random.default_rng(11)
    old = _cells(rng, 400, conflict=rule in ("conjunctive", "cautious"))
    new = _cells(rng, 400, conflict=False)
    # the special cells: vacuous, dogmatic and nearly dogmatic ones
    old[:3] = [[0, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 0]]
    new[3:6] = [[0, 0, 0, 1], [0, 0.5, 0.5, 0], [0, 1e-300, 0, 1 - 1e-300]]
    if rule == "cautious":
        old[1:3, 3], new[4, 3] = 1e-12, 1e-12
        old[1:3] /= old[1:3].sum(axis=1, keepdims=True)
        new[4] /= new[4].sum()
    want = ebf.slam.combine_cells(old, new, rule)
    got = np.empty(4)
    for c, n, w in zip(old, new, want):
        assert compiled.combine_cell(compiled.RULE_CODES[rule], *c, *n[1:], got) == compiled.OK
        np.testing.assert_allclose(got, w, rtol=1e-12, atol=1e-15)


def test_compiled_combination_reports_what_the_rules_raise():
    got = np.empty(4)
    occupied, free = (0.0, 1.0, 0.0, 0.0), (0.0, 1.0, 0.0)
    for rule in ("dempster", "bayesian"):
        with pytest.raises(ebf.TotalConflictError):
            ebf.slam.combine_cells(np.array(occupied), np.r_[0.0, free], rule)
        assert compiled.combine_cell(compiled.RULE_CODES[rule], *occupied, 0.0, 1.0, 0.0, got) == compiled.TOTAL_CONFLICT
    with pytest.raises(ebf.DogmaticError):
        ebf.slam.combine_cells(np.array(occupied), [0, 0, 0.5, 0.5], "cautious")
    assert compiled.combine_cell(compiled.RULE_CODES["cautious"], *occupied, 0.0, 0.5, 0.5, got) == compiled.DOGMATIC
    nearly = (0.0, 0.5, 0.5 - 1e-320, 1e-320)
    with pytest.raises(ebf.AccuracyError):
        ebf.slam.combine_cells(np.array(nearly), np.array(nearly), "cautious")
    assert compiled.combine_cell(compiled.RULE_CODES["cautious"], *nearly, *nearly[1:], got) == compiled.OVERFLOW
    with pytest.raises(ebf.MassError):
        ebf.slam.combine_cells([0.2, 0.3, 0.0, 0.5], [0, 0, 0.5, 0.5], "dubois_prade")
    assert compiled.combine_cell(compiled.RULE_CODES["dubois_prade"], 0.2, 0.3, 0.0, 0.5, 0.0, 0.5, 0.5,
                                 got) == compiled.NOT_NORMALIZED
    # underflowing products are recomputed from the normalized inputs, as dempster_cells does
    tiny = (1 - 2e-200, 1e-200, 1e-200, 0.0)
    want = ebf.slam.combine_cells(np.array(tiny), [0.0, 1e-200, 1e-200, 1 - 2e-200], "dempster")
    assert compiled.combine_cell(compiled.RULE_CODES["dempster"], *tiny, 1e-200, 1e-200, 1 - 2e-200, got) == compiled.OK
    np.testing.assert_allclose(got, want, rtol=1e-12)


def test_filter_raises_the_rules_errors():
    # maps of dogmatic cells (m(Θ) = 0), loaded directly: the cautious rule refuses them in both backends
    world = SW.simulate(2, seed=0, resolution=0.5).truncated(3)
    for backend in ("numpy", "compiled"):
        f = ebf.slam.EvidentialFastSLAM(world.grid, 2, "cautious", np.random.default_rng(0), start=world.poses[0],
                                        mounts=world.mounts, backend=backend)
        f.store.load(np.broadcast_to([0.0, 1.0, 0.0, 0.0], (2,) + world.grid.shape + (4,)))
        with pytest.raises(ebf.DogmaticError):
            f.correct(world.scans[0])
