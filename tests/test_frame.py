"""Frames of discernment and subsets as bitmasks (Sect. 2.1; ebf.frame)."""

import numpy as np
import pytest
from hypothesis import given, strategies as st

import ebf
from ebf import Frame, SubsetError, bool_to_masks, masks_to_bool, popcount
from strategies import frames


def test_labels_bits_and_basic_protocol():
    F = Frame("abc")
    assert F.labels == ("a", "b", "c") and F.n == len(F) == 3 and list(F) == ["a", "b", "c"]
    assert F.full == 0b111 and "b" in F and "z" not in F and [1] not in F  # unhashable: not a member
    assert [F.index(x) for x in "abc"] == [0, 1, 2]
    assert F.singletons() == [1, 2, 4]
    assert list(F.all_masks()) == list(range(8))
    assert F == Frame(["a", "b", "c"]) and F != Frame("acb") and hash(F) == hash(Frame("abc"))
    assert Frame(F) == F
    assert repr(F) == "Frame('abc')" and repr(Frame(["red", "green"])) == "Frame(['red', 'green'])"


def test_every_subset_form_gives_the_same_mask():
    F = Frame("abc")
    for form in ("ac", "ca", {"a", "c"}, frozenset("ac"), ["c", "a"], ("a", "c"), 0b101, np.int64(5)):
        assert F.mask(form) == 0b101, form
    assert F.mask("") == 0 and F.mask(set()) == 0 and F.mask(F.full) == 7


def test_string_is_one_label_when_labels_are_words():
    F = Frame(["red", "green", "blue"])
    assert F.mask("green") == 0b010
    assert F.mask(["red", "blue"]) == 0b101
    with pytest.raises(SubsetError, match="unknown label"):
        F.mask("re")


def test_integers_are_always_masks_and_tuples_can_be_labels():
    F = Frame([3, 1, 2])
    assert F.mask(3) == 3  # bitmask 0b011 = {3, 1}, not the label 3
    assert F.mask([3]) == 0b001 and F.mask({1, 2}) == 0b110
    T = Frame([("a", 1), ("b", 2)])
    assert T.mask(("b", 2)) == 0b10  # a tuple that is a label is that singleton
    assert T.mask([("a", 1), ("b", 2)]) == 0b11


def test_subset_members_format_complement():
    F = Frame("abcd")
    assert F.subset(0b1010) == frozenset("bd") and F.members(0b1010) == ("b", "d")
    assert F.format(0) == "∅" and F.format(0b1011) == "{a, b, d}"
    assert F.complement("ab") == F.mask("cd") and F.complement(0) == F.full
    P = Frame([("a", 1), ("b", 2)])
    assert P.format(0b11) == "{(a,1), (b,2)}"


def test_bad_subsets_raise_subset_error():
    F = Frame("abc")
    with pytest.raises(SubsetError, match="out of range"):
        F.mask(8)
    with pytest.raises(SubsetError, match="out of range"):
        F.mask(-1)
    with pytest.raises(SubsetError, match="bool"):
        F.mask(True)
    with pytest.raises(SubsetError, match="unknown label 'z'"):
        F.mask("az")
    with pytest.raises(SubsetError, match="cannot read"):
        F.mask(1.5)
    with pytest.raises(SubsetError, match="unknown label"):
        F.index("q")


@given(frames(), st.data())
def test_mask_and_subset_are_inverse(F, data):
    mask = data.draw(st.integers(0, F.full))
    labels = F.subset(mask)
    assert F.mask(labels) == mask
    assert F.mask("".join(F.members(mask))) == mask
    assert F.complement(F.complement(mask)) == mask
    assert F.mask(labels) & F.complement(mask) == 0


@given(st.integers(1, 130), st.data())
def test_bool_matrix_round_trip_and_popcount(n, data):
    masks = data.draw(st.lists(st.integers(0, (1 << n) - 1), min_size=0, max_size=12))
    dtype = np.int64 if n <= 63 else object
    arr = np.array(masks, dtype=dtype)
    B = masks_to_bool(arr, n)
    assert B.shape == (len(masks), n) and B.dtype == bool
    for row, mk in zip(B, masks):
        assert [i for i in range(n) if row[i]] == [i for i in range(n) if mk >> i & 1]
    back = bool_to_masks(B)
    assert [int(x) for x in back] == masks
    assert list(popcount(arr)) == [bin(x).count("1") for x in masks]


def test_bool_to_masks_rejects_a_vector():
    with pytest.raises(ebf.ShapeError, match="shape"):
        bool_to_masks(np.array([True, False]))


def test_frame_over_63_elements_uses_python_int_masks():
    F = Frame(range(70))
    assert F.masks([[69], [0, 64]]).dtype == object
    assert F.mask([69]) == 1 << 69 and F.full == (1 << 70) - 1
    assert F.subset((1 << 69) | 1) == frozenset({0, 69})
