"""Motion model (Eq. 4.24–4.28): g, sampling against the exact Gaussian, the density."""

import numpy as np
import pytest
from scipy import stats

import ebf
from ebf.slam.motion import MotionModel, motion_density, motion_g, sample_motion, wrap_angle


def test_g_rotates_then_translates():
    # Eq. (4.24): turn by ωΔt first, then drive vΔt along the new heading
    out = motion_g(np.array([[1.0, 2.0, 0.0], [0.0, 0.0, np.pi]]), np.array([2.0, np.pi / 4]), 0.5)
    np.testing.assert_allclose(out[0], [1 + np.cos(np.pi / 8), 2 + np.sin(np.pi / 8), np.pi / 8])
    np.testing.assert_allclose(out[1], [-np.cos(np.pi / 8), -np.sin(np.pi / 8), np.pi + np.pi / 8])
    with pytest.raises(ebf.EBFError, match="last axis"):
        motion_g(np.zeros(2), np.zeros(2), 0.1)


def test_thesis_parameters():
    m = MotionModel()
    assert m.sigma_x == m.sigma_y == 1.6e-2
    assert np.rad2deg(m.sigma_phi) == pytest.approx(0.48)
    np.testing.assert_allclose(m.covariance(0.015), np.diag([1.6e-2 ** 2, 1.6e-2 ** 2, np.deg2rad(0.48) ** 2]) * 0.015)


def test_samples_match_the_gaussian():
    model = MotionModel(0.3, 0.2, 0.1)
    K, dt = 40_000, 0.5
    rng = np.random.default_rng(7)
    prev = np.tile([0.5, -1.0, 0.3], (K, 1))
    u = np.array([0.8, 0.4])
    x = sample_motion(prev, u, dt, model, rng)
    mean = motion_g(prev[0], u, dt)
    sd = np.sqrt(np.diag(model.covariance(dt)))
    # sample mean within 5 standard errors, sample variance within 5 of its standard errors
    assert np.all(np.abs(x.mean(0) - mean) < 5 * sd / np.sqrt(K))
    assert np.all(np.abs(x.var(0) / sd ** 2 - 1) < 5 * np.sqrt(2 / K))
    assert abs(np.corrcoef(x.T)[0, 1]) < 5 / np.sqrt(K)  # diagonal Σ_u


def test_noise_scales_with_time_not_step_count():
    # driving straight for 1 s in 1 step or in 20 steps of 50 ms: the same positional variance (Eq. 4.27)
    model = MotionModel(0.1, 0.1, 0.0)
    K = 30_000
    rng = np.random.default_rng(8)
    one = sample_motion(np.zeros((K, 3)), [1.0, 0.0], 1.0, model, rng)
    many = np.zeros((K, 3))
    for _ in range(20):
        many = sample_motion(many, [1.0, 0.0], 0.05, model, rng)
    for a in (one, many):
        assert abs(a[:, 0].mean() - 1.0) < 5 * 0.1 / np.sqrt(K)
        assert abs(a[:, 1].var() / 0.01 - 1) < 5 * np.sqrt(2 / K)


def test_density_is_the_gaussian_of_4_28():
    model = MotionModel(0.05, 0.07, 0.02)
    prev, u, dt = np.array([0.0, 0.0, 0.1]), np.array([1.0, 0.2]), 0.3
    pts = np.array([[0.29, 0.06, 0.16], [0.31, 0.02, 0.17]])
    want = stats.multivariate_normal(motion_g(prev, u, dt), model.covariance(dt)).pdf(pts)
    np.testing.assert_allclose(motion_density(pts, prev, u, dt, model), want, rtol=1e-10)


def test_rng_and_parameters_are_checked():
    with pytest.raises(ebf.EBFError, match="Generator"):
        sample_motion(np.zeros((2, 3)), [0, 0], 0.1, MotionModel(), rng=1)
    with pytest.raises(ebf.EBFError, match="sigma_x"):
        MotionModel(sigma_x=-1)
    np.testing.assert_allclose(wrap_angle([np.pi, -np.pi, 3 * np.pi / 2]), [-np.pi, -np.pi, -np.pi / 2])


def test_sample_paths_equal_repeated_sample_motion():
    """The vectorised paths are the loop of sample_motion with the same random numbers (to rounding)."""
    r = np.random.default_rng(21)
    controls = np.column_stack((r.uniform(0, 0.8, 400), r.normal(0, 0.6, 400)))
    start = np.array([1.0, -2.0, 0.3])
    model = MotionModel(sigma_x=0.05, sigma_y=0.02, sigma_phi=0.1)
    paths = ebf.slam.sample_paths(start, controls, 0.015, model, 7, np.random.default_rng(22))
    rng = np.random.default_rng(22)
    P = np.tile(start, (7, 1))
    assert paths.shape == (401, 7, 3) and np.array_equal(paths[0], P)
    for t, u in enumerate(controls, start=1):
        P = sample_motion(P, u, 0.015, model, rng)
        np.testing.assert_allclose(paths[t], P, rtol=0, atol=1e-9)


def test_sample_motion_sequence_is_the_loop_bit_for_bit():
    """The prediction between two scans: exactly T calls of sample_motion (same numbers, same arithmetic)."""
    r = np.random.default_rng(5)
    controls = np.column_stack((r.uniform(0, 0.8, 30), r.normal(0, 0.6, 30)))
    poses = r.normal(size=(9, 3))
    model = MotionModel()
    got = ebf.slam.sample_motion_sequence(poses, controls, 0.015, model, np.random.default_rng(8))
    rng = np.random.default_rng(8)
    want = poses
    for u in controls:
        want = sample_motion(want, u, 0.015, model, rng)
    assert np.array_equal(got, want)
    assert np.array_equal(rng.standard_normal(3), np.random.default_rng(8).standard_normal(30 * 9 * 3 + 3)[-3:])
    # no controls: the poses, unchanged (a copy), and no random number drawn
    rng = np.random.default_rng(8)
    same = ebf.slam.sample_motion_sequence(poses, np.zeros((0, 2)), 0.015, model, rng)
    assert np.array_equal(same, poses) and same is not poses
    assert np.array_equal(rng.standard_normal(2), np.random.default_rng(8).standard_normal(2))
    with pytest.raises(ebf.ShapeError, match="floating-point"):
        ebf.slam.sample_motion_sequence(np.array([[1e308, 0, 0]]), [[1e308, 0.0]], 1.0, model, np.random.default_rng(0))


def test_sample_paths_spread_grows_with_time():
    """Standing still (v = ω = 0), each coordinate is a random walk: variance σ² T Δt (Eq. 4.27).
    Sample variances of 4000 paths lie within 5 standard errors (sd of s² = σ² √(2/(n−1)))."""
    n, T, dt = 4000, 200, 0.015
    model = MotionModel()
    end = ebf.slam.sample_paths(np.zeros(3), np.zeros((T, 2)), dt, model, n, np.random.default_rng(23))[-1]
    for j, sigma in enumerate((model.sigma_x, model.sigma_y, model.sigma_phi)):
        var = sigma ** 2 * T * dt
        assert abs(end[:, j].var(ddof=1) - var) <= 5 * var * np.sqrt(2 / (n - 1))
    with pytest.raises(ebf.EBFError, match="Generator"):
        ebf.slam.sample_paths(np.zeros(3), np.zeros((3, 2)), dt, model, 2, 0)
    with pytest.raises(ebf.EBFError, match="number of paths"):
        ebf.slam.sample_paths(np.zeros(3), np.zeros((3, 2)), dt, model, 0, np.random.default_rng(0))
    with pytest.raises(ebf.EBFError, match="start"):
        ebf.slam.sample_paths(np.zeros(2), np.zeros((3, 2)), dt, model, 2, np.random.default_rng(0))
    with pytest.raises(ebf.EBFError, match=r"shape \(T, 2\)"):
        ebf.slam.sample_paths(np.zeros(3), np.zeros((2, 3)), dt, model, 2, np.random.default_rng(0))  # 3 columns, not (v, ω)


# -- issue 11: NaN/inf poses or controls, bad dt, controls of the wrong shape ---------------------------

@pytest.mark.parametrize("pose", [[np.nan, 0, 0], [0, np.inf, 0], [0, 0, -np.inf]])
def test_non_finite_poses_are_refused(pose):
    rng = np.random.default_rng(0)
    with pytest.raises(ebf.ShapeError, match="finite"):
        motion_g(pose, [1.0, 0.0], 0.1)
    with pytest.raises(ebf.ShapeError, match="finite"):
        sample_motion(np.array([pose] * 2), [1.0, 0.0], 0.1, MotionModel(), rng)
    with pytest.raises(ebf.ShapeError, match="finite"):
        ebf.slam.sample_paths(pose, np.zeros((2, 2)), 0.1, MotionModel(), 2, rng)
    with pytest.raises(ebf.ShapeError, match="finite"):
        motion_density(pose, [0, 0, 0], [1.0, 0.0], 0.1, MotionModel())


@pytest.mark.parametrize("control", [[np.nan, 0.0], [0.0, np.inf]])
def test_non_finite_controls_are_refused(control):
    with pytest.raises(ebf.ShapeError, match="finite"):
        motion_g([0, 0, 0], control, 0.1)
    with pytest.raises(ebf.ShapeError, match="finite"):
        ebf.slam.sample_paths(np.zeros(3), [control], 0.1, MotionModel(), 2, np.random.default_rng(0))


@pytest.mark.parametrize("control", [np.zeros((2, 3)), np.zeros(3), np.zeros((3, 1))])
def test_controls_of_the_wrong_shape_are_refused(control):
    """A (2, 3) array is not three controls, and (3,) is not one: ShapeError, not a numpy crash."""
    with pytest.raises(ebf.ShapeError, match=r"\(v, ω\)"):
        motion_g(np.zeros((2, 3)), control, 0.1)
    with pytest.raises(ebf.ShapeError, match=r"\(v, ω\)"):
        sample_motion(np.zeros((2, 3)), control, 0.1, MotionModel(), np.random.default_rng(0))
    with pytest.raises(ebf.ShapeError, match="do not broadcast"):
        motion_g(np.zeros((2, 3)), np.zeros((4, 2)), 0.1)


@pytest.mark.parametrize("dt", [-0.1, np.nan, np.inf, "0.1", None])
def test_bad_time_steps_are_refused(dt):
    with pytest.raises(ebf.EBFError, match="dt"):
        motion_g([0, 0, 0], [1.0, 0.0], dt)
    with pytest.raises(ebf.EBFError, match="dt"):
        MotionModel().covariance(dt)
    with pytest.raises(ebf.EBFError, match="dt"):
        sample_motion(np.zeros((2, 3)), [1.0, 0.0], dt, MotionModel(), np.random.default_rng(0))


def test_bad_models_and_angles_are_refused():
    with pytest.raises(ebf.EBFError, match="sigma_phi"):
        MotionModel(sigma_phi=np.nan)
    with pytest.raises(ebf.EBFError, match="MotionModel"):
        sample_motion(np.zeros((2, 3)), [1.0, 0.0], 0.1, (0.1, 0.1, 0.1), np.random.default_rng(0))
    with pytest.raises(ebf.ShapeError):
        wrap_angle([0.0, np.nan])
    assert wrap_angle(-1e-17) == pytest.approx(0.0, abs=1e-16) and -np.pi <= wrap_angle(-np.pi) < np.pi
