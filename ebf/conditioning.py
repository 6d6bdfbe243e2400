"""Conditioning (thesis Sect. 2.4, Eq. 2.54–2.57).

Learning that A ⊆ Θ is true is the categorical evidence m_A(A) = 1; conditioning m on A
combines it with m (Eq. 2.54) — Dempster's rule for the normalized conditional m[A], the
conjunctive rule for the unnormalized one. Each focal set B of m is cut down to B ∩ A.
"""

from __future__ import annotations

import numpy as np

from .errors import TotalConflictError
from .frame import SubsetLike
from .mass import MassFunction
from .rules import conjunctive_by_masses, dempster_by_masses

__all__ = ["condition", "condition_by_combination", "conditional_plausibility"]


def condition(m: MassFunction, subset: SubsetLike, normalize: bool = True) -> MassFunction:
    """Dempster's rule of conditioning m[A] (Eq. 2.54–2.56).

    m[A](B) = η Σ_{C ⊆ Ā} m(B ∪ C) for ∅ ≠ B ⊆ A, with η = 1 / pl(A) (Eq. 2.55–2.56):
    every focal set is intersected with A (vectorised) and the mass that falls on ∅ is
    renormalized away. With ``normalize=False`` the result is the unnormalized m ⊙ m_A,
    which keeps bel(Ā)-type mass on ∅ (footnote 4 of the thesis).

    Raises
    ------
    TotalConflictError
        If ``normalize`` and pl(A) = 0 (A is impossible under m).
    """
    mask = m.frame.mask(subset)
    masks = m.masks & np.int64(mask) if m.masks.dtype != object else np.array([int(x) & mask for x in m.masks], dtype=object)
    out = MassFunction._from_arrays(m.frame, masks, m.masses.copy(), m.exact)
    if not normalize:
        return out
    try:
        return out.normalize()
    except TotalConflictError:
        raise TotalConflictError(
            f"cannot condition on {m.frame.format(mask)}: its plausibility is 0 under m, so m[A] is undefined; "
            "use normalize=False for the unnormalized conditional"
        ) from None


def condition_by_combination(m: MassFunction, subset: SubsetLike, normalize: bool = True) -> MassFunction:
    """m[A] = m ⊕ m_A with m_A(A) = 1 (Eq. 2.54), literally; the oracle for :func:`condition`."""
    mask = m.frame.mask(subset)
    one = 1 if m.exact else 1.0
    mA = MassFunction(m.frame, {mask: one})
    return dempster_by_masses(m, mA) if normalize else conjunctive_by_masses(m, mA)


def conditional_plausibility(m: MassFunction, given: SubsetLike, subset: SubsetLike):
    """pl[A](B) = pl(A ∩ B) / pl(A) (Eq. 2.57), from m's plausibility alone."""
    a, b = m.frame.mask(given), m.frame.mask(subset)
    pa = m.pl(a)
    if pa == 0:
        raise TotalConflictError(f"pl({m.frame.format(a)}) = 0, so the conditional plausibility is undefined")
    return m.pl(a & b) / pa
