"""Combination rules (Sect. 2.2, Eq. 2.30–2.47): algebraic laws, mass form = product form, hand values."""

import math
from fractions import Fraction as Fr
from functools import reduce

import numpy as np
import pytest
from hypothesis import assume, given, settings, strategies as st

import ebf
from ebf import Frame, MassFunction, TotalConflictError
from ebf import rules as R
from strategies import NORMALIZED_KINDS, conflicting_pairs, frames, mass_function_lists, mass_functions

ASSOCIATIVE = {
    "conjunctive": ebf.conjunctive,
    "dempster": ebf.dempster,
    "disjunctive": ebf.disjunctive,
    "cautious": ebf.cautious,
}
ALL_RULES = dict(ASSOCIATIVE, yager=ebf.yager, dubois_prade=ebf.dubois_prade)


def same(a: MassFunction, b: MassFunction, atol: float = 1e-9) -> bool:
    """Exact equality for exact mass functions, closeness for floats."""
    if a.exact and b.exact:
        return a == b
    return a.isclose(b, atol=atol)


def inputs_for(rule: str, count: int, **kw):
    if rule == "cautious":
        return mass_function_lists(count, kind="nondogmatic", **kw)
    if rule == "dubois_prade":
        return mass_function_lists(count, kinds=NORMALIZED_KINDS, **kw)
    return mass_function_lists(count, **kw)


def no_total_conflict(*ms) -> bool:
    return ebf.conjunctive(*ms)[0] != 1


# -- algebraic laws --------------------------------------------------------------------------------

@pytest.mark.parametrize("rule", sorted(ALL_RULES))
@settings(max_examples=30)
@given(data=st.data())
def test_commutative(rule, data):
    m1, m2 = data.draw(inputs_for(rule, 2))
    if rule == "dempster":
        assume(no_total_conflict(m1, m2))
    f = ALL_RULES[rule]
    assert same(f(m1, m2), f(m2, m1))


@pytest.mark.parametrize("rule", sorted(ASSOCIATIVE))
@settings(max_examples=30)
@given(data=st.data())
def test_associative_and_n_ary_equals_folding(rule, data):
    m1, m2, m3 = data.draw(inputs_for(rule, 3, max_size=4))
    if rule == "dempster":
        assume(no_total_conflict(m1, m2, m3))
    f = ASSOCIATIVE[rule]
    left, right = f(f(m1, m2), m3), f(m1, f(m2, m3))
    assert same(left, right)
    assert same(f(m1, m2, m3), left)
    assert same(ebf.combine([m1, m2, m3], rule), left)
    assert same(reduce(f, [m1, m2, m3]), left)


@settings(max_examples=40)
@given(mass_functions())
def test_vacuous_is_neutral_for_conjunctive_and_dempster(m):
    vac = MassFunction.vacuous(m.frame, exact=m.exact)
    assert same(ebf.conjunctive(m, vac), m, 1e-12) and same(ebf.conjunctive(vac, m), m, 1e-12)
    assert same(ebf.dempster(m, vac), m.normalize(), 1e-12)
    assert same(ebf.disjunctive(m, vac), vac, 1e-12)  # Θ absorbs under ∪


@settings(max_examples=40)
@given(mass_functions(kind="nondogmatic"))
def test_cautious_is_idempotent(m):
    assert same(ebf.cautious(m, m), m)
    assert same(ebf.cautious(m, m, m), m)
    # the vacuous function (all weights 1) is neutral exactly for separable m, all w(A) <= 1
    vac = MassFunction.vacuous(m.frame, exact=m.exact)
    separable = bool(np.all(m.to_dense("w").astype(float) <= 1 + 1e-12))
    assert same(ebf.cautious(m, vac), m) == separable


def test_vacuous_is_not_neutral_for_cautious_on_a_non_separable_function():
    """m = {a, b, ab: 1/3 each}: q(a) = q(b) = 2/3, q(ab) = 1/3, so w(a) = w(b) = 1/2 and
    w(∅) = q(a) q(b) / (q(∅) q(ab)) = 4/3 > 1. With the vacuous function min(4/3, 1) = 1, leaving
    a^{1/2} ⊙ b^{1/2} = {∅, a, b, ab: 1/4 each}."""
    F = Frame("ab")
    m = MassFunction(F, {"a": Fr(1, 3), "b": Fr(1, 3), "ab": Fr(1, 3)})
    assert list(m.to_dense("w")) == [Fr(4, 3), Fr(1, 2), Fr(1, 2), 1]
    quarter = Fr(1, 4)
    assert ebf.cautious(m, MassFunction.vacuous(F)) == MassFunction(F, {"": quarter, "a": quarter, "b": quarter, "ab": quarter})


# -- mass form = product form -------------------------------------------------------------------------

PAIRS = {
    "conjunctive": (ebf.conjunctive, R.conjunctive_by_masses, R.conjunctive_by_commonalities),
    "dempster": (ebf.dempster, R.dempster_by_masses, R.dempster_by_commonalities),
    "disjunctive": (ebf.disjunctive, R.disjunctive_by_masses, R.disjunctive_by_implicabilities),
    "cautious": (ebf.cautious, R.cautious_by_weights, R.cautious_by_simple_functions),
}


@pytest.mark.parametrize("rule", sorted(PAIRS))
@settings(max_examples=40)
@given(data=st.data())
def test_mass_form_equals_product_form(rule, data):
    count = data.draw(st.sampled_from([2, 3]))
    ms = data.draw(inputs_for(rule, count, max_size=5))
    if rule == "dempster":
        assume(no_total_conflict(*ms))
    public, by_def, by_product = PAIRS[rule]
    a, b, c = public(*ms), by_def(*ms), by_product(*ms)
    assert a.exact == b.exact == c.exact == all(m.exact for m in ms)
    assert same(b, c) and same(a, b) and same(a, c)


@pytest.mark.parametrize("rule", ["conjunctive", "dempster", "disjunctive"])
def test_public_rule_takes_the_dense_path_for_many_focal_sets(rule):
    """With every subset focal the product form is cheaper; it must still equal the mass form."""
    F = Frame("abcde")
    rng = np.random.default_rng(7)
    ms = []
    for _ in range(2):
        w = rng.integers(1, 50, size=1 << F.n)
        w[0] = 0
        ms.append(MassFunction(F, {A: Fr(int(x), int(w.sum())) for A, x in enumerate(w)}))
    assert R._dense_is_cheaper(tuple(ms))
    public, by_def, by_product = PAIRS[rule]
    assert public(*ms) == by_def(*ms) == by_product(*ms)
    floats = [m.to_float() for m in ms]
    assert public(*floats).isclose(by_def(*floats), atol=1e-12)


@settings(max_examples=40)
@given(conflicting_pairs())
def test_highly_conflicting_evidence_product_form_stays_accurate(pair):
    m1, m2 = pair
    k = ebf.conflict_mass(m1, m2)
    assert 0 < 1 - k <= Fr(1, 20) + 1e-12  # only the ε on Θ survives
    a, b = R.dempster_by_masses(m1, m2), R.dempster_by_commonalities(m1, m2)
    assert same(a, b, atol=1e-8)
    assert same(a, m2.normalize(), atol=1e-8)  # Θ ∩ C = C: the survivor is m2 itself


@settings(max_examples=30)
@given(conflicting_pairs(total=True))
def test_flat_contradiction(pair):
    m1, m2 = pair
    assert ebf.conflict(m1, m2) == math.inf
    assert same(ebf.conjunctive(m1, m2), MassFunction(m1.frame, {0: 1 if m1.exact else 1.0}), 1e-12)
    for f in (ebf.dempster, R.dempster_by_masses, R.dempster_by_commonalities):
        with pytest.raises(TotalConflictError, match="conjunctive"):
            f(m1, m2)
    assert ebf.yager(m1, m2).is_vacuous  # all conflict goes to Θ


# -- normalization constant and weight of conflict -------------------------------------------------

@settings(max_examples=40)
@given(mass_function_lists(2, kinds=NORMALIZED_KINDS))
def test_eta_of_commonality_form_eq_2_38_equals_eq_2_32(ms):
    m1, m2 = ms
    q = m1.to_dense("q") * m2.to_dense("q")
    size = 1 << m1.frame.n
    inv_eta = sum(((-1) ** (bin(B).count("1") + 1) * q[B] for B in range(1, size)), Fr(0) if m1.exact else 0.0)
    k = ebf.conflict_mass(m1, m2)
    pairs = sum((v1 * v2 for B, v1 in m1.to_dict().items() for C, v2 in m2.to_dict().items() if B & C == 0),
                Fr(0) if m1.exact else 0.0)
    if m1.exact:
        assert inv_eta == 1 - k and k == pairs
    else:
        assert math.isclose(inv_eta, 1 - k, abs_tol=1e-12) and math.isclose(k, pairs, abs_tol=1e-12)
    if k != 1:  # q_{1⊕2}(A) = η q1(A) q2(A), A ≠ ∅ (2.36)
        qd = ebf.dempster(m1, m2).to_dense("q")
        assert np.allclose(qd[1:].astype(float), (q[1:] / inv_eta).astype(float), atol=1e-12)


@settings(max_examples=40)
@given(mass_function_lists(3, kinds=NORMALIZED_KINDS, max_size=4))
def test_weight_of_conflict_is_additive_eq_2_34(ms):
    m1, m2, m3 = ms
    assume(no_total_conflict(m1, m2, m3))
    lhs = ebf.conflict(m1, m2, m3)
    rhs = ebf.conflict(m1, m2) + ebf.conflict(ebf.dempster(m1, m2), m3)
    assert math.isclose(lhs, rhs, rel_tol=1e-9, abs_tol=1e-12)
    k = ebf.conflict_mass(m1, m2)
    assert math.isclose(ebf.conflict(m1, m2), -math.log(1 - k), abs_tol=1e-12)
    assert math.isclose(ebf.conflict(m1, m2, base=2), -math.log2(1 - k), abs_tol=1e-12)
    assert ebf.conflict(m1, m2) >= 0


# -- Yager and Dubois–Prade -----------------------------------------------------------------------

@settings(max_examples=40)
@given(st.data())
def test_yager_equals_dubois_prade_on_two_element_frames(data):
    F = data.draw(frames(2, 2))
    exact = data.draw(st.booleans())
    ms = [data.draw(mass_functions(F, exact=exact, kinds=NORMALIZED_KINDS)) for _ in range(2)]
    assert same(ebf.yager(*ms), ebf.dubois_prade(*ms), 1e-12)


@settings(max_examples=30)
@given(mass_function_lists(3, kinds=NORMALIZED_KINDS, max_size=4))
def test_yager_and_dubois_prade_n_ary_definitions(ms):
    conj = ebf.conjunctive(*ms)
    y = ebf.yager(*ms)
    full = conj.frame.full
    for A in range(1, full + 1):
        expected = conj[A] + (conj[0] if A == full else 0)
        assert y[A] == expected if y.exact else math.isclose(y[A], expected, abs_tol=1e-12)
    assert y.is_normalized
    # Dubois–Prade: each triple gives its product to the joint intersection, or the union if that is empty
    dp = ebf.dubois_prade(*ms)
    expected = {}
    for B, v1 in ms[0].to_dict().items():
        for C, v2 in ms[1].to_dict().items():
            for D, v3 in ms[2].to_dict().items():
                target = (B & C & D) or (B | C | D)
                expected[target] = expected.get(target, 0) + v1 * v2 * v3
    for A in range(full + 1):
        if dp.exact:
            assert dp[A] == expected.get(A, 0)
        else:
            assert math.isclose(dp[A], expected.get(A, 0.0), abs_tol=1e-12)


# -- hand-computed cases ---------------------------------------------------------------------------

def test_zadeh_example():
    F = Frame("abc")
    m1 = MassFunction(F, {"a": Fr(99, 100), "b": Fr(1, 100)})
    m2 = MassFunction(F, {"c": Fr(99, 100), "b": Fr(1, 100)})
    assert ebf.dempster(m1, m2) == MassFunction(F, {"b": 1})
    conj = ebf.conjunctive(m1, m2)
    assert conj == MassFunction(F, {"": Fr(9999, 10000), "b": Fr(1, 10000)})
    assert ebf.yager(m1, m2) == MassFunction(F, {"abc": Fr(9999, 10000), "b": Fr(1, 10000)})
    # Dubois–Prade: a∩c -> ac (99²), a∩b -> ab, b∩c -> bc (99 each), b∩b -> b
    assert ebf.dubois_prade(m1, m2) == MassFunction(
        F, {"ac": Fr(9801, 10000), "ab": Fr(99, 10000), "bc": Fr(99, 10000), "b": Fr(1, 10000)})
    fl = ebf.dempster(m1.to_float(), m2.to_float())
    assert fl["b"] == 1.0 and len(fl) == 1
    assert math.isclose(ebf.conflict(m1, m2), math.log(10000))


def test_hand_computed_rules_on_one_pair():
    """m1 = {a: 1/2, bc: 1/4, abc: 1/4}, m2 = {b: 1/2, ab: 1/4, abc: 1/4}.

    Intersections (product): a∩b=∅ 1/4, a∩ab=a 1/8, a∩abc=a 1/8, bc∩b=b 1/8, bc∩ab=b 1/16,
    bc∩abc=bc 1/16, abc∩b=b 1/8, abc∩ab=ab 1/16, abc∩abc=abc 1/16.
    conjunctive: ∅ 1/4, a 1/4, b 5/16, bc 1/16, ab 1/16, abc 1/16; K = 1/4.
    Dempster: divide the rest by 3/4: a 1/3, b 5/12, bc 1/12, ab 1/12, abc 1/12.
    Yager: ∅'s 1/4 to Θ: abc 5/16.  Dubois–Prade: the pair (a, b) gives 1/4 to ab: ab 5/16.
    Unions: ab 1/4 + 1/8, abc 1/8 + 1/16 + 1/16 + 1/4, bc 1/8: disjunctive ab 3/8, bc 1/8, abc 1/2.
    """
    F = Frame("abc")
    m1 = MassFunction(F, {"a": Fr(1, 2), "bc": Fr(1, 4), "abc": Fr(1, 4)})
    m2 = MassFunction(F, {"b": Fr(1, 2), "ab": Fr(1, 4), "abc": Fr(1, 4)})
    conj = {"": Fr(1, 4), "a": Fr(1, 4), "b": Fr(5, 16), "bc": Fr(1, 16), "ab": Fr(1, 16), "abc": Fr(1, 16)}
    assert ebf.conjunctive(m1, m2) == MassFunction(F, conj)
    assert ebf.conflict_mass(m1, m2) == Fr(1, 4)
    assert math.isclose(ebf.conflict(m1, m2), math.log(Fr(4, 3)))
    assert ebf.dempster(m1, m2) == MassFunction(F, {"a": Fr(1, 3), "b": Fr(5, 12), "bc": Fr(1, 12), "ab": Fr(1, 12), "abc": Fr(1, 12)})
    assert ebf.yager(m1, m2) == MassFunction(F, {"a": Fr(1, 4), "b": Fr(5, 16), "bc": Fr(1, 16), "ab": Fr(1, 16), "abc": Fr(5, 16)})
    assert ebf.dubois_prade(m1, m2) == MassFunction(F, {"a": Fr(1, 4), "b": Fr(5, 16), "bc": Fr(1, 16), "ab": Fr(5, 16), "abc": Fr(1, 16)})
    assert ebf.disjunctive(m1, m2) == MassFunction(F, {"ab": Fr(3, 8), "bc": Fr(1, 8), "abc": Fr(1, 2)})
    for rule, fn in ALL_RULES.items():
        if rule != "cautious":
            assert fn(m1.to_float(), m2.to_float()).isclose(fn(m1, m2), atol=1e-15), rule


def test_hand_computed_cautious():
    """Simple functions a^{1/2} and ab^{1/3}: the weights differ on different sets, so the cautious
    combination is their conjunctive one, a^{1/2} ⊙ ab^{1/3}: a 1/2·2/3 + 1/2·1/3 = 1/2, ab 1/2·2/3 = 1/3,
    Θ 1/2·1/3 = 1/6. For a^{1/2} and a^{1/4} the minimum weight wins: the result is a^{1/4}, not the
    conjunctive a^{1/8}."""
    F = Frame("abc")
    a2, ab3 = MassFunction.simple(F, "a", Fr(1, 2)), MassFunction.simple(F, "ab", Fr(1, 3))
    expected = MassFunction(F, {"a": Fr(1, 2), "ab": Fr(1, 3), "abc": Fr(1, 6)})
    assert ebf.cautious(a2, ab3) == expected == ebf.conjunctive(a2, ab3)
    a4 = MassFunction.simple(F, "a", Fr(1, 4))
    assert ebf.cautious(a2, a4) == a4
    assert ebf.conjunctive(a2, a4) == MassFunction.simple(F, "a", Fr(1, 8))
    assert R.cautious_by_simple_functions(a2, a4) == a4


def test_non_separable_cautious_has_a_weight_above_one():
    """A mass function with w(A) > 1 (not a combination of simple support functions)."""
    F = Frame("ab")
    m = MassFunction(F, {"a": Fr(1, 2), "b": Fr(1, 4), "ab": Fr(1, 4)})
    w = m.to_dense("w")
    # q: a 3/4, b 1/2, ab 1/4; w(a) = q(ab)/q(a) = 1/3, w(b) = 1/2, w(∅) = q(a)q(b)/(q(∅)q(ab)) = 3/2
    assert list(w) == [Fr(3, 2), Fr(1, 3), Fr(1, 2), 1]
    assert ebf.cautious(m, m) == m == R.cautious_by_simple_functions(m, m)


def test_combine_dispatch():
    F = Frame("ab")
    m = MassFunction(F, {"a": Fr(1, 2), "ab": Fr(1, 2)})
    assert ebf.combine([m]) is m
    assert ebf.combine([m, m]) == ebf.dempster(m, m)
    assert ebf.combine([m, m], "yager") == ebf.yager(m, m)
    with pytest.raises(ebf.OptionError, match="unknown rule='bogus'; use one of 'conjunctive'"):
        ebf.combine([m, m], "bogus")
    with pytest.raises(ebf.MassError, match="must be an ebf.MassFunction, got str"):
        ebf.conjunctive(m, "not a mass function")
    with pytest.raises(ebf.MassError, match="at least one mass function"):
        ebf.combine([])
    with pytest.raises(ebf.MassError, match="iterable of mass functions"):
        ebf.combine(3)
    with pytest.raises(ebf.MassError, match="must be an ebf.MassFunction"):
        ebf.combine([m, "x"], "yager")


def test_weight_of_conflict_beyond_the_float_range():
    """Exact K = 1 − (2ε² − ε⁴) with ε = 10^-200: 1 − K underflows as a float, Con does not.

    m1 = {a: 1 − ε, ab: ε}, m2 = {b: 1 − ε, ab: ε}; m1 ⊙ m2 ⊙ m1 ⊙ m2 keeps a non-empty set iff no copy
    of m1 picked a or no copy of m2 picked b: probability 2ε² − ε⁴, so Con ≈ 400 ln 10 − ln 2."""
    F = Frame("ab")
    eps = Fr(1, 10**200)
    m1, m2 = MassFunction(F, {"a": 1 - eps, "ab": eps}), MassFunction(F, {"b": 1 - eps, "ab": eps})
    assert ebf.conflict_mass(m1, m2, m1, m2) == 1 - (2 * eps**2 - eps**4)
    assert math.isclose(ebf.conflict(m1, m2, m1, m2), 400 * math.log(10) - math.log(2), rel_tol=1e-12)
    assert ebf.conflict(m1, m1) == 0.0


def test_mixed_exact_and_float_inputs_give_float_results():
    F = Frame("abc")
    exact = MassFunction(F, {"a": Fr(1, 2), "abc": Fr(1, 2)})
    fl = MassFunction(F, {"ab": 0.25, "c": 0.25, "abc": 0.5})
    for name, fn in ALL_RULES.items():
        mixed = fn(exact, fl)
        assert not mixed.exact, name
        assert mixed.isclose(fn(exact.to_float(), fl), atol=1e-15), name


# -- near-total conflict on the dense path (lead) ----------------------------------------------------

def _dense_high_conflict_pair(eps: float, n: int = 10):
    """m1 on the subsets without element 0; m2 almost all on {0}, eps spread over the other sets
    containing 0, so K = 1 − O(eps) and the inputs have enough focal sets for the dense form."""
    rng = np.random.default_rng(1)
    F = ebf.Frame("abcdefghij"[:n])
    v = np.zeros(1 << n)
    without = [A for A in range(1, 1 << n) if not A & 1]
    v[without] = rng.random(len(without))
    w = np.zeros(1 << n)
    with_0 = [A for A in range(3, 1 << n) if A & 1]
    w[with_0] = rng.random(len(with_0))
    w *= eps / w.sum()
    w[1] = 1 - eps
    return ebf.MassFunction.from_dense(F, v / v.sum()), ebf.MassFunction.from_dense(F, w)


@pytest.mark.parametrize("eps", [1e-3, 1e-9, 1e-11])
def test_dempster_stays_accurate_under_near_total_conflict(eps):
    m1, m2 = _dense_high_conflict_pair(eps)
    assert ebf.rules._dense_is_cheaper((m1, m2))  # the dense form is the one the cost model picks
    assert len(m2) == 512  # from_dense keeps the tiny masses it was given ("m": atol = 0)
    fast, oracle = ebf.dempster(m1, m2), ebf.dempster_by_masses(m1, m2)
    assert len(fast) == len(oracle)
    assert fast.isclose(oracle, atol=1e-12)


def test_dempster_refuses_rather_than_losing_masses(monkeypatch):
    m1, m2 = _dense_high_conflict_pair(1e-9)
    monkeypatch.setattr(ebf.rules, "MAX_FALLBACK_PAIRS", 0)
    with pytest.raises(ebf.AccuracyError, match="to_exact"):
        ebf.dempster(m1, m2)
    exact = ebf.dempster(m1.to_exact(), m2.to_exact())  # the exact route the message names
    assert exact.to_float().isclose(ebf.dempster_by_masses(m1, m2), atol=1e-12)


# -- issue 11: accuracy at the extremes ----------------------------------------------------------------

F12 = Frame("abcdefghijkl")
#: three parts of a 12-element frame that meet pairwise but have no common element
PARTS12 = (0x0FF, 0xFF0, 0xF0F)


def _three_sources_near_total_conflict(eps: float, k: int = 60, seed: int = 0):
    """Three sources, each with k focal sets inside its part and eps on Θ: 1 − K ≈ 2 eps, and enough
    focal sets for the dense form to be the one the cost model picks."""
    rng = np.random.default_rng(seed)
    out = []
    for part in PARTS12:
        subs = np.array([s for s in range(1, F12.full + 1) if s & ~part == 0])
        idx = rng.choice(len(subs), size=k, replace=False)
        w = rng.random(k)
        w = w / w.sum() * (1 - eps)
        out.append(MassFunction.from_arrays(F12, np.append(subs[idx], F12.full), np.append(w, eps), normalize=True))
    return out


def _exact_con(ms) -> float:
    rest = 1 - ebf.conjunctive_by_masses(*[m.to_exact() for m in ms])[0]
    return math.log(rest.denominator) - math.log(rest.numerator)


@pytest.mark.parametrize("eps", [1e-3, 8.5e-12, 5e-13, 5e-17, 1e-300])
def test_conflict_is_accurate_under_near_total_conflict(eps):
    """Before: inf at 1 − K = 1.7e-11 (here eps = 8.5e-12), 2e-5 and 0.19 nats off at 1e-12 and 1e-16."""
    ms = _three_sources_near_total_conflict(eps)
    assert R._dense_is_cheaper(tuple(ms))
    assert math.isclose(ebf.conflict(*ms), _exact_con(ms), rel_tol=1e-13)
    assert math.isclose(ebf.conflict(*ms, base=2), _exact_con(ms) / math.log(2), rel_tol=1e-13)


def test_conflict_when_only_the_dense_form_is_affordable(monkeypatch):
    monkeypatch.setattr(ebf.rules, "MAX_FALLBACK_PAIRS", 0)
    ms = _three_sources_near_total_conflict(1e-2)  # 1 − K ≈ 0.02: the dense form resolves it
    assert math.isclose(ebf.conflict(*ms), _exact_con(ms), rel_tol=1e-10)
    with pytest.raises(ebf.AccuracyError, match="to_exact"):
        ebf.conflict(*_three_sources_near_total_conflict(1e-11))


@pytest.mark.parametrize("base", [1, 1.0, 0, -2.0, float("nan"), float("inf"), "2", True, [2]])
def test_conflict_rejects_a_bad_base(base):
    F = Frame("ab")
    m = MassFunction(F, {"a": 0.5, "ab": 0.5})
    with pytest.raises(ebf.ParameterError, match="base"):
        ebf.conflict(m, m, base=base)
    assert ebf.conflict(m, MassFunction(F, {"b": 0.5, "ab": 0.5}), base=2) == pytest.approx(-math.log2(0.75))


@pytest.mark.parametrize("eps", [1e-5, 8.5e-12, 5e-13, 5e-17])
def test_dense_conjunctive_keeps_the_non_empty_masses(eps):
    """Before: the dense conjunctive dropped every non-empty mass near 1 − K ≈ 1e-11 and normalize()
    then called the sources flatly contradictory."""
    ms = _three_sources_near_total_conflict(eps)
    oracle = ebf.dempster_by_masses(*[m.to_exact() for m in ms]).to_float()
    conj = ebf.conjunctive(*ms)
    assert conj.normalize().isclose(oracle, atol=1e-12)
    assert ebf.dempster(*ms).isclose(oracle, atol=1e-12)


@pytest.mark.parametrize("eps", [8.5e-12, 5e-13, 5e-17, 1e-300])
def test_the_commonality_forms_keep_small_non_empty_masses(eps):
    """Before: the commonality form dropped every non-empty mass below 1e-12 (and normalizing a partial
    survivor set was off by 0.9); under near-total conflict those masses come from small commonalities
    and are accurate far below 1e-12, so they are kept."""
    ms = _three_sources_near_total_conflict(eps)
    oracle = ebf.dempster_by_masses(*[m.to_exact() for m in ms]).to_float()
    assert R.conjunctive_by_commonalities(*ms).normalize().isclose(oracle, atol=1e-12)
    assert R.dempster_by_commonalities(*ms).isclose(oracle, atol=1e-12)


def test_public_conjunctive_refuses_when_the_pairwise_fallback_is_too_large(monkeypatch):
    monkeypatch.setattr(ebf.rules, "MAX_FALLBACK_PAIRS", 0)
    with pytest.raises(ebf.AccuracyError, match="to_exact"):
        ebf.conjunctive(*_three_sources_near_total_conflict(5e-13))


def test_dense_flat_contradiction_is_still_exact():
    """Truly contradictory inputs on the dense path: m(∅) = 1, Con = inf, Dempster undefined."""
    rng = np.random.default_rng(3)
    parts = (0x00F, 0x0F0, 0xF00)
    ms = []
    for part in parts:
        subs = np.array([s for s in range(1, F12.full + 1) if s & ~part == 0])
        w = rng.random(subs.size)
        ms.append(MassFunction.from_arrays(F12, subs, w, normalize=True))
    ms = ms + [ms[0]] * 40  # enough pairs for the dense form
    assert R._dense_is_cheaper(tuple(ms))
    assert ebf.conjunctive(*ms).isclose(MassFunction(F12, {0: 1.0}), atol=1e-12)
    assert ebf.conflict(*ms) == math.inf
    with pytest.raises(TotalConflictError):
        ebf.dempster(*ms)


def test_dempster_whose_products_underflow():
    """Products of ε = 1e-170 masses fall below 1e-324. Before: TotalConflictError claiming every
    intersection is empty. Exact: each of a, b, c keeps ε²(1 − ε) of the mass, Θ keeps ε³."""
    F = Frame("abc")
    eps = 1e-170
    ms = [MassFunction(F, {x: 1 - eps, "abc": eps}) for x in "abc"]
    for rule in (ebf.dempster, R.dempster_by_masses):
        m = rule(*ms)
        assert m.isclose(MassFunction(F, {"a": 1 / 3, "b": 1 / 3, "c": 1 / 3}), atol=1e-15)
        assert m["abc"] == pytest.approx(eps / 3, rel=1e-12)
    assert ebf.conflict(*ms) == pytest.approx(340 * math.log(10) - math.log(3), rel=1e-14)
    # the float route agrees with the exact one on the representable part
    ex = ebf.dempster(*[m.to_exact() for m in ms]).to_float()
    assert ex.isclose(ebf.dempster(*ms), atol=1e-15)


def test_cautious_overflow_is_an_accuracy_error():
    """m(Θ) = 1e-40 on five elements: the float products of weights overflow. Before: "the m vector
    contains NaN". Now AccuracyError naming the exact route, which works."""
    F = Frame("abcde")
    rng = np.random.default_rng(0)
    v = rng.random(32)
    v[0] = v[-1] = 0
    v = v / v.sum() * (1 - 1e-40)
    v[-1] = 1e-40
    m1, m2 = MassFunction.from_dense(F, v), MassFunction(F, {"a": 0.5, "abcde": 0.5})
    for rule in (ebf.cautious, R.cautious_by_weights):
        with pytest.raises(ebf.AccuracyError, match=r"float range.*to_exact"):
            rule(m1, m2)
    exact = ebf.cautious(m1.to_exact(), m2.to_exact())
    assert exact == R.cautious_by_simple_functions(m1.to_exact(), m2.to_exact())


def test_float_conflict_mass_stays_in_the_unit_interval():
    """Found by the fuzz suite: float K came out as 1 + 2 ulp (m2's masses sum to 1 + ulp)."""
    F = Frame("abc")
    m1 = MassFunction.from_arrays(F, [1, 7], [1.0, 1e-17])
    m2 = MassFunction.from_arrays(F, [2, 4, 6], [0.0049751243781094535, 0.49751243781094534, 0.49751243781094534])
    assert ebf.conjunctive(m1, m2)[0] > 1  # the rounding the clip guards against
    assert ebf.conflict_mass(m1, m2) == 1.0


def test_cautious_by_simple_functions_leaves_no_negative_rounding_noise():
    """Found by the fuzz suite: m ∧ m for m = {a: 1 − 2e-13, b: 1e-13, ab: 1e-13} kept m(∅) = −1.1e-16."""
    F = Frame("ab")
    m = MassFunction.from_arrays(F, [1, 2, 3], [1 - 2e-13, 1e-13, 1e-13])
    for rule in (R.cautious_by_simple_functions, R.cautious_by_weights, ebf.cautious):
        c = rule(m, m)
        assert np.all(c.masses > 0) and c.isclose(m, atol=1e-12)


def test_cautious_by_simple_functions_refuses_visible_cancellation():
    """Found by the fuzz suite: weights near 1e7 made the float definitional form lose 1.4e-9 of the
    total mass (the sum of the result was 1 − 1.4e-9). The weights form stays accurate."""
    F = Frame("abcd")
    m1 = MassFunction.from_arrays(F, [1, 2, 3, 4, 15], [0.24999999375000015] * 4 + [2.4999999375000013e-08])
    m2 = MassFunction.from_arrays(F, [1, 4, 15], [0.4999999750000013, 0.4999999750000013, 4.999999750000013e-08])
    with pytest.raises(ebf.AccuracyError, match="cautious_by_weights"):
        R.cautious_by_simple_functions(m1, m2)
    exact = ebf.cautious(m1.to_exact(), m2.to_exact())
    assert exact == R.cautious_by_simple_functions(m1.to_exact(), m2.to_exact())
    assert ebf.cautious(m1, m2).isclose(exact.to_float(), atol=1e-13)
