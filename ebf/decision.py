"""Decisions at the pignistic level (thesis Sect. 2.7, Eq. 2.83–2.84)."""

from __future__ import annotations

import numbers
from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import Any, Union

import numpy as np

from .mass import require_mass_function
from .errors import AccuracyError, ShapeError, SubsetError, TotalConflictError
from .frame import masks_to_bool, popcount
from .mass import MassFunction
from .validation import as_finite_array

__all__ = ["pignistic", "pignistic_vector", "expected_value"]

#: a real function X on Θ: a mapping label -> X(θ) or a frame-order sequence
Values = Union[Mapping[Any, Any], Sequence[Any], np.ndarray]


def pignistic_vector(m: MassFunction) -> np.ndarray:
    """BetP as an array in frame order (float64, or object Fractions for exact m); Eq. (2.83).

    Every focal set's mass is shared equally among its elements; the total is divided by
    1 − m(∅) (summed over the non-empty focal sets, not computed as a difference). Vectorised
    over focal sets: a (|F|, n) membership matrix times m(A)/|A|.

    Parameters
    ----------
    m : MassFunction
        Any mass function with some mass off ∅.

    Returns
    -------
    numpy.ndarray
        BetP(θ) for every θ, summing to 1.

    Raises
    ------
    MassError
        If ``m`` is not a MassFunction.
    TotalConflictError
        If all mass is on ∅.
    AccuracyError
        If the non-empty masses of a float ``m`` sum to a subnormal number (below ~2.2e-308), where
        floats keep too few digits; use exact masses.
    """
    require_mass_function(m)
    masks, masses = m.masks, m.masses
    keep = masks != 0
    masks, masses = masks[keep], masses[keep]
    if masks.size == 0:
        raise TotalConflictError("BetP is undefined when all mass is on ∅ (1 − m(∅) = 0)")
    member = masks_to_bool(masks, m.frame.n)
    if m.exact:
        total = sum(masses, Fraction(0))
        share = masses / popcount(masks)
        return np.array([sum(share[member[:, i]], Fraction(0)) / total for i in range(m.frame.n)], dtype=object)
    total = float(masses.sum())
    if total < np.finfo(float).tiny:
        raise AccuracyError(f"BetP divides by 1 − m(∅) = {total:.3g}, a subnormal float with too few digits; "
                            "use exact masses (m.to_exact())")
    share = (masses / total) / popcount(masks)  # divide first: tiny masses / |A| would underflow
    return member.T.astype(float) @ share


def pignistic(m: MassFunction) -> dict:
    """The pignistic transformation BetP_m(a) = Σ_{A ∋ a} m(A) / (|A| (1 − m(∅))) (Eq. 2.83).

    Parameters
    ----------
    m : MassFunction
        Any mass function with some mass off ∅.

    Returns
    -------
    dict
        label -> probability (Fractions for an exact m), summing to 1.

    Raises
    ------
    MassError, TotalConflictError, AccuracyError
        As :func:`pignistic_vector`.

    Examples
    --------
    >>> from fractions import Fraction as Fr
    >>> from ebf import MassFunction
    >>> pignistic(MassFunction("abc", {"a": Fr(1, 2), "abc": Fr(1, 2)}))["a"]
    Fraction(2, 3)
    """
    p = pignistic_vector(m)
    return {lab: (v if m.exact else float(v)) for lab, v in zip(m.frame.labels, p)}


def _is_exact_value(v: Any) -> bool:
    return isinstance(v, (numbers.Rational, np.integer)) and not isinstance(v, (bool, np.bool_))


def expected_value(m: MassFunction, values: Values) -> Any:
    """E(X) = Σ_θ X(θ) BetP_m(θ) (Eq. 2.84) for a real function X on Θ.

    Parameters
    ----------
    m : MassFunction
        The belief (some mass off ∅).
    values : mapping or sequence
        X(θ) for every θ: a mapping label -> value covering the frame, or a one-dimensional
        sequence of ``m.frame.n`` finite real numbers in frame order.

    Returns
    -------
    Fraction or float
        Exact (a Fraction) if ``m`` is exact and every value is an int or Fraction, else a float.

    Raises
    ------
    MassError
        If ``m`` is not a MassFunction.
    SubsetError
        If a mapping has a key that is not an element of the frame.
    ShapeError
        Missing values, the wrong number or shape of values, values that are not finite real
        numbers (strings, bools, NaN, inf).
    TotalConflictError, AccuracyError
        As :func:`pignistic_vector`.
    """
    require_mass_function(m)
    if isinstance(values, Mapping):
        try:
            extra = [k for k in values if k not in m.frame]
        except TypeError:
            raise SubsetError("the mapping of values has unhashable keys; key it by the frame's labels") from None
        if extra:
            raise SubsetError(f"value given for {extra[0]!r}, which is not an element of the frame")
        missing = [x for x in m.frame if x not in values]
        if missing:
            raise ShapeError(f"no value X(θ) for θ = {missing[0]!r}; give one for every element")
        vec = [values[x] for x in m.frame]
    else:
        if isinstance(values, (str, bytes)) or not isinstance(values, (Sequence, np.ndarray)):
            raise ShapeError(f"values must be a mapping or a sequence of {m.frame.n} numbers, got {type(values).__name__}")
        try:
            vec = list(values)
        except TypeError:  # a 0-d array
            raise ShapeError(f"values must be a sequence of {m.frame.n} numbers, got {values!r}") from None
        if len(vec) != m.frame.n:
            raise ShapeError(f"expected {m.frame.n} values in frame order, got {len(vec)}")
    if m.exact and all(_is_exact_value(v) for v in vec):
        p = pignistic_vector(m)
        return sum((Fraction(int(v)) if isinstance(v, np.integer) else v) * pi for v, pi in zip(vec, p))
    if any(isinstance(v, (bool, np.bool_)) or not isinstance(v, (numbers.Real, np.integer, np.floating)) for v in vec):
        raise ShapeError("the values X(θ) must be finite real numbers (not strings, bools or arrays)")
    x = as_finite_array(np.array([float(v) for v in vec]), "values X(θ)", ndim=1)
    p = pignistic_vector(m)
    with np.errstate(over="ignore"):
        out = float(x @ p.astype(float))
    if not np.isfinite(out):
        raise AccuracyError("E(X) overflows a float (values near 1.8e308); rescale the values X(θ)")
    return out
