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

from .errors import FrameTooLargeError, ShapeError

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
    """Raise :class:`FrameTooLargeError` if a dense 2^n vector is too large."""
    limit = MAX_EXACT_DENSE_BITS if exact else MAX_DENSE_BITS
    if n > limit:
        kind = "exact (Fraction)" if exact else "float"
        raise FrameTooLargeError(
            f"a frame of {n} elements is too large for a dense {kind} representation "
            f"(2^{n} entries; the limit is 2^{limit}); use the sparse mass-function operations, "
            "per-set queries such as m.pl(A), or focal-set samples (ebf.sample_focal_sets)"
        )


def dense_zeros(n: int, exact: bool) -> np.ndarray:
    """A zero vector of length 2^n: float64, or object filled with ``Fraction(0)``."""
    check_dense_size(n, exact)
    if exact:
        return np.full(1 << n, Fraction(0), dtype=object)
    return np.zeros(1 << n)


def _bits(v: np.ndarray) -> int:
    size = v.shape[0]
    n = size.bit_length() - 1
    if size != 1 << n:
        raise ShapeError(f"a dense vector must have length 2^n, got {size}")
    return n


def _prepare(v: np.ndarray) -> np.ndarray:
    """A private, contiguous float64 (or object) copy of ``v`` that the passes may overwrite."""
    arr = np.asarray(v)
    if arr.ndim != 1:
        raise ShapeError(f"a dense vector must be 1-d of length 2^n, got shape {arr.shape}")
    # one copy only: astype(copy=True) already yields a fresh C-contiguous array
    out = arr.copy() if arr.dtype == object else arr.astype(np.float64, copy=True)
    check_dense_size(_bits(out), exact=out.dtype == object)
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
        If ``out`` is not a writeable contiguous 1-d array.
    """
    if out.ndim != 1 or not out.flags.c_contiguous or not out.flags.writeable:
        raise ShapeError("an in-place dense transform needs a writeable, contiguous 1-d array")
    n = _bits(out)
    ufunc = _UFUNCS[op]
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
    return transform_inplace(_prepare(v), superset, op)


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


def complement_index(n: int) -> np.ndarray:
    """Index array mapping A to Θ \\ A (so ``v[complement_index(n)]`` is ``A ↦ v(Ā)``)."""
    return (1 << n) - 1 - np.arange(1 << n, dtype=np.int64)
