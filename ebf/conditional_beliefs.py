"""Conditional belief functions from singleton-conditioned ones, and the f-total law
(thesis Sect. 2.4, Eq. 2.59–2.64).

Given one mass function m[ω] on Θ for each element ω of another frame Ω (distinct
evidence for each), the belief on Θ given that the true ω lies in A ⊆ Ω is the
disjunctive combination of the m[ω], ω ∈ A (Smets 1993): at least one of them holds.
This is how Chapter 3 builds the evidential transition model m[X_{t−1}].
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Mapping
from fractions import Fraction

import numpy as np

from .errors import EBFError, MassError, SubsetError, TotalConflictError
from .mass import MassFunction, same_frame, REPRESENTATIONS
from .rules import disjunctive, disjunctive_by_masses
from .conditioning import condition
from . import transforms as T

__all__ = ["set_conditional", "set_conditional_by_masses", "set_conditional_bel", "set_conditional_pl", "f_total"]


def _select(models: Mapping[Hashable, MassFunction], given: Iterable[Hashable] | str) -> list[MassFunction]:
    if not isinstance(models, Mapping) or not models:
        raise EBFError("models must be a non-empty mapping ω -> MassFunction (one conditional belief per element)")
    # a key of models is one element; otherwise an iterable of keys (a str: its characters)
    keys = [given] if _is_key(models, given) else list(given)
    if not keys:
        raise SubsetError("the conditioning set A ⊆ Ω must be non-empty (Eq. 2.59 has A ≠ ∅)")
    missing = [k for k in keys if k not in models]
    if missing:
        raise SubsetError(f"no conditional model for {missing[0]!r}; the models are given for {list(models)[:12]}")
    chosen = [models[k] for k in dict.fromkeys(keys)]
    same_frame(*chosen)
    return chosen


def _is_key(models: Mapping, given) -> bool:
    try:
        return given in models
    except TypeError:  # unhashable, e.g. a list of keys
        return False


def set_conditional(models: Mapping[Hashable, MassFunction], given: Iterable[Hashable] | str) -> MassFunction:
    """m[A] = ⋃_{a ∈ A} m[a], the disjunctive combination of singleton conditionals (Eq. 2.59–2.60).

    ``given`` lists the elements a of A (keys of ``models``); a string of one-character keys
    is read character by character. Computed with the cheaper form of the disjunctive rule.
    """
    chosen = _select(models, given)
    return chosen[0] if len(chosen) == 1 else disjunctive(*chosen)


def set_conditional_by_masses(models: Mapping[Hashable, MassFunction], given: Iterable[Hashable] | str) -> MassFunction:
    """Eq. (2.60) literally: m[A](B) = Σ_{∪ B_i = B} Π_i m[a_i](B_i)."""
    chosen = _select(models, given)
    return chosen[0] if len(chosen) == 1 else disjunctive_by_masses(*chosen)


def set_conditional_bel(models: Mapping[Hashable, MassFunction], given, subset):
    """bel[A](B) = Π_{a ∈ A} bel[a](B) (Eq. 2.61), for normalized singleton conditionals."""
    chosen = _select(models, given)
    out = Fraction(1) if all(m.exact for m in chosen) else 1.0
    for m in chosen:
        out = out * m.bel(subset)
    return out


def set_conditional_pl(models: Mapping[Hashable, MassFunction], given, subset):
    """pl[A](B) = 1 − Π_{a ∈ A} (1 − pl[a](B)) (Eq. 2.62), for normalized singleton conditionals."""
    chosen = _select(models, given)
    out = Fraction(1) if all(m.exact for m in chosen) else 1.0
    for m in chosen:
        out = out * (1 - m.pl(subset))
    return 1 - out


def f_total(m1: MassFunction, m2: MassFunction, representation: str = "m") -> np.ndarray:
    """Dempster's rule through the f-total law (Eq. 2.63–2.64), as a dense vector of ``representation``.

    f_{1⊕2}(A) = η Σ_{B ≠ ∅} f₁*[B](A) m₂(B), where f₁*[B] = f₁[B]·pl₁(B) is the
    *unnormalized* conditional of m₁ on B and η⁻¹ = Σ_B m₂(B) pl₁(B) = 1 − K. Both inputs
    must be normalized. Returns the dense f-vector of m₁ ⊕ m₂ (f ∈ m, b, bel, pl, q); the tests
    compare it with :func:`ebf.dempster`.
    """
    same_frame(m1, m2)
    if representation not in REPRESENTATIONS or representation == "w":
        raise MassError(f"the f-total law is stated for f in m, bel, pl, q (and b); got {representation!r}")
    if not (m1.is_normalized and m2.is_normalized):
        raise MassError("the f-total law (Eq. 2.63) needs normalized mass functions; normalize them first")
    exact = m1.exact and m2.exact
    if not exact:
        m1, m2 = m1.to_float(), m2.to_float()
    rep = "bel" if representation == "b" else representation
    total = T.dense_zeros(m1.frame.n, exact)
    inv_eta = Fraction(0) if exact else 0.0
    for B, mass in zip(m2.masks, m2.masses):
        conditional = condition(m1, int(B), normalize=False)  # m1*[B] = m1 ⊙ m_B: pl1(B) is already in it
        total = total + mass * conditional.to_dense(rep)
        inv_eta = inv_eta + mass * m1.pl(int(B))
    if inv_eta == 0:
        raise TotalConflictError("total conflict: Dempster's rule (and the f-total law) is undefined; use ebf.conjunctive()")
    out = total / inv_eta
    if rep == "m":
        out[0] = Fraction(0) if exact else 0.0
    elif rep == "q":
        out[0] = Fraction(1) if exact else 1.0
    return out
