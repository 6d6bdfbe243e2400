"""Independence concepts for joint belief functions (thesis Sect. 2.5, Eq. 2.65–2.69).

All checks take a joint mass function on a :class:`~ebf.product.ProductFrame` and enumerate
subsets of the factors, so they are meant for small frames (the test and teaching scale).
Exact inputs are compared exactly; float inputs within ``atol``.
"""

from __future__ import annotations

from collections.abc import Iterator
from itertools import product as _iproduct
from typing import Any

import numpy as np

from .conditioning import condition
from .mass import require_mass_function
from .errors import FrameError, FrameTooLargeError
from .mass import MassFunction
from .product import ProductFrame, cylinder, marginalize, rectangle, vacuous_extension, as_product_frame
from .rules import dempster
from .validation import check_real

__all__ = [
    "is_irrelevant", "is_non_interactive", "is_conditionally_non_interactive",
    "is_cognitively_independent", "is_conditionally_cognitively_independent",
]

#: the checks enumerate subsets of the factors (pairs X ⊆ Θ_X, Y ⊆ Θ_Y for Eq. 2.68): they refuse product
#: frames whose factors have more than this many elements in total (2^16 pairs)
MAX_FACTOR_SIZE = 16


def _close(a: MassFunction, b: MassFunction, atol: float) -> bool:
    return a == b if (a.exact and b.exact) else a.isclose(b, atol)


def _joint(m: Any, atol: Any) -> tuple[ProductFrame, float]:
    """Check the joint mass function and the tolerance."""
    P = as_product_frame(require_mass_function(m).frame)
    return P, check_real(atol, "atol", low=0)


def _enumerable(sizes: tuple[int, ...], what: str) -> None:
    """Refuse to enumerate the 2^(sum of sizes) subsets of factors that are too large for it."""
    size = sum(sizes)
    if size > MAX_FACTOR_SIZE:
        raise FrameTooLargeError(f"{what} enumerates subsets of the factors, 2^{size} of them for factors of "
                                 f"{' + '.join(map(str, sizes))} = {size} elements (limit {MAX_FACTOR_SIZE} elements); "
                                 "it is meant for small, teaching-scale frames")


def _factor(P: ProductFrame, x: Any, name: str) -> int:
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, (int, np.integer)) or not 0 <= x < len(P.factors):
        raise FrameError(f"{name} must be a factor index in 0..{len(P.factors) - 1}, got {x!r}")
    return int(x)


def is_irrelevant(m: MassFunction, x: int = 0, y: int = 1, atol: float = 1e-12) -> bool:
    """Is Y irrelevant to X, m_X[Y] = m_X for every Y ⊆ Θ_Y with pl(Y) > 0 (Eq. 2.65)?

    m_X[Y] is the joint conditioned (Dempster, Eq. 2.54) on the cylinder of Y and marginalized to X.

    Parameters
    ----------
    m : MassFunction
        A joint mass function on a :class:`ProductFrame`.
    x, y : int
        The factor indices of X and Y (different).
    atol : float
        Tolerance of the comparison for float masses (exact masses are compared exactly).

    Returns
    -------
    bool

    Raises
    ------
    MassError
        If ``m`` is not a MassFunction.
    FrameMismatchError
        If ``m`` is not on a product frame.
    FrameError
        If ``x`` or ``y`` is not a factor index, or they are equal.
    FrameTooLargeError
        If Θ_Y has more than ``MAX_FACTOR_SIZE`` elements (2^|Θ_Y| conditionings).
    """
    P, atol = _joint(m, atol)
    x, y = _factor(P, x, "x"), _factor(P, y, "y")
    if x == y:
        raise FrameError("the two variables must be different factors of the product frame")
    fy = P.factors[y]
    _enumerable((fy.n,), "the irrelevance check (Eq. 2.65)")
    base = marginalize(m, x)
    for Y in range(1, 1 << fy.n):
        c = cylinder(P, y, Y)
        if m.pl(c) == 0:
            continue
        if not _close(marginalize(condition(m, c), x), base, atol):
            return False
    return True


def _joint_of_marginals(m: MassFunction, axes: tuple[int, ...]) -> MassFunction:
    P = as_product_frame(m.frame)
    parts = [vacuous_extension(marginalize(m, a), P, a) for a in axes]
    return dempster(*parts)


def is_non_interactive(m: MassFunction, atol: float = 1e-12) -> bool:
    """Are the variables non-interactive, m = m^{↓X} ⊕ m^{↓Y} (vacuously extended) (Eq. 2.66)?

    Parameters
    ----------
    m : MassFunction
        A joint mass function on a :class:`ProductFrame` (any number of factors).
    atol : float
        Tolerance for float masses.

    Returns
    -------
    bool

    Raises
    ------
    MassError
        If ``m`` is not a MassFunction.
    FrameMismatchError
        If ``m`` is not on a product frame.
    TotalConflictError
        If ``m`` is all on ∅ (its marginals then have nothing to combine).
    """
    P, atol = _joint(m, atol)
    return _close(_joint_of_marginals(m, tuple(range(len(P.factors)))), m, atol)


def _given(m: MassFunction, given: Any) -> Iterator[MassFunction]:
    P = as_product_frame(m.frame)
    if len(P.factors) != 3:
        raise FrameError("conditional independence checks need a product of three frames (X, Y, Z)")
    given = _factor(P, given, "given")
    rest = tuple(i for i in range(3) if i != given)
    fz = P.factors[given]
    for i in range(fz.n):
        c = cylinder(P, given, 1 << i)
        if m.pl(c) == 0:
            continue  # z impossible: nothing to check
        yield marginalize(condition(m, c), rest)


def is_conditionally_non_interactive(m: MassFunction, given: int = 2, atol: float = 1e-12) -> bool:
    """m_{X×Y}[z] = m_X[z] ⊕ m_Y[z] for every z with pl(z) > 0 (Eq. 2.67).

    Parameters
    ----------
    m : MassFunction
        A joint mass function on a product of three frames.
    given : int
        The factor index of Z.
    atol : float
        Tolerance for float masses.

    Returns
    -------
    bool

    Raises
    ------
    MassError
        If ``m`` is not a MassFunction.
    FrameMismatchError
        If ``m`` is not on a product frame.
    FrameError
        If the product does not have three factors, or ``given`` is not a factor index.
    """
    _, atol = _joint(m, atol)
    return all(is_non_interactive(mz, atol) for mz in _given(m, given))


def _cognitive(m: MassFunction, atol: float) -> bool:
    P = as_product_frame(m.frame)
    if len(P.factors) != 2:
        raise FrameError("cognitive independence is checked on a product of two frames")
    fx, fy = P.factors
    _enumerable(P.shape, "the cognitive independence check (Eq. 2.68)")
    mx, my = marginalize(m, 0), marginalize(m, 1)
    for X, Y in _iproduct(range(1 << fx.n), range(1 << fy.n)):
        joint = m.pl(rectangle(P, (X, Y)))
        rhs = mx.pl(X) * my.pl(Y)
        if (joint != rhs) if m.exact else abs(float(joint) - float(rhs)) > atol:
            return False
    return True


def is_cognitively_independent(m: MassFunction, atol: float = 1e-12) -> bool:
    """pl(X × Y) = pl_X(X) pl_Y(Y) for all X ⊆ Θ_X, Y ⊆ Θ_Y (Eq. 2.68), two factors.

    Parameters
    ----------
    m : MassFunction
        A joint mass function on a product of two frames.
    atol : float
        Tolerance for float masses.

    Returns
    -------
    bool

    Raises
    ------
    MassError
        If ``m`` is not a MassFunction.
    FrameMismatchError
        If ``m`` is not on a product frame.
    FrameError
        If the product does not have two factors.
    FrameTooLargeError
        If |Θ_X| + |Θ_Y| > ``MAX_FACTOR_SIZE`` (2^(|Θ_X|+|Θ_Y|) pairs of sets).
    """
    _, atol = _joint(m, atol)
    return _cognitive(m, atol)


def is_conditionally_cognitively_independent(m: MassFunction, given: int = 2, atol: float = 1e-12) -> bool:
    """pl[z](X, Y) = pl[z](X) pl[z](Y) for every z with pl(z) > 0 (Eq. 2.69; Smets 1993).

    Parameters
    ----------
    m : MassFunction
        A joint mass function on a product of three frames.
    given : int
        The factor index of Z.
    atol : float
        Tolerance for float masses.

    Returns
    -------
    bool

    Raises
    ------
    MassError
        If ``m`` is not a MassFunction.
    FrameMismatchError
        If ``m`` is not on a product frame.
    FrameError
        If the product does not have three factors, or ``given`` is not a factor index.
    FrameTooLargeError
        If |Θ_X| + |Θ_Y| > ``MAX_FACTOR_SIZE``.
    """
    _, atol = _joint(m, atol)
    return all(_cognitive(mz, atol) for mz in _given(m, given))
