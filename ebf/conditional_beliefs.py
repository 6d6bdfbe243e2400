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
from typing import Any

import numpy as np

from .errors import MassError, SubsetError, TotalConflictError
from .frame import SubsetLike
from .mass import MassFunction, same_frame
from .rules import disjunctive, disjunctive_by_masses
from .conditioning import condition
from .mass import require_mass_function
from .validation import check_option
from . import transforms as T

__all__ = ["set_conditional", "set_conditional_by_masses", "set_conditional_bel", "set_conditional_pl", "f_total"]


#: the representations f of the f-total law (Eq. 2.63): m, b, bel, pl, q (not w)
F_TOTAL_REPRESENTATIONS = ("m", "b", "bel", "pl", "q")


def _select(models: Mapping[Hashable, MassFunction], given: Iterable[Hashable] | str) -> list[MassFunction]:
    if not isinstance(models, Mapping) or not models:
        raise MassError("models must be a non-empty mapping ω -> MassFunction (one conditional belief per element)")
    # a key of models is one element; otherwise an iterable of keys (a str: its characters)
    if _is_key(models, given):
        keys = [given]
    else:
        try:
            keys = list(given)
        except TypeError:  # not iterable (a number, a 0-d array, None, ...)
            raise SubsetError(f"given must be one element of Ω (a key of models) or an iterable of them, got {given!r}") from None
    if not keys:
        raise SubsetError("the conditioning set A ⊆ Ω must be non-empty (Eq. 2.59 has A ≠ ∅)")
    missing = [k for k in keys if not _is_key(models, k)]  # an unhashable key is missing, not a TypeError
    if missing:
        raise SubsetError(f"no conditional model for {missing[0]!r}; the models are given for {list(models)[:12]}")
    chosen = [require_mass_function(models[k], f"models[{k!r}]") for k in dict.fromkeys(keys)]
    same_frame(*chosen)
    return chosen


def _normalized(chosen: list[MassFunction], where: str) -> list[MassFunction]:
    for m in chosen:
        if not m.is_normalized:
            raise MassError(f"{where} holds for normalized singleton conditionals, but one has m(∅) = {m[0]}; "
                            "normalize it first (or use set_conditional, which accepts unnormalized ones)")
    return chosen


def _is_key(models: Mapping, given: Any) -> bool:
    try:
        return given in models
    except TypeError:  # unhashable, e.g. a list of keys
        return False


def set_conditional(models: Mapping[Hashable, MassFunction], given: Iterable[Hashable] | str) -> MassFunction:
    """m[A] = ⋃_{a ∈ A} m[a], the disjunctive combination of singleton conditionals (Eq. 2.59–2.60).

    Computed with the cheaper form of the disjunctive rule (:func:`ebf.disjunctive`).

    Parameters
    ----------
    models : mapping
        ω -> m[ω], one conditional mass function per element of Ω, all on the same frame Θ.
    given : key or iterable of keys
        A ⊆ Ω: one key of ``models``, or an iterable of keys (a string that is not itself a key is
        read character by character).

    Returns
    -------
    MassFunction
        m[A] on Θ (exact if every chosen model is).

    Raises
    ------
    MassError
        If ``models`` is not a non-empty mapping of MassFunctions.
    SubsetError
        If A is empty or names an element without a model.
    FrameMismatchError
        If the chosen models are on different frames.

    Examples
    --------
    >>> from fractions import Fraction as Fr
    >>> models = {"u": MassFunction("xy", {"x": 1}), "v": MassFunction("xy", {"y": Fr(1, 2), "xy": Fr(1, 2)})}
    >>> set_conditional(models, "uv")["xy"]
    Fraction(1, 1)
    """
    chosen = _select(models, given)
    return chosen[0] if len(chosen) == 1 else disjunctive(*chosen)


def set_conditional_by_masses(models: Mapping[Hashable, MassFunction], given: Iterable[Hashable] | str) -> MassFunction:
    """Eq. (2.60) literally: m[A](B) = Σ_{∪ B_i = B} Π_i m[a_i](B_i); the oracle for :func:`set_conditional`.

    Parameters
    ----------
    models : mapping
        ω -> m[ω], one conditional mass function per element of Ω, on a common frame.
    given : key or iterable of keys
        A ⊆ Ω (see :func:`set_conditional`).

    Returns
    -------
    MassFunction
        m[A], equal to ``set_conditional(models, given)``.

    Raises
    ------
    MassError, SubsetError, FrameMismatchError
        As :func:`set_conditional`.
    """
    chosen = _select(models, given)
    return chosen[0] if len(chosen) == 1 else disjunctive_by_masses(*chosen)


def set_conditional_bel(models: Mapping[Hashable, MassFunction], given: Iterable[Hashable] | str,
                        subset: SubsetLike) -> Any:
    """bel[A](B) = Π_{a ∈ A} bel[a](B) (Eq. 2.61), for normalized singleton conditionals.

    Parameters
    ----------
    models : mapping
        ω -> m[ω], normalized conditional mass functions on a common frame Θ.
    given : key or iterable of keys
        A ⊆ Ω (see :func:`set_conditional`).
    subset : subset-like
        B ⊆ Θ.

    Returns
    -------
    Fraction or float
        bel[A](B), exact if every chosen model is.

    Raises
    ------
    MassError
        As :func:`set_conditional`, or if a chosen model is unnormalized (Eq. 2.61 needs m[a](∅) = 0).
    SubsetError, FrameMismatchError
        As :func:`set_conditional`; SubsetError also for an invalid ``subset``.
    """
    chosen = _normalized(_select(models, given), "Eq. (2.61)")
    out = Fraction(1) if all(m.exact for m in chosen) else 1.0
    for m in chosen:
        out = out * m.bel(subset)
    return out


def set_conditional_pl(models: Mapping[Hashable, MassFunction], given: Iterable[Hashable] | str,
                       subset: SubsetLike) -> Any:
    """pl[A](B) = 1 − Π_{a ∈ A} (1 − pl[a](B)) (Eq. 2.62), for normalized singleton conditionals.

    Parameters
    ----------
    models : mapping
        ω -> m[ω], normalized conditional mass functions on a common frame Θ.
    given : key or iterable of keys
        A ⊆ Ω (see :func:`set_conditional`).
    subset : subset-like
        B ⊆ Θ.

    Returns
    -------
    Fraction or float
        pl[A](B), exact if every chosen model is.

    Raises
    ------
    MassError
        As :func:`set_conditional`, or if a chosen model is unnormalized (Eq. 2.62 needs m[a](∅) = 0).
    SubsetError, FrameMismatchError
        As :func:`set_conditional`; SubsetError also for an invalid ``subset``.
    """
    chosen = _normalized(_select(models, given), "Eq. (2.62)")
    out = Fraction(1) if all(m.exact for m in chosen) else 1.0
    for m in chosen:
        out = out * (1 - m.pl(subset))
    return 1 - out


def f_total(m1: MassFunction, m2: MassFunction, representation: str = "m") -> np.ndarray:
    """Dempster's rule through the f-total law (Eq. 2.63–2.64), as a dense vector of ``representation``.

    f_{1⊕2}(A) = η Σ_{B ≠ ∅} f₁*[B](A) m₂(B), where f₁*[B] = f₁[B]·pl₁(B) is the
    *unnormalized* conditional of m₁ on B and η⁻¹ = Σ_B m₂(B) pl₁(B) = 1 − K. The tests
    compare the result with :func:`ebf.dempster`.

    Parameters
    ----------
    m1, m2 : MassFunction
        Normalized mass functions on the same frame.
    representation : {"m", "b", "bel", "pl", "q"}
        The function f whose dense vector is returned.

    Returns
    -------
    numpy.ndarray
        The 2^n vector f_{1⊕2} (object Fractions if both inputs are exact, else float64).

    Raises
    ------
    MassError
        If an input is not a MassFunction or is unnormalized.
    FrameMismatchError
        If the frames differ.
    OptionError
        If ``representation`` is not one of the accepted values (w has no f-total law).
    FrameTooLargeError
        If the frame is too large for dense vectors.
    TotalConflictError
        If m1 and m2 are flatly contradictory.
    """
    require_mass_function(m1, "m1")
    require_mass_function(m2, "m2")
    same_frame(m1, m2)
    check_option(representation, F_TOTAL_REPRESENTATIONS, "representation")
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
