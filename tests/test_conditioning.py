"""Dempster's rule of conditioning (Sect. 2.4, Eq. 2.54–2.57)."""

import math
from fractions import Fraction as Fr

import pytest
from hypothesis import assume, given, settings, strategies as st

import ebf
from ebf import Frame, MassFunction, TotalConflictError
from strategies import mass_functions


def same(a, b, atol=1e-12):
    return a == b if (a.exact and b.exact) else a.isclose(b, atol=atol)


@settings(max_examples=50)
@given(mass_functions(), st.data())
def test_condition_equals_combination_with_the_categorical_function(m, data):
    A = data.draw(st.integers(1, m.frame.full))
    unnorm = ebf.condition(m, A, normalize=False)
    assert same(unnorm, ebf.condition_by_combination(m, A, normalize=False))
    cat = MassFunction.categorical(m.frame, A, exact=m.exact)
    assert same(unnorm, ebf.conjunctive(m, cat))  # unnormalized variant = m ⊙ m_A
    # every focal set of the unnormalized conditional lies inside A
    assert all(int(B) & ~A == 0 for B in unnorm.masks)
    if m.pl(A) == 0:
        with pytest.raises(TotalConflictError, match="plausibility is 0"):
            ebf.condition(m, A)
        return
    cond = ebf.condition(m, A)
    assert same(cond, ebf.condition_by_combination(m, A))
    assert same(cond, ebf.dempster(m, cat))
    assert cond.is_normalized


@settings(max_examples=50)
@given(mass_functions(), st.data())
def test_conditional_plausibility_eq_2_57(m, data):
    A = data.draw(st.integers(1, m.frame.full))
    assume(m.pl(A) > 0)
    cond = ebf.condition(m, A)
    for B in range(m.frame.full + 1):
        expected = m.pl(A & B) / m.pl(A)
        via_fn = ebf.conditional_plausibility(m, A, B)
        if m.exact:
            assert via_fn == expected == cond.pl(B)
        else:
            assert math.isclose(via_fn, expected, abs_tol=1e-12) and math.isclose(cond.pl(B), expected, abs_tol=1e-12)


@settings(max_examples=60)
@given(mass_functions(exact=True), st.data())
def test_conditioned_masses_eq_2_55_2_56(m, data):
    """m[A](B) = η Σ_{C ⊆ Ā} m(B ∪ C) for ∅ ≠ B ⊆ A, η = 1/pl(A) — by brute force."""
    F = m.frame
    A = data.draw(st.integers(1, F.full))
    assume(m.pl(A) > 0)
    cond = ebf.condition(m, A)
    Ac = F.full ^ A
    for B in range(1, F.full + 1):
        if B & ~A:
            assert cond[B] == 0
            continue
        total = sum((m[B | C] for C in range(F.full + 1) if C & ~Ac == 0), Fr(0))
        assert cond[B] == total / m.pl(A)


@given(mass_functions())
def test_conditioning_on_theta_normalizes_and_twice_is_once(m):
    F = m.frame
    assert same(ebf.condition(m, F.full, normalize=False), m)
    if m.conflict_mass < 1:
        assert same(ebf.condition(m, F.full), m.normalize())
    A = F.full >> 1 or F.full
    if m.pl(A) > 0:
        once = ebf.condition(m, A)
        assert same(ebf.condition(once, A), once)


def test_hand_computed_conditioning():
    """m = {a: 1/2, bc: 1/4, abc: 1/4} conditioned on {b, c}: a falls on ∅ (1/2), bc stays (1/4),
    abc becomes bc (1/4). Unnormalized: ∅ 1/2, bc 1/2; normalized by pl(bc) = 1/2: bc 1."""
    F = Frame("abc")
    m = MassFunction(F, {"a": Fr(1, 2), "bc": Fr(1, 4), "abc": Fr(1, 4)})
    assert ebf.condition(m, "bc", normalize=False) == MassFunction(F, {"": Fr(1, 2), "bc": Fr(1, 2)})
    assert ebf.condition(m, "bc") == MassFunction(F, {"bc": 1})
    # on {a, b}: a stays 1/2, bc -> b 1/4, abc -> ab 1/4; pl(ab) = 1
    assert ebf.condition(m, "ab") == MassFunction(F, {"a": Fr(1, 2), "b": Fr(1, 4), "ab": Fr(1, 4)})
    assert ebf.conditional_plausibility(m, "bc", "b") == Fr(1, 2) / Fr(1, 2)


# -- bad input (issue 11): an EBFError subclass, never AttributeError or a silently accepted flag --------

@pytest.mark.parametrize("fn", [ebf.condition, ebf.condition_by_combination])
def test_conditioning_rejects_non_mass_functions_and_non_bool_flags(fn):
    with pytest.raises(ebf.MassError, match="must be an ebf.MassFunction"):
        fn({"a": 1}, "a")
    with pytest.raises(ebf.MassError, match="must be an ebf.MassFunction"):
        fn(None, "a")
    m = MassFunction("abc", {"a": Fr(1, 2), "bc": Fr(1, 2)})
    with pytest.raises(ebf.OptionError, match="normalize must be True or False"):
        fn(m, "ab", normalize="no")  # a non-empty string used to mean True
    with pytest.raises(ebf.MassError):
        ebf.conditional_plausibility(None, "a", "b")


def test_require_mass_function():
    m = MassFunction.vacuous("ab")
    assert ebf.require_mass_function(m) is m
    with pytest.raises(ebf.MassError, match="prior must be an ebf.MassFunction, got dict"):
        ebf.require_mass_function({"a": 1}, "prior")
