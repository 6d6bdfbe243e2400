"""Discounting, the Euclidean distance, focal-set sampling, and frames beyond 63 elements (object masks)."""

import math
from fractions import Fraction as Fr

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import ebf
from ebf import EBFError, Frame, MassFunction
from strategies import NORMALIZED_KINDS, mass_function_lists, mass_functions


def same(a, b, atol=1e-12):
    return a == b if (a.exact and b.exact) else a.isclose(b, atol=atol)


# -- discounting ----------------------------------------------------------------------------------------

@settings(max_examples=40)
@given(mass_functions(), st.integers(0, 8))
def test_discount_definition_and_limits(m, k):
    alpha = Fr(k, 8) if m.exact else k / 8
    d = ebf.discount(m, alpha)
    assert d.exact == m.exact
    full = m.frame.full
    for A in range(full + 1):
        want = (1 - alpha) * m[A] + (alpha if A == full else 0)
        assert d[A] == want if m.exact else math.isclose(d[A], want, abs_tol=1e-12)
    assert same(ebf.discount(m, 0), m)  # rate 0: identity
    assert ebf.discount(m, 1).is_vacuous  # rate 1: total ignorance
    if 0 < alpha:
        assert not d.is_dogmatic


def test_discount_by_hand_and_float_rate():
    F = Frame("ab")
    m = MassFunction(F, {"a": Fr(3, 4), "b": Fr(1, 4)})
    assert ebf.discount(m, Fr(1, 5)) == MassFunction(F, {"a": Fr(3, 5), "b": Fr(1, 5), "ab": Fr(1, 5)})
    fl = ebf.discount(m, 0.2)
    assert not fl.exact and fl.isclose(MassFunction(F, {"a": 0.6, "b": 0.2, "ab": 0.2}))
    assert ebf.discount(m, 1) == MassFunction.vacuous(F)


# -- Euclidean distance ----------------------------------------------------------------------------------


@pytest.mark.parametrize("rate", ["0.5", 0.5j, np.array([0.5, 0.2]), None, float("inf"), np.bool_(True)])
def test_discount_rejects_rates_that_are_not_real_numbers(rate):
    """Strings and complex numbers raised TypeError, arrays a numpy ValueError."""
    with pytest.raises(ebf.MassError, match="discount rate"):
        ebf.discount(MassFunction.vacuous("ab"), rate)


def test_discount_and_distance_reject_non_mass_functions():
    with pytest.raises(ebf.MassError, match="must be an ebf.MassFunction"):
        ebf.discount(None, 0.5)
    with pytest.raises(ebf.MassError, match="m2 must be an ebf.MassFunction"):
        ebf.euclidean_distance(MassFunction.vacuous("ab"), None)
    m = MassFunction("ab", {"a": Fr(1, 2), "ab": Fr(1, 2)})
    assert ebf.discount(m, np.int64(1)) == MassFunction.vacuous("ab")  # numpy integers are exact rates


@settings(max_examples=40)
@given(mass_function_lists(3))
def test_euclidean_distance_is_a_metric_on_mass_vectors(ms):
    m1, m2, m3 = ms
    d12 = ebf.euclidean_distance(m1, m2)
    assert d12 == ebf.euclidean_distance(m2, m1)
    assert ebf.euclidean_distance(m1, m1) == 0.0
    assert (d12 == 0) == (m1 == m2)
    assert ebf.euclidean_distance(m1, m3) <= d12 + ebf.euclidean_distance(m2, m3) + 1e-12
    dense = np.linalg.norm(m1.to_dense().astype(float) - m2.to_dense().astype(float))
    assert math.isclose(d12, dense, abs_tol=1e-12)
    assert d12 <= math.sqrt(2) + 1e-12


def test_euclidean_distance_by_hand():
    F = Frame("abc")
    assert math.isclose(ebf.euclidean_distance(MassFunction(F, {"a": 1}), MassFunction(F, {"b": 1})), math.sqrt(2))
    m1 = MassFunction(F, {"a": Fr(1, 2), "ab": Fr(1, 2)})
    m2 = MassFunction(F, {"a": Fr(1, 4), "ab": Fr(3, 4)})
    assert math.isclose(ebf.euclidean_distance(m1, m2), math.sqrt(2) / 4)  # sqrt((1/4)² + (1/4)²)


# -- sampling focal sets ----------------------------------------------------------------------------------

def test_sample_frequencies_match_the_masses():
    F = Frame("abcd")
    m = MassFunction(F, {"a": 0.05, "bc": 0.15, "abd": 0.3, "abcd": 0.5})
    K = 20_000
    masks = ebf.sample_focal_sets(m, K, np.random.default_rng(12345), as_masks=True)
    assert masks.shape == (K,) and set(int(x) for x in masks) <= set(int(x) for x in m.masks)
    for A, p in m.to_dict().items():
        freq = np.mean(masks == A)
        sigma = math.sqrt(p * (1 - p) / K)  # binomial standard deviation of one cell of the multinomial
        assert abs(freq - p) <= 5 * sigma, (F.format(A), freq, p)


def test_sample_boolean_matrix_and_reproducibility():
    F = Frame("abc")
    m = MassFunction(F, {"a": Fr(1, 2), "bc": Fr(1, 2)})
    B = ebf.sample_focal_sets(m, 50, np.random.default_rng(3))
    assert B.shape == (50, 3) and B.dtype == bool
    assert all(list(row) in ([True, False, False], [False, True, True]) for row in B)
    again = ebf.sample_focal_sets(m, 50, np.random.default_rng(3))
    assert np.array_equal(B, again)
    assert list(ebf.bool_to_masks(B)) == list(ebf.sample_focal_sets(m, 50, np.random.default_rng(3), as_masks=True))
    assert ebf.sample_focal_sets(m, 0, np.random.default_rng(3)).shape == (0, 3)


@pytest.mark.parametrize("rng", [0, None, np.random.RandomState(0), "seed"])
def test_sampling_rejects_anything_but_a_generator(rng):
    with pytest.raises(EBFError, match="numpy.random.Generator"):
        ebf.sample_focal_sets(MassFunction.vacuous("ab"), 5, rng)


# -- frames over 63 elements: object masks --------------------------------------------------------------
#
# The 70-element frame G is a refinement of the small frame S = {a, …, e}: element s of S becomes a block
# of 14 elements of G (the last block, 56..69, straddles bit 63). A mass function on S refines to G by
# mapping each focal set to the union of its blocks. Belief, plausibility, commonality, the rules and
# conditioning commute with this refinement, which gives an exact oracle computed on the small frame.

S = Frame("abcde")
G = Frame(range(70))
BLOCK = 14


def refine_mask(A: int) -> int:
    return sum(((1 << BLOCK) - 1) << (BLOCK * i) for i in range(S.n) if A >> i & 1)


def refine(m: MassFunction) -> MassFunction:
    return MassFunction(G, {refine_mask(A): v for A, v in m.to_dict().items()})


def inner(X: int) -> int:
    """Blocks lying inside X."""
    return sum(1 << i for i in range(S.n) if refine_mask(1 << i) & ~X == 0)


def outer(X: int) -> int:
    """Blocks meeting X."""
    return sum(1 << i for i in range(S.n) if refine_mask(1 << i) & X)


big_sets = st.lists(st.integers(0, 69), max_size=30).map(lambda xs: sum(1 << x for x in set(xs)))


@settings(max_examples=30)
@given(mass_functions(S, kinds=NORMALIZED_KINDS + ("unnormalized",)), st.lists(big_sets, min_size=3, max_size=3))
def test_big_frame_set_functions_agree_with_the_small_frame(m, Xs):
    big = refine(m)
    assert big.masks.dtype == object and big.exact == m.exact
    assert max(int(x) for x in big.masks) < 1 << 70
    for A in range(S.full + 1):
        assert big[refine_mask(A)] == m[A]
        assert big.bel(refine_mask(A)) == m.bel(A) and big.pl(refine_mask(A)) == m.pl(A)
        assert big.q(refine_mask(A)) == m.q(A) and big.b(refine_mask(A)) == m.b(A)
    for X in Xs + [1 << 69, (1 << 63) | (1 << 64), G.full]:
        # the same focal masses are summed (math.fsum for floats), so even floats agree exactly
        assert big.bel(X) == m.bel(inner(X))
        assert big.pl(X) == m.pl(outer(X))
        assert big.q(X) == m.q(outer(X))
        if m.exact:
            assert big.pl_by_bel(X) == big.pl(X)
        else:
            assert math.isclose(big.pl_by_bel(X), big.pl(X), abs_tol=1e-12)
    assert big.focal_sets() == [G.subset(refine_mask(int(A))) for A in m.masks]
    assert big.is_consonant == m.is_consonant and big.is_dogmatic == m.is_dogmatic


@settings(max_examples=25)
@given(mass_functions(S, exact=True, kinds=NORMALIZED_KINDS), mass_functions(S, exact=True, kinds=NORMALIZED_KINDS))
def test_big_frame_rules_agree_with_the_small_frame(m1, m2):
    b1, b2 = refine(m1), refine(m2)
    assert ebf.rules.conjunctive_by_masses(b1, b2) == refine(ebf.conjunctive(m1, m2)) == ebf.conjunctive(b1, b2)
    assert ebf.disjunctive(b1, b2) == refine(ebf.disjunctive(m1, m2))
    assert ebf.conflict_mass(b1, b2) == ebf.conflict_mass(m1, m2)
    if ebf.conflict_mass(m1, m2) < 1:
        assert ebf.rules.dempster_by_masses(b1, b2) == refine(ebf.dempster(m1, m2)) == ebf.dempster(b1, b2)
    f1, f2 = b1.to_float(), b2.to_float()
    assert ebf.conjunctive(f1, f2).isclose(refine(ebf.conjunctive(m1, m2)).to_float(), atol=1e-12)


@settings(max_examples=25)
@given(mass_functions(S, kinds=NORMALIZED_KINDS), st.integers(1, S.full))
def test_big_frame_conditioning_and_pignistic_agree_with_the_small_frame(m, A):
    big = refine(m)
    assert ebf.condition(big, refine_mask(A), normalize=False) == refine(ebf.condition(m, A, normalize=False))
    if m.pl(A) > 0:
        assert ebf.condition(big, refine_mask(A)) == refine(ebf.condition(m, A))
        assert ebf.conditional_plausibility(big, refine_mask(A), 1 << 69) == ebf.conditional_plausibility(m, A, 1 << 4)
    small = ebf.pignistic_vector(m)
    got = ebf.pignistic(big)
    for x in G:
        want = small[x // BLOCK] / BLOCK
        assert got[x] == want if m.exact else math.isclose(got[x], want, abs_tol=1e-15)


def test_big_frame_by_hand():
    m = MassFunction(G, {frozenset([0, 65, 69]): Fr(1, 2), G.full: Fr(1, 2)})
    assert m[[0, 65, 69]] == Fr(1, 2) and m[[0, 65]] == 0
    assert m.bel([0, 3, 65, 69]) == Fr(1, 2) and m.pl([69]) == 1 and m.pl([5]) == Fr(1, 2) and m.q([65]) == 1
    c = ebf.condition(m, [65, 1])  # {0, 65, 69} -> {65}, Θ -> {1, 65}
    assert c == MassFunction(G, {frozenset([65]): Fr(1, 2), frozenset([1, 65]): Fr(1, 2)})
    betp = ebf.pignistic(m)
    assert betp[65] == Fr(1, 6) + Fr(1, 140) and betp[1] == Fr(1, 140) and sum(betp.values()) == 1
    d = ebf.dempster(m, m)  # {0,65,69}: 1/4 + 2·1/4 = 3/4, Θ: 1/4
    assert d == MassFunction(G, {frozenset([0, 65, 69]): Fr(3, 4), G.full: Fr(1, 4)})
    assert ebf.euclidean_distance(m, d) == pytest.approx(math.sqrt(2) / 4)
    B = ebf.sample_focal_sets(m, 200, np.random.default_rng(0))
    assert B.shape == (200, 70) and set(map(int, ebf.bool_to_masks(B))) <= {int(x) for x in m.masks}
    assert ebf.discount(m, Fr(1, 2))[G.full] == Fr(3, 4)


def test_zero_dimensional_and_unhashable_arrays_are_refused_cleanly():
    """Found by the long fuzz profile: a 0-d array passes isinstance(x, Iterable) but cannot be iterated,
    and an array inside axes made set() raise TypeError."""
    F = Frame("abc")
    m = MassFunction(F, {"a": 0.5, "abc": 0.5})
    P = ebf.product_frame("ab", "xy")
    with pytest.raises(ebf.FrameError):
        ebf.marginalize(MassFunction.vacuous(P), np.array([[0.5, 0.5]]))
    with pytest.raises(ebf.FrameError):
        ebf.marginalize(MassFunction.vacuous(P), np.array(1.0))
    with pytest.raises(ebf.SubsetError):
        ebf.set_conditional({"u": m}, np.array(True))
    with pytest.raises(ebf.ShapeError):
        ebf.expected_value(m, np.array(True))
    with pytest.raises(ebf.ShapeError):
        ebf.run_repetitions(pow, np.array(True), workers=1)
