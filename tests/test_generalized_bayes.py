"""The generalized Bayesian theorem (Sect. 2.6, Eq. 2.70–2.82)."""

import math
import sys
from decimal import Decimal, localcontext
from fractions import Fraction as Fr

import numpy as np
import pytest
from hypothesis import assume, given, settings, strategies as st

import ebf
from ebf import GBT, Frame, MassFunction, TotalConflictError
from strategies import NORMALIZED_KINDS, frames, likelihoods, mass_functions, probability_vectors


def prod(xs, one=1):
    out = one
    for x in xs:
        out = out * x
    return out


def definitional_gbt(F, lik, normalize=True):
    """Eq. (2.70), (2.74) by brute force over all subsets: {mask: m[y](X)}."""
    none = prod((1 - l for l in lik), Fr(1))
    eta = 1 / (1 - none) if normalize else Fr(1)
    out = {}
    for X in range(F.full + 1):
        if normalize and X == 0:
            continue
        out[X] = eta * prod((lik[i] if X >> i & 1 else 1 - lik[i] for i in range(F.n)), Fr(1))
    return out


@st.composite
def gbt_cases(draw, exact=None, max_size=5):
    F = draw(frames(1, max_size))
    if exact is None:
        exact = draw(st.booleans())
    lik = draw(likelihoods(F.n, exact))
    normalize = draw(st.booleans())
    return F, lik, normalize


# -- GBT object = GBT mass function = definition ----------------------------------------------------

@settings(max_examples=60)
@given(gbt_cases())
def test_gbt_object_agrees_with_its_mass_function(case):
    F, lik, normalize = case
    if normalize and all(l == 0 for l in lik):
        with pytest.raises(TotalConflictError, match="normalize=False"):
            ebf.gbt(F, lik)
        with pytest.raises(TotalConflictError):
            GBT(F, lik).pl(F.full)
        return
    g = GBT(F, lik, normalize=normalize)
    m = ebf.gbt(F, lik, normalize=normalize)
    exact = all(isinstance(l, Fr) for l in lik)
    assert g.exact == m.exact == exact
    assert m.is_normalized == normalize or m.conflict_mass == 0
    for X in range(F.full + 1):
        pairs = [(g.m(X), m[X]), (g.bel(X), m.bel(X)), (g.pl(X), m.pl(X)), (g.q(X), m.q(X))]
        for got, want in pairs:
            if exact:
                assert got == want and isinstance(got, Fr)
            else:
                assert isinstance(got, float) and math.isclose(got, want, rel_tol=1e-9, abs_tol=1e-12)
        if not exact and m.q(X) > 0:
            assert math.isclose(g.log_q(X), math.log(m.q(X)), rel_tol=1e-9, abs_tol=1e-12)
    # singleton plausibilities are the likelihoods, up to η (2.72)
    for i, l in enumerate(lik):
        assert math.isclose(g.pl(1 << i), float(g.eta * l), rel_tol=1e-12, abs_tol=1e-15)


@settings(max_examples=60)
@given(gbt_cases(exact=True))
def test_gbt_mass_function_eq_2_70_2_74(case):
    F, lik, normalize = case
    assume(not (normalize and all(l == 0 for l in lik)))
    m = ebf.gbt(F, lik, normalize=normalize)
    for X, v in definitional_gbt(F, lik, normalize).items():
        assert m[X] == v
    none = prod((1 - l for l in lik), Fr(1))
    assert GBT(F, lik, normalize=normalize).eta == (1 / (1 - none) if normalize else 1)


def test_gbt_docstring_example_by_hand():
    """l(a) = 1/2, l(b) = 1/4: unnormalized m(a) = 1/2·3/4 = 3/8, m(b) = 1/2·1/4 = 1/8, m(ab) = 1/8,
    m(∅) = 1/2·3/4 = 3/8; η = 1/(1 − 3/8) = 8/5, so a 3/5, b 1/5, ab 1/5."""
    lik = {"a": Fr(1, 2), "b": Fr(1, 4)}
    assert ebf.gbt("ab", lik) == MassFunction("ab", {"a": Fr(3, 5), "b": Fr(1, 5), "ab": Fr(1, 5)})
    assert ebf.gbt("ab", lik, normalize=False) == MassFunction("ab", {"": Fr(3, 8), "a": Fr(3, 8), "b": Fr(1, 8), "ab": Fr(1, 8)})
    g = GBT("ab", lik)
    assert g.bel("a") == Fr(8, 5) * (Fr(3, 4) - Fr(3, 8)) == Fr(3, 5)  # (2.71)
    assert g.pl("ab") == 1 and g.q("ab") == Fr(8, 5) * Fr(1, 8)


def test_likelihoods_of_one_and_zero():
    F = Frame("abc")
    m = ebf.gbt(F, [1, 0, Fr(1, 2)])
    # a is in every focal set, b in none: {a} and {a, c} with 1/2 each
    assert m == MassFunction(F, {"a": Fr(1, 2), "ac": Fr(1, 2)})
    g = GBT(F, [1.0, 0.0, 0.5])
    assert g.bel("bc") == 0 and g.pl("b") == 0 and g.q("b") == 0 and g.log_q("b") == -math.inf
    assert g.bel("a") == 0.5 and g.pl("a") == 1.0 and g.m("ac") == 0.5
    assert g.log_q("") == 0.0 and g.q("") == 1.0


# -- several observations, priors, Bayes -------------------------------------------------------------

@settings(max_examples=50)
@given(st.data())
def test_several_observations_eq_2_77_equal_dempster_of_individual_beliefs_eq_2_78(data):
    F = data.draw(frames(1, 4))
    exact = data.draw(st.booleans())
    liks = [data.draw(likelihoods(F.n, exact)) for _ in range(data.draw(st.integers(2, 3)))]
    individual = [lk for lk in liks if any(l > 0 for l in lk)]
    joint = [prod(ls) for ls in zip(*liks)]
    if len(individual) < len(liks) or all(l == 0 for l in joint):
        with pytest.raises(TotalConflictError):
            ebf.gbt(F, *liks)
        return
    m = ebf.gbt(F, *liks)
    combined = ebf.dempster(*(ebf.gbt(F, lk) for lk in liks))
    assert m == combined if exact else m.isclose(combined, atol=1e-9)
    assert m == ebf.gbt(F, joint) if exact else m.isclose(ebf.gbt(F, joint), atol=1e-12)


@settings(max_examples=50)
@given(st.data())
def test_gbt_posterior_equals_dempster_with_the_prior_eq_2_75(data):
    prior = data.draw(mass_functions(kinds=NORMALIZED_KINDS, max_size=5))
    lik = data.draw(likelihoods(prior.frame.n, prior.exact))
    normalize = data.draw(st.booleans())
    unnorm = ebf.gbt_posterior(prior, lik, normalize=False)
    assert same_mf(unnorm, ebf.gbt_posterior_by_dempster(prior, lik, normalize=False))
    if unnorm.conflict_mass == 1 or (not unnorm.exact and all(int(x) == 0 for x in unnorm.masks)):
        with pytest.raises(TotalConflictError):
            ebf.gbt_posterior(prior, lik)
        return
    post = ebf.gbt_posterior(prior, lik, normalize=normalize)
    assert same_mf(post, ebf.gbt_posterior_by_dempster(prior, lik, normalize=normalize))
    # (2.80)–(2.81): q[y, e0](A) ∝ q[e0](A) Π_{x∈A} l(x)
    if normalize:
        qp, qpost = prior.to_dense("q"), post.to_dense("q")
        eta = 1 / (1 - unnorm.conflict_mass)
        for A in range(1, prior.frame.full + 1):
            want = eta * qp[A] * prod((lik[i] for i in range(prior.frame.n) if A >> i & 1), Fr(1) if prior.exact else 1.0)
            assert qpost[A] == want if prior.exact else math.isclose(qpost[A], want, rel_tol=1e-9, abs_tol=1e-12)


@settings(max_examples=40)
@given(st.data())
def test_gbt_posterior_with_small_likelihoods(data):
    """Likelihoods scaled by up to 1e-200 (densities rescaled to tiny plausibilities) give the same
    normalized posterior as the exact computation on the same floats converted to Fractions."""
    prior = data.draw(mass_functions(kinds=NORMALIZED_KINDS, max_size=4, exact=False))
    lik = data.draw(likelihoods(prior.frame.n, exact=False, allow_zero=False))
    scale = data.draw(st.sampled_from([1.0, 1e-6, 1e-20, 1e-200]))
    small = [l * scale for l in lik]
    exact = ebf.gbt_posterior(prior.to_exact(), [Fr(x) for x in small]).to_float()
    # the dense path drops normalized masses <= 1e-12 (ZERO_TOL) and renormalizes: 1e-11 covers that
    assert ebf.gbt_posterior(prior, small).isclose(exact, atol=1e-11)
    assert ebf.gbt_posterior_by_dempster(prior, small).isclose(exact, atol=1e-12)


def same_mf(a, b):
    return a == b if (a.exact and b.exact) else a.isclose(b, atol=1e-9)


@settings(max_examples=50)
@given(st.data())
def test_reduces_to_bayes_theorem_eq_2_79_2_82(data):
    F = data.draw(frames(1, 6))
    p = data.draw(probability_vectors(F.n, exact=True))
    lik = data.draw(likelihoods(F.n, exact=True))
    assume(any(l > 0 for l in lik))
    prior = MassFunction.bayesian(F, p)
    post = ebf.gbt_posterior(prior, lik)
    evidence = sum((l * pi for l, pi in zip(lik, p)), Fr(0))
    bayes = MassFunction.bayesian(F, [l * pi / evidence for l, pi in zip(lik, p)])
    assert post == bayes and post.is_bayesian
    assert ebf.gbt_posterior_by_dempster(prior, lik) == bayes
    fl = ebf.gbt_posterior(prior.to_float(), [float(l) for l in lik])
    assert fl.isclose(bayes, atol=1e-12)


# -- numerical stability on a huge frame ------------------------------------------------------------

N_BIG = 40_000
SMALL_SETS = [[0], [1, 2], list(range(3, 10)), [N_BIG - 1]]


def _big_likelihoods(scale):
    rng = np.random.default_rng(2014)
    return rng.uniform(0.5, 2.0, N_BIG) * scale


@pytest.fixture(scope="module")
def big_frame():
    return Frame(range(N_BIG))


def test_huge_frame_likelihoods_around_1e_3(big_frame):
    lik = _big_likelihoods(1e-3)
    g = GBT(big_frame, lik)
    with localcontext() as ctx:  # independent closed forms (2.70)–(2.74) in 40-digit decimals
        ctx.prec = 40
        one = Decimal(1)
        L = prod((one - Decimal(x) for x in lik.tolist()), one)  # Π_Θ (1 − l)
        eta = one / (one - L)
        for X in SMALL_SETS:
            inside = prod((one - Decimal(lik[i]) for i in X), one)
            lX = prod((Decimal(lik[i]) for i in X), one)
            want = {
                "pl": eta * (one - inside),
                "q": eta * lX,
                "bel": eta * (L / inside - L),
                "m": eta * lX * L / inside,
            }
            for name, value in want.items():
                got = getattr(g, name)(X)
                assert math.isfinite(got) and math.isclose(got, float(value), rel_tol=1e-9), (name, X)
            assert math.isclose(g.log_q(X), float(eta.ln() + sum(Decimal(lik[i]).ln() for i in X)), rel_tol=1e-12)
    assert math.isclose(g.eta, float(eta), rel_tol=1e-12)


def test_huge_frame_likelihoods_around_1e_300(big_frame):
    """With l ~ 1e-300, 1 − l rounds to 1, yet Σ log1p(−l) = −Σ l to relative 1e-296. By hand:
    1 − Π(1 − l) = S := Σ_Θ l (to that accuracy), η = 1/S, pl(X) = bel(X) = Σ_X l / S (the product of
    any two likelihoods is negligible against S), q(X) = Π_X l / S, log q(X) = Σ_X log l − log S,
    m({x}) = l(x)/S."""
    lik = _big_likelihoods(1e-300)
    g = GBT(big_frame, lik)
    S = math.fsum(lik.tolist())
    assert math.isclose(g.eta, 1 / S, rel_tol=1e-12) and math.isfinite(g.eta)
    for X in SMALL_SETS:
        share = math.fsum(lik[X].tolist()) / S
        assert math.isclose(g.pl(X), share, rel_tol=1e-9), X
        assert math.isclose(g.bel(X), share, rel_tol=1e-9), X
        log_q = math.fsum([math.log(lik[i]) for i in X]) - math.log(S)
        assert math.isclose(g.log_q(X), log_q, rel_tol=1e-12), X
        q = g.q(X)
        want = math.exp(log_q)  # 0.0 once below the subnormal range (three or more likelihoods)
        assert math.isfinite(q)
        if want >= sys.float_info.min:
            assert math.isclose(q, want, rel_tol=1e-9), X
        else:
            assert q <= 1e-300, X
    assert math.isclose(g.m([0]), lik[0] / S, rel_tol=1e-9)
    assert g.pl(list(range(N_BIG))) == pytest.approx(1.0, rel=1e-12)
    # unnormalized: pl(X) = 1 − Π_X (1 − l) ≈ Σ_X l, no cancellation to 0
    u = GBT(big_frame, lik, normalize=False)
    assert math.isclose(u.pl([0, 1]), lik[0] + lik[1], rel_tol=1e-9)
    assert math.isclose(u.pl(list(range(N_BIG))), S, rel_tol=1e-9)


def test_vectorised_boolean_queries(big_frame):
    lik = _big_likelihoods(1e-3)
    g = GBT(big_frame, lik)
    sets = np.zeros((len(SMALL_SETS), N_BIG), dtype=bool)
    for k, X in enumerate(SMALL_SETS):
        sets[k, X] = True
    for name in ("pl", "bel", "q", "m", "log_q"):
        values = getattr(g, name)(sets)
        assert values.shape == (len(SMALL_SETS),)
        assert np.allclose(values, [getattr(g, name)(X) for X in SMALL_SETS], rtol=1e-12, atol=0)
    with pytest.raises(ebf.ShapeError, match="last dimension"):
        g.pl(np.zeros((2, 5), dtype=bool))


# -- issue 11: exactness of mixed input, bad input, numeric extremes ------------------------------------------

def test_mixed_float_and_fraction_likelihoods_give_a_float_result():
    """A float likelihood vector times a Fraction one used to be an object array of floats flagged exact:
    rebuilding the result raised MassError (its float masses did not sum to exactly 1)."""
    F = Frame("abc")
    exact, floats = [Fr(1, 2), Fr(1, 3), Fr(1, 4)], [0.5, 0.25, 1.0]
    for args in ((floats, exact), (exact, floats), ([Fr(1, 2), 0.25, Fr(1, 4)],)):
        g = GBT(F, *args)
        assert not g.exact and g.likelihoods.dtype == float
        m = ebf.gbt(F, *args)
        assert not m.exact and m.masses.dtype == float
        rebuilt = MassFunction(F, dict(zip(m.masks.tolist(), m.masses.tolist())))  # raised MassError before
        assert rebuilt.isclose(m)
        exact_twin = ebf.gbt(F, *[[Fr(x) for x in a] for a in args])  # the same numbers, exactly
        assert m.isclose(exact_twin.to_float(), atol=1e-15)
        for prior in (MassFunction(F, {"ab": Fr(1, 2), "abc": Fr(1, 2)}), MassFunction(F, {"ab": 0.5, "abc": 0.5})):
            for fn in (ebf.gbt_posterior, ebf.gbt_posterior_by_dempster):
                post = fn(prior, *args)
                assert not post.exact and post.masses.dtype == float
                assert math.isclose(float(post.masses.sum()), 1.0, rel_tol=1e-12)
    assert GBT(F, exact, exact).exact and ebf.gbt_posterior(MassFunction.vacuous(F), exact).exact  # all exact: exact


@pytest.mark.parametrize("bad", [["0.5", "0.5", "0.5"], [True, False, True], np.ones((3, 1)) * 0.5, 0.5, None,
                                 [None, 0.5, 0.5], np.array([0.5, 0.5, 1j]), "abc", {"a": 0.5, "b": 0.5, "c": "x"}])
def test_likelihoods_that_are_not_real_numbers_are_refused(bad):
    """Strings were read by float() ('0.5' -> 0.5), bools as 0/1 and a (3, 1) array was flattened."""
    with pytest.raises(ebf.LikelihoodError):
        ebf.gbt("abc", bad)
    with pytest.raises(ebf.LikelihoodError):
        ebf.likelihood_vector(Frame("abc"), bad)


def test_log_q_of_exact_likelihoods_and_bad_flags():
    """log_q raised TypeError for exact likelihoods; now it is the float log of the exact q, even where
    float(q) underflows."""
    F = Frame("ab")
    tiny = Fr(1, 10 ** 400)
    g = GBT(F, [tiny, Fr(1, 2)])
    inv_eta = 1 - (1 - tiny) * Fr(1, 2)
    want = -400 * math.log(10) - math.log(float(inv_eta))
    assert math.isclose(g.log_q("a"), want, rel_tol=1e-12)
    assert g.log_q("") == 0.0 and GBT(F, [Fr(0), Fr(1, 2)]).log_q("a") == -math.inf
    assert math.isclose(GBT(F, [Fr(1, 3), Fr(1, 2)]).log_q("ab"), math.log(GBT(F, [Fr(1, 3), Fr(1, 2)]).q("ab")))
    with pytest.raises(ebf.OptionError, match="normalize"):
        GBT(F, [0.5, 0.5], normalize="yes")
    with pytest.raises(ebf.ShapeError, match="last dimension"):
        GBT(F, [0.5, 0.5]).pl(np.array(True))


def test_subnormal_likelihoods_do_not_overflow_eta():
    """With l = 1e-320, 1/η = 1e-320 and η = inf: pl was inf and m NaN; the queries now divide by 1/η."""
    g = GBT(Frame("a"), [1e-320])
    assert g.pl("a") == 1.0 and g.m("a") == 1.0 and g.q("a") == 1.0 and g.bel("a") == 1.0
    with pytest.raises(ebf.AccuracyError, match="overflows"):
        g.eta
    g2 = GBT(Frame("ab"), [1e-320, 0.0])
    assert g2.pl("a") == 1.0 and g2.pl("b") == 0.0 and g2.bel("b") == 0.0


def test_posterior_underflow_is_an_accuracy_error_not_total_conflict():
    """Prior mass 1e-300 on {a} and l(a) = 1e-300: the product underflows, but the observation is possible
    (exactly, the posterior is m({a}) = 1). It used to be reported as total conflict."""
    F = Frame("abc")
    prior = MassFunction(F, {"a": 1e-300, "bc": 1 - 1e-300})
    with pytest.raises(ebf.AccuracyError, match="exact inputs"):
        ebf.gbt_posterior(prior, [1e-300, 0, 0])
    exact = ebf.gbt_posterior(prior.to_exact(), [Fr(1, 10 ** 300), 0, 0])  # the suggested fix
    assert exact == MassFunction(F, {"a": 1})
    with pytest.raises(TotalConflictError):  # a real total conflict is still one
        ebf.gbt_posterior(MassFunction(F, {"bc": 1.0}), [1e-300, 0, 0])
    with pytest.raises(ebf.MassError, match="prior must be"):
        ebf.gbt_posterior(None, [0.5, 0.5, 0.5])


def test_exact_vectorised_queries():
    """Found by the fuzz suite: a boolean (k, n) array of sets on an exact GBT raised numpy's ValueError."""
    g = GBT(Frame("abc"), [Fr(1, 2), Fr(1, 3), 1])
    sets = np.array([[True, False, False], [True, True, False], [False, False, False]])
    for name in ("bel", "pl", "q", "m"):
        values = getattr(g, name)(sets)
        assert values.dtype == object and list(values) == [getattr(g, name)(X) for X in ("a", "ab", "")]
    assert np.allclose(g.log_q(sets)[:2].astype(float), [math.log(g.q("a")), math.log(g.q("ab"))])
