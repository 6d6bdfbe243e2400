"""Exact evidential filtering (Sect. 3.3) and its reduction to the Bayesian filter (Sect. 3.3.3)."""

from fractions import Fraction as Fr

import numpy as np
import pytest
import scipy.sparse as sp

import ebf
from ebf.filtering.exact import (
    bayes_correct,
    bayes_predict,
    bayes_filter,
    exact_correct_by_dempster,
    exact_correct,
    exact_update,
    exact_filter,
    exact_predict_by_f_total,
    exact_predict,
)


def random_mass(frame, rng, n_focal, exact=True):
    masks = rng.integers(1, 1 << frame.n, size=n_focal)
    weights = rng.integers(1, 10, size=n_focal)
    if exact:
        total = int(weights.sum())
        values = np.array([Fr(int(w), total) for w in weights], dtype=object)
    else:
        values = weights / weights.sum()
    return ebf.MassFunction.from_arrays(frame, masks, values)


def random_models(frame, rng, exact=True, n_focal=3):
    return [random_mass(frame, rng, n_focal, exact) for _ in range(frame.n)]


def random_likelihoods(n, rng, exact=True):
    if exact:
        return [Fr(int(a), 7) for a in rng.integers(0, 8, size=n)]
    return rng.uniform(0, 1, size=n)


@pytest.mark.parametrize("seed", range(6))
def test_prediction_product_form_equals_f_total_exactly(seed):
    rng = np.random.default_rng(seed)
    frame = ebf.Frame("abcde"[: 3 + seed % 3])
    prior = random_mass(frame, rng, 5)
    models = random_models(frame, rng)
    fast, oracle = exact_predict(prior, models), exact_predict_by_f_total(prior, models)
    assert fast.exact and fast == oracle
    # no normalization needed (Eq. 3.5: the constants of Eq. 3.2 are 1): the f-total sum is already 1
    assert sum(oracle.masses, Fr(0)) == 1


@pytest.mark.parametrize("seed", range(6))
def test_correction_commonality_form_equals_dempster_exactly(seed):
    rng = np.random.default_rng(100 + seed)
    frame = ebf.Frame("abcde"[: 3 + seed % 3])
    proposal = random_mass(frame, rng, 6)
    lik = random_likelihoods(frame.n, rng)
    lik[0] = Fr(1)  # keep the observation possible
    # mix in Θ so that the observation is never flatly contradicted
    proposal = ebf.MassFunction.from_arrays(
        frame, np.append(proposal.masks, frame.full), np.append(proposal.masses / 2, Fr(1, 2)))
    assert exact_correct(proposal, lik) == exact_correct_by_dempster(proposal, lik)


def test_float_update_matches_oracles():
    rng = np.random.default_rng(7)
    frame = ebf.Frame("abcdef")
    prior = random_mass(frame, rng, 20, exact=False)
    models = random_models(frame, rng, exact=False, n_focal=4)
    lik = rng.uniform(0.05, 1, frame.n)
    fast = exact_update(prior, models, lik)
    oracle = exact_correct_by_dempster(exact_predict_by_f_total(prior, models), lik)
    assert fast.isclose(oracle, atol=1e-12)


def test_mapping_sequence_and_focal_set_transition_agree():
    frame = ebf.Frame("abcd")
    models = {x: ebf.MassFunction(frame, {x: Fr(3, 5), "abcd": Fr(2, 5)}) for x in "abcd"}
    prior = ebf.MassFunction(frame, {"ab": Fr(1, 2), "c": Fr(1, 4), "abcd": Fr(1, 4)})
    a = exact_predict(prior, models)
    b = exact_predict(prior, [models[x] for x in "abcd"])
    c = exact_predict(prior, ebf.filtering.FocalSetTransition.from_mass_functions(frame, models))
    assert a == b and a.isclose(c.to_exact() if not c.exact else c, atol=1e-15)
    # the artificial model (Eq. 3.45-3.46): {a,b} -> {a,b} w.p. 0.6^2, else Θ
    assert a["ab"] == Fr(1, 2) * Fr(9, 25) and a["c"] == Fr(1, 4) * Fr(3, 5)


def test_set_valued_transition_is_image_of_focal_sets():
    frame = ebf.Frame("abcde")

    def shift_right(X):  # x_i -> {x_i, x_{i+1}} (clipped), a categorical transition like Eq. (3.51)
        out = X.copy()
        out[:, 1:] |= X[:, :-1]
        return out

    models = []
    for i in range(5):
        models.append(ebf.MassFunction.categorical(frame, frame.labels[i:i + 2]))
    rng = np.random.default_rng(3)
    prior = random_mass(frame, rng, 8)
    assert exact_predict(prior, shift_right) == exact_predict(prior, models) == exact_predict_by_f_total(prior, models)


def test_vacuous_prior_stays_vacuous_under_artificial_model():
    frame = ebf.Frame("abcdef")
    models = [ebf.MassFunction(frame, {x: Fr(3, 5), frame.full: Fr(2, 5)}) for x in frame]
    assert exact_predict(ebf.MassFunction.vacuous(frame), models).is_vacuous


# -- reduction to the Bayesian filter, Sect. 3.3.3 (Eq. 3.12-3.18), exactly ---------------------

def random_stochastic(n, rng):
    W = rng.integers(0, 5, size=(n, n)) + np.eye(n, dtype=int)
    return np.array([[Fr(int(w), int(row.sum())) for w in row] for row in W], dtype=object)


@pytest.mark.parametrize("seed", range(4))
def test_evidential_filter_reduces_to_bayes_filter(seed):
    rng = np.random.default_rng(200 + seed)
    frame = ebf.Frame("abcde")
    n = frame.n
    P = random_stochastic(n, rng)
    p0 = random_stochastic(n, rng)[0]
    models = [ebf.MassFunction.bayesian(frame, dict(zip(frame.labels, P[i]))) for i in range(n)]
    m = ebf.MassFunction.bayesian(frame, dict(zip(frame.labels, p0)))
    p = p0
    for _ in range(3):
        lik = random_likelihoods(n, rng)
        lik[int(rng.integers(n))] = Fr(1)
        m_pred = exact_predict(m, models)
        p_pred = bayes_predict(p, P)
        assert m_pred.is_bayesian  # Eq. (3.12)-(3.13): all focal sets stay singletons
        assert list(ebf.pignistic_vector(m_pred)) == list(p_pred)
        m = exact_correct(m_pred, lik)
        p = bayes_correct(p_pred, np.array(lik, dtype=object))
        assert m.is_bayesian  # Eq. (3.15)-(3.18)
        assert list(ebf.pignistic_vector(m)) == list(p)


def test_bayes_filter_matrix_sparse_and_callable_agree():
    rng = np.random.default_rng(5)
    n = 6
    P = rng.uniform(size=(n, n))
    P /= P.sum(axis=1, keepdims=True)
    p0 = np.full(n, 1 / n)
    liks = [rng.uniform(0.1, 1, n) for _ in range(4)]
    a = bayes_filter(p0, P, liks)
    b = bayes_filter(p0, sp.csr_matrix(P), liks)
    c = bayes_filter(p0, lambda p: p @ P, liks)
    for x, y, z in zip(a, b, c):
        np.testing.assert_allclose(x, y, atol=1e-14)
        np.testing.assert_allclose(x, z, atol=1e-14)
        assert abs(x.sum() - 1) < 1e-12


def test_exact_filter_runs_sequence():
    frame = ebf.Frame("abc")
    models = [ebf.MassFunction(frame, {x: Fr(3, 5), frame.full: Fr(2, 5)}) for x in frame]
    liks = [[Fr(1), Fr(2, 5), Fr(2, 5)]] * 3
    out = exact_filter(ebf.MassFunction.vacuous(frame), models, liks)
    assert len(out) == 3 and all(m.exact for m in out)
    # repeated evidence for a keeps raising bel({a})
    assert out[0].bel("a") < out[1].bel("a") < out[2].bel("a")


# -- errors ------------------------------------------------------------------------------------

def test_errors_are_actionable():
    frame = ebf.Frame("abc")
    models = [ebf.MassFunction.vacuous(frame)] * 3
    with pytest.raises(ebf.EBFError, match="expected 3 transition models"):
        exact_predict(ebf.MassFunction.vacuous(frame), models[:2])
    unnorm = ebf.MassFunction(frame, {0: Fr(1, 2), "a": Fr(1, 2)})
    with pytest.raises(ebf.MassError, match="normalized"):
        exact_predict(unnorm, models)
    with pytest.raises(ebf.TotalConflictError):
        exact_correct(ebf.MassFunction.categorical(frame, "a"), [0, 1, 1])
    with pytest.raises(ebf.TotalConflictError):
        bayes_correct(np.array([1.0, 0, 0]), np.array([0.0, 1, 1]))
    with pytest.raises(ebf.EBFError, match="shape"):
        bayes_predict(np.ones(3) / 3, np.eye(4))
    with pytest.raises(ebf.EBFError, match="boolean"):
        exact_predict(ebf.MassFunction.vacuous(frame), lambda X: X.astype(int))


def test_exact_tracking_filter_on_16_states_matches_oracle():
    # the 2 x 2 tracking grid of the chapter: set-valued prediction (Eq. 3.51) and a correction whose
    # Möbius inversion leaves rounding noise of both signs (which must be cleaned, not rejected)
    from data_generators import tracking
    run = tracking.simulate(np.random.default_rng(7), steps=4, pi_r=0.1, start=(0, 0), H=2, W=2, sensor=(1.3, 2.2))
    frame = ebf.Frame([f"{d}{y}{x}" for d in tracking.DESTINATIONS for y in range(2) for x in range(2)])
    step = lambda X: tracking.evidential_transition(X.reshape(-1, 4, 2, 2)).reshape(X.shape)
    m = ebf.MassFunction.vacuous(frame, exact=False)
    for t in range(run.steps):
        pred = exact_predict(m, step)
        lik = run.likelihood(t).ravel()
        m = exact_correct(pred, lik)
        assert m.isclose(exact_correct_by_dempster(pred, lik), atol=1e-9)  # float rounding of 16 dense passes
        assert np.all(m.masses >= 0) and abs(float(np.sum(m.masses)) - 1) < 1e-9
