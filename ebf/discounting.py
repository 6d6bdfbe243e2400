"""Discounting (Shafer 1976, ch. 11; used in the thesis' sonar model, Eq. 4.34)."""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from .errors import MassError
from .mass import MassFunction

__all__ = ["discount"]


def discount(m: MassFunction, rate) -> MassFunction:
    """Shafer's discounting (used in Eq. 4.34) with rate α ∈ [0, 1]: m^α(A) = (1 − α) m(A) for A ≠ Θ, m^α(Θ) = (1 − α) m(Θ) + α.

    α is the probability that the source is unreliable; α = 1 gives the vacuous function.
    Exact for an exact m and a rational α (int or Fraction).

    Examples
    --------
    >>> from fractions import Fraction as Fr
    >>> discount(MassFunction("ab", {"a": 1}), Fr(1, 4))["ab"]
    Fraction(1, 4)
    """
    if isinstance(rate, bool) or not 0 <= rate <= 1:
        raise MassError(f"the discount rate must lie in [0, 1], got {rate!r}")
    exact = m.exact and isinstance(rate, (int, Fraction))
    src = m if exact else m.to_float()
    alpha = Fraction(rate) if exact else float(rate)
    masks = np.concatenate((src.masks, np.array([m.frame.full], dtype=src.masks.dtype)))
    values = np.concatenate((src.masses * (1 - alpha), np.array([alpha], dtype=src.masses.dtype)))
    return MassFunction._from_arrays(m.frame, masks, values, exact)
