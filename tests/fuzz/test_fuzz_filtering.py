"""Fuzz suite for Chapter 3: ebf.samples, ebf.filtering, data_generators.artificial and .tracking.

Valid random inputs must give results that satisfy the defining identities (masses sum to 1,
bel ≤ pl, BetP sums to 1, ∅ ≠ X̃ ⊆ X̂ for compatible samples, the product forms of the exact filter
equal its definitional forms, the Bayesian filter's outputs are distributions); invalid inputs
(NaN, inf, negative, wrong shapes and dtypes, strings, bools, out-of-range indices, K = 0, numeric
extremes) must raise an ``ebf.EBFError`` subclass — never another exception, never NaN. The
sampled algorithms also run at |Θ| = 40 000 (the tracking grid) with K = 1 and likelihoods of
1e-300, and with K = 0 and 1 everywhere a sample count is taken.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import ebf
from conftest import assert_no_nan, call_rejecting, fuzz
from data_generators import artificial, tracking
from strategies import mass_functions

F = ebf.filtering

COVERS = {
    # ebf.samples (top-level names)
    "ebf.as_sample_matrix", "ebf.normalized_weights", "ebf.vacuous_samples", "ebf.sample_focal_sets",
    "ebf.quantized_focal_sets", "ebf.checked_likelihoods", "ebf.log1m", "ebf.MemberTable", "ebf.unique_rows",
    "ebf.draw_compatible", "ebf.importance_log_weights", "ebf.compatible_sample", "ebf.resample",
    "ebf.effective_sample_size", "ebf.sample_mass", "ebf.sample_bel", "ebf.sample_pl", "ebf.marginal_plausibility",
    "ebf.sample_pignistic", "ebf.project_samples", "ebf.empirical_mass_function", "ebf.sample_error",
    "ebf.sample_total_variation", "ebf.total_variation_bound",
    # ebf.filtering
    "ebf.filtering.transition_models", "ebf.filtering.exact_predict", "ebf.filtering.exact_predict_by_f_total",
    "ebf.filtering.exact_correct", "ebf.filtering.exact_correct_by_dempster", "ebf.filtering.exact_update",
    "ebf.filtering.exact_filter", "ebf.filtering.bayes_predict", "ebf.filtering.bayes_correct",
    "ebf.filtering.bayes_filter", "ebf.filtering.FocalSetTransition", "ebf.filtering.epf_predict",
    "ebf.filtering.epf_correct", "ebf.filtering.epf_update", "ebf.filtering.bpf_predict",
    "ebf.filtering.bpf_correct", "ebf.filtering.bpf_update", "ebf.filtering.particle_distribution",
    # data_generators.artificial
    "data_generators.artificial.ArtificialRun", "data_generators.artificial.frame",
    "data_generators.artificial.transition_models", "data_generators.artificial.focal_set_transition",
    "data_generators.artificial.likelihood", "data_generators.artificial.simulate",
    "data_generators.artificial.filter_run", "data_generators.artificial.timed_filter_runs",
    # data_generators.tracking
    "data_generators.tracking.TrackingRun", "data_generators.tracking.motion_offsets",
    "data_generators.tracking.evidential_transition", "data_generators.tracking.evidential_focal_set_transition",
    "data_generators.tracking.bayes_transition", "data_generators.tracking.bayes_sampler",
    "data_generators.tracking.bearing", "data_generators.tracking.bearing_plausibility",
    "data_generators.tracking.likelihood_map", "data_generators.tracking.simulate", "data_generators.tracking.load",
    "data_generators.tracking.save", "data_generators.tracking.expected_distance",
    "data_generators.tracking.track_epf", "data_generators.tracking.track_bayes_grid",
    "data_generators.tracking.track_bpf", "data_generators.tracking.mean_errors", "data_generators.tracking.main",
}

EXTREME_LIKELIHOODS = [0.0, 1.0, 1e-300, 1e-12, 0.5, 1 - 1e-12]
GARBAGE = [np.nan, np.inf, -np.inf, -1.0, 2.0, 1e308, -1, 0, True, None, "a", [], [[]], 3 + 1j,
           np.array([np.nan]), np.array(["x", "y"]), np.zeros((2, 2, 2)), np.array([True, False]), 10**30]


def rng(seed: int = 0) -> np.random.Generator:
    return np.random.default_rng(seed)


@st.composite
def sample_sets(draw, max_n: int = 7, max_k: int = 30, min_k: int = 1):
    """A (K, N) boolean sample matrix with non-empty rows and a likelihood vector with extremes."""
    n = draw(st.integers(1, max_n))
    k = draw(st.integers(min_k, max_k))
    seed = draw(st.integers(0, 2**16))
    r = np.random.default_rng(seed)
    X = r.random((k, n)) < draw(st.floats(0.1, 0.9))
    X[np.arange(k), r.integers(n, size=k)] = True
    lik = np.array(draw(st.lists(st.one_of(st.sampled_from(EXTREME_LIKELIHOODS), st.floats(0, 1)),
                                 min_size=n, max_size=n)))
    return X, lik, seed


def _possible(X: np.ndarray, lik: np.ndarray) -> np.ndarray:
    return (X & (lik > 0)).any(axis=1)


# --------------------------------------------------------------------------------------------
# valid inputs: identities of the sample estimators
# --------------------------------------------------------------------------------------------

@fuzz
@given(mass_functions(exact=False, kinds=("general", "bayesian", "consonant", "categorical", "vacuous", "simple"),
                      max_size=5), st.integers(1, 300), st.integers(0, 2**16))
def test_sampling_and_estimators_identities(m, K, seed):
    X = ebf.sample_focal_sets(m, K, rng(seed))
    assert X.shape == (K, m.frame.n)
    focal = {tuple(r) for r in ebf.frame.masks_to_bool(m.masks, m.frame.n)} if hasattr(ebf, "frame") else None
    Q = ebf.quantized_focal_sets(m, K, rng(seed))
    counts = {}
    for row in map(tuple, Q):
        counts[row] = counts.get(row, 0) + 1
    for A, w in zip(ebf.frame.masks_to_bool(m.masks, m.frame.n), m.masses.astype(float)):
        c = counts.get(tuple(A), 0)
        assert np.floor(K * w) - 1 <= c <= np.ceil(K * w) + 1  # quantized counts (Sect. 5.3.1), rounding slack 1
    if focal is not None:
        assert {tuple(r) for r in X} <= focal
    w = rng(seed + 1).random(K) + 1e-3
    emp = ebf.empirical_mass_function(X, m.frame, w)
    assert abs(sum(emp.masses) - 1) < 1e-9
    A = rng(seed + 2).random(m.frame.n) < 0.5
    mass, bel, pl = ebf.sample_mass(X, A, w), ebf.sample_bel(X, A, w), ebf.sample_pl(X, A, w)
    assert -1e-12 <= (mass if A.any() else 0.0) <= bel + 1e-12 and bel <= pl + 1e-12 and pl <= 1 + 1e-12
    contour = ebf.marginal_plausibility(X, w)
    assert np.all((contour >= 0) & (contour <= 1))
    for x in range(m.frame.n):
        assert abs(contour[x] - ebf.sample_pl(X, [x], w)) < 1e-12
    betp = ebf.sample_pignistic(X, w)
    assert abs(betp.sum() - 1) < 1e-9 and np.all(betp <= contour + 1e-12)
    nw = ebf.normalized_weights(w, K)
    assert abs(nw.sum() - 1) < 1e-12
    ess = ebf.effective_sample_size(w)
    assert 1 - 1e-9 <= ess <= K + 1e-9
    for method in ("multinomial", "systematic"):
        idx = ebf.resample(w, K, rng(seed), method)
        assert idx.shape == (K,) and idx.min() >= 0 and idx.max() < K
    err, tvd = ebf.sample_error(X, m), ebf.sample_total_variation(X, m)
    assert 0 <= err <= np.sqrt(2) + 1e-12 and 0 <= tvd <= 1 + 1e-12
    assert ebf.total_variation_bound(len(m), K) > 0
    assert ebf.as_sample_matrix(X.reshape(K, 1, -1)).shape == X.shape
    first, inv = ebf.unique_rows(X)
    assert np.array_equal(X[first][inv], X)
    assert ebf.vacuous_samples(K, (1, m.frame.n)).all()
    if m.frame.n >= 2:
        S = X.reshape(K, 1, m.frame.n)
        assert np.array_equal(ebf.project_samples(S, 1), X)
        assert np.array_equal(ebf.project_samples(S, (1, 0)).reshape(K, -1), X)


@fuzz
@given(sample_sets())
def test_compatible_samples_and_weights_identities(case):
    X, lik, seed = case
    logw = ebf.importance_log_weights(X, lik)
    ok = _possible(X, lik)
    assert np.array_equal(np.isfinite(logw), ok) and np.all(logw[ok] <= 1e-15)
    assert_no_nan(logw)
    assert np.all(ebf.checked_likelihoods(lik, lik.size) == lik)
    l1 = ebf.log1m(lik)
    assert np.all(l1 <= 0) and np.array_equal(np.isneginf(l1), lik == 1)
    first, inv = ebf.unique_rows(X)
    table = ebf.MemberTable.shared(X[first], lik, inv)
    assert np.allclose(table.log_weights(), logw, equal_nan=False) or not ok.all()
    if not ok.any():
        with pytest.raises(ebf.TotalConflictError):
            ebf.compatible_sample(X, lik, rng(seed))
        return
    Xk = X[ok]
    out = ebf.compatible_sample(Xk, lik, rng(seed))
    assert not (out & ~Xk).any() and out.any(axis=1).all()  # ∅ ≠ X̃ ⊆ X̂ (Eq. 3.23)
    assert not out[:, lik == 0].any()  # an impossible element never enters
    assert np.array_equal(out[:, lik == 1], Xk[:, lik == 1])  # a certain one always does
    f2, i2 = ebf.unique_rows(Xk)
    t2 = ebf.MemberTable.shared(Xk[f2], lik, i2)
    again = ebf.draw_compatible(t2, Xk[f2], lik[None], rng(seed))
    assert np.array_equal(again, out)  # the public kernel draws exactly what compatible_sample draws
    rows = ebf.compatible_sample(Xk, np.tile(lik, (Xk.shape[0], 1)), rng(seed))
    assert np.array_equal(rows, out)
    picked = ebf.compatible_sample(Xk, lik[None], rng(seed), which=np.zeros(Xk.shape[0], dtype=int))
    assert np.array_equal(picked, out)
    sub = t2.subset(np.ones(Xk.shape[0], dtype=bool))
    assert np.array_equal(sub.log_weights(), t2.log_weights()) and not sub.any_impossible()
    assert np.array_equal(sub.rows, i2) and np.array_equal(sub.which, np.zeros(Xk.shape[0]))


def test_sampled_algorithms_at_40000_elements_with_k_0_and_1():
    """|Θ| = 40 000 (the tracking grid), K = 1 and K = 0, likelihoods down to 1e-300."""
    N = 40_000
    r = rng(1)
    lik = np.where(r.random(N) < 0.5, 1e-300, r.random(N))
    lik[:10] = 0.0
    for K in (1, 3):
        X = r.random((K, N)) < 0.3
        X[:, 10] = True
        out = ebf.compatible_sample(X, lik, rng(2))
        assert out.shape == (K, N) and not (out & ~X).any() and out.any(axis=1).all()
        logw = ebf.importance_log_weights(X, lik)
        assert np.all(np.isfinite(logw))
        post = F.epf_correct(X, lik, rng(3), method="systematic")
        assert post.shape == (K, N) and post.any(axis=1).all()
    tiny = np.full(N, 1e-300)  # pl[z](Θ) = 1 − (1 − 1e-300)^40000 ≈ 4e-296: still positive, still a weight
    assert np.isfinite(ebf.importance_log_weights(np.ones((1, N), dtype=bool), tiny)).all()
    assert ebf.compatible_sample(np.ones((1, N), dtype=bool), tiny, rng(4)).sum() >= 1
    # K = 0: maps over rows return empty arrays, filters and estimators refuse
    empty = np.zeros((0, N), dtype=bool)
    assert ebf.compatible_sample(empty, lik, rng(5)).shape == (0, N)
    assert ebf.importance_log_weights(empty, lik).shape == (0,)
    for fn in (lambda: F.epf_correct(empty, lik, rng(6)), lambda: F.epf_correct(empty, lik, rng(6), on_total_conflict="vacuous"),
               lambda: ebf.marginal_plausibility(empty), lambda: ebf.sample_pl(empty, [0]),
               lambda: ebf.vacuous_samples(0, N), lambda: F.bpf_correct(np.zeros(0, int), np.ones(N), rng(7))):
        with pytest.raises(ebf.EBFError):
            fn()
    # the tracking problem itself at 40 000 states with K = 1
    run = tracking.simulate(rng(8), steps=2, pi_r=0.1)
    res = tracking.track_epf(run, 1, rng(9))
    assert np.all(np.isfinite(res["error"])) and res["destination_pl"].shape == (2, 4)
    assert tracking.track_bpf(run, 1, rng(10))["error"].shape == (2,)
    X = F.epf_predict(ebf.vacuous_samples(1, run.shape), tracking.evidential_transition)
    assert X.all()


# --------------------------------------------------------------------------------------------
# valid inputs: the filters against their definitional forms and the Bayesian reduction
# --------------------------------------------------------------------------------------------

@st.composite
def filter_problems(draw):
    """A normalized prior, transition models and a likelihood vector on a frame of 1–4 elements."""
    exact = draw(st.booleans())
    prior = draw(mass_functions(exact=exact, kinds=("general", "bayesian", "consonant", "categorical", "vacuous"),
                                max_size=4))
    frame = prior.frame
    models = [draw(mass_functions(frame, exact=exact, kinds=("general", "bayesian", "categorical", "vacuous", "simple")))
              for _ in range(frame.n)]
    if exact:
        lik = [Fraction(draw(st.integers(0, 6)), 6) for _ in range(frame.n)]
    else:
        lik = draw(st.lists(st.sampled_from(EXTREME_LIKELIHOODS), min_size=frame.n, max_size=frame.n))
    return prior, models, lik


@fuzz
@given(filter_problems())
def test_exact_filter_identities(problem):
    prior, models, lik = problem
    listed = F.transition_models(prior.frame, models)
    assert len(listed) == prior.frame.n
    pred = F.exact_predict(prior, models)
    oracle = F.exact_predict_by_f_total(prior, models)
    assert pred == oracle if pred.exact else pred.isclose(oracle, atol=1e-9)
    assert abs(float(sum(pred.values())) - 1) < 1e-9
    ok, post = call_rejecting(F.exact_correct, pred, lik)
    ok2, post2 = call_rejecting(F.exact_correct_by_dempster, pred, lik)
    assert ok == ok2 or (not pred.exact)  # floats: near-total conflict may be refused by one form only
    if ok and ok2:
        assert post == post2 if post.exact and post2.exact else post.to_float().isclose(post2.to_float(), atol=1e-7)
        assert abs(float(sum(post.values())) - 1) < 1e-9 and post.is_normalized
        for A in post.focal_sets():
            assert float(post.bel(A)) <= float(post.pl(A)) + 1e-12
        upd = F.exact_update(prior, models, lik)
        assert upd.to_float().isclose(post.to_float(), atol=1e-9)
        path = F.exact_filter(prior, models, [lik])
        assert len(path) == 1 and path[0].to_float().isclose(post.to_float(), atol=1e-9)
    else:
        assert isinstance(post, ebf.TotalConflictError) or isinstance(post, ebf.AccuracyError)
    if not prior.exact:
        tr = F.FocalSetTransition.from_mass_functions(prior.frame, models)
        back = tr.to_mass_functions(prior.frame)
        assert all(a.isclose(b.to_float(), atol=1e-12) for a, b in zip(back, models))


@fuzz
@given(st.integers(1, 5), st.integers(0, 2**16), st.booleans())
def test_bayes_filters_are_distributions(n, seed, exact):
    r = rng(seed)
    if exact:
        W = r.integers(0, 5, size=(n, n))
        W[np.arange(n), r.integers(n, size=n)] += 1
        P = np.array([[Fraction(int(v), int(row.sum())) for v in row] for row in W], dtype=object)
        p = np.array([Fraction(1, n)] * n, dtype=object)
        lik = np.array([Fraction(int(v), 4) for v in r.integers(0, 5, size=n)], dtype=object)
    else:
        P = r.random((n, n)) ** 3
        P /= P.sum(axis=1, keepdims=True)
        p = np.full(n, 1 / n)
        lik = np.array([EXTREME_LIKELIHOODS[i] for i in r.integers(0, len(EXTREME_LIKELIHOODS), size=n)]) * 3.0
    pred = F.bayes_predict(p, P)
    assert (sum(pred) == 1) if exact else abs(pred.sum() - 1) < 1e-9
    ok, post = call_rejecting(F.bayes_correct, pred, lik)
    if ok:
        assert_no_nan(post)
        assert (sum(post) == 1) if exact else abs(post.sum() - 1) < 1e-9
        assert np.all(np.asarray(post, dtype=float) >= 0)
        assert len(F.bayes_filter(p, P, [lik])) == 1
    else:
        assert isinstance(post, ebf.TotalConflictError) and not any(pred * lik)
    if not exact:
        x = r.integers(n, size=20)
        y = F.bpf_predict(x, P, r)
        assert y.shape == x.shape and y.min() >= 0 and y.max() < n
        assert np.all(P[x, y] > 0)  # only transitions of positive probability
        ok, z = call_rejecting(F.bpf_correct, y, lik, r, method="systematic")
        if ok:
            assert np.all(lik[z] > 0)
            dist = F.particle_distribution(z, n)
            assert abs(dist.sum() - 1) < 1e-12
        ok, z = call_rejecting(F.bpf_update, x, P, lik, r)
        assert (not ok) or z.shape == x.shape


@fuzz
@given(sample_sets(max_n=6, max_k=40), st.sampled_from(["multinomial", "systematic"]), st.floats(0.0, 1.0))
def test_particle_filter_steps_identities(case, method, p_min):
    X, lik, seed = case
    n = X.shape[1]
    tr = artificial.focal_set_transition(n, p_min)
    pred = F.epf_predict(X, tr, rng(seed))
    assert pred.shape == X.shape and not (X & ~pred).any()  # every element draws {x} or Θ: supersets
    ok, post = call_rejecting(F.epf_correct, pred, lik, rng(seed), method=method)
    if not ok:
        assert isinstance(post, ebf.TotalConflictError) and not _possible(pred, lik).any()
        post = F.epf_correct(pred, lik, rng(seed), on_total_conflict="vacuous") if (lik > 0).any() else None
    if post is not None:
        assert post.shape == X.shape and post.any(axis=1).all() and not post[:, lik == 0].any()
    ok, upd = call_rejecting(F.epf_update, X, tr, lik, rng(seed), method=method)
    assert (not ok) or upd.shape == X.shape
    step = lambda S: S | np.roll(S, 1, axis=-1)  # a set-valued transition
    img = F.epf_predict(X, step)
    assert np.array_equal(img, step(X))


# --------------------------------------------------------------------------------------------
# valid inputs: the data generators
# --------------------------------------------------------------------------------------------

@fuzz
@given(st.integers(2, 6), st.integers(0, 8), st.floats(0.0, 1.0), st.integers(0, 2**16))
def test_artificial_generator(n, steps, p_min, seed):
    Fr = artificial.frame(n)
    assert Fr.n == n
    models = artificial.transition_models(n, p_min)
    assert all(abs(float(sum(m.values())) - 1) < 1e-12 for m in models)
    exact = artificial.transition_models(n, Fraction(3, 5))
    assert all(sum(m.values()) == 1 for m in exact)
    tr = artificial.focal_set_transition(n, p_min)
    assert tr.n == n
    run = artificial.simulate(n, steps, rng(seed), p_min)
    assert isinstance(run, artificial.ArtificialRun)
    assert run.states.shape == (steps + 1,) and run.states.min() >= 0 and run.states.max() < n
    for z, lik in zip(run.observations, run.likelihoods()):
        assert lik[z] == 1 and np.all(lik >= 1 - p_min - 1e-15)
        assert np.array_equal(lik, artificial.likelihood(int(z), n, p_min))
    if steps >= 1 and seed % 5 == 0:
        one = artificial.filter_run(n, (5,), seed, steps=1, p_min=p_min)
        assert one["error"][5] >= 0 and one["iid_rms"][5] >= 0
        agg = artificial.timed_filter_runs(n, [5], 1, seed, steps=1, p_min=p_min, exact=False)
        assert set(agg["time"]) == {5}


@fuzz
@given(st.integers(1, 5), st.integers(1, 5), st.integers(0, 6), st.floats(0.0, 1.0), st.integers(0, 2**16),
       st.sampled_from(tracking.DESTINATIONS))
def test_tracking_generator(H, W, steps, pi_r, seed, dest):
    run = tracking.simulate(rng(seed), steps=steps, pi_r=pi_r, start=(H // 2, 0), destination=dest, H=H, W=W)
    assert isinstance(run, tracking.TrackingRun) and run.steps == steps
    assert np.all(run.states[:, 0] == tracking.DESTINATIONS.index(dest))
    assert np.all(np.abs(np.diff(run.positions, axis=0)) <= 1)
    assert len(tracking.motion_offsets(dest)) == 3
    X = rng(seed).random((3, 4, H, W)) < 0.3
    img = tracking.evidential_transition(X)
    assert not (X & ~img).any()
    if 4 * H * W <= 64:
        tr = tracking.evidential_focal_set_transition(H, W)
        flat = F.epf_predict(X.reshape(3, -1), tr, rng(seed))
        assert np.array_equal(flat.reshape(X.shape), img)  # categorical models: the prediction is the image
    p = rng(seed).random((4, H, W))
    p /= p.sum()
    q = tracking.bayes_transition(p)
    assert abs(q.sum() - 1) < 1e-12 and np.all(q >= 0)
    sampler = tracking.bayes_sampler(H, W)
    parts = sampler(rng(seed).integers(4 * H * W, size=10), rng(seed))
    assert parts.min() >= 0 and parts.max() < 4 * H * W
    mu = tracking.bearing(np.arange(H), 0.0, run.sensor)
    pl = tracking.bearing_plausibility(run.bearings[:1] if steps else 0.0, mu)
    assert np.all((pl >= 0) & (pl <= 1)) and tracking.bearing_plausibility(0.2, 0.2) == 1.0
    if steps:
        L = tracking.likelihood_map(float(run.bearings[0]), H, W, run.sensor)
        assert L.shape == (4, H, W) and np.all((L >= 0) & (L <= 1)) and np.array_equal(L, run.likelihood(0))
        assert tracking.expected_distance(q.sum(axis=0), run.positions[0]) >= 0
        e = tracking.track_epf(run, 5, rng(seed), snapshots=[1])
        assert np.all(e["error"] >= 0) and np.all((e["destination_pl"] >= 0) & (e["destination_pl"] <= 1 + 1e-12))
        assert np.all(e["bel_pl_gap"] >= -1e-12)
        b = tracking.track_bayes_grid(run)
        assert np.allclose(b["destination_p"].sum(axis=1), 1)
        assert tracking.track_bpf(run, 5, rng(seed))["error"].shape == (steps,)


def test_tracking_save_load_main_and_mean_errors():
    run = tracking.simulate(rng(1), steps=3, pi_r=0.2, H=6, W=7, start=(3, 0))
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "run.npz")
        tracking.save(run, path)
        back = tracking.load(path)
        assert np.array_equal(back.states, run.states) and np.array_equal(back.bearings, run.bearings)
        tracking.main(["--out", path, "--seed", "2", "--steps", "2", "--grid", "8", "--start", "4", "0"])
        assert tracking.load(path).steps == 2
        np.savez(os.path.join(d, "other.npz"), x=np.zeros(2))
        with pytest.raises(ebf.EBFError):
            tracking.load(os.path.join(d, "other.npz"))
        with pytest.raises(ebf.EBFError):
            tracking.main(["--out", path, "--pi-r", "1.5"])
    r = tracking.mean_errors(0.3, 1, 2, K=3, steps=2)
    assert r["epf"] >= 0 and r["bf"] >= 0


# --------------------------------------------------------------------------------------------
# invalid inputs: every public callable, one argument replaced by garbage
# --------------------------------------------------------------------------------------------

def _valid_calls():
    """name -> (callable, args, kwargs) of a valid call; the fuzz replaces one argument."""
    A3 = artificial.frame(3)
    m = ebf.MassFunction(A3, {"s0": 0.5, A3.full: 0.5})
    X = np.array([[True, True, False], [False, True, True]])
    lik = np.array([0.5, 0.2, 0.9])
    first, inv = ebf.unique_rows(X)
    table = ebf.MemberTable.shared(X[first], lik, inv)
    models = artificial.transition_models(3)
    tr = artificial.focal_set_transition(3)
    P = np.full((3, 3), 1 / 3)
    run = tracking.simulate(rng(0), steps=2, H=4, W=4, start=(2, 0))
    small_p = np.full((4, 4, 4), 1 / 64)
    return {
        "as_sample_matrix": (ebf.as_sample_matrix, (X,), {}),
        "normalized_weights": (ebf.normalized_weights, ([1.0, 2.0], 2), {}),
        "vacuous_samples": (ebf.vacuous_samples, (2, 3), {}),
        "sample_focal_sets": (ebf.sample_focal_sets, (m, 4, rng()), {}),
        "quantized_focal_sets": (ebf.quantized_focal_sets, (m, 4, rng()), {}),
        "checked_likelihoods": (ebf.checked_likelihoods, (lik, 3), {}),
        "log1m": (ebf.log1m, (lik,), {}),
        "MemberTable": (ebf.MemberTable, (X[first], ebf.log1m(lik)[None], np.arange(first.size),
                                          np.zeros(first.size, int), inv), {}),
        "MemberTable.shared": (ebf.MemberTable.shared, (X[first], lik, inv), {}),
        "unique_rows": (ebf.unique_rows, (X,), {}),
        "draw_compatible": (ebf.draw_compatible, (table, X[first], lik[None], rng()), {}),
        "importance_log_weights": (ebf.importance_log_weights, (X, lik), {}),
        "compatible_sample": (ebf.compatible_sample, (X, lik, rng()), {}),
        "compatible_sample(which)": (ebf.compatible_sample, (X, lik[None], rng()), {"which": np.zeros(2, int)}),
        "resample": (ebf.resample, ([0.2, 0.8], 3, rng()), {"method": "systematic"}),
        "effective_sample_size": (ebf.effective_sample_size, ([0.2, 0.8],), {}),
        "sample_mass": (ebf.sample_mass, (X, [0, 1]), {"weights": [1.0, 1.0]}),
        "sample_bel": (ebf.sample_bel, (X, [0, 1]), {"weights": [1.0, 1.0]}),
        "sample_pl": (ebf.sample_pl, (X, [0]), {"weights": [1.0, 1.0]}),
        "marginal_plausibility": (ebf.marginal_plausibility, (X,), {"weights": [1.0, 1.0]}),
        "sample_pignistic": (ebf.sample_pignistic, (X,), {"weights": [1.0, 1.0]}),
        "project_samples": (ebf.project_samples, (X.reshape(2, 1, 3), 1), {}),
        "empirical_mass_function": (ebf.empirical_mass_function, (X, m.frame), {"weights": [1.0, 1.0]}),
        "sample_error": (ebf.sample_error, (X, m), {}),
        "sample_total_variation": (ebf.sample_total_variation, (X, m), {}),
        "total_variation_bound": (ebf.total_variation_bound, (4, 100, 1e-9), {}),
        "transition_models": (F.transition_models, (m.frame, models), {}),
        "exact_predict": (F.exact_predict, (m, models), {}),
        "exact_predict_by_f_total": (F.exact_predict_by_f_total, (m, models), {}),
        "exact_correct": (F.exact_correct, (m, lik), {}),
        "exact_correct_by_dempster": (F.exact_correct_by_dempster, (m, lik), {}),
        "exact_update": (F.exact_update, (m, models, lik), {}),
        "exact_filter": (F.exact_filter, (m, models, [lik]), {}),
        "bayes_predict": (F.bayes_predict, (np.full(3, 1 / 3), P), {}),
        "bayes_correct": (F.bayes_correct, (np.full(3, 1 / 3), lik), {}),
        "bayes_filter": (F.bayes_filter, (np.full(3, 1 / 3), P, [lik]), {}),
        "FocalSetTransition": (F.FocalSetTransition, (np.vstack([np.eye(3, dtype=bool), np.ones((1, 3), bool)]),
                                                      np.array([[0, 3], [1, 3], [2, 3]]), np.full((3, 2), 0.5)), {}),
        "FocalSetTransition.from_mass_functions": (F.FocalSetTransition.from_mass_functions, (m.frame, models), {}),
        "epf_predict": (F.epf_predict, (X, tr, rng()), {}),
        "epf_correct": (F.epf_correct, (X, lik, rng()), {"method": "systematic", "on_total_conflict": "vacuous", "K_out": 2}),
        "epf_update": (F.epf_update, (X, tr, lik, rng()), {}),
        "bpf_predict": (F.bpf_predict, (np.array([0, 2]), P, rng()), {}),
        "bpf_correct": (F.bpf_correct, (np.array([0, 2]), lik, rng()), {"method": "multinomial"}),
        "bpf_update": (F.bpf_update, (np.array([0, 2]), P, lik, rng()), {}),
        "particle_distribution": (F.particle_distribution, (np.array([0, 2]), 3), {}),
        "artificial.frame": (artificial.frame, (3,), {}),
        "artificial.transition_models": (artificial.transition_models, (3, 0.6), {}),
        "artificial.focal_set_transition": (artificial.focal_set_transition, (3, 0.6), {}),
        "artificial.likelihood": (artificial.likelihood, (1, 3, 0.6), {}),
        "artificial.simulate": (artificial.simulate, (3, 2, rng(), 0.6), {}),
        "artificial.filter_run": (artificial.filter_run, (3, (5,), 0, 1, True, 0.6), {}),
        "artificial.timed_filter_runs": (artificial.timed_filter_runs, (3, [5], 1, 0), {"steps": 1}),
        "tracking.motion_offsets": (tracking.motion_offsets, ("n",), {}),
        "tracking.evidential_transition": (tracking.evidential_transition, (np.ones((1, 4, 3, 3), bool),), {}),
        "tracking.evidential_focal_set_transition": (tracking.evidential_focal_set_transition, (2, 2), {}),
        "tracking.bayes_transition": (tracking.bayes_transition, (small_p,), {}),
        "tracking.bayes_sampler": (tracking.bayes_sampler, (4, 4, 0.5), {}),
        "tracking.bayes_sampler()": (tracking.bayes_sampler(4, 4), (np.array([0, 5]), rng()), {}),
        "tracking.bearing": (tracking.bearing, (1.0, 2.0, (0.5, 0.5)), {}),
        "tracking.bearing_plausibility": (tracking.bearing_plausibility, (0.1, 0.3, 0.15), {}),
        "tracking.likelihood_map": (tracking.likelihood_map, (0.3, 4, 4, (1.5, 1.5), 0.15), {}),
        "tracking.simulate": (tracking.simulate, (rng(), 2, 0.1, (2, 0), "e", 4, 4, (1.5, 1.5), 0.15), {}),
        "tracking.expected_distance": (tracking.expected_distance, (np.full((4, 4), 1 / 16), (1, 1)), {}),
        "tracking.track_epf": (tracking.track_epf, (run, 3, rng()), {"method": "systematic"}),
        "tracking.track_bayes_grid": (tracking.track_bayes_grid, (run,), {}),
        "tracking.track_bpf": (tracking.track_bpf, (run, 3, rng()), {"method": "systematic"}),
        "tracking.mean_errors": (tracking.mean_errors, (0.3, 1, 2, 2, 1), {}),
        "tracking.TrackingRun.likelihood": (run.likelihood, (0,), {}),
        "tracking.save": (tracking.save, (run, os.devnull), {}),
    }


VALID = _valid_calls()


def test_every_valid_call_succeeds_without_nan():
    for name, (fn, args, kwargs) in VALID.items():
        out = fn(*args, **kwargs)
        assert_no_nan(out, name)


@fuzz
@given(st.sampled_from(sorted(VALID)), st.data())
def test_invalid_arguments_raise_ebf_errors(name, data):
    fn, args, kwargs = VALID[name]
    slots = [("arg", i) for i in range(len(args))] + [("kw", k) for k in kwargs]
    kind, where = data.draw(st.sampled_from(slots))
    bad = data.draw(st.sampled_from(GARBAGE))
    args, kwargs = list(args), dict(kwargs)
    if kind == "arg":
        args[where] = bad
    else:
        kwargs[where] = bad
    with tempfile.TemporaryDirectory() as d, contextlib.chdir(d):  # a garbage path string is a valid file name
        ok, out = call_rejecting(fn, *args, **kwargs)
    if ok:
        assert_no_nan(out, name)


@fuzz
@given(st.sampled_from(["compatible_sample", "importance_log_weights", "epf_correct", "exact_correct", "bayes_correct",
                        "bpf_correct", "checked_likelihoods"]),
       st.lists(st.sampled_from([np.nan, np.inf, -1e-300, -1.0, 1 + 1e-12, 2.0, 1e308]), min_size=1, max_size=3))
def test_bad_likelihood_values_are_likelihood_errors(name, values):
    """NaN, inf and (for plausibilities) values outside [0, 1] — never NaN out, never a silent clip."""
    fn, args, kwargs = VALID[name]
    args = list(args)
    pos = 0 if name == "checked_likelihoods" else 1
    lik = np.array([0.5, 0.2, 0.9])
    lik[: len(values)] = values
    args[pos] = lik
    bayes = name in ("bayes_correct", "bpf_correct")
    ok, out = call_rejecting(fn, *args, **kwargs)
    if bayes and np.all(np.isfinite(lik)) and np.all(lik >= 0):
        assert ok  # densities above 1 are valid Bayesian likelihoods (only ratios matter)
        assert_no_nan(out, name)
    else:
        assert not ok and isinstance(out, ebf.LikelihoodError), (name, values, out)


@pytest.mark.parametrize("K", [0, 1])
def test_sample_counts_zero_and_one(K):
    m = ebf.MassFunction(ebf.Frame("abc"), {"a": 0.5, "abc": 0.5})
    X = ebf.sample_focal_sets(m, K, rng())
    assert X.shape == (K, 3)
    assert ebf.resample([0.5, 0.5], K, rng()).shape == (K,)
    if K == 0:
        for fn in (lambda: ebf.quantized_focal_sets(m, 0, rng()), lambda: ebf.vacuous_samples(0, 3),
                   lambda: ebf.sample_mass(X, [0]), lambda: ebf.empirical_mass_function(X, m.frame),
                   lambda: F.epf_correct(X, [0.5, 0.5, 0.5], rng()), lambda: ebf.total_variation_bound(3, 0),
                   lambda: tracking.track_epf(tracking.simulate(rng(), 1, H=3, W=3, start=(1, 0)), 0, rng()),
                   lambda: artificial.filter_run(3, (0,), 0)):
            with pytest.raises(ebf.EBFError):
                fn()
    else:
        assert ebf.quantized_focal_sets(m, 1, rng()).shape == (1, 3)
        post = F.epf_correct(X, [0.5, 0.0, 1.0], rng())
        assert post.shape == (1, 3) and post.any()
        assert abs(ebf.sample_pignistic(post).sum() - 1) < 1e-12
        assert ebf.effective_sample_size([3.0]) == 1.0


def test_every_argument_against_every_garbage_value():
    """Exhaustive companion of the sampled test above: each slot of each valid call × each GARBAGE value."""
    failures = []
    with tempfile.TemporaryDirectory() as d, contextlib.chdir(d):  # a garbage path string is a valid file name
        _garbage_loop(failures)
    assert not failures, f"{len(failures)} calls failed:\n" + "\n".join(failures)


def _garbage_loop(failures: list) -> None:
    for name, (fn, args, kwargs) in VALID.items():
        slots = [("arg", i) for i in range(len(args))] + [("kw", k) for k in kwargs]
        for kind, where in slots:
            for bad in GARBAGE:
                a, kw = list(args), dict(kwargs)
                if kind == "arg":
                    a[where] = bad
                else:
                    kw[where] = bad
                try:
                    ok, out = call_rejecting(fn, *a, **kw)
                    if ok:
                        assert_no_nan(out, name)
                except Exception as err:  # collect which calls broke, then fail with all of them
                    failures.append(f"{name} with {kind} {where} = {bad!r}: {type(err).__name__}: {str(err)[:120]}")
