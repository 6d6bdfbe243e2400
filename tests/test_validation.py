"""The argument checks of ebf.validation: what each accepts, what it refuses, with which class."""

import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import ebf
from ebf import validation as V


def test_check_rng():
    rng = np.random.default_rng(0)
    assert V.check_rng(rng) is rng
    for bad in (None, 0, np.random.RandomState(0), "rng"):
        with pytest.raises(ebf.RandomStateError, match="default_rng"):
            V.check_rng(bad, "rng")


def test_check_option():
    assert V.check_option("a", ("a", "b"), "method") == "a"
    for bad in ("c", None, 1, ["a"], "A"):
        with pytest.raises(ebf.OptionError, match=r"unknown method=.*use one of 'a', 'b'"):
            V.check_option(bad, ("a", "b"), "method")


def test_check_count():
    assert V.check_count(3, "K") == 3 and type(V.check_count(np.int64(3), "K")) is int
    assert V.check_count(0, "K") == 0
    for bad in (-1, 2.0, 2.5, True, "3", None, float("nan")):
        with pytest.raises(ebf.ParameterError, match="K"):
            V.check_count(bad, "K")
    with pytest.raises(ebf.ParameterError, match=">= 1"):
        V.check_count(0, "K", minimum=1)
    with pytest.raises(ebf.MassError):
        V.check_count(-1, "K", error=ebf.MassError)


def test_check_real():
    assert V.check_real(0.5, "a", low=0, high=1) == 0.5
    assert V.check_real(Fraction(1, 4), "a") == 0.25 and V.check_real(np.float32(2), "a") == 2.0
    for bad in (float("nan"), float("inf"), "1", True, 1j, None, 10 ** 400):
        with pytest.raises(ebf.ParameterError, match="alpha"):
            V.check_real(bad, "alpha")
    with pytest.raises(ebf.ParameterError, match="> 0"):
        V.check_real(0.0, "alpha", low=0, low_open=True)
    with pytest.raises(ebf.ParameterError, match="< 1"):
        V.check_real(1.0, "alpha", high=1, high_open=True)
    with pytest.raises(ebf.ParameterError, match="<= 1"):
        V.check_real(1.5, "alpha", high=1)
    assert V.check_real(1.0, "alpha", high=1) == 1.0


def test_as_finite_array():
    a = V.as_finite_array([[1, 2], [3, 4]], "x", shape=(None, 2))
    assert a.dtype == float and a.shape == (2, 2)
    with pytest.raises(ebf.ShapeError, match=r"shape \(any, 3\)"):
        V.as_finite_array([[1, 2]], "x", shape=(None, 3))
    with pytest.raises(ebf.ShapeError, match="2-d"):
        V.as_finite_array([1, 2], "x", ndim=2)
    for bad in ([1.0, np.nan], [np.inf], ["a"], [True, False], [1 + 2j], [0.5, True], [[1, 2], [3]]):
        with pytest.raises(ebf.ShapeError):
            V.as_finite_array(bad, "x")
    assert V.as_finite_array([3.0, 4.0], "i", dtype=np.int64).tolist() == [3, 4]
    with pytest.raises(ebf.ShapeError, match="whole numbers"):
        V.as_finite_array([1.5], "i", dtype=np.int64)  # would be truncated to 1 silently


def test_as_probability_vector():
    assert V.as_probability_vector([[0.5, 0.5], [1, 0]], "T").shape == (2, 2)
    for bad, msg in (([0.5, 0.6], "sum to 1"), ([1.5, -0.5], "non-negative"), ([np.nan, 1], "finite"),
                     ([], "non-empty"), ([True, False], "real numbers"), (["a"], "real numbers"), ([0.5, True], "booleans")):
        with pytest.raises(ebf.MassError, match=msg):
            V.as_probability_vector(bad, "p")
    with pytest.raises(ebf.MassError, match="a sum is 0.4"):
        V.as_probability_vector([[0.5, 0.5], [0.2, 0.2]], "T", axis=1)
    with pytest.raises(ebf.ShapeError, match="axis 2"):
        V.as_probability_vector([0.5, 0.5], "p", axis=2)


def test_as_likelihoods():
    assert V.as_likelihoods([0, 1e-300, 1], size=3).tolist() == [0, 1e-300, 1]
    for bad in ([1.5], [-0.1], [np.nan], [True], ["1"], [0.5, True]):
        with pytest.raises(ebf.LikelihoodError):
            V.as_likelihoods(bad)
    with pytest.raises(ebf.LikelihoodError, match="expected 3"):
        V.as_likelihoods([0.5, 0.5], size=3)


def test_check_index():
    assert V.check_index([0, 2], 3, "i").tolist() == [0, 2]
    assert V.check_index(np.array([], dtype=float), 3, "i").size == 0
    for bad in ([-1], [3], [1.0], [True], ["0"], [0, True]):
        with pytest.raises(ebf.SubsetError):
            V.check_index(bad, 3, "i")


def test_as_masses_exactness_and_refusals():
    v, exact = V.as_masses([Fraction(1, 3), 2, np.int64(1)])
    assert exact and v.tolist() == [Fraction(1, 3), 2, 1] and all(type(x) is Fraction for x in v)
    v, exact = V.as_masses([Fraction(1, 2), 0.5])
    assert not exact and v.dtype == float
    v, exact = V.as_masses(np.array([1, 2]))
    assert exact
    v, exact = V.as_masses(np.array([0.25, 0.75]))
    assert not exact and v.tolist() == [0.25, 0.75]
    assert V.as_masses([-1.0], nonnegative=False)[0].tolist() == [-1.0]
    for bad, msg in (([True], "bool"), (np.array([True]), "bool"), (["0.5"], "not one"),
                     (np.array(["0.5"]), "strings"), ([1j], "complex"), (np.array([1j]), "complex"),
                     ([None], "not one"), ([np.nan], "NaN"), ([-0.5], "negative"),
                     ([Fraction(10 ** 400), 0.5], "too large")):
        with pytest.raises(ebf.MassError, match=msg):
            V.as_masses(bad)
    with pytest.raises(ebf.ShapeError):
        V.as_masses(["x"], error=ebf.ShapeError)


@settings(max_examples=60)
@given(st.lists(st.one_of(st.integers(0, 10**6), st.fractions(min_value=0, max_value=10), st.floats(0, 1e300)),
                min_size=1, max_size=8))
def test_as_masses_agrees_with_the_definition_of_exactness(values):
    arr, exact = V.as_masses(values)
    assert exact == all(isinstance(v, (int, Fraction)) for v in values)
    if exact:
        assert [Fraction(x) for x in arr] == [Fraction(v) for v in values]
    else:
        assert np.array_equal(arr, np.array([float(v) for v in values]))
        assert not any(math.isnan(x) for x in arr)
