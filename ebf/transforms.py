"""Fast dense transforms on vectors of length 2^n (thesis Eq. 2.11, 2.18).

A dense vector ``v`` over a frame of n elements has one entry per subset, indexed by
the subset's bitmask. The four Möbius-family transforms

* subset zeta      ``(Z v)(A) = Σ_{B ⊆ A} v(B)``           (m → b, Eq. 2.10),
* subset Möbius    ``(M v)(A) = Σ_{B ⊆ A} (−1)^{|A\\B|} v(B)`` (b → m, Eq. 2.11),
* superset zeta    ``(Z' v)(A) = Σ_{B ⊇ A} v(B)``          (m → q, Eq. 2.17),
* superset Möbius  ``(M' v)(A) = Σ_{B ⊇ A} (−1)^{|B\\A|} v(B)`` (q → m, Eq. 2.18),

are each computed by n vectorised "butterfly" passes, O(n·2^n) operations instead of
the O(4^n) of the definitions (the fast Möbius transform of Thoma 1989 / Kennes 1992).
Pass *i* views the vector as shape (2^{n−i−1}, 2, 2^i) and adds (or subtracts) the
half without element *i* into the half with it (subset) or the other way round
(superset). The multiplicative variants replace + by × and − by ÷; they give
the conjunctive weights of Eq. (2.46) without logarithms, exactly for Fractions.

Every transform works on float arrays and on object arrays of ``fractions.Fraction``
(exact), and returns a new array. (Internally, :mod:`ebf.mass` and :mod:`ebf.rules` run
the same passes in place on vectors they have just built, via ``transform_inplace``.)
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from .errors import AccuracyError, FrameError, FrameTooLargeError, ShapeError
from .validation import as_masses, check_count, check_option

__all__ = [
    "MAX_DENSE_BITS",
    "MAX_EXACT_DENSE_BITS",
    "check_dense_size",
    "dense_zeros",
    "subset_zeta",
    "subset_mobius",
    "superset_zeta",
    "superset_mobius",
    "subset_zeta_mul",
    "subset_mobius_mul",
    "superset_zeta_mul",
    "superset_mobius_mul",
    "transform_inplace",
    "complement_index",
]

#: largest frame for which dense float vectors (2^n × 8 bytes) are built: 2^26 → 512 MiB
MAX_DENSE_BITS = 26
#: largest frame for dense vectors of exact Fractions (Python objects are slow and big)
MAX_EXACT_DENSE_BITS = 20


def check_dense_size(n: int, exact: bool = False) -> None:
    """Raise :class:`FrameTooLargeError` if a dense 2^n vector is too large.

    Parameters
    ----------
    n : int
        Number of frame elements.
    exact : bool
        Whether the vector would hold Fractions (limit 2^20) rather than floats (limit 2^26).

    Raises
    ------
    FrameError
        If ``n`` is not a non-negative integer.
    FrameTooLargeError
        If 2^n entries exceed the limit.

    Examples
    --------
    >>> check_dense_size(10)  # fine: 1024 floats
    """
    n = check_count(n, "n (the number of frame elements)", error=FrameError)
    limit = MAX_EXACT_DENSE_BITS if exact else MAX_DENSE_BITS
    if n > limit:
        kind = "exact (Fraction)" if exact else "float"
        raise FrameTooLargeError(
            f"a frame of {n} elements is too large for a dense {kind} representation "
            f"(2^{n} entries; the limit is 2^{limit}); use the sparse mass-function operations, "
            "per-set queries such as m.pl(A), or focal-set samples (ebf.sample_focal_sets)"
        )


def dense_zeros(n: int, exact: bool) -> np.ndarray:
    """A zero vector of length 2^n: float64, or object filled with ``Fraction(0)``.

    Parameters
    ----------
    n : int
        Number of frame elements.
    exact : bool
        Fractions (object dtype) instead of floats.

    Returns
    -------
    numpy.ndarray
        The zero vector, indexed by subset mask.

    Raises
    ------
    FrameError, FrameTooLargeError
        As :func:`check_dense_size`.

    Examples
    --------
    >>> dense_zeros(2, exact=False).tolist()
    [0.0, 0.0, 0.0, 0.0]
    """
    check_dense_size(n, exact)
    if exact:
        return np.full(1 << n, Fraction(0), dtype=object)
    return np.zeros(1 << n)


def _bits(v: np.ndarray) -> int:
    size = v.shape[0]
    n = size.bit_length() - 1
    if size < 1 or size != 1 << n:
        raise ShapeError(f"a dense vector must have length 2^n, got {size}")
    return n


def _prepare(v: np.ndarray, divides: bool = False) -> np.ndarray:
    """A private, contiguous float64 (or Fraction object) copy of ``v`` that the passes may overwrite.

    Entries must be finite real numbers (an object array of ints/Fractions stays exact); a
    transform that divides (``divides``) also needs them non-zero.
    """
    arr = v if isinstance(v, np.ndarray) else np.asarray(v, dtype=object)
    if arr.ndim != 1:
        raise ShapeError(f"a dense vector must be 1-d of length 2^n, got shape {arr.shape}")
    _bits(arr)
    check_dense_size(_bits(arr), exact=arr.dtype == object)
    if arr.dtype.kind in "iu":
        arr = arr.astype(np.float64)
    # as_masses returns a fresh array (astype copies; object arrays are rebuilt)
    out, _ = as_masses(arr, "the dense vector", nonnegative=False, error=ShapeError)
    if out is arr:
        out = out.copy()
    if divides and (np.any(out == 0) if out.dtype != object else any(x == 0 for x in out)):
        raise ShapeError("a multiplicative Möbius transform divides by the entries, so they must be non-zero")
    return out


_UFUNCS = {"+": np.add, "-": np.subtract, "*": np.multiply, "/": np.true_divide}

#: passes for bits below this run as 2^i one-dimensional strided operations (see transform_inplace)
_SMALL_BLOCK_BITS = 3
#: from this bit on, blocks of 2^i elements are long enough to be worked on in place (see below)
_DIRECT_BLOCK_BITS = 6
#: numpy's ufunc buffer size (elements) during those passes; its minimum, 16
_DIRECT_BUFSIZE = 16


def transform_inplace(out: np.ndarray, superset: bool, op: str) -> np.ndarray:
    """The n butterfly passes of one zeta or Möbius transform, on ``out`` itself (Eq. 2.11, 2.18).

    The fast form behind every dense transform: with ``op="+"`` the zeta transform
    (subset: b(A) = Σ_{B⊆A} m(B), Eq. 2.11; superset: q(A) = Σ_{B⊇A} m(B), Eq. 2.18), with
    ``op="-"`` its Möbius inverse, and ``"*"``/``"/"`` the multiplicative versions (Eq. 2.46).
    O(n·2^n). The public transforms (:func:`subset_zeta`, ...) pass a fresh copy; ebf's dense
    paths pass vectors they have just built, which saves one 2^n copy per transform.

    Parameters
    ----------
    out : numpy.ndarray
        A writeable, C-contiguous 1-d float64 or object array of length 2^n that the caller owns.
    superset : bool
        Sum over supersets (True) or subsets (False).
    op : {"+", "-", "*", "/"}
        The pass's operation.

    Returns
    -------
    numpy.ndarray
        ``out``, transformed.

    Raises
    ------
    ShapeError
        If ``out`` is not a writeable contiguous 1-d float64/object array of length 2^n.
    OptionError
        For an unknown ``op``.
    """
    if not isinstance(out, np.ndarray) or out.ndim != 1 or not out.flags.c_contiguous or not out.flags.writeable:
        raise ShapeError("an in-place dense transform needs a writeable, contiguous 1-d numpy array")
    if out.dtype != object and out.dtype != np.float64:
        raise ShapeError(f"an in-place dense transform needs a float64 or object (Fraction) array, got {out.dtype}")
    n = _bits(out)
    ufunc = _UFUNCS[check_option(op, tuple(_UFUNCS), "op")]
    src, dst = (1, 0) if superset else (0, 1)
    bufsize = np.getbufsize() if n > _DIRECT_BLOCK_BITS else None
    try:
        for i in range(n):
            view = out.reshape(-1, 2, 1 << i)  # a view, since out is contiguous
            if i < _SMALL_BLOCK_BITS and n > _DIRECT_BLOCK_BITS:
                # With blocks of only 2^i elements numpy would call its inner loop once per tiny
                # block (and buffer the operands, as the two halves interleave in memory); 2^i
                # long strided passes, one per offset inside the block, are several times faster
                # (for short vectors the extra calls would cost more than they save).
                for j in range(1 << i):
                    a = view[:, dst, j]
                    ufunc(a, view[:, src, j], out=a)
                continue
            if i == _DIRECT_BLOCK_BITS:
                # numpy copies these 2-d views through its ufunc buffers (8192 elements by
                # default), which pays off for short blocks only; with the smallest buffer it
                # runs over blocks of >= 64 elements in place, about twice as fast.
                np.setbufsize(_DIRECT_BUFSIZE)
            a = view[:, dst, :]
            ufunc(a, view[:, src, :], out=a)
    finally:
        if bufsize is not None:
            np.setbufsize(bufsize)
    # Whatever the strategy, every entry receives exactly the same operations in the same
    # order as in the plain blockwise passes, so the results are bit-for-bit identical.
    return out


def _butterfly(v: np.ndarray, superset: bool, op: str) -> np.ndarray:
    out = _prepare(v, divides=op == "/")
    if out.dtype == object:
        return transform_inplace(out, superset, op)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore", under="ignore"):
        out = transform_inplace(out, superset, op)
    if not np.all(np.isfinite(out)):
        raise AccuracyError("the transform overflowed the float range (an entry became inf or NaN); "
                            "pass an object array of Fractions for exact arithmetic")
    return out


_TRANSFORM_DOC = """

    Parameters
    ----------
    v : array_like
        A dense vector of length 2^n indexed by subset mask: finite real numbers; an object array
        of ints/Fractions is transformed exactly.{extra}

    Returns
    -------
    numpy.ndarray
        A new vector (float64, or object of Fractions).

    Raises
    ------
    ShapeError
        Not 1-d of length 2^n, non-real or non-finite entries{zero}.
    FrameTooLargeError
        Beyond 2^26 float (2^20 exact) entries.
    AccuracyError
        A float result that overflows.
"""


def _document(fn, example: str, divides: bool = False):
    fn.__doc__ += _TRANSFORM_DOC.format(
        extra=" Every entry must be non-zero (the transform divides by them)." if divides else "",
        zero=", or a zero entry" if divides else "") + example
    return fn


def subset_zeta(v: np.ndarray) -> np.ndarray:
    """``Σ_{B ⊆ A} v(B)`` for every A: m → b (Eq. 2.10)."""
    return _butterfly(v, superset=False, op="+")


def subset_mobius(v: np.ndarray) -> np.ndarray:
    """``Σ_{B ⊆ A} (−1)^{|A \\ B|} v(B)`` for every A: b → m (Eq. 2.11)."""
    return _butterfly(v, superset=False, op="-")


def superset_zeta(v: np.ndarray) -> np.ndarray:
    """``Σ_{B ⊇ A} v(B)`` for every A: m → q (Eq. 2.17)."""
    return _butterfly(v, superset=True, op="+")


def superset_mobius(v: np.ndarray) -> np.ndarray:
    """``Σ_{B ⊇ A} (−1)^{|B \\ A|} v(B)`` for every A: q → m (Eq. 2.18)."""
    return _butterfly(v, superset=True, op="-")


def subset_zeta_mul(v: np.ndarray) -> np.ndarray:
    """``Π_{B ⊆ A} v(B)`` for every A."""
    return _butterfly(v, superset=False, op="*")


def subset_mobius_mul(v: np.ndarray) -> np.ndarray:
    """``Π_{B ⊆ A} v(B)^{(−1)^{|A \\ B|}}`` for every A (inverse of :func:`subset_zeta_mul`)."""
    return _butterfly(v, superset=False, op="/")


def superset_zeta_mul(v: np.ndarray) -> np.ndarray:
    """``Π_{B ⊇ A} v(B)`` for every A."""
    return _butterfly(v, superset=True, op="*")


def superset_mobius_mul(v: np.ndarray) -> np.ndarray:
    """``Π_{B ⊇ A} v(B)^{(−1)^{|B \\ A|}}`` for every A; with v = q this is 1/w of Eq. (2.46)."""
    return _butterfly(v, superset=True, op="/")


_document(subset_zeta, """
    Examples
    --------
    >>> subset_zeta([0.0, 0.5, 0.25, 0.25]).tolist()  # m -> b on a two-element frame
    [0.0, 0.5, 0.25, 1.0]
""")
_document(subset_mobius, """
    Examples
    --------
    >>> subset_mobius([0.0, 0.5, 0.25, 1.0]).tolist()
    [0.0, 0.5, 0.25, 0.25]
""")
_document(superset_zeta, """
    Examples
    --------
    >>> superset_zeta([0.0, 0.5, 0.25, 0.25]).tolist()  # m -> q
    [1.0, 0.75, 0.5, 0.25]
""")
_document(superset_mobius, """
    Examples
    --------
    >>> superset_mobius([1.0, 0.75, 0.5, 0.25]).tolist()
    [0.0, 0.5, 0.25, 0.25]
""")
_document(subset_zeta_mul, """
    Examples
    --------
    >>> subset_zeta_mul([1.0, 2.0, 3.0, 4.0]).tolist()
    [1.0, 2.0, 3.0, 24.0]
""")
_document(subset_mobius_mul, """
    Examples
    --------
    >>> subset_mobius_mul([1.0, 2.0, 3.0, 24.0]).tolist()
    [1.0, 2.0, 3.0, 4.0]
""", divides=True)
_document(superset_zeta_mul, """
    Examples
    --------
    >>> superset_zeta_mul([1.0, 2.0, 3.0, 4.0]).tolist()
    [24.0, 8.0, 12.0, 4.0]
""")
_document(superset_mobius_mul, """
    Examples
    --------
    >>> superset_mobius_mul([24.0, 8.0, 12.0, 4.0]).tolist()
    [1.0, 2.0, 3.0, 4.0]
""", divides=True)


def complement_index(n: int) -> np.ndarray:
    """Index array mapping A to Θ \\ A (so ``v[complement_index(n)]`` is ``A ↦ v(Ā)``).

    Parameters
    ----------
    n : int
        Number of frame elements.

    Returns
    -------
    numpy.ndarray
        int64 array of length 2^n with entry A equal to the mask of Θ \\ A.

    Raises
    ------
    FrameError, FrameTooLargeError
        As :func:`check_dense_size`.

    Examples
    --------
    >>> complement_index(2).tolist()
    [3, 2, 1, 0]
    """
    check_dense_size(n)
    return (1 << n) - 1 - np.arange(1 << n, dtype=np.int64)
