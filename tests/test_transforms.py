"""Representations m, b, bel, pl, q, w and the fast transforms between them (Eq. 2.6–2.18, 2.46)."""

import math
from fractions import Fraction as Fr

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import ebf
from ebf import Frame, MassFunction
from ebf import transforms as T
from strategies import KINDS, mass_functions

REPS = ("m", "b", "bel", "pl", "q")


def dense_close(a, b, atol=1e-12):
    return np.allclose(np.asarray(a, dtype=float), np.asarray(b, dtype=float), rtol=0, atol=atol)


# -- the transforms themselves ------------------------------------------------------------------

@given(st.integers(0, 6), st.data())
def test_zeta_and_mobius_are_inverse_and_match_definitions(n, data):
    v = np.array(data.draw(st.lists(st.integers(-5, 5), min_size=1 << n, max_size=1 << n)), dtype=object)
    v = np.array([Fr(x) for x in v], dtype=object)
    size = 1 << n
    sub = [sum((v[B] for B in range(size) if B & ~A == 0), Fr(0)) for A in range(size)]
    sup = [sum((v[B] for B in range(size) if A & ~B == 0), Fr(0)) for A in range(size)]
    mob = [sum((v[B] * (-1) ** bin(A ^ B).count("1") for B in range(size) if B & ~A == 0), Fr(0)) for A in range(size)]
    assert list(T.subset_zeta(v)) == sub
    assert list(T.superset_zeta(v)) == sup
    assert list(T.subset_mobius(v)) == mob
    assert list(T.subset_mobius(T.subset_zeta(v))) == list(v)
    assert list(T.superset_mobius(T.superset_zeta(v))) == list(v)
    assert list(T.subset_zeta(v.astype(float))) == [float(x) for x in sub]  # integers: exact in floats too
    pos = np.array([Fr(abs(int(x)) + 1, 3) for x in v], dtype=object)
    prod = [math.prod((pos[B] for B in range(size) if A & ~B == 0), start=Fr(1)) for A in range(size)]
    assert list(T.superset_zeta_mul(pos)) == prod
    assert list(T.superset_mobius_mul(T.superset_zeta_mul(pos))) == list(pos)
    assert list(T.subset_mobius_mul(T.subset_zeta_mul(pos))) == list(pos)
    assert list(T.complement_index(n)) == [(size - 1) ^ A for A in range(size)]


def test_transforms_do_not_modify_their_input():
    v = np.arange(8, dtype=float)
    T.subset_zeta(v)
    T.superset_mobius(v)
    assert list(v) == list(range(8))


# -- round trips m -> {b, bel, pl, q, w} -> m -----------------------------------------------------

@settings(max_examples=60)
@given(mass_functions())
def test_round_trips_through_every_representation(m):
    reps = REPS + (() if m.is_dogmatic else ("w",))
    for rep in reps:
        v = m.to_dense(rep)
        assert v.shape == (1 << m.frame.n,)
        back = MassFunction.from_dense(m.frame, v, rep)
        if m.exact:
            assert v.dtype == object and all(isinstance(x, Fr) for x in v)
            assert back == m, rep
        else:
            assert v.dtype == np.float64
            assert back.isclose(m, atol=1e-9), rep


@settings(max_examples=50)
@given(mass_functions(exact=True))
def test_exact_and_float_representations_agree(m):
    """Fraction results are exact and equal the float results within 1e-12."""
    f = m.to_float()
    reps = REPS + (() if m.is_dogmatic else ("w",))
    for rep in reps:
        ve, vf = m.to_dense(rep), f.to_dense(rep)
        if rep == "w":  # weights can be large; compare relatively
            assert np.allclose(ve.astype(float), vf, rtol=1e-9, atol=0), rep
        else:
            assert dense_close(ve, vf), rep


@settings(max_examples=50)
@given(mass_functions())
def test_single_set_methods_agree_with_dense_vectors(m):
    F = m.frame
    dense = {rep: m.to_dense(rep) for rep in REPS}
    for A in range(F.full + 1):
        for rep, fn in (("m", m.__getitem__), ("b", m.b), ("bel", m.bel), ("pl", m.pl), ("q", m.q)):
            got = fn(A)
            if m.exact:
                assert got == dense[rep][A] and isinstance(got, Fr), (rep, A)
            else:
                assert isinstance(got, float) and math.isclose(got, dense[rep][A], abs_tol=1e-12), (rep, A)


@settings(max_examples=40)
@given(mass_functions(kind="nondogmatic", max_size=5))
def test_single_set_w_agrees_with_dense_weights(m):
    w = m.to_dense("w")
    assert w[-1] == 1
    for A in range(m.frame.full):
        if m.exact:
            assert m.w(A) == w[A]
        else:
            assert math.isclose(m.w(A), w[A], rel_tol=1e-9)


@given(mass_functions())
def test_pl_from_b_and_bel_eq_2_12_and_bel_le_pl(m):
    F = m.frame
    b = m.to_dense("b")
    bel, pl = m.to_dense("bel"), m.to_dense("pl")
    for A in range(F.full + 1):
        Ac = F.full ^ A
        via_b = b[F.full] - b[Ac]
        if m.exact:
            assert pl[A] == via_b == m.pl_by_bel(A) == m.pl(A)
            assert bel[A] <= pl[A]
        else:
            assert math.isclose(pl[A], via_b, abs_tol=1e-12) and math.isclose(m.pl_by_bel(A), m.pl(A), abs_tol=1e-12)
            assert bel[A] <= pl[A] + 1e-12
    assert bel[0] == 0 and pl[0] == 0  # (2.8), (2.15)
    if m.is_normalized:
        assert bel[F.full] == 1 if m.exact else math.isclose(bel[F.full], 1, abs_tol=1e-12)  # (2.7)
        for A in range(F.full + 1):  # (2.13): pl(A) = 1 - bel(Ā)
            if m.exact:
                assert pl[A] == 1 - bel[F.full ^ A]
            else:
                assert math.isclose(pl[A], 1 - bel[F.full ^ A], abs_tol=1e-12)
    else:
        assert bel[F.full] == 1 - m.conflict_mass if m.exact else math.isclose(bel[F.full], 1 - m.conflict_mass)


@given(mass_functions(kinds=("unnormalized",)))
def test_unnormalized_b_includes_the_empty_set(m):
    b, bel = m.to_dense("b"), m.to_dense("bel")
    k = m.conflict_mass
    assert k > 0 and b[0] == k
    if m.exact:
        assert all(x - y == k for x, y in zip(b, bel))  # b = bel + m(∅)
    else:
        assert np.allclose(b - bel, k, rtol=0, atol=1e-12)


def test_fig_2_1_style_example():
    """The four representations of {a, b} on {a, b, c} (the quantities shaded in Fig. 2.1), by hand.

    m: a 1/10, b 2/10, c 1/10, ab 3/10, bc 1/10, abc 2/10.
    bel(ab) = m(a) + m(b) + m(ab) = 6/10;  pl(ab) = 1 − bel(c) = 9/10;  q(ab) = m(ab) + m(abc) = 5/10.
    """
    F = Frame("abc")
    m = MassFunction(F, {"a": Fr(1, 10), "b": Fr(2, 10), "c": Fr(1, 10), "ab": Fr(3, 10), "bc": Fr(1, 10), "abc": Fr(2, 10)})
    ab = F.mask("ab")
    assert m["ab"] == Fr(3, 10)
    assert m.bel("ab") == m.to_dense("bel")[ab] == Fr(3, 5)
    assert m.pl("ab") == m.to_dense("pl")[ab] == Fr(9, 10)
    assert m.q("ab") == m.to_dense("q")[ab] == Fr(1, 2)
    # whole vectors by hand (index = mask: ∅ a b ab c ac bc abc)
    assert list(m.to_dense("bel")) == [0, Fr(1, 10), Fr(2, 10), Fr(6, 10), Fr(1, 10), Fr(2, 10), Fr(4, 10), 1]
    assert list(m.to_dense("q")) == [1, Fr(6, 10), Fr(8, 10), Fr(5, 10), Fr(4, 10), Fr(2, 10), Fr(3, 10), Fr(2, 10)]
    # pl(A) = 1 − bel(Ā): e.g. pl(ac) = 1 − bel(b) = 8/10, pl(bc) = 1 − bel(a) = 9/10
    assert list(m.to_dense("pl")) == [0, Fr(6, 10), Fr(8, 10), Fr(9, 10), Fr(4, 10), Fr(8, 10), Fr(9, 10), 1]


def test_conjunctive_weights_of_a_simple_function():
    F = Frame("abc")
    m = MassFunction.simple(F, "a", Fr(1, 2))
    assert m.w("a") == Fr(1, 2)
    assert all(m.w(A) == 1 for A in range(7) if A != 1)
    assert list(m.to_dense("w")) == [1, Fr(1, 2), 1, 1, 1, 1, 1, 1]
    assert MassFunction.from_dense(F, m.to_dense("w"), "w") == m


@given(mass_functions(kinds=KINDS))
def test_from_dense_normalize_and_noise(m):
    v = m.to_dense("m")
    if not m.exact:
        noisy = v + np.where(v == 0, 1e-14, 0.0)  # rounding noise below ZERO_TOL is dropped on request
        noisy[-1] -= 1e-14 * np.count_nonzero(v == 0)
        assert MassFunction.from_dense(m.frame, noisy, atol=1e-12).isclose(m, atol=1e-12)
        assert len(MassFunction.from_dense(m.frame, noisy, atol=1e-12)) == len(m)
        # a mass vector is taken as given by default: tiny masses are masses, not noise
        if np.all(noisy >= 0):
            assert len(MassFunction.from_dense(m.frame, noisy)) == 1 << m.frame.n
        else:  # and a tiny negative one is an error, not noise
            with pytest.raises(ebf.MassError, match="negative"):
                MassFunction.from_dense(m.frame, noisy)
    doubled = MassFunction.from_dense(m.frame, v * 2, normalize=True)
    assert doubled == m.normalize() if m.exact else doubled.isclose(m.normalize())


def test_an_empty_vector_is_a_shape_error():
    """Found by the fuzz suite: a length-0 vector raised a bare ValueError (negative shift count)."""
    for fn in (ebf.subset_zeta, ebf.superset_mobius, ebf.subset_mobius_mul):
        with pytest.raises(ebf.ShapeError, match="length 2\\^n"):
            fn([])
