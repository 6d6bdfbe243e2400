"""Frames of discernment and their subsets (thesis Sect. 2.1).

A frame Θ is an ordered tuple of distinct, hashable labels; label *i* is bit *i*
of an integer bitmask, so a subset A ⊆ Θ is the Python ``int`` with bit *i* set
for every element *i* of A. Python ints have no size limit, so any frame works;
arrays of masks use ``int64`` for frames of at most 63 elements and Python-int
objects beyond.

How a subset may be written (one rule, no guessing)
---------------------------------------------------
``Frame.mask(subset)`` accepts

* an ``int`` (or numpy integer): the bitmask itself, ``0 <= subset < 2**n``;
  integers are *always* masks, never labels (for a frame with integer labels write
  ``[3]`` or ``{3}`` for the singleton of label 3);
* a ``str``: if every label of the frame is a one-character string (``Frame("abc")``),
  the string is read character by character (``"ab"`` is {a, b}, ``""`` is ∅);
  otherwise the string must be exactly one label and means that singleton;
* any other iterable (set, frozenset, list, tuple, ...): the set of its labels;
* a tuple that is itself a label (product frames have tuple labels) is the
  singleton of that label.

Unknown labels raise :class:`~ebf.errors.SubsetError`.
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Sequence
from typing import Any, Union

import numpy as np

from .errors import FrameError, ShapeError, SubsetError
from .validation import check_count

__all__ = ["Frame", "SubsetLike", "masks_to_bool", "bool_to_masks", "popcount", "mask_dtype"]

SubsetLike = Union[int, str, Iterable[Hashable]]

#: frames up to this many elements store masks as int64 arrays
INT64_BITS = 63


def mask_dtype(n: int) -> np.dtype:
    """The dtype of a mask array on a frame of ``n`` elements: int64, or object (Python ints) beyond 63.

    Parameters
    ----------
    n : int
        Number of elements |Θ| (>= 0).

    Returns
    -------
    numpy.dtype

    Raises
    ------
    FrameError
        If ``n`` is not a non-negative integer.

    Examples
    --------
    >>> mask_dtype(3), mask_dtype(64)
    (dtype('int64'), dtype('O'))
    """
    n = check_count(n, "n (the number of frame elements)", error=FrameError)
    return np.dtype(np.int64) if n <= INT64_BITS else np.dtype(object)


def _mask_array(masks: Any, name: str = "masks") -> np.ndarray:
    """``masks`` as an int64 or object (Python int) array of non-negative bitmasks; SubsetError otherwise."""
    arr = masks if isinstance(masks, np.ndarray) else np.asarray(masks, dtype=object)
    if arr.dtype == object:
        flat = arr.ravel().tolist()
        if not all(isinstance(x, (int, np.integer)) and not isinstance(x, (bool, np.bool_)) for x in flat):
            raise SubsetError(f"{name} must be integer bitmasks, got a non-integer entry")
        if any(x < 0 for x in flat):
            raise SubsetError(f"{name} must be non-negative bitmasks")
        if all(x <= np.iinfo(np.int64).max for x in flat):
            return np.array(flat, dtype=np.int64).reshape(arr.shape)
        return np.array([int(x) for x in flat], dtype=object).reshape(arr.shape)
    if arr.dtype.kind not in "iu":
        raise SubsetError(f"{name} must be integer bitmasks, got dtype {arr.dtype}")
    if arr.size and arr.min() < 0:
        raise SubsetError(f"{name} must be non-negative bitmasks, got {arr.min()}")
    if arr.dtype.kind == "u" and arr.size and arr.max() > np.iinfo(np.int64).max:
        return np.array([int(x) for x in arr.ravel().tolist()], dtype=object).reshape(arr.shape)
    return arr


class Frame:
    """A frame of discernment Θ (Sect. 2.1): an ordered set of mutually exclusive labels.

    A subset A ⊆ Θ is an element of the power set 2^Θ on which a mass function m : 2^Θ → [0, 1]
    lives (Sect. 2.1.1); here it is the integer bitmask with bit *i* set for every element *i* of A.

    Parameters
    ----------
    labels : str or iterable of hashable
        The elements of Θ in bit order. A string is split into characters,
        so ``Frame("abc")`` has the three labels ``"a"``, ``"b"``, ``"c"``.

    Raises
    ------
    FrameError
        No labels, duplicate labels, unhashable labels, or something that is not iterable.

    Examples
    --------
    >>> F = Frame("abc")
    >>> F.mask("ac"), F.format(0b101), F.subset(0b011) == {"a", "b"}
    (5, '{a, c}', True)
    """

    __slots__ = ("_labels", "_index", "_chars")

    def __init__(self, labels: str | Iterable[Hashable]):
        if isinstance(labels, Frame):
            labels = labels.labels
        try:
            labs = tuple(labels)
        except TypeError as exc:
            raise FrameError(
                f"a frame needs an iterable of labels, got {type(labels).__name__}; "
                "write Frame('abc') or Frame(['red', 'green'])"
            ) from exc
        if not labs:
            raise FrameError("a frame of discernment needs at least one element; got none")
        index: dict[Hashable, int] = {}
        for i, lab in enumerate(labs):
            try:
                hash(lab)
            except TypeError as exc:
                raise FrameError(f"frame label {lab!r} is not hashable; use str, int or tuple labels") from exc
            if lab in index:
                raise FrameError(f"duplicate label {lab!r} in frame (positions {index[lab]} and {i}); labels must be distinct")
            index[lab] = i
        self._labels = labs
        self._index = index
        self._chars = all(isinstance(lab, str) and len(lab) == 1 for lab in labs)

    # -- basic protocol -------------------------------------------------
    @property
    def labels(self) -> tuple:
        """The labels in bit order."""
        return self._labels

    @property
    def n(self) -> int:
        """Number of elements |Θ|."""
        return len(self._labels)

    @property
    def full(self) -> int:
        """The mask of Θ itself (all bits set)."""
        return (1 << len(self._labels)) - 1

    def __len__(self) -> int:
        return len(self._labels)

    def __iter__(self):
        return iter(self._labels)

    def __contains__(self, label: Any) -> bool:
        try:
            return label in self._index
        except TypeError:
            return False

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Frame) and self._labels == other._labels

    def __hash__(self) -> int:
        return hash(("Frame", self._labels))

    def __repr__(self) -> str:
        if self._chars:
            return f"Frame({''.join(self._labels)!r})"
        return f"Frame({list(self._labels)!r})"

    # -- labels <-> bits ------------------------------------------------
    def index(self, label: Hashable) -> int:
        """Bit position of ``label``."""
        try:
            return self._index[label]
        except (KeyError, TypeError):
            raise SubsetError(f"unknown label {label!r}; the frame's labels are {self._labels_text()}") from None

    def _labels_text(self) -> str:
        shown = ", ".join(map(repr, self._labels[:12]))
        return "(" + shown + (", ..." if len(self._labels) > 12 else "") + ")"

    def mask(self, subset: SubsetLike) -> int:
        """The bitmask of ``subset`` (see the module docstring for the accepted forms).

        Parameters
        ----------
        subset : int, str or iterable of labels
            A mask, a string of one-character labels (or one label), or an iterable of labels.

        Returns
        -------
        int
            The bitmask, 0 <= mask < 2^n.

        Raises
        ------
        SubsetError
            An unknown label, a mask out of range, a bool, or something that is not a subset.
        """
        if isinstance(subset, (bool, np.bool_)):
            raise SubsetError("a subset cannot be a bool; give a mask (int), a string of labels or a set of labels")
        if isinstance(subset, (int, np.integer)):
            value = int(subset)
            if value < 0 or value > self.full:
                raise SubsetError(
                    f"mask {value} is out of range for a frame of {self.n} elements (0 <= mask < 2**{self.n}); "
                    "integers are bitmasks — write [label] for a singleton of an integer label"
                )
            return value
        if isinstance(subset, str):
            if self._chars:
                return self._mask_of(subset)
            return 1 << self.index(subset)
        if isinstance(subset, tuple) and subset in self:
            return 1 << self._index[subset]
        try:
            items = iter(subset)
        except TypeError:
            raise SubsetError(
                f"cannot read {subset!r} as a subset; give a mask (int), a string of one-character labels, "
                "or an iterable of labels"
            ) from None
        return self._mask_of(items)

    def _mask_of(self, labels: Iterable[Hashable]) -> int:
        mask = 0
        for lab in labels:
            mask |= 1 << self.index(lab)
        return mask

    def masks(self, subsets: Iterable[SubsetLike]) -> np.ndarray:
        """Masks of several subsets as an array (int64, or object for frames over 63 elements)."""
        return np.array([self.mask(s) for s in subsets], dtype=mask_dtype(self.n))

    def subset(self, mask: SubsetLike) -> frozenset:
        """The labels of ``mask`` (any form :meth:`mask` accepts) as a frozenset."""
        mask = self.mask(mask)
        return frozenset(self._labels[i] for i in range(mask.bit_length()) if mask >> i & 1)

    def members(self, mask: SubsetLike) -> tuple:
        """The labels of ``mask`` (any form :meth:`mask` accepts) in frame order."""
        mask = self.mask(mask)
        return tuple(self._labels[i] for i in range(mask.bit_length()) if mask >> i & 1)

    def format(self, mask: SubsetLike) -> str:
        """Print a subset: ``∅``, ``{a}``, ``{a, b}`` (labels in frame order)."""
        members = self.members(mask)
        if not members:
            return "∅"
        return "{" + ", ".join(_label_text(lab) for lab in members) + "}"

    def complement(self, subset: SubsetLike) -> int:
        """Mask of Θ \\ A."""
        return self.full ^ self.mask(subset)

    def singletons(self) -> list[int]:
        """Masks of the singletons {x}, x ∈ Θ, in frame order."""
        return [1 << i for i in range(self.n)]

    def all_masks(self) -> np.ndarray:
        """All 2^n masks 0 … 2^n − 1, the power set 2^Θ (for small frames; FrameTooLargeError beyond)."""
        from .transforms import check_dense_size

        check_dense_size(self.n)
        return np.arange(1 << self.n, dtype=np.int64)


def _label_text(label: Hashable) -> str:
    if isinstance(label, str):
        return label
    if isinstance(label, tuple):
        return "(" + ",".join(_label_text(x) for x in label) + ")"
    return str(label)


# -- vectorised bit helpers ---------------------------------------------------

def popcount(masks: np.ndarray | Sequence[int] | int) -> np.ndarray:
    """Cardinalities |A| of an array of masks (vectorised for int64).

    Parameters
    ----------
    masks : int or array_like of int
        Non-negative bitmasks (int64, or Python ints for frames beyond 63 elements).

    Returns
    -------
    numpy.ndarray
        int64 array of the same shape: the number of set bits of each mask.

    Raises
    ------
    SubsetError
        Non-integer or negative masks.

    Examples
    --------
    >>> popcount([0, 5, 7]).tolist()
    [0, 2, 3]
    """
    arr = _mask_array(masks)
    if arr.dtype == object:
        return np.array([int(x).bit_count() for x in arr.ravel()], dtype=np.int64).reshape(arr.shape)
    return np.bitwise_count(arr.astype(np.int64, copy=False)).astype(np.int64)


def masks_to_bool(masks: np.ndarray | Sequence[int], n: int) -> np.ndarray:
    """Boolean matrix ``B[k, i] = (bit i of masks[k])`` of shape (len(masks), n).

    Parameters
    ----------
    masks : array_like of int
        A 1-d array of bitmasks, each in [0, 2^n).
    n : int
        Number of frame elements (columns).

    Returns
    -------
    numpy.ndarray
        Boolean array of shape (len(masks), n).

    Raises
    ------
    SubsetError
        Non-integer masks, or masks outside [0, 2^n).
    ShapeError
        If ``masks`` is not 1-d.

    Examples
    --------
    >>> masks_to_bool([5], 3).tolist()
    [[True, False, True]]
    """
    n = check_count(n, "n (the number of frame elements)", error=FrameError)
    arr = _mask_array(masks)
    if arr.ndim != 1:
        raise ShapeError(f"masks must be a 1-d array, got shape {arr.shape}")
    if arr.size and int(arr.max()) >> n:
        raise SubsetError(f"masks must lie in [0, 2**{n}), got {int(arr.max())}")
    if arr.dtype != object and n <= INT64_BITS:
        bits = np.arange(n, dtype=np.int64)
        return ((arr.astype(np.int64)[:, None] >> bits) & 1).astype(bool)
    nbytes = (n + 7) // 8
    raw = b"".join(int(x).to_bytes(nbytes, "little") for x in arr.ravel())
    bits = np.unpackbits(np.frombuffer(raw, dtype=np.uint8).reshape(len(arr), nbytes), axis=1, bitorder="little")
    return bits[:, :n].astype(bool)


def bool_to_masks(matrix: np.ndarray) -> np.ndarray:
    """Inverse of :func:`masks_to_bool`: one mask per row of a boolean (K, n) matrix.

    Parameters
    ----------
    matrix : array_like of bool
        Shape (K, n); entry (k, i) says whether element i is in subset k. Integer 0/1 entries are
        accepted too.

    Returns
    -------
    numpy.ndarray
        K masks (int64 for n <= 63, Python ints beyond).

    Raises
    ------
    ShapeError
        Not 2-d, or entries that are not booleans (or 0/1).

    Examples
    --------
    >>> bool_to_masks([[True, False, True]]).tolist()
    [5]
    """
    raw = np.asarray(matrix)
    if raw.ndim != 2:
        raise ShapeError(f"expected a boolean matrix of shape (K, n), got shape {raw.shape}")
    if raw.dtype != bool:
        if raw.dtype.kind not in "iuf" or (raw.size and not np.all((raw == 0) | (raw == 1))):
            raise ShapeError(f"expected a boolean matrix (or 0/1 entries), got dtype {raw.dtype}")
    B = raw.astype(bool, copy=False)
    K, n = B.shape
    if n <= INT64_BITS:
        weights = np.left_shift(np.int64(1), np.arange(n, dtype=np.int64))
        return (B.astype(np.int64) * weights).sum(axis=1).astype(np.int64) if n else np.zeros(K, np.int64)
    packed = np.packbits(B, axis=1, bitorder="little")
    return np.array([int.from_bytes(row.tobytes(), "little") for row in packed], dtype=object)
