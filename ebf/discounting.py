"""Discounting (Shafer 1976, ch. 11; used in the thesis' sonar model, Eq. 4.34)."""

from __future__ import annotations

import math
import numbers
from fractions import Fraction
from typing import Any

import numpy as np

from .mass import require_mass_function
from .errors import MassError
from .mass import MassFunction

__all__ = ["discount"]


def discount(m: MassFunction, rate: float | Fraction) -> MassFunction:
    """Shafer's discounting (used in Eq. 4.34) with rate α ∈ [0, 1]: m^α(A) = (1 − α) m(A) for A ≠ Θ, m^α(Θ) = (1 − α) m(Θ) + α.

    α is the probability that the source is unreliable; α = 1 gives the vacuous function.

    Parameters
    ----------
    m : MassFunction
        The source's belief (normalized or not).
    rate : float, int or Fraction
        α ∈ [0, 1].

    Returns
    -------
    MassFunction
        m^α; exact for an exact m and a rational α (int or Fraction), else float.

    Raises
    ------
    MassError
        If ``m`` is not a MassFunction, or α is not a real number in [0, 1] (NaN, bool, string, array, ...).

    Examples
    --------
    >>> from fractions import Fraction as Fr
    >>> discount(MassFunction("ab", {"a": 1}), Fr(1, 4))["ab"]
    Fraction(1, 4)
    """
    require_mass_function(m)
    if not _is_rate(rate):
        raise MassError(f"the discount rate must be a real number in [0, 1], got {rate!r}")
    exact = m.exact and isinstance(rate, (numbers.Rational, np.integer))
    src = m if exact else m.to_float()
    alpha = Fraction(int(rate) if isinstance(rate, np.integer) else rate) if exact else float(rate)
    masks = np.concatenate((src.masks, np.array([m.frame.full], dtype=src.masks.dtype)))
    values = np.concatenate((src.masses * (1 - alpha), np.array([alpha], dtype=src.masses.dtype)))
    return MassFunction._from_arrays(m.frame, masks, values, exact)


def _is_rate(rate: Any) -> bool:
    if isinstance(rate, (bool, np.bool_)) or not isinstance(rate, (numbers.Real, np.integer, np.floating)):
        return False
    return math.isfinite(float(rate)) and 0 <= rate <= 1
