"""Evidential occupancy grid maps (thesis Sect. 4.3.2, Eq. 4.19–4.23; rules of Sect. 4.5).

SLAM estimates the pose and the map jointly, p(x_t, Y | z_{0:t}, u_{1:t}) (Eq. 4.1); this module
holds the map part Y. Every cell Y_i of a map is a mass function on the binary frame
Θ_Y = {o, ¬o} (Eq. 4.3), and the map of M cells lives on the product frame Θ_Y^M (Eq. 4.4), one
factor per cell. A map is a float array whose last axis holds the four masses in the order of
the subsets' bitmasks on ``FRAME = Frame(["o", "¬o"])``::

    index 0: m(∅)   index 1: m({o})   index 2: m({¬o})   index 3: m(Θ_Y)

so a map has shape (..., 4): (H, W, 4) for one map, (K, M, 4) for the maps of K particles.
Cells are independent given the path (Eq. 4.20–4.21), so combining two maps is the same rule
applied cell by cell; on a binary frame each rule has a closed form, vectorised here over any
number of cells. Maps built with the conjunctive or the cautious rule stay *unnormalized*: the
mass on ∅ records how much the measurements of a cell contradict each other.

The closed forms, with q(A) = Σ_{B ⊇ A} m(B) the commonalities (Eq. 2.17):

* conjunctive ⊙ (Eq. 2.39–2.40): q(A) = q₁(A) q₂(A) for every A;
* Dempster ⊕ (Eq. 2.30–2.32): the conjunctive result divided by 1 − m(∅);
* Yager (Eq. 2.43): the conjunctive result with m(∅) moved to Θ. On a binary frame the only
  conflicting pair of non-empty focal sets is ({o}, {¬o}), whose union is Θ, so for normalized
  inputs it equals Dubois and Prade's rule (Eq. 2.44) — tested;
* cautious (Eq. 2.45–2.47): the conjunctive weights of a non-dogmatic cell are
  w(∅) = q(o) q(¬o) / q(Θ), w(o) = q(Θ) / q(o), w(¬o) = q(Θ) / q(¬o); the combined weights are
  their minima, and q(Θ) = w(∅) w(o) w(¬o), q(o) = w(∅) w(¬o), q(¬o) = w(∅) w(o). Every weight is
  a ratio of commonalities computed directly, so a w(o) or w(¬o) can never exceed 1 by rounding;
* Bayesian updating (Sect. 4.5): both cells are pignistically transformed (Eq. 2.83) and then
  combined by Dempster's rule, which for two Bayesian cells is p = p₁p₂ / (p₁p₂ + (1−p₁)(1−p₂)).

The oracle for all of them is the general rule of :mod:`ebf.rules` on each cell
(``tests/slam/test_gridmap.py``, ``tests/fuzz/test_fuzz_maps_motion_plots.py``).

Every public function checks its cells (:func:`check_cells`: real, finite, non-negative, summing
to 1 per cell, last axis of length 4); the channel forms :func:`combine_channels` and
:func:`normalize_channels`, which the SLAM filter calls on its hot path, run the same checks on
the four channels directly, at the cost of a few passes over them.
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..errors import AccuracyError, DogmaticError, EBFError, FrameMismatchError, MassError, ShapeError, TotalConflictError
from ..frame import Frame
from ..mass import MassFunction
from ..validation import as_finite_array, check_option, check_real

__all__ = [
    "FRAME", "EMPTY", "OCC", "FREE", "THETA", "RULES", "GridSpec",
    "vacuous_map", "bayesian_prior_map", "check_cells", "cell_from_mass_function", "cell_to_mass_function",
    "combine_cells", "combine_channels", "conjunctive_cells", "dempster_cells", "yager_cells", "dubois_prade_cells",
    "cautious_cells", "bayesian_cells", "normalized_cells", "normalize_channels", "pignistic_occupancy", "pignistic_cells",
    "plausibility_cells", "map_to_rgb",
]

#: the frame of one cell, Θ_Y = {o, ¬o} (Eq. 4.3); o is bit 0, ¬o bit 1
FRAME = Frame(["o", "¬o"])
#: positions on the last axis of a map (= the subsets' bitmasks on FRAME)
EMPTY, OCC, FREE, THETA = 0, 1, 2, 3
#: the rule names accepted by :func:`combine_cells` and by the SLAM filter
RULES = ("conjunctive", "dempster", "yager", "dubois_prade", "cautious", "bayesian")
#: the accepted values of ``on_total_conflict``
TOTAL_CONFLICT_OPTIONS = ("raise", "vacuous")

#: tolerance of a cell's sum of masses
_SUM_TOL = 1e-9

#: four channels (m(∅), m(o), m(¬o), m(Θ)): arrays of one shape (or broadcastable), or scalars
Channels = tuple[Any, Any, Any, Any]


@dataclass(frozen=True)
class GridSpec:
    """Geometry of a grid: ``shape = (H, W)`` cells of side ``resolution`` metres.

    Cell (r, c) covers x ∈ [x₀ + c·res, x₀ + (c+1)·res), y ∈ [y₀ + r·res, y₀ + (r+1)·res), with
    ``origin = (x₀, y₀)``; rows run along y, so images are drawn with ``origin="lower"``. The grid
    indexes the M = H·W cells of a map on Θ_Y^M (Eq. 4.4).

    Parameters
    ----------
    shape : tuple of two int
        (H, W), each at least 1.
    resolution : float
        Side of a cell in metres, finite and positive.
    origin : tuple of two float
        (x₀, y₀), the lower-left corner of cell (0, 0), finite.

    Raises
    ------
    ShapeError
        A shape that is not two integers >= 1, or an origin that is not two finite numbers.
    EBFError
        A resolution that is not a finite positive number.

    Examples
    --------
    >>> g = GridSpec((2, 3), 0.5)
    >>> g.n_cells, g.extent
    (6, (0.0, 1.5, 0.0, 1.0))
    """

    shape: tuple[int, int]
    resolution: float
    origin: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self) -> None:
        dims = _map_shape(self.shape)
        if len(dims) != 2 or min(dims) < 1:
            raise ShapeError(f"a grid needs a shape (H, W) of two integers >= 1, got {self.shape!r}")
        object.__setattr__(self, "shape", dims)
        object.__setattr__(self, "resolution", check_real(self.resolution, "the cell size (resolution)", low=0,
                                                          low_open=True))
        origin = as_finite_array(self.origin, "the grid origin (x0, y0)", shape=(2,))
        object.__setattr__(self, "origin", (float(origin[0]), float(origin[1])))

    @property
    def n_cells(self) -> int:
        """The number of cells H·W (the M of Eq. 4.4)."""
        return int(self.shape[0] * self.shape[1])

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """(x_min, x_max, y_min, y_max) for ``imshow(..., extent=...)``."""
        x0, y0 = self.origin
        return (x0, x0 + self.shape[1] * self.resolution, y0, y0 + self.shape[0] * self.resolution)

    def cell_of(self, xy: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Row and column indices of the cells containing the points ``xy[..., :2]``.

        Parameters
        ----------
        xy : array (..., 2) or (..., 3)
            Points (x, y) in metres (a pose's heading, if given, is ignored); finite, and within
            2³⁰ cells of the grid (the indices may lie outside the grid).

        Returns
        -------
        (rows, cols) : two int64 arrays of shape ``xy.shape[:-1]``

        Raises
        ------
        ShapeError
            Non-finite points, a last axis shorter than 2, or points so far from the grid that
            their cell index would not fit in 32 bits.
        """
        xy = as_finite_array(xy, "the points xy")
        if xy.ndim < 1 or xy.shape[-1] < 2:
            raise ShapeError(f"points need a last axis (x, y, ...) of length >= 2, got shape {xy.shape}")
        col = np.floor((xy[..., 0] - self.origin[0]) / self.resolution)
        row = np.floor((xy[..., 1] - self.origin[1]) / self.resolution)
        if col.size and max(np.abs(col).max(), np.abs(row).max()) > 2 ** 30:
            raise ShapeError("a point lies more than 2^30 cells away from the grid; check the poses' units")
        return row.astype(np.int64), col.astype(np.int64)

    def centers(self) -> tuple[np.ndarray, np.ndarray]:
        """x and y coordinates of all cell centres, each of shape (H, W)."""
        H, W = self.shape
        x = self.origin[0] + (np.arange(W) + 0.5) * self.resolution
        y = self.origin[1] + (np.arange(H) + 0.5) * self.resolution
        return np.meshgrid(x, y)


# -- construction and checks -----------------------------------------------------------------

def _map_shape(shape: Any) -> tuple[int, ...]:
    if isinstance(shape, (numbers.Integral, np.integer)) and not isinstance(shape, (bool, np.bool_)):
        shape = (shape,)
    try:
        dims = tuple(shape)
    except TypeError:
        raise ShapeError(f"a map shape must be an integer or a tuple of integers >= 0, got {shape!r}") from None
    out = []
    for n in dims:
        if isinstance(n, (bool, np.bool_)) or not isinstance(n, (numbers.Integral, np.integer)) or n < 0:
            raise ShapeError(f"a map shape must be an integer or a tuple of integers >= 0, got {shape!r}")
        out.append(int(n))
    if int(np.prod(out, dtype=float)) > 2 ** 31:
        raise ShapeError(f"a map of {np.prod(out, dtype=float):.3g} cells is too large (at most 2^31)")
    return tuple(out)


def vacuous_map(shape: int | tuple[int, ...]) -> np.ndarray:
    """The vacuous prior m(Y_i = Θ_Y) = 1 for every cell (Eq. 4.23).

    Parameters
    ----------
    shape : int or tuple of int
        The shape of the map without its last axis, e.g. (H, W) or (K, M).

    Returns
    -------
    numpy.ndarray
        Shape ``(*shape, 4)``: m(Θ) = 1, every other mass 0.

    Raises
    ------
    ShapeError
        A shape that is not made of integers >= 0.

    Examples
    --------
    >>> vacuous_map(2).tolist()
    [[0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 1.0]]
    """
    out = np.zeros(_map_shape(shape) + (4,))
    out[..., THETA] = 1.0
    return out


def bayesian_prior_map(shape: int | tuple[int, ...], p_occupied: float = 0.5) -> np.ndarray:
    """A Bayesian map with P(o) = ``p_occupied`` in every cell; the pignistic image of (4.23) for 0.5.

    This is the prior that Bayesian updating starts from (Sect. 4.5): the vacuous prior transformed
    pignistically (Eq. 2.83).

    Parameters
    ----------
    shape : int or tuple of int
        The shape of the map without its last axis.
    p_occupied : float
        P(o) in [0, 1].

    Returns
    -------
    numpy.ndarray
        Shape ``(*shape, 4)`` with m(o) = p_occupied and m(¬o) = 1 − p_occupied.

    Raises
    ------
    ShapeError
        A shape that is not made of integers >= 0.
    MassError
        ``p_occupied`` outside [0, 1] (or not a finite number).
    """
    dims = _map_shape(shape)
    if isinstance(p_occupied, (bool, np.bool_)) or not isinstance(p_occupied, (numbers.Real, np.floating, np.integer)) \
            or not 0 <= p_occupied <= 1:
        raise MassError(f"p_occupied must be a probability in [0, 1], got {p_occupied!r}")
    out = np.zeros(dims + (4,))
    out[..., OCC] = p_occupied
    out[..., FREE] = 1 - float(p_occupied)
    return out


def _real_array(m: Any, name: str) -> np.ndarray:
    try:
        raw = np.asarray(m)
    except (ValueError, TypeError) as err:  # ragged nested lists
        raise ShapeError(f"{name} must be an array of real masses, got {type(m).__name__} ({err})") from None
    if raw.dtype.kind not in "iuf":
        raise ShapeError(f"{name} must hold real numbers (float or int masses), got dtype {raw.dtype}")
    return raw.astype(float, copy=False)


def _worst_cell_message(name: str, s: np.ndarray) -> str:
    dev = np.abs(np.asarray(s, dtype=float) - 1)
    dev = np.where(np.isnan(dev), np.inf, dev)
    worst = float(np.ravel(s)[int(np.argmax(np.ravel(dev)))]) if np.size(s) else 1.0
    return f"the masses of {name} must sum to 1 per cell; the worst cell sums to {worst!r}"


def check_cells(m: ArrayLike, name: str = "cells") -> np.ndarray:
    """Validate an array of cell masses (..., 4) and return it as float64.

    Each cell must be a mass function on Θ_Y (Eq. 4.3): four finite, non-negative masses
    (m(∅), m(o), m(¬o), m(Θ)) summing to 1 within 1e-9. Unnormalized cells (m(∅) > 0) are valid.

    Parameters
    ----------
    m : array_like (..., 4)
        Cell masses (float or int dtype; booleans, strings and complex numbers are refused).
    name : str
        What the array is, for the message.

    Returns
    -------
    numpy.ndarray
        ``m`` as a float64 array (no copy if it already is one).

    Raises
    ------
    ShapeError
        A non-real dtype, or no last axis of length 4.
    MassError
        NaN/inf or negative masses, or a cell whose masses do not sum to 1.

    Examples
    --------
    >>> check_cells([[0.0, 0.2, 0.3, 0.5]]).shape
    (1, 4)
    """
    arr = _real_array(m, name)
    if arr.ndim < 1 or arr.shape[-1] != 4:
        raise ShapeError(f"{name} must have a last axis of length 4 (m(∅), m(o), m(¬o), m(Θ)), got shape {arr.shape}")
    if arr.size == 0:
        return arr
    if not np.all(np.isfinite(arr)):
        raise MassError(f"{name} contain NaN or inf masses")
    if arr.min() < 0:
        raise MassError(f"{name} contain negative masses (smallest {arr.min():.3g})")
    s = arr.sum(axis=-1)
    if np.abs(s - 1).max() > _SUM_TOL:
        raise MassError(_worst_cell_message(name, s) + "; normalize the cells first")
    return arr


def _checked_channels(c: Any, name: str) -> tuple[Channels, tuple[int, ...]]:
    """:func:`check_cells` on four channels (arrays of a common broadcast shape, or scalars), and that shape."""
    try:
        parts = tuple(c)
    except TypeError:
        parts = ()
    if len(parts) != 4:
        raise ShapeError(f"{name} must be four channels (m(∅), m(o), m(¬o), m(Θ)), got {type(c).__name__} "
                         f"of length {len(parts)}")
    e, o, f, t = (_real_array(x, f"the channels of {name}") for x in parts)
    try:
        shape = np.broadcast_shapes(e.shape, o.shape, f.shape, t.shape)
    except ValueError:
        raise ShapeError(f"the four channels of {name} have shapes {e.shape}, {o.shape}, {f.shape}, {t.shape}, "
                         "which do not broadcast") from None
    if shape and min(shape) == 0:
        return (e, o, f, t), shape
    # this runs on the SLAM filter's hot path: where the channels are the columns of one (..., 4)
    # array (as the filter's are), one matrix-vector product sums them; else one temporary,
    # updated in place. NaN or inf in any channel makes the sum test fail; negative masses need
    # their own test
    cells = _columns_of_one_array(e, o, f, t)
    if cells is not None:
        s = cells.reshape(-1, 4) @ _ONES4
    else:
        s = np.add(e, o, out=np.empty(shape))
        s += f
        s += t
    if not (s.min() >= 1 - _SUM_TOL and s.max() <= 1 + _SUM_TOL):
        if not all(np.all(np.isfinite(x)) for x in (e, o, f, t)):
            raise MassError(f"{name} contain NaN or inf masses")
        raise MassError(_worst_cell_message(name, e + o + f + t) + "; normalize the cells first")
    if (cells.min() if cells is not None else min(x.min() for x in (e, o, f, t))) < 0:
        raise MassError(f"{name} contain negative masses")
    return (e, o, f, t), shape


_ONES4 = np.ones(4)


def _columns_of_one_array(e: np.ndarray, o: np.ndarray, f: np.ndarray, t: np.ndarray) -> np.ndarray | None:
    """The read-only (..., 4) view whose last axis holds e, o, f, t, if they are consecutive float64
    columns of one array (``m[..., 0]``, …, ``m[..., 3]``); None otherwise. Every element of the view
    is an element of one of the four channels, so it reads no memory outside them."""
    if e.ndim == 0 or not (e.dtype == o.dtype == f.dtype == t.dtype == np.float64) or \
            not (e.shape == o.shape == f.shape == t.shape) or not (e.strides == o.strides == f.strides == t.strides):
        return None
    p = [x.__array_interface__["data"][0] for x in (e, o, f, t)]
    if (p[1] - p[0], p[2] - p[0], p[3] - p[0]) != (8, 16, 24):
        return None
    cells = np.lib.stride_tricks.as_strided(e, e.shape + (4,), e.strides + (8,), writeable=False)
    return cells if cells.flags.c_contiguous else None   # (then reshape(-1, 4) is a view, not a copy)


def _cells_pair(m1: Any, m2: Any) -> tuple[Channels, Channels]:
    a, b = check_cells(m1, "the first cells"), check_cells(m2, "the second cells")
    try:
        np.broadcast_shapes(a.shape, b.shape)
    except ValueError:
        raise ShapeError(f"the two maps have shapes {a.shape} and {b.shape}, which do not broadcast") from None
    return _split(a), _split(b)


def cell_to_mass_function(cell: ArrayLike) -> MassFunction:
    """One cell as an :class:`ebf.MassFunction` on :data:`FRAME` (the mass function Y_i of Eq. 4.3).

    Parameters
    ----------
    cell : array_like of 4 masses
        (m(∅), m(o), m(¬o), m(Θ)), any shape with 4 entries.

    Returns
    -------
    MassFunction
        On :data:`FRAME`, with the cell's masses (float).

    Raises
    ------
    ShapeError
        Not exactly four real masses.
    MassError
        NaN/inf or negative masses, or masses not summing to 1.

    Examples
    --------
    >>> cell_to_mass_function([0, 0.3, 0.2, 0.5])["o"]
    0.3
    """
    arr = _real_array(cell, "the cell")
    if arr.size != 4:
        raise ShapeError(f"a cell has four masses (m(∅), m(o), m(¬o), m(Θ)), got {arr.size}")
    return MassFunction.from_dense(FRAME, check_cells(arr.reshape(4), "the cell"))


def cell_from_mass_function(m: MassFunction) -> np.ndarray:
    """The length-4 vector (m(∅), m(o), m(¬o), m(Θ)) of a mass function on :data:`FRAME`.

    Parameters
    ----------
    m : MassFunction
        A mass function on :data:`FRAME` (exact masses are converted to float).

    Returns
    -------
    numpy.ndarray
        Shape (4,).

    Raises
    ------
    MassError
        ``m`` is not a MassFunction.
    FrameMismatchError
        ``m`` lives on another frame.
    """
    if not isinstance(m, MassFunction):
        raise MassError(f"expected an ebf.MassFunction on {FRAME!r}, got {type(m).__name__}")
    if m.frame != FRAME:
        raise FrameMismatchError(f"a grid cell lives on {FRAME!r}, got a mass function on {m.frame!r}")
    return np.asarray(m.to_float().to_dense(), dtype=float)


def _split(m: np.ndarray) -> Channels:
    return m[..., EMPTY], m[..., OCC], m[..., FREE], m[..., THETA]


def _stack(e: Any, o: Any, f: Any, t: Any) -> np.ndarray:
    return np.stack(np.broadcast_arrays(e, o, f, t), axis=-1).astype(float, copy=False)


# -- the rules ---------------------------------------------------------------------------------
#
# Each rule has a kernel on the four channels (e, o, f, t) of its cells (arrays of any shape, or
# scalars) that returns the four channels of the result; the kernels trust their input. The public
# functions check their cells, split (..., 4) arrays into channels and stack the result. The SLAM
# filter calls the kernels through :func:`combine_channels`, which checks the channels directly, to
# avoid building and splitting (..., 4) arrays on its hot path.

def _conjunctive(c1: Channels, c2: Channels) -> Channels:
    e1, o1, f1, t1 = c1
    e2, o2, f2, t2 = c2
    o = o1 * (o2 + t2) + t1 * o2
    f = f1 * (f2 + t2) + t1 * f2
    t = t1 * t2
    e = e1 + e2 * (1 - e1) + o1 * f2 + f1 * o2
    return e, o, f, t


def conjunctive_cells(m1: ArrayLike, m2: ArrayLike) -> np.ndarray:
    """Smets' conjunctive rule cell by cell (Eq. 2.39–2.40, map update 4.19/4.22), unnormalized.

    m(o) = m₁(o) q₂(o) + m₁(Θ) m₂(o), m(¬o) likewise, m(Θ) = m₁(Θ) m₂(Θ), and m(∅) the rest
    (computed as a sum of non-negative terms, so it is never negative by rounding).

    Parameters
    ----------
    m1, m2 : array_like (..., 4)
        Valid cells (:func:`check_cells`) of broadcastable shapes.

    Returns
    -------
    numpy.ndarray
        The combined cells, shape ``broadcast(m1, m2)``.

    Raises
    ------
    ShapeError, MassError
        Invalid cells (see :func:`check_cells`), or shapes that do not broadcast.

    Examples
    --------
    >>> conjunctive_cells([0, 1.0, 0, 0], [0, 0, 1.0, 0]).tolist()
    [1.0, 0.0, 0.0, 0.0]
    """
    c1, c2 = _cells_pair(m1, m2)
    return _stack(*_conjunctive(c1, c2))


def _normalize(c: Channels, on_total_conflict: str) -> Channels:
    e, o, f, t = c
    # 1 − m(∅) as the sum of the other masses: the same for valid cells, but accurate when m(∅) is
    # within rounding of 1 (a conjunctive map after many conflicting readings), and it keeps the
    # result summing to 1 — dividing by 1 − m(∅) would amplify any rounding in the inputs' sum by
    # 1/(1 − m(∅)) at every application of Dempster's rule
    k = np.asarray(o + f + t, dtype=float)
    small = ~(k > 1e-300)   # 1/k would overflow for subnormal k: divide those cells instead
    if np.any(small):
        total = ~(k > 0)
        if np.any(total) and on_total_conflict == "raise":
            raise TotalConflictError(
                f"{int(total.sum())} cell(s) are in total conflict (m(∅) = 1), where a normalized mass "
                "function is undefined; use the conjunctive rule, or on_total_conflict='vacuous'"
            )
        safe = np.where(total, 1.0, k)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            o, f, t = (np.where(total, 0.0, x / safe) for x in (o, f, t))
        t = np.where(total, 1.0, t)
    else:
        inv = 1.0 / k
        o, f, t = o * inv, f * inv, t * inv
    return np.zeros_like(o), o, f, t


def normalize_channels(c: Channels, on_total_conflict: str, *, check: bool = True) -> Channels:
    """:func:`normalized_cells` on cells given as four channels (m(∅), m(o), m(¬o), m(Θ)) (Eq. 2.4).

    The channel form of the SLAM filter's hot path (Sect. 4.4.2 localizes on normalized maps);
    the channels are checked like :func:`check_cells` checks cells.

    Parameters
    ----------
    c : tuple of four array_like
        The channels, arrays of broadcastable shapes or scalars.
    on_total_conflict : {"raise", "vacuous"}
        What a cell with m(∅) = 1 becomes: an error, or the vacuous cell.
    check : bool
        Check the channels (default). ``False`` skips the check (a few passes over the cells) for
        channels the caller knows to be valid cells, e.g. maps it built with these rules itself;
        invalid channels then give invalid results.

    Returns
    -------
    tuple of four numpy.ndarray
        The normalized channels; the first (m(∅)) is all zeros.

    Raises
    ------
    OptionError
        An unknown ``on_total_conflict``.
    ShapeError, MassError
        Invalid channels.
    TotalConflictError
        A cell in total conflict with ``on_total_conflict="raise"``.
    """
    check_option(on_total_conflict, TOTAL_CONFLICT_OPTIONS, "on_total_conflict")
    return _normalize(_checked_channels(c, "the cells")[0] if check else _trusted(c), on_total_conflict)


def _trusted(c: Any) -> Channels:
    try:
        e, o, f, t = c
    except (TypeError, ValueError):
        raise ShapeError("cells given as channels must be four arrays (m(∅), m(o), m(¬o), m(Θ))") from None
    return e, o, f, t


def normalized_cells(m: ArrayLike, on_total_conflict: str = "vacuous") -> np.ndarray:
    """The normalized map m'(A) = m(A)/(1 − m(∅)) cell by cell (Eq. 2.4).

    1 − m(∅) is taken as m(o) + m(¬o) + m(Θ). Localization uses only this view of a map
    (Sect. 4.4.2), so that maps with more conflict are not penalised. A cell in total conflict
    (m(∅) = 1, which the conjunctive rule can reach by rounding after very many contradicting
    measurements) has no normalized form; by default it is treated as vacuous (it carries no
    usable information), or ``on_total_conflict="raise"``.

    Parameters
    ----------
    m : array_like (..., 4)
        Valid cells.
    on_total_conflict : {"vacuous", "raise"}
        What a cell with m(∅) = 1 becomes.

    Returns
    -------
    numpy.ndarray
        Normalized cells (m(∅) = 0), same shape.

    Raises
    ------
    OptionError
        An unknown ``on_total_conflict``.
    ShapeError, MassError
        Invalid cells.
    TotalConflictError
        A cell in total conflict with ``on_total_conflict="raise"``.
    """
    check_option(on_total_conflict, TOTAL_CONFLICT_OPTIONS, "on_total_conflict")
    return _stack(*_normalize(_split(check_cells(m)), on_total_conflict))


def _dempster(c1: Channels, c2: Channels, on_total_conflict: str = "raise") -> Channels:
    e, o, f, t = _conjunctive(c1, c2)
    k = o + f + t
    if np.any(~(k > 0)):
        # every non-empty mass is 0: a total conflict, or products of tiny masses that underflowed
        # (inputs whose m(∅) is within rounding of 1). Dempster's rule is unchanged by normalizing
        # its inputs first, and the normalized inputs tell the two apart: recompute those cells
        k1, k2 = c1[1] + c1[2] + c1[3], c2[1] + c2[2] + c2[3]
        n1, n2 = _normalize(c1, "vacuous"), _normalize(c2, "vacuous")
        _, o2, f2, t2 = _conjunctive(n1, n2)
        redo = ~(k > 0) & (k1 > 0) & (k2 > 0)
        o, f, t = (np.where(redo, y, x) for x, y in ((o, o2), (f, f2), (t, t2)))
    return _normalize((e, o, f, t), on_total_conflict)


def dempster_cells(m1: ArrayLike, m2: ArrayLike, on_total_conflict: str = "raise") -> np.ndarray:
    """Dempster's rule ⊕ cell by cell (Eq. 2.30–2.32): the conjunctive result, normalized.

    Where every non-empty product underflows (inputs with m(∅) within rounding of 1) the cell is
    recomputed from the normalized inputs, which Dempster's rule allows, so only a real total
    conflict is reported as one.

    Parameters
    ----------
    m1, m2 : array_like (..., 4)
        Valid cells of broadcastable shapes (they may carry conflict).
    on_total_conflict : {"raise", "vacuous"}
        What a cell whose inputs are flatly contradictory becomes.

    Returns
    -------
    numpy.ndarray
        Normalized combined cells.

    Raises
    ------
    OptionError
        An unknown ``on_total_conflict``.
    ShapeError, MassError
        Invalid cells.
    TotalConflictError
        A cell in total conflict with ``on_total_conflict="raise"``.
    """
    check_option(on_total_conflict, TOTAL_CONFLICT_OPTIONS, "on_total_conflict")
    c1, c2 = _cells_pair(m1, m2)
    return _stack(*_dempster(c1, c2, on_total_conflict))


def _yager(c1: Channels, c2: Channels) -> Channels:
    e, o, f, t = _conjunctive(c1, c2)
    return np.zeros_like(e), o, f, t + e


def yager_cells(m1: ArrayLike, m2: ArrayLike) -> np.ndarray:
    """Yager's rule cell by cell (Eq. 2.43): the conjunctive conflict m(∅) goes to Θ.

    Parameters
    ----------
    m1, m2 : array_like (..., 4)
        Valid cells of broadcastable shapes.

    Returns
    -------
    numpy.ndarray
        Normalized combined cells.

    Raises
    ------
    ShapeError, MassError
        Invalid cells.
    """
    c1, c2 = _cells_pair(m1, m2)
    return _stack(*_yager(c1, c2))


def _dubois_prade(c1: Channels, c2: Channels) -> Channels:
    if np.any(np.asarray(c1[0]) > 0) or np.any(np.asarray(c2[0]) > 0):
        raise MassError("Dubois and Prade's rule (Eq. 2.44) is defined for normalized cells; normalize them first "
                        "(normalized_cells) or use yager_cells")
    return _yager(c1, c2)


def dubois_prade_cells(m1: ArrayLike, m2: ArrayLike) -> np.ndarray:
    """Dubois and Prade's rule cell by cell (Eq. 2.44); on Θ_Y = {o, ¬o} it is Yager's rule.

    The rule is defined for normalized inputs (as in :func:`ebf.dubois_prade`): the only
    conflicting pair, ({o}, {¬o}), gives its mass to {o} ∪ {¬o} = Θ, exactly what Yager's rule does.

    Parameters
    ----------
    m1, m2 : array_like (..., 4)
        Valid normalized cells (m(∅) = 0) of broadcastable shapes.

    Returns
    -------
    numpy.ndarray
        Normalized combined cells.

    Raises
    ------
    ShapeError, MassError
        Invalid cells, or cells with m(∅) > 0.
    """
    c1, c2 = _cells_pair(m1, m2)
    return _stack(*_dubois_prade(c1, c2))


def _weights(e: Any, o: Any, f: Any, t: Any, name: str) -> tuple[Any, Any, Any]:
    if np.any(~(t > 0)):
        raise DogmaticError(
            f"the cautious rule needs non-dogmatic cells (m(Θ) > 0), but {name} has {int(np.sum(~(t > 0)))} "
            "dogmatic cell(s); discount them first (the sonar inverse model keeps m(Θ) >= ε_r > 0)"
        )
    qo, qf = o + t, f + t
    with np.errstate(over="ignore"):  # w(∅) overflows for m(Θ) below ~1e-308: AccuracyError in _cautious
        return qo * qf / t, t / qo, t / qf  # w(∅), w(o), w(¬o); t/qo <= 1 exactly in floating point


def _cautious(c1: Channels, c2: Channels) -> Channels:
    a1, b1, c1_ = _weights(*c1, "the first map")
    a2, b2, c2_ = _weights(*c2, "the second map")
    we, wo, wf = np.minimum(a1, a2), np.minimum(b1, b2), np.minimum(c1_, c2_)
    if not np.all(np.isfinite(we)):
        # w(∅) = q(o) q(¬o) / q(Θ) overflows for m(Θ) below about 1e-308
        raise AccuracyError("the cautious rule: a conjunctive weight w(∅) = q(o) q(¬o) / m(Θ) overflows "
                              "(m(Θ) below ~1e-308); discount the cells first")
    t = we * wo * wf
    o = we * wf * (1 - wo)
    f = we * wo * (1 - wf)
    e = np.clip(1 - (o + f + t), 0.0, None)
    # rounding may leave o + f + t a hair above 1 when there is no conflict; renormalize that
    s = o + f + t + e
    return e / s, o / s, f / s, t / s


def cautious_cells(m1: ArrayLike, m2: ArrayLike) -> np.ndarray:
    """Denœux's cautious rule cell by cell (Eq. 2.45–2.47), closed form on the binary frame.

    With W(A) = min(w₁(A), w₂(A)) for A ∈ {∅, {o}, {¬o}}: m(Θ) = W(∅)W(o)W(¬o),
    m(o) = W(∅)W(¬o)(1 − W(o)), m(¬o) = W(∅)W(o)(1 − W(¬o)), m(∅) = 1 − the others.
    Inputs must be non-dogmatic (m(Θ) > 0); they may carry conflict (m(∅) > 0), like the maps
    the rule itself produces.

    Parameters
    ----------
    m1, m2 : array_like (..., 4)
        Valid non-dogmatic cells of broadcastable shapes.

    Returns
    -------
    numpy.ndarray
        Combined cells (unnormalized).

    Raises
    ------
    ShapeError, MassError
        Invalid cells.
    DogmaticError
        A cell with m(Θ) = 0.
    AccuracyError
        A cell with m(Θ) so small (below ~1e-308) that its weight w(∅) overflows.
    """
    c1, c2 = _cells_pair(m1, m2)
    return _stack(*_cautious(c1, c2))


def _pignistic(c: Channels, on_total_conflict: str = "vacuous") -> Channels:
    _, o, f, t = _normalize(c, on_total_conflict)
    p = np.clip(o + 0.5 * t, 0.0, 1.0)
    z = np.zeros_like(p)
    return z, p, 1 - p, z


def pignistic_occupancy(m: ArrayLike, on_total_conflict: str = "vacuous") -> np.ndarray:
    """BetP(o) = (m(o) + m(Θ)/2) / (1 − m(∅)) per cell (Eq. 2.83).

    A cell in total conflict gets 0.5 by default (it is treated as vacuous, see
    :func:`normalized_cells`).

    Parameters
    ----------
    m, on_total_conflict
        As :func:`normalized_cells`.

    Returns
    -------
    numpy.ndarray
        BetP(o) in [0, 1], shape ``m.shape[:-1]``.

    Raises
    ------
    OptionError, ShapeError, MassError, TotalConflictError
        As :func:`normalized_cells`.
    """
    check_option(on_total_conflict, TOTAL_CONFLICT_OPTIONS, "on_total_conflict")
    return _pignistic(_split(check_cells(m)), on_total_conflict)[1]


def pignistic_cells(m: ArrayLike, on_total_conflict: str = "vacuous") -> np.ndarray:
    """The Bayesian cells (0, BetP(o), BetP(¬o), 0) of Eq. (2.83).

    Parameters
    ----------
    m, on_total_conflict
        As :func:`normalized_cells`.

    Returns
    -------
    numpy.ndarray
        Bayesian cells, same shape as ``m``.

    Raises
    ------
    OptionError, ShapeError, MassError, TotalConflictError
        As :func:`normalized_cells`.
    """
    check_option(on_total_conflict, TOTAL_CONFLICT_OPTIONS, "on_total_conflict")
    return _stack(*_pignistic(_split(check_cells(m)), on_total_conflict))


def _bayesian(c1: Channels, c2: Channels) -> Channels:
    return _dempster(_pignistic(c1), _pignistic(c2))


def bayesian_cells(m1: ArrayLike, m2: ArrayLike) -> np.ndarray:
    """Bayesian updating (Sect. 4.5): pignistic transforms of both cells (Eq. 2.83), then Dempster's rule.

    For P₁(o) = p₁, P₂(o) = p₂ the result is p₁p₂ / (p₁p₂ + (1−p₁)(1−p₂)), the classical occupancy
    grid update (a sum of log-odds).

    Parameters
    ----------
    m1, m2 : array_like (..., 4)
        Valid cells of broadcastable shapes.

    Returns
    -------
    numpy.ndarray
        Bayesian cells (m(∅) = m(Θ) = 0).

    Raises
    ------
    ShapeError, MassError
        Invalid cells.
    TotalConflictError
        p₁ = 1 and p₂ = 0 (or vice versa) in some cell.
    """
    c1, c2 = _cells_pair(m1, m2)
    return _stack(*_bayesian(c1, c2))


def plausibility_cells(m: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """pl(o) = m(o) + m(Θ) and pl(¬o) = m(¬o) + m(Θ) per cell (Eq. 2.14).

    Parameters
    ----------
    m : array_like (..., 4)
        Valid cells.

    Returns
    -------
    (pl_o, pl_free) : two numpy.ndarray of shape ``m.shape[:-1]``

    Raises
    ------
    ShapeError, MassError
        Invalid cells.
    """
    _, o, f, t = _split(check_cells(m))
    return o + t, f + t


_KERNELS = {
    "conjunctive": _conjunctive,
    "dempster": _dempster,
    "yager": _yager,
    "dubois_prade": _dubois_prade,  # Yager's rule on the binary frame (tested), for normalized cells
    "cautious": _cautious,
    "bayesian": _bayesian,
}


def combine_channels(c1: Channels, c2: Channels, rule: str = "conjunctive", *,
                     check: tuple[bool, bool] | bool = True) -> Channels:
    """:func:`combine_cells` on cells given as channel tuples (m(∅), m(o), m(¬o), m(Θ)) of arrays.

    The form of the SLAM filter's hot path (map update, Eq. 4.19): the same formulas, without
    building and splitting (..., 4) arrays; the channels are checked like :func:`check_cells`
    checks cells.

    Parameters
    ----------
    c1, c2 : tuple of four array_like
        The channels of the two sets of cells, arrays of broadcastable shapes or scalars.
    rule : str
        One of :data:`RULES`.
    check : bool or (bool, bool)
        Check the channels of both sets of cells (default), or of each: ``(False, True)`` trusts
        ``c1`` (e.g. a map the caller built with these rules) and checks ``c2`` (the new evidence).
        Trusted invalid channels give invalid results.

    Returns
    -------
    tuple of four numpy.ndarray
        The channels of the combined cells.

    Raises
    ------
    OptionError
        An unknown rule.
    ShapeError, MassError, DogmaticError, TotalConflictError, AccuracyError
        As :func:`combine_cells`.
    """
    fn = _KERNELS[check_option(rule, RULES, "rule")]
    check1, check2 = (check, check) if isinstance(check, (bool, np.bool_)) else tuple(check)
    if not (check1 and check2):
        a = _checked_channels(c1, "the first cells")[0] if check1 else _trusted(c1)
        b = _checked_channels(c2, "the second cells")[0] if check2 else _trusted(c2)
        try:
            return fn(a, b)
        except ValueError as err:
            if isinstance(err, EBFError):
                raise
            raise ShapeError("the channels of the two sets of cells do not broadcast against each other") from None
    (a, shape_a), (b, shape_b) = _checked_channels(c1, "the first cells"), _checked_channels(c2, "the second cells")
    try:
        np.broadcast_shapes(shape_a, shape_b)
    except ValueError:
        raise ShapeError("the channels of the two sets of cells do not broadcast against each other") from None
    return fn(a, b)


def combine_cells(m1: ArrayLike, m2: ArrayLike, rule: str = "conjunctive") -> np.ndarray:
    """Update a map (or any cells) with new evidence by the named rule, Eq. (4.19)/(4.22).

    Parameters
    ----------
    m1, m2 : array_like (..., 4)
        Valid cells of broadcastable shapes.
    rule : str
        One of :data:`RULES`: ``"conjunctive"`` (:func:`conjunctive_cells`), ``"dempster"``,
        ``"yager"``, ``"dubois_prade"`` (computed as Yager's rule, which it equals on Θ_Y for
        normalized cells; unnormalized cells are refused), ``"cautious"``, ``"bayesian"``.

    Returns
    -------
    numpy.ndarray
        The combined cells.

    Raises
    ------
    OptionError
        An unknown rule.
    ShapeError, MassError
        Invalid cells (or unnormalized cells for ``"dubois_prade"``).
    DogmaticError
        Dogmatic cells for ``"cautious"``.
    TotalConflictError
        Flatly contradictory cells for ``"dempster"`` and ``"bayesian"``.

    Examples
    --------
    >>> combine_cells([0, 0.5, 0, 0.5], [0, 0.5, 0, 0.5], "dempster").tolist()
    [0.0, 0.75, 0.0, 0.25]
    """
    fn = _KERNELS[check_option(rule, RULES, "rule")]
    c1, c2 = _cells_pair(m1, m2)
    return _stack(*fn(c1, c2))


def map_to_rgb(m: ArrayLike) -> np.ndarray:
    """An RGB image of a map as in Fig. 4.12: red = m({o}), green = m({¬o}), blue = m(Θ).

    Conflict m(∅) adds to no channel, so a fully conflicting cell is black.

    Parameters
    ----------
    m : array_like (..., 4)
        Valid cells.

    Returns
    -------
    numpy.ndarray
        Shape (..., 3), values in [0, 1].

    Raises
    ------
    ShapeError, MassError
        Invalid cells.
    """
    _, o, f, t = _split(check_cells(m))
    return np.clip(np.stack([o, f, t], axis=-1), 0.0, 1.0)
