"""Product frames, vacuous extension and marginalization (thesis Sect. 2.3, Eq. 2.48–2.53).

A product frame Θ₁ × … × Θ_k is a :class:`Frame` whose labels are tuples (x₁, …, x_k)
in row-major order: the element with coordinates (i₁, …, i_k) is bit
i₁·(n₂⋯n_k) + … + i_k. A subset of the product frame is an arbitrary relation, so
marginalization projects each focal set onto the kept coordinates and vacuous extension
takes the cylinder A × Θ_rest. Both are vectorised over focal sets through the boolean
(K, n₁, …, n_k) view of the masks.
"""

from __future__ import annotations

from itertools import product as _iproduct
from collections.abc import Iterable, Sequence

import numpy as np

from .errors import FrameError, FrameMismatchError, SubsetError
from .frame import Frame, SubsetLike, bool_to_masks, masks_to_bool
from .mass import MassFunction, as_frame
from .mass import require_mass_function

__all__ = ["ProductFrame", "product_frame", "as_product_frame", "vacuous_extension", "marginalize", "cylinder", "rectangle"]


class ProductFrame(Frame):
    """The product Θ₁ × … × Θ_k of frames (Sect. 2.3); labels are tuples, row-major bit order.

    Parameters
    ----------
    *factors : Frame, str or iterable of labels
        The factor frames Θ₁, …, Θ_k (at least two).

    Raises
    ------
    FrameError
        Fewer than two factors, or a factor that is not a valid frame.

    Examples
    --------
    >>> P = ProductFrame("ab", "xyz")
    >>> P.shape, P.labels[1]
    ((2, 3), ('a', 'y'))
    """

    __slots__ = ("factors",)

    def __init__(self, *factors: Frame | str | Iterable) -> None:
        if len(factors) < 2:
            raise FrameError("a product frame needs at least two factor frames")
        fs = tuple(as_frame(f) for f in factors)
        super().__init__(list(_iproduct(*(f.labels for f in fs))))
        self.factors = fs

    @property
    def shape(self) -> tuple[int, ...]:
        """Sizes (n₁, …, n_k) of the factors."""
        return tuple(f.n for f in self.factors)

    def __repr__(self) -> str:
        return "ProductFrame(" + ", ".join(repr(f) for f in self.factors) + ")"

    def _axes(self, axes: int | Sequence[int]) -> tuple[int, ...]:
        k = len(self.factors)
        bad = FrameError(f"axes {axes!r} must be distinct factor indices in 0..{k - 1} (an int or a sequence of ints)")
        if isinstance(axes, (int, np.integer)) and not isinstance(axes, (bool, np.bool_)):
            ax = (axes,)
        elif isinstance(axes, (str, bytes)) or not isinstance(axes, Iterable):
            raise bad
        else:
            try:
                ax = tuple(axes)
            except TypeError:  # e.g. a 0-d array
                raise bad from None
        if not ax or any(isinstance(a, (bool, np.bool_)) or not isinstance(a, (int, np.integer)) or not 0 <= a < k
                         for a in ax) or len(set(ax)) != len(ax):
            raise bad
        return tuple(sorted(int(a) for a in ax))

    def sub_frame(self, axes: int | Sequence[int]) -> Frame:
        """The frame of the factors ``axes`` (a factor itself, or a smaller product).

        Parameters
        ----------
        axes : int or sequence of int
            Distinct factor indices.

        Returns
        -------
        Frame
            The factor (one index) or the :class:`ProductFrame` of the chosen factors, in index order.

        Raises
        ------
        FrameError
            If ``axes`` are not distinct valid factor indices.
        """
        ax = self._axes(axes)
        if len(ax) == 1:
            return self.factors[ax[0]]
        return ProductFrame(*(self.factors[a] for a in ax))


def product_frame(*factors: Frame | str | Iterable) -> ProductFrame:
    """Θ₁ × Θ₂ × … as a :class:`ProductFrame`, the joint frame of Sect. 2.3.

    Parameters
    ----------
    *factors : Frame, str or iterable of labels
        The factor frames (at least two).

    Returns
    -------
    ProductFrame
        Labels are tuples (x₁, …, x_k) in row-major order.

    Raises
    ------
    FrameError
        Fewer than two factors, or a malformed factor.
    """
    return ProductFrame(*factors)


def as_product_frame(frame: Frame) -> ProductFrame:
    """Return ``frame`` if it is a :class:`ProductFrame` (Sect. 2.3), else raise.

    Parameters
    ----------
    frame : Frame
        The frame of a mass function that should be a product of factors.

    Returns
    -------
    ProductFrame

    Raises
    ------
    FrameMismatchError
        If ``frame`` is not a product frame.
    """
    if not isinstance(frame, ProductFrame):
        raise FrameMismatchError(f"{frame!r} is not a product frame; build one with ebf.product_frame(F1, F2)")
    return frame


def marginalize(m: MassFunction, axes: int | Sequence[int]) -> MassFunction:
    """Marginal m^{↓Θ_axes}(A) = Σ_{B: proj(B) = A} m(B) (Eq. 2.50–2.51).

    Each focal set of the joint mass function is projected onto the factors ``axes``
    (an element of the projection is kept if some joint element above it is in the set).

    Parameters
    ----------
    m : MassFunction
        A mass function on a :class:`ProductFrame`.
    axes : int or sequence of int
        The factors to keep.

    Returns
    -------
    MassFunction
        The marginal on ``m.frame.sub_frame(axes)``; exact if ``m`` is.

    Raises
    ------
    MassError
        If ``m`` is not a MassFunction.
    FrameMismatchError
        If ``m`` is not defined on a product frame.
    FrameError
        If ``axes`` are not distinct valid factor indices.
    """
    P = as_product_frame(require_mass_function(m).frame)
    ax = P._axes(axes)
    target = P.sub_frame(ax)
    B = masks_to_bool(m.masks, P.n).reshape((len(m),) + P.shape)
    drop = tuple(i + 1 for i in range(len(P.factors)) if i not in ax)
    proj = B.any(axis=drop) if drop else B
    masks = bool_to_masks(proj.reshape(len(m), -1))
    return MassFunction._from_arrays(target, masks, m.masses.copy(), m.exact)


def vacuous_extension(m: MassFunction, frame: ProductFrame, axes: int | Sequence[int]) -> MassFunction:
    """Vacuous extension m^{↑Θ₁×Θ₂}(A × Θ₂) = m(A) (Eq. 2.48–2.49) onto the product ``frame``.

    ``axes`` names the factor(s) of ``frame`` on which ``m`` is defined; ``m.frame`` must equal
    that factor (or the product of those factors). Marginalizing back gives m, and the
    marginal on the added factors is vacuous (Eq. 2.52–2.53).

    Parameters
    ----------
    m : MassFunction
        A mass function on the factor(s) ``axes``.
    frame : ProductFrame
        The joint frame to extend to.
    axes : int or sequence of int
        The factor(s) of ``frame`` that ``m`` lives on.

    Returns
    -------
    MassFunction
        m^{↑frame}: each focal set A becomes the cylinder A × Θ_rest; exact if ``m`` is.

    Raises
    ------
    MassError
        If ``m`` is not a MassFunction.
    FrameMismatchError
        If ``frame`` is not a product frame, or ``m.frame`` is not its factor(s) ``axes``.
    FrameError
        If ``axes`` are not distinct valid factor indices.
    """
    require_mass_function(m)
    P = as_product_frame(frame)
    ax = P._axes(axes)
    sub = P.sub_frame(ax)
    if m.frame != sub:
        raise FrameMismatchError(f"m is defined on {m.frame!r}, but factor(s) {ax} of the product frame are {sub!r}")
    sub_shape = tuple(P.shape[a] for a in ax)
    B = masks_to_bool(m.masks, m.frame.n).reshape((len(m),) + sub_shape)
    # insert singleton axes for the added factors, then broadcast to the full shape
    full_shape = (len(m),) + P.shape
    view_shape = (len(m),) + tuple(P.shape[i] if i in ax else 1 for i in range(len(P.factors)))
    ext = np.broadcast_to(B.reshape(view_shape), full_shape)
    masks = bool_to_masks(ext.reshape(len(m), -1))
    return MassFunction._from_arrays(P, masks, m.masses.copy(), m.exact)


def cylinder(frame: ProductFrame, axis: int, subset: SubsetLike) -> int:
    """Mask of the cylinder {x : x_axis ∈ A}, A extended by all other factors (the focal sets of Eq. 2.48–2.49).

    Parameters
    ----------
    frame : ProductFrame
        The joint frame.
    axis : int
        The factor on which A is given.
    subset : subset-like
        A ⊆ Θ_axis.

    Returns
    -------
    int
        The bitmask of A × (the other factors) on ``frame``.

    Raises
    ------
    FrameMismatchError
        If ``frame`` is not a product frame.
    FrameError
        If ``axis`` is not a factor index.
    SubsetError
        If ``subset`` is not a subset of factor ``axis``.
    """
    P = as_product_frame(frame)
    if isinstance(axis, (bool, np.bool_)) or not isinstance(axis, (int, np.integer)):
        raise FrameError(f"axis must be one factor index in 0..{len(P.factors) - 1}, got {axis!r}")
    (a,) = P._axes(axis)
    factor = P.factors[a]
    sel = masks_to_bool([factor.mask(subset)], factor.n)[0]
    shape = tuple(P.shape[i] if i == a else 1 for i in range(len(P.factors)))
    grid = np.broadcast_to(sel.reshape(shape), P.shape)
    return int(bool_to_masks(grid.reshape(1, -1))[0])


def rectangle(frame: ProductFrame, subsets: Sequence[SubsetLike]) -> int:
    """Mask of A₁ × A₂ × … (one subset per factor); "A, B" in the notation of Sect. 2.3 (Eq. 2.50–2.51, 2.68).

    Parameters
    ----------
    frame : ProductFrame
        The joint frame.
    subsets : sequence of subset-like
        One subset of each factor, in factor order.

    Returns
    -------
    int
        The bitmask of the Cartesian product of ``subsets``.

    Raises
    ------
    FrameMismatchError
        If ``frame`` is not a product frame.
    SubsetError
        If ``subsets`` is not a sequence of one subset per factor, or one of them is invalid.
    """
    P = as_product_frame(frame)
    if isinstance(subsets, (str, bytes)) or not isinstance(subsets, Sequence) or len(subsets) != len(P.factors):
        got = len(subsets) if isinstance(subsets, Sequence) else type(subsets).__name__
        raise SubsetError(f"a rectangle needs a sequence of one subset per factor ({len(P.factors)}), got {got}")
    grid = np.ones(P.shape, dtype=bool)
    for i, (f, s) in enumerate(zip(P.factors, subsets)):
        sel = masks_to_bool([f.mask(s)], f.n)[0]
        shape = tuple(f.n if j == i else 1 for j in range(len(P.factors)))
        grid = grid & sel.reshape(shape)
    return int(bool_to_masks(grid.reshape(1, -1))[0])
