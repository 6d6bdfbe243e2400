"""The sonar robot simulator (data_generators.sonar_world)."""

import numpy as np
import pytest

import ebf
from data_generators import sonar_world as SW
from ebf.slam.motion import MotionModel, motion_g


@pytest.fixture(scope="module")
def run1():
    return SW.simulate(1, seed=5, resolution=0.3)


def test_world2_has_the_thesis_geometry():
    w = SW.world2()
    assert w.grid.shape == (200, 267) and w.grid.resolution == 0.15
    xs, ys = w.segments[:, [0, 2]], w.segments[:, [1, 3]]
    assert xs.max() - xs.min() == pytest.approx(30.0) and ys.max() - ys.min() == pytest.approx(19.0)
    truth = SW.rasterize(w)
    assert truth.shape == (200, 267) and 0.01 < truth.mean() < 0.1
    # the path goes into all eight rooms: below y_lo and above y_hi of the hallway, four times each side
    wp = w.waypoints
    deep = (wp[:, 1] > 5.5 + 11 + 3) | (wp[:, 1] < 5.5 + 8 - 3)
    assert deep.sum() == 16


def test_run_is_seeded_and_consistent(run1):
    again = SW.simulate(1, seed=5, resolution=0.3)
    np.testing.assert_array_equal(run1.scans, again.scans)
    np.testing.assert_array_equal(run1.poses, again.poses)
    assert run1.scans.shape == (len(run1.scan_steps), 8)
    assert np.all((run1.scans >= 0) & (run1.scans <= SW.Z_MAX))
    assert np.any(run1.scans == SW.Z_MAX)  # no echo is reported as exactly z_max
    assert run1.dt == 0.015 and np.all(np.diff(run1.scan_steps) == SW.SCAN_EVERY)
    # the robot closes the loop: it ends near where it started, after a long drive
    assert np.hypot(*(run1.poses[-1, :2] - run1.poses[0, :2])) < 5.0
    assert np.sum(np.hypot(*np.diff(run1.poses[:, :2], axis=0).T)) > 60


def test_true_motion_is_the_thesis_motion_model_plus_the_odometry_bias(run1):
    # residuals x_t − g(x_{t−1}, true u_t) are N(0, Σ_u) with Σ_u of Eq. (4.27); the true control is the
    # reported one with the run's systematic error (s_v, s_ω, b_ω), which the filter does not know
    b = run1.info["odometry_bias"]
    assert b["s_v"] != 0 and b["s_omega"] != 0 and b["b_omega"] != 0
    true_u = np.column_stack((run1.controls[:, 0] * (1 + b["s_v"]), run1.controls[:, 1] * (1 + b["s_omega"]) + b["b_omega"]))
    res = run1.poses[1:] - motion_g(run1.poses[:-1], true_u, run1.dt)
    sd = np.sqrt(np.diag(MotionModel().covariance(run1.dt)))
    n = len(res)
    assert np.all(np.abs(res.std(0) / sd - 1) < 5 * np.sqrt(1 / (2 * n)))
    assert np.all(np.abs(res.mean(0)) < 5 * sd / np.sqrt(n))
    # without the systematic error the reported controls are the true ones
    exact = SW.simulate(1, seed=5, resolution=0.3, odometry=SW.OdometryError(0, 0, 0))
    assert exact.info["odometry_bias"] == {"s_v": 0.0, "s_omega": 0.0, "b_omega": 0.0}
    res0 = exact.poses[1:] - motion_g(exact.poses[:-1], exact.controls, exact.dt)
    assert np.all(np.abs(res0.std(0) / sd - 1) < 5 * np.sqrt(1 / (2 * len(res0))))
    with pytest.raises(ebf.EBFError):
        SW.OdometryError(-0.1)


def test_odometry_bias_makes_dead_reckoning_drift():
    # the drift of dead reckoning grows with the systematic error (same seed, so the same noise draws)
    errs = []
    for scale in (0.0, 1.0):
        sim = SW.simulate(1, seed=4, resolution=0.5, odometry=SW.OdometryError(0.02 * scale, 0.02 * scale, 0.002 * scale))
        errs.append(ebf.slam.position_errors(sim.true_scan_poses, sim.odometry_poses()).mean())
    assert errs[1] > errs[0]


def test_odometry_is_the_noise_free_motion_integrated(run1):
    short = run1.truncated(30)
    odo = short.odometry_poses()
    pose, want = short.poses[0].copy(), []
    for t in range(len(short.controls) + 1):      # the loop over g that the cumulative sums replace
        if t in set(short.scan_steps.tolist()):
            want.append(pose.copy())
        if t < len(short.controls):
            pose = motion_g(pose, short.controls[t], short.dt)
    np.testing.assert_allclose(odo, np.array(want), atol=1e-12)
    assert odo.shape == (30, 3) and np.array_equal(odo[0], short.poses[0])
    # the true path drifts away from dead reckoning: the noise of Eq. (4.25) accumulates
    assert np.hypot(*(odo[-1, :2] - short.true_scan_poses[-1, :2])) > 0


def test_readings_are_the_closest_of_noisy_rays(run1):
    w = SW.world1(0.3)
    poses = run1.poses[run1.scan_steps[:200]]
    exact = SW.simulate_scans(poses, w, np.random.default_rng(0), noise=0.0, p_random=0.0)
    inside = (exact < SW.Z_MAX - 0.3)
    # one ray: the reading is its hit plus N(0, 0.05²)
    one = dict(rays=1, half_angle=0.0, p_random=0.0)
    central = SW.simulate_scans(poses, w, np.random.default_rng(0), noise=0.0, **one)
    r = (SW.simulate_scans(poses, w, np.random.default_rng(1), noise=0.05, **one) - central)[central < SW.Z_MAX - 0.3]
    assert abs(r.std() - 0.05) < 5 * 0.05 / np.sqrt(2 * r.size) and abs(r.mean()) < 5 * 0.05 / np.sqrt(r.size)
    # the reading is the closest hit over 31 rays at −15° + 30°·i/31 (MRPT's spacing): the minimum of
    # single-ray readings from poses turned by each offset
    singles = []
    for off in -np.deg2rad(15.0) + np.deg2rad(30.0) * np.arange(31) / 31:
        turned = poses + [0.0, 0.0, off]
        singles.append(SW.simulate_scans(turned, w, np.random.default_rng(0), noise=0.0, **one))
    np.testing.assert_allclose(exact, np.min(singles, axis=0), atol=1e-9)
    assert np.all(exact <= central + 0.02)
    # 31 noisy rays, the shortest reported (MRPT): never longer than the noise-free minimum plus the
    # largest noise of the minimizing ray, and biased short on average (min of noisy values)
    noisy = SW.simulate_scans(poses, w, np.random.default_rng(1), noise=0.05, p_random=0.0)
    d = (noisy - exact)[inside]
    assert d.mean() < -3 * d.std() / np.sqrt(d.size)
    assert np.all(d < 6 * 0.05)
    rand = SW.simulate_scans(poses, w, np.random.default_rng(2), noise=0.0, p_random=0.5)
    frac = np.mean(np.abs(rand - exact) > 1e-9)
    assert abs(frac - 0.5) < 0.1
    with pytest.raises(ebf.EBFError):
        SW.simulate_scans(poses, w, np.random.default_rng(0), rays=0)
    with pytest.raises(ebf.EBFError):
        SW.simulate_scans(poses[:, :2], w, np.random.default_rng(0))


def test_cli_round_trip(tmp_path):
    out = tmp_path / "run.npz"
    SW.main(["--world", "1", "--out", str(out), "--seed", "2", "--resolution", "0.5"])
    run = SW.load_run(out)
    ref = SW.simulate(1, seed=2, resolution=0.5)
    np.testing.assert_array_equal(run.scans, ref.scans)
    assert run.grid == ref.grid and run.truth.shape == ref.grid.shape
    with pytest.raises(ebf.EBFError, match="worlds 1 and 2"):
        SW.make_world(3)
