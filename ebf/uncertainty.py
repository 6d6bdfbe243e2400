"""Uncertainty measures (thesis Sect. 2.8, Eq. 2.85–2.89).

All measures return floats; ``base`` is the logarithm's base (2, bits, by default as in
the thesis). Aggregate uncertainty (2.88) is computed exactly by the algorithm of
Meyerowitz, Richman and Walker (1994) (see also Harmanec 1996, Klir 2005), which also
yields the maximizing distribution — exact Fractions for an exact mass function.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Iterable
from fractions import Fraction

import numpy as np

from .errors import EBFError, FrameTooLargeError, MassError
from .frame import popcount
from .mass import MassFunction, SUM_TOL
from .decision import pignistic_vector
from . import transforms as T

__all__ = [
    "shannon_entropy", "hartley", "generalized_hartley", "aggregate_uncertainty",
    "aggregate_uncertainty_distribution", "pignistic_entropy",
]

#: the exact AU algorithm needs bel on all 2^n subsets; for float masses up to 2^22
MAX_AU_BITS = 22


def _log(base: float | None):
    if base is None:
        return math.log
    if base <= 0 or base == 1:
        raise EBFError(f"logarithm base must be positive and not 1, got {base}")
    lb = math.log(base)
    return lambda x: math.log(x) / lb


def shannon_entropy(probabilities, base: float | None = 2) -> float:
    """H(P) = −Σ_x P(x) log_b P(x) (Eq. 2.85); 0·log 0 = 0. ``base=None`` for nats.

    ``probabilities``: a mapping label -> P(x) or a sequence; must be ≥ 0 and sum to 1.
    """
    values = list(probabilities.values()) if isinstance(probabilities, Mapping) else list(probabilities)
    p = np.array([float(v) for v in values])
    if p.size == 0 or not np.all(np.isfinite(p)) or np.any(p < 0):
        raise MassError("probabilities must be a non-empty set of finite, non-negative numbers")
    if abs(p.sum() - 1) > SUM_TOL:
        raise MassError(f"probabilities sum to {p.sum()}, expected 1")
    log = _log(base)
    return float(-sum(x * log(x) for x in p if x > 0)) + 0.0


def hartley(subset: int | Iterable, base: float | None = 2) -> float:
    """Hartley's non-specificity HL(A) = log_b |A| (Eq. 2.86); ``subset`` is A or its size |A| ≥ 1."""
    size = subset if isinstance(subset, (int, np.integer)) else len(set(subset))
    if size < 1:
        raise EBFError("Hartley's measure is defined for non-empty sets (log 0 is undefined)")
    return _log(base)(size) + 0.0


def generalized_hartley(m: MassFunction, base: float | None = 2) -> float:
    """GH(m) = Σ_{A ∈ F_m} m(A) log_b |A| (Eq. 2.87), the non-specificity of m.

    Needs a normalized m (the empty set has no Hartley measure).
    """
    _require_normalized(m, "the generalized Hartley measure")
    sizes = popcount(m.masks)
    log = _log(base)
    return float(sum(float(v) * log(int(s)) for v, s in zip(m.masses, sizes))) + 0.0


def pignistic_entropy(m: MassFunction, base: float | None = 2) -> float:
    """H_BetP(m) = H(BetP_m) (Eq. 2.89), the thesis' uncertainty measure for Chapter 5."""
    return shannon_entropy(pignistic_vector(m), base)


def _require_normalized(m: MassFunction, what: str) -> None:
    if not m.is_normalized:
        raise MassError(f"{what} is defined for normalized mass functions; call m.normalize() first")


def aggregate_uncertainty_distribution(m: MassFunction) -> dict:
    """The distribution P that attains AU(m) = max_{P compatible with bel} H(P) (Eq. 2.88).

    Algorithm of Meyerowitz et al. (1994): repeatedly pick the non-empty set A of the remaining
    elements maximizing bel(A)/|A| (ties: the largest such A), give each of its elements
    bel(A)/|A|, and pass to the remaining elements the belief bel'(B) = bel(B ∪ A) − bel(A).
    O(n·2^n) with dense vectors; exact Fractions for an exact m.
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
    Bayesian m and log|Θ| for the vacuous one; H(BetP) ≤ AU ≤ log|Θ|.
    """
    return shannon_entropy(aggregate_uncertainty_distribution(m), base)
