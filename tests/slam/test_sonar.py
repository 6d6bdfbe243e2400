"""Sonar models (Sect. 4.4.2–4.4.3): closed forms against recursions, brute force and ebf's GBT."""

import numpy as np
import pytest

import ebf



MODEL = ebf.slam.SonarModel(sigma_z=0.5, eps_r=0.2, z_max=8.0, pi_c=0.4)


def random_cells(rng, n, unnormalized=False):
    m = rng.dirichlet([0.6] * 4, size=n)
    m = np.where(rng.random((n, 4)) < 0.2, 0.0, m)
    if not unnormalized:
        m[:, ebf.slam.EMPTY] = 0
    m[m.sum(1) == 0, ebf.slam.THETA] = 1
    return m / m.sum(1, keepdims=True)


def test_cause_plausibility_is_a_scaled_gaussian():
    l = ebf.slam.cause_plausibility(np.array([2.0, 2.125, 2.25]), 2.0, 0.125)
    np.testing.assert_allclose(l, [1.0, np.exp(-0.5), np.exp(-2)])
    assert ebf.slam.max_range_plausibility(5.0, 5.0) == 1 and ebf.slam.max_range_plausibility(4.99, 5.0) == 0


def test_causes_of_the_fig_4_3_map():
    # cells 1..19 (μ_i = i): gray (Θ) at 4, 6, 15; black ({o}) at 11, 17; white elsewhere
    subsets = [2] * 19
    for i in (4, 6, 15):
        subsets[i - 1] = 3
    for i in (11, 17):
        subsets[i - 1] = 1
    assert [c + 1 for c in ebf.slam.causes(subsets)] == [4, 6, 11]
    assert ebf.slam.causes([2, 2]) == [2]  # all empty: the virtual cell
    with pytest.raises(ebf.EBFError, match="non-empty subset"):
        ebf.slam.causes([0, 2])


def test_forward_model_formula():
    mu = np.arange(1.0, 8.0)
    subsets = [2, 3, 2, 1, 3, 2, 2]
    z = np.linspace(0, 8, 81)
    got = ebf.slam.forward_plausibility(z, subsets, mu, MODEL)
    l = ebf.slam.cause_plausibility(z[:, None], mu[[1, 3]], MODEL.sigma_z)
    want = 0.8 * (1 - (1 - l[:, 0]) * (1 - l[:, 1])) + 0.2
    np.testing.assert_allclose(got, want)
    assert got.min() >= 0.2 - 1e-15 and got.max() <= 1
    # no occupied cell: the virtual cell makes z_max fully plausible
    assert ebf.slam.forward_plausibility(8.0, [2, 3, 2], mu[:3], MODEL) == pytest.approx(1.0)


@pytest.mark.parametrize("seed", range(6))
def test_importance_weight_closed_form_recursion_brute_force(seed):
    rng = np.random.default_rng(seed)
    n = 6
    mu = np.sort(rng.uniform(0.5, 7.5, n))
    cells = random_cells(rng, n, unnormalized=seed % 2 == 1)
    for z in (*rng.uniform(0, 8, 4), 8.0, mu[2]):
        closed = ebf.slam.importance_weight(np.array(z), cells, mu, MODEL)
        rec = ebf.slam.importance_weight_recursive(z, cells, mu, MODEL)
        brute = ebf.slam.importance_weight_brute_force(z, cells, mu, MODEL)
        assert closed == pytest.approx(rec, abs=1e-12)
        assert closed == pytest.approx(brute, abs=1e-12)


def test_importance_weight_vectorised_and_padded():
    rng = np.random.default_rng(11)
    K, B, n = 3, 2, 7
    mu = np.sort(rng.uniform(0.5, 7.5, (K, B, n)), axis=-1)
    cells = random_cells(rng, K * B * n).reshape(K, B, n, 4)
    valid = np.ones((K, B, n), bool)
    valid[0, 1, 5:] = False
    z = rng.uniform(0, 8, (K, B))
    got = ebf.slam.importance_weight(z, cells, mu, MODEL, valid)
    for k in range(K):
        for b in range(B):
            v = valid[k, b]
            assert got[k, b] == pytest.approx(ebf.slam.importance_weight_recursive(z[k, b], cells[k, b][v], mu[k, b][v], MODEL), abs=1e-12)


def test_importance_weight_of_a_categorical_map_is_the_forward_model():
    mu = np.arange(1.0, 8.0)
    subsets = [2, 3, 2, 3, 1, 3, 2]
    cells = np.eye(4)[subsets]
    z = np.linspace(0, 8, 33)
    np.testing.assert_allclose(ebf.slam.importance_weight(z, np.broadcast_to(cells, (33, 7, 4)), mu, MODEL),
                               ebf.slam.forward_plausibility(z, subsets, mu, MODEL), atol=1e-14)


@pytest.mark.parametrize("seed", range(5))
def test_inverse_model_against_the_gbt(seed):
    rng = np.random.default_rng(100 + seed)
    n = 6
    mu = np.sort(rng.uniform(0.5, 7.5, n))
    for z in (*rng.uniform(0, 8, 3), 8.0, mu[1]):
        fast = ebf.slam.inverse_model(np.array(z), mu, MODEL)
        oracle = ebf.slam.inverse_model_by_gbt(z, mu, MODEL)
        np.testing.assert_allclose(fast, oracle, atol=1e-12)
        assert np.all(fast[:, ebf.slam.THETA] >= MODEL.eps_r - 1e-12)
        np.testing.assert_allclose(fast.sum(-1), 1, atol=1e-12)


@pytest.mark.parametrize("seed", range(4))
def test_arc_cause_prior_against_the_gbt(seed):
    # the arc prior π_c / max(1, Σ l_c) is the thesis' construction with a smaller prior: oracle and kernel agree
    rng = np.random.default_rng(seed)
    arc = ebf.slam.SonarModel(sigma_z=0.5, eps_r=0.2, z_max=8.0, pi_c=0.4, cause_prior="arc")
    mu = np.sort(rng.uniform(2.0, 3.0, 8))           # many cells at about the same distance: a wide arc
    z = float(rng.uniform(2.2, 2.8))
    fast = ebf.slam.inverse_model(np.array(z), mu, arc)
    np.testing.assert_allclose(fast, ebf.slam.inverse_model_by_gbt(z, mu, arc), atol=1e-12)
    thesis = ebf.slam.inverse_model(np.array(z), mu, MODEL)
    n_z = ebf.slam.cause_plausibility(z, mu, arc.sigma_z).sum()
    assert n_z > 1
    # less occupancy on every cell of the arc, and the total occupancy on it stays near the thesis' one cell's worth
    assert np.all(fast[:, ebf.slam.OCC] < thesis[:, ebf.slam.OCC])
    assert fast[:, ebf.slam.OCC].sum() < 2 * thesis[:, ebf.slam.OCC].max()
    # one cell only (a narrow cone): the two priors coincide
    one = np.array([z])
    np.testing.assert_allclose(ebf.slam.inverse_model(np.array(z), one, arc), ebf.slam.inverse_model(np.array(z), one, MODEL))
    with pytest.raises(ebf.OptionError, match="cause_prior"):
        ebf.slam.SonarModel(cause_prior="uniform")


def test_inverse_model_padding_and_impossible_readings():
    mu = np.array([[1.0, 2.0, 3.0], [1.0, 2.0, 3.0]])
    valid = np.array([[True, True, False], [True, True, True]])
    out = ebf.slam.inverse_model(np.array([2.0, 2.0]), mu, MODEL, valid)
    np.testing.assert_allclose(out[0, :2], ebf.slam.inverse_model(np.array(2.0), mu[0, :2], MODEL))
    np.testing.assert_array_equal(out[0, 2], [0, 0, 0, 1])
    # a reading no cause can explain (every l_c underflows to 0): the GBT is undefined, cells stay vacuous
    far = ebf.slam.inverse_model(np.array(0.0), np.array([60.0, 61.0]), ebf.slam.SonarModel(z_max=100.0, sigma_z=0.1))
    np.testing.assert_array_equal(far, [[0, 0, 0, 1], [0, 0, 0, 1]])


def test_discount_cells_equals_ebf_discount():
    rng = np.random.default_rng(5)
    cells = random_cells(rng, 30, unnormalized=True)
    rates = rng.uniform(0, 1, 30)
    got = ebf.slam.discount_cells(cells, rates)
    for c, r, g in zip(cells, rates, got):
        np.testing.assert_allclose(g, ebf.slam.cell_from_mass_function(ebf.discount(ebf.slam.cell_to_mass_function(c), float(r))), atol=1e-14)
    m = ebf.slam.SonarModel()
    np.testing.assert_allclose(ebf.slam.border_discount([0.0, 0.5 * m.half_angle, m.half_angle], m), [0, 0, m.border_discount])


def _direct_scan_check(grid, model, poses, mounts, cones, max_range=None):
    X, Y = grid.centers()
    for k, (x, y, phi) in enumerate(poses):
        dx, dy = X.ravel() - x, Y.ravel() - y
        d = np.hypot(dx, dy)
        for b, mount in enumerate(mounts):
            rel = (np.arctan2(dy, dx) - phi - mount + np.pi) % (2 * np.pi) - np.pi
            reach = model.z_max if max_range is None else min(model.z_max, max_range[b])
            want = np.flatnonzero((d <= reach) & (np.abs(rel) <= model.half_angle) & (d > 0))
            v = cones.valid[k, b]
            got = cones.cells[k, b][v]
            assert len(set(got.tolist())) == len(got)
            # the same set of cells (float32 geometry may disagree on a cell exactly at the border)
            diff = set(got.tolist()) ^ set(want.tolist())
            border = [c for c in diff if abs(abs(rel[c]) - model.half_angle) < 1e-5 or abs(d[c] - reach) < 1e-5]
            assert len(diff) == len(border)
            np.testing.assert_allclose(cones.mu[k, b][v], d[got], atol=1e-5)
            assert np.all(np.diff(cones.mu[k, b][v]) >= 0)  # sorted by distance
            np.testing.assert_allclose(cones.bearing[k, b][v], rel[got], atol=1e-5)
            assert np.all(cones.mu[k, b][~v] == np.inf) and np.all(cones.cells[k, b][~v] == 0)


@pytest.mark.parametrize("shape, res, z_max", [
    ((40, 50), 0.2, 3.0),      # candidate tables per axis direction
    ((60, 70), 0.15, 5.0),     # the thesis' cells and range
    ((120, 150), 0.01, 1.0),   # cells much smaller than the range: one table row, the whole disc
])
def test_sonar_cones_against_a_direct_scan_of_the_grid(shape, res, z_max):
    grid = ebf.slam.GridSpec(shape, res, origin=(-1.0, -2.0))
    model = ebf.slam.SonarModel(z_max=z_max)
    mounts = ebf.slam.eight_sonar_mounts()
    rng = np.random.default_rng(9)
    w, h = shape[1] * res, shape[0] * res
    n = 8
    poses = np.column_stack([rng.uniform(-1, w - 1, n), rng.uniform(-2, h - 2, n), rng.uniform(-4, 4, n)])
    poses[0, :2] = [-1 + 0.1 * res, -2 + 0.1 * res]    # in a corner: cones cut by the grid border
    poses[1, 2] = -np.pi + 7 * 2 * np.pi / 720           # axes exactly on the edges of direction bins
    poses[2, :2] = -1 + 5 * res, -2 + 5 * res            # exactly on a cell corner
    cones = ebf.slam.sonar_cones(poses, mounts, grid, model)
    _direct_scan_check(grid, model, poses, mounts, cones)
    # cut cones: the cells within max_range, in the same order
    cut = rng.uniform(0.2, 1.2, 8) * z_max
    short = ebf.slam.sonar_cones(poses, mounts, grid, model, max_range=cut)
    _direct_scan_check(grid, model, poses, mounts, short, max_range=cut)
    with pytest.raises(ebf.EBFError, match="overlap"):
        ebf.slam.sonar_cones(poses, [0.0, 0.3], grid, model)


def test_inverse_model_is_accurate_when_every_cause_is_unlikely():
    # regressions found by the fuzz suite: 1 − Π(1 − l_c) lost its digits by cancellation when every l_c was
    # tiny (m(Θ) fell below ε_r, pl(C = {i}) above 1); subnormal l_c gave NaN; the oracle raised
    m = ebf.slam.SonarModel(sigma_z=0.08872421094318368, eps_r=0.0940772518713851, z_max=8.0, pi_c=0.3000090726268005)
    mu = np.array([4.24997219, 5.98575532])
    fast = ebf.slam.inverse_model(np.array(3.528968239456317), mu, m)
    assert np.all(fast[:, ebf.slam.THETA] >= m.eps_r - 1e-12)
    np.testing.assert_allclose(fast, ebf.slam.inverse_model_by_gbt(3.528968239456317, mu, m), atol=1e-9)
    arc = ebf.slam.SonarModel(sigma_z=0.3103459691830323, eps_r=0.0035459143015831307, z_max=8.0, pi_c=0.6479184451578237,
                              cause_prior="arc")
    mu = np.array([6.42867961, 6.47349787, 6.58637451])
    np.testing.assert_allclose(ebf.slam.inverse_model(np.array(3.775277754870322), mu, arc),
                               ebf.slam.inverse_model_by_gbt(3.775277754870322, mu, arc), atol=1e-9)
    far = ebf.slam.SonarModel(sigma_z=0.13465541302433118, eps_r=0.0, z_max=8.0, pi_c=0.34)
    mu = np.array([5.09090877, 5.82380574, 7.15788295])
    out = ebf.slam.inverse_model(np.array(0.0), mu, far)
    assert not np.isnan(out).any()
    np.testing.assert_array_equal(out, ebf.slam.inverse_model_by_gbt(0.0, mu, far))
    np.testing.assert_array_equal(out[:, ebf.slam.THETA], 1.0)
