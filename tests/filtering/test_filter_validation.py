"""Bad input to the Chapter 3 filters gives a specific ebf error, never a silent wrong answer (issue 11).

Each test here failed before its fix: it names what the old code did.
"""

from fractions import Fraction as Fr

import numpy as np
import pytest
import scipy.sparse as sp

import ebf
from ebf.filtering import (FocalSetTransition, bayes_correct, bayes_filter, bayes_predict, bpf_correct, bpf_predict,
                           epf_correct, epf_predict, particle_distribution)


def rng():
    return np.random.default_rng(0)


def test_epf_correct_without_samples_is_a_shape_error():
    """K = 0 with on_total_conflict="vacuous" crashed in numpy (max of an empty array); with "raise" it
    claimed a total conflict."""
    for mode in ("raise", "vacuous"):
        with pytest.raises(ebf.ShapeError, match="K = 0"):
            epf_correct(np.zeros((0, 5), dtype=bool), np.full(5, 0.5), rng(), on_total_conflict=mode)


def test_epf_correct_options_and_size_are_checked():
    X = np.ones((3, 2), dtype=bool)
    with pytest.raises(ebf.OptionError):
        epf_correct(X, [0.5, 0.5], rng(), on_total_conflict="ignore")
    with pytest.raises(ebf.OptionError):
        epf_correct(X, [0.5, 0.5], rng(), method="stratified")
    with pytest.raises(ebf.EBFError):
        epf_correct(X, [0.5, 0.5], rng(), K_out=-1)
    assert epf_correct(X, [0.5, 0.5], rng(), K_out=0).shape == (0, 2)


@pytest.mark.parametrize("bad", [[np.nan, 1.0, 1.0], [-1.0, 1.0, 1.0], [np.inf, 1.0, 1.0], ["a", "b", "c"]])
def test_bayes_correct_rejects_nan_negative_and_infinite_likelihoods(bad):
    """A NaN likelihood returned a NaN posterior; a negative one a probability of −1."""
    with pytest.raises(ebf.LikelihoodError):
        bayes_correct(np.full(3, 1 / 3), bad)


def test_bayes_correct_scales_likelihoods_instead_of_underflowing():
    post = bayes_correct([0.5, 0.5], [1e-300, 3e-300])
    assert np.allclose(post, [0.25, 0.75])
    post = bayes_correct([0.5, 0.5], [1e308, 1e308])  # p * l overflowed to inf, inf / inf = NaN
    assert np.allclose(post, [0.5, 0.5])


def test_bayes_probabilities_must_be_distributions():
    with pytest.raises(ebf.MassError):
        bayes_predict([0.5, 0.6], np.eye(2))
    with pytest.raises(ebf.MassError):
        bayes_correct([0.5, np.nan], [1.0, 1.0])
    with pytest.raises(ebf.MassError):
        bayes_filter([Fr(1, 2), Fr(1, 3)], np.eye(2, dtype=int).astype(object), [])


def test_transition_rows_must_sum_to_one():
    """bpf_predict with rows summing to 0.4 sent 80 % of the particles to the last state (the cumulative
    sum never reached the uniform draw); bayes_predict returned probabilities summing to 0.4."""
    P = np.full((3, 3), 0.4 / 3)
    with pytest.raises(ebf.MassError, match="sum to 1"):
        bpf_predict(np.zeros(10, dtype=int), P, rng())
    with pytest.raises(ebf.MassError, match="sum to 1"):
        bayes_predict(np.full(3, 1 / 3), P)
    with pytest.raises(ebf.MassError, match="sum to 1"):
        bayes_predict(np.full(3, 1 / 3), sp.csr_matrix(P))
    with pytest.raises(ebf.ShapeError):
        bayes_predict(np.full(3, 1 / 3), np.eye(2))


def test_bayes_exact_fractions_still_exact():
    P = np.array([[Fr(1, 2), Fr(1, 2)], [0, 1]], dtype=object)
    p = bayes_correct(bayes_predict(np.array([Fr(1), Fr(0)], dtype=object), P), np.array([Fr(1, 3), Fr(1)], dtype=object))
    assert list(p) == [Fr(1, 4), Fr(3, 4)]


def test_bpf_particle_indices_are_checked():
    """An index outside the states raised a bare IndexError; no particles divided 0 by 0."""
    with pytest.raises(ebf.SubsetError):
        bpf_predict(np.array([5]), np.eye(3), rng())
    with pytest.raises(ebf.SubsetError):
        bpf_correct(np.array([5]), np.ones(3), rng())
    with pytest.raises(ebf.SubsetError):
        bpf_correct(np.array([-1]), np.ones(3), rng())  # no wrap-around to the last state
    with pytest.raises(ebf.ShapeError):
        bpf_correct(np.zeros(0, dtype=int), np.ones(3), rng())
    with pytest.raises(ebf.ShapeError):
        particle_distribution(np.zeros(0, dtype=int), 3)  # was [nan, nan, nan]
    with pytest.raises(ebf.SubsetError):
        particle_distribution(np.array([4]), 3)  # silently grew a 5th state
    with pytest.raises(ebf.LikelihoodError):
        bpf_correct(np.array([0]), [np.nan, 1.0], rng())


def test_estimators_refuse_an_empty_sample_set():
    """sample_mass of no samples was 0.0 and marginal_plausibility all zeros: estimates from nothing."""
    X = np.zeros((0, 3), dtype=bool)
    for fn in (lambda: ebf.sample_mass(X, [0]), lambda: ebf.sample_pl(X, [0]), lambda: ebf.marginal_plausibility(X),
               lambda: ebf.sample_pignistic(X), lambda: ebf.empirical_mass_function(X, ebf.Frame("abc"))):
        with pytest.raises(ebf.ShapeError):
            fn()


def test_resample_without_weights_is_a_shape_error():
    """resample([]) claimed 'every importance weight is 0' (a total conflict)."""
    with pytest.raises(ebf.ShapeError):
        ebf.resample([], 3, rng())


def test_focal_set_transition_and_predict_checks():
    pool = np.array([[True, False], [True, True]])
    with pytest.raises(ebf.SubsetError):
        FocalSetTransition(pool, [[0.5], [1.0]], [[1.0], [1.0]])  # float index
    with pytest.raises(ebf.SubsetError):
        FocalSetTransition(np.array([[2, 0], [1, 1]]), [[0], [1]], [[1.0], [1.0]])  # not 0/1
    with pytest.raises(ebf.MassError):
        FocalSetTransition(pool, [[0], [1]], [[np.nan], [1.0]])
    tr = FocalSetTransition(pool, [[0], [1]], [[1.0], [1.0]])
    with pytest.raises(ebf.FrameMismatchError):
        epf_predict(np.ones((2, 3), dtype=bool), tr, rng())
    with pytest.raises(ebf.ShapeError):
        epf_predict(np.ones((2, 3), dtype=bool), lambda X: X.astype(int))
    with pytest.raises(ebf.SubsetError):
        ebf.project_samples(np.ones((2, 2, 3), dtype=bool), (0, 0))  # a repeated axis crashed in numpy
