"""The evidential particle filter (Sect. 3.4-3.5) against the exact evidential filter (Sect. 3.3).

Tolerances come from the sample size. For K i.i.d. draws from a distribution on s outcomes the
total variation distance TV of the empirical distribution satisfies E[TV] <= sqrt(s/K)/2, and TV
changes by at most 1/K when one draw changes, so by McDiarmid's inequality
P(TV > sqrt(s/K)/2 + sqrt(log(1/δ)/(2K))) <= δ. We use δ = 1e-9 (`tv_bound`). Resampled sets are
not i.i.d.; there the bound gets a factor for the importance-weight spread (stated in each test).
Seeds are fixed, so every test is deterministic.
"""

from collections import Counter
from fractions import Fraction as Fr

import numpy as np
import pytest

import ebf
from ebf.filtering import correct_exact, predict_exact
from ebf.particles import (
    FocalSetTransition,
    compatible_sample,
    correct_samples,
    empirical_mass_function,
    epf_update,
    importance_log_weights,
    marginal_plausibility,
    predict_samples,
    project_samples,
    resample,
    sample_bel,
    sample_error,
    sample_mass,
    sample_pignistic,
    sample_pl,
    samples_from_mass_function,
    vacuous_samples,
)
from ebf.bayes_particles import bpf_correct, bpf_predict, bpf_update, particle_distribution
from ebf.filtering import bayes_correct, bayes_predict


def tv_bound(support: int, K: int, delta: float = 1e-9) -> float:
    return 0.5 * np.sqrt(support / K) + np.sqrt(np.log(1 / delta) / (2 * K))


def tv(samples: np.ndarray, exact: ebf.MassFunction) -> float:
    """Total variation by its definition, over the union of the focal sets (oracle for sample_total_variation)."""
    emp = empirical_mass_function(samples, exact.frame)
    sets = set(emp.focal_sets()) | set(exact.focal_sets())
    value = 0.5 * sum(abs(float(emp[A]) - float(exact[A])) for A in sets)
    assert abs(value - ebf.sample_total_variation(samples, exact)) < 1e-12
    return value


def random_mass(frame, rng, n_focal):
    masks = rng.integers(1, 1 << frame.n, size=n_focal)
    w = rng.integers(1, 10, size=n_focal).astype(float)
    return ebf.MassFunction.from_arrays(frame, masks, w / w.sum())


# -- compatible_sample (Fig. 3.6, Eq. 3.23-3.25) -------------------------------------------------

@pytest.mark.parametrize("lik", [
    [0.9, 0.2, 0.5, 0.05, 1.0, 0.3],
    [1e-3, 2e-3, 1e-3, 0.0, 5e-3, 1e-3],  # near 0: the empty set would dominate without η
])
def test_compatible_sample_distribution_equals_conditioned_gbt(lik):
    frame = ebf.Frame("abcdef")
    Xhat = np.array([True, True, False, True, True, True])  # X̂ = {a, b, d, e, f}
    K = 40_000
    rng = np.random.default_rng(1)
    draws = compatible_sample(np.tile(Xhat, (K, 1)), lik, rng)
    assert draws.any(axis=1).all() and not (draws & ~Xhat).any()  # ∅ ≠ X̃ ⊆ X̂
    # exact m[z, X̂] (Eq. 3.23): the GBT belief conditioned on X̂, i.e. combined with m(X̂) = 1
    exact = ebf.gbt_posterior(ebf.MassFunction.categorical(frame, "abdef", exact=False), lik)
    support = len(exact)
    assert tv(draws, exact) < tv_bound(support, K)


def test_compatible_sample_per_row_and_structured_shape():
    rng = np.random.default_rng(2)
    lik = rng.uniform(0, 1, size=(2, 3))
    X = rng.random((500, 2, 3)) < 0.5
    X[:, 0, 0] = True
    lik[0, 0] = 0.5
    out = compatible_sample(X, lik, rng)
    assert out.shape == X.shape and not (out & ~X).any()
    assert out.reshape(500, -1).any(axis=1).all()


def test_compatible_sample_rejects_zero_plausibility():
    with pytest.raises(ebf.TotalConflictError, match="drop it"):
        compatible_sample(np.array([[True, False]]), [0.0, 1.0], np.random.default_rng(0))


PER_SAMPLE_CASES = [  # (X̂, l): distinct sets and likelihood vectors, one of them tiny
    ("abdef", [0.9, 0.2, 0.5, 0.05, 1.0, 0.3]),
    ("bcf", [0.4, 0.7, 0.1, 0.6, 0.2, 0.8]),
    ("acde", [1e-3, 2e-3, 1e-3, 0.0, 5e-3, 1e-3]),
]


@pytest.mark.parametrize("form", ["rows", "which"])
def test_compatible_sample_per_sample_likelihoods_distribution(form):
    """One likelihood vector per sample (or a batch picked by ``which``): each group of rows is
    distributed as its own m[z, X̂] (Eq. 3.23), with the rows of the three cases interleaved."""
    frame = ebf.Frame("abcdef")
    Kg = 30_000
    sets = np.array([[c in A for c in "abcdef"] for A, _ in PER_SAMPLE_CASES])
    liks = np.array([l for _, l in PER_SAMPLE_CASES])
    group = np.arange(3 * Kg) % 3
    rng = np.random.default_rng(11)
    if form == "rows":
        draws = compatible_sample(sets[group], liks[group], rng)
    else:
        draws = compatible_sample(sets[group], liks, rng, which=group)
    assert draws.any(axis=1).all() and not (draws & ~sets[group]).any()
    for g, (A, lik) in enumerate(PER_SAMPLE_CASES):
        exact = ebf.gbt_posterior(ebf.MassFunction.categorical(frame, A, exact=False), lik)
        assert tv(draws[group == g], exact) < tv_bound(len(exact), Kg), A


def test_compatible_sample_per_sample_equal_rows_give_the_shared_draws():
    """With every row equal to l, the per-sample path uses the random numbers exactly like the
    shared path (dense and sparse Bernoulli branches, duplicate rows, structured states)."""
    r = np.random.default_rng(12)
    for N, K, density in [(6, 200, 0.7), (50, 300, 0.1), (2000, 40, 0.02), (12, 500, 0.9)]:
        X = r.random((K, N)) < density
        X[:, r.integers(N)] = True
        X[K // 2:] = X[0]
        lik = r.random(N) * (r.random(N) < 0.8)
        lik[X[0]] = np.maximum(lik[X[0]], 1e-3)
        X[:, lik == 0] &= r.random((K, int((lik == 0).sum()))) < 0.5  # members of likelihood 0 too
        X[:, np.argmax(lik)] = True
        shared = compatible_sample(X, lik, np.random.default_rng(N))
        rows = compatible_sample(X, np.tile(lik, (K, 1)), np.random.default_rng(N))
        picked = compatible_sample(X, np.stack([np.full(N, 0.5), lik]), np.random.default_rng(N), which=np.ones(K, int))
        assert np.array_equal(shared, rows) and np.array_equal(shared, picked)
    S = r.random((100, 2, 3)) < 0.5
    S[:, 0, 0] = True
    lik = r.uniform(0.1, 1, size=(2, 3))
    per = compatible_sample(S, np.broadcast_to(lik, (100, 2, 3)), np.random.default_rng(1))
    assert per.shape == S.shape and np.array_equal(per, compatible_sample(S, lik, np.random.default_rng(1)))


def _compatible_reference(X, L, which, rng):
    """Fig. 3.6 with the documented random numbers, one row at a time: a uniform per row picks the first
    member c by inverting P(c <= i) (in log space); then one uniform per member after c, row by row."""
    K, N = X.shape
    u = rng.random(K)
    firsts, afters = [], []
    for k in range(K):
        members = np.flatnonzero(X[k])
        with np.errstate(divide="ignore"):
            cum = np.cumsum(np.maximum(np.log1p(-L[which[k]][members]), -1e4))
        c = int(np.argmax(cum < np.log1p(u[k] * np.expm1(cum[-1]))))
        firsts.append(members[c])
        afters.append(members[c + 1:])
    assert sum(a.size for a in afters) <= K * N // 8  # the sparse branch
    U = rng.random(sum(a.size for a in afters))
    out = np.zeros((K, N), dtype=bool)
    i = 0
    for k, (c, after) in enumerate(zip(firsts, afters)):
        out[k, c] = True
        out[k, after] = U[i:i + after.size] < L[which[k]][after]
        i += after.size
    return out


def test_compatible_sample_equals_a_row_by_row_reference():
    """The vectorised sampler (samples grouped by size into padded buckets, sums shared by copies)
    draws exactly what the row-by-row reference draws, for samples of every size from 1 to |Θ|."""
    r = np.random.default_rng(14)
    N, K = 64, 400
    sizes = np.minimum(r.geometric(0.25, K), N)
    sizes[:7] = [1, 2, 3, 4, 5, 33, 64]  # every bucket, including the full frame
    X = np.zeros((K, N), dtype=bool)
    for k, s in enumerate(sizes):
        X[k, r.choice(N, s, replace=False)] = True
    X[300:] = X[r.integers(0, 300, 100)]  # copies share their sums
    L = r.random((3, N)) * (r.random((3, N)) < 0.9)
    L[:, r.integers(0, N, 5)] = 1.0  # certain elements (log(1 − l) = −inf)
    L[L == 0] = 1e-3  # keep every sample possible
    which = r.integers(0, 3, K)
    got = compatible_sample(X, L, np.random.default_rng(15), which=which)
    assert np.array_equal(got, _compatible_reference(X, L, which, np.random.default_rng(15)))
    got = compatible_sample(X, L[1], np.random.default_rng(16))
    assert np.array_equal(got, _compatible_reference(X, L, np.ones(K, int), np.random.default_rng(16)))


def test_compatible_sample_per_sample_errors():
    X = np.array([[True, False], [True, True], [False, True]])
    rng = np.random.default_rng(0)
    with pytest.raises(ebf.TotalConflictError, match="drop it"):
        compatible_sample(X, [[0.5, 0.5], [0.5, 0.5], [0.5, 0.0]], rng)  # row 3's only member has l = 0
    with pytest.raises(ebf.TotalConflictError, match="drop it"):
        compatible_sample(X, [[0.5, 0.0], [0.0, 0.5]], rng, which=[0, 0, 0])
    with pytest.raises(ebf.LikelihoodError, match=r"\[0, 1\]"):
        compatible_sample(X, [[0.5, 0.5], [0.5, 1.5], [0.5, 0.5]], rng)
    with pytest.raises(ebf.LikelihoodError, match="shape"):
        compatible_sample(X, np.full((2, 2), 0.5), rng)  # neither (2,) nor (3, 2)
    with pytest.raises(ebf.LikelihoodError, match="which"):
        compatible_sample(X, np.full((2, 2), 0.5), rng, which=[0, 1, 2])
    with pytest.raises(ebf.LikelihoodError, match="which"):
        compatible_sample(X, np.full((2, 2), 0.5), rng, which=[0, 1])
    with pytest.raises(ebf.LikelihoodError, match="shape"):
        compatible_sample(X, [0.5, 0.5], rng, which=[0, 0, 0])


def test_unique_rows_matches_a_dictionary_of_rows():
    from ebf.particles import _unique_rows
    r = np.random.default_rng(13)
    for N in (1, 7, 8, 9, 300):
        base = r.random((5, N)) < 0.5
        X = base[r.integers(0, 5, 200)]
        first, inverse = _unique_rows(X)
        seen = {}
        for k, row in enumerate(map(bytes, X)):
            seen.setdefault(row, k)
        assert sorted(first.tolist()) == sorted(seen.values())  # the first occurrence of every distinct row
        assert np.array_equal(X[first[inverse]], X)  # the map row -> distinct row
    first, inverse = _unique_rows(np.zeros((0, 4), dtype=bool))
    assert first.size == 0 and inverse.size == 0


def test_stability_40000_elements_tiny_likelihoods():
    N, K = 40_000, 50
    lik = np.full(N, 1e-300)
    lik[12_345] = 1e-280  # 1e20 times more plausible than all others together / 4e4
    rng = np.random.default_rng(3)
    X = vacuous_samples(K, (4, 100, 100))
    logw = importance_log_weights(X, lik)
    assert np.all(np.isfinite(logw))
    # log pl(Θ) = log(1 − Π(1 − l)) ≈ log(1e-280 + 39999e-300)
    assert np.allclose(logw, np.log(1e-280 + 39_999e-300), rtol=1e-12)
    out = correct_samples(X, lik.reshape(4, 100, 100), rng)
    flat = out.reshape(K, -1)
    # the first included element is 12345 except with probability 4e-16 per sample, and every further
    # element enters with probability 1e-300
    assert (flat.sum(axis=1) == 1).all() and flat[:, 12_345].all()


def test_stability_when_product_of_likelihoods_underflows():
    # Π l over 40 000 elements of 0.5 is 2^-40000 = 0 in floats; the sampler never forms it
    N, K = 40_000, 20
    lik = np.full(N, 0.5)
    out = compatible_sample(np.ones((K, N), dtype=bool), lik, np.random.default_rng(4))
    sizes = out.sum(axis=1)
    # each size is ~ Binomial(N, 1/2) (conditioning on non-empty changes nothing visible); 6σ bounds
    assert np.all(np.abs(sizes - N / 2) < 6 * np.sqrt(N / 4))


# -- prediction (Fig. 3.2, Eq. 3.19, 3.26-3.31) ------------------------------------------------------

def test_prediction_sample_distribution_equals_exact_transition():
    frame = ebf.Frame("abcd")
    rng = np.random.default_rng(5)
    models = [random_mass(frame, rng, 3) for _ in frame]
    prior = random_mass(frame, rng, 4)
    K = 40_000
    X = samples_from_mass_function(prior, K, rng)
    proposal = predict_samples(X, FocalSetTransition.from_mass_functions(frame, models), rng)
    exact = predict_exact(prior, models)
    # X_{t-1} i.i.d. from the prior, so the proposals are i.i.d. from the exact prediction (Eq. 3.31)
    assert tv(proposal, exact) < tv_bound(15, K)


def test_prediction_with_theta_focal_sets_and_singletons():
    # the artificial model (3.45-3.46) exercises the "drew Θ" shortcut of Sect. 3.5
    frame = ebf.Frame("abcde")
    models = [ebf.MassFunction(frame, {x: 0.6, frame.full: 0.4}) for x in frame]
    prior = ebf.MassFunction(frame, {"ab": 0.5, "cde": 0.3, "e": 0.2})
    K = 40_000
    rng = np.random.default_rng(6)
    X = samples_from_mass_function(prior, K, rng)
    proposal = predict_samples(X, FocalSetTransition.from_mass_functions(frame, models), rng)
    exact = predict_exact(prior, models)
    assert len(exact) == 4 and tv(proposal, exact) < tv_bound(4, K)


def test_set_valued_transition_fast_path_equals_general_interface():
    frame = ebf.Frame("abcdef")

    def spread(X):  # x_i -> {x_{i-1}, x_i, x_{i+1}} clipped
        out = X.copy()
        out[:, 1:] |= X[:, :-1]
        out[:, :-1] |= X[:, 1:]
        return out

    models = [ebf.MassFunction.categorical(frame, frame.labels[max(i - 1, 0):i + 2], exact=False) for i in range(6)]
    rng = np.random.default_rng(7)
    X = rng.random((300, 6)) < 0.3
    X[:, 2] = True
    general = predict_samples(X, FocalSetTransition.from_mass_functions(frame, models), rng)
    assert np.array_equal(general, predict_samples(X, spread))


def test_focal_set_transition_validates():
    with pytest.raises(ebf.MassError, match="sum to 1"):
        FocalSetTransition(np.eye(2, dtype=bool), [[0], [1]], [[0.5], [1.0]])
    with pytest.raises(ebf.MassError, match="∅"):
        FocalSetTransition(np.array([[False, False], [True, True]]), [[0, 1], [1, 1]], [[0.5, 0.5], [1.0, 0.0]])
    with pytest.raises(ebf.EBFError, match="Generator"):
        predict_samples(np.ones((2, 2), bool), FocalSetTransition(np.eye(2, dtype=bool), [[0], [1]], [[1.0], [1.0]]), None)


# -- correction (Sect. 3.4.2, Eq. 3.21-3.22, 3.33-3.36) ----------------------------------------------

@pytest.mark.parametrize("method", ["multinomial", "systematic"])
def test_correction_sample_distribution_equals_exact_dempster(method):
    frame = ebf.Frame("abcd")
    rng = np.random.default_rng(8)
    proposal = random_mass(frame, rng, 6)
    lik = np.array([0.9, 0.6, 0.75, 0.5])
    K = 40_000
    X = samples_from_mass_function(proposal, K, rng)
    out = correct_samples(X, lik, rng, method=method)
    exact = correct_exact(proposal, lik)
    # weights pl[z](X̂) lie in [0.5, 1], so the self-normalized importance estimate has at most twice
    # the variance of i.i.d. sampling; resampling adds at most the i.i.d. term again: 2·sqrt(2)·bound
    assert tv(out, exact) < 2 * np.sqrt(2) * tv_bound(15, K)


def test_zero_weight_samples_are_dropped():
    frame = ebf.Frame("abc")
    X = np.array([[True, False, False], [False, True, True]] * 500)
    lik = [0.0, 0.5, 1.0]
    out = correct_samples(X, lik, np.random.default_rng(9))
    assert not out[:, 0].any()  # the sample {a} had weight 0
    exact = correct_exact(ebf.MassFunction(frame, {"a": 0.5, "bc": 0.5}), lik)
    assert tv(out, exact) < tv_bound(2, 1000)  # here only {c} and {b, c} remain, each ~ m[z, {b,c}]


def test_all_weights_zero_raises_or_reseeds_vacuous():
    X = np.array([[True, False, False, False]] * 200)
    lik = np.array([0.0, 0.3, 0.8, 0.0])
    with pytest.raises(ebf.TotalConflictError, match="vacuous"):
        correct_samples(X, lik, np.random.default_rng(10))
    out = correct_samples(X, lik, np.random.default_rng(10), on_total_conflict="vacuous")
    # re-seeded with Θ: the samples follow m[z] = m[z, Θ] (Eq. 3.9)
    exact = ebf.gbt(ebf.Frame("abcd"), lik)
    assert tv(out, exact) < 2 * np.sqrt(2) * tv_bound(len(exact), 200)
    with pytest.raises(ebf.TotalConflictError):
        correct_samples(X, np.zeros(4), np.random.default_rng(10), on_total_conflict="vacuous")


def test_resampling_schemes():
    rng = np.random.default_rng(11)
    w = np.array([0.1, 0.0, 0.5, 0.4])
    K = 1000
    sys_counts = np.bincount(resample(w, K, rng, "systematic"), minlength=4)
    assert np.all(np.abs(sys_counts - K * w) <= 1)  # low variance: ⌊Kw⌋ or ⌈Kw⌉
    K = 100_000
    counts = np.bincount(resample(w, K, rng, "multinomial"), minlength=4)
    assert counts[1] == 0
    assert np.all(np.abs(counts - K * w) <= 6 * np.sqrt(K * w * (1 - w)) + 1e-9)  # 6σ binomial bounds
    with pytest.raises(ebf.EBFError, match="unknown resampling"):
        resample(w, 3, rng, "stratified-ish")
    with pytest.raises(ebf.TotalConflictError):
        resample(np.zeros(3), 3, rng)


# -- the full filter converges to the exact one like 1/√K (Fig. 3.8 on |Θ| = 5) --------------------------

def test_full_filter_error_shrinks_like_inverse_sqrt_K():
    n = 5
    frame = ebf.Frame("abcde")
    models = [ebf.MassFunction(frame, {x: 0.6, frame.full: 0.4}) for x in frame]
    tr = FocalSetTransition.from_mass_functions(frame, models)
    obs_rng = np.random.default_rng(12)
    z = obs_rng.integers(n, size=6)
    liks = [np.where(np.arange(n) == zi, 1.0, 0.4) for zi in z]
    exact = ebf.MassFunction.vacuous(frame, exact=False)
    exacts = []
    for lik in liks:
        exact = correct_exact(predict_exact(exact, models), lik)
        exacts.append(exact)
    errors = {}
    for K in (250, 4000):
        rng = np.random.default_rng(13)
        errs = []
        for _ in range(8):
            X = vacuous_samples(K, n)
            for lik, ex in zip(liks, exacts):
                X = epf_update(X, tr, lik, rng)
            errs.append(sample_error(X, exacts[-1]))
        errors[K] = float(np.mean(errs))
    # i.i.d. sampling from m would give E‖m̂ − m‖² = (1 − Σ m²)/K; the sequential filter adds resampling
    # noise of the same order per step, so we allow 3 times the i.i.d. root-mean-square error
    iid = lambda K: np.sqrt((1 - float(np.sum(exacts[-1].masses.astype(float) ** 2))) / K)
    for K, e in errors.items():
        assert e < 3 * iid(K), (K, e, iid(K))
    # 16 times the samples: the error falls by about 4 (1/√K); accept a factor between 2.5 and 6.5
    ratio = errors[250] / errors[4000]
    assert 2.5 < ratio < 6.5, ratio


# -- estimators ----------------------------------------------------------------------------------------

def test_estimators_agree_with_the_empirical_mass_function():
    frame = ebf.Frame("abcde")
    rng = np.random.default_rng(14)
    m = random_mass(frame, rng, 7)
    X = samples_from_mass_function(m, 3000, rng)
    emp = empirical_mass_function(X, frame)
    for A in ["a", "ab", "bcd", "abcde", "ce"]:
        vec = ebf.masks_to_bool([frame.mask(A)], 5)[0]
        assert sample_mass(X, vec) == pytest.approx(float(emp[A]), abs=1e-12)
        assert sample_bel(X, vec) == pytest.approx(float(emp.bel(A)), abs=1e-12)
        assert sample_pl(X, vec) == pytest.approx(float(emp.pl(A)), abs=1e-12)
    contour = marginal_plausibility(X)
    assert np.allclose(contour, [float(emp.pl(x)) for x in frame])
    assert np.allclose(sample_pignistic(X), ebf.pignistic_vector(emp))
    dense = emp.to_dense() - m.to_float().to_dense()
    assert sample_error(X, m) == pytest.approx(float(np.sqrt(dense @ dense)), abs=1e-12)
    # weighted estimators
    w = rng.uniform(size=3000)
    emp_w = empirical_mass_function(X, frame, weights=w)
    assert sample_pl(X, [0, 2], weights=w) == pytest.approx(float(emp_w.pl("ac")), abs=1e-12)
    # the sampled masses converge: 6σ binomial bound for every focal set
    for A, v in m.items():
        assert abs(float(emp[A]) - v) < 6 * np.sqrt(v * (1 - v) / 3000)


def test_projection_is_marginalization():
    pf = ebf.product_frame("ab", "xyz")
    rng = np.random.default_rng(15)
    m = random_mass(pf, rng, 6)
    X = samples_from_mass_function(m, 2000, rng)
    emp = empirical_mass_function(X, pf)
    structured = X.reshape(2000, 2, 3)
    for axis in (0, 1):
        proj = project_samples(structured, axis)
        marg = ebf.marginalize(emp, axis)
        assert empirical_mass_function(proj, marg.frame).isclose(marg, atol=1e-12)
    assert project_samples(structured, (1, 0)).shape == (2000, 3, 2)


# -- the Bayesian SIR particle filter -----------------------------------------------------------------

def test_bayesian_particle_filter_one_step_matches_bayes_filter():
    rng = np.random.default_rng(16)
    n, K = 5, 40_000
    P = rng.uniform(size=(n, n))
    P /= P.sum(axis=1, keepdims=True)
    p0 = rng.dirichlet(np.ones(n))
    lik = np.array([0.9, 0.5, 0.7, 0.6, 0.8])
    x = rng.choice(n, size=K, p=p0)
    pred = bpf_predict(x, P, rng)
    exact_pred = bayes_predict(p0, P)
    assert 0.5 * np.abs(particle_distribution(pred, n) - exact_pred).sum() < tv_bound(n, K)
    post = bpf_correct(pred, lik, rng)
    exact_post = bayes_correct(exact_pred, lik)
    # weights in [0.5, 0.9]: importance factor <= 0.9/0.5, plus resampling (as for the EPF)
    assert 0.5 * np.abs(particle_distribution(post, n) - exact_post).sum() < 2 * np.sqrt(1.8) * tv_bound(n, K)
    with pytest.raises(ebf.TotalConflictError, match="deprivation"):
        bpf_correct(np.zeros(10, dtype=int), np.array([0.0, 1, 1, 1, 1]), rng)
    same = bpf_update(x, lambda s, r: s, np.ones(n), np.random.default_rng(0), method="systematic")
    assert np.array_equal(np.sort(same), np.sort(x))  # systematic resampling with equal weights keeps every particle


def test_compatible_sample_edge_cases():
    """No samples: empty results of the right shape; samples over an empty state: pl = 0, a clear error;
    an impossible observation for every sample: no posterior rows."""
    rng = np.random.default_rng(0)
    assert compatible_sample(np.zeros((0, 5), dtype=bool), np.full(5, 0.5), rng).shape == (0, 5)
    assert compatible_sample(np.zeros((0, 2, 3), dtype=bool), np.full((0, 6), 0.5), rng, which=np.zeros(0, int)).shape == (0, 2, 3)
    assert importance_log_weights(np.zeros((0, 5), dtype=bool), np.full(5, 0.5)).shape == (0,)
    with pytest.raises(ebf.TotalConflictError):
        compatible_sample(np.zeros((3, 0), dtype=bool), np.zeros(0), rng)
    assert compatible_sample(np.ones((3, 1), dtype=bool), [0.3], rng).all()  # a singleton is its own compatible set
    from ebf.inference import importance_sampling_posteriors
    comp, logw, obs = importance_sampling_posteriors(np.ones((4, 3), dtype=bool), np.zeros((2, 3)), rng)
    assert comp.shape == (0, 3) and logw.size == 0 and obs.size == 0
