"""Independence concepts for joint belief functions (thesis Sect. 2.5, Eq. 2.65–2.69).

All checks take a joint mass function on a :class:`~ebf.product.ProductFrame` and enumerate
subsets of the factors, so they are meant for small frames (the test and teaching scale).
Exact inputs are compared exactly; float inputs within ``atol``.
"""

from __future__ import annotations

from itertools import product as _iproduct


from .errors import EBFError
from .conditioning import condition
from .mass import MassFunction
from .product import ProductFrame, cylinder, marginalize, rectangle, vacuous_extension, as_product_frame
from .rules import dempster

__all__ = [
    "is_irrelevant", "is_non_interactive", "is_conditionally_non_interactive",
    "is_cognitively_independent", "is_conditionally_cognitively_independent",
]


def _close(a: MassFunction, b: MassFunction, atol: float) -> bool:
    return a == b if (a.exact and b.exact) else a.isclose(b, atol)


def _factor_pair(P: ProductFrame, x: int, y: int) -> None:
    if x == y:
        raise EBFError("the two variables must be different factors of the product frame")


def is_irrelevant(m: MassFunction, x: int = 0, y: int = 1, atol: float = 1e-12) -> bool:
    """Is Y irrelevant to X, m_X[Y] = m_X for every Y ⊆ Θ_Y with pl(Y) > 0 (Eq. 2.65)?

    m_X[Y] is the joint conditioned (Dempster) on the cylinder of Y and marginalized to X.
    """
    P = as_product_frame(m.frame)
    _factor_pair(P, x, y)
    base = marginalize(m, x)
    fy = P.factors[y]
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
    """Are the variables non-interactive, m = m^{↓X} ⊕ m^{↓Y} (vacuously extended) (Eq. 2.66)?"""
    P = as_product_frame(m.frame)
    return _close(_joint_of_marginals(m, tuple(range(len(P.factors)))), m, atol)


def _given(m: MassFunction, given: int):
    P = as_product_frame(m.frame)
    if len(P.factors) != 3:
        raise EBFError("conditional independence checks need a product of three frames (X, Y, Z)")
    rest = tuple(i for i in range(3) if i != given)
    fz = P.factors[given]
    for i in range(fz.n):
        c = cylinder(P, given, 1 << i)
        if m.pl(c) == 0:
            continue  # z impossible: nothing to check
        yield marginalize(condition(m, c), rest)


def is_conditionally_non_interactive(m: MassFunction, given: int = 2, atol: float = 1e-12) -> bool:
    """m_{X×Y}[z] = m_X[z] ⊕ m_Y[z] for every z with pl(z) > 0 (Eq. 2.67)."""
    return all(is_non_interactive(mz, atol) for mz in _given(m, given))


def is_cognitively_independent(m: MassFunction, atol: float = 1e-12) -> bool:
    """pl(X × Y) = pl_X(X) pl_Y(Y) for all X ⊆ Θ_X, Y ⊆ Θ_Y (Eq. 2.68), two factors."""
    P = as_product_frame(m.frame)
    if len(P.factors) != 2:
        raise EBFError("cognitive independence is checked on a product of two frames")
    fx, fy = P.factors
    mx, my = marginalize(m, 0), marginalize(m, 1)
    for X, Y in _iproduct(range(1 << fx.n), range(1 << fy.n)):
        joint = m.pl(rectangle(P, (X, Y)))
        rhs = mx.pl(X) * my.pl(Y)
        if (joint != rhs) if (m.exact) else abs(float(joint) - float(rhs)) > atol:
            return False
    return True


def is_conditionally_cognitively_independent(m: MassFunction, given: int = 2, atol: float = 1e-12) -> bool:
    """pl[z](X, Y) = pl[z](X) pl[z](Y) for every z with pl(z) > 0 (Eq. 2.69; Smets 1993)."""
    return all(is_cognitively_independent(mz, atol) for mz in _given(m, given))
