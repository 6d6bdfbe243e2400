"""Conditional belief functions from singleton conditionals and the f-total law (Sect. 2.4, Eq. 2.59–2.64)."""

import math
from fractions import Fraction as Fr

import numpy as np
import pytest
from hypothesis import assume, given, settings, strategies as st

import ebf
from ebf import Frame, MassFunction
from strategies import NORMALIZED_KINDS, mass_function_lists

OMEGA = "uvw"  # the conditioning frame Ω


@st.composite
def models(draw, exact=None, kinds=NORMALIZED_KINDS):
    """One normalized conditional m[ω] on a common Θ for each ω ∈ Ω = {u, v, w}."""
    ms = draw(mass_function_lists(len(OMEGA), exact=exact, kinds=kinds, max_size=4))
    return dict(zip(OMEGA, ms))


givens = st.lists(st.sampled_from(OMEGA), min_size=1, max_size=3, unique=True)


@settings(max_examples=60)
@given(models(), givens)
def test_set_conditional_equals_eq_2_60_and_eq_2_61_2_62(mods, A):
    m = ebf.set_conditional(mods, A)
    by_masses = ebf.set_conditional_by_masses(mods, A)
    exact = m.exact
    assert (m == by_masses) if exact else m.isclose(by_masses, atol=1e-12)
    for B in range(m.frame.full + 1):
        bel, pl = ebf.set_conditional_bel(mods, A, B), ebf.set_conditional_pl(mods, A, B)
        if exact:
            assert m.bel(B) == bel and m.pl(B) == pl
        else:
            assert math.isclose(m.bel(B), bel, abs_tol=1e-12) and math.isclose(m.pl(B), pl, abs_tol=1e-12)
    # the order of the elements and string/list forms do not matter
    assert ebf.set_conditional(mods, list(reversed(A))).isclose(m, atol=1e-12)
    assert ebf.set_conditional(mods, "".join(A)).isclose(m, atol=1e-12)


def test_single_element_and_hand_computed_set_conditional():
    """m[u] = {x: 1/2, xy: 1/2}, m[v] = {x: 1/3, z: 2/3}: unions x∪x = x 1/6, x∪z = xz 1/3, xy∪x = xy 1/6,
    xy∪z = xyz 1/3; bel[uv](x) = bel[u](x) bel[v](x) = 1/6."""
    F = Frame("xyz")
    mods = {"u": MassFunction(F, {"x": Fr(1, 2), "xy": Fr(1, 2)}), "v": MassFunction(F, {"x": Fr(1, 3), "z": Fr(2, 3)})}
    assert ebf.set_conditional(mods, "u") is mods["u"]
    assert ebf.set_conditional(mods, ["u", "v"]) == MassFunction(F, {"x": Fr(1, 6), "xz": Fr(1, 3), "xy": Fr(1, 6), "xyz": Fr(1, 3)})
    assert ebf.set_conditional_bel(mods, "uv", "x") == Fr(1, 6)
    assert ebf.set_conditional_pl(mods, "uv", "y") == 1 - (1 - Fr(1, 2)) * (1 - 0)


@settings(max_examples=40)
@given(mass_function_lists(2, kinds=NORMALIZED_KINDS, max_size=4), st.sampled_from(["m", "b", "bel", "pl", "q"]))
def test_f_total_law_equals_dempster_eq_2_63_2_64(ms, rep):
    m1, m2 = ms
    assume(ebf.conjunctive(m1, m2)[0] != 1)
    got = ebf.f_total(m1, m2, rep)
    want = ebf.dempster(m1, m2).to_dense(rep)
    if m1.exact:
        assert got.dtype == object and list(got) == list(want)
    else:
        assert np.allclose(got, want, atol=1e-12)


def test_f_total_total_conflict_and_bad_input():
    F = Frame("ab")
    a, b = MassFunction(F, {"a": 1}), MassFunction(F, {"b": 1})
    with pytest.raises(ebf.TotalConflictError, match="conjunctive"):
        ebf.f_total(a, b)
    with pytest.raises(ebf.MassError, match="normalized"):
        ebf.f_total(MassFunction(F, {"": Fr(1, 2), "a": Fr(1, 2)}), a)
    with pytest.raises(ebf.OptionError, match="'w'"):  # w has no f-total law: an unknown option, not bad masses
        ebf.f_total(a, a, "w")


def test_set_conditional_bad_input():
    F = Frame("xy")
    mods = {"u": MassFunction.vacuous(F)}
    with pytest.raises(ebf.SubsetError, match="no conditional model for 'z'"):
        ebf.set_conditional(mods, ["u", "z"])
    with pytest.raises(ebf.SubsetError, match="non-empty"):
        ebf.set_conditional(mods, [])
    with pytest.raises(ebf.MassError, match="non-empty mapping"):
        ebf.set_conditional({}, "u")
    with pytest.raises(ebf.FrameMismatchError):
        ebf.set_conditional({"u": MassFunction.vacuous(F), "v": MassFunction.vacuous("xyz")}, "uv")


def test_set_conditional_bad_input_raises_ebf_errors():
    """Once TypeError ('int' object is not iterable, expected MassFunction)."""
    F = Frame("xy")
    with pytest.raises(ebf.SubsetError, match="given must be one element"):
        ebf.set_conditional({"u": MassFunction.vacuous(F)}, 5)
    with pytest.raises(ebf.SubsetError, match="no conditional model"):  # found by the fuzz suite: was TypeError
        ebf.set_conditional({"u": MassFunction.vacuous(F)}, [np.array([0.5])])
    with pytest.raises(ebf.MassError, match=r"models\['u'\] must be an ebf.MassFunction"):
        ebf.set_conditional({"u": 3}, "u")
    with pytest.raises(ebf.MassError, match="m1 must be"):
        ebf.f_total(None, MassFunction.vacuous(F))
    with pytest.raises(ebf.OptionError, match="representation"):
        ebf.f_total(MassFunction.vacuous(F), MassFunction.vacuous(F), 5)


def test_product_laws_refuse_unnormalized_conditionals():
    """Eq. (2.61)-(2.62) hold for normalized m[a]; with m[u](∅) = 1/2 the product gave bel[A](x) = 1/2,
    while the disjunctive combination (Eq. 2.59) has bel[A](x) = 1: a silent wrong answer before."""
    F = Frame("xy")
    models = {"u": MassFunction(F, {"": Fr(1, 2), "x": Fr(1, 2)}), "v": MassFunction(F, {"x": 1})}
    assert ebf.set_conditional(models, "uv").bel("x") == 1
    for fn in (ebf.set_conditional_bel, ebf.set_conditional_pl):
        with pytest.raises(ebf.MassError, match="normalized"):
            fn(models, "uv", "x")
