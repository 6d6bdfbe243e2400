"""Fuzz the second half of the Chapter 2 core: product frames, conditioning, conditional beliefs,
independence, the GBT, decisions, uncertainty measures, discounting, distances and repetitions.

Valid random inputs must satisfy the defining identities (each test names the equations), with the
numeric extremes of issue 11 among them (masses and likelihoods of 1e-300, likelihoods 0 and 1);
random invalid inputs must be refused with an ``ebf.EBFError`` subclass (``call_rejecting``) —
never another exception, never NaN.
"""

from __future__ import annotations

import math
from concurrent.futures import ThreadPoolExecutor
from fractions import Fraction as Fr

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import ebf
from ebf import Frame, MassFunction
from conftest import FUZZ_EXAMPLES, assert_no_nan, call_rejecting, fuzz
from strategies import NORMALIZED_KINDS, frames, mass_functions, product_frames

COVERS = {
    "ebf.ProductFrame", "ebf.product_frame", "ebf.as_product_frame", "ebf.vacuous_extension", "ebf.marginalize",
    "ebf.cylinder", "ebf.rectangle",
    "ebf.is_irrelevant", "ebf.is_non_interactive", "ebf.is_conditionally_non_interactive",
    "ebf.is_cognitively_independent", "ebf.is_conditionally_cognitively_independent",
    "ebf.condition", "ebf.condition_by_combination", "ebf.conditional_plausibility", "ebf.require_mass_function",
    "ebf.set_conditional", "ebf.set_conditional_by_masses", "ebf.set_conditional_bel", "ebf.set_conditional_pl",
    "ebf.f_total",
    "ebf.GBT", "ebf.gbt", "ebf.gbt_posterior", "ebf.gbt_posterior_by_dempster", "ebf.likelihood_vector",
    "ebf.pignistic", "ebf.pignistic_vector", "ebf.expected_value",
    "ebf.shannon_entropy", "ebf.hartley", "ebf.generalized_hartley", "ebf.aggregate_uncertainty",
    "ebf.aggregate_uncertainty_distribution", "ebf.pignistic_entropy",
    "ebf.discount", "ebf.euclidean_distance",
    "ebf.run_repetitions", "ebf.default_workers",
}

TOL = 1e-9

#: anything a careless caller might pass where a number, set, index or mass function belongs
garbage = st.one_of(
    st.none(), st.booleans(), st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=3),
    st.complex_numbers(max_magnitude=2), st.integers(-10**20, 10**20), st.lists(st.floats(allow_nan=True), max_size=4),
    st.lists(st.integers(-2, 4), max_size=4),
    st.sampled_from([np.array([np.nan]), np.array([[0.5, 0.5]]), np.array(True), {"a": 1}, object(), (), [], 1e-300,
                     -1e-300, 1e308, float("nan")]),
)

#: likelihood values including the extremes of issue 11: exactly 0, exactly 1, 1e-300, Fractions
likelihood_values = st.one_of(st.floats(0.0, 1.0), st.sampled_from([0.0, 1.0, 1e-300, 1 - 1e-16, 0, 1]),
                              st.integers(0, 12).map(lambda k: Fr(k, 12)))


def log_fraction(x: Fr) -> float:
    return math.log(x.numerator) - math.log(x.denominator)


def same(a: MassFunction, b: MassFunction, atol: float = TOL) -> bool:
    return a == b if (a.exact and b.exact) else a.isclose(b, atol=atol)


def total(m: MassFunction) -> float:
    return float(sum(m.masses.astype(float)))


@st.composite
def extreme_mass_functions(draw, frame: Frame | None = None):
    """Mass functions with a focal set of mass 1e-300 (or 5e-300) next to one holding the rest."""
    frame = frame or draw(frames(2, 5))
    a, b = draw(st.lists(st.integers(1, frame.full), min_size=2, max_size=2, unique=True))
    tiny = draw(st.sampled_from([1e-300, 5e-300, 1e-200]))
    return MassFunction(frame, {a: tiny, b: 1 - tiny})


any_masses = st.one_of(mass_functions(), extreme_mass_functions())
normalized_masses = st.one_of(mass_functions(kinds=NORMALIZED_KINDS), extreme_mass_functions())


# -- product frames, extension, marginalization (Eq. 2.48–2.53) ------------------------------------------------

@fuzz
@given(product_frames(factors=2, max_total=8), st.integers(0, 1), st.data())
def test_extension_and_marginalization_round_trip(P, axis, data):
    assert ebf.as_product_frame(P) is P and ebf.product_frame(*P.factors) == P
    assert ebf.ProductFrame(*P.factors).shape == P.shape
    factor = P.factors[axis]
    m = data.draw(st.one_of(mass_functions(factor), extreme_mass_functions(factor) if factor.n > 1 else mass_functions(factor)))
    ext = ebf.vacuous_extension(m, P, axis)
    assert ext.exact == m.exact and math.isclose(total(ext), 1.0, abs_tol=TOL)
    assert same(ebf.marginalize(ext, axis), m, atol=0)  # (2.52): marginalize ∘ vacuous_extension = id
    if m.is_normalized:
        assert ebf.marginalize(ext, 1 - axis).is_vacuous  # (2.53): nothing learnt about the other factor
    A = data.draw(st.integers(0, factor.full))
    cyl = ebf.cylinder(P, axis, A)
    assert ext.bel(cyl) == m.bel(A) and ext.pl(cyl) == m.pl(A)  # bel/pl of a cylinder are those of its base
    subsets = [A if i == axis else P.factors[i].full for i in range(2)]
    assert ebf.rectangle(P, subsets) == cyl


@fuzz
@given(product_frames(factors=2, max_total=6), garbage, garbage, garbage)
def test_product_functions_reject_bad_input(P, bad_axes, bad_subset, bad_frame):
    m = MassFunction.vacuous(P)
    for fn, args in ((ebf.marginalize, (m, bad_axes)), (ebf.vacuous_extension, (MassFunction.vacuous(P.factors[0]), P, bad_axes)),
                     (ebf.cylinder, (P, bad_axes, 0)), (ebf.cylinder, (P, 0, bad_subset)),
                     (ebf.rectangle, (P, bad_subset)), (ebf.as_product_frame, (bad_frame,)),
                     (ebf.marginalize, (bad_frame, 0)), (ebf.vacuous_extension, (bad_frame, P, 0)),
                     (ebf.product_frame, (bad_frame, bad_frame)), (ebf.ProductFrame, (bad_frame,))):
        ok, out = call_rejecting(fn, *args)
        if ok and isinstance(out, MassFunction):
            assert math.isclose(total(out), 1.0, abs_tol=TOL)
        elif ok and isinstance(out, int):
            assert 0 <= out <= P.full


# -- independence (Eq. 2.65–2.69) -------------------------------------------------------------------------------

@fuzz
@given(product_frames(factors=2, max_total=6), st.data())
def test_combined_marginals_are_independent(P, data):
    """m_X⊕m_Y (vacuously extended) is non-interactive (2.66), Y is irrelevant to X (2.65) and the
    plausibility factorizes (2.68); exact masses, so the checks are exact."""
    mx = data.draw(mass_functions(P.factors[0], exact=True, kinds=NORMALIZED_KINDS))
    my = data.draw(mass_functions(P.factors[1], exact=True, kinds=NORMALIZED_KINDS))
    joint = ebf.dempster(ebf.vacuous_extension(mx, P, 0), ebf.vacuous_extension(my, P, 1))
    assert ebf.is_non_interactive(joint)
    assert ebf.is_irrelevant(joint, 0, 1) and ebf.is_irrelevant(joint, 1, 0)
    assert ebf.is_cognitively_independent(joint)
    # an arbitrary joint: the checks return a bool (and non-interactive implies cognitively independent)
    m = data.draw(mass_functions(P, kinds=NORMALIZED_KINDS, max_focal=5))
    if ebf.is_non_interactive(m, atol=1e-9):
        assert ebf.is_cognitively_independent(m, atol=1e-9)
    assert isinstance(ebf.is_irrelevant(m), bool)


@fuzz
@given(st.data())
def test_conditionally_independent_joints(data):
    """A joint built as m_X ⊕ m_Y ⊕ m_Z on X×Y×Z is conditionally non-interactive and conditionally
    cognitively independent given Z (Eq. 2.67, 2.69)."""
    P = ebf.product_frame("ab", "xy", "uv")
    parts = [ebf.vacuous_extension(data.draw(mass_functions(P.factors[i], exact=True, kinds=NORMALIZED_KINDS)), P, i)
             for i in range(3)]
    joint = ebf.dempster(*parts)
    given_axis = data.draw(st.integers(0, 2))
    assert ebf.is_conditionally_non_interactive(joint, given=given_axis)
    assert ebf.is_conditionally_cognitively_independent(joint, given=given_axis)


@fuzz
@given(garbage, garbage)
def test_independence_checks_reject_bad_input(bad, bad_atol):
    P = ebf.product_frame("ab", "xy")
    P3 = ebf.product_frame("ab", "xy", "uv")
    m, m3 = MassFunction.vacuous(P), MassFunction.vacuous(P3)
    for fn, args, kwargs in ((ebf.is_irrelevant, (m, bad, 1), {}), (ebf.is_irrelevant, (m,), {"atol": bad_atol}),
                             (ebf.is_non_interactive, (bad,), {}), (ebf.is_non_interactive, (m,), {"atol": bad_atol}),
                             (ebf.is_cognitively_independent, (bad,), {}),
                             (ebf.is_cognitively_independent, (m3,), {}),
                             (ebf.is_conditionally_non_interactive, (m3,), {"given": bad}),
                             (ebf.is_conditionally_non_interactive, (m,), {}),
                             (ebf.is_conditionally_cognitively_independent, (m3,), {"atol": bad_atol}),
                             (ebf.is_conditionally_cognitively_independent, (bad,), {})):
        ok, out = call_rejecting(fn, *args, **kwargs)
        if ok:
            assert isinstance(out, bool)


# -- conditioning (Eq. 2.54–2.58) --------------------------------------------------------------------------------

@fuzz
@given(any_masses, st.data())
def test_condition_agrees_with_combination_and_eq_2_57(m, data):
    A = data.draw(st.integers(0, m.frame.full))
    B = data.draw(st.integers(0, m.frame.full))
    assert ebf.require_mass_function(m) is m
    un = ebf.condition(m, A, normalize=False)
    assert same(un, ebf.condition_by_combination(m, A, normalize=False))
    if m.pl(A) == 0:
        for fn in (lambda: ebf.condition(m, A), lambda: ebf.condition_by_combination(m, A),
                   lambda: ebf.conditional_plausibility(m, A, B)):
            with pytest.raises(ebf.TotalConflictError):
                fn()
        return
    mA = ebf.condition(m, A)
    assert mA.is_normalized and math.isclose(total(mA), 1.0, abs_tol=TOL)
    assert same(mA, ebf.condition_by_combination(m, A))  # (2.54) = (2.55)
    assert all(mask & ~A == 0 for mask in mA.masks.tolist())  # the focal sets lie in A
    got, want = ebf.conditional_plausibility(m, A, B), mA.pl(B)  # (2.57)
    assert got == want if m.exact else math.isclose(got, want, rel_tol=1e-9, abs_tol=1e-12)
    assert float(mA.bel(B)) <= float(mA.pl(B)) + TOL
    C = data.draw(st.integers(0, m.frame.full))  # (2.58): m[A][C] = m[A ∩ C]
    if mA.pl(C) != 0:
        assert same(ebf.condition(mA, C), ebf.condition(m, A & C), atol=1e-9)


@fuzz
@given(garbage, garbage)
def test_conditioning_rejects_bad_input(bad, bad2):
    m = MassFunction("abc", {"a": 0.5, "abc": 0.5})
    for fn, args, kwargs in ((ebf.condition, (bad, "a"), {}), (ebf.condition, (m, bad), {}),
                             (ebf.condition, (m, "a"), {"normalize": bad}),
                             (ebf.condition_by_combination, (m, bad), {}), (ebf.condition_by_combination, (bad, 1), {}),
                             (ebf.conditional_plausibility, (m, bad, bad2), {}),
                             (ebf.conditional_plausibility, (bad, 1, 1), {}),
                             (ebf.require_mass_function, (bad,), {})):
        ok, out = call_rejecting(fn, *args, **kwargs)
        if ok:
            assert_no_nan(out)
    with pytest.raises(ebf.MassError):
        ebf.require_mass_function(bad)


# -- conditional belief functions and the f-total law (Eq. 2.59–2.64) -------------------------------------------

@fuzz
@given(frames(1, 4), st.integers(1, 3), st.booleans(), st.data())
def test_set_conditionals_and_the_f_total_law(F, k, exact, data):
    keys = "uvw"[:k]
    models = {key: data.draw(mass_functions(F, exact=exact, kinds=NORMALIZED_KINDS, max_focal=4)) for key in keys}
    given_keys = data.draw(st.lists(st.sampled_from(keys), min_size=1, max_size=k, unique=True))
    fast = ebf.set_conditional(models, given_keys)
    assert same(fast, ebf.set_conditional_by_masses(models, given_keys))  # (2.59) = (2.60)
    B = data.draw(st.integers(0, F.full))
    bel, pl = ebf.set_conditional_bel(models, given_keys, B), ebf.set_conditional_pl(models, given_keys, B)
    for got, want in ((bel, fast.bel(B)), (pl, fast.pl(B))):  # (2.61), (2.62)
        assert got == want if exact else math.isclose(got, want, abs_tol=1e-9)
    m1, m2 = data.draw(mass_functions(F, exact=exact, kinds=NORMALIZED_KINDS)), models[keys[0]]
    rep = data.draw(st.sampled_from(["m", "b", "bel", "pl", "q"]))
    try:
        want = ebf.dempster(m1, m2).to_dense(rep)
    except ebf.TotalConflictError:
        with pytest.raises(ebf.TotalConflictError):
            ebf.f_total(m1, m2, rep)
        return
    got = ebf.f_total(m1, m2, rep)  # (2.63)–(2.64)
    assert (list(got) == list(want)) if exact else np.allclose(got.astype(float), want.astype(float), atol=1e-9)


@fuzz
@given(garbage, garbage)
def test_conditional_beliefs_reject_bad_input(bad, bad2):
    F = Frame("xy")
    models = {"u": MassFunction.vacuous(F), "v": MassFunction(F, {"x": 1})}
    for fn, args in ((ebf.set_conditional, (bad, "u")), (ebf.set_conditional, (models, bad)),
                     (ebf.set_conditional, ({"u": bad}, "u")), (ebf.set_conditional_by_masses, (models, bad)),
                     (ebf.set_conditional_bel, (models, "uv", bad)), (ebf.set_conditional_pl, (models, bad, "x")),
                     (ebf.set_conditional_pl, ({"u": MassFunction(F, {"": 0.5, "x": 0.5})}, "u", "x")),
                     (ebf.f_total, (models["u"], models["v"], bad)), (ebf.f_total, (bad, models["v"])),
                     (ebf.f_total, (models["u"], bad2))):
        ok, out = call_rejecting(fn, *args)
        if ok:
            assert_no_nan(out)


# -- the generalized Bayesian theorem (Eq. 2.70–2.82) -------------------------------------------------------------

@fuzz
@given(frames(1, 6), st.data())
def test_gbt_identities_with_extreme_likelihoods(F, data):
    lik = data.draw(st.lists(likelihood_values, min_size=F.n, max_size=F.n))
    vec = ebf.likelihood_vector(F, lik)
    exact = all(isinstance(v, (int, Fr)) for v in lik)
    assert (vec.dtype == object) == exact  # exact only if every likelihood is exact
    g = ebf.GBT(F, lik)
    assert g.exact == exact
    if all(v == 0 for v in lik):
        with pytest.raises(ebf.TotalConflictError):
            ebf.gbt(F, lik)
        return
    m = ebf.gbt(F, lik)
    assert m.exact == exact and m.is_normalized and math.isclose(total(m), 1.0, abs_tol=TOL)
    rebuilt = MassFunction(F, dict(zip(m.masks.tolist(), m.masses.tolist())))  # what is flagged exact is exact
    assert rebuilt == m if exact else rebuilt.isclose(m)
    for X in data.draw(st.lists(st.integers(0, F.full), min_size=1, max_size=4)):
        b, p, q, mm = g.bel(X), g.pl(X), g.q(X), g.m(X)
        assert_no_nan([float(b), float(p), float(q), float(mm)])
        assert float(b) <= float(p) + TOL and 0 <= float(b) and float(p) <= 1 + TOL
        for got, want in ((b, m.bel(X)), (p, m.pl(X)), (q, m.q(X)), (mm, m[X])):  # (2.70)–(2.73) = the mass function
            assert got == want if exact else math.isclose(got, want, rel_tol=1e-9, abs_tol=1e-12)
        inside = [Fr(l) for i, l in enumerate(lik) if X >> i & 1]
        want = 0.0 if not inside else -math.inf if 0 in inside else \
            sum(log_fraction(l) for l in inside) - log_fraction(1 - math.prod(1 - Fr(l) for l in lik))
        lq = g.log_q(X)  # log q(X) stays accurate where q(X) itself underflows (l = 1e-300)
        assert lq == want if not math.isfinite(want) else math.isclose(lq, want, rel_tol=1e-9, abs_tol=1e-9)
    sets = np.array([[data.draw(st.booleans()) for _ in range(F.n)] for _ in range(3)])
    for name in ("bel", "pl", "q", "m", "log_q"):  # vectorised queries = one set at a time
        values = getattr(g, name)(sets)
        assert values.shape == (3,)
        one_by_one = [getattr(g, name)(int(sum(1 << i for i in range(F.n) if row[i]))) for row in sets]
        if exact and name != "log_q":
            assert list(values) == one_by_one
        else:
            assert np.allclose(np.asarray(values, dtype=float), np.asarray(one_by_one, dtype=float), rtol=1e-9, atol=1e-12)


BIG = Frame(range(40_000))


@settings(fuzz, max_examples=max(5, FUZZ_EXAMPLES // 5))  # each example is a 40 000-element frame
@given(st.integers(0, 2**32 - 1), st.sampled_from([1e-300, 0.0, 1.0, 0.5]))
def test_gbt_queries_on_a_frame_of_40000_elements(seed, special):
    """Set queries of the GBT on |Θ| = 40 000 (log space): no NaN, bel ≤ pl, pl(Θ) = bel(Θ) = 1 (Eq. 2.71–2.74)."""
    rng = np.random.default_rng(seed)
    lik = rng.uniform(0, 1e-3, size=BIG.n) * rng.integers(0, 2, size=BIG.n)
    lik[rng.integers(0, BIG.n, size=50)] = special
    if not lik.any():
        lik[0] = 0.5
    g = ebf.GBT(BIG, lik)
    sets = rng.random((4, BIG.n)) < rng.uniform(0, 1, size=(4, 1))
    bel, pl, q = g.bel(sets), g.pl(sets), g.q(sets)
    assert_no_nan([bel, pl, q, g.log_q(sets), g.m(sets)])
    assert np.all(bel <= pl + 1e-12) and np.all((0 <= bel) & (pl <= 1))
    full = np.ones((1, BIG.n), dtype=bool)
    assert math.isclose(g.pl(full)[0], 1.0, rel_tol=1e-12) and math.isclose(g.bel(full)[0], 1.0, rel_tol=1e-12)


@fuzz
@given(frames(1, 5), st.data())
def test_gbt_posterior_agrees_with_dempster(F, data):
    """(2.75): the commonality form equals m[y] ⊕ m[e₀]; two observations = their product (2.77–2.78)."""
    prior = data.draw(st.one_of(mass_functions(F, kinds=NORMALIZED_KINDS), extreme_mass_functions(F) if F.n > 1
                                else mass_functions(F)))
    lik = data.draw(st.lists(likelihood_values, min_size=F.n, max_size=F.n))
    lik2 = data.draw(st.lists(likelihood_values, min_size=F.n, max_size=F.n))
    ok1, fast = call_rejecting(ebf.gbt_posterior, prior, lik, lik2)
    ok2, slow = call_rejecting(ebf.gbt_posterior_by_dempster, prior, lik, lik2)
    if ok1 and ok2:
        assert fast.exact == slow.exact == (prior.exact and all(isinstance(v, (int, Fr)) for v in lik + lik2))
        assert math.isclose(total(fast), 1.0, abs_tol=TOL) and fast.is_normalized
        assert same(fast, slow, atol=1e-9)
    elif ok1 or ok2:
        # only floating-point trouble may separate them (underflow of 1e-300 products); never a real conflict
        err = slow if ok1 else fast
        assert isinstance(err, (ebf.AccuracyError, ebf.TotalConflictError))
        exact_prior = prior.to_exact()
        exact_lik = [Fr(v) for v in lik]
        exact_lik2 = [Fr(v) for v in lik2]
        assert ebf.gbt_posterior(exact_prior, exact_lik, exact_lik2).is_normalized  # exactly, it exists
    un = call_rejecting(ebf.gbt_posterior, prior, lik, normalize=False)
    if un[0]:
        assert math.isclose(total(un[1]), 1.0, abs_tol=1e-9)


@fuzz
@given(st.one_of(garbage, st.lists(garbage, min_size=3, max_size=3)), garbage)
def test_gbt_rejects_bad_likelihoods(bad, bad_flag):
    F = Frame("abc")
    prior = MassFunction.vacuous(F)
    for fn, args, kwargs in ((ebf.gbt, (F, bad), {}), (ebf.GBT, (F, bad), {}), (ebf.likelihood_vector, (F, bad), {}),
                             (ebf.gbt_posterior, (prior, bad), {}), (ebf.gbt_posterior_by_dempster, (prior, bad), {}),
                             (ebf.gbt, (F, [0.5, 0.5, 0.5]), {"normalize": bad_flag}),
                             (ebf.gbt_posterior, (bad, [0.5, 0.5, 0.5]), {}),
                             (ebf.GBT(F, [0.5, 0.2, 0.0]).pl, (bad,), {}), (ebf.GBT(F, [0.5, 0.2, 0.0]).log_q, (bad,), {})):
        ok, out = call_rejecting(fn, *args, **kwargs)
        if ok:
            assert_no_nan(out if not isinstance(out, ebf.GBT) else out.likelihoods.astype(float))


# -- decisions and uncertainty (Eq. 2.83–2.89) --------------------------------------------------------------------

@fuzz
@given(any_masses, st.data())
def test_pignistic_and_expected_value(m, data):
    if m.conflict_mass == 1:
        with pytest.raises(ebf.TotalConflictError):
            ebf.pignistic(m)
        return
    p = ebf.pignistic_vector(m)
    d = ebf.pignistic(m)
    assert list(d) == list(m.frame.labels)
    assert (sum(p) == 1) if m.exact else math.isclose(float(p.sum()), 1.0, abs_tol=TOL)  # (2.83)
    mn = m.normalize() if not m.is_normalized else m
    for i, x in enumerate(m.frame.labels):  # bel({x}) ≤ BetP(x) ≤ pl({x}) of the normalized m
        assert float(mn.bel(1 << i)) - TOL <= float(p[i]) <= float(mn.pl(1 << i)) + TOL
    values = data.draw(st.lists(st.one_of(st.integers(-5, 5), st.floats(-1e6, 1e6)), min_size=m.frame.n, max_size=m.frame.n))
    ev = ebf.expected_value(m, values)  # (2.84)
    want = sum(float(v) * float(pi) for v, pi in zip(values, p))
    assert math.isclose(float(ev), want, rel_tol=1e-9, abs_tol=1e-6)
    assert ebf.expected_value(m, dict(zip(m.frame.labels, values))) == ev


@fuzz
@given(normalized_masses)
def test_uncertainty_measures_are_ordered(m):
    """GH ≤ AU, H(BetP) ≤ AU ≤ log2 |Θ| (Eq. 2.85–2.89); the AU distribution dominates bel."""
    n = m.frame.n
    au, gh, hb = ebf.aggregate_uncertainty(m), ebf.generalized_hartley(m), ebf.pignistic_entropy(m)
    assert_no_nan([au, gh, hb])
    assert -TOL <= gh <= au + 1e-7 and hb <= au + 1e-7 and au <= math.log2(n) + TOL
    assert math.isclose(hb, ebf.shannon_entropy(ebf.pignistic(m)), abs_tol=1e-12)
    assert math.isclose(ebf.hartley(n), math.log2(n)) and ebf.hartley(m.frame.labels, base=None) == math.log(n)
    P = ebf.aggregate_uncertainty_distribution(m)
    assert math.isclose(float(sum(P.values())), 1.0, abs_tol=1e-9)
    assert math.isclose(ebf.shannon_entropy(P), au, abs_tol=1e-9)
    probs = np.array([float(P[x]) for x in m.frame.labels])
    for A in range(1, m.frame.full + 1):
        inside = [i for i in range(n) if A >> i & 1]
        assert probs[inside].sum() >= float(m.bel(A)) - 1e-7
    assert math.isclose(ebf.aggregate_uncertainty(m, base=None), au * math.log(2), rel_tol=1e-9, abs_tol=1e-12)


@fuzz
@given(garbage, garbage)
def test_decision_and_uncertainty_reject_bad_input(bad, bad_base):
    m = MassFunction("abc", {"a": 0.5, "abc": 0.5})
    for fn, args in ((ebf.pignistic, (bad,)), (ebf.pignistic_vector, (bad,)), (ebf.expected_value, (m, bad)),
                     (ebf.expected_value, (m, [1, bad, 2])), (ebf.expected_value, (bad, [1, 2, 3])),
                     (ebf.shannon_entropy, (bad,)), (ebf.shannon_entropy, ([0.5, 0.5], bad_base)),
                     (ebf.hartley, (bad,)), (ebf.hartley, (3, bad_base)), (ebf.generalized_hartley, (bad,)),
                     (ebf.generalized_hartley, (m, bad_base)), (ebf.aggregate_uncertainty, (bad,)),
                     (ebf.aggregate_uncertainty, (m, bad_base)), (ebf.aggregate_uncertainty_distribution, (bad,)),
                     (ebf.pignistic_entropy, (bad,)), (ebf.pignistic_entropy, (m, bad_base)),
                     (ebf.generalized_hartley, (MassFunction("ab", {"": 0.5, "a": 0.5}),))):
        ok, out = call_rejecting(fn, *args)
        if ok:
            assert_no_nan(out)
            if isinstance(out, float):
                assert math.isfinite(out)


# -- discounting and the distance -------------------------------------------------------------------------------

@fuzz
@given(any_masses, st.one_of(st.floats(0, 1), st.sampled_from([0, 1, Fr(1, 3), 1e-300, 1 - 1e-16])), st.data())
def test_discount_and_distance(m, rate, data):
    d = ebf.discount(m, rate)
    assert d.exact == (m.exact and isinstance(rate, (int, Fr)))
    assert math.isclose(total(d), 1.0, abs_tol=TOL)
    full = m.frame.full
    for A in m.masks.tolist():
        if A != full:
            want = (1 - rate) * m[A]
            assert d[A] == want if d.exact else math.isclose(float(d[A]), float(want), rel_tol=1e-9, abs_tol=1e-300)
    assert math.isclose(float(d[full]), float((1 - rate) * m[full] + rate), rel_tol=1e-9, abs_tol=1e-15)
    m2 = data.draw(mass_functions(m.frame))
    m3 = data.draw(mass_functions(m.frame))
    d12, d21 = ebf.euclidean_distance(m, m2), ebf.euclidean_distance(m2, m)
    assert d12 == d21 and 0 <= d12 <= math.sqrt(2) + TOL and ebf.euclidean_distance(m, m) == 0
    assert d12 <= ebf.euclidean_distance(m, m3) + ebf.euclidean_distance(m3, m2) + TOL
    assert ebf.euclidean_distance(m, ebf.discount(m, 0)) <= TOL


@fuzz
@given(garbage)
def test_discount_and_distance_reject_bad_input(bad):
    m = MassFunction("abc", {"a": 0.5, "abc": 0.5})
    for fn, args in ((ebf.discount, (m, bad)), (ebf.discount, (bad, 0.5)), (ebf.euclidean_distance, (m, bad)),
                     (ebf.euclidean_distance, (bad, m)), (ebf.euclidean_distance, (m, MassFunction.vacuous("ab")))):
        ok, out = call_rejecting(fn, *args)
        if ok:
            assert_no_nan(out)
            if isinstance(out, MassFunction):
                assert math.isclose(total(out), 1.0, abs_tol=TOL)


# -- independent repetitions --------------------------------------------------------------------------------------

@fuzz
@given(st.lists(st.tuples(st.integers(-5, 5), st.integers(0, 4)), max_size=6), st.integers(1, 3))
def test_run_repetitions_equals_the_serial_loop(runs, workers):
    serial = [pow(*r) for r in runs]
    assert ebf.run_repetitions(pow, runs, workers=1) == serial
    with ThreadPoolExecutor(workers) as pool:
        assert ebf.run_repetitions(pow, runs, pool) == serial
    assert ebf.default_workers() >= 1


def count_args(*args):
    return len(args)


@fuzz
@given(garbage, garbage)
def test_run_repetitions_rejects_bad_input(bad, bad2):
    for args, kwargs in (((bad, [(1, 2)]), {"workers": 1}), ((count_args, bad), {"workers": 1}),
                         ((count_args, [bad]), {"workers": 1}), ((count_args, [(1, 2)]), {"workers": bad}),
                         ((count_args, [(1, 2)], bad), {}), ((count_args, [(1, 2)], bad), {"workers": bad2})):
        ok, out = call_rejecting(ebf.run_repetitions, *args, **kwargs)
        if ok:
            assert isinstance(out, list) and all(isinstance(k, int) for k in out)
