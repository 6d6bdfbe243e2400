"""Mass functions: construction, the mapping API and the classes of Sect. 2.1.5 (Eq. 2.2–2.5, 2.19–2.29)."""

import math
from fractions import Fraction, Fraction as Fr
from itertools import combinations

import numpy as np

import ebf
import pytest
from hypothesis import given, settings, strategies as st

from ebf import Frame, MassError, MassFunction, SubsetError
from strategies import frames, mass_functions, probability_vectors


def all_subsets(F):
    return range(F.full + 1)


# -- construction and the mapping protocol ---------------------------------------------------

def test_mapping_api():
    F = Frame("abc")
    m = MassFunction(F, {"a": Fr(1, 2), "ab": Fr(3, 10), "abc": Fr(1, 5), "b": 0})
    assert m.exact and len(m) == 3  # the zero mass is dropped
    assert m["a"] == Fr(1, 2) and m["c"] == 0 and isinstance(m["c"], Fr)
    assert m[0b011] == m[{"a", "b"}] == m["ba"] == Fr(3, 10)
    assert "ab" in m and "b" not in m and "zz" not in m
    assert m.focal_sets() == [frozenset("a"), frozenset("ab"), frozenset("abc")]
    assert list(m) == m.focal_sets()
    assert m.items() == [(frozenset("a"), Fr(1, 2)), (frozenset("ab"), Fr(3, 10)), (frozenset("abc"), Fr(1, 5))]
    assert m.to_dict() == {1: Fr(1, 2), 3: Fr(3, 10), 7: Fr(1, 5)}
    assert list(m.masks) == [1, 3, 7] and list(m.masses) == [Fr(1, 2), Fr(3, 10), Fr(1, 5)]
    assert m.get("c", "none") == 0 and m.conflict_mass == 0
    with pytest.raises(ValueError):
        m.masks[0] = 5  # read-only views
    assert "MassFunction(Frame('abc')" in repr(m) and "{a, b}: 3/10" in repr(m)


def test_float_masses_and_mixed_inputs_are_float():
    F = Frame("ab")
    m = MassFunction(F, {"a": 0.25, "b": Fr(3, 4)})
    assert not m.exact and isinstance(m["b"], float) and m["b"] == 0.75
    assert MassFunction(F, {"a": 1}).exact and MassFunction(F, {"a": np.int64(1)}).exact


def test_float_sum_tolerance():
    F = Frame("ab")
    MassFunction(F, {"a": 0.1 + 0.2, "b": 0.7})  # 1.0000000000000002: within 1e-9
    with pytest.raises(MassError, match="sum"):
        MassFunction(F, {"a": 0.3, "b": 0.7 + 1e-6})


def test_equality_and_isclose():
    F = Frame("ab")
    a = MassFunction(F, {"a": Fr(1, 3), "ab": Fr(2, 3)})
    assert a == MassFunction(F, {"ab": Fr(2, 3), "a": Fr(1, 3)})
    assert a != MassFunction(F, {"a": Fr(1, 3), "b": Fr(2, 3)})
    assert a != MassFunction(Frame("ba"), {"a": Fr(1, 3), "ab": Fr(2, 3)})
    assert a.isclose(a.to_float()) and not a.isclose(MassFunction(F, {"a": 0.3334, "ab": 0.6666}), atol=1e-6)
    assert a.isclose(MassFunction(F, {"a": 0.3334, "ab": 0.6666}), atol=1e-3)


def test_normalize_eq_2_4():
    F = Frame("abc")
    m = MassFunction(F, {"": Fr(1, 4), "a": Fr(1, 2), "bc": Fr(1, 4)})
    assert not m.is_normalized and m.conflict_mass == Fr(1, 4)
    n = m.normalize()
    assert n.is_normalized and n == MassFunction(F, {"a": Fr(2, 3), "bc": Fr(1, 3)})
    assert MassFunction(F, {"": 1, "a": 2, "bc": 1}, normalize=True) == n  # counts -> masses


@given(mass_functions())
def test_normalize_divides_by_one_minus_empty_mass(m):
    n = m.normalize()
    assert n.is_normalized
    k = m.conflict_mass
    for A in all_subsets(m.frame):
        expected = 0 if A == 0 else m[A] / (1 - k)
        if m.exact:
            assert n[A] == expected
        else:
            assert math.isclose(n[A], expected, abs_tol=1e-12)
    if m.is_normalized:
        assert n == m if m.exact else n.isclose(m)


@given(mass_functions(exact=False))
def test_to_exact_to_float(m):
    e = m.to_exact()
    assert e.exact and e.to_float().isclose(m, atol=1e-12)
    assert sum(e.masses) == 1
    assert m.to_exact(max_denominator=1000).isclose(m, atol=1e-2)
    assert e.to_exact() is e and m.to_float() is m


def test_from_arrays_sums_duplicates_and_validates():
    F = Frame("abc")
    m = MassFunction.from_arrays(F, np.array([1, 3, 1, 7]), np.array([0.25, 0.25, 0.25, 0.25]))
    assert m == MassFunction(F, {"a": 0.5, "ab": 0.25, "abc": 0.25})
    e = MassFunction.from_arrays(F, [1, 2], np.array([Fr(1, 3), Fr(2, 3)], dtype=object))
    assert e.exact and e["b"] == Fr(2, 3)
    with pytest.raises(SubsetError, match="in \\[0, 2\\*\\*3\\)"):
        MassFunction.from_arrays(F, [1, 8], [0.5, 0.5])
    with pytest.raises(MassError, match="equal length"):
        MassFunction.from_arrays(F, [1, 2], [1.0])
    with pytest.raises(SubsetError, match="integers"):
        MassFunction.from_arrays(F, np.array([1.0, 2.0]), [0.5, 0.5])
    G = Frame(range(70))
    big = MassFunction.from_arrays(G, np.array([1 << 69, 1], dtype=object), [0.5, 0.5])
    assert big[[69]] == 0.5 and big.masks.dtype == object


# -- the classes of Sect. 2.1.5 --------------------------------------------------------------

def test_class_constructors_and_predicates():
    F = Frame("abc")
    vac = MassFunction.vacuous(F)
    assert vac == MassFunction(F, {"abc": 1}) and vac.exact and not MassFunction.vacuous(F, exact=False).exact
    cat = MassFunction.categorical(F, "ab")
    assert cat == MassFunction(F, {"ab": 1})
    simple = MassFunction.simple(F, "a", Fr(1, 3))
    assert simple == MassFunction(F, {"a": Fr(2, 3), "abc": Fr(1, 3)})
    bayes = MassFunction.bayesian(F, {"a": Fr(1, 2), "c": Fr(1, 2)})
    assert bayes == MassFunction.bayesian(F, [Fr(1, 2), 0, Fr(1, 2)])
    cons = MassFunction.consonant(F, {"a": Fr(1, 2), "ac": Fr(1, 4), "abc": Fr(1, 4)})
    table = {  # categorical, vacuous, simple, dogmatic, consonant, bayesian
        "vacuous": (vac, (True, True, True, False, True, False)),
        "categorical": (cat, (True, False, True, True, True, False)),
        "simple": (simple, (False, False, True, False, True, False)),
        "bayesian": (bayes, (False, False, False, True, False, True)),
        "consonant": (cons, (False, False, False, False, True, False)),
        "singleton": (MassFunction.categorical(F, "b"), (True, False, True, True, True, True)),
    }
    for name, (m, flags) in table.items():
        got = (m.is_categorical, m.is_vacuous, m.is_simple, m.is_dogmatic, m.is_consonant, m.is_bayesian)
        assert got == flags, name
    with pytest.raises(MassError, match="not nested"):
        MassFunction.consonant(F, {"a": Fr(1, 2), "bc": Fr(1, 2)})
    with pytest.raises(SubsetError, match="non-empty"):
        MassFunction.categorical(F, "")
    with pytest.raises(SubsetError, match="strict subset"):
        MassFunction.simple(F, "abc", Fr(1, 2))
    with pytest.raises(MassError, match=r"\[0, 1\]"):
        MassFunction.simple(F, "a", Fr(3, 2))
    with pytest.raises(MassError, match="expected 3 probabilities"):
        MassFunction.bayesian(F, [1])
    unnorm = MassFunction(F, {"": Fr(1, 2), "a": Fr(1, 2)})
    assert not unnorm.is_bayesian and not unnorm.is_categorical and not unnorm.is_normalized


@given(mass_functions(kind="consonant"))
def test_consonant_eq_2_25_2_26(m):
    F = m.frame
    assert m.is_consonant
    sets = list(all_subsets(F))
    bel = [m.bel(A) for A in sets]  # definitional single-set values
    pl = [m.pl(A) for A in sets]
    for A in sets:
        for B in sets:
            assert bel[A & B] == min(bel[A], bel[B])
            assert pl[A | B] == max(pl[A], pl[B])


@given(mass_functions(kinds=("general", "bayesian", "simple", "categorical", "dogmatic")))
def test_non_nested_focal_sets_are_not_consonant(m):
    masks = [int(x) for x in m.masks]
    nested = all(a & ~b == 0 or b & ~a == 0 for a, b in combinations(masks, 2))
    assert m.is_consonant == nested


@given(mass_functions(kind="bayesian"))
def test_bayesian_eq_2_27_2_29(m):
    F = m.frame
    assert m.is_bayesian
    bel = [m.bel(A) for A in all_subsets(F)]
    for A in all_subsets(F):
        P = sum((m[1 << i] for i in range(F.n) if A >> i & 1), Fr(0) if m.exact else 0.0)
        if m.exact:
            assert bel[A] == m.pl(A) == P  # (2.28)
        else:
            assert math.isclose(bel[A], P, abs_tol=1e-12) and math.isclose(m.pl(A), P, abs_tol=1e-12)
        for B in all_subsets(F):
            if A & B == 0:  # (2.27): additivity on disjoint sets
                if m.exact:
                    assert bel[A | B] == bel[A] + bel[B]
                else:
                    assert math.isclose(bel[A | B], bel[A] + bel[B], abs_tol=1e-12)
    for a in F.singletons():
        assert m[a] == m.q(a)  # (2.29)


@given(mass_functions())
def test_predicates_agree_with_their_definitions(m):
    masks = [int(x) for x in m.masks]
    full = m.frame.full
    assert m.is_normalized == (0 not in masks)
    assert m.is_dogmatic == (full not in masks) == (m[full] == 0)
    assert m.is_vacuous == (masks == [full])
    assert m.is_categorical == (len(masks) == 1 and masks[0] != 0)
    assert m.is_simple == (len([x for x in masks if x != full]) <= 1)
    assert m.is_bayesian == (0 not in masks and all(bin(x).count("1") == 1 for x in masks))
    assert sum(m.masses) == 1 if m.exact else math.isclose(sum(m.masses), 1, abs_tol=1e-9)


@given(frames(), st.data())
def test_from_possibility_is_consonant_with_pl_of_singletons_pi(F, data):
    exact = data.draw(st.booleans())
    if exact:
        pi = data.draw(st.lists(st.integers(0, 6).map(lambda k: Fr(k, 6)), min_size=F.n, max_size=F.n))
    else:
        pi = data.draw(st.lists(st.sampled_from([0.0, 0.2, 0.5, 0.9, 1.0]), min_size=F.n, max_size=F.n))
    m = MassFunction.from_possibility(F, pi)
    assert m.is_consonant and m.exact == exact
    for i, p in enumerate(pi):
        assert math.isclose(m.pl(1 << i), p, abs_tol=1e-12)
        if exact:
            assert m.pl(1 << i) == p
    assert m.is_normalized == (max(pi) == 1)
    assert MassFunction.from_possibility(F, dict(zip(F.labels, pi))) == m


@given(probability_vectors(4, exact=True))
def test_bayesian_constructor_from_sequence_and_mapping(p):
    F = Frame("wxyz")
    a = MassFunction.bayesian(F, p)
    b = MassFunction.bayesian(F, dict(zip("wxyz", p)))
    assert a == b and a.is_bayesian
    assert [a[x] for x in "wxyz"] == p


@settings(max_examples=30)
@given(mass_functions())
def test_definitional_set_functions_eq_2_6_2_17(m):
    """b, bel, pl, q of one set by brute force over the focal sets."""
    F = m.frame
    zero = Fr(0) if m.exact else 0.0
    for A in all_subsets(F):
        b = sum((v for B, v in m.to_dict().items() if B & ~A == 0), zero)
        bel = sum((v for B, v in m.to_dict().items() if B & ~A == 0 and B != 0), zero)
        pl = sum((v for B, v in m.to_dict().items() if B & A != 0), zero)
        q = sum((v for B, v in m.to_dict().items() if B & A == A), zero)
        got = (m.b(A), m.bel(A), m.pl(A), m.q(A))
        if m.exact:
            assert got == (b, bel, pl, q) and all(isinstance(x, Fr) for x in got)
        else:
            assert all(math.isclose(x, y, abs_tol=1e-12) for x, y in zip(got, (b, bel, pl, q)))
    assert m.pl(0) == 0 and m.bel(0) == 0  # (2.8), (2.15)
    assert m.q(0) == 1 if m.exact else math.isclose(m.q(0), 1, abs_tol=1e-12)  # q(∅) = Σ m = 1


# -- issue 11: one mass-value check for every constructor -----------------------------------------------

_BAD_MASSES = [
    (["0.5", "0.5"], "real numbers"),
    ([True, False], "bool"),
    (np.array([True, False]), "bool"),
    ([0.5 + 0j, 0.5], "complex"),
    (np.array([0.5 + 1j, 0.5]), "complex"),
    (np.array(["0.5", "0.5"]), "strings"),
    ([None, 1.0], "not one"),
    ([float("nan"), 1.0], "NaN or inf"),
    ([-0.5, 1.5], "negative"),
]


@pytest.mark.parametrize("values,message", _BAD_MASSES)
def test_from_arrays_rejects_what_the_constructor_rejects(values, message):
    """Before: strings and bools were accepted as masses and complex ones lost their imaginary part."""
    F = Frame("abc")
    with pytest.raises(ebf.MassError, match=message):
        MassFunction.from_arrays(F, [1, 2], values)
    with pytest.raises(ebf.MassError):
        MassFunction(F, dict(zip(["a", "b"], list(values))))


@pytest.mark.parametrize("values,message", _BAD_MASSES[:-1])
def test_from_dense_rejects_non_real_masses(values, message):
    F = Frame("ab")
    vec = np.concatenate([values, values]) if isinstance(values, np.ndarray) else list(values) * 2
    with pytest.raises(ebf.MassError, match=message):
        MassFunction.from_dense(F, vec)


def test_from_arrays_masks_must_be_integers():
    F = Frame("abc")
    for masks in (["a", "b"], np.array([1.0, 2.0]), np.array([True, False]), [1, True]):
        with pytest.raises(ebf.SubsetError, match="integers"):
            MassFunction.from_arrays(F, masks, [0.5, 0.5])
    with pytest.raises(ebf.SubsetError, match="lie in"):
        MassFunction.from_arrays(F, [1, 8], [0.5, 0.5])


def test_exactness_of_the_array_constructors():
    F = Frame("ab")
    assert MassFunction.from_arrays(F, [1, 2], [Fraction(1, 2), Fraction(1, 2)]).exact
    assert MassFunction.from_arrays(F, [1, 2], np.array([1, 1]), normalize=True).exact
    assert not MassFunction.from_arrays(F, [1, 2], [Fraction(1, 2), 0.5]).exact
    dense = np.array([0, Fraction(1, 4), Fraction(3, 4), 0], dtype=object)
    assert MassFunction.from_dense(F, dense) == MassFunction(F, {"a": Fraction(1, 4), "b": Fraction(3, 4)})
    assert not MassFunction.from_dense(F, np.array([0, 1, 0, 0])).exact  # a numeric vector is read as floats


@pytest.mark.parametrize("scale", [1e308, 1e300, 2e-323, 1e-310])
def test_normalizing_huge_and_tiny_masses(scale):
    """Before: OverflowError (intermediate overflow in fsum) for masses of 1e308."""
    F = Frame("abc")
    want = MassFunction(F, {"a": 0.5, "b": 0.25, "c": 0.25})
    for m in (MassFunction(F, {"a": scale, "b": scale / 2, "c": scale / 2}, normalize=True),
              MassFunction.from_arrays(F, [1, 2, 4], [scale, scale / 2, scale / 2], normalize=True)):
        assert m.isclose(want, atol=1e-15 if scale > 1e-300 else 0.1)  # subnormal inputs carry few digits
    with pytest.raises(ebf.MassError, match="sum to inf"):
        MassFunction(F, {"a": 1e308, "b": 1e308})


def test_simple_weight_and_sequences_are_checked():
    F = Frame("ab")
    for w in ("0.5", float("nan"), 1.5, -0.1, True, 1j):
        with pytest.raises(ebf.MassError, match="weight"):
            MassFunction.simple(F, "a", w)
    with pytest.raises(ebf.MassError, match="sequence"):
        MassFunction.bayesian(F, 3)
    with pytest.raises(ebf.MassError, match="sequence"):
        MassFunction.from_possibility(F, 3)
    with pytest.raises(ebf.MassError, match="real numbers"):
        MassFunction.from_possibility(F, ["1", 1])


def test_method_arguments_are_checked():
    m = MassFunction(Frame("ab"), {"a": 0.5, "ab": 0.5})
    assert m.masses_at([0, 1, 3]).tolist() == [0.0, 0.5, 0.5]
    for bad in (["a"], [1.5], np.array([0.5]), [True]):
        with pytest.raises(ebf.SubsetError, match="integer bitmasks"):
            m.masses_at(bad)
    with pytest.raises(ebf.MassError, match="atol"):
        m.isclose(m, atol="x")
    with pytest.raises(ebf.ParameterError, match="max_denominator"):
        m.to_exact(max_denominator=0)
    assert m.to_exact(max_denominator=4) == MassFunction(Frame("ab"), {"a": Fraction(1, 2), "ab": Fraction(1, 2)})


def test_a_mass_that_underflows_when_normalized_is_dropped():
    """Found by the fuzz suite: {a: 1, b: 1, ab: 5e-324} normalized kept {ab: 0.0} as a focal set."""
    F = Frame("ab")
    m = MassFunction.from_arrays(F, [1, 2, 3], [1.0, 1.0, 5e-324], normalize=True)
    assert len(m) == 2 and np.all(m.masses > 0) and m == MassFunction(F, {"a": 0.5, "b": 0.5})


@settings(max_examples=40)
@given(mass_functions(exact=True))
def test_belief_is_subadditive_eq_2_1(m):
    """bel(A) + bel(Ā) ≤ 1 (Eq. 2.1), with equality for every A iff m is Bayesian (Eq. 2.28: bel = P)."""
    F = m.frame
    slack = [1 - m.bel(A) - m.bel(F.full ^ A) for A in range(F.full + 1)]
    assert all(s >= 0 for s in slack)
    if m.is_normalized:
        assert all(s == 0 for s in slack) == m.is_bayesian
