"""Bad input raises the specific EBFError subclass, with a message naming the problem and the fix."""

from fractions import Fraction as Fr

import numpy as np
import pytest

import ebf
from ebf import (
    DogmaticError, EBFError, Frame, FrameError, FrameMismatchError, FrameTooLargeError, LikelihoodError,
    MassError, MassFunction, SubsetError, TotalConflictError,
)

F = Frame("abc")


def test_every_error_is_an_ebf_error_and_a_value_error():
    for cls in (FrameError, SubsetError, MassError, FrameMismatchError, TotalConflictError, DogmaticError,
                LikelihoodError, FrameTooLargeError):
        assert issubclass(cls, EBFError) and issubclass(cls, ValueError)


# -- masses -----------------------------------------------------------------------------------------

def test_masses_not_summing_to_one_and_normalize_fixes_it():
    with pytest.raises(MassError, match=r"masses sum to 0\.9.*expected 1.*normalize=True"):
        MassFunction(F, {"a": 0.5, "b": 0.43})
    with pytest.raises(MassError, match=r"masses sum to 5/6, expected 1; pass normalize=True"):
        MassFunction(F, {"a": Fr(1, 2), "b": Fr(1, 3)})
    fixed = MassFunction(F, {"a": Fr(1, 2), "b": Fr(1, 3)}, normalize=True)
    assert fixed == MassFunction(F, {"a": Fr(3, 5), "b": Fr(2, 5)})
    assert MassFunction(F, {"a": 0.5, "b": 0.43}, normalize=True).isclose(MassFunction(F, {"a": 50 / 93, "b": 43 / 93}))
    with pytest.raises(MassError, match="sum to 0"):
        MassFunction(F, {})


def test_negative_and_non_finite_masses():
    with pytest.raises(MassError, match="-0.5 is negative; masses must be >= 0"):
        MassFunction(F, {"a": -0.5, "b": 1.5})
    with pytest.raises(MassError, match="negative"):
        MassFunction(F, {"a": Fr(-1, 2), "b": Fr(3, 2)})
    for bad in (float("nan"), float("inf"), -float("inf")):
        with pytest.raises(MassError, match="not a finite number"):
            MassFunction(F, {"a": bad, "b": 1.0})
    with pytest.raises(MassError, match="real numbers"):
        MassFunction(F, {"a": "0.5", "b": 0.5})
    with pytest.raises(MassError, match="real numbers"):
        MassFunction(F, {"a": True})
    with pytest.raises(MassError, match="mapping"):
        MassFunction(F, [("a", 1)])
    with pytest.raises(MassError, match="NaN or inf"):
        MassFunction.from_dense(F, np.array([0, 0.5, 0.5, 0, 0, 0, 0, np.nan]))
    with pytest.raises(MassError, match="negative"):
        MassFunction.from_dense(F, np.array([0, -0.5, 1.5, 0, 0, 0, 0, 0.0]))
    with pytest.raises(MassError, match="length 2\\^3 = 8"):
        MassFunction.from_dense(F, np.zeros(4))
    with pytest.raises(ebf.OptionError, match="unknown representation='z'"):
        MassFunction.vacuous(F).to_dense("z")
    with pytest.raises(ebf.OptionError, match="unknown representation='z'"):
        MassFunction.from_dense(F, np.zeros(8), "z")


# -- frames and subsets ---------------------------------------------------------------------------------

def test_bad_frames():
    with pytest.raises(FrameError, match="duplicate label 'a'"):
        Frame("aab")
    with pytest.raises(FrameError, match="at least one element"):
        Frame("")
    with pytest.raises(FrameError, match="at least one element"):
        Frame([])
    with pytest.raises(FrameError, match="not hashable"):
        Frame([[1], [2]])
    with pytest.raises(FrameError, match="iterable of labels"):
        Frame(5)


def test_unknown_labels_and_subset_given_twice():
    with pytest.raises(SubsetError, match="unknown label 'z'.*labels are \\('a', 'b', 'c'\\)"):
        MassFunction(F, {"z": 1.0})
    with pytest.raises(SubsetError, match="unknown label 'z'"):
        MassFunction.vacuous(F)["z"]
    with pytest.raises(SubsetError, match="unknown label"):
        MassFunction.bayesian(F, {"z": 1})
    with pytest.raises(SubsetError, match=r"\{a, b\} is given twice.*give each subset once"):
        MassFunction(F, {"ab": 0.5, "ba": 0.5})
    with pytest.raises(SubsetError, match="given twice"):
        MassFunction(F, {3: 0.5, "ab": 0.5})
    with pytest.raises(SubsetError, match="out of range"):
        MassFunction(F, {8: 1})


def test_frame_mismatch():
    G = Frame("ab")
    for fn in (ebf.dempster, ebf.conjunctive, ebf.disjunctive, ebf.yager, ebf.cautious, ebf.euclidean_distance):
        with pytest.raises(FrameMismatchError, match="different frames.*common frame"):
            fn(MassFunction.vacuous(F), MassFunction.vacuous(G))
    with pytest.raises(FrameMismatchError):
        MassFunction.vacuous(F).isclose(MassFunction.vacuous(G))
    with pytest.raises(FrameMismatchError, match="factor"):
        ebf.vacuous_extension(MassFunction.vacuous("ab"), ebf.product_frame("ab", "xy"), 1)


# -- the operations -------------------------------------------------------------------------------------

def test_dempster_under_total_conflict_points_to_conjunctive():
    a, b = MassFunction(F, {"a": 1}), MassFunction(F, {"b": 1})
    for fn in (ebf.dempster, ebf.rules.dempster_by_masses, ebf.rules.dempster_by_commonalities):
        with pytest.raises(TotalConflictError, match="conjunctive"):
            fn(a, b)
    with pytest.raises(TotalConflictError, match="conjunctive"):
        ebf.dempster(a.to_float(), b.to_float())
    with pytest.raises(TotalConflictError, match="conjunctive"):
        ebf.combine([a, b, MassFunction.vacuous(F)])
    assert ebf.conjunctive(a, b)[""] == 1  # the suggested fix works


def test_cautious_on_dogmatic_input():
    with pytest.raises(DogmaticError, match=r"non-dogmatic.*m\(Θ\) = 0.*discount"):
        ebf.cautious(MassFunction(F, {"a": 1}), MassFunction.vacuous(F))
    with pytest.raises(DogmaticError, match="discount"):
        ebf.rules.cautious_by_simple_functions(MassFunction.vacuous(F), MassFunction(F, {"ab": 1}))
    with pytest.raises(DogmaticError, match="discount"):
        MassFunction(F, {"a": 1}).to_dense("w")
    with pytest.raises(DogmaticError, match="discount"):
        MassFunction(F, {"a": 1}).w("a")
    discounted = ebf.discount(MassFunction(F, {"a": 1}), Fr(1, 100))  # the suggested fix works
    assert ebf.cautious(discounted, discounted) == discounted


def test_likelihoods_outside_unit_interval():
    for bad in ([0.5, 1.5, 0.2], [0.5, -0.1, 0.2], [0.5, float("nan"), 0.2], [Fr(3, 2), 0, 0]):
        with pytest.raises(LikelihoodError, match=r"outside \[0, 1\].*rescale"):
            ebf.gbt(F, bad)
    with pytest.raises(LikelihoodError, match="no likelihood pl\\[x\\]\\(y\\) for x = 'b'"):
        ebf.gbt(F, {"a": 0.5})
    with pytest.raises(LikelihoodError, match="'d', which is not in the frame"):
        ebf.gbt(F, {"a": 0.5, "b": 0.5, "c": 0.5, "d": 0.5})
    with pytest.raises(LikelihoodError, match="expected 3 likelihoods"):
        ebf.gbt(F, [0.5])
    with pytest.raises(LikelihoodError, match="numbers"):
        ebf.gbt(F, ["x", 0.5, 0.5])
    with pytest.raises(LikelihoodError, match="outside"):
        ebf.gbt_posterior(MassFunction.vacuous(F), [0.5, 2, 0.5])


def test_frames_too_large_for_dense_representations():
    big = Frame(range(40))
    for exact in (True, False):
        with pytest.raises(FrameTooLargeError, match=r"40 elements is too large.*2\^40.*sample"):
            MassFunction.vacuous(big, exact=exact).to_dense()
    with pytest.raises(FrameTooLargeError, match="too large"):
        big.all_masks()
    with pytest.raises(FrameTooLargeError, match="pignistic_entropy"):
        ebf.aggregate_uncertainty(MassFunction.vacuous(Frame(range(23)), exact=False))
    with pytest.raises(FrameTooLargeError, match="exact masses"):
        ebf.aggregate_uncertainty(MassFunction.vacuous(Frame(range(21))))
    with pytest.raises(FrameTooLargeError, match="supersets"):
        MassFunction.vacuous(Frame(range(30))).w(1)
    # per-set queries on the same frame still work (the fix the message suggests)
    m = MassFunction(big, {frozenset([0, 39]): 0.5, big.full: 0.5})
    assert m.pl([39]) == 1.0 and m.bel([0, 39]) == 0.5


def test_degenerate_inputs_raise_ebf_errors_not_key_or_zero_division_errors():
    """Each of these once could have been a ZeroDivisionError, KeyError or nan; pytest.raises(EBFError)
    fails if anything else escapes."""
    empty_only = MassFunction(F, {"": 1})
    cases = {
        "normalize m(∅) = 1": lambda: empty_only.normalize(),
        "normalize exact m(∅) = 1": lambda: MassFunction(F, {"": Fr(1)}).normalize(),
        "normalize float m(∅) = 1": lambda: MassFunction(F, {"": 1.0}).normalize(),
        "condition on an impossible set": lambda: ebf.condition(MassFunction(F, {"a": 1}), "bc"),
        "condition on ∅": lambda: ebf.condition(MassFunction.vacuous(F), ""),
        "condition by combination on an impossible set": lambda: ebf.condition_by_combination(MassFunction(F, {"a": 1}), "bc"),
        "conditional plausibility given an impossible set": lambda: ebf.conditional_plausibility(MassFunction(F, {"a": 1}), "bc", "b"),
        "pignistic of all-∅ mass": lambda: ebf.pignistic(empty_only),
        "pignistic of all-∅ float mass": lambda: ebf.pignistic(MassFunction(F, {"": 1.0})),
        "expected value of all-∅ mass": lambda: ebf.expected_value(empty_only, [1, 2, 3]),
        "pignistic entropy of all-∅ mass": lambda: ebf.pignistic_entropy(empty_only),
        "dempster with an all-∅ input": lambda: ebf.dempster(empty_only, MassFunction.vacuous(F)),
        "normalized GBT with zero likelihoods": lambda: ebf.gbt(F, [0, 0, 0]),
        "normalized float GBT with zero likelihoods": lambda: ebf.GBT(F, [0.0, 0.0, 0.0]).pl("a"),
        "GBT posterior, impossible observation": lambda: ebf.gbt_posterior(MassFunction(F, {"a": 1}), [0, 1, 1]),
        "GBT posterior by dempster, impossible observation": lambda: ebf.gbt_posterior_by_dempster(MassFunction(F, {"a": 1}), [0, 1, 1]),
        "f-total under total conflict": lambda: ebf.f_total(MassFunction(F, {"a": 1}), MassFunction(F, {"b": 1})),
        "from_dense normalize of all-∅": lambda: MassFunction.from_dense(F, np.eye(8)[0], normalize=True),
        "weights with a zero entry": lambda: MassFunction.from_dense(F, np.array([1, 0, 1, 1, 1, 1, 1, 1.0]), "w"),
        "unknown rule": lambda: ebf.combine([MassFunction.vacuous(F)] * 2, "nope"),
        "hartley of ∅": lambda: ebf.hartley(set()),
        "entropy of nothing": lambda: ebf.shannon_entropy([]),
        "entropy in base 1": lambda: ebf.shannon_entropy([1.0], base=1),
        "AU of unnormalized": lambda: ebf.aggregate_uncertainty(MassFunction(F, {"": Fr(1, 2), "a": Fr(1, 2)})),
        "dubois-prade of unnormalized": lambda: ebf.dubois_prade(MassFunction(F, {"": 0.5, "a": 0.5}), MassFunction.vacuous(F)),
        "discount rate > 1": lambda: ebf.discount(MassFunction.vacuous(F), 1.5),
        "discount rate nan": lambda: ebf.discount(MassFunction.vacuous(F), float("nan")),
        "discount rate bool": lambda: ebf.discount(MassFunction.vacuous(F), True),
        "categorical ∅": lambda: MassFunction.categorical(F, ""),
        "w of Θ": lambda: MassFunction.vacuous(F).w(F.full),
        "missing conditional model": lambda: ebf.set_conditional({"u": MassFunction.vacuous(F)}, "uv"),
        "bad marginalization axis": lambda: ebf.marginalize(MassFunction.vacuous(ebf.product_frame("ab", "xy")), 3),
        "mask lookup out of range": lambda: MassFunction.vacuous(F)[99],
        "possibility above one": lambda: MassFunction.from_possibility(F, [0.5, 1.5, 1]),
        "negative sample size": lambda: ebf.sample_focal_sets(MassFunction.vacuous(F), -1, np.random.default_rng(0)),
    }
    for name, call in cases.items():
        with pytest.raises(EBFError) as info:
            call()
        assert len(str(info.value)) > 20, name  # a real message, not a bare key or number


def test_total_conflict_messages_name_the_fix():
    with pytest.raises(TotalConflictError, match="normalize=False"):
        ebf.condition(MassFunction(F, {"a": 1}), "bc")
    with pytest.raises(TotalConflictError, match="normalize=False"):
        ebf.gbt(F, [0, 0, 0])
    with pytest.raises(TotalConflictError, match="normalize=False"):
        ebf.gbt_posterior(MassFunction(F, {"a": 1}), [0, 1, 1])
    with pytest.raises(TotalConflictError, match="unnormalized"):
        MassFunction(F, {"": 1}).normalize()
    with pytest.raises(TotalConflictError, match="BetP is undefined"):
        ebf.pignistic(MassFunction(F, {"": 1}))


# -- the table of ebf.errors: "who raises what" stays true ----------------------------------------------

def _table_cases():
    F2 = Frame("ab")
    m = MassFunction(F2, {"a": 0.5, "ab": 0.5})
    dogmatic = MassFunction(F2, {"a": 0.5, "b": 0.5})
    return [
        (ebf.FrameError, lambda: Frame([])),
        (ebf.FrameError, lambda: ebf.mask_dtype(-1)),
        (ebf.FrameError, lambda: ebf.check_dense_size(2.5)),
        (ebf.SubsetError, lambda: F2.mask("z")),
        (ebf.SubsetError, lambda: MassFunction.from_arrays(F2, [1.5], [1.0])),
        (ebf.SubsetError, lambda: ebf.popcount([-1])),
        (ebf.SubsetError, lambda: ebf.masks_to_bool([4], 2)),
        (ebf.SubsetError, lambda: ebf.check_index(3, 3, "i")),
        (ebf.MassError, lambda: MassFunction.from_dense(F2, [0, True, 0, 0])),
        (ebf.MassError, lambda: ebf.as_masses(["x"])),
        (ebf.MassError, lambda: ebf.as_probability_vector([0.5, 0.6], "p")),
        (ebf.MassError, lambda: ebf.combine([])),
        (ebf.MassError, lambda: ebf.dempster(m, 1)),
        (ebf.MassError, lambda: ebf.dubois_prade(MassFunction(F2, {0: 0.5, "a": 0.5}), m)),
        (ebf.MassError, lambda: ebf.discount(m, 2.0)),
        (ebf.FrameMismatchError, lambda: ebf.same_frame(m, MassFunction.vacuous("xy"))),
        (ebf.TotalConflictError, lambda: ebf.dempster(MassFunction(F2, {"a": 1}), MassFunction(F2, {"b": 1}))),
        (ebf.TotalConflictError, lambda: MassFunction(F2, {0: 1.0}).normalize()),
        (ebf.TotalConflictError, lambda: ebf.condition(MassFunction(F2, {"a": 1.0}), "b")),
        (ebf.TotalConflictError, lambda: ebf.pignistic_vector(MassFunction(F2, {0: 1.0}))),
        (ebf.DogmaticError, lambda: ebf.cautious(dogmatic, m)),
        (ebf.DogmaticError, lambda: dogmatic.to_dense("w")),
        (ebf.LikelihoodError, lambda: ebf.as_likelihoods([1.5])),
        (ebf.FrameTooLargeError, lambda: ebf.check_dense_size(40)),
        (ebf.AccuracyError, lambda: ebf.superset_zeta_mul([1e300, 1e300, 1e300, 1e300])),
        (ebf.OptionError, lambda: ebf.combine([m, m], "nope")),
        (ebf.OptionError, lambda: m.to_dense("nope")),
        (ebf.OptionError, lambda: ebf.transform_inplace(np.zeros(4), True, "%")),
        (ebf.ShapeError, lambda: ebf.as_finite_array([np.nan], "x")),
        (ebf.ShapeError, lambda: ebf.subset_zeta(np.zeros(3))),
        (ebf.ShapeError, lambda: ebf.subset_mobius_mul([1.0, 0.0])),
        (ebf.ShapeError, lambda: ebf.bool_to_masks([True])),
        (ebf.RandomStateError, lambda: ebf.check_rng(0)),
        (ebf.RandomStateError, lambda: ebf.sample_focal_sets(m, 3, None)),
        (ebf.ParameterError, lambda: ebf.check_count(-1, "K")),
        (ebf.ParameterError, lambda: ebf.check_real("x", "alpha")),
        (ebf.ParameterError, lambda: ebf.conflict(m, m, base=1)),
    ]


@pytest.mark.parametrize("case", range(len(_table_cases())))
def test_the_errors_table_is_true(case):
    """Each raiser named in the ebf.errors docstring raises its class (spot checks, one per claim)."""
    cls, call = _table_cases()[case]
    with pytest.raises(cls) as info:
        call()
    assert str(info.value)


def test_the_errors_table_lists_every_class():
    doc = ebf.errors.__doc__
    for name in ebf.errors.__all__:
        if name != "EBFError":
            assert f":class:`{name}`" in doc and f"``{name}``" in doc, name
