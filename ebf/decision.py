"""Decisions at the pignistic level (thesis Sect. 2.7, Eq. 2.83–2.84)."""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction

import numpy as np

from .errors import EBFError, TotalConflictError
from .frame import masks_to_bool, popcount
from .mass import MassFunction

__all__ = ["pignistic", "pignistic_vector", "expected_value"]


def pignistic_vector(m: MassFunction) -> np.ndarray:
    """BetP as an array in frame order (float64, or object Fractions for exact m); Eq. (2.83).

    Every focal set's mass is shared equally among its elements; the total is divided by
    1 − m(∅). Vectorised over focal sets: a (|F|, n) membership matrix times m(A)/|A|.
    """
    masks, masses = m.masks, m.masses
    keep = masks != 0
    masks, masses = masks[keep], masses[keep]
    if masks.size == 0:
        raise TotalConflictError("BetP is undefined when all mass is on ∅ (1 − m(∅) = 0)")
    share = masses / popcount(masks)
    member = masks_to_bool(masks, m.frame.n)
    if m.exact:
        total = sum(masses, Fraction(0))
        return np.array([sum(share[member[:, i]], Fraction(0)) / total for i in range(m.frame.n)], dtype=object)
    return (member.T.astype(float) @ share) / masses.sum()


def pignistic(m: MassFunction) -> dict:
    """The pignistic transformation BetP_m(a) = Σ_{A ∋ a} m(A) / (|A| (1 − m(∅))) (Eq. 2.83).

    Returns a dict label -> probability (Fractions for an exact m).

    Examples
    --------
    >>> from fractions import Fraction as Fr
    >>> from ebf import MassFunction
    >>> pignistic(MassFunction("abc", {"a": Fr(1, 2), "abc": Fr(1, 2)}))["a"]
    Fraction(2, 3)
    """
    p = pignistic_vector(m)
    return {lab: (v if m.exact else float(v)) for lab, v in zip(m.frame.labels, p)}


def expected_value(m: MassFunction, values) -> float:
    """E(X) = Σ_θ X(θ) BetP_m(θ) (Eq. 2.84) for a real function X on Θ (mapping or frame-order sequence)."""
    if isinstance(values, Mapping):
        missing = [x for x in m.frame if x not in values]
        if missing:
            raise EBFError(f"no value X(θ) for θ = {missing[0]!r}; give one for every element")
        vec = [values[x] for x in m.frame]
    else:
        vec = list(values)
        if len(vec) != m.frame.n:
            raise EBFError(f"expected {m.frame.n} values in frame order, got {len(vec)}")
    p = pignistic_vector(m)
    if m.exact and all(isinstance(v, (int, Fraction)) for v in vec):
        return sum((Fraction(v) * pi for v, pi in zip(vec, p)), Fraction(0))
    x = np.asarray(vec, dtype=float)
    if not np.all(np.isfinite(x)):
        raise EBFError("the values X(θ) must be finite")
    return float(x @ p.astype(float))
