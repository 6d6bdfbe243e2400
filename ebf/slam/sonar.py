"""Evidential sonar models (thesis Sect. 4.4.2–4.4.3, Eq. 4.29–4.65, Fig. 4.3–4.7).

A sonar reading z ∈ [0, z_max] (Eq. 4.5) is explained by one *cause*: the first occupied cell
of the measurement cone, or — if every cell is empty — the "virtual cell" M'+1 at the end of the
cone that produces the maximum range (Eq. 4.35–4.39). The cells Y'_1, …, Y'_{M'} of the cone are
sorted by their distance μ_i from the sensor. Everything here works on such a sorted *cone*:
an array ``mu`` of shape (..., M') of distances (padded cones carry a boolean ``valid`` mask) and,
where a map is involved, the cells' masses, shape (..., M', 4) in the order of :mod:`ebf.slam.gridmap`.

* Forward model with a known (set-valued) map, Eq. (4.40): :func:`forward_plausibility`.
* Importance weight pl[x_{0:t}, z_{0:t−1}](z_t) with an evidential map, Eq. (4.42)–(4.49):
  :func:`importance_weight` (closed form, vectorised), :func:`importance_weight_recursive`
  (Fig. 4.4 literally) and :func:`importance_weight_brute_force` (the sum over all maps, 4.44–4.45).
* Inverse model m[x_t, z_t](Y'_i), Eq. (4.50)–(4.65), Fig. 4.6: :func:`inverse_model` (vectorised,
  O(M')) and :func:`inverse_model_by_gbt` (the oracle, through ``ebf.gbt`` and ``ebf.dempster``).
* Fuzzy cone borders of Fig. 4.7 as a discount rate (:func:`border_discount`); which cells lie in a
  cone is :mod:`ebf.slam.cones`.

The closed form of the importance weight
----------------------------------------
Write l_i = pl[x_t, c = i, ¬r](z) (Eq. 4.36) and P_i for the recursion's value at cell i, i.e. the
plausibility of z given that the cells before i are empty (Eq. 4.46). Eq. (4.47)–(4.48) read

    P_i = m_i(o) l_i + m_i(¬o) P_{i+1} + m_i(Θ) (l_i + P_{i+1} − l_i P_{i+1})
        = a_i + b_i P_{i+1},   a_i = pl_i(o) l_i,   b_i = pl_i(¬o) − m_i(Θ) l_i,

(the grouping of Eq. 4.49, whose printed version misplaces a bracket), a first-order linear
recursion ending in P_{M'+1} = l_{M'+1} (1 at z = z_max, else 0). Unrolled,

    P_1 = Σ_i a_i Π_{j<i} b_j + l_{M'+1} Π_{j≤M'} b_j,

an exclusive cumulative product along the cone: O(M') and vectorised over particles and beams.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass

from numpy.typing import ArrayLike

import numpy as np

from ..errors import EBFError, FrameTooLargeError, LikelihoodError, OptionError, ShapeError
from .gridmap import FREE, OCC, THETA, GridSpec, check_cells, normalized_cells
from ..mass import MassFunction
from ..validation import as_finite_array, check_real

#: Maximum sonar range in metres (Eq. 4.5): the one constant of the simulator
#: (``data_generators.sonar_world``) and the model (:class:`SonarModel`). A reading of z_max
#: means "no echo".
Z_MAX = 5.0

_TINY = 1e-300      # plausibilities this small count as 0 (their reciprocal would overflow)
_ROUNDING = 1e-9    # masses and plausibilities may leave [0, 1] by this much through float rounding

#: the cause priors of :class:`SonarModel` (``cause_prior``)
CAUSE_PRIORS = ("thesis", "arc")

__all__ = [
    "Z_MAX", "CAUSE_PRIORS", "SonarModel", "cause_plausibility", "max_range_plausibility", "causes", "forward_plausibility",
    "importance_weight", "importance_weight_recursive", "importance_weight_brute_force",
    "importance_weight_kernel", "inverse_model", "inverse_model_kernel", "inverse_model_by_gbt",
    "border_discount", "discount_cells",
]


@dataclass(frozen=True)
class SonarModel:
    """Parameters of the sonar models.

    Attributes
    ----------
    sigma_z : float
        Range noise of Eq. (4.36) in metres (thesis: 0.125).
    eps_r : float
        Maximum chance of a random reading, Eq. (4.29)–(4.30) (Fig. 4.3 uses 0.2; the experiments'
        value is not given, we use 0.2 as well).
    z_max : float
        Maximum range in metres (Eq. 4.5); readings ≥ z_max mean "no echo".
    pi_c : float
        Cause prior π_c of Eq. (4.60)–(4.61) (thesis experiments: 0.4).
    half_angle : float
        Half the opening angle of the cone in radians (thesis: 30° cones, so 15°).
    border_start, border_discount : float
        Fuzzy cone borders (Fig. 4.7, "not shown in the equations"): the inverse model of a cell at
        bearing β from the cone's axis is discounted with rate
        border_discount · clip((|β|/half_angle − border_start)/(1 − border_start), 0, 1).
    cause_prior : {"thesis", "arc"}
        The prior e_i of Eq. (4.60)–(4.61). ``"thesis"``: π_c for every cell, as printed. ``"arc"``
        (ours, for wide cones): π_c / n_z with n_z = max(1, Σ_c l_c), the expected number of cells
        on the reading's arc — one echo has one cause, so the prior that a given cell of a wide arc
        is it shrinks with the arc. With the thesis' prior every cell of a 30° arc gets m({o}) ≈ π_c
        from every reading, which builds walls several cells thick toward the robot (the arc lies in
        front of an oblique wall) and biases the forward model toward short readings.
    """

    sigma_z: float = 0.125
    eps_r: float = 0.2
    z_max: float = Z_MAX
    pi_c: float = 0.4
    half_angle: float = float(np.deg2rad(15.0))
    border_start: float = 0.5
    border_discount: float = 0.8
    cause_prior: str = "thesis"

    def __post_init__(self):
        for name in ("sigma_z", "eps_r", "z_max", "pi_c", "half_angle", "border_start", "border_discount"):
            check_real(getattr(self, name), f"SonarModel.{name}")
        checks = {
            "sigma_z": self.sigma_z > 0, "eps_r": 0 <= self.eps_r < 1, "z_max": self.z_max > 0,
            "pi_c": 0 <= self.pi_c < 1, "half_angle": 0 < self.half_angle < np.pi,
            "border_start": 0 <= self.border_start < 1, "border_discount": 0 <= self.border_discount <= 1,
        }
        for name, ok in checks.items():
            if not ok:
                raise EBFError(f"SonarModel.{name} = {getattr(self, name)!r} is out of range "
                               "(sigma_z, z_max > 0; 0 <= eps_r, pi_c < 1; 0 < half_angle < π; 0 <= border_start < 1)")
        if not isinstance(self.cause_prior, str) or self.cause_prior not in CAUSE_PRIORS:
            raise OptionError(f"unknown cause_prior={self.cause_prior!r}; use one of {', '.join(map(repr, CAUSE_PRIORS))}")


def _model(model) -> "SonarModel":
    if not isinstance(model, SonarModel):
        raise EBFError(f"model must be a SonarModel, got {type(model).__name__}")
    return model


def _readings(z, name: str = "z") -> np.ndarray:
    z = as_finite_array(z, name)
    if z.size and z.min() < 0:
        raise ShapeError(f"{name}: sonar readings must be non-negative")
    return z


def _distances(mu, name: str = "mu") -> np.ndarray:
    """Cell distances: real, non-negative, +inf allowed (padding that can never cause a reading)."""
    raw = np.asarray(mu)
    if raw.dtype == bool or raw.dtype.kind not in "iuf":
        raise ShapeError(f"{name} must hold real distances, got dtype {raw.dtype}")
    mu = raw.astype(float, copy=False)
    if mu.size and not (mu.min() >= 0):           # also false for NaN
        raise ShapeError(f"{name} must be non-negative distances (not NaN), got minimum {mu.min()}")
    return mu


def _unit(a, name: str) -> np.ndarray:
    """Reals in [0, 1] (plausibilities, masses, discount rates); NaN refused."""
    raw = np.asarray(a)
    if raw.dtype == bool or raw.dtype.kind not in "iuf":
        raise LikelihoodError(f"{name} must hold real numbers in [0, 1], got dtype {raw.dtype}")
    arr = raw.astype(float, copy=False)
    if arr.size and not (arr.min() >= -_ROUNDING and arr.max() <= 1 + _ROUNDING):   # rounding of sums is fine
        raise LikelihoodError(f"{name} must lie in [0, 1] (and not be NaN)")
    return arr


def _broadcast(name: str, *arrays) -> None:
    try:
        np.broadcast_shapes(*(np.shape(a) for a in arrays))
    except ValueError:
        raise ShapeError(f"{name}: shapes {[np.shape(a) for a in arrays]} do not broadcast") from None


# -- the cause plausibilities (4.36) -----------------------------------------------------------

def cause_plausibility(z: ArrayLike, mu: ArrayLike, sigma_z: float) -> np.ndarray:
    """pl[x_t, c, ¬r](z) = α N(z; μ_c, σ_z²) for a real cell c (Eq. 4.36), α = σ_z √(2π) so that the peak is 1.

    Parameters
    ----------
    z : array_like
        Readings (finite, ≥ 0); broadcast against ``mu`` (for many readings on one cone pass ``z[..., None]``).
    mu : array_like
        Cell distances (≥ 0; +inf marks padding, whose plausibility is 0).
    sigma_z : float
        Range noise (> 0).

    Returns
    -------
    ndarray
        Values in [0, 1].

    Raises
    ------
    ShapeError
        NaN, negative or non-broadcasting inputs.
    EBFError
        ``sigma_z`` not a positive number.

    Examples
    --------
    >>> float(cause_plausibility(2.0, 2.0, 0.1))
    1.0
    """
    z, mu = _readings(z), _distances(mu)
    sigma_z = check_real(sigma_z, "sigma_z", low=0.0, low_open=True)
    _broadcast("cause_plausibility", z, mu)
    return np.exp(-0.5 * ((z - mu) / sigma_z) ** 2)


def max_range_plausibility(z: ArrayLike, z_max: float) -> np.ndarray:
    """pl[x_t, c = M'+1, ¬r](z): 1 for the maximum range, 0 else (Eq. 4.36, the virtual cell).

    Parameters
    ----------
    z : array_like
        Readings (finite, ≥ 0).
    z_max : float
        Maximum range (> 0).

    Returns
    -------
    ndarray
        1.0 where z ≥ z_max, else 0.0.

    Raises
    ------
    ShapeError, EBFError
        NaN/negative readings, or a non-positive z_max.
    """
    z = _readings(z)
    z_max = check_real(z_max, "z_max", low=0.0, low_open=True)
    return (z >= z_max).astype(float)


# -- forward model with a known map (4.37)–(4.40) -------------------------------------------------

def causes(subsets: Sequence[int]) -> list[int]:
    """The categorical cause set C*_{Y'} of Eq. (4.38)–(4.39) for a set-valued map of the cone.

    ``subsets`` lists, for each cell in distance order, its value Y'_i as a mask on Θ_Y
    (1 = {o}, 2 = {¬o}, 3 = Θ_Y). Returns 0-based cell indices; index M' stands for the virtual
    cell and is included when no cell is strictly occupied.

    >>> causes([2, 3, 2, 3, 1, 3, 1])   # cells 1, 3 might be occupied, cell 4 is
    [1, 3, 4]

    Parameters
    ----------
    subsets : sequence of int
        One of 1, 2, 3 per cell.

    Returns
    -------
    list of int

    Raises
    ------
    EBFError
        A value that is not 1, 2 or 3.
    """
    subsets = list(subsets)
    for i, s in enumerate(subsets):       # every value is checked, also those behind the first {o}
        if isinstance(s, (bool, np.bool_)) or not isinstance(s, (int, np.integer)):
            raise EBFError(f"cell {i}: a map value must be the integer 1, 2 or 3, got {s!r}")
        if int(s) not in (1, 2, 3):
            raise EBFError(f"cell {i}: a map value must be a non-empty subset of Θ_Y (1, 2 or 3), got {s}")
    out = []
    for i, s in enumerate(subsets):
        s = int(s)
        if s & 1:
            out.append(i)
            if s == 1:
                return out
    out.append(len(subsets))
    return out


def forward_plausibility(z: ArrayLike, subsets: Sequence[int], mu: ArrayLike, model: SonarModel) -> np.ndarray:
    """pl[x_t, Y](z) for a known set-valued map Y' of the cone (Eq. 4.40), vectorised over ``z``.

    pl = (1 − ε_r)(1 − Π_{c ∈ C*} (1 − l_c(z))) + ε_r: the disjunctive rule (4.37) over the possible
    causes (4.39), discounted by the random-reading model (4.34).

    Parameters
    ----------
    z : array_like
        Readings.
    subsets : sequence of int
        The map value (1, 2, 3) of each cell of the cone, in distance order.
    mu : array_like (M',)
        The cells' distances.
    model : SonarModel

    Returns
    -------
    ndarray
        pl(z), of the shape of ``z``.

    Raises
    ------
    EBFError
        Invalid readings, distances, map values, or ``len(mu) != len(subsets)`` (ShapeError).
    """
    model = _model(model)
    mu = _distances(mu)
    z = _readings(z)
    subsets = list(subsets)
    if mu.ndim != 1 or len(mu) != len(subsets):
        raise ShapeError(f"mu must list one distance per cell ({len(subsets)}), got shape {mu.shape}")
    C = causes(subsets)
    real = [c for c in C if c < len(mu)]
    l = cause_plausibility(z[..., None], mu[real], model.sigma_z) if real else np.zeros(z.shape + (0,))
    none = np.prod(1 - l, axis=-1)
    if len(mu) in C:
        none = none * (1 - max_range_plausibility(z, model.z_max))
    return (1 - model.eps_r) * (1 - none) + model.eps_r


# -- importance weight (4.42)–(4.49) ----------------------------------------------------------------

def importance_weight(z: ArrayLike, cells: ArrayLike, mu: ArrayLike, model: SonarModel, valid: ArrayLike | None = None) -> np.ndarray:
    """pl[x_{0:t}, z_{0:t−1}](z) of Eq. (4.42) by the closed form of the recursion (4.47)–(4.49).

    Parameters
    ----------
    z : array (...)
        Readings, one per cone.
    cells : array (..., M', 4)
        Map masses of the cone's cells in distance order (the current map; unnormalized cells are
        normalized first, Sect. 4.4.2).
    mu : array (..., M')
        The cells' distances from the sensor (broadcast against ``cells[..., 0]``).
    valid : bool array (..., M'), optional
        False marks padding (cells that do not exist); they behave as certainly empty and never
        block the beam.

    Returns
    -------
    array (...)
        The plausibility of each reading; its product over the sonars of a scan is the particle
        weight (Eq. 4.41).

    Raises
    ------
    EBFError
        Invalid masses (MassError), readings, distances, or shapes that do not fit (ShapeError).
    """
    model = _model(model)
    cells = check_cells(as_finite_array(cells, "cells"))
    if cells.ndim < 2:
        raise ShapeError(f"cells must have shape (..., M', 4), got {cells.shape}")
    cells = normalized_cells(cells)
    z = _readings(z)
    mu = _distances(mu)
    _broadcast("importance_weight (z[..., None], mu, cells[..., 0])", z[..., None], mu, cells[..., 0])
    l = cause_plausibility(z[..., None], mu, model.sigma_z)
    o, f, t = cells[..., OCC], cells[..., FREE], cells[..., THETA]
    if valid is not None:
        # padding behaves as a vacuous cell that cannot cause the reading (l = 0): a = 0, b = 1
        valid = _mask(valid, cells.shape[:-1])
        l = np.where(valid, l, 0.0)
        o, f, t = np.where(valid, o, 0.0), np.where(valid, f, 0.0), np.where(valid, t, 1.0)
    return importance_weight_kernel(z, l, o, f, t, model)


def _mask(valid, shape) -> np.ndarray:
    v = np.asarray(valid)
    if v.dtype != bool:
        raise ShapeError(f"valid must be a boolean mask, got dtype {v.dtype}")
    _broadcast("valid", v, np.empty(shape))
    return v


def importance_weight_kernel(z: ArrayLike, l: ArrayLike, o: ArrayLike, f: ArrayLike, t: ArrayLike, model: SonarModel) -> np.ndarray:
    """The closed form of (4.47)–(4.49) on normalized channels o, f, t and plausibilities l (..., M').

    a_i = pl_i(o) l_i, b_i = pl_i(¬o) − m_i(Θ) l_i, P_1 = Σ_i a_i Π_{j<i} b_j + l_{M'+1} Π_j b_j.
    A cell with l = 0 and m(Θ) = 1 (padding: a vacuous cell at infinite distance) has a = 0, b = 1.
    This is the fast form the filter calls on every cone; its checks are cheap reductions.

    Parameters
    ----------
    z : array_like (...)
        Readings.
    l : array_like (..., M')
        Cause plausibilities (Eq. 4.36) in [0, 1].
    o, f, t : array_like (..., M')
        Normalized masses m({o}), m({¬o}), m(Θ) of the cells, each in [0, 1].
    model : SonarModel

    Returns
    -------
    ndarray (...)
        pl(z) of Eq. (4.42), in [ε_r, 1].

    Raises
    ------
    EBFError
        Values outside [0, 1] or NaN (LikelihoodError), or shapes that do not fit (ShapeError).
    """
    model = _model(model)
    z = _readings(z)
    l, o, f, t = _unit(l, "l"), _unit(o, "o"), _unit(f, "f"), _unit(t, "t")
    _broadcast("importance_weight_kernel", z[..., None], l, o, f, t)
    a = o + t
    a *= l
    b = t * l
    np.subtract(f + t, b, out=b)
    through = np.cumprod(b, axis=-1)                       # Π_{j<=i} b_j
    a[..., 1:] *= through[..., :-1]
    p = a.sum(axis=-1)
    p += max_range_plausibility(z, model.z_max) * through[..., -1]
    p *= 1 - model.eps_r
    p += model.eps_r
    return p


def importance_weight_recursive(z: float, cells: ArrayLike, mu: ArrayLike, model: SonarModel) -> float:
    """Fig. 4.4 literally: the recursion (4.47)–(4.48) over the cone, one reading, one cone (the oracle).

    Parameters
    ----------
    z : float
        The reading.
    cells : array_like (M', 4)
        The cone's cell masses, in distance order.
    mu : array_like (M',)
        Their distances.
    model : SonarModel

    Returns
    -------
    float

    Raises
    ------
    EBFError
        Invalid inputs; FrameTooLargeError for M' > 400 (the recursion's depth).
    """
    model = _model(model)
    z = _one_reading(z)
    cells, mu = _cone(cells, mu)
    if len(mu) > 400:
        raise FrameTooLargeError(f"the recursion is M' = {len(mu)} calls deep; use importance_weight for long cones")
    cells = normalized_cells(cells)
    n = len(mu)

    def weight(i: int) -> float:
        if i == -1:  # random readings, Eq. (4.42)
            return (1 - model.eps_r) * weight(0) + model.eps_r
        if i == n:  # the virtual occupied cell
            return float(max_range_plausibility(z, model.z_max))
        pl_o = float(cause_plausibility(z, mu[i], model.sigma_z))  # the cell is the cause, Eq. (4.36)
        pl_not_o = weight(i + 1)                                     # the cell is empty: recurse
        pl_theta = pl_o + pl_not_o - pl_o * pl_not_o                # disjunctive rule, Eq. (4.48)
        m = cells[i]
        return m[OCC] * pl_o + m[FREE] * pl_not_o + m[THETA] * pl_theta

    return weight(-1)


def _one_reading(z) -> float:
    if np.size(z) != 1:
        raise ShapeError("z must be a single reading")
    return float(_readings(np.asarray(z)).reshape(-1)[0])


def _cone(cells, mu) -> tuple[np.ndarray, np.ndarray]:
    cells = check_cells(as_finite_array(cells, "cells"))
    mu = _distances(mu)
    if cells.ndim != 2 or mu.ndim != 1 or len(mu) != len(cells):
        raise ShapeError(f"one cone: cells (M', 4) and mu (M',), got {cells.shape} and {mu.shape}")
    return cells, mu


def importance_weight_brute_force(z: float, cells: ArrayLike, mu: ArrayLike, model: SonarModel) -> float:
    """The sum over all set-valued maps of the cone, Eq. (4.44)–(4.45) with (4.40); 3^{M'} terms (small M').

    Parameters
    ----------
    z : float
        The reading.
    cells : array_like (M', 4)
    mu : array_like (M',)
    model : SonarModel

    Returns
    -------
    float

    Raises
    ------
    EBFError
        Invalid inputs; FrameTooLargeError for M' > 12.
    """
    model = _model(model)
    z = _one_reading(z)
    cells, mu = _cone(cells, mu)
    cells = normalized_cells(cells)
    n = len(mu)
    if n > 12:
        raise FrameTooLargeError(f"brute force enumerates 3^M' maps; M' = {n} is too many (use importance_weight)")
    total = 0.0
    for ys in itertools.product((OCC, FREE, THETA), repeat=n):
        weight = float(np.prod([cells[i, y] for i, y in enumerate(ys)]))
        if weight:
            total += weight * float(forward_plausibility(z, ys, mu, model))
    return total


# -- inverse model (4.50)–(4.65), Fig. 4.6 ----------------------------------------------------------

def inverse_model(z: ArrayLike, mu: ArrayLike, model: SonarModel, valid: ArrayLike | None = None) -> np.ndarray:
    """m[x_t, z_t](Y'_i) for every cell of the cone, Eq. (4.54)–(4.65), as in Fig. 4.6 in O(M').

    The GBT (Eq. 2.70–2.74) on the cause frame Θ_C = {1, …, M', M'+1} turns the cause
    plausibilities l_c into m(C = {i}) = η l_i Π_{c≠i}(1 − l_c) (4.57) and
    bel(C_i) = η (Π_{c≤i}(1 − l_c) − Π_c (1 − l_c)) (4.58); the prior e_i (4.60)–(4.61) is combined
    by Dempster's rule in closed form (4.63)–(4.65); randomness scales both by 1 − ε_r (4.54)–(4.56).
    The products over all cells but i are taken as prefix × suffix products, so no division by
    1 − l_i (which vanishes when a cell lies exactly at the measured range).

    The virtual cell M'+1 belongs to Θ_C (Eq. 4.57–4.59); Fig. 4.6 leaves it out, which changes
    nothing unless z = z_max. If every l_c is 0 (a reading that no cause can explain), the GBT is
    undefined (total conflict); the reading must then be random and the cells stay vacuous.

    Parameters
    ----------
    z : array (...)
        One reading per cone.
    mu : array (..., M')
        Sorted cell distances.
    valid : bool array (..., M'), optional
        Padding mask; padded cells get vacuous masses and do not take part.

    Returns
    -------
    array (..., M', 4)
        Normalized cell masses (m(∅) = 0); m(Θ) ≥ ε_r.

    Raises
    ------
    EBFError
        Invalid readings or distances, or shapes that do not fit (ShapeError).
    """
    model = _model(model)
    z = _readings(z)
    mu = _distances(mu)
    if mu.ndim < 1:
        raise ShapeError(f"mu must have a cone axis (..., M'), got shape {mu.shape}")
    l = cause_plausibility(z[..., None], mu, model.sigma_z)
    if valid is not None:
        v = _mask(valid, l.shape)
        l = np.where(v, l, 0.0)
    occ, free = inverse_model_kernel(z, l, model)
    if valid is not None:
        occ, free = np.where(v, occ, 0.0), np.where(v, free, 0.0)
    theta = np.clip(1 - occ - free, 0.0, 1.0)
    return np.stack((np.zeros_like(occ), occ, free, theta), axis=-1)


def inverse_model_kernel(z: ArrayLike, l: ArrayLike, model: SonarModel,
                         scale: ArrayLike | None = None) -> tuple[np.ndarray, np.ndarray]:
    """m(o) and m(¬o) of the inverse model (4.54)–(4.65) from the cause plausibilities l (..., M').

    ``scale`` (..., M'), if given, multiplies both (a discount (1 − α) of every cell). Cells with
    l = 0 after the last real cell (padding) do not change the real cells' values. This is the fast
    form the filter calls on every cone; its checks are cheap reductions.

    Parameters
    ----------
    z : array_like (...)
        Readings.
    l : array_like (..., M')
        Cause plausibilities in [0, 1] (Eq. 4.36).
    model : SonarModel
    scale : array_like (..., M'), optional
        Factors in [0, 1].

    Returns
    -------
    occ, free : ndarray (..., M')
        m({o}) and m({¬o}) of every cell (Eq. 4.54–4.56).

    Raises
    ------
    EBFError
        Values outside [0, 1] or NaN (LikelihoodError), or shapes that do not fit (ShapeError).
    """
    model = _model(model)
    z = _readings(z)
    l = _unit(l, "l")
    if l.ndim < 1:
        raise ShapeError("l must have a cone axis (..., M')")
    _broadcast("inverse_model_kernel", z[..., None], l)
    l = np.broadcast_to(l, np.broadcast_shapes(z[..., None].shape, l.shape))
    if scale is not None:
        scale = _unit(scale, "scale")
        _broadcast("inverse_model_kernel (scale)", scale, l)
    om = 1 - l
    incl = np.cumprod(om, axis=-1)                                     # L_i = Π_{c<=i}(1 − l_c)
    not_virt = 1 - max_range_plausibility(z, model.z_max)[..., None]
    suffix = np.empty_like(incl)                                        # Π_{c>i}, virtual cell included
    np.cumprod(om[..., :0:-1], axis=-1, out=suffix[..., -2::-1])
    suffix[..., -1] = 1.0
    suffix *= not_virt
    L = incl[..., -1:] * not_virt                                       # Π over all of Θ_C
    one_minus_L = 1 - L
    # 1 − Π(1 − l_c) loses its digits by cancellation when every l_c is tiny (a reading far from
    # every cell): there it is −expm1(Σ log1p(−l_c)), computed for those cones only
    close = one_minus_L[..., 0] < 1e-2
    if close.any():
        with np.errstate(divide="ignore"):
            log_om = np.log1p(-l[close])
            one_minus_L[close, 0] = -np.expm1(log_om.sum(axis=-1))
            # 1 − Π_{c>i}(1 − l_c) likewise (used for bel(C_i) below); not_virt is 1 on these cones
            tail = np.zeros_like(log_om)
            tail[..., :-1] = np.cumsum(log_om[..., :0:-1], axis=-1)[..., ::-1]
            accurate_tail = -np.expm1(tail)
    defined = one_minus_L > _TINY        # below: no cause explains the reading (1/(1 − L) would overflow)
    with np.errstate(divide="ignore"):
        eta = np.where(defined, 1.0 / np.where(defined, one_minus_L, 1.0), 0.0)   # (4.59); 0 marks "undefined"
    pl_c = eta * l                                                      # pl(C = {i}) (Fig. 4.6 line 12)
    m_c = pl_c * suffix                                                 # (4.57): η l_i Π_{c<i} Π_{c>i}
    m_c[..., 1:] *= incl[..., :-1]
    np.subtract(1.0, suffix, out=suffix)
    if close.any():
        suffix[close] = accurate_tail
    bel_c = incl
    bel_c *= suffix
    bel_c *= eta                                                        # (4.58) = η (L_i − L)
    pi = model.pi_c
    if model.cause_prior == "arc":                                      # π_c / n_z, n_z = max(1, Σ_c l_c)
        pi = pi / np.maximum(1.0, l.sum(axis=-1, keepdims=True))
    eta_e = 1 - pl_c
    eta_e *= -pi
    eta_e += 1
    np.divide(1 - model.eps_r, eta_e, out=eta_e)                        # (1 − ε_r) η_e, (4.65)
    if scale is not None:
        eta_e *= scale
    occ = pl_c
    occ *= pi
    m_c *= 1 - pi
    occ += m_c
    occ *= eta_e                                                        # (4.63), (4.54)
    free = bel_c
    free *= eta_e
    free *= 1 - pi                                                      # (4.64), (4.55)–(4.56)
    return occ, free


def inverse_model_by_gbt(z: float, mu: ArrayLike, model: SonarModel) -> np.ndarray:
    """The inverse model computed from its definition with ebf's general machinery (the oracle).

    For each cell i: the GBT mass function m[x_t, z_t, ¬r] on Θ_C (``ebf.gbt``, Eq. 4.57–4.59), combined
    with the simple prior m[e_i] by ``ebf.dempster`` (4.60)–(4.62); then m(o) = (1 − ε_r) m(C = {i}) and
    m(¬o) = (1 − ε_r) bel(C_i) (4.54)–(4.56). Exponential in M' — for small cones only.

    Parameters
    ----------
    z : float
        The reading.
    mu : array_like (M',)
        Sorted cell distances.
    model : SonarModel

    Returns
    -------
    ndarray (M', 4)

    Raises
    ------
    EBFError
        Invalid inputs; FrameTooLargeError for M' > 10.
    """
    model = _model(model)
    z = _one_reading(z)
    mu = _distances(mu)
    if mu.ndim != 1:
        raise ShapeError(f"mu must be one cone (M',), got shape {mu.shape}")
    n = len(mu)
    if n > 10:
        raise FrameTooLargeError(f"the GBT oracle is exponential in the cone size; M' = {n} is too many (use inverse_model)")
    theta_c = list(range(1, n + 2))
    lik = list(cause_plausibility(z, mu, model.sigma_z)) + [float(max_range_plausibility(z, model.z_max))]
    from ..generalized_bayes import gbt
    from ..rules import dempster
    if max(lik) <= _TINY:     # no cause can explain the reading: the GBT is undefined, the cells stay vacuous
        out = np.zeros((n, 4))
        out[:, THETA] = 1.0
        return out
    m_z = gbt(theta_c, lik)
    pi = model.pi_c / max(1.0, float(sum(lik[:-1]))) if model.cause_prior == "arc" else model.pi_c
    out = np.zeros((n, 4))
    for i in range(n):
        prior = MassFunction(theta_c, {frozenset([i + 1]): pi, frozenset(theta_c): 1 - pi})
        post = dempster(m_z, prior)
        farther = frozenset(range(i + 2, n + 2))  # C_i = {c > i}
        out[i, OCC] = (1 - model.eps_r) * float(post[frozenset([i + 1])])
        out[i, FREE] = (1 - model.eps_r) * float(post.bel(farther))
        out[i, THETA] = 1 - out[i, OCC] - out[i, FREE]
    return out


# -- fuzzy cone borders (Fig. 4.7) ------------------------------------------------------------------

def border_discount(bearing: ArrayLike, model: SonarModel) -> np.ndarray:
    """Discount rate α(β) ∈ [0, border_discount] of a cell at bearing β from the cone axis (Fig. 4.7).

    Parameters
    ----------
    bearing : array_like
        Angles from the cone's axis in radians (finite).
    model : SonarModel

    Returns
    -------
    ndarray
        Rates in [0, model.border_discount].

    Raises
    ------
    ShapeError
        NaN/inf bearings.
    """
    model = _model(model)
    x = (np.abs(as_finite_array(bearing, "bearing")) / model.half_angle - model.border_start) / (1 - model.border_start)
    return model.border_discount * np.clip(x, 0.0, 1.0)


def discount_cells(cells: ArrayLike, rate: ArrayLike) -> np.ndarray:
    """Shafer's discounting of each cell (as ``ebf.discount``): m ← (1 − α) m, m(Θ) += α.

    Parameters
    ----------
    cells : array_like (..., 4)
        Cell masses.
    rate : array_like (...)
        Discount rates α in [0, 1], broadcast against ``cells[..., 0]``.

    Returns
    -------
    ndarray (..., 4)

    Raises
    ------
    EBFError
        Invalid masses (MassError), rates outside [0, 1] or NaN (LikelihoodError), or shapes that
        do not broadcast (ShapeError).
    """
    cells = check_cells(as_finite_array(cells, "cells"))
    rate = _unit(rate, "discount rates")
    _broadcast("discount_cells", cells[..., 0], rate)
    rate = rate[..., None]
    out = cells * (1 - rate)
    out[..., THETA] += rate[..., 0]
    return out
