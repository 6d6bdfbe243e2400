"""Data generators of Chapter 3: the artificial model (Sect. 3.5) and bearings-only tracking (Sect. 3.6)."""

from fractions import Fraction as Fr

import numpy as np
import pytest
from scipy.stats import norm

import ebf
from data_generators import artificial, tracking


tv_bound = ebf.total_variation_bound


# -- the artificial model -------------------------------------------------------------------------

def test_artificial_models_agree_between_interfaces():
    n = 5
    exact = artificial.transition_models(n, Fr(3, 5))
    assert all(m.exact and m[{f"s{i}"}] == Fr(3, 5) and m[m.frame.full] == Fr(2, 5) for i, m in enumerate(exact))
    via_pool = artificial.focal_set_transition(n).to_mass_functions(artificial.frame(n))
    assert all(a.to_float().isclose(b, atol=1e-15) for a, b in zip(exact, via_pool))
    lik = artificial.likelihood(2, n)
    assert list(lik) == [0.4, 0.4, 1.0, 0.4, 0.4]
    # pl[x]({z}) of m[x] = {x}: 0.6, Θ: 0.4
    F = artificial.frame(n)
    assert all(abs(float(artificial.transition_models(n)[x].pl({"s2"})) - lik[x]) < 1e-15 for x in range(n))
    with pytest.raises(ebf.EBFError, match="n >= 2"):
        artificial.transition_models(1)


def test_artificial_simulation_follows_pignistic_transformation():
    n, T = 4, 20_000
    run = artificial.simulate(n, T, np.random.default_rng(0))
    p_stay = 0.6 + 0.4 / n  # BetP of {x}: 0.6, Θ: 0.4
    stay = np.mean(run.states[1:] == run.states[:-1])
    hit = np.mean(run.observations == run.states[1:])
    sd = np.sqrt(p_stay * (1 - p_stay) / T)
    assert abs(stay - p_stay) < 6 * sd and abs(hit - p_stay) < 6 * sd
    assert np.array_equal(run.states, artificial.simulate(n, T, np.random.default_rng(0)).states)  # seeded


def test_timed_filter_runs_reports_errors_near_iid():
    res = artificial.timed_filter_runs(4, [200], 2, 1, steps=5)
    assert set(res["time"]) == {"exact", 200} and set(res["cpu_min"]) == {200}
    assert 0 < res["cpu_min"][200] <= res["time_min"][200] * 1.05 + 1e-3  # one thread computes no faster than the clock
    # the sequential estimate is within a few times the i.i.d. RMS error sqrt((1 − Σm²)/K)
    assert 0 < res["error"][200] < 3 * res["iid_rms"][200]


# -- tracking: transition models -------------------------------------------------------------------------

def test_evidential_transition_is_eq_3_51():
    H, W = 4, 5
    X = np.zeros((1, 4, H, W), dtype=bool)
    X[0, 3, 1, 2] = True  # destination east, y = 1, x = 2
    out = tracking.evidential_transition(X)[0]
    expected = np.zeros((4, H, W), dtype=bool)
    expected[3, 1, 2] = True  # {x_{t-1}}
    expected[3, 0:3, 3] = True  # A(x) × {e}: (x + 1, y − 1..y + 1)
    assert np.array_equal(out, expected)
    # at the northern border heading north, A(x) leaves the grid: only the state itself remains
    X = np.zeros((1, 4, H, W), dtype=bool)
    X[0, 0, 0, 2] = True
    assert tracking.evidential_transition(X)[0].sum() == 1


def test_evidential_fast_path_equals_general_interface():
    H, W = 4, 5
    rng = np.random.default_rng(2)
    X = rng.random((50, 4, H, W)) < 0.1
    general = ebf.filtering.epf_predict(X, tracking.evidential_focal_set_transition(H, W), rng)
    assert np.array_equal(general, ebf.filtering.epf_predict(X, tracking.evidential_transition))


def bayes_matrix(H, W):
    """Eq. (3.49) written out state by state: stay 1/2, 1/6 per cell of A, leaving-the-grid mass stays."""
    N = 4 * H * W
    P = np.zeros((N, N))
    for s in range(N):
        d, y, x = np.unravel_index(s, (4, H, W))
        P[s, s] += 0.5
        for dy, dx in tracking.motion_offsets(tracking.DESTINATIONS[d]):
            ny, nx = y + dy, x + dx
            t = np.ravel_multi_index((d, ny, nx), (4, H, W)) if 0 <= ny < H and 0 <= nx < W else s
            P[s, t] += 1 / 6
    return P


def test_bayes_transition_matches_eq_3_49_and_sampler():
    H, W = 4, 5
    P = bayes_matrix(H, W)
    assert np.allclose(P.sum(axis=1), 1)
    rng = np.random.default_rng(3)
    p = rng.dirichlet(np.ones(4 * H * W))
    fast = ebf.filtering.bayes_predict(p.reshape(4, H, W), tracking.bayes_transition)
    assert np.allclose(fast.ravel(), p @ P, atol=1e-15)
    # the particle sampler draws from the same matrix
    K = 60_000
    x = rng.choice(p.size, size=K, p=p)
    moved = ebf.filtering.bpf_predict(x, tracking.bayes_sampler(H, W), rng)
    emp = ebf.filtering.particle_distribution(moved, p.size)
    assert 0.5 * np.abs(emp - p @ P).sum() < tv_bound(p.size, K)


# -- tracking: sensor model ----------------------------------------------------------------------------

def test_bearing_plausibility_is_eq_3_52():
    s = 0.15
    d = np.array([0.0, 0.01, 0.1, 0.3, -0.3, 0.6])
    direct = np.where(d >= 0,
                      2 * d / (s * np.sqrt(2 * np.pi)) * np.exp(-d**2 / (2 * s**2)) + 2 * (1 - norm.cdf(d / s)),
                      2 * -d / (s * np.sqrt(2 * np.pi)) * np.exp(-d**2 / (2 * s**2)) + 2 * norm.cdf(d / s))
    ours = tracking.bearing_plausibility(1.0 + d, 1.0, s)
    assert np.allclose(ours, direct, rtol=1e-12, atol=0)
    assert ours[0] == 1.0 and ours[3] == ours[4]
    # far in the tail (|z − μ| = π, s = 21): positive, no underflow, monotone
    tail = tracking.bearing_plausibility(np.array([2.0, 2.5, np.pi]), 0.0, s)
    assert np.all(tail > 0) and np.all(np.diff(tail) < 0)
    # angles wrap: a bearing of π − 0.01 is 0.02 away from −π + 0.01
    assert tracking.bearing_plausibility(np.pi - 0.01, -np.pi + 0.01, s) == pytest.approx(
        tracking.bearing_plausibility(0.02, 0.0, s), rel=1e-9)


def test_likelihood_map_shape_and_peak():
    z = 0.3
    lik = tracking.likelihood_map(z, 20, 30, sensor=(10.5, 14.5))
    assert lik.shape == (4, 20, 30) and np.array_equal(lik[0], lik[3])
    yy, xx = np.mgrid[0:20, 0:30]
    mu = tracking.bearing(yy, xx, (10.5, 14.5))
    near = np.abs(np.angle(np.exp(1j * (mu - z)))) < 0.02
    assert np.all(lik[0][near] > 0.95) and lik[0].min() < 1e-10


# -- tracking: simulation and the CLI --------------------------------------------------------------------

def test_simulation_follows_true_model():
    pi_r, T = 0.3, 3000
    run = tracking.simulate(np.random.default_rng(4), steps=T, pi_r=pi_r, start=(500, 20), H=1000, W=4000)
    steps = np.diff(run.positions, axis=0)
    assert (run.states[:, 0] == 3).all()  # destination east, fixed
    paused = (steps == 0).all(axis=1)
    assert abs(paused.mean() - pi_r) < 6 * np.sqrt(pi_r * (1 - pi_r) / T)
    moved = steps[~paused]
    assert (moved[:, 1] == 1).all() and set(np.unique(moved[:, 0])) <= {-1, 0, 1}
    # bearing noise: z − μ ~ N(0, σ²); its sample variance within 6 standard errors
    mu = tracking.bearing(run.positions[1:, 0], run.positions[1:, 1], run.sensor)
    r = np.angle(np.exp(1j * (run.bearings - mu)))
    assert abs(r.var() / tracking.SIGMA**2 - 1) < 6 * np.sqrt(2 / T)


def test_simulation_stays_on_the_grid():
    run = tracking.simulate(np.random.default_rng(5), steps=150, pi_r=0.0, start=(2, 97), destination="e")
    assert run.positions[:, 1].max() == 99 and run.positions.min() >= 0 and run.positions[:, 0].max() < 100


def test_cli_writes_a_loadable_run(tmp_path):
    out = tmp_path / "run.npz"
    tracking.main(["--out", str(out), "--seed", "7", "--steps", "12", "--grid", "30", "--pi-r", "0.2", "--start", "14", "3"])
    run = tracking.load(str(out))
    again = tracking.simulate(np.random.default_rng(7), steps=12, pi_r=0.2, start=(14, 3), H=30, W=30)
    assert np.array_equal(run.states, again.states) and np.array_equal(run.bearings, again.bearings)
    assert run.seed == 7 and run.shape == (4, 30, 30)
    with np.load(out) as f:
        assert f["likelihoods"].shape == (12, 30, 30)
        assert np.allclose(f["likelihoods"][0], run.likelihood(0)[0])


def test_filters_run_on_a_small_grid():
    run = tracking.simulate(np.random.default_rng(8), steps=15, pi_r=0.1, start=(10, 2), H=20, W=20)
    epf = tracking.track_epf(run, 50, np.random.default_rng(9), snapshots=(1, 15))
    bf = tracking.track_bayes_grid(run)
    bpf = tracking.track_bpf(run, 200, np.random.default_rng(10))
    assert epf["error"].shape == bf["error"].shape == bpf["error"].shape == (15,)
    assert set(epf["position_pl"]) == {1, 15} and epf["position_pl"][1].shape == (20, 20)
    # destination plausibility: the true destination "east" keeps a positive plausibility (this seed)
    assert np.all(epf["destination_pl"][:, 3] > 0)
    assert np.allclose(bf["destination_p"].sum(axis=1), 1)
    with pytest.raises(ebf.EBFError):
        tracking.simulate(np.random.default_rng(0), destination="up")


# -- repetitions through ebf.run_repetitions: identical to serial on any executor ---------------------

def test_fig38_repetitions_identical_on_thread_and_process_pools():
    """Each repetition is seeded by its arguments, so the errors (not the timings) are identical."""
    from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor
    args = [(5, (50, 200), [3, r], 4, True, 0.6) for r in range(3)]
    serial = [artificial.filter_run(*a) for a in args]
    with ThreadPoolExecutor(2) as pool:
        threads = ebf.run_repetitions(artificial.filter_run, args, pool)
    with ProcessPoolExecutor(2) as pool:
        procs = ebf.run_repetitions(artificial.filter_run, args, pool)
    for a, b, c in zip(serial, threads, procs):
        assert a["error"] == b["error"] == c["error"] and a["iid_rms"] == b["iid_rms"] == c["iid_rms"]
    agg = artificial.timed_filter_runs(5, (50, 200), 3, 3, steps=4, workers=2)
    assert agg["error"][50] == np.mean([r["error"][50] for r in serial])


def test_fig312_repetitions_identical_on_thread_and_process_pools():
    from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor
    args = [(pi, 100 + r, 200 + r, 10, 4) for pi in (0.0, 0.5) for r in range(2)]
    serial = [tracking.mean_errors(*a) for a in args]
    with ThreadPoolExecutor(2) as pool:
        threads = ebf.run_repetitions(tracking.mean_errors, args, pool)
    with ProcessPoolExecutor(2) as pool:
        procs = ebf.run_repetitions(tracking.mean_errors, args, pool)
    assert serial == threads == procs
    # and the repetition is what the chapter's loop computed before: the same seeds, the same filters
    run = tracking.simulate(np.random.default_rng(101), steps=4, pi_r=0.5)
    assert serial[3]["epf"] == tracking.track_epf(run, 10, np.random.default_rng(201))["error"].mean()
    assert serial[3]["bf"] == tracking.track_bayes_grid(run)["error"].mean()


def test_track_epf_focal_size_and_ignorance_are_consistent():
    """focal_size is E|X| of the position projection; bel_pl_gap = E|X| − P(|X| = 1) ≥ 0 (Σ pl − Σ bel)."""
    run = tracking.simulate(np.random.default_rng(5), steps=6, pi_r=0.1, H=20, W=20, start=(10, 1))
    seen = {}
    res = tracking.track_epf(run, 50, np.random.default_rng(6), callback=lambda t, X: seen.__setitem__(t, X.copy()))
    for t, X in seen.items():
        pos = ebf.project_samples(X, (1, 2)).reshape(50, -1)
        size = pos.sum(axis=1)
        assert np.isclose(res["focal_size"][t - 1], size.mean())
        assert np.isclose(res["bel_pl_gap"][t - 1], size.mean() - np.mean(size == 1))
    assert np.all(res["bel_pl_gap"] >= 0) and np.all(res["focal_size_se"] >= 0)
