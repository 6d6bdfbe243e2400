"""Fuzz the Chapter 2 core: frames, mass functions, dense transforms, combination rules, validation.

Valid inputs — float masses from 1e-300 to 1, conflicts with 1 − K down to 1e-300, exact Fractions —
must give results that satisfy the defining identities and agree with the exact Fraction forms
(the definitional rule applied to Fraction copies of the inputs). Invalid inputs (NaN, inf, negative,
strings, bools, complex numbers, wrong shapes, unknown options, out-of-range masks) must raise an
``ebf.EBFError`` subclass: never another exception, never NaN. ``AccuracyError`` is an accepted,
honest outcome for float inputs only where floating point truly cannot answer (it names the exact
route, which is then checked to work).
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
from hypothesis import given, strategies as st

import ebf
from conftest import assert_no_nan, call_rejecting, fuzz

COVERS = {
    "ebf.Frame", "ebf.MassFunction", "ebf.as_frame", "ebf.same_frame",
    "ebf.popcount", "ebf.masks_to_bool", "ebf.bool_to_masks", "ebf.mask_dtype",
    "ebf.check_dense_size", "ebf.dense_zeros", "ebf.complement_index", "ebf.transform_inplace",
    "ebf.subset_zeta", "ebf.subset_mobius", "ebf.superset_zeta", "ebf.superset_mobius",
    "ebf.subset_zeta_mul", "ebf.subset_mobius_mul", "ebf.superset_zeta_mul", "ebf.superset_mobius_mul",
    "ebf.conjunctive", "ebf.conjunctive_by_masses", "ebf.conjunctive_by_commonalities",
    "ebf.dempster", "ebf.dempster_by_masses", "ebf.dempster_by_commonalities",
    "ebf.disjunctive", "ebf.disjunctive_by_masses", "ebf.disjunctive_by_implicabilities",
    "ebf.yager", "ebf.dubois_prade",
    "ebf.cautious", "ebf.cautious_by_weights", "ebf.cautious_by_simple_functions",
    "ebf.conflict", "ebf.conflict_mass", "ebf.combine",
    "ebf.check_rng", "ebf.check_option", "ebf.check_count", "ebf.check_real", "ebf.as_finite_array",
    "ebf.as_probability_vector", "ebf.as_likelihoods", "ebf.check_index", "ebf.as_masses",
}

LABELS = "abcde"

#: junk that is not a valid mass, weight, vector entry or option
JUNK_SCALARS = st.one_of(
    st.none(), st.booleans(), st.text(max_size=3), st.complex_numbers(allow_nan=False, max_magnitude=2).filter(lambda z: z.imag != 0),
    st.sampled_from([math.nan, math.inf, -math.inf, -1.0, -1e-300, -5, object()]),
)


def magnitudes() -> st.SearchStrategy[float]:
    """Positive floats spread over 1e-300 .. 1 on a log scale (and the ends themselves)."""
    return st.one_of(st.floats(-300, 0).map(lambda e: 10.0 ** e), st.sampled_from([1e-300, 5e-324, 1e-150, 1.0]))


@st.composite
def float_masses(draw, n: int, min_focal: int = 1, nonempty: bool = True, with_theta: bool | None = None):
    """A float mass function on the first n labels with masses spread over 1e-300 .. 1."""
    F = ebf.Frame(LABELS[:n])
    full = F.full
    lo = 1 if nonempty else 0
    masks = draw(st.lists(st.integers(lo, full), min_size=min_focal, max_size=min(6, full + 1 - lo), unique=True))
    if with_theta and full not in masks:
        masks.append(full)
    if with_theta is False and full in masks and len(masks) > 1:
        masks.remove(full)
    w = [draw(magnitudes()) for _ in masks]
    if nonempty:
        return ebf.MassFunction.from_arrays(F, masks, w, normalize=True)
    total = math.fsum(w)  # keep the mass on ∅: divide by the total instead of normalizing
    return ebf.MassFunction.from_arrays(F, masks, [x / total for x in w])


def exact_copy(m: ebf.MassFunction) -> ebf.MassFunction:
    return m.to_exact()


def close_to_exact(result: ebf.MassFunction, exact: ebf.MassFunction, atol: float) -> bool:
    assert not result.exact and exact.exact
    return result.isclose(exact.to_float(), atol=atol)


def check_identities(m: ebf.MassFunction, normalized: bool | None = None):
    assert_no_nan(m)
    total = sum(m.masses.tolist(), Fraction(0) if m.exact else 0.0)
    assert total == 1 if m.exact else abs(total - 1) <= 1e-9
    assert np.all(m.masses.astype(float) > 0)
    if normalized:
        assert m.is_normalized
    if m.frame.n <= 5:
        bel, pl = m.to_dense("bel"), m.to_dense("pl")
        slack = 0 if m.exact else 1e-12
        assert np.all(bel.astype(float) <= pl.astype(float) + slack)


# -- combination rules: valid inputs against the exact Fraction forms ------------------------------------

RULES = {
    "conjunctive": (ebf.conjunctive, ebf.conjunctive_by_masses, ebf.conjunctive_by_commonalities),
    "disjunctive": (ebf.disjunctive, ebf.disjunctive_by_masses, ebf.disjunctive_by_implicabilities),
    "dempster": (ebf.dempster, ebf.dempster_by_masses, ebf.dempster_by_commonalities),
    "yager": (ebf.yager,),
    "dubois_prade": (ebf.dubois_prade,),
    "cautious": (ebf.cautious, ebf.cautious_by_weights, ebf.cautious_by_simple_functions),
}


@fuzz
@given(st.data())
def test_rules_agree_with_their_exact_forms_at_numeric_extremes(data):
    n = data.draw(st.integers(1, 4))
    k = data.draw(st.integers(2, 3))
    rule = data.draw(st.sampled_from(sorted(RULES)))
    ms = [data.draw(float_masses(n, with_theta=True if rule == "cautious" else None)) for _ in range(k)]
    if rule == "cautious" and any(m.is_dogmatic for m in ms):  # m(Θ) = 5e-324 can vanish on normalization
        for fn in RULES[rule]:
            ok, err = call_rejecting(fn, *ms)
            assert not ok and isinstance(err, ebf.DogmaticError)
        return
    exact = [exact_copy(m) for m in ms]
    oracle_fn = RULES[rule][1] if len(RULES[rule]) > 1 else RULES[rule][0]
    flat = ebf.conjunctive_by_masses(*exact)[0] == 1
    for fn in RULES[rule]:
        if rule == "dempster" and flat:
            ok, err = call_rejecting(fn, *ms)
            assert not ok and isinstance(err, ebf.TotalConflictError)
            continue
        ok, result = call_rejecting(fn, *ms)
        if not ok:  # only an honest accuracy limit is acceptable for valid inputs
            assert isinstance(result, ebf.AccuracyError), (rule, fn.__name__, result)
            assert "exact" in str(result) or "to_exact" in str(result)
            continue
        expected = oracle_fn(*exact)
        assert expected.exact
        check_identities(result, normalized=rule in ("dempster", "yager", "dubois_prade"))
        assert close_to_exact(result, expected, atol=1e-9), (rule, fn.__name__, result, expected.to_float())
    # exact inputs give exact results, equal across the forms
    if not (rule == "dempster" and flat):
        results = [fn(*exact) for fn in RULES[rule]]
        assert all(r.exact and r == results[0] for r in results)
    # combine() dispatches to the same rule
    if not (rule == "dempster" and flat):
        assert ebf.combine(exact, rule) == RULES[rule][0](*exact)


@st.composite
def conflicting_sources(draw):
    """m1 inside P plus ε on Θ, m2 inside Θ \\ P: 1 − K = ε with ε down to 1e-300 (masses down to 1e-300)."""
    n = draw(st.integers(2, 5))
    F = ebf.Frame(LABELS[:n])
    P = draw(st.integers(1, F.full - 1))
    Q = F.full ^ P
    eps = draw(st.one_of(st.floats(-300, -1).map(lambda e: 10.0 ** e), st.sampled_from([1e-300, 1e-200, 1e-16])))

    def inside(part):
        subs = [s for s in range(1, F.full + 1) if s & ~part == 0]
        masks = draw(st.lists(st.sampled_from(subs), min_size=1, max_size=4, unique=True))
        return masks, [draw(magnitudes()) for _ in masks]

    f1, w1 = inside(P)
    f2, w2 = inside(Q)
    t1 = sum(w1)
    w1 = [x / t1 * (1 - eps) for x in w1]
    m1 = ebf.MassFunction.from_arrays(F, f1 + [F.full], w1 + [eps], normalize=True)
    m2 = ebf.MassFunction.from_arrays(F, f2, w2, normalize=True)
    return m1, m2


@fuzz
@given(conflicting_sources(), st.sampled_from([None, 2, 10, math.e]))
def test_dempster_and_conflict_down_to_one_minus_k_of_1e300(pair, base):
    m1, m2 = pair
    e1, e2 = exact_copy(m1), exact_copy(m2)
    rest = 1 - ebf.conflict_mass(e1, e2)
    assert 0 < rest
    con_exact = math.log(rest.denominator) - math.log(rest.numerator)
    if base is not None:
        con_exact /= math.log(base)
    con = ebf.conflict(m1, m2, base=base)
    assert math.isclose(con, con_exact, rel_tol=1e-12), (con, con_exact)
    expected = ebf.dempster_by_masses(e1, e2)
    for fn in (ebf.dempster, ebf.dempster_by_masses):
        m = fn(m1, m2)
        check_identities(m, normalized=True)
        assert close_to_exact(m, expected, atol=1e-12)
    assert ebf.conjunctive(m1, m2).normalize().isclose(expected.to_float(), atol=1e-12)
    k = ebf.conflict_mass(m1, m2)
    assert 0 <= k <= 1 and not math.isnan(k)


# -- combination rules: invalid inputs ---------------------------------------------------------------

@fuzz
@given(st.data())
def test_rules_reject_what_is_not_a_mass_function(data):
    m = data.draw(float_masses(2))
    other = data.draw(st.one_of(JUNK_SCALARS, st.just(ebf.MassFunction.vacuous("xy")), st.just(ebf.Frame("ab")),
                                st.lists(st.floats(0, 1), max_size=3)))
    rule = data.draw(st.sampled_from([f for fs in RULES.values() for f in fs] + [ebf.conflict, ebf.conflict_mass]))
    ok, err = call_rejecting(rule, m, other)
    assert not ok
    ok, err = call_rejecting(ebf.combine, [m, other], data.draw(st.sampled_from(sorted(RULES))))
    assert not ok
    ok, err = call_rejecting(ebf.combine, [m, m], data.draw(st.text(max_size=5)) + "?")
    assert not ok and isinstance(err, ebf.OptionError)
    ok, err = call_rejecting(ebf.conflict, m, m, base=data.draw(st.one_of(JUNK_SCALARS.filter(lambda x: x is not None), st.sampled_from([0, 1, -3.0]))))
    assert not ok and isinstance(err, ebf.ParameterError)
    ok, err = call_rejecting(ebf.same_frame, m, other)
    assert not ok
    ok, err = call_rejecting(ebf.combine, data.draw(st.one_of(st.just([]), JUNK_SCALARS)))
    assert not ok


@fuzz
@given(st.data())
def test_dogmatic_and_unnormalized_inputs(data):
    n = data.draw(st.integers(2, 4))
    dogmatic = data.draw(float_masses(n, with_theta=False, min_focal=1))
    if dogmatic.is_vacuous or not dogmatic.is_dogmatic:
        return
    other = data.draw(float_masses(n, with_theta=True))
    for fn in RULES["cautious"]:
        ok, err = call_rejecting(fn, dogmatic, other)
        assert not ok and isinstance(err, ebf.DogmaticError)
    unnorm = data.draw(float_masses(n, nonempty=False, min_focal=2))
    if not unnorm.is_normalized:
        ok, err = call_rejecting(ebf.dubois_prade, unnorm, other)
        assert not ok and isinstance(err, ebf.MassError)


# -- mass functions ----------------------------------------------------------------------------------------

@fuzz
@given(st.data())
def test_mass_function_identities_and_round_trips(data):
    n = data.draw(st.integers(1, 5))
    m = data.draw(float_masses(n, nonempty=data.draw(st.booleans())))
    exact = m.to_exact()
    check_identities(m)
    check_identities(exact)
    for r in ebf.REPRESENTATIONS:
        if r == "w" and m.is_dogmatic:
            ok, err = call_rejecting(m.to_dense, "w")
            assert not ok and isinstance(err, ebf.DogmaticError)
            continue
        ok, v = call_rejecting(m.to_dense, r)
        if not ok:
            assert isinstance(v, ebf.AccuracyError) and r == "w"
            continue
        assert np.all(np.isfinite(v))
        ve = exact.to_dense(r)
        if r != "w":
            assert np.allclose(v, ve.astype(float), rtol=0, atol=1e-12)
        else:
            assert np.allclose(v, ve.astype(float), rtol=1e-9, atol=0)
        back = ebf.MassFunction.from_dense(m.frame, ve, r)
        assert back == exact
    A = data.draw(st.integers(0, m.frame.full))
    assert math.isclose(m.pl(A), m.pl_by_bel(A), abs_tol=1e-12)
    assert exact.pl(A) == exact.pl_by_bel(A) and exact.bel(A) <= exact.pl(A)
    assert exact.b(A) == exact.bel(A) + exact[0]
    assert exact.bel(A) + exact.bel(m.frame.full ^ A) <= 1  # Eq. (2.1)
    nm = call_rejecting(m.normalize)
    if nm[0]:
        check_identities(nm[1], normalized=True)
        assert nm[1].isclose(exact.normalize().to_float(), atol=1e-12)
    else:
        assert isinstance(nm[1], ebf.TotalConflictError) and exact.bel(m.frame.full) == 0


JUNK_MASS_ARRAYS = st.one_of(
    st.lists(JUNK_SCALARS, min_size=1, max_size=3),
    st.lists(st.one_of(st.floats(0, 1), JUNK_SCALARS), min_size=2, max_size=3).filter(
        lambda xs: any(not isinstance(x, float) or not math.isfinite(x) or x < 0 for x in xs)),
    st.sampled_from([np.array([True, False]), np.array(["0.5", "0.5"]), np.array([0.5 + 1j, 0.5]),
                     np.array([[0.5, 0.5]]), np.array([np.nan, 1.0]), np.array([1e308, 1e308]), "ab", 3]),
)


@fuzz
@given(st.data())
def test_mass_constructors_reject_invalid_input(data):
    F = ebf.Frame("ab")
    junk = data.draw(JUNK_MASS_ARRAYS)
    size = len(junk) if hasattr(junk, "__len__") and not isinstance(junk, str) else 1
    masks = list(range(1, size + 1)) if size <= 3 else [1]
    ok, err = call_rejecting(ebf.MassFunction.from_arrays, F, masks, junk)
    assert not ok
    ok, err = call_rejecting(ebf.MassFunction.from_arrays, F, masks, junk, normalize=True)
    assert not ok or (isinstance(junk, np.ndarray) and junk.dtype == float)  # 1e308s normalize fine
    if ok:
        check_identities(err)
    vec = list(junk) + [0.0] * 4 if isinstance(junk, list) else junk
    ok, err = call_rejecting(ebf.MassFunction.from_dense, F, vec[:4] if isinstance(vec, list) else vec)
    assert not ok
    if isinstance(junk, list):
        ok, err = call_rejecting(ebf.MassFunction, F, dict(zip([1, 2, 3], junk)))
        assert not ok
        two = (junk + [0.5, 0.5])[:2]
        if any(not isinstance(x, float) or not math.isfinite(x) or x < 0 for x in two):  # still junk
            ok, err = call_rejecting(ebf.MassFunction.bayesian, F, two)
            assert not ok
            ok, err = call_rejecting(ebf.MassFunction.from_possibility, F, two)
            assert not ok
    ok, err = call_rejecting(ebf.MassFunction.simple, F, "a", data.draw(JUNK_SCALARS))
    assert not ok or err.is_simple
    bad_masks = data.draw(st.one_of(st.lists(st.one_of(st.integers(4, 10**30), st.integers(-10**30, -1), st.text(max_size=2),
                                                       st.floats(), st.booleans()), min_size=1, max_size=2)))
    ok, err = call_rejecting(ebf.MassFunction.from_arrays, F, bad_masks, [1.0 / len(bad_masks)] * len(bad_masks))
    assert not ok
    ok, err = call_rejecting(ebf.MassFunction.from_dense, F, [0, 0.5, 0.5, 0], data.draw(st.text(max_size=4)))
    assert not ok or err.isclose(ebf.MassFunction(F, {"a": 0.5, "b": 0.5}))
    ok, err = call_rejecting(ebf.MassFunction.from_dense, F, [0, 0.5, 0.5], "m")
    assert not ok


@fuzz
@given(st.one_of(JUNK_SCALARS, st.lists(st.one_of(st.text(max_size=2), st.integers(), st.lists(st.integers(), max_size=1)), max_size=4)),
       st.one_of(JUNK_SCALARS, st.integers(-5, 40), st.text(max_size=3), st.lists(st.text(max_size=1), max_size=3)))
def test_frames_and_subsets_reject_invalid_input(labels, subset):
    ok, F = call_rejecting(ebf.Frame, labels)
    if not ok:
        ok2, _ = call_rejecting(ebf.as_frame, labels)
        assert not ok2
        return
    assert len(set(F.labels)) == F.n >= 1
    ok, mask = call_rejecting(F.mask, subset)
    if ok:
        assert 0 <= mask <= F.full and F.mask(F.subset(mask)) == mask
        assert F.format(mask) and F.members(mask) == tuple(sorted(F.subset(mask), key=F.index))
        assert F.complement(mask) == F.full ^ mask
    else:
        assert isinstance(mask, ebf.SubsetError)
    m = ebf.MassFunction.vacuous(F)
    ok, _ = call_rejecting(m.__getitem__, subset)
    assert ok == call_rejecting(F.mask, subset)[0]


# -- frame bit helpers -----------------------------------------------------------------------------------

@fuzz
@given(st.integers(0, 70), st.data())
def test_bit_helpers(n, data):
    masks = data.draw(st.lists(st.integers(0, (1 << n) - 1), max_size=6))
    arr = np.array(masks, dtype=ebf.mask_dtype(n))
    B = ebf.masks_to_bool(arr, n)
    assert B.shape == (len(masks), n)
    assert [int(x) for x in ebf.bool_to_masks(B)] == masks if masks else True
    assert ebf.popcount(arr).tolist() == [x.bit_count() for x in masks]
    assert B.sum(axis=1).tolist() == [x.bit_count() for x in masks]
    bad = data.draw(st.one_of(st.lists(st.integers(-5, -1), min_size=1, max_size=2),
                              st.lists(st.floats(), min_size=1, max_size=2), st.lists(st.text(max_size=1), min_size=1, max_size=2),
                              st.lists(st.booleans(), min_size=1, max_size=2), st.just([1 << n])))
    ok, _ = call_rejecting(ebf.masks_to_bool, bad, n)
    assert not ok
    if not (isinstance(bad[0], int) and not isinstance(bad[0], bool) and bad[0] >= 0):
        ok, _ = call_rejecting(ebf.popcount, bad)
        assert not ok
    ok, _ = call_rejecting(ebf.bool_to_masks, data.draw(st.sampled_from([[True], [[2, 0]], [["a"]], np.zeros((1, 2, 2))])))
    assert not ok
    ok, _ = call_rejecting(ebf.mask_dtype, data.draw(st.one_of(JUNK_SCALARS, st.integers(-9, -1), st.floats(0.5, 9.5))))
    assert not ok


# -- dense transforms --------------------------------------------------------------------------------------

PAIRS = [(ebf.subset_zeta, ebf.subset_mobius), (ebf.superset_zeta, ebf.superset_mobius),
         (ebf.subset_zeta_mul, ebf.subset_mobius_mul), (ebf.superset_zeta_mul, ebf.superset_mobius_mul)]


@fuzz
@given(st.integers(0, 5), st.data())
def test_transforms_invert_each_other_and_match_the_exact_form(n, data):
    size = 1 << n
    forward, inverse = data.draw(st.sampled_from(PAIRS))
    mul = forward in (ebf.subset_zeta_mul, ebf.superset_zeta_mul)
    # masses in 1e-300 .. 1 (additive) or weights in 1e-3 .. 1e3 (multiplicative: products must stay in range)
    vals = data.draw(st.lists(st.floats(-3, 3).map(lambda e: 10.0 ** e) if mul else magnitudes(), min_size=size, max_size=size))
    v = np.array(vals)
    exact = np.array([Fraction(x) for x in vals], dtype=object)
    fv, fe = forward(v), forward(exact)
    assert fe.dtype == object and all(isinstance(x, Fraction) for x in fe)
    assert inverse(fe).tolist() == exact.tolist()  # exact round trip
    scale = np.abs(fe.astype(float)) if mul else 1.0
    assert np.all(np.abs(fv - fe.astype(float)) <= 1e-12 * scale)
    back = inverse(fv)
    assert np.all(np.isfinite(back))
    assert np.allclose(back, v, rtol=1e-9, atol=1e-12 if not mul else 0)
    # the in-place kernel is the public transform
    op = "*" if mul else "+"
    superset = forward.__name__.startswith("superset")
    assert np.array_equal(ebf.transform_inplace(v.copy(), superset, op), fv)
    assert ebf.complement_index(n).tolist() == [(size - 1) ^ i for i in range(size)]
    z = ebf.dense_zeros(n, data.draw(st.booleans()))
    assert z.shape == (size,) and not any(z)
    ebf.check_dense_size(n)


@fuzz
@given(st.data())
def test_transforms_reject_invalid_vectors(data):
    fn = data.draw(st.sampled_from([f for pair in PAIRS for f in pair]))
    bad = data.draw(st.one_of(
        st.lists(st.floats(0, 1), min_size=3, max_size=3),  # not a power of two
        st.lists(st.sampled_from([math.nan, math.inf, "a", None, True, 1j]), min_size=2, max_size=2),
        st.sampled_from([np.zeros((2, 2)), np.array(["a", "b"]), np.array([True, False]), np.array([1j, 1]),
                         np.array([np.nan, 1.0]), 3.0, "ab", []])))
    ok, err = call_rejecting(fn, bad)
    assert not ok, (fn.__name__, bad)
    if fn in (ebf.subset_mobius_mul, ebf.superset_mobius_mul):
        ok, err = call_rejecting(fn, [1.0, 0.0])
        assert not ok and isinstance(err, ebf.ShapeError)
    ok, v = call_rejecting(fn, [1e300, 1e300, 1e300, 1e300])  # overflow: an AccuracyError, or finite
    assert (not ok and isinstance(v, ebf.AccuracyError)) or np.all(np.isfinite(v))
    ok, err = call_rejecting(ebf.transform_inplace, np.zeros(4), True, data.draw(st.one_of(st.text(max_size=2), JUNK_SCALARS)))
    assert not ok or isinstance(err, np.ndarray)
    ok, err = call_rejecting(ebf.transform_inplace, data.draw(st.sampled_from([[0.0] * 4, np.zeros(4, dtype=int), np.zeros(3),
                                                                              np.zeros((2, 2)), np.zeros(8)[::2]])), False, "+")
    assert not ok
    for f in (ebf.check_dense_size, ebf.complement_index):
        ok, err = call_rejecting(f, data.draw(st.one_of(JUNK_SCALARS, st.integers(27, 10**6), st.integers(-10, -1))))
        assert not ok
    ok, err = call_rejecting(ebf.dense_zeros, data.draw(st.integers(21, 200)), True)
    assert not ok and isinstance(err, ebf.FrameTooLargeError)


# -- validation checkers -----------------------------------------------------------------------------------

ANYTHING = st.one_of(JUNK_SCALARS, st.integers(-10, 10), st.floats(allow_nan=True, allow_infinity=True),
                     st.lists(st.one_of(st.floats(allow_nan=True), st.integers(-3, 3), st.booleans(), st.text(max_size=1)),
                              max_size=4), st.fractions(), st.text(max_size=4))


@fuzz
@given(ANYTHING, st.integers(0, 5))
def test_validation_checkers_return_or_raise_ebf_errors(x, n):
    for fn, args, kwargs in [
        (ebf.check_rng, (x,), {}), (ebf.check_option, (x, ("a", "b"), "opt"), {}), (ebf.check_count, (x, "K"), {}),
        (ebf.check_real, (x, "r"), {"low": 0, "high": 1}), (ebf.as_finite_array, (x, "a"), {}),
        (ebf.as_probability_vector, (x, "p"), {}), (ebf.as_likelihoods, (x,), {}), (ebf.check_index, (x, n, "i"), {}),
        (ebf.as_masses, (x,), {}),
    ]:
        ok, out = call_rejecting(fn, *args, **kwargs)
        if not ok:
            continue
        assert_no_nan(out if not isinstance(out, tuple) else out[0])
        if fn is ebf.check_count:
            assert isinstance(out, int) and out >= 0
        elif fn is ebf.check_real:
            assert 0 <= out <= 1
        elif fn is ebf.as_probability_vector:
            assert np.all(out >= 0) and abs(out.sum() - 1) <= 1e-9
        elif fn is ebf.as_likelihoods:
            assert np.all((out >= 0) & (out <= 1))
        elif fn is ebf.check_index:
            assert np.all((out >= 0) & (out < n))
        elif fn is ebf.as_masses:
            arr, exact = out
            assert np.all(arr.astype(float) >= 0) and (exact == (arr.dtype == object))
        elif fn is ebf.check_option:
            assert out in ("a", "b")
    assert ebf.check_rng(np.random.default_rng(n)) is not None


@fuzz
@given(st.data())
def test_mass_function_methods_on_junk_arguments(data):
    n = data.draw(st.integers(1, 4))
    m = data.draw(float_masses(n, with_theta=data.draw(st.booleans())))
    junk = data.draw(st.one_of(ANYTHING, st.integers(-3, 40)))
    for call in (lambda: m[junk], lambda: m.bel(junk), lambda: m.pl(junk), lambda: m.q(junk), lambda: m.b(junk),
                 lambda: m.w(junk), lambda: m.pl_by_bel(junk), lambda: m.to_dense(junk), lambda: m.masses_at(junk),
                 lambda: m.isclose(m, atol=junk), lambda: m.isclose(junk), lambda: m.to_exact(junk),
                 lambda: ebf.MassFunction.vacuous(junk), lambda: ebf.MassFunction.categorical(m.frame, junk),
                 lambda: ebf.MassFunction.consonant(m.frame, {junk: 1.0} if isinstance(junk, (int, str)) else junk)):
        ok, out = call_rejecting(call)
        if ok:
            assert_no_nan(out)
            if isinstance(out, (float, Fraction)) and not isinstance(out, bool):
                assert out >= 0
    ok, out = call_rejecting(lambda: junk in m)
    assert ok and isinstance(out, bool)
