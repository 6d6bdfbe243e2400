"""Uncertainty measures (thesis Sect. 2.8, Eq. 2.85–2.89).

All measures return floats; ``base`` is the logarithm's base (2, bits, by default as in
the thesis). Aggregate uncertainty (2.88) is computed exactly by the algorithm of
Meyerowitz, Richman and Walker (1994) (see also Harmanec 1996, Klir 2005), which also
yields the maximizing distribution — exact Fractions for an exact mass function.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Iterable, Mapping
from fractions import Fraction
from typing import Any

import numpy as np

from .mass import require_mass_function
from .errors import FrameTooLargeError, MassError, OptionError, SubsetError
from .frame import popcount
from .validation import as_probability_vector
from .mass import MassFunction, SUM_TOL
from .decision import pignistic_vector
from . import transforms as T

__all__ = [
    "shannon_entropy", "hartley", "generalized_hartley", "aggregate_uncertainty",
    "aggregate_uncertainty_distribution", "pignistic_entropy",
]

#: the exact AU algorithm needs bel on all 2^n subsets; for float masses up to 2^22
MAX_AU_BITS = 22


def _log_base(base: Any) -> float:
    """ln(base), the divisor that turns nats into the unit of ``base`` (1 for ``None``, nats)."""
    if base is None:
        return 1.0
    if isinstance(base, (bool, np.bool_)) or not isinstance(base, (numbers.Real, np.integer, np.floating)) \
            or not math.isfinite(base) or base <= 0 or base == 1:
        raise OptionError(f"the logarithm base must be a finite number > 0 and != 1 (2 for bits, None for nats), got {base!r}")
    return math.log(base)


def _probabilities(probabilities: Any) -> np.ndarray:
    if isinstance(probabilities, Mapping):
        values = list(probabilities.values())
    elif isinstance(probabilities, (str, bytes)) or not isinstance(probabilities, (Iterable, np.ndarray)):
        raise MassError(f"probabilities must be a mapping or a sequence of numbers, got {type(probabilities).__name__}")
    else:
        values = list(np.asarray(probabilities, dtype=object).ravel()) if np.ndim(probabilities) <= 1 else None
        if values is None:
            raise MassError(f"probabilities must be one-dimensional, got shape {np.shape(probabilities)}")
    if any(isinstance(v, (bool, np.bool_)) or not isinstance(v, (numbers.Real, np.integer, np.floating)) for v in values):
        raise MassError("probabilities must be real numbers (not strings, bools or complex numbers)")
    return as_probability_vector(np.array([float(v) for v in values], dtype=float), "probabilities", atol=SUM_TOL)


def shannon_entropy(probabilities: Mapping[Any, Any] | Iterable[Any], base: float | None = 2) -> float:
    """H(P) = −Σ_x P(x) log_b P(x) (Eq. 2.85); 0·log 0 = 0.

    Parameters
    ----------
    probabilities : mapping or sequence
        P(x) for each x: a mapping label -> P(x) or a one-dimensional sequence; finite, ≥ 0,
        summing to 1 (within 1e-9). Fractions are accepted.
    base : float or None, default 2
        The logarithm's base (2: bits); ``None`` for nats.

    Returns
    -------
    float
        H(P) ≥ 0.

    Raises
    ------
    MassError
        Empty, non-numeric, negative, NaN/inf, multi-dimensional, or not summing to 1.
    OptionError
        A base that is not a finite number > 0 and != 1.

    Examples
    --------
    >>> shannon_entropy([0.5, 0.25, 0.25])
    1.5
    """
    p = _probabilities(probabilities)
    lb = _log_base(base)
    nz = p[p > 0]
    return max(float(-(nz * np.log(nz)).sum()) / lb, 0.0) + 0.0  # + 0.0: no -0.0


def hartley(subset: int | Iterable[Any], base: float | None = 2) -> float:
    """Hartley's non-specificity HL(A) = log_b |A| (Eq. 2.86).

    Parameters
    ----------
    subset : int or iterable
        A itself (any iterable of its elements; duplicates count once) or its size |A| ≥ 1.
    base : float or None, default 2
        The logarithm's base; ``None`` for nats.

    Returns
    -------
    float

    Raises
    ------
    SubsetError
        If A is empty, or ``subset`` is neither a positive int nor an iterable of hashable elements.
    OptionError
        An invalid base.
    """
    if isinstance(subset, (bool, np.bool_)):
        raise SubsetError("hartley() takes a set or its size, not a bool")
    if isinstance(subset, (int, np.integer)):
        size = int(subset)
    else:
        try:
            size = len(set(subset))
        except TypeError:
            raise SubsetError(f"hartley() takes a set (an iterable of hashable elements) or its size, got {subset!r}") from None
    if size < 1:
        raise SubsetError("Hartley's measure is defined for non-empty sets (log 0 is undefined)")
    return math.log(size) / _log_base(base) + 0.0


def generalized_hartley(m: MassFunction, base: float | None = 2) -> float:
    """GH(m) = Σ_{A ∈ F_m} m(A) log_b |A| (Eq. 2.87), the non-specificity of m.

    Parameters
    ----------
    m : MassFunction
        A normalized mass function (the empty set has no Hartley measure).
    base : float or None, default 2
        The logarithm's base; ``None`` for nats.

    Returns
    -------
    float
        0 ≤ GH(m) ≤ log_b |Θ|.

    Raises
    ------
    MassError
        If ``m`` is not a normalized MassFunction.
    OptionError
        An invalid base.
    """
    _require_normalized(m, "the generalized Hartley measure")
    lb = _log_base(base)
    sizes = popcount(m.masks).astype(float)
    return float(m.masses.astype(float) @ np.log(sizes)) / lb + 0.0


def pignistic_entropy(m: MassFunction, base: float | None = 2) -> float:
    """H_BetP(m) = H(BetP_m) (Eq. 2.89), the thesis' uncertainty measure for Chapter 5.

    Parameters
    ----------
    m : MassFunction
        Any mass function with some mass off ∅.
    base : float or None, default 2
        The logarithm's base; ``None`` for nats.

    Returns
    -------
    float
        0 ≤ H_BetP ≤ log_b |Θ|.

    Raises
    ------
    MassError, TotalConflictError, AccuracyError
        As :func:`ebf.pignistic_vector`.
    OptionError
        An invalid base.
    """
    return shannon_entropy(pignistic_vector(m), base)


def _require_normalized(m: MassFunction, what: str) -> None:
    require_mass_function(m)
    if not m.is_normalized:
        raise MassError(f"{what} is defined for normalized mass functions; call m.normalize() first")


def aggregate_uncertainty_distribution(m: MassFunction) -> dict:
    """The distribution P that attains AU(m) = max_{P compatible with bel} H(P) (Eq. 2.88).

    Algorithm of Meyerowitz et al. (1994): repeatedly pick the non-empty set A of the remaining
    elements maximizing bel(A)/|A| (ties: the largest such A), give each of its elements
    bel(A)/|A|, and pass to the remaining elements the belief bel'(B) = bel(B ∪ A) − bel(A).
    O(n·2^n) per step with dense vectors; exact Fractions for an exact m.

    Parameters
    ----------
    m : MassFunction
        A normalized mass function on at most ``MAX_AU_BITS`` (float) or 20 (exact) elements.

    Returns
    -------
    dict
        label -> P(label), the maximizing distribution (Fractions for an exact m); P(A) ≥ bel(A).

    Raises
    ------
    MassError
        If ``m`` is not a normalized MassFunction.
    FrameTooLargeError
        If the frame is too large for the dense algorithm.
    """
    _require_normalized(m, "aggregate uncertainty")
    n = m.frame.n
    if n > MAX_AU_BITS or (m.exact and n > T.MAX_EXACT_DENSE_BITS):
        raise FrameTooLargeError(
            f"aggregate uncertainty of a frame of {n} elements needs bel on 2^{n} subsets "
            f"(limit 2^{T.MAX_EXACT_DENSE_BITS if m.exact else MAX_AU_BITS})"
            f"{' for exact masses' if m.exact and n <= MAX_AU_BITS else ''}; "
            "use ebf.pignistic_entropy, which is linear in the number of focal sets"
        )
    exact = m.exact
    bel = m.to_dense("bel")
    size = popcount(np.arange(1 << n))
    zero = Fraction(0) if exact else 0.0
    p = [zero] * n
    remaining = (1 << n) - 1
    all_masks = np.arange(1 << n, dtype=np.int64)
    while remaining:
        cand = all_masks[((all_masks & ~remaining) == 0) & (all_masks != 0)]
        if (bel[remaining] <= 0) if exact else (bel[remaining] <= 1e-15):
            break
        ratio = bel[cand] / size[cand]
        best = max(ratio) if exact else ratio.max()
        tie = (ratio == best) if exact else (ratio >= best - 1e-12)
        tied = cand[np.asarray(tie, dtype=bool)]
        A = int(tied[np.argmax(size[tied])])
        value = bel[A] / int(size[A])
        for i in range(n):
            if A >> i & 1:
                p[i] = value
        rest = remaining & ~A
        sub = all_masks[(all_masks & ~rest) == 0]
        new = bel.copy()
        new[sub] = bel[sub | A] - bel[A]
        bel = new
        remaining = rest
    return {lab: (v if exact else float(v)) for lab, v in zip(m.frame.labels, p)}


def aggregate_uncertainty(m: MassFunction, base: float | None = 2) -> float:
    """Aggregate uncertainty AU(m) = max_{P ∈ 𝒫(bel)} H(P) (Eq. 2.88), computed exactly.

    Captures non-specificity and conflict together; equals the Shannon entropy for a
    Bayesian m and log|Θ| for the vacuous one; max(GH, H(BetP)) ≤ AU ≤ log|Θ|.

    Parameters
    ----------
    m : MassFunction
        A normalized mass function (see :func:`aggregate_uncertainty_distribution`).
    base : float or None, default 2
        The logarithm's base; ``None`` for nats.

    Returns
    -------
    float

    Raises
    ------
    MassError, FrameTooLargeError
        As :func:`aggregate_uncertainty_distribution`.
    OptionError
        An invalid base.
    """
    return shannon_entropy(aggregate_uncertainty_distribution(m), base)
