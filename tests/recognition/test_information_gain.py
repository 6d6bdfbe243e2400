"""Expected information gain (Sect. 5.3.2, Eq. 5.5-5.18, Fig. 5.4): closed form, exact oracle, Monte Carlo."""

import numpy as np
import pytest

import ebf





def _belief(frame, rng, focal=5):
    masks = rng.choice(np.arange(1, 1 << frame.n), size=focal, replace=False)
    w = rng.random(focal)
    return ebf.MassFunction.from_arrays(frame, masks, w / w.sum())


def test_gbt_gain_equals_exact_gain_with_uniform_feature_prior():
    rng = np.random.default_rng(0)
    C, A, Z = 4, 5, 6
    pl = rng.random((C, A, Z))
    pl[1, 2, :3] = 0.0  # some impossible features
    pl[:, 3, 4] = 0.0   # a feature impossible under every class for action 3
    F = ebf.Frame("abcd")
    for logl in (np.zeros(C), np.log(rng.random(C)), np.log(rng.random(C) * 1e-3)):
        belief = ebf.gbt(F, np.exp(logl)) if logl.any() else ebf.MassFunction.vacuous(F, exact=False)
        exact = [ebf.recognition.expected_gain(belief, pl[:, u, :]) for u in range(A)]
        assert np.allclose(ebf.recognition.gbt_expected_gain(logl, pl), exact, atol=1e-12)
    # batched over beliefs
    many = np.log(rng.random((3, C)))
    assert np.allclose(ebf.recognition.gbt_expected_gain(many, pl)[1], ebf.recognition.gbt_expected_gain(many[1], pl), atol=1e-14)


def test_feature_plausibility_is_plausibility_of_the_disjunctive_feature_belief():
    """Eq. (5.16)-(5.18): Σ_X m(X) pl[X, u](z), with pl[X, u] from the disjunctive rule (2.62)."""
    rng = np.random.default_rng(1)
    F, Fz = ebf.Frame("abc"), ebf.Frame("wxyz")
    conds = [ebf.recognition.idm(Fz, rng.integers(0, 5, 4)) for _ in F]
    pl_u = np.array([[float(c.pl(z)) for z in Fz] for c in conds])
    belief = _belief(F, rng)
    got = ebf.recognition.feature_plausibility(belief, pl_u)
    models = dict(zip(F, conds))
    want = [sum(float(v) * float(ebf.set_conditional(models, A).pl(z)) for A, v in belief.items()) for z in Fz]
    assert np.allclose(got, want, atol=1e-13)


def test_bayesian_case_gain_is_mutual_information():
    """With a Bayesian belief and Bayesian conditionals the gain is the mutual information I(X; Z)."""
    rng = np.random.default_rng(2)
    F, Fz = ebf.Frame("abc"), ebf.Frame("wxyz")
    px = rng.dirichlet(np.ones(3))
    pzx = rng.dirichlet(np.ones(4), size=3)
    belief = ebf.MassFunction.bayesian(F, px)
    conds = [ebf.MassFunction.bayesian(Fz, p) for p in pzx]
    joint = px[:, None] * pzx
    pz = joint.sum(0)
    mi = float(np.sum(joint * np.log2(joint / (px[:, None] * pz[None, :]))))
    assert np.allclose(ebf.recognition.feature_distribution_exact(belief, conds), pz, atol=1e-14)
    assert abs(ebf.recognition.expected_gain(belief, pzx, conditionals=conds) - mi) < 1e-12
    assert abs(ebf.recognition.expected_gain(belief, pzx) - mi) < 1e-12  # uniform feature prior: same here


def test_exact_feature_distribution_differs_from_the_uniform_prior_approximation():
    """5.10-5.13 vs 5.14-5.18 on a non-Bayesian case: both are distributions, and they differ."""
    rng = np.random.default_rng(3)
    F, Fz = ebf.Frame("abc"), ebf.Frame("wxyz")
    conds = [ebf.recognition.idm(Fz, rng.integers(0, 4, 4)) for _ in F]
    pl_u = np.array([[float(c.pl(z)) for z in Fz] for c in conds])
    belief = _belief(F, rng)
    ex = ebf.recognition.feature_distribution_exact(belief, conds)
    ap = ebf.recognition.feature_distribution(belief, pl_u)
    assert abs(ex.sum() - 1) < 1e-12 and abs(ap.sum() - 1) < 1e-12 and np.all(ex >= 0)
    assert np.abs(ex - ap).max() > 1e-3
    g_ex = ebf.recognition.expected_gain(belief, pl_u, conditionals=conds)
    g_ap = ebf.recognition.expected_gain(belief, pl_u)
    assert np.isfinite(g_ex) and np.isfinite(g_ap)
    # any uncertainty measure can be plugged in
    g_gh = ebf.recognition.expected_gain(belief, pl_u, uncertainty=ebf.generalized_hartley)
    assert np.isfinite(g_gh) and abs(g_gh - g_ap) > 1e-6


def test_feature_distribution_sampled_converges():
    rng = np.random.default_rng(4)
    F = ebf.Frame("abcd")
    belief = _belief(F, rng, focal=7)
    pl_u = rng.random((4, 6))
    K = 20_000
    X = ebf.masks_to_bool(belief.masks, 4)
    per_set = 1 - np.prod(np.where(X[:, :, None], 1 - pl_u[None], 1.0), axis=1)  # (F, Z)
    mean = belief.masses @ per_set
    sd = np.sqrt(belief.masses @ (per_set - mean) ** 2)  # exact sd of one sampled pl[X, u](z)
    for quantize in (False, True):
        X = ebf.sample_focal_sets(belief, K, np.random.default_rng(5)) if not quantize else ebf.quantized_focal_sets(belief, K, np.random.default_rng(5))
        est = ebf.recognition.information_gain._set_plausibilities(X, pl_u).mean(axis=0)
        assert np.all(np.abs(est - mean) <= 5 * sd / np.sqrt(K) + 1e-12)
        p = ebf.recognition.feature_distribution_sampled(belief, pl_u, K, np.random.default_rng(5), quantize=quantize)
        assert np.allclose(p, est / est.sum())


def test_monte_carlo_gain_converges_to_exact_gain():
    """Fig. 5.4 against Eq. (5.5), (5.9), (5.14)-(5.18): replicate mean within 5 standard errors.

    The estimator is a smooth function of sample means, hence asymptotically normal around the
    exact gain with bias O(1/K); the allowance |Θ|/K bits covers the bias of plug-in entropies.
    """
    rng = np.random.default_rng(6)
    F = ebf.Frame("abcd")
    belief = _belief(F, rng, focal=6)
    pl_u = rng.random((4, 5)) * 0.9 + 0.05
    exact = ebf.recognition.expected_gain(belief, pl_u)
    K, M = 4000, 16
    reps = np.array([ebf.recognition.expected_gain_sampled(belief, pl_u, K, np.random.default_rng(100 + r)) for r in range(M)])
    se = reps.std(ddof=1) / np.sqrt(M)
    assert se < 0.01  # the test has teeth
    assert abs(reps.mean() - exact) <= 5 * se + 4 / K
    # with a pluggable U (here the generalized Hartley measure) the same holds
    ex_gh = ebf.recognition.expected_gain(belief, pl_u, uncertainty=ebf.generalized_hartley)
    reps = np.array([ebf.recognition.expected_gain_sampled(belief, pl_u, K, np.random.default_rng(200 + r),
                                                uncertainty=ebf.generalized_hartley) for r in range(M)])
    se = reps.std(ddof=1) / np.sqrt(M)
    assert abs(reps.mean() - ex_gh) <= 5 * se + 4 / K


def test_monte_carlo_gain_in_batches_of_features(monkeypatch):
    """Fig. 5.4 with the features split over several vectorised calls (one or two features per
    call, some impossible) converges like the single-call path: within 5 standard errors."""
    rng = np.random.default_rng(7)
    F = ebf.Frame("abcd")
    belief = _belief(F, rng, focal=6)
    pl_u = rng.random((4, 5)) * 0.9 + 0.05
    pl_u[:, 4] = 0.0  # impossible under every class: P(z) = 0, skipped
    pl_u[0, 2] = 1.0  # certain for class a: weight 1 for every sample containing a
    exact = ebf.recognition.expected_gain(belief, pl_u)
    K, M = 4000, 12
    for per_call in (1, 2):
        monkeypatch.setattr(ebf.recognition.information_gain, "_CHUNK_ELEMENTS", per_call * K * F.n)
        reps = np.array([ebf.recognition.expected_gain_sampled(belief, pl_u, K, np.random.default_rng(300 + r)) for r in range(M)])
        se = reps.std(ddof=1) / np.sqrt(M)
        assert 0 < se < 0.01
        assert abs(reps.mean() - exact) <= 5 * se + 4 / K


def test_monte_carlo_gain_fast_pignistic_path_equals_the_mass_function_path():
    """With U = H_BetP, the default path reads BetP off the index pairs of the compatible samples; passing
    U explicitly builds every posterior mass function (line 16 of Fig. 5.3). Same seed, same draws:
    the two gains agree to rounding."""
    rng = np.random.default_rng(10)
    F = ebf.Frame("abcdef")
    belief = _belief(F, rng, focal=12)
    pl_u = rng.random((6, 7)) * (rng.random((6, 7)) < 0.8)
    pl_u[:, 0] = 0.3
    for seed in range(3):
        fast = ebf.recognition.expected_gain_sampled(belief, pl_u, 500, np.random.default_rng(seed))
        slow = ebf.recognition.expected_gain_sampled(belief, pl_u, 500, np.random.default_rng(seed), uncertainty=ebf.pignistic_entropy)
        assert abs(fast - slow) < 1e-9, seed


def test_choose_action_never_repeats():
    g = np.array([0.1, 0.5, 0.5, 0.2])
    assert ebf.recognition.choose_action(g) == 1
    assert ebf.recognition.choose_action(g, [1]) == 2
    assert ebf.recognition.choose_action(g, [1, 2]) == 3
    with pytest.raises(ebf.EBFError, match="every action"):
        ebf.recognition.choose_action(g, [0, 1, 2, 3])
