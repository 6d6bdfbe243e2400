"""Pignistic decisions (Sect. 2.7, Eq. 2.83–2.84) and uncertainty measures (Sect. 2.8, Eq. 2.85–2.89)."""

import math
from fractions import Fraction as Fr

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import ebf
from ebf import Frame, MassFunction
from strategies import NORMALIZED_KINDS, frames, mass_functions, probability_vectors


def H(p, base=2):
    return -sum(x * math.log(x, base) for x in p if x > 0)


# -- pignistic transformation --------------------------------------------------------------------------

@settings(max_examples=40)
@given(mass_functions())
def test_pignistic_eq_2_83_by_definition(m):
    F = m.frame
    betp = ebf.pignistic(m)
    assert list(betp) == list(F.labels)
    k = m.conflict_mass
    for i, lab in enumerate(F.labels):
        want = sum((v / bin(A).count("1") for A, v in m.to_dict().items() if A >> i & 1), Fr(0) if m.exact else 0.0) / (1 - k)
        if m.exact:
            assert betp[lab] == want and isinstance(betp[lab], Fr)
        else:
            assert math.isclose(betp[lab], want, abs_tol=1e-12)
    total = sum(betp.values())
    assert total == 1 if m.exact else math.isclose(total, 1, abs_tol=1e-12)
    assert all(x >= 0 for x in betp.values())
    vec = ebf.pignistic_vector(m)
    assert list(vec) == [betp[lab] for lab in F.labels] if m.exact else np.allclose(vec, list(betp.values()))


@settings(max_examples=30)
@given(mass_functions(kinds=("unnormalized",)))
def test_pignistic_of_unnormalized_divides_by_one_minus_empty_mass(m):
    a, b = ebf.pignistic(m), ebf.pignistic(m.normalize())
    for lab in m.frame:
        assert a[lab] == b[lab] if m.exact else math.isclose(a[lab], b[lab], abs_tol=1e-12)


@settings(max_examples=30)
@given(mass_functions(kind="bayesian"))
def test_pignistic_of_a_bayesian_function_is_itself(m):
    betp = ebf.pignistic(m)
    for i, lab in enumerate(m.frame.labels):
        assert betp[lab] == m[1 << i] if m.exact else math.isclose(betp[lab], m[1 << i], abs_tol=1e-12)


def test_pignistic_and_expected_value_by_hand():
    """m = {a: 1/2, bc: 1/4, abc: 1/4}: BetP(a) = 1/2 + 1/12 = 7/12, BetP(b) = BetP(c) = 1/8 + 1/12 = 5/24.
    With X = (a: 10, b: 0, c: −2): E(X) = 70/12 − 10/24 = 65/12."""
    F = Frame("abc")
    m = MassFunction(F, {"a": Fr(1, 2), "bc": Fr(1, 4), "abc": Fr(1, 4)})
    assert ebf.pignistic(m) == {"a": Fr(7, 12), "b": Fr(5, 24), "c": Fr(5, 24)}
    assert ebf.expected_value(m, {"a": 10, "b": 0, "c": -2}) == Fr(65, 12)
    assert ebf.expected_value(m, [10, 0, -2]) == Fr(65, 12)
    assert math.isclose(ebf.expected_value(m, [10.0, 0.0, -2.0]), 65 / 12)
    assert math.isclose(ebf.expected_value(m.to_float(), [10, 0, -2]), 65 / 12)
    with pytest.raises(ebf.EBFError, match="no value X"):
        ebf.expected_value(m, {"a": 1})
    with pytest.raises(ebf.EBFError, match="expected 3 values"):
        ebf.expected_value(m, [1, 2])
    with pytest.raises(ebf.EBFError, match="finite"):
        ebf.expected_value(m, [1, float("nan"), 0])


@settings(max_examples=30)
@given(mass_functions(), st.data())
def test_expected_value_eq_2_84(m, data):
    x = data.draw(st.lists(st.integers(-10, 10), min_size=m.frame.n, max_size=m.frame.n))
    betp = ebf.pignistic_vector(m)
    want = sum((xi * p for xi, p in zip(x, betp)), Fr(0) if m.exact else 0.0)
    got = ebf.expected_value(m, x)
    assert got == want if m.exact else math.isclose(got, want, abs_tol=1e-12)
    assert min(x) - 1e-12 <= got <= max(x) + 1e-12


# -- Shannon, Hartley, generalized Hartley --------------------------------------------------------------

def test_shannon_entropy_bases():
    assert ebf.shannon_entropy([0.5, 0.5]) == 1.0
    assert math.isclose(ebf.shannon_entropy([0.5, 0.5], base=None), math.log(2))
    assert math.isclose(ebf.shannon_entropy([0.25] * 4, base=4), 1.0)
    assert math.isclose(ebf.shannon_entropy({"a": 0.5, "b": 0.25, "c": 0.25}), 1.5)
    assert math.isclose(ebf.shannon_entropy([Fr(1, 2), Fr(1, 4), Fr(1, 4)], base=math.e), 1.5 * math.log(2))
    assert ebf.shannon_entropy([1, 0, 0]) == 0.0 and math.copysign(1, ebf.shannon_entropy([1.0])) == 1
    with pytest.raises(ebf.MassError, match="sum to"):
        ebf.shannon_entropy([0.5, 0.4])
    with pytest.raises(ebf.MassError, match="non-negative"):
        ebf.shannon_entropy([1.5, -0.5])
    with pytest.raises(ebf.EBFError, match="base"):
        ebf.shannon_entropy([1.0], base=1)


@given(probability_vectors(5, exact=False), st.sampled_from([2, 3, math.e, 10, None]))
def test_shannon_entropy_definition(p, base):
    want = -sum(x * math.log(x) for x in p if x > 0) / (math.log(base) if base else 1)
    assert math.isclose(ebf.shannon_entropy(p, base=base), want, rel_tol=1e-12, abs_tol=1e-15)


def test_hartley():
    assert ebf.hartley(8) == 3.0 and ebf.hartley({"a", "b"}) == 1.0 and ebf.hartley(1) == 0.0
    assert math.isclose(ebf.hartley(9, base=3), 2.0)
    with pytest.raises(ebf.EBFError, match="non-empty"):
        ebf.hartley(0)


@given(frames())
def test_generalized_hartley_of_vacuous_and_bayesian(F):
    assert math.isclose(ebf.generalized_hartley(MassFunction.vacuous(F)), math.log2(F.n))
    assert ebf.generalized_hartley(MassFunction.bayesian(F, [Fr(1, F.n)] * F.n)) == 0.0


@given(mass_functions(kinds=NORMALIZED_KINDS))
def test_generalized_hartley_eq_2_87(m):
    want = sum(float(v) * math.log2(bin(A).count("1")) for A, v in m.to_dict().items())
    gh = ebf.generalized_hartley(m)
    assert math.isclose(gh, want, abs_tol=1e-12) and 0 <= gh <= math.log2(m.frame.n) + 1e-12
    assert math.isclose(ebf.generalized_hartley(m, base=None), want * math.log(2), abs_tol=1e-12)


# -- aggregate uncertainty ---------------------------------------------------------------------------------

def compatible(m, P):
    """bel(A) ≤ P(A) for every A ⊆ Θ (P dominates bel)."""
    bel = m.to_dense("bel")
    for A in range(m.frame.full + 1):
        PA = sum((P[i] for i in range(m.frame.n) if A >> i & 1), 0)
        if m.exact and all(isinstance(x, Fr) for x in P):
            if bel[A] > PA:
                return False
        elif bel[A] > PA + 1e-12:
            return False
    return True


@settings(max_examples=60)
@given(mass_functions(kinds=NORMALIZED_KINDS, max_size=5))
def test_aggregate_uncertainty_bounds_and_compatibility_eq_2_88(m):
    dist = ebf.aggregate_uncertainty_distribution(m)
    P = [dist[lab] for lab in m.frame.labels]
    if m.exact:
        assert all(isinstance(x, Fr) for x in P) and sum(P) == 1
    else:
        assert math.isclose(sum(P), 1, abs_tol=1e-12)
    assert compatible(m, P)
    au = ebf.aggregate_uncertainty(m)
    assert math.isclose(au, H([float(x) for x in P]), abs_tol=1e-12)
    assert ebf.pignistic_entropy(m) <= au + 1e-12  # BetP is compatible, so H(BetP) ≤ AU
    assert au <= math.log2(m.frame.n) + 1e-12
    assert ebf.generalized_hartley(m) <= au + 1e-12  # AU ≥ GH (Klir)
    assert math.isclose(ebf.aggregate_uncertainty(m, base=None), au * math.log(2), abs_tol=1e-12)
    if m.exact:  # the float algorithm (tolerant tie-breaking) finds the same maximum
        assert math.isclose(ebf.aggregate_uncertainty(m.to_float()), au, abs_tol=1e-9)


@settings(max_examples=40)
@given(mass_functions(kinds=NORMALIZED_KINDS, max_size=4), st.data())
def test_no_compatible_distribution_has_more_entropy_than_au(m, data):
    """Random compatible P: every focal set's mass is split among its elements at random (and, for
    extreme points of the credal set, given entirely to one element)."""
    au = ebf.aggregate_uncertainty(m)
    for _ in range(5):
        P = [0.0] * m.frame.n
        extreme = data.draw(st.booleans())
        for A, v in m.to_dict().items():
            members = [i for i in range(m.frame.n) if A >> i & 1]
            if extreme:
                P[data.draw(st.sampled_from(members))] += float(v)
            else:
                w = data.draw(st.lists(st.integers(0, 9), min_size=len(members), max_size=len(members)))
                if sum(w) == 0:
                    w = [1] * len(members)
                for i, wi in zip(members, w):
                    P[i] += float(v) * wi / sum(w)
        assert compatible(m, P)
        assert H(P) <= au + 1e-12


@pytest.mark.parametrize("masses", [
    {"a": Fr(1, 2), "abc": Fr(1, 2)},
    {"ab": Fr(1, 3), "bc": Fr(1, 3), "c": Fr(1, 3)},
    {"a": Fr(1, 10), "b": Fr(2, 10), "c": Fr(1, 10), "ab": Fr(3, 10), "bc": Fr(1, 10), "abc": Fr(2, 10)},
    {"a": Fr(3, 5), "bc": Fr(2, 5)},
])
def test_aggregate_uncertainty_is_the_maximum_over_a_fine_grid(masses):
    m = MassFunction("abc", masses)
    au = ebf.aggregate_uncertainty(m)
    N = 120
    i, j = np.meshgrid(np.arange(N + 1), np.arange(N + 1), indexing="ij")
    keep = i + j <= N
    P = np.stack([i[keep], j[keep], N - i[keep] - j[keep]], axis=1) / N
    bel = m.to_dense("bel").astype(float)
    ok = np.ones(len(P), dtype=bool)
    for A in range(8):
        members = [k for k in range(3) if A >> k & 1]
        ok &= P[:, members].sum(axis=1) >= bel[A] - 1e-12
    with np.errstate(divide="ignore", invalid="ignore"):
        ent = -np.where(P > 0, P * np.log2(P), 0.0).sum(axis=1)
    assert ok.any()
    assert ent[ok].max() <= au + 1e-12
    assert ent[ok].max() >= au - 0.05  # and the grid gets close to it


def test_aggregate_uncertainty_by_hand():
    """m = {a: 1/2, abc: 1/2}: P(a) ≥ 1/2, so the maximum is (1/2, 1/4, 1/4) with 1.5 bits, while
    BetP = (2/3, 1/6, 1/6) has ≈ 1.25 bits. m = {ab: 1}: P(c) = 0 forces (1/2, 1/2, 0), 1 bit."""
    F = Frame("abc")
    m = MassFunction(F, {"a": Fr(1, 2), "abc": Fr(1, 2)})
    assert ebf.aggregate_uncertainty_distribution(m) == {"a": Fr(1, 2), "b": Fr(1, 4), "c": Fr(1, 4)}
    assert math.isclose(ebf.aggregate_uncertainty(m), 1.5)
    assert math.isclose(ebf.pignistic_entropy(m), H([2 / 3, 1 / 6, 1 / 6]))
    cat = MassFunction.categorical(F, "ab")
    assert ebf.aggregate_uncertainty_distribution(cat) == {"a": Fr(1, 2), "b": Fr(1, 2), "c": 0}
    assert ebf.aggregate_uncertainty(cat) == 1.0


@given(mass_functions(kind="bayesian"))
def test_aggregate_uncertainty_of_bayesian_is_shannon(m):
    p = [m[1 << i] for i in range(m.frame.n)]
    assert math.isclose(ebf.aggregate_uncertainty(m), ebf.shannon_entropy(p), abs_tol=1e-12)
    dist = ebf.aggregate_uncertainty_distribution(m)
    assert [dist[lab] for lab in m.frame.labels] == p if m.exact else np.allclose(list(dist.values()), p)
    assert ebf.generalized_hartley(m) == 0.0


@given(frames())
def test_aggregate_uncertainty_of_vacuous_is_log_n(F):
    vac = MassFunction.vacuous(F)
    assert math.isclose(ebf.aggregate_uncertainty(vac), math.log2(F.n), abs_tol=1e-12)
    assert math.isclose(ebf.pignistic_entropy(vac), math.log2(F.n), abs_tol=1e-12)
    assert ebf.aggregate_uncertainty_distribution(vac) == {lab: Fr(1, F.n) for lab in F}


def test_uncertainty_measures_need_normalized_input():
    m = MassFunction("ab", {"": Fr(1, 2), "a": Fr(1, 2)})
    for fn in (ebf.aggregate_uncertainty, ebf.aggregate_uncertainty_distribution, ebf.generalized_hartley):
        with pytest.raises(ebf.MassError, match="normalize"):
            fn(m)
    assert ebf.pignistic_entropy(m) == 0.0  # BetP divides by 1 − m(∅)


# -- issue 11: bad input and numeric extremes ------------------------------------------------------------------

def test_pignistic_of_subnormal_non_empty_mass_is_an_accuracy_error():
    """m(∅) = 1, m({a, b}) = 5e-324: the shares m(A)/|A| underflowed to 0 and BetP summed to 0."""
    m = MassFunction("abc", {"": 1.0, "ab": 5e-324})
    with pytest.raises(ebf.AccuracyError, match="subnormal"):
        ebf.pignistic_vector(m)
    tiny = MassFunction("abc", {"": 1.0, "ab": 1e-300, "abc": 1e-300})  # tiny but normal: fine
    p = ebf.pignistic_vector(tiny)
    assert math.isclose(p.sum(), 1.0) and math.isclose(p[0], 0.5 / 2 + 0.5 / 3)


def test_decision_and_uncertainty_reject_bad_input():
    m = MassFunction("abc", {"a": Fr(1, 2), "abc": Fr(1, 2)})
    for bad in (["1", "2", "3"], [True, False, True], [[1], [2], [3]], [1, None, 2]):
        with pytest.raises(ebf.ShapeError):  # strings were parsed, bools read as 0/1
            ebf.expected_value(m, bad)
    with pytest.raises(ebf.ShapeError, match="mapping or a sequence"):
        ebf.expected_value(m, 5)
    with pytest.raises(ebf.SubsetError, match="'z'"):
        ebf.expected_value(m, {"a": 1, "b": 2, "c": 3, "z": 4})
    for fn in (ebf.pignistic, ebf.pignistic_vector, ebf.generalized_hartley, ebf.aggregate_uncertainty,
               ebf.aggregate_uncertainty_distribution, ebf.pignistic_entropy):
        with pytest.raises(ebf.MassError, match="must be an ebf.MassFunction"):
            fn(None)
    for base in (float("nan"), float("inf"), "2", 0, -2, 1, True):
        with pytest.raises(ebf.OptionError, match="base"):  # base=nan returned nan, base=inf returned 0
            ebf.shannon_entropy([0.5, 0.5], base=base)
    for bad in (["0.5", "0.5"], [[0.5, 0.5]], 1.0, [True, False], "ab"):
        with pytest.raises(ebf.MassError):
            ebf.shannon_entropy(bad)
    for bad in (2.0, None, True, [[1], [2]]):
        with pytest.raises(ebf.SubsetError):
            ebf.hartley(bad)
    assert ebf.hartley("abcd") == 2.0 and ebf.hartley(np.int64(8)) == 3.0
