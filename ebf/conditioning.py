"""Conditioning (thesis Sect. 2.4, Eq. 2.54–2.58).

Learning that A ⊆ Θ is true is the categorical evidence m_A(A) = 1; conditioning m on A
combines it with m (Eq. 2.54) — Dempster's rule for the normalized conditional m[A], the
conjunctive rule for the unnormalized one. Each focal set B of m is cut down to B ∩ A.
Writing the evidence in the brackets, m[e₁, e₂] = m[e₁] ⊗ m[e₂] (Eq. 2.58): conditioning on A
and then on B is conditioning on A ∩ B, and a GBT posterior (:func:`ebf.gbt_posterior`) is the
same notation for an observation combined with a prior.

:func:`require_mass_function` is the argument check the Chapter 2 modules of this package use for
every mass-function parameter.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .errors import MassError, OptionError, TotalConflictError
from .frame import SubsetLike
from .mass import MassFunction, require_mass_function
from .rules import conjunctive_by_masses, dempster_by_masses

__all__ = ["condition", "condition_by_combination", "conditional_plausibility"]


def _check_flag(value: Any, name: str) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise OptionError(f"{name} must be True or False, got {value!r}")
    return bool(value)


def condition(m: MassFunction, subset: SubsetLike, normalize: bool = True) -> MassFunction:
    """Dempster's rule of conditioning m[A] (Eq. 2.54–2.56).

    m[A](B) = η Σ_{C ⊆ Ā} m(B ∪ C) for ∅ ≠ B ⊆ A, with η = 1 / pl(A) (Eq. 2.55–2.56): every
    focal set is intersected with A (vectorised) and the mass that falls on ∅ is renormalized
    away. Conditioning twice, on A and then on B, equals conditioning on A ∩ B (Eq. 2.58 with
    two pieces of categorical evidence).

    Parameters
    ----------
    m : MassFunction
        The belief to condition (exact masses give an exact result).
    subset : subset-like
        A, the set known to contain the truth (mask, labels, ...).
    normalize : bool, default True
        False gives the unnormalized m ⊙ m_A, which keeps the mass bel(Ā)-type mass on ∅
        (footnote 4 of the thesis).

    Returns
    -------
    MassFunction
        m[A] on the frame of ``m``.

    Raises
    ------
    MassError
        If ``m`` is not a MassFunction.
    OptionError
        If ``normalize`` is not a bool.
    SubsetError
        If ``subset`` is not a subset of the frame.
    TotalConflictError
        If ``normalize`` and pl(A) = 0 (A is impossible under m).

    Examples
    --------
    >>> from fractions import Fraction as Fr
    >>> condition(MassFunction("abc", {"ab": Fr(1, 2), "c": Fr(1, 2)}), "a")["a"]
    Fraction(1, 1)
    """
    require_mass_function(m)
    normalize = _check_flag(normalize, "normalize")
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
    """m[A] = m ⊕ m_A with m_A(A) = 1 (Eq. 2.54), literally; the oracle for :func:`condition`.

    Parameters
    ----------
    m : MassFunction
        The belief to condition.
    subset : subset-like
        A, the set known to contain the truth.
    normalize : bool, default True
        Dempster's rule (True) or the conjunctive rule (False).

    Returns
    -------
    MassFunction
        m ⊕ m_A (or m ⊙ m_A), equal to ``condition(m, subset, normalize)``.

    Raises
    ------
    MassError
        If ``m`` is not a MassFunction.
    OptionError
        If ``normalize`` is not a bool.
    SubsetError
        If ``subset`` is not a subset of the frame.
    TotalConflictError
        If ``normalize`` and pl(A) = 0.
    """
    require_mass_function(m)
    normalize = _check_flag(normalize, "normalize")
    mask = m.frame.mask(subset)
    one = 1 if m.exact else 1.0
    mA = MassFunction(m.frame, {mask: one})
    return dempster_by_masses(m, mA) if normalize else conjunctive_by_masses(m, mA)


def conditional_plausibility(m: MassFunction, given: SubsetLike, subset: SubsetLike) -> Any:
    """pl[A](B) = pl(A ∩ B) / pl(A) (Eq. 2.57), from m's plausibility alone.

    Parameters
    ----------
    m : MassFunction
        The belief before conditioning.
    given : subset-like
        A, the conditioning set.
    subset : subset-like
        B, the set whose conditional plausibility is wanted.

    Returns
    -------
    Fraction or float
        pl[A](B) (a Fraction for an exact ``m``).

    Raises
    ------
    MassError
        If ``m`` is not a MassFunction.
    SubsetError
        If ``given`` or ``subset`` is not a subset of the frame.
    TotalConflictError
        If pl(A) = 0.
    """
    require_mass_function(m)
    a, b = m.frame.mask(given), m.frame.mask(subset)
    pa = m.pl(a)
    if pa == 0:
        raise TotalConflictError(f"pl({m.frame.format(a)}) = 0, so the conditional plausibility is undefined")
    return m.pl(a & b) / pa
