"""The evidential particle filter (Sect. 3.4-3.5) against the exact evidential filter (Sect. 3.3).

Tolerances: see tests/sample_oracles.py. Seeds are fixed, so every test is deterministic.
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


def test_prediction_sample_distribution_equals_exact_transition():
    frame = ebf.Frame("abcd")
    rng = np.random.default_rng(5)
    models = [random_mass(frame, rng, 3) for _ in frame]
    prior = random_mass(frame, rng, 4)
    K = 40_000
    X = sample_focal_sets(prior, K, rng)
    proposal = epf_predict(X, FocalSetTransition.from_mass_functions(frame, models), rng)
    exact = exact_predict(prior, models)
    # X_{t-1} i.i.d. from the prior, so the proposals are i.i.d. from the exact prediction (Eq. 3.31)
    assert tv(proposal, exact) < tv_bound(15, K)


def test_prediction_with_theta_focal_sets_and_singletons():
    # the artificial model (3.45-3.46) exercises the "drew Θ" shortcut of Sect. 3.5
    frame = ebf.Frame("abcde")
    models = [ebf.MassFunction(frame, {x: 0.6, frame.full: 0.4}) for x in frame]
    prior = ebf.MassFunction(frame, {"ab": 0.5, "cde": 0.3, "e": 0.2})
    K = 40_000
    rng = np.random.default_rng(6)
    X = sample_focal_sets(prior, K, rng)
    proposal = epf_predict(X, FocalSetTransition.from_mass_functions(frame, models), rng)
    exact = exact_predict(prior, models)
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
    general = epf_predict(X, FocalSetTransition.from_mass_functions(frame, models), rng)
    assert np.array_equal(general, epf_predict(X, spread))


def test_focal_set_transition_validates():
    with pytest.raises(ebf.MassError, match="sum to 1"):
        FocalSetTransition(np.eye(2, dtype=bool), [[0], [1]], [[0.5], [1.0]])
    with pytest.raises(ebf.MassError, match="∅"):
        FocalSetTransition(np.array([[False, False], [True, True]]), [[0, 1], [1, 1]], [[0.5, 0.5], [1.0, 0.0]])
    with pytest.raises(ebf.EBFError, match="Generator"):
        epf_predict(np.ones((2, 2), bool), FocalSetTransition(np.eye(2, dtype=bool), [[0], [1]], [[1.0], [1.0]]), None)


@pytest.mark.parametrize("method", ["multinomial", "systematic"])
def test_correction_sample_distribution_equals_exact_dempster(method):
    frame = ebf.Frame("abcd")
    rng = np.random.default_rng(8)
    proposal = random_mass(frame, rng, 6)
    lik = np.array([0.9, 0.6, 0.75, 0.5])
    K = 40_000
    X = sample_focal_sets(proposal, K, rng)
    out = epf_correct(X, lik, rng, method=method)
    exact = exact_correct(proposal, lik)
    # weights pl[z](X̂) lie in [0.5, 1], so the self-normalized importance estimate has at most twice
    # the variance of i.i.d. sampling; resampling adds at most the i.i.d. term again: 2·sqrt(2)·bound
    assert tv(out, exact) < 2 * np.sqrt(2) * tv_bound(15, K)


def test_zero_weight_samples_are_dropped():
    frame = ebf.Frame("abc")
    X = np.array([[True, False, False], [False, True, True]] * 500)
    lik = [0.0, 0.5, 1.0]
    out = epf_correct(X, lik, np.random.default_rng(9))
    assert not out[:, 0].any()  # the sample {a} had weight 0
    exact = exact_correct(ebf.MassFunction(frame, {"a": 0.5, "bc": 0.5}), lik)
    assert tv(out, exact) < tv_bound(2, 1000)  # here only {c} and {b, c} remain, each ~ m[z, {b,c}]


def test_all_weights_zero_raises_or_reseeds_vacuous():
    X = np.array([[True, False, False, False]] * 200)
    lik = np.array([0.0, 0.3, 0.8, 0.0])
    with pytest.raises(ebf.TotalConflictError, match="vacuous"):
        epf_correct(X, lik, np.random.default_rng(10))
    out = epf_correct(X, lik, np.random.default_rng(10), on_total_conflict="vacuous")
    # re-seeded with Θ: the samples follow m[z] = m[z, Θ] (Eq. 3.9)
    exact = ebf.gbt(ebf.Frame("abcd"), lik)
    assert tv(out, exact) < 2 * np.sqrt(2) * tv_bound(len(exact), 200)
    with pytest.raises(ebf.TotalConflictError):
        epf_correct(X, np.zeros(4), np.random.default_rng(10), on_total_conflict="vacuous")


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
        exact = exact_correct(exact_predict(exact, models), lik)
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
