"""Evidential inference for recognition (Sect. 5.3.1): exact update, the GBT closed forms, Fig. 5.3."""

from fractions import Fraction as Fr

import numpy as np
import pytest

import ebf



def _random_belief(frame, rng, focal=6):
    masks = rng.choice(np.arange(1, 1 << frame.n), size=focal, replace=False)
    w = rng.random(focal)
    return ebf.MassFunction.from_arrays(frame, masks, w / w.sum())


@pytest.mark.parametrize("L", [
    [0.3, 0.9, 0.05, 0.5, 0.7],
    [1.0, 0.3, 0.0, 0.5, 1.0],      # certain and impossible elements
    [1e-4, 3e-5, 2e-4, 1e-6, 5e-5],  # the tiny-likelihood regime of many features
    [0.2, 0.2, 0.2, 0.2, 0.2],
])
def test_gbt_pignistic_closed_form_matches_the_mass_function(L):
    F = ebf.Frame("abcde")
    L = np.array(L)
    m = ebf.gbt(F, L)
    with np.errstate(divide="ignore"):
        a = np.log(L)
    assert np.allclose(ebf.recognition.gbt_pignistic(a), ebf.pignistic_vector(m).astype(float), atol=1e-13, rtol=1e-11)
    assert abs(ebf.recognition.gbt_pignistic_entropy(a) - ebf.pignistic_entropy(m)) < 1e-11
    assert abs(np.exp(ebf.recognition.gbt_log_normalizer(a)) - (1 - np.prod(1 - L))) < 1e-15
    # argmax BetP = argmax L
    assert ebf.recognition.gbt_decision(a) == np.argmax(ebf.pignistic_vector(m).astype(float))


def test_gbt_closed_forms_batched_and_underflow_free():
    rng = np.random.default_rng(0)
    a = np.log(rng.random((3, 4, 7)))
    p = ebf.recognition.gbt_pignistic(a)
    for idx in np.ndindex(3, 4):
        assert np.allclose(p[idx], ebf.pignistic_vector(ebf.gbt(ebf.Frame(range(7)), np.exp(a[idx]))).astype(float), atol=1e-13)
    # 50 features of likelihood ~1e-20 each: L ~ 1e-1000 underflows, the log form does not; the GBT
    # becomes Bayesian with P ∝ L (every non-singleton mass is a product of two tiny numbers)
    big = np.array([-2300.0, -2301.0, -2305.0])
    soft = np.exp(big - big.max()) / np.exp(big - big.max()).sum()
    assert np.allclose(ebf.recognition.gbt_pignistic(big), soft, atol=1e-12)
    with pytest.raises(ebf.TotalConflictError):
        ebf.recognition.gbt_pignistic(np.full(3, -np.inf))
    with pytest.raises(ebf.LikelihoodError):
        ebf.recognition.gbt_pignistic(np.array([0.5, -1.0]))  # log-likelihoods must be <= 0


def test_recursive_update_is_gbt_of_product_exactly():
    """Eq. (5.2) from a vacuous prior t times = GBT of the product of likelihoods (Eq. 2.77-2.78)."""
    F = ebf.Frame("abc")
    liks = [[Fr(1, 2), Fr(1, 3), Fr(3, 4)], [Fr(1, 5), Fr(1), Fr(2, 3)], [Fr(7, 8), Fr(1, 4), Fr(1, 2)]]
    m = ebf.MassFunction.vacuous(F)
    for l in liks:
        m = ebf.recognition.update_exact(m, l)
    prod = [liks[0][i] * liks[1][i] * liks[2][i] for i in range(3)]
    assert m == ebf.gbt(F, prod)
    # and with a prior: m[e0] ⊕ GBT, by the definitional rule
    prior = ebf.MassFunction(F, {"a": Fr(1, 4), "bc": Fr(1, 2), "abc": Fr(1, 4)})
    assert ebf.recognition.update_exact(prior, liks[0]) == ebf.dempster_by_masses(prior, ebf.gbt(F, liks[0]))


def test_quantized_focal_sets_counts_are_floor_or_ceil():
    F = ebf.Frame("abcd")
    m = _random_belief(F, np.random.default_rng(1), focal=7)
    K = 1000
    masks = ebf.quantized_focal_sets(m, K, np.random.default_rng(2), as_masks=True)
    for A, mass in zip(m.masks, m.masses):
        c = int((masks == A).sum())
        assert np.floor(K * mass) <= c <= np.ceil(K * mass)


def _is_sigma(prior, lik, K):
    """Delta-method standard deviation of each mass of the Fig. 5.3 estimator, computed exactly.

    m̂(C) = Σ w_k 1[X̃_k = C] / Σ w_k with X ~ prior, w = pl[z](X), X̃ ~ m[z, X]; for i.i.d. draws
    Var m̂(C) ≈ E[w² (1[X̃ = C] − m(C))²] / (K E[w]²).
    """
    F = prior.frame
    exact = ebf.recognition.update_exact(prior.to_float(), lik).to_dict()
    keys = sorted(set(exact) | set(range(1, 1 << F.n)))
    num = dict.fromkeys(keys, 0.0)
    Ew = 0.0
    for X, mx in prior.to_dict().items():
        sub = ebf.gbt(F, [l if X >> i & 1 else 0.0 for i, l in enumerate(lik)], normalize=False)
        w = 1 - sub[frozenset()] if frozenset() in sub else 1.0
        comp = {A: v / w for A, v in sub.to_dict().items() if A}
        Ew += float(mx) * w
        for C in keys:
            mc = exact.get(C, 0.0)
            num[C] += float(mx) * w * w * sum(v * ((A == C) - mc) ** 2 for A, v in comp.items())
            num[C] += float(mx) * w * w * (1 - sum(comp.values())) * mc ** 2
    return exact, {C: np.sqrt(num[C] / (K * Ew * Ew)) for C in keys}


@pytest.mark.parametrize("quantize", [True, False])
def test_importance_sampling_combination_converges_to_exact(quantize):
    F = ebf.Frame("abcd")
    rng = np.random.default_rng(3)
    prior = _random_belief(F, rng, focal=6)
    lik = np.array([0.8, 0.1, 0.45, 0.02])
    K = 40_000
    exact, sigma = _is_sigma(prior, lik, K)
    approx = ebf.recognition.update_sampled(prior, lik, K, np.random.default_rng(4), quantize=quantize).to_dict()
    assert abs(sum(approx.values()) - 1) < 1e-12
    for C in sigma:
        assert abs(approx.get(C, 0.0) - exact.get(C, 0.0)) <= 5 * sigma[C] + 1e-12, C
    # focal sets of the sample are focal sets of the exact answer
    assert set(approx) <= set(exact)


def test_importance_sampling_posteriors_each_observation_converges_to_exact():
    """Several observations on one set of prior samples (the inner loop of Fig. 5.4): each observation's
    rows are Fig. 5.3 for that observation, within 5 delta-method standard deviations of the exact update."""
    F = ebf.Frame("abcd")
    prior = _random_belief(F, np.random.default_rng(3), focal=6)
    liks = np.array([[0.8, 0.1, 0.45, 0.02], [0.05, 0.9, 0.3, 0.6], [0.0, 0.0, 1.0, 0.2], [0.0, 0.0, 0.0, 0.0]])
    K = 40_000
    X = ebf.quantized_focal_sets(prior, K, np.random.default_rng(4))
    comp, logw, obs = ebf.recognition.importance_sampling_posteriors(X, liks, np.random.default_rng(5))
    assert np.all(np.diff(obs) >= 0) and np.all(np.isfinite(logw))
    assert not np.any(obs == 3)  # impossible under every sample: no rows
    for f in range(3):
        rows = obs == f
        # the log weights are those of Fig. 5.3 line 4 for the samples of positive weight
        ref = ebf.importance_log_weights(X, liks[f])
        assert np.allclose(np.sort(logw[rows]), np.sort(ref[np.isfinite(ref)]), atol=1e-12)
        approx = ebf.empirical_mass_function(comp[rows], F, np.exp(logw[rows])).to_dict()
        exact, sigma = _is_sigma(prior, liks[f], K)
        for C in sigma:
            assert abs(approx.get(C, 0.0) - exact.get(C, 0.0)) <= 5 * sigma[C] + 1e-12, (f, C)
        assert set(approx) <= set(exact)
    with pytest.raises(ebf.LikelihoodError, match="shape"):
        ebf.recognition.importance_sampling_posteriors(X, liks[0], np.random.default_rng(0))
    with pytest.raises(ebf.LikelihoodError, match=r"\[0, 1\]"):
        ebf.recognition.importance_sampling_posteriors(X, liks * 2, np.random.default_rng(0))
    with pytest.raises(ebf.EBFError, match="Generator"):
        ebf.recognition.importance_sampling_posteriors(X, liks, 0)


def test_importance_sampling_posteriors_index_pairs_are_the_dense_draws():
    """``dense=False`` gives the true entries of the very array ``dense=True`` draws with the same seed,
    also with observations impossible under some samples (rows dropped) and samples of many sizes."""
    rng = np.random.default_rng(8)
    X = rng.random((300, 12)) < rng.uniform(0.05, 0.9, size=(300, 1))  # sizes from 1 to 12 (all buckets)
    X[np.arange(300), rng.integers(0, 12, 300)] = True
    X[150:] = X[rng.integers(0, 150, 150)]  # duplicates
    L = rng.random((5, 12)) * (rng.random((5, 12)) < 0.7)
    L[4] = 0.0
    L[4, 3] = 0.5  # possible only under the samples containing element 3
    comp, logw, obs = ebf.recognition.importance_sampling_posteriors(X, L, np.random.default_rng(9))
    (row, x), logw2, obs2 = ebf.recognition.importance_sampling_posteriors(X, L, np.random.default_rng(9), dense=False)
    assert np.array_equal(logw, logw2) and np.array_equal(obs, obs2)
    assert (obs == 4).sum() == X[:, 3].sum()
    pairs = np.zeros_like(comp)
    pairs[row, x] = True
    assert np.array_equal(pairs, comp) and row.size == comp.sum()


def test_importance_sampling_errors():
    F = ebf.Frame("abc")
    prior = ebf.MassFunction(F, {"a": 0.5, "b": 0.5})
    with pytest.raises(ebf.TotalConflictError):
        ebf.recognition.update_sampled(prior, [0.0, 0.0, 1.0], 100, np.random.default_rng(0))
    with pytest.raises(ebf.EBFError, match="Generator"):
        ebf.recognition.update_sampled(prior, [0.5, 0.5, 0.5], 100, 0)
    with pytest.raises(ebf.LikelihoodError):
        ebf.recognition.update_sampled(prior, [0.5, 1.5, 0.5], 100, np.random.default_rng(0))


def test_closed_form_pignistic_bounded_memory_and_a_stated_limit():
    """Issue 11: gbt_log_pignistic needed O(|Θ|²) memory (killed at 100 000); now blocks, and refuses beyond the limit."""
    import tracemalloc

    n = 3000
    a = np.log(np.random.default_rng(0).uniform(0.01, 1, n))
    tracemalloc.start()
    p = ebf.recognition.gbt_pignistic(a)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < 200e6  # was n·n/2·8 bytes twice (~72 MB) per array; blocks of 2^22 terms now
    assert p.sum() == pytest.approx(1) and np.all(np.diff(p[np.argsort(a)]) >= -1e-15)  # BetP ordered like L
    with pytest.raises(ebf.FrameTooLargeError, match=str(ebf.recognition.MAX_CLOSED_FORM_ELEMENTS)):
        ebf.recognition.gbt_pignistic(np.zeros(ebf.recognition.MAX_CLOSED_FORM_ELEMENTS + 1))


def test_blocked_quadrature_equals_the_unblocked_one(monkeypatch):
    from ebf.recognition import inference as I

    a = np.log(np.random.default_rng(1).uniform(0.001, 1, (3, 41)))
    whole = I.gbt_log_pignistic(a)
    monkeypatch.setattr(I, "_BLOCK", 50)  # one node per block
    assert np.allclose(I.gbt_log_pignistic(a), whole, atol=1e-13)


def test_closed_form_pignistic_where_the_node_products_underflow():
    """Large |Θ| with L near 1: Π(1 − L(1 − t)) ≈ t^|Θ| underflows at small nodes (the log-space branch)."""
    n = 900
    a = np.full(n, np.log(0.999))
    p = ebf.recognition.gbt_pignistic(a)
    assert np.allclose(p, 1 / n, rtol=1e-12)  # equal likelihoods: uniform BetP
    b = a.copy()
    b[0] = np.log(0.5)
    q = ebf.recognition.gbt_pignistic(b)
    assert q.sum() == pytest.approx(1) and q[0] < q[1] and np.allclose(q[1:], q[1])
