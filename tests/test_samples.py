"""Weighted focal-set samples (ebf.samples, Sect. 3.4 and 5.3) against exact mass functions.

Tolerances: see tests/sample_oracles.py.
Seeds are fixed, so every test is deterministic.
"""

from collections import Counter
from fractions import Fraction as Fr

import numpy as np
import pytest

import ebf
from ebf.filtering.exact import exact_correct, exact_predict
from ebf.filtering.particle import FocalSetTransition, epf_correct, epf_predict, epf_update
from ebf.samples import (
    compatible_sample,
    empirical_mass_function,
    importance_log_weights,
    marginal_plausibility,
    project_samples,
    resample,
    sample_bel,
    sample_error,
    sample_mass,
    sample_pignistic,
    sample_pl,
    sample_focal_sets,
    vacuous_samples,
)
from ebf.filtering.bayes_particle import bpf_correct, bpf_predict, bpf_update, particle_distribution
from ebf.filtering.exact import bayes_correct, bayes_predict


from sample_oracles import random_mass, tv, tv_bound  # noqa: E402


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
    from ebf.samples import unique_rows
    r = np.random.default_rng(13)
    for N in (1, 7, 8, 9, 300):
        base = r.random((5, N)) < 0.5
        X = base[r.integers(0, 5, 200)]
        first, inverse = unique_rows(X)
        seen = {}
        for k, row in enumerate(map(bytes, X)):
            seen.setdefault(row, k)
        assert sorted(first.tolist()) == sorted(seen.values())  # the first occurrence of every distinct row
        assert np.array_equal(X[first[inverse]], X)  # the map row -> distinct row
    first, inverse = unique_rows(np.zeros((0, 4), dtype=bool))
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
    out = epf_correct(X, lik.reshape(4, 100, 100), rng)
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
    with pytest.raises(ebf.OptionError, match="unknown method"):
        resample(w, 3, rng, "stratified-ish")
    with pytest.raises(ebf.TotalConflictError):
        resample(np.zeros(3), 3, rng)


def test_estimators_agree_with_the_empirical_mass_function():
    frame = ebf.Frame("abcde")
    rng = np.random.default_rng(14)
    m = random_mass(frame, rng, 7)
    X = sample_focal_sets(m, 3000, rng)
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
    X = sample_focal_sets(m, 2000, rng)
    emp = empirical_mass_function(X, pf)
    structured = X.reshape(2000, 2, 3)
    for axis in (0, 1):
        proj = project_samples(structured, axis)
        marg = ebf.marginalize(emp, axis)
        assert empirical_mass_function(proj, marg.frame).isclose(marg, atol=1e-12)
    assert project_samples(structured, (1, 0)).shape == (2000, 3, 2)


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
    from ebf.recognition.inference import importance_sampling_posteriors
    comp, logw, obs = importance_sampling_posteriors(np.ones((4, 3), dtype=bool), np.zeros((2, 3)), rng)
    assert comp.shape == (0, 3) and logw.size == 0 and obs.size == 0


# --------------------------------------------------------------------------------------------
# compatible samples: chi-square goodness of fit against an independent brute-force law (Eq. 3.23)
# --------------------------------------------------------------------------------------------
#
# The law m[z, X̂](X̃) = η Π_{x∈X̃} l(x) Π_{x∈X̂\X̃} (1 − l(x)), η⁻¹ = 1 − Π_{x∈X̂} (1 − l(x)), is
# computed here by enumerating every ∅ ≠ X̃ ⊆ X̂ in exact Fraction arithmetic (the float likelihoods
# converted exactly), sharing no code with ebf. The draws are binned by the set they produce and
# compared with Pearson's chi-square test (scipy.stats.chisquare), with fixed seeds. Threshold: the
# test fails if p < 1e-6. Under the right law that happens with probability 1e-6 per test, so a
# fixed seed that passes is not luck that a reseed would likely break; a wrong law at these sample
# sizes gives p far below it (checked by test_chi_square_has_power: the transposed product range of
# the converted thesis text gives p < 1e-100). Bins with an expected count below 5 are pooled.

P_MIN_CHI2 = 1e-6


def brute_force_law(Xhat_members, lik):
    """{frozenset X̃: probability} over every ∅ ≠ X̃ ⊆ X̂ (Eq. 3.23), exact Fractions, by enumeration."""
    from itertools import combinations
    members = list(Xhat_members)
    L = {x: Fr(float(lik[x])) for x in members}
    law = {}
    for r in range(1, len(members) + 1):
        for sub in combinations(members, r):
            p = Fr(1)
            for x in members:
                p *= L[x] if x in sub else 1 - L[x]
            law[frozenset(sub)] = p
    total = sum(law.values())  # = 1 − Π (1 − l) = η⁻¹
    empty = Fr(1)
    for x in members:
        empty *= 1 - L[x]
    assert total == 1 - empty
    return {A: p / total for A, p in law.items()}


def wrong_law(Xhat_members, lik):
    """The law with the second product over X̃ instead of X̂ \\ X̃ (the converted text's typo): for power."""
    from itertools import combinations
    members = list(Xhat_members)
    law = {}
    for r in range(1, len(members) + 1):
        for sub in combinations(members, r):
            p = Fr(1)
            for x in sub:
                p *= Fr(float(lik[x])) * (1 - Fr(float(lik[x])))
            law[frozenset(sub)] = p
    total = sum(law.values())
    return {A: p / total for A, p in law.items()}


def chi_square_p(draws, law):
    """p-value of Pearson's test of the rows of ``draws`` (bool (K, N)) against ``law``; bins < 5 pooled."""
    from scipy.stats import chisquare
    K = draws.shape[0]
    law = {A: p for A, p in law.items() if p > 0}
    counts = Counter(frozenset(np.flatnonzero(row).tolist()) for row in draws)
    assert set(counts) <= set(law), "a draw outside the support of Eq. 3.23 (∅, not a subset of X̂, or probability 0)"
    sets = sorted(law, key=lambda A: (len(A), sorted(A)))
    expected = np.array([float(law[A]) * K for A in sets])
    observed = np.array([counts.get(A, 0) for A in sets], dtype=float)
    small = expected < 5
    if small.any():
        expected = np.append(expected[~small], expected[small].sum())
        observed = np.append(observed[~small], observed[small].sum())
    expected *= observed.sum() / expected.sum()  # the pooled float sums differ from K by rounding only
    return float(chisquare(observed, expected).pvalue)


CHI2_CASES = [  # (N, members of X̂, likelihoods on all N elements)
    (5, (0, 1, 3, 4), [0.9, 0.2, 0.5, 0.05, 0.6]),
    (6, (0, 1, 2, 3, 4, 5), [0.3, 0.7, 0.1, 0.5, 0.9, 0.2]),  # X̂ = Θ, every bin populated
    (5, (0, 1, 3, 4), [2e-3, 1e-3, 0.5, 4e-3, 1e-3]),  # tiny likelihoods: without η almost always ∅
    (40, (3, 17, 22, 39), [0.35] * 40),  # sparse samples on a larger state: the gathered Bernoulli branch
    (5, (0, 2, 4), [1.0, 0.5, 0.4, 0.5, 0.7]),  # l = 1: that element is always in X̃
]


def _rows(N, members, K):
    X = np.zeros((K, N), dtype=bool)
    X[:, list(members)] = True
    return X


@pytest.mark.parametrize("case", range(len(CHI2_CASES)))
def test_compatible_sample_chi_square_one_vector(case):
    """One likelihood vector for all samples (the filter's calling form)."""
    N, members, lik = CHI2_CASES[case]
    K = 50_000
    draws = compatible_sample(_rows(N, members, K), np.array(lik), np.random.default_rng(100 + case))
    p = chi_square_p(draws, brute_force_law(members, lik))
    assert p > P_MIN_CHI2, p


@pytest.mark.parametrize("form", ["rows", "which"])
def test_compatible_sample_chi_square_per_sample_and_which(form):
    """Per-sample likelihood rows, and rows picked by ``which``: all CHI2_CASES of one state size in
    one call, rows interleaved; each group follows its own law."""
    cases = [c for c in CHI2_CASES if c[0] == 5]
    Kg = 30_000
    N = 5
    group = np.arange(len(cases) * Kg) % len(cases)
    X = np.concatenate([_rows(N, m, 1) for _, m, _ in cases])[group]
    L = np.array([l for _, _, l in cases], dtype=float)
    rng = np.random.default_rng(7)
    draws = compatible_sample(X, L[group], rng) if form == "rows" else compatible_sample(X, L, rng, which=group)
    for g, (_, members, lik) in enumerate(cases):
        p = chi_square_p(draws[group == g], brute_force_law(members, lik))
        assert p > P_MIN_CHI2, (g, p)


def test_compatible_sample_chi_square_structured_state_and_mixed_sets():
    """Different X̂ in one call on a structured (2, 3) state with one shared likelihood array."""
    lik = np.array([[0.6, 0.1, 0.45], [0.8, 0.3, 0.05]])
    flat_lik = lik.ravel()
    sets = [(0, 1, 2), (1, 4, 5), (0, 2, 3, 5)]
    Kg = 30_000
    group = np.arange(len(sets) * Kg) % len(sets)
    X = np.concatenate([_rows(6, s, 1) for s in sets])[group].reshape(-1, 2, 3)
    draws = compatible_sample(X, lik, np.random.default_rng(8)).reshape(-1, 6)
    for g, members in enumerate(sets):
        p = chi_square_p(draws[group == g], brute_force_law(members, flat_lik))
        assert p > P_MIN_CHI2, (members, p)


def test_chi_square_has_power():
    """The test distinguishes the right law from the transposed product range at these sizes."""
    N, members, lik = CHI2_CASES[0]
    draws = compatible_sample(_rows(N, members, 50_000), np.array(lik), np.random.default_rng(100))
    assert chi_square_p(draws, wrong_law(members, lik)) < 1e-100
    assert brute_force_law(members, lik) != wrong_law(members, lik)
