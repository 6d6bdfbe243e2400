"""Evidential occupancy grid maps (thesis Sect. 4.3.2, Eq. 4.19–4.23; rules of Sect. 4.5).

Every cell of a map is a mass function on the binary frame Θ_Y = {o, ¬o} (Eq. 4.3). A map is a
float array whose last axis holds the four masses in the order of the subsets' bitmasks on
``FRAME = Frame(["o", "¬o"])``::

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
(``tests/test_gridmap.py``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import DogmaticError, EBFError, MassError, TotalConflictError
from ..frame import Frame
from ..mass import MassFunction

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

_SUM_TOL = 1e-9


@dataclass(frozen=True)
class GridSpec:
    """Geometry of a grid: ``shape = (H, W)`` cells of side ``resolution`` metres.

    Cell (r, c) covers x ∈ [x₀ + c·res, x₀ + (c+1)·res), y ∈ [y₀ + r·res, y₀ + (r+1)·res), with
    ``origin = (x₀, y₀)``; rows run along y, so images are drawn with ``origin="lower"``.
    """

    shape: tuple[int, int]
    resolution: float
    origin: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self):
        if len(self.shape) != 2 or min(self.shape) < 1:
            raise EBFError(f"a grid needs a shape (H, W) with H, W >= 1, got {self.shape!r}")
        if not self.resolution > 0:
            raise EBFError(f"the cell size must be positive, got {self.resolution!r}")

    @property
    def n_cells(self) -> int:
        return int(self.shape[0] * self.shape[1])

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """(x_min, x_max, y_min, y_max) for ``imshow(..., extent=...)``."""
        x0, y0 = self.origin
        return (x0, x0 + self.shape[1] * self.resolution, y0, y0 + self.shape[0] * self.resolution)

    def cell_of(self, xy) -> tuple[np.ndarray, np.ndarray]:
        """Row and column indices of the cells containing the points ``xy[..., :2]`` (may be outside)."""
        xy = np.asarray(xy, dtype=float)
        col = np.floor((xy[..., 0] - self.origin[0]) / self.resolution).astype(np.int64)
        row = np.floor((xy[..., 1] - self.origin[1]) / self.resolution).astype(np.int64)
        return row, col

    def centers(self) -> tuple[np.ndarray, np.ndarray]:
        """x and y coordinates of all cell centres, each of shape (H, W)."""
        H, W = self.shape
        x = self.origin[0] + (np.arange(W) + 0.5) * self.resolution
        y = self.origin[1] + (np.arange(H) + 0.5) * self.resolution
        return np.meshgrid(x, y)


# -- construction and checks -----------------------------------------------------------------

def vacuous_map(shape) -> np.ndarray:
    """The vacuous prior m(Y_i = Θ_Y) = 1 for every cell (Eq. 4.23), as an array of shape (*shape, 4)."""
    shape = (shape,) if np.isscalar(shape) else tuple(shape)
    out = np.zeros(shape + (4,))
    out[..., THETA] = 1.0
    return out


def bayesian_prior_map(shape, p_occupied: float = 0.5) -> np.ndarray:
    """A Bayesian map with P(o) = ``p_occupied`` in every cell; the pignistic image of (4.23) for 0.5.

    This is the prior that Bayesian updating starts from (Sect. 4.5): the vacuous prior transformed
    pignistically.
    """
    if not 0 <= p_occupied <= 1:
        raise MassError(f"p_occupied must lie in [0, 1], got {p_occupied!r}")
    shape = (shape,) if np.isscalar(shape) else tuple(shape)
    out = np.zeros(shape + (4,))
    out[..., OCC] = p_occupied
    out[..., FREE] = 1 - p_occupied
    return out


def check_cells(m, name: str = "cells") -> np.ndarray:
    """Validate an array of cell masses (..., 4): finite, non-negative, summing to 1; returns float64."""
    arr = np.asarray(m, dtype=float)
    if arr.ndim < 1 or arr.shape[-1] != 4:
        raise MassError(f"{name} must have a last axis of length 4 (m(∅), m(o), m(¬o), m(Θ)), got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise MassError(f"{name} contain NaN or inf masses")
    if np.any(arr < 0):
        raise MassError(f"{name} contain negative masses (smallest {arr.min():.3g})")
    dev = np.abs(arr.sum(axis=-1) - 1)
    if dev.size and dev.max() > _SUM_TOL:
        raise MassError(f"the masses of {name} must sum to 1 per cell; the worst cell is off by {dev.max():.3g}")
    return arr


def cell_to_mass_function(cell) -> MassFunction:
    """One cell (a length-4 vector) as an :class:`ebf.MassFunction` on :data:`FRAME`."""
    cell = check_cells(np.asarray(cell, dtype=float).reshape(4), "the cell")
    return MassFunction.from_dense(FRAME, cell)


def cell_from_mass_function(m: MassFunction) -> np.ndarray:
    """The length-4 vector (m(∅), m(o), m(¬o), m(Θ)) of a mass function on :data:`FRAME`."""
    if m.frame != FRAME:
        raise EBFError(f"a grid cell lives on {FRAME!r}, got a mass function on {m.frame!r}")
    return np.asarray(m.to_float().to_dense(), dtype=float)


def _split(m):
    m = np.asarray(m, dtype=float)
    if m.shape[-1] != 4:
        raise MassError(f"cell masses need a last axis of length 4, got shape {m.shape}")
    return m[..., EMPTY], m[..., OCC], m[..., FREE], m[..., THETA]


def _stack(e, o, f, t) -> np.ndarray:
    return np.stack(np.broadcast_arrays(e, o, f, t), axis=-1)


# -- the rules ---------------------------------------------------------------------------------
#
# Each rule has a kernel on the four channels (e, o, f, t) of its cells (arrays of any shape, or
# scalars) that returns the four channels of the result; the public functions split (..., 4)
# arrays into channels and stack the result. The SLAM filter calls the kernels directly (through
# :func:`combine_channels`) to avoid building and splitting (..., 4) arrays on its hot path.

def _conjunctive(c1, c2):
    e1, o1, f1, t1 = c1
    e2, o2, f2, t2 = c2
    o = o1 * (o2 + t2) + t1 * o2
    f = f1 * (f2 + t2) + t1 * f2
    t = t1 * t2
    e = e1 + e2 * (1 - e1) + o1 * f2 + f1 * o2
    return e, o, f, t


def conjunctive_cells(m1, m2) -> np.ndarray:
    """Smets' conjunctive rule cell by cell (Eq. 2.39–2.40, map update 4.19/4.22), unnormalized.

    m(o) = m₁(o) q₂(o) + m₁(Θ) m₂(o), m(¬o) likewise, m(Θ) = m₁(Θ) m₂(Θ), and m(∅) the rest
    (computed as a sum of non-negative terms, so it is never negative by rounding).
    """
    return _stack(*_conjunctive(_split(m1), _split(m2)))


def normalize_channels(c, on_total_conflict: str):
    e, o, f, t = c
    # 1 − m(∅) as the sum of the other masses: the same for valid cells, but accurate when m(∅) is
    # within rounding of 1 (a conjunctive map after many conflicting readings), and it keeps the
    # result summing to 1 — dividing by 1 − m(∅) would amplify any rounding in the inputs' sum by
    # 1/(1 − m(∅)) at every application of Dempster's rule
    k = np.asarray(o + f + t, dtype=float)
    total = ~(k > 1e-300)
    if np.any(total):
        if on_total_conflict == "raise":
            raise TotalConflictError(
                f"{int(total.sum())} cell(s) are in total conflict (m(∅) = 1), where a normalized mass "
                "function is undefined; use the conjunctive rule, or on_total_conflict='vacuous'"
            )
        if on_total_conflict != "vacuous":
            raise EBFError(f"on_total_conflict must be 'raise' or 'vacuous', got {on_total_conflict!r}")
        with np.errstate(divide="ignore", invalid="ignore"):
            inv = np.where(total, 0.0, 1.0 / np.where(total, 1.0, k))
        o, f, t = o * inv, f * inv, t * inv
        t = np.where(total, 1.0, t)
    else:
        inv = 1.0 / k
        o, f, t = o * inv, f * inv, t * inv
    return np.zeros_like(o), o, f, t


def _normalize(e, o, f, t, on_total_conflict: str):
    return _stack(*normalize_channels((e, o, f, t), on_total_conflict))


def normalized_cells(m, on_total_conflict: str = "vacuous") -> np.ndarray:
    """The normalized map m'(A) = m(A)/(1 − m(∅)) cell by cell (Eq. 2.4), with 1 − m(∅) taken as
    m(o) + m(¬o) + m(Θ).

    Localization uses only this view of a map (Sect. 4.4.2), so that maps with more conflict are
    not penalised. A cell in total conflict (m(∅) = 1, which the conjunctive rule can reach by
    rounding after very many contradicting measurements) has no normalized form; by default it
    is treated as vacuous (it carries no usable information), or ``on_total_conflict="raise"``.
    """
    return _normalize(*_split(m), on_total_conflict)


def _dempster(c1, c2, on_total_conflict: str = "raise"):
    return normalize_channels(_conjunctive(c1, c2), on_total_conflict)


def dempster_cells(m1, m2, on_total_conflict: str = "raise") -> np.ndarray:
    """Dempster's rule ⊕ cell by cell (Eq. 2.30–2.32): the conjunctive result, normalized.

    Raises :class:`TotalConflictError` where a cell's inputs are flatly contradictory (unless
    ``on_total_conflict="vacuous"``).
    """
    return _stack(*_dempster(_split(m1), _split(m2), on_total_conflict))


def _yager(c1, c2):
    e, o, f, t = _conjunctive(c1, c2)
    return np.zeros_like(e), o, f, t + e


def yager_cells(m1, m2) -> np.ndarray:
    """Yager's rule cell by cell (Eq. 2.43): the conjunctive conflict m(∅) goes to Θ."""
    return _stack(*_yager(_split(m1), _split(m2)))


def dubois_prade_cells(m1, m2) -> np.ndarray:
    """Dubois and Prade's rule cell by cell (Eq. 2.44); on Θ_Y = {o, ¬o} it is Yager's rule.

    The rule is defined for normalized inputs (as in :func:`ebf.dubois_prade`): the only
    conflicting pair, ({o}, {¬o}), gives its mass to {o} ∪ {¬o} = Θ, exactly what Yager's rule does.
    """
    e1, e2 = np.asarray(m1, float)[..., EMPTY], np.asarray(m2, float)[..., EMPTY]
    if np.any(e1 > 0) or np.any(e2 > 0):
        raise MassError("Dubois and Prade's rule (Eq. 2.44) is defined for normalized cells; normalize them first "
                        "(normalized_cells) or use yager_cells")
    return yager_cells(m1, m2)


def _weights(e, o, f, t, name):
    if np.any(~(t > 0)):
        raise DogmaticError(
            f"the cautious rule needs non-dogmatic cells (m(Θ) > 0), but {name} has {int(np.sum(~(t > 0)))} "
            "dogmatic cell(s); discount them first (the sonar inverse model keeps m(Θ) >= ε_r > 0)"
        )
    qo, qf = o + t, f + t
    return qo * qf / t, t / qo, t / qf  # w(∅), w(o), w(¬o); t/qo <= 1 exactly in floating point


def _cautious(c1, c2):
    a1, b1, c1_ = _weights(*c1, "the first map")
    a2, b2, c2_ = _weights(*c2, "the second map")
    we, wo, wf = np.minimum(a1, a2), np.minimum(b1, b2), np.minimum(c1_, c2_)
    t = we * wo * wf
    o = we * wf * (1 - wo)
    f = we * wo * (1 - wf)
    e = np.clip(1 - (o + f + t), 0.0, None)
    # rounding may leave o + f + t a hair above 1 when there is no conflict; renormalize that
    s = o + f + t + e
    return e / s, o / s, f / s, t / s


def cautious_cells(m1, m2) -> np.ndarray:
    """Denœux's cautious rule cell by cell (Eq. 2.45–2.47), closed form on the binary frame.

    With W(A) = min(w₁(A), w₂(A)) for A ∈ {∅, {o}, {¬o}}: m(Θ) = W(∅)W(o)W(¬o),
    m(o) = W(∅)W(¬o)(1 − W(o)), m(¬o) = W(∅)W(o)(1 − W(¬o)), m(∅) = 1 − the others.
    Inputs must be non-dogmatic (m(Θ) > 0, :class:`DogmaticError` otherwise); they may carry
    conflict (m(∅) > 0), like the maps the rule itself produces.
    """
    return _stack(*_cautious(_split(m1), _split(m2)))


def _pignistic(c, on_total_conflict: str = "vacuous"):
    _, o, f, t = normalize_channels(c, on_total_conflict)
    p = o + 0.5 * t
    z = np.zeros_like(p)
    return z, p, 1 - p, z


def pignistic_occupancy(m, on_total_conflict: str = "vacuous") -> np.ndarray:
    """BetP(o) = (m(o) + m(Θ)/2) / (1 − m(∅)) per cell (Eq. 2.83); shape ``m.shape[:-1]``.

    A cell in total conflict gets 0.5 (it is treated as vacuous, see :func:`normalized_cells`).
    """
    return _pignistic(_split(m), on_total_conflict)[1]


def pignistic_cells(m, on_total_conflict: str = "vacuous") -> np.ndarray:
    """The Bayesian cells (0, BetP(o), BetP(¬o), 0) of Eq. (2.83), shape (..., 4)."""
    return _stack(*_pignistic(_split(m), on_total_conflict))


def _bayesian(c1, c2):
    return _dempster(_pignistic(c1), _pignistic(c2))


def bayesian_cells(m1, m2) -> np.ndarray:
    """Bayesian updating (Sect. 4.5): pignistic transforms of both cells, then Dempster's rule.

    For P₁(o) = p₁, P₂(o) = p₂ the result is p₁p₂ / (p₁p₂ + (1−p₁)(1−p₂)), the classical occupancy
    grid update (a sum of log-odds). Raises :class:`TotalConflictError` if p₁ = 1 and p₂ = 0 (or
    vice versa) in some cell.
    """
    return _stack(*_bayesian(_split(m1), _split(m2)))


def plausibility_cells(m) -> tuple[np.ndarray, np.ndarray]:
    """pl(o) = m(o) + m(Θ) and pl(¬o) = m(¬o) + m(Θ) per cell (Eq. 2.14)."""
    _, o, f, t = _split(m)
    return o + t, f + t


_KERNELS = {
    "conjunctive": _conjunctive,
    "dempster": _dempster,
    "yager": _yager,
    "dubois_prade": _yager,  # identical on the binary frame (tested); maps here stay normalized
    "cautious": _cautious,
    "bayesian": _bayesian,
}


def combine_channels(c1, c2, rule: str = "conjunctive"):
    """:func:`combine_cells` on cells given as channel tuples (m(∅), m(o), m(¬o), m(Θ)) of arrays.

    Returns the four channels of the result (for the SLAM filter's hot path; same formulas).
    """
    try:
        fn = _KERNELS[rule]
    except (KeyError, TypeError):
        raise EBFError(f"unknown combination rule {rule!r}; choose one of {', '.join(RULES)}") from None
    return fn(tuple(c1), tuple(c2))


def combine_cells(m1, m2, rule: str = "conjunctive") -> np.ndarray:
    """Update a map (or any cells) with new evidence by the named rule, Eq. (4.19)/(4.22).

    ``rule`` is one of :data:`RULES`. ``"dubois_prade"`` is computed as Yager's rule, which it
    equals on Θ_Y for the normalized maps it produces.
    """
    return _stack(*combine_channels(_split(m1), _split(m2), rule))


def map_to_rgb(m) -> np.ndarray:
    """An RGB image of a map as in Fig. 4.12: red = m({o}), green = m({¬o}), blue = m(Θ).

    Conflict m(∅) adds to no channel, so a fully conflicting cell is black; shape (..., 3) in [0, 1].
    """
    _, o, f, t = _split(m)
    return np.clip(np.stack([o, f, t], axis=-1), 0.0, 1.0)
