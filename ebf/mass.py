"""Mass functions and their representations (thesis Sect. 2.1).

A :class:`MassFunction` stores only its focal sets (Eq. 2.5): a sorted array of
bitmasks (int64 up to 63 elements, Python ints beyond) and a parallel array of masses
(``float64``, or ``object`` holding ``fractions.Fraction`` for exact arithmetic).
Converting to or from a dense vector of length 2^n is a single numpy scatter/gather;
the other representations — b (Eq. 2.10), bel (2.6–2.8), pl (2.12–2.15), q (2.17) and
the conjunctive weights w (2.46) — come from the fast transforms of
:mod:`ebf.transforms` for all sets at once, or from their definitions for one set.

Masses are *exact* when every mass given is an ``int`` or a ``Fraction``; one float makes
the whole function float. Exact inputs give exact outputs throughout Chapter 2.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator, Mapping
from fractions import Fraction
from numbers import Real
from typing import Any

import numpy as np

from .errors import (AccuracyError, DogmaticError, FrameMismatchError, FrameTooLargeError, MassError, SubsetError,
                     TotalConflictError)
from .frame import Frame, SubsetLike, mask_dtype, popcount
from .validation import as_masses, check_count, check_option, check_real
from . import transforms as T

__all__ = ["MassFunction", "SUM_TOL", "ZERO_TOL", "REPRESENTATIONS", "as_frame", "same_frame", "require_mass_function"]

#: a float mass function's masses must sum to 1 within this absolute tolerance
SUM_TOL = 1e-9
#: float entries of a dense vector with |v| <= ZERO_TOL count as zero (rounding of the transforms)
ZERO_TOL = 1e-12
#: names accepted by ``to_dense`` / ``from_dense``
REPRESENTATIONS = ("m", "b", "bel", "pl", "q", "w")
#: the definitional single-set w (Eq. 2.46) enumerates 2^(n-|A|) supersets; refuse beyond this
_MAX_SUPERSET_BITS = 20


def as_frame(frame: Frame | str | Iterable) -> Frame:
    """``frame`` itself if it is a :class:`Frame`, else ``Frame(frame)``.

    Parameters
    ----------
    frame : Frame or str or iterable of labels
        A frame, or the labels of one.

    Returns
    -------
    Frame

    Raises
    ------
    FrameError
        If the labels do not make a frame.

    Examples
    --------
    >>> as_frame("ab")
    Frame('ab')
    """
    return frame if isinstance(frame, Frame) else Frame(frame)


def require_mass_function(m: Any, name: str = "m") -> MassFunction:
    """Return ``m`` if it is a :class:`~ebf.MassFunction`, else raise :class:`~ebf.MassError`.

    Parameters
    ----------
    m : object
        The argument to check.
    name : str
        The parameter's name, for the message.

    Returns
    -------
    MassFunction
        ``m`` itself.

    Raises
    ------
    MassError
        If ``m`` is not a MassFunction (e.g. a dict of masses, or None).

    Examples
    --------
    >>> require_mass_function(MassFunction("ab", {"a": 1}))["a"]
    Fraction(1, 1)
    """
    if not isinstance(m, MassFunction):
        raise MassError(f"{name} must be an ebf.MassFunction, got {type(m).__name__}; "
                        f"build one with ebf.MassFunction(frame, {{subset: mass, ...}})")
    return m


def same_frame(*ms: "MassFunction") -> Frame:
    """The common frame of ``ms``; :class:`FrameMismatchError` if they differ.

    Parameters
    ----------
    *ms : MassFunction
        One or more mass functions.

    Returns
    -------
    Frame
        Their common frame.

    Raises
    ------
    MassError
        If an argument is not a MassFunction.
    FrameMismatchError
        If the frames differ.

    Examples
    --------
    >>> m = MassFunction.vacuous("ab")
    >>> same_frame(m, m)
    Frame('ab')
    """
    for i, m in enumerate(ms):
        require_mass_function(m, f"argument {i + 1}")
    frame = ms[0].frame
    for m in ms[1:]:
        if m.frame != frame:
            raise FrameMismatchError(
                f"mass functions are defined on different frames, {frame!r} and {m.frame!r}; "
                "combine them on a common frame (see ebf.vacuous_extension for product frames)"
            )
    return frame


def _check_values(values: np.ndarray, exact: bool, where: str = "") -> None:
    if not exact:
        bad = ~np.isfinite(values)
        if bad.any():
            raise MassError(f"mass {float(values[bad][0])}{where} is not a finite number; masses must be finite and in [0, 1]")
    neg = values < 0
    if np.any(neg):
        raise MassError(f"mass {values[neg][0]}{where} is negative; masses must be >= 0")


def _has_fraction(values: Any) -> bool:
    """Whether a (nested) sequence holds a Fraction (then a dense vector given as a list is exact)."""
    return any(isinstance(v, Fraction) for v in np.asarray(values, dtype=object).ravel().tolist())


def _sum(values: np.ndarray, exact: bool):
    if exact:
        total = Fraction(0)
        for v in values:  # Fractions: exact accumulation
            total += v
        return total
    if values.size and float(np.max(values)) > _SCALE_ABOVE:  # the sum may overflow: inf, never OverflowError
        e = math.frexp(float(np.max(values)))[1]
        return math.ldexp(_sum(np.ldexp(values, -e), False), e) if e < 1024 else math.inf
    return float(math.fsum(values.tolist())) if values.size < 4096 else float(np.sum(values))


#: float masses above this are divided by a power of two before being summed (no overflow of the sum)
_SCALE_ABOVE = 2.0 ** 1000


def _rescaled(values: np.ndarray) -> np.ndarray:
    """Float values times a power of two (exact) so that the largest is in [0.5, 1), if it is huge or tiny."""
    if values.dtype == object or not values.size:
        return values
    top = float(np.max(values))
    if 0 < top and not 2.0 ** -1000 < top < _SCALE_ABOVE:
        return np.ldexp(values, -math.frexp(top)[1])
    return values


def aggregate(masks: np.ndarray, values: np.ndarray, n: int, exact: bool) -> tuple[np.ndarray, np.ndarray]:
    """Sum ``values`` over equal ``masks``: sorted unique masks and their totals (no zero removal)."""
    masks = np.asarray(masks)
    if masks.size == 0:
        return masks.astype(mask_dtype(n)), values
    sm, order = _stable_sort(masks)
    sv = values[order]
    starts = np.flatnonzero(np.concatenate(([True], sm[1:] != sm[:-1])))
    return sm[starts], np.add.reduceat(sv, starts)


def _stable_sort(masks: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(masks[order], order)`` with ``order = np.argsort(masks, kind="stable")``.

    numpy's stable sort of int64 is a timsort, several times slower than its (SIMD, unstable)
    default sort. When mask and position fit together in 63 bits, each entry is packed into the
    distinct key ``mask << p | position``: sorting the keys orders equal masks by position, which
    is exactly the stable order, so the same permutation (and hence the same sums) results.
    """
    if masks.dtype == np.int64 and masks.size > 1:
        lo, hi = int(masks.min()), int(masks.max())
        pos_bits = (masks.size - 1).bit_length()
        if lo >= 0 and hi.bit_length() + pos_bits <= 63:
            keys = masks << pos_bits
            keys |= np.arange(masks.size, dtype=np.int64)
            keys.sort()
            order = keys & ((1 << pos_bits) - 1)
            keys >>= pos_bits
            return keys, order
    order = np.argsort(masks, kind="stable")
    return masks[order], order


class MassFunction(Mapping):
    """A mass function m : 2^Θ → [0, 1] with Σ m(A) = 1 (Eq. 2.2).

    Parameters
    ----------
    frame : Frame or str or iterable of labels
        The frame of discernment Θ.
    masses : mapping subset -> mass
        Subsets in any form accepted by :meth:`Frame.mask` (``"ab"``, ``{"a", "b"}``,
        ``0b011``); masses are floats, or ints/Fractions for an exact mass function.
        Zero masses are allowed and dropped; ∅ may receive mass (unnormalized, TBM).
    normalize : bool, default False
        If True, the masses are first divided by their total and any mass on ∅ is
        removed as in Eq. (2.4), so the result is normalized; use this to build a
        mass function from counts or un-normalized weights. If False the masses
        must sum to 1 (exactly for exact masses, within ``SUM_TOL`` = 1e-9 for floats).

    Examples
    --------
    >>> F = Frame("abc")
    >>> m = MassFunction(F, {"a": 0.5, "ab": 0.3, "abc": 0.2})
    >>> m["ab"], m.bel("ab"), m.pl("b"), m.q("a")
    (0.3, 0.8, 0.5, 1.0)
    """

    __slots__ = ("_frame", "_masks", "_values", "_exact")

    def __init__(self, frame: Frame | str | Iterable, masses: Mapping[SubsetLike, Any] | None = None, *, normalize: bool = False):
        frame = as_frame(frame)
        masses = {} if masses is None else masses
        if not isinstance(masses, Mapping):
            raise MassError(f"masses must be a mapping subset -> mass, got {type(masses).__name__}")
        keys, vals, seen = [], [], {}
        for key, val in masses.items():
            mask = frame.mask(key)
            if mask in seen:
                raise SubsetError(
                    f"subset {frame.format(mask)} is given twice (as {seen[mask]!r} and {key!r}); give each subset once"
                )
            seen[mask] = key
            if isinstance(val, (bool, np.bool_)) or not isinstance(val, (Real, np.number)):
                raise MassError(f"mass of {frame.format(mask)} is {val!r}; masses must be real numbers")
            keys.append(mask)
            vals.append(val)
        values, exact = as_masses(vals, "masses") if vals else (np.zeros(0), False)
        masks = np.array(keys, dtype=mask_dtype(frame.n))
        self._set(frame, masks, values, exact, normalize=normalize, check_sum=True)

    # -- construction ----------------------------------------------------
    def _set(self, frame: Frame, masks: np.ndarray, values: np.ndarray, exact: bool, *, normalize: bool, check_sum: bool,
             unique: bool = False) -> None:
        # ``unique``: the caller guarantees sorted, duplicate-free masks (e.g. the indices of a dense
        # vector), so the argsort in aggregate() — a full 2^n sort for dense results — is skipped.
        if masks.size:
            if not unique:
                masks, values = aggregate(masks, values, frame.n, exact)
            keep = values != 0
            if not keep.all():
                masks, values = masks[keep], values[keep]
        if normalize:
            # Masks are sorted and unique here, so ∅ (mask 0) can only be the first entry: slicing
            # it off avoids two boolean gathers of 2^n entries for dense results.
            start = 1 if masks.size and masks[0] == 0 else 0
            # huge (1e308) or tiny masses: scale by a power of two first, so the sum cannot overflow
            rest = _rescaled(values[start:])
            # sum the non-empty masses directly: 1 − m(∅) would cancel catastrophically under high conflict
            nonempty_total = _sum(rest, exact)
            if nonempty_total <= 0:
                raise TotalConflictError(
                    "cannot normalize: all mass is on the empty set (or there is none); keep the mass function "
                    "unnormalized (if it came from a combination, the evidence is flatly contradictory)"
                )
            masks, values = masks[start:], rest / nonempty_total
            if not exact and values.size and not values.min() > 0:
                # a mass far below the total (5e-324 next to 1) can underflow to 0 when divided:
                # it is no longer a focal set (Eq. 2.5)
                keep = values > 0
                masks, values = masks[keep], values[keep]
        elif check_sum:
            total = _sum(values, exact)
            if (exact and total != 1) or (not exact and abs(total - 1.0) > SUM_TOL):
                raise MassError(
                    f"masses sum to {total}, expected 1"
                    + ("" if exact else f" (within {SUM_TOL:g})")
                    + "; pass normalize=True to divide by the total"
                )
        self._frame, self._masks, self._values, self._exact = frame, masks, values, exact

    @classmethod
    def _from_arrays(cls, frame: Frame, masks: np.ndarray, values: np.ndarray, exact: bool, *, normalize: bool = False,
                     check_sum: bool = False, unique: bool = False) -> "MassFunction":
        """Trusted constructor for internal use: arrays may contain duplicates and zeros
        (unless ``unique``: then the masks must already be sorted and duplicate-free)."""
        self = object.__new__(cls)
        masks = np.asarray(masks)
        if masks.dtype != mask_dtype(frame.n):
            masks = masks.astype(mask_dtype(frame.n))
        self._set(frame, masks, np.asarray(values), exact, normalize=normalize, check_sum=check_sum, unique=unique)
        return self

    @classmethod
    def _from_dense_m(cls, frame: Frame, m: np.ndarray, exact: bool, *, normalize: bool = False, check_sum: bool = False,
                      atol: float = ZERO_TOL, representation: str = "m") -> "MassFunction":
        """Trusted constructor from a dense mass vector ``m`` (float64 or object) that the caller
        hands over: the result may keep views of it, so it must not be modified afterwards.

        Float entries with |m| <= ``atol`` are dropped as rounding noise; negative ones left raise.
        """
        size = m.shape[0]
        if exact:
            nonzero = m != 0
        else:
            # |m| > atol without the 2^n temporary of np.abs
            nonzero = m > atol
            nonzero |= m < -atol
        count = int(np.count_nonzero(nonzero))
        dtype = mask_dtype(frame.n)
        # Dense results usually have every entry non-zero, or all but m(∅) after normalization:
        # then the masks are a plain range and the masses a view, with no 2^n index/gather pass.
        if count == size:
            masks, values = np.arange(size, dtype=dtype), m
        elif count == size - 1 and not nonzero[0]:
            masks, values = np.arange(1, size, dtype=dtype), m[1:]
        else:
            idx = np.flatnonzero(nonzero)
            masks, values = idx.astype(dtype, copy=False), m[idx]
        _check_values(values, exact, where=f" (from the {representation} vector)")
        return cls._from_arrays(frame, masks, values, exact, normalize=normalize, check_sum=check_sum, unique=True)

    @classmethod
    def from_arrays(cls, frame: Frame | str | Iterable, masks: Any, masses: Any, *,
                    normalize: bool = False) -> "MassFunction":
        """Build from parallel arrays of masks and masses (duplicates are summed), validated.

        The fast path for many focal sets: no Python loop over them for float masses. Masses are
        checked as in the constructor (:func:`ebf.validation.as_masses`): real numbers only — no
        booleans, strings or complex numbers —, finite and non-negative; an integer dtype or
        ints/Fractions in an object array give an exact mass function.

        Parameters
        ----------
        frame : Frame or str or iterable of labels
            The frame Θ.
        masks : array_like of int
            Bitmasks of the focal sets, 0 <= mask < 2^n (1-d).
        masses : array_like
            Their masses, parallel to ``masks``.
        normalize : bool
            Divide by the total and drop m(∅) (Eq. 2.4) instead of requiring a sum of 1.

        Returns
        -------
        MassFunction

        Raises
        ------
        SubsetError
            Masks that are not integers or lie outside [0, 2^n).
        MassError
            Arrays of different shapes, invalid masses, or masses not summing to 1.
        TotalConflictError
            ``normalize=True`` with all mass on ∅.

        Examples
        --------
        >>> m = MassFunction.from_arrays("abc", [1, 3, 1], [0.25, 0.5, 0.25])
        >>> m["a"], m["ab"]
        (0.5, 0.5)
        """
        frame = as_frame(frame)
        # a list is read element by element, so that [1, True] is not silently the int array [1, 1]
        masks = np.asarray(masks) if isinstance(masks, np.ndarray) else np.asarray(masks, dtype=object)
        if masks.dtype == object:
            flat = masks.ravel().tolist()
            for x in flat:
                if isinstance(x, (bool, np.bool_)) or not isinstance(x, (int, np.integer)):
                    raise SubsetError(f"masks must be integers (bitmasks), got {x!r}")
            flat = [int(x) for x in flat]
            if flat and (min(flat) < 0 or max(flat) > frame.full):
                raise SubsetError(f"masks must lie in [0, 2**{frame.n}); got values from {min(flat)} to {max(flat)}")
            masks = np.array(flat, dtype=mask_dtype(frame.n)).reshape(masks.shape)
        elif masks.size or masks.dtype.kind not in "iuf":
            if not np.issubdtype(masks.dtype, np.integer):
                raise SubsetError(f"masks must be integers (bitmasks), got dtype {masks.dtype}")
            if masks.min() < 0 or (frame.n < 63 and masks.max() > frame.full):
                raise SubsetError(f"masks must lie in [0, 2**{frame.n}); got values from {masks.min()} to {masks.max()}")
        values, exact = as_masses(masses, "masses")
        if masks.shape != values.shape or masks.ndim != 1:
            raise MassError(f"masks and masses must be 1-d arrays of equal length, got shapes {masks.shape} and {values.shape}")
        if not values.size:
            exact = False
        self = object.__new__(cls)
        self._set(frame, masks.astype(mask_dtype(frame.n)), values, exact, normalize=normalize, check_sum=True)
        return self

    @classmethod
    def from_dense(cls, frame: Frame | str | Iterable, vector: Any, representation: str = "m", *,
                   normalize: bool = False, atol: float | None = None) -> "MassFunction":
        """Build a mass function from a dense vector of length 2^n indexed by mask.

        ``representation`` names what the vector holds: ``"m"``, ``"b"`` (Eq. 2.10, inverted by
        the subset Möbius transform 2.11), ``"bel"`` (2.6; m(∅) = 1 − bel(Θ)), ``"pl"``
        (2.12–2.14; b(Ā) = 1 − pl(A)), ``"q"`` (2.17, inverted by 2.18) or ``"w"``
        (conjunctive weights, Eq. 2.45–2.46; the entry of Θ is ignored).

        Parameters
        ----------
        frame : Frame or str or iterable of labels
            The frame Θ of n elements.
        vector : array_like
            2^n real numbers (booleans, strings and complex numbers are refused). A numeric array is
            read as floats; an object array of ints/Fractions gives an exact mass function.
        representation : {"m", "b", "bel", "pl", "q", "w"}
            What ``vector`` holds.
        normalize : bool
            Normalize the resulting masses (Eq. 2.4) instead of requiring a sum of 1.
        atol : float, optional
            After the transform back to m, float masses with |m| <= ``atol`` are treated as
            rounding noise of the transform and dropped; clearly negative ones raise. The default
            is 0 for ``"m"`` (the vector is taken as given: a tiny mass is a mass) and
            ``ZERO_TOL`` = 1e-12 for the other representations.

        Returns
        -------
        MassFunction

        Raises
        ------
        OptionError
            An unknown ``representation``.
        MassError
            A vector of the wrong length, non-real/NaN/inf entries, or values that are not those of
            a mass function (negative masses, a sum other than 1).
        FrameTooLargeError
            If the frame is too large for a dense vector.

        Examples
        --------
        >>> MassFunction.from_dense("ab", [0, 0.5, 0, 0.5])["a"]
        0.5
        """
        check_option(representation, REPRESENTATIONS, "representation")
        if atol is None:
            atol = 0.0 if representation == "m" else ZERO_TOL
        else:
            atol = check_real(atol, "atol", low=0.0, error=MassError)
        frame = as_frame(frame)
        raw = vector
        if isinstance(raw, np.ndarray) and raw.dtype.kind in "iu":  # a numeric vector is read as floats
            raw = raw.astype(np.float64)
        vec, exact = as_masses(raw, f"the {representation} vector", nonnegative=False)
        if exact and not isinstance(raw, np.ndarray) and not _has_fraction(raw):
            vec, exact = vec.astype(np.float64), False  # a list of plain ints is read as floats, as before
        if vec.shape != (1 << frame.n,):
            raise MassError(f"a dense vector on a frame of {frame.n} elements has length 2^{frame.n} = {1 << frame.n}, got shape {vec.shape}")
        T.check_dense_size(frame.n, exact)
        if vec is raw:
            vec = vec.copy()
        # vec is a private copy, so it may be transformed in place
        m = _dense_to_m(vec, frame.n, representation, exact)
        if not exact and not np.all(np.isfinite(m)):
            raise AccuracyError(f"converting the {representation} vector to masses overflowed the float range; "
                                "give it as exact Fractions (an object array)")
        return cls._from_dense_m(frame, m, exact, normalize=normalize, check_sum=not normalize, atol=atol,
                                 representation=representation)

    # -- the classes of Sect. 2.1.5 ---------------------------------------
    @classmethod
    def vacuous(cls, frame: Frame | str | Iterable, exact: bool = True) -> "MassFunction":
        """The vacuous mass function m(Θ) = 1, total ignorance (Eq. 2.20).

        Parameters
        ----------
        frame : Frame or str or iterable of labels
            The frame Θ.
        exact : bool
            Fraction mass (default) or float.

        Returns
        -------
        MassFunction

        Raises
        ------
        FrameError
            If ``frame`` is not a frame.

        Examples
        --------
        >>> MassFunction.vacuous("ab").is_vacuous
        True
        """
        frame = as_frame(frame)
        return cls(frame, {frame.full: Fraction(1) if exact else 1.0})

    @classmethod
    def categorical(cls, frame: Frame | str | Iterable, subset: SubsetLike, exact: bool = True) -> "MassFunction":
        """The categorical mass function m(A) = 1 (Eq. 2.19); A must not be ∅.

        Parameters
        ----------
        frame : Frame or str or iterable of labels
            The frame Θ.
        subset : int, str or iterable of labels
            The focal set A ≠ ∅.
        exact : bool
            Fraction mass (default) or float.

        Returns
        -------
        MassFunction

        Raises
        ------
        SubsetError
            If A is ∅ or cannot be read on the frame.
        """
        frame = as_frame(frame)
        mask = frame.mask(subset)
        if mask == 0:
            raise SubsetError("a categorical mass function needs a non-empty focal set; m(∅) = 1 is total conflict")
        return cls(frame, {mask: Fraction(1) if exact else 1.0})

    @classmethod
    def simple(cls, frame: Frame | str | Iterable, subset: SubsetLike, w: float | Fraction) -> "MassFunction":
        """The simple mass function A^w: m(A) = 1 − w, m(Θ) = w, A ⊂ Θ, 0 ≤ w ≤ 1 (Eq. 2.21–2.22).

        Parameters
        ----------
        frame : Frame or str or iterable of labels
            The frame Θ.
        subset : int, str or iterable of labels
            The focal set A, a strict subset of Θ.
        w : float or Fraction
            The weight, in [0, 1] (a Fraction or int gives an exact mass function).

        Returns
        -------
        MassFunction

        Raises
        ------
        SubsetError
            If A = Θ or cannot be read.
        MassError
            If ``w`` is not a real number in [0, 1].

        Examples
        --------
        >>> MassFunction.simple("ab", "a", 0.25)["a"]
        0.75
        """
        frame = as_frame(frame)
        mask = frame.mask(subset)
        if mask == frame.full:
            raise SubsetError("a simple mass function's focal set must be a strict subset of Θ")
        if isinstance(w, (bool, np.bool_)) or not isinstance(w, (Real, np.number)) or isinstance(w, complex) \
                or not (math.isfinite(w) and 0 <= w <= 1):
            raise MassError(f"the weight of a simple mass function must be a real number in [0, 1], got {w!r}")
        return cls(frame, {mask: 1 - w, frame.full: w})

    @classmethod
    def bayesian(cls, frame: Frame | str | Iterable, probabilities: Mapping | Iterable, *,
                 normalize: bool = False) -> "MassFunction":
        """A Bayesian mass function (a probability function) from label -> probability (Eq. 2.27–2.29).

        Its belief and plausibility coincide with the probability, bel = pl = P (Eq. 2.28).

        Parameters
        ----------
        frame : Frame or str or iterable of labels
            The frame Θ.
        probabilities : mapping label -> p, or sequence of p in frame order
            The probabilities of the elements.
        normalize : bool
            Divide by the total instead of requiring a sum of 1.

        Returns
        -------
        MassFunction

        Raises
        ------
        MassError
            Wrong number of entries, non-real, negative or NaN values, or a sum other than 1.
        SubsetError
            An unknown label.
        """
        frame = as_frame(frame)
        if isinstance(probabilities, Mapping):
            masses = {1 << frame.index(lab): p for lab, p in probabilities.items()}
        else:
            try:
                ps = list(probabilities)
            except TypeError:
                raise MassError(f"probabilities must be a mapping label -> p or a sequence in frame order, "
                                f"got {type(probabilities).__name__}") from None
            if len(ps) != frame.n:
                raise MassError(f"expected {frame.n} probabilities in frame order, got {len(ps)}")
            masses = {1 << i: p for i, p in enumerate(ps)}
        return cls(frame, masses, normalize=normalize)

    @classmethod
    def consonant(cls, frame: Frame | str | Iterable, masses: Mapping[SubsetLike, Any], *, normalize: bool = False) -> "MassFunction":
        """A consonant mass function: focal sets nested A₀ ⊂ A₁ ⊂ … (Eq. 2.24); checked.

        Parameters
        ----------
        frame : Frame or str or iterable of labels
            The frame Θ.
        masses : mapping subset -> mass
            As for the constructor.
        normalize : bool
            As for the constructor.

        Returns
        -------
        MassFunction

        Raises
        ------
        MassError
            If the focal sets are not nested (or the masses are invalid).
        """
        m = cls(frame, masses, normalize=normalize)
        if not m.is_consonant:
            raise MassError("the focal sets are not nested (A0 ⊂ A1 ⊂ ...); a consonant mass function needs nested focal sets")
        return m

    @classmethod
    def from_possibility(cls, frame: Frame | str | Iterable, possibility: Mapping | Iterable) -> "MassFunction":
        """The consonant mass function whose singleton plausibilities are π(x) (Eq. 2.24–2.26).

        With the distinct values π₁ > π₂ > … > π_k of π, the focal sets are the level sets
        A_j = {x : π(x) ≥ π_j} with m(A_j) = π_j − π_{j+1} (π_{k+1} = 0); if max π < 1 the rest,
        1 − max π, goes to ∅ (unnormalized).

        Parameters
        ----------
        frame : Frame or str or iterable of labels
            The frame Θ.
        possibility : mapping label -> π(x), or sequence in frame order
            Possibility degrees in [0, 1].

        Returns
        -------
        MassFunction

        Raises
        ------
        MassError
            Wrong number of degrees, non-real values, or values outside [0, 1].
        """
        frame = as_frame(frame)
        if isinstance(possibility, Mapping):
            pi = [0] * frame.n
            for lab, p in possibility.items():
                pi[frame.index(lab)] = p
        else:
            try:
                pi = list(possibility)
            except TypeError:
                raise MassError(f"possibility must be a mapping label -> π(x) or a sequence in frame order, "
                                f"got {type(possibility).__name__}") from None
            if len(pi) != frame.n:
                raise MassError(f"expected {frame.n} possibility degrees in frame order, got {len(pi)}")
        arr, exact = as_masses(pi, "possibility degrees")
        if np.any(arr > 1):
            raise MassError("possibility degrees must lie in [0, 1]")
        levels = sorted(set(arr.tolist()), reverse=True)
        masses: dict[int, Any] = {}
        for j, level in enumerate(levels):
            if level == 0:
                continue
            nxt = levels[j + 1] if j + 1 < len(levels) else 0
            mask = int(sum(1 << i for i in range(frame.n) if arr[i] >= level))
            masses[mask] = level - nxt
        top = levels[0] if levels else 0
        if top < 1:
            masses[0] = 1 - top
        return cls(frame, masses)

    # -- mapping protocol --------------------------------------------------
    @property
    def frame(self) -> Frame:
        """The frame of discernment Θ."""
        return self._frame

    @property
    def exact(self) -> bool:
        """True if the masses are Fractions (exact arithmetic)."""
        return self._exact

    @property
    def masks(self) -> np.ndarray:
        """Focal sets as a sorted array of bitmasks (read-only view)."""
        v = self._masks.view()
        v.flags.writeable = False
        return v

    @property
    def masses(self) -> np.ndarray:
        """Masses parallel to :attr:`masks` (read-only view)."""
        v = self._values.view()
        v.flags.writeable = False
        return v

    def _zero(self):
        return Fraction(0) if self._exact else 0.0

    def _scalar(self, x):
        if self._exact:
            return Fraction(x)
        return float(x)

    def __getitem__(self, subset: SubsetLike):
        """m(A), the mass of A (0 if A is not focal)."""
        mask = self._frame.mask(subset)
        i = int(np.searchsorted(self._masks, mask)) if self._masks.size else 0
        if i < self._masks.size and int(self._masks[i]) == mask:
            return self._scalar(self._values[i])
        return self._zero()

    def __iter__(self) -> Iterator[frozenset]:
        return iter(self.focal_sets())

    def __len__(self) -> int:
        return int(self._masks.size)

    def __contains__(self, subset: object) -> bool:
        try:
            mask = self._frame.mask(subset)  # type: ignore[arg-type]
        except SubsetError:
            return False
        i = int(np.searchsorted(self._masks, mask)) if self._masks.size else 0
        return i < self._masks.size and int(self._masks[i]) == mask

    def focal_sets(self) -> list[frozenset]:
        """The focal sets F_m = {A : m(A) > 0} (Eq. 2.5) as frozensets of labels, sorted by mask."""
        return [self._frame.subset(int(x)) for x in self._masks]

    def items(self):  # type: ignore[override]
        """(focal set as frozenset, mass) pairs."""
        return [(self._frame.subset(int(x)), self._scalar(v)) for x, v in zip(self._masks, self._values)]

    def to_dict(self) -> dict[int, Any]:
        """{mask: mass} for the focal sets."""
        return {int(x): self._scalar(v) for x, v in zip(self._masks, self._values)}

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, MassFunction):
            return NotImplemented
        return (self._frame == other._frame and self._masks.size == other._masks.size
                and bool(np.all(self._masks == other._masks)) and bool(np.all(self._values == other._values)))

    __hash__ = None  # type: ignore[assignment]

    def isclose(self, other: "MassFunction", atol: float = 1e-12) -> bool:
        """True if both are on the same frame and every mass differs by at most ``atol``.

        Parameters
        ----------
        other : MassFunction
            The mass function to compare with.
        atol : float
            Absolute tolerance (>= 0).

        Returns
        -------
        bool

        Raises
        ------
        FrameMismatchError
            If the frames differ.
        MassError
            If ``other`` is not a MassFunction or ``atol`` is not a number >= 0.
        """
        same_frame(self, other)
        atol = check_real(atol, "atol", low=0.0, error=MassError)
        masks = np.union1d(self._masks, other._masks)
        return bool(np.all(np.abs(self.masses_at(masks).astype(float) - other.masses_at(masks).astype(float)) <= atol))

    def masses_at(self, masks: np.ndarray) -> np.ndarray:
        """m(A) for an array of subsets given as masks, vectorised (0 where A is not focal).

        Parameters
        ----------
        masks : numpy.ndarray
            Integer bitmasks of subsets (any shape).

        Returns
        -------
        numpy.ndarray
            The masses, of the same shape (object dtype of Fractions for exact mass functions).

        Raises
        ------
        SubsetError
            If ``masks`` are not integers.
        """
        raw = np.asarray(masks) if isinstance(masks, np.ndarray) else np.asarray(masks, dtype=object)
        if raw.dtype == object:
            flat = raw.ravel().tolist()
            if not all(isinstance(x, (int, np.integer)) and not isinstance(x, (bool, np.bool_)) for x in flat):
                raise SubsetError("masses_at needs integer bitmasks")
            masks = np.array(flat, dtype=mask_dtype(self._frame.n)).reshape(raw.shape) if self._frame.n <= 63 and \
                all(0 <= x <= self._frame.full for x in flat) else raw
        elif raw.dtype.kind not in "iu":
            raise SubsetError(f"masses_at needs integer bitmasks, got dtype {raw.dtype}")
        else:
            masks = raw
        out = np.full(masks.shape, self._zero(), dtype=self._values.dtype)
        if self._masks.size and masks.size:
            i = np.searchsorted(self._masks, masks)
            i = np.minimum(i, self._masks.size - 1)
            hit = self._masks[i] == masks
            out[hit] = self._values[i[hit]]
        return out

    def __repr__(self) -> str:
        body = ", ".join(f"{self._frame.format(int(x))}: {v}" for x, v in zip(self._masks[:20], self._values[:20]))
        if self._masks.size > 20:
            body += f", ... ({self._masks.size} focal sets)"
        return f"MassFunction({self._frame!r}, {{{body}}})"

    def __str__(self) -> str:
        return self.__repr__()

    # -- conversions ----------------------------------------------------------
    def to_float(self) -> "MassFunction":
        """The same mass function with float masses."""
        if not self._exact:
            return self
        return MassFunction._from_arrays(self._frame, self._masks.copy(), self._values.astype(np.float64), False)

    def to_exact(self, max_denominator: int | None = None) -> "MassFunction":
        """The same mass function with Fraction masses (each float converted exactly, or
        to the nearest fraction with denominator <= ``max_denominator``); sums are re-checked.

        Parameters
        ----------
        max_denominator : int, optional
            If given (>= 1), round each mass to the nearest fraction with at most this denominator
            and renormalize.

        Returns
        -------
        MassFunction
            An exact mass function (``self`` if already exact).

        Raises
        ------
        ParameterError
            If ``max_denominator`` is not an integer >= 1.
        """
        if max_denominator is not None:
            max_denominator = check_count(max_denominator, "max_denominator", minimum=1)
        if self._exact:
            return self
        vals = [Fraction(float(v)) for v in self._values]
        if max_denominator is not None:
            vals = [v.limit_denominator(max_denominator) for v in vals]
        values = np.array(vals, dtype=object)
        total = _sum(values, True)
        return MassFunction._from_arrays(self._frame, self._masks.copy(), values / total, True)

    def to_dense(self, representation: str = "m") -> np.ndarray:
        """The whole function as a dense vector of length 2^n indexed by mask.

        All from O(n·2^n) butterfly transforms (:mod:`ebf.transforms`); exact (object) arrays for exact masses.

        Parameters
        ----------
        representation : {"m", "b", "bel", "pl", "q", "w"}
            ``"m"``; ``"b"`` (Eq. 2.10); ``"bel"`` (Eq. 2.6–2.7); ``"pl"`` (Eq. 2.12–2.15, computed as
            b(Θ) − b(Ā)); ``"q"`` (Eq. 2.17); ``"w"``, the conjunctive weights of Eq. (2.46) (entry Θ set
            to 1 by convention; needs m(Θ) > 0).

        Returns
        -------
        numpy.ndarray
            float64, or object of Fractions.

        Raises
        ------
        OptionError
            An unknown representation.
        FrameTooLargeError
            If 2^n entries are too many.
        DogmaticError
            ``"w"`` of a dogmatic mass function.
        AccuracyError
            ``"w"`` of float masses whose weights leave the float range.

        Examples
        --------
        >>> MassFunction("ab", {"a": 0.5, "ab": 0.5}).to_dense("pl").tolist()
        [0.0, 1.0, 0.5, 1.0]
        """
        n = self._frame.n
        v = T.dense_zeros(n, self._exact)
        masks = self._masks
        if masks.size:
            lo, hi = int(masks[0]), int(masks[-1])
            if hi - lo + 1 == masks.size:
                # sorted unique masks spanning a range without gaps: one block copy, no scatter
                v[lo:hi + 1] = self._values
            else:
                v[masks.astype(np.int64, copy=False)] = self._values
        return _m_to_dense(v, n, representation, self._exact)

    # -- representations for one set, by their definitions ----------------------
    def _sum_where(self, cond: np.ndarray):
        return self._scalar(_sum(self._values[cond], self._exact))

    def b(self, subset: SubsetLike) -> float | Fraction:
        """Implicability b(A) = Σ_{B ⊆ A} m(B), ∅ included (Eq. 2.10).

        Parameters
        ----------
        subset : int, str or iterable of labels
            The set A, in any form :meth:`Frame.mask` accepts.

        Returns
        -------
        float or Fraction
            b(A) (a Fraction for an exact mass function).

        Raises
        ------
        SubsetError
            If ``subset`` cannot be read on the frame.
        """
        mask = self._frame.mask(subset)
        return self._sum_where(_bits_subset(self._masks, mask))

    def bel(self, subset: SubsetLike) -> float | Fraction:
        """Belief bel(A) = Σ_{∅ ≠ B ⊆ A} m(B) (Eq. 2.6–2.7).

        Subadditive: bel(A) + bel(Ā) ≤ 1 (Eq. 2.1), with equality for every A iff m is Bayesian
        (then bel = pl = P, Eq. 2.28).

        Parameters
        ----------
        subset : int, str or iterable of labels
            The set A, in any form :meth:`Frame.mask` accepts.

        Returns
        -------
        float or Fraction
            bel(A) (a Fraction for an exact mass function).

        Raises
        ------
        SubsetError
            If ``subset`` cannot be read on the frame.
        """
        mask = self._frame.mask(subset)
        return self._sum_where(_bits_subset(self._masks, mask) & (self._masks != 0))

    def pl(self, subset: SubsetLike) -> float | Fraction:
        """Plausibility pl(A) = Σ_{B ∩ A ≠ ∅} m(B) (Eq. 2.14–2.15).

        Parameters
        ----------
        subset : int, str or iterable of labels
            The set A, in any form :meth:`Frame.mask` accepts.

        Returns
        -------
        float or Fraction
            pl(A) (a Fraction for an exact mass function).

        Raises
        ------
        SubsetError
            If ``subset`` cannot be read on the frame.
        """
        mask = self._frame.mask(subset)
        return self._sum_where(_bits_intersect(self._masks, mask))

    def q(self, subset: SubsetLike) -> float | Fraction:
        """Commonality q(A) = Σ_{B ⊇ A} m(B) (Eq. 2.17).

        Parameters
        ----------
        subset : int, str or iterable of labels
            The set A, in any form :meth:`Frame.mask` accepts.

        Returns
        -------
        float or Fraction
            q(A) (a Fraction for an exact mass function).

        Raises
        ------
        SubsetError
            If ``subset`` cannot be read on the frame.
        """
        mask = self._frame.mask(subset)
        return self._sum_where(_bits_superset(self._masks, mask))

    def w(self, subset: SubsetLike) -> float | Fraction:
        """Conjunctive weight w(A) = Π_{B ⊇ A} q(B)^{(−1)^{|B|−|A|+1}} for A ≠ Θ (Eq. 2.46).

        Enumerates the 2^{n−|A|} supersets of A; needs a non-dogmatic m (m(Θ) > 0).

        Parameters
        ----------
        subset : int, str or iterable of labels
            The set A, in any form :meth:`Frame.mask` accepts.

        Returns
        -------
        float or Fraction
            w(A) > 0 (a Fraction for an exact mass function).

        Raises
        ------
        SubsetError
            If ``subset`` cannot be read on the frame, or is Θ (w is not defined there).
        DogmaticError
            If m(Θ) = 0.
        FrameTooLargeError
            If A has more than 2^20 supersets.
        AccuracyError
            (floats) If the product leaves the float range.
        """
        mask = self._frame.mask(subset)
        n = self._frame.n
        if mask == self._frame.full:
            raise SubsetError("the conjunctive weight w(A) is defined for A ≠ Θ only (Eq. 2.46)")
        self._require_nondogmatic("conjunctive weights")
        free = n - mask.bit_count()
        if free > _MAX_SUPERSET_BITS:
            raise FrameTooLargeError(f"w(A) by its definition needs all 2^{free} supersets of A; use a smaller frame")
        comp = self._frame.full ^ mask
        bits = [1 << i for i in range(n) if comp >> i & 1]
        result = Fraction(1) if self._exact else 1.0
        for s in range(1 << free):
            extra = 0
            for j, bit in enumerate(bits):
                if s >> j & 1:
                    extra |= bit
            qB = self.q(mask | extra)
            result = result * qB if (bin(s).count("1") + 1) % 2 == 0 else result / qB
        if not self._exact and not (0 < result < math.inf):
            raise AccuracyError(f"w({self._frame.format(mask)}) leaves the float range (m(Θ) = {self[self._frame.full]:.3g} "
                                "is too small for float products of commonalities); use m.to_exact()")
        return result

    def pl_by_bel(self, subset: SubsetLike) -> float | Fraction:
        """pl(A) = bel(Θ) − bel(Ā) (Eq. 2.12); equals :meth:`pl` (tested).

        Parameters
        ----------
        subset : int, str or iterable of labels
            The set A, in any form :meth:`Frame.mask` accepts.

        Returns
        -------
        float or Fraction
            pl(A) (a Fraction for an exact mass function).

        Raises
        ------
        SubsetError
            If ``subset`` cannot be read on the frame.
        """
        mask = self._frame.mask(subset)
        return self.bel(self._frame.full) - self.bel(self._frame.full ^ mask)

    # -- normalization and classes -----------------------------------------------
    @property
    def conflict_mass(self):
        """m(∅), the mass of the empty set."""
        return self[0]

    @property
    def is_normalized(self) -> bool:
        """m(∅) = 0 (Eq. 2.3)."""
        return not (self._masks.size and int(self._masks[0]) == 0)

    def normalize(self) -> "MassFunction":
        """m'(A) = m(A) / (1 − m(∅)) for A ≠ ∅, m'(∅) = 0 (Eq. 2.4).

        The divisor is the sum of the non-empty masses (not 1 − m(∅), which cancels under high conflict);
        huge or tiny float masses are first scaled by a power of two, so nothing overflows.

        Returns
        -------
        MassFunction
            The normalized mass function.

        Raises
        ------
        TotalConflictError
            If m(∅) = 1 (no non-empty focal set).
        """
        # own masks are sorted and unique: no re-aggregation needed
        return MassFunction._from_arrays(self._frame, self._masks.copy(), self._values.copy(), self._exact, normalize=True,
                                         unique=True)

    @property
    def is_categorical(self) -> bool:
        """Normalized with exactly one focal set (Eq. 2.19)."""
        return self.is_normalized and len(self) == 1

    @property
    def is_vacuous(self) -> bool:
        """m(Θ) = 1 (Eq. 2.20)."""
        return len(self) == 1 and int(self._masks[0]) == self._frame.full

    @property
    def is_simple(self) -> bool:
        """At most two focal sets, Θ and one strict subset (Eq. 2.21–2.22)."""
        others = [int(x) for x in self._masks if int(x) != self._frame.full]
        return len(others) <= 1

    @property
    def is_dogmatic(self) -> bool:
        """Θ is not a focal set, m(Θ) = 0 (Eq. 2.23)."""
        return not (self._masks.size and int(self._masks[-1]) == self._frame.full)

    @property
    def is_consonant(self) -> bool:
        """The focal sets are nested, A₀ ⊂ A₁ ⊂ … (Eq. 2.24)."""
        if self._masks.size <= 1:
            return True
        order = np.argsort(popcount(self._masks), kind="stable")
        ms = self._masks[order]
        inner, outer = ms[:-1], ms[1:]
        if ms.dtype == object:
            return all(int(a) & ~int(b) == 0 and a != b for a, b in zip(inner, outer))
        return bool(np.all((inner & ~outer) == 0) and np.all(inner != outer))

    @property
    def is_bayesian(self) -> bool:
        """Normalized with singleton focal sets only (Eq. 2.27–2.29)."""
        return self.is_normalized and bool(np.all(popcount(self._masks) == 1))

    def _require_nondogmatic(self, what: str) -> None:
        if self.is_dogmatic:
            raise DogmaticError(
                f"{what} need a non-dogmatic mass function (m(Θ) > 0), but m(Θ) = 0; "
                "discount it first, e.g. ebf.discount(m, 0.01)"
            )


# -- bit tests vectorised over focal sets -------------------------------------------

def _bits_subset(masks: np.ndarray, mask: int) -> np.ndarray:
    """masks ⊆ mask."""
    if masks.dtype == object:
        return np.array([int(x) & ~mask == 0 for x in masks], dtype=bool)
    return (masks & ~np.int64(mask)) == 0


def _bits_superset(masks: np.ndarray, mask: int) -> np.ndarray:
    """masks ⊇ mask."""
    if masks.dtype == object:
        return np.array([int(x) & mask == mask for x in masks], dtype=bool)
    return (masks & np.int64(mask)) == mask


def _bits_intersect(masks: np.ndarray, mask: int) -> np.ndarray:
    """masks ∩ mask ≠ ∅."""
    if masks.dtype == object:
        return np.array([int(x) & mask != 0 for x in masks], dtype=bool)
    return (masks & np.int64(mask)) != 0


# -- dense representation conversions --------------------------------------------------

def _check_representation(name: str) -> None:
    check_option(name, REPRESENTATIONS, "representation")


def _m_to_dense(m: np.ndarray, n: int, representation: str, exact: bool) -> np.ndarray:
    """Dense ``representation`` from a dense mass vector ``m``, which is consumed (overwritten)."""
    _check_representation(representation)
    if representation == "m":
        return m
    if representation == "q":
        return T.transform_inplace(m, superset=True, op="+")
    if representation == "w":
        return dense_weights(T.transform_inplace(m, superset=True, op="+"))
    b = T.transform_inplace(m, superset=False, op="+")
    if representation == "b":
        return b
    if representation == "bel":
        return b - b[0]  # b(∅) = m(∅); m itself has been overwritten by b
    pl = b[-1] - b[T.complement_index(n)]
    return pl


def dense_weights(q: np.ndarray) -> np.ndarray:
    """Conjunctive weights w (Eq. 2.46) from a dense commonality vector; w[Θ] := 1."""
    if q[-1] == 0:
        raise DogmaticError(
            "conjunctive weights need a non-dogmatic mass function (m(Θ) = q(Θ) > 0); "
            "discount it first, e.g. ebf.discount(m, 0.01)"
        )
    if q.dtype == object:
        w = 1 / T.superset_mobius_mul(q)
    else:
        with np.errstate(over="ignore", under="ignore", divide="ignore", invalid="ignore"):
            w = 1 / T.transform_inplace(q.astype(np.float64, copy=True), superset=True, op="/")
        _check_weights_range(w[:-1], "the conjunctive weights w(A) = Π q(B)^±1 (Eq. 2.46)")
    w[-1] = Fraction(1) if q.dtype == object else 1.0
    return w


def _check_weights_range(w: np.ndarray, what: str) -> None:
    """Float products of commonalities/weights that left the float range: AccuracyError, not NaN or inf."""
    if not np.all(np.isfinite(w)) or np.any(w == 0):
        raise AccuracyError(
            f"{what} leave the float range (overflow or underflow; m(Θ) is probably tiny); "
            "use exact masses (m.to_exact()), for which the weights are exact Fractions"
        )


def weights_to_commonalities(w: np.ndarray) -> np.ndarray:
    """Inverse of :func:`dense_weights`: q(B) = Π_{A ⊂ Θ} w(A) / Π_{A ⊇ B, A ≠ Θ} w(A) (Eq. 2.45)."""
    w = w.copy()
    w[-1] = Fraction(1) if w.dtype == object else 1.0
    if w.dtype == object:
        if any(x <= 0 for x in w):
            raise MassError("conjunctive weights must be positive (Eq. 2.46 has w(A) ∈ (0, ∞))")
        z = T.superset_zeta_mul(w)
        return z[0] / z
    if np.any(w <= 0):
        raise MassError("conjunctive weights must be positive (Eq. 2.46 has w(A) ∈ (0, ∞))")
    with np.errstate(over="ignore", under="ignore", divide="ignore", invalid="ignore"):
        z = T.transform_inplace(w, superset=True, op="*")
        _check_weights_range(z, "the products of conjunctive weights (Eq. 2.45)")
        q = z[0] / z
    _check_weights_range(q, "the commonalities q(B) = Π w(A) (Eq. 2.45)")
    return q


def _dense_to_m(v: np.ndarray, n: int, representation: str, exact: bool) -> np.ndarray:
    """Dense mass vector from a dense ``representation`` ``v``, which may be consumed (overwritten)."""
    _check_representation(representation)
    one = Fraction(1) if exact else 1.0
    if representation == "m":
        return v
    if representation == "q":
        return T.transform_inplace(v, superset=True, op="-")
    if representation == "w":
        return T.transform_inplace(weights_to_commonalities(v), superset=True, op="-")
    if representation == "b":
        return T.transform_inplace(v, superset=False, op="-")
    if representation == "bel":
        return T.transform_inplace(v + (one - v[-1]), superset=False, op="-")  # b = bel + m(∅), m(∅) = 1 − bel(Θ)
    # pl: b(Ā) = b(Θ) − pl(A) with b(Θ) = 1
    b = one - v[T.complement_index(n)]
    return T.transform_inplace(b, superset=False, op="-")
