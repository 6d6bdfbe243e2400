"""Product frames, vacuous extension, marginalization (Sect. 2.3, Eq. 2.48–2.53) and independence
(Sect. 2.5, Eq. 2.65–2.69)."""

from fractions import Fraction as Fr

import pytest
from hypothesis import given, settings, strategies as st

import ebf
from ebf import Frame, MassFunction, ProductFrame
from strategies import NORMALIZED_KINDS, mass_functions, product_frames


def same(a, b, atol=1e-12):
    return a == b if (a.exact and b.exact) else a.isclose(b, atol=atol)


def project(P: ProductFrame, mask: int, axes) -> frozenset:
    """The projection of a joint subset onto the factors ``axes``, by its definition on the labels."""
    labels = P.subset(mask)
    if len(axes) == 1:
        return frozenset(x[axes[0]] for x in labels)
    return frozenset(tuple(x[a] for a in axes) for x in labels)


# -- the product frame ---------------------------------------------------------------------------

def test_product_frame_layout():
    P = ebf.product_frame("ab", "xyz")
    assert P.shape == (2, 3) and P.n == 6
    assert P.labels[:4] == (("a", "x"), ("a", "y"), ("a", "z"), ("b", "x"))  # row-major
    assert P.sub_frame(1) == Frame("xyz") and P.sub_frame([0, 1]) == P
    assert ebf.cylinder(P, 0, "b") == P.mask([("b", "x"), ("b", "y"), ("b", "z")])
    assert ebf.cylinder(P, 1, "y") == P.mask([("a", "y"), ("b", "y")])
    assert ebf.rectangle(P, ["a", "xz"]) == P.mask([("a", "x"), ("a", "z")])
    assert ebf.rectangle(P, ["ab", "xyz"]) == P.full and ebf.rectangle(P, ["", "x"]) == 0
    with pytest.raises(ebf.FrameError, match="at least two"):
        ProductFrame("ab")
    with pytest.raises(ebf.FrameError, match="distinct factor indices"):
        P.sub_frame([0, 0])
    with pytest.raises(ebf.SubsetError, match="one subset per factor"):
        ebf.rectangle(P, ["a"])
    with pytest.raises(ebf.FrameMismatchError, match="not a product frame"):
        ebf.marginalize(MassFunction.vacuous("ab"), 0)


# -- vacuous extension and marginalization -------------------------------------------------------------

@settings(max_examples=50)
@given(product_frames(factors=2), st.integers(0, 1), st.data())
def test_extension_then_marginalization_eq_2_48_2_53(P, axis, data):
    m = data.draw(mass_functions(P.factors[axis]))
    ext = ebf.vacuous_extension(m, P, axis)
    for A, v in m.to_dict().items():  # (2.49): m↑(A × Θ_other) = m(A)
        assert ext[ebf.cylinder(P, axis, A)] == v
    assert len(ext) == len(m)
    assert same(ebf.marginalize(ext, axis), m)  # back to m
    other = ebf.marginalize(ext, 1 - axis)  # (2.52)–(2.53): vacuous on the added factor, up to ∅'s mass
    if m.is_normalized:
        assert other.is_vacuous
    else:
        assert same(other, MassFunction(P.factors[1 - axis], {0: m[0], P.factors[1 - axis].full: 1 - m[0]}))


@settings(max_examples=30)
@given(product_frames(factors=3, max_factor=2, max_total=8), st.integers(0, 2), st.data())
def test_extension_of_a_two_factor_marginal_on_three_factors(P, drop, data):
    axes = [a for a in range(3) if a != drop]
    sub = P.sub_frame(axes)
    m = data.draw(mass_functions(sub, max_focal=5))
    ext = ebf.vacuous_extension(m, P, axes)
    assert same(ebf.marginalize(ext, axes), m)
    assert ebf.marginalize(ext, drop).is_vacuous == m.is_normalized


@settings(max_examples=50)
@given(product_frames(factors=2), st.data())
def test_marginal_is_the_sum_over_projections_eq_2_50_2_51(P, data):
    m = data.draw(mass_functions(P))
    for axis in (0, 1):
        marg = ebf.marginalize(m, axis)
        F = P.factors[axis]
        expected = {}
        for B, v in m.to_dict().items():
            A = F.mask(project(P, B, (axis,)))
            expected[A] = expected.get(A, 0) + v
        for A in range(F.full + 1):
            got, want = marg[A], expected.get(A, 0)
            assert got == want if m.exact else abs(got - want) <= 1e-12
        # pl of a cylinder is the marginal pl; bel likewise
        for A in range(F.full + 1):
            c = ebf.cylinder(P, axis, A)
            assert marg.pl(A) == m.pl(c) if m.exact else abs(marg.pl(A) - m.pl(c)) <= 1e-12
            assert marg.bel(A) == m.bel(c) if m.exact else abs(marg.bel(A) - m.bel(c)) <= 1e-12


@settings(max_examples=40)
@given(product_frames(factors=2), st.data())
def test_marginalization_is_linear_in_the_masses(P, data):
    m1 = data.draw(mass_functions(P, exact=True))
    m2 = data.draw(mass_functions(P, exact=True))
    a = Fr(data.draw(st.integers(0, 5)), 5)
    mix = {}
    for m, w in ((m1, a), (m2, 1 - a)):
        for B, v in m.to_dict().items():
            mix[B] = mix.get(B, 0) + w * v
    joint = MassFunction(P, mix)
    for axis in (0, 1):
        l, r1, r2 = (ebf.marginalize(x, axis) for x in (joint, m1, m2))
        for A in range(P.factors[axis].full + 1):
            assert l[A] == a * r1[A] + (1 - a) * r2[A]


@settings(max_examples=40)
@given(product_frames(factors=2), st.data())
def test_combination_of_extended_marginals_marginalizes_back(P, data):
    mx = data.draw(mass_functions(P.factors[0], exact=True, kinds=NORMALIZED_KINDS))
    my = data.draw(mass_functions(P.factors[1], exact=True, kinds=NORMALIZED_KINDS))
    joint = ebf.dempster(ebf.vacuous_extension(mx, P, 0), ebf.vacuous_extension(my, P, 1))
    assert ebf.marginalize(joint, 0) == mx and ebf.marginalize(joint, 1) == my
    for X in range(P.factors[0].full + 1):  # rectangles carry the product masses
        for Y in range(P.factors[1].full + 1):
            assert joint[ebf.rectangle(P, (X, Y))] == (mx[X] * my[Y] if X and Y else 0)


# -- independence ---------------------------------------------------------------------------------------

@settings(max_examples=40)
@given(product_frames(factors=2, min_factor=2), st.booleans(), st.data())
def test_non_interactive_joints_are_cognitively_independent_and_irrelevant(P, exact, data):
    mx = data.draw(mass_functions(P.factors[0], exact=exact, kinds=NORMALIZED_KINDS))
    my = data.draw(mass_functions(P.factors[1], exact=exact, kinds=NORMALIZED_KINDS))
    joint = ebf.dempster(ebf.vacuous_extension(mx, P, 0), ebf.vacuous_extension(my, P, 1))
    assert ebf.is_non_interactive(joint)  # (2.66)
    assert ebf.is_cognitively_independent(joint)  # (2.68), implied by non-interactivity
    assert ebf.is_irrelevant(joint, 0, 1) and ebf.is_irrelevant(joint, 1, 0)  # (2.65)


def test_interactive_joints():
    P = ebf.product_frame("ab", "xy")
    # one focal set {(a,x), (b,y)}: both marginals are vacuous, but the joint ties x to a
    tie = MassFunction(P, {P.mask([("a", "x"), ("b", "y")]): 1})
    assert ebf.marginalize(tie, 0).is_vacuous and ebf.marginalize(tie, 1).is_vacuous
    assert not ebf.is_non_interactive(tie)
    assert not ebf.is_irrelevant(tie)  # learning y = x pins down a
    # pl(a × y) = 0 (no focal set meets it) but pl(a) pl(y) = 1
    assert not ebf.is_cognitively_independent(tie)
    # a correlated Bayesian joint: pl(a, x) = 1/2 but pl(a) pl(x) = 1/4
    corr = MassFunction(P, {P.mask([("a", "x")]): Fr(1, 2), P.mask([("b", "y")]): Fr(1, 2)})
    assert not ebf.is_non_interactive(corr)
    assert not ebf.is_cognitively_independent(corr)
    assert not ebf.is_cognitively_independent(corr.to_float())
    assert ebf.is_non_interactive(MassFunction.vacuous(P))


def test_cognitive_independence_does_not_imply_non_interactivity():
    """m{(a,x)} = 1/2, m{(a,x),(a,y),(b,x)} = 1/4, m(Θ) = 1/4 on {a,b} × {x,y}.

    Marginals: m_X = {a: 1/2, ab: 1/2}, m_Y = {x: 1/2, xy: 1/2}; pl_X(a) = pl_Y(x) = 1, pl_X(b) = pl_Y(y) = 1/2.
    Singleton rectangles: pl(a,x) = 1 = 1·1, pl(a,y) = pl(b,x) = 1/2 = 1·1/2, pl(b,y) = 1/4 = 1/2·1/2 (only Θ);
    larger ones follow (e.g. pl(ab, y) = 1/2). But m_X↑ ⊕ m_Y↑ puts 1/4 on {a} × Θ_Y, which m does not.
    """
    P = ebf.product_frame("ab", "xy")
    m = MassFunction(P, {P.mask([("a", "x")]): Fr(1, 2), P.mask([("a", "x"), ("a", "y"), ("b", "x")]): Fr(1, 4),
                         P.full: Fr(1, 4)})
    assert ebf.is_cognitively_independent(m)
    assert not ebf.is_non_interactive(m)
    assert m.pl(ebf.rectangle(P, ("b", "y"))) == Fr(1, 4)


def _conditionally_independent_joint(P, mxz, myz):
    """m_XZ↑ ⊕ m_YZ↑ on X × Y × Z: given each z, the X and Y parts are non-interactive."""
    return ebf.dempster(ebf.vacuous_extension(mxz, P, [0, 2]), ebf.vacuous_extension(myz, P, [1, 2]))


@settings(max_examples=25)
@given(st.booleans(), st.data())
def test_conditional_independence_on_three_factors_eq_2_67_2_69(exact, data):
    P = ebf.product_frame("ab", "xy", "uv")
    mxz = data.draw(mass_functions(P.sub_frame([0, 2]), exact=exact, kinds=NORMALIZED_KINDS, max_focal=5))
    myz = data.draw(mass_functions(P.sub_frame([1, 2]), exact=exact, kinds=NORMALIZED_KINDS, max_focal=5))
    if ebf.conjunctive(ebf.vacuous_extension(mxz, P, [0, 2]), ebf.vacuous_extension(myz, P, [1, 2]))[0] == 1:
        return  # the two parts contradict each other on Z
    joint = _conditionally_independent_joint(P, mxz, myz)
    assert ebf.is_conditionally_non_interactive(joint, given=2)
    assert ebf.is_conditionally_cognitively_independent(joint, given=2)


def test_conditional_interaction_counterexample():
    P = ebf.product_frame("ab", "xy", "uv")
    # given u, X and Y are tied (a with x, b with y); given v everything is vacuous
    tied = [("a", "x", "u"), ("b", "y", "u")]
    corr = MassFunction(P, {P.mask([tied[0]]): Fr(1, 4), P.mask([tied[1]]): Fr(1, 4),
                            ebf.cylinder(P, 2, "v"): Fr(1, 2)})
    assert not ebf.is_conditionally_non_interactive(corr, given=2)
    assert not ebf.is_conditionally_cognitively_independent(corr, given=2)
    # given a instead: {(x,u)} 1/3 and {x,y} × {v} 2/3 on Y × Z, whose marginals {x: 1/3, xy: 2/3} and
    # {u: 1/3, v: 2/3} would give {x} × {u} only 1/9 if combined: Y and Z interact given X
    assert not ebf.is_conditionally_non_interactive(corr, given=0)
    with pytest.raises(ebf.EBFError, match="three frames"):
        ebf.is_conditionally_non_interactive(MassFunction.vacuous(ebf.product_frame("ab", "xy")))
    with pytest.raises(ebf.EBFError, match="two frames"):
        ebf.is_cognitively_independent(corr)


def test_product_frame_beyond_63_elements():
    """8 × 9 = 72 elements: object masks through extension, combination, marginalization.
    BetP(7, 8) by hand: {7}×{8} 1/6, {0,7}×{8} 1/6 ÷ 2, {7}×Θ_Y 1/3 ÷ 9, {0,7}×Θ_Y 1/3 ÷ 18 = 11/36."""
    P = ebf.product_frame(range(8), range(9))
    mx = MassFunction(P.factors[0], {frozenset([7]): Fr(1, 2), frozenset([0, 7]): Fr(1, 2)})
    my = MassFunction(P.factors[1], {frozenset([8]): Fr(1, 3), P.factors[1].full: Fr(2, 3)})
    joint = ebf.dempster(ebf.vacuous_extension(mx, P, 0), ebf.vacuous_extension(my, P, 1))
    assert joint.masks.dtype == object and len(joint) == 4
    assert ebf.marginalize(joint, 0) == mx and ebf.marginalize(joint, 1) == my
    assert ebf.is_non_interactive(joint)
    assert joint[ebf.rectangle(P, ([0, 7], [8]))] == Fr(1, 6)
    assert ebf.pignistic(joint)[(7, 8)] == Fr(11, 36)


# -- bad input (issue 11) ---------------------------------------------------------------------------------

def test_bad_axes_subsets_and_arguments_raise_ebf_errors():
    """Each once escaped as TypeError/IndexError/AttributeError, or (axes=True) was read as axis 1."""
    P = ebf.product_frame("ab", "xy")
    m = ebf.vacuous_extension(MassFunction("ab", {"a": Fr(1, 2), "ab": Fr(1, 2)}), P, 0)
    for axes in ("0", 0.5, True, [0, True], None, [0, 7]):
        with pytest.raises(ebf.FrameError, match="distinct factor indices"):
            ebf.marginalize(m, axes)
    for axis in ([0, 1], [0], 0.0, True):  # [0, 1] escaped as "ValueError: too many values to unpack"
        with pytest.raises(ebf.FrameError, match="one factor index"):
            ebf.cylinder(P, axis, "a")
    with pytest.raises(ebf.SubsetError, match="one subset per factor"):
        ebf.rectangle(P, 5)
    with pytest.raises(ebf.SubsetError, match="one subset per factor"):
        ebf.rectangle(P, "ax")  # a string is not a list of subsets
    with pytest.raises(ebf.MassError, match="must be an ebf.MassFunction"):
        ebf.marginalize(None, 0)
    with pytest.raises(ebf.MassError, match="must be an ebf.MassFunction"):
        ebf.vacuous_extension({"a": 1}, P, 0)
    with pytest.raises(ebf.FrameError, match="y must be a factor index"):
        ebf.is_irrelevant(m, 0, 5)
    with pytest.raises(ebf.FrameError, match="x must be a factor index"):
        ebf.is_irrelevant(m, True, 1)
    for check in (ebf.is_irrelevant, ebf.is_non_interactive, ebf.is_cognitively_independent):
        with pytest.raises(ebf.MassError):
            check(None)
        with pytest.raises(ebf.EBFError, match="atol"):
            check(m, atol=float("nan"))  # NaN made every comparison False: "not independent"
        with pytest.raises(ebf.EBFError, match="atol"):
            check(m, atol="x")
    with pytest.raises(ebf.FrameError, match="given must be a factor index"):
        ebf.is_conditionally_non_interactive(ebf.vacuous_extension(MassFunction.vacuous("ab"),
                                                                   ebf.product_frame("ab", "x", "uv"), 0), given=3)


def test_independence_checks_refuse_factors_too_large_to_enumerate():
    P = ebf.product_frame(Frame(range(17)), "xy")
    m = MassFunction.vacuous(P)
    with pytest.raises(ebf.FrameTooLargeError, match="17 \\+ 2 = 19 elements"):
        ebf.is_cognitively_independent(m)
    with pytest.raises(ebf.FrameTooLargeError, match="2\\^17"):
        ebf.is_irrelevant(m, 1, 0)
    assert ebf.is_irrelevant(m, 0, 1) and ebf.is_non_interactive(m)  # these need only 2^2 sets, or none
    P = ebf.product_frame(Frame(range(9)), Frame("abcdefghk"))  # 2^18 pairs (X, Y) for Eq. 2.68: refused, no hang
    with pytest.raises(ebf.FrameTooLargeError, match="limit 16"):
        ebf.is_cognitively_independent(MassFunction.vacuous(P))
