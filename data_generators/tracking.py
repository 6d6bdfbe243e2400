"""Bearings-only tracking on a grid (thesis Sect. 3.6, Eq. 3.47–3.53), and the filters run on it.

State x = (d, y, x): a destination d ∈ {n, w, s, e} and a cell of an H × W grid (100 × 100 in the
thesis, 40 000 states). Arrays over the state have shape (4, H, W), indexed ``[d, y, x]``; y grows
southwards, so "north" is y − 1 as in Eq. (3.47). A set of states is a boolean (4, H, W) array and a
sample set of K sets a (K, 4, H, W) array.

* Motion area A(x) (Eq. 3.47): the three cells one step towards the destination.
* The object pauses (R = 1) with the true, unknown probability π_R; otherwise it moves to a cell of
  A(x) drawn uniformly. A move that would leave the grid leaves the state unchanged.
* Evidential transition (Eq. 3.50–3.51): vacuous on R, so m[x](·) is categorical on
  (A(x) × {d}) ∪ {x} — the sample's dilation by A on each destination layer
  (:func:`evidential_transition`, the set-valued fast path of :func:`ebf.filtering.epf_predict`).
* Probabilistic transition (Eq. 3.48–3.49): uniform on R and on A: stay with 1/2, each cell of A with
  1/6 (:func:`bayes_transition` for the exact grid filter, :func:`bayes_sampler` for particles).
* Bearing sensor at a fixed position (the grid centre, between cells), z = atan2(y − s_y, x − s_x)
  + noise with σ = 0.15 (Eq. 3.53); both filters use the consonant plausibility of Aregui & Denœux
  (Eq. 3.52), whose pignistic transformation is the Gaussian N(μ, σ²) the measurements are drawn from.

Run ``python -m data_generators.tracking --out run.npz --seed 1 --pi-r 0.1`` to write one run (true
states, bearings, likelihood maps and parameters) for other implementations.
"""

from __future__ import annotations

import argparse
import os
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike
from scipy.special import log_ndtr

import ebf
from ebf.validation import as_finite_array, check_count, check_option, check_real

__all__ = [
    "DESTINATIONS", "SIGMA", "GRID", "TrackingRun", "motion_offsets", "evidential_transition",
    "evidential_focal_set_transition", "bayes_transition", "bayes_sampler", "bearing",
    "bearing_plausibility", "likelihood_map", "simulate", "load", "save", "expected_distance",
    "track_epf", "track_bayes_grid", "track_bpf", "mean_errors", "main",
]

DESTINATIONS = ("n", "w", "s", "e")
SIGMA = 0.15
GRID = 100

#: (dy, dx) of the three cells of A(x) for each destination (Eq. 3.47)
_OFFSETS = {
    "n": ((-1, -1), (-1, 0), (-1, 1)),
    "s": ((1, -1), (1, 0), (1, 1)),
    "w": ((-1, -1), (0, -1), (1, -1)),
    "e": ((-1, 1), (0, 1), (1, 1)),
}


def motion_offsets(destination: str) -> tuple[tuple[int, int], ...]:
    """The (dy, dx) offsets of A(x) for a destination (Eq. 3.47).

    Parameters
    ----------
    destination : {"n", "w", "s", "e"}
        The destination.

    Returns
    -------
    tuple of (int, int)
        The three (dy, dx) offsets; y grows southwards.

    Raises
    ------
    OptionError
        An unknown destination.

    Examples
    --------
    >>> motion_offsets("e")
    ((-1, 1), (0, 1), (1, 1))
    """
    check_option(destination, DESTINATIONS, "destination")
    return _OFFSETS[destination]


def _shift(a: np.ndarray, dy: int, dx: int) -> np.ndarray:
    """out[..., y, x] = a[..., y − dy, x − dx] (zero where that is outside the grid): move mass by (dy, dx)."""
    out = np.zeros_like(a)
    H, W = a.shape[-2:]
    ys, yd = (slice(0, H - dy), slice(dy, H)) if dy >= 0 else (slice(-dy, H), slice(0, H + dy))
    xs, xd = (slice(0, W - dx), slice(dx, W)) if dx >= 0 else (slice(-dx, W), slice(0, W + dx))
    out[..., yd, xd] = a[..., ys, xs]
    return out


MAX_CELLS = 10**7  # the largest grid (H·W) and number of steps accepted


def _side(v: object, name: str) -> int:
    v = check_count(v, name, minimum=1)
    if v > MAX_CELLS:
        raise ebf.FrameTooLargeError(f"{name} = {v} is larger than this generator supports")
    return v


def _check_state(a: np.ndarray, what: str) -> None:
    if a.ndim < 3 or a.shape[-3] != 4 or 0 in a.shape[-2:]:
        raise ebf.ShapeError(f"{what} must have shape (..., 4, H, W) (destination, y, x) with H, W >= 1, got {a.shape}")


def evidential_transition(samples: np.ndarray) -> np.ndarray:
    """Set-valued evidential transition (Eq. 3.50–3.51): X ↦ ∪_{x∈X} (A(x) × {x_d}) ∪ {x}.

    Cells of A outside the grid are dropped (the object stays, and x itself is in the focal set
    anyway). Vacuous on R: staying and moving are both possible, with no commitment to either.

    Parameters
    ----------
    samples : bool array (..., 4, H, W)
        Sets of states (e.g. K samples).

    Returns
    -------
    numpy.ndarray
        The image sets, same shape.

    Raises
    ------
    SubsetError
        ``samples`` not boolean.
    ShapeError
        Not of shape (..., 4, H, W).

    Examples
    --------
    >>> X = np.zeros((4, 1, 3), dtype=bool); X[3, 0, 0] = True  # heading east at x = 0
    >>> evidential_transition(X)[3].astype(int).tolist()
    [[1, 1, 0]]
    """
    X = np.asarray(samples)
    if X.dtype != bool:
        raise ebf.SubsetError(f"samples must be a boolean array (sets of states), got dtype {X.dtype}")
    _check_state(X, "samples")
    out = X.copy()
    H, W = X.shape[-2:]
    for d, name in enumerate(DESTINATIONS):
        for dy, dx in _OFFSETS[name]:  # out[y + dy, x + dx] |= X[y, x] where both are on the grid
            dst = out[..., d, max(dy, 0):H + min(dy, 0), max(dx, 0):W + min(dx, 0)]
            dst |= X[..., d, max(-dy, 0):H + min(-dy, 0), max(-dx, 0):W + min(-dx, 0)]
    return out


def evidential_focal_set_transition(H: int, W: int) -> ebf.filtering.FocalSetTransition:
    """The same model through the general interface: one categorical focal set per state (small grids; tests).

    Parameters
    ----------
    H, W : int
        Grid size (≥ 1); the pool is dense (4HW)², so keep it small.

    Returns
    -------
    FocalSetTransition
        m[x] with mass 1 on (A(x) × {x_d}) ∪ {x} (Eq. 3.51) for every state x.

    Raises
    ------
    EBFError
        H or W not a positive integer, or 4HW > 4096 (the dense pool would be too large).
    """
    H, W = _side(H, "H"), _side(W, "W")
    N = 4 * H * W
    if N > 4096:
        raise ebf.FrameTooLargeError(f"a focal-set transition on {N} states needs a dense {N}×{N} pool; use "
                                     "evidential_transition (the set-valued fast path) for grids this large")
    eye = np.eye(N, dtype=bool).reshape(N, 4, H, W)
    pool = evidential_transition(eye).reshape(N, N)
    return ebf.filtering.FocalSetTransition(pool, np.arange(N)[:, None], np.ones((N, 1)))


def bayes_transition(p: np.ndarray) -> np.ndarray:
    """Probabilistic prediction with Eq. (3.48)–(3.49): stay 1/2, each cell of A(x) 1/6.

    Probability that would leave the grid stays where it is, so the total is preserved.

    Parameters
    ----------
    p : float array (..., 4, H, W)
        Finite probabilities (or any non-negative masses) over the states.

    Returns
    -------
    numpy.ndarray
        The predicted array, same shape and total.

    Raises
    ------
    ShapeError
        Wrong shape, or NaN/inf/non-real entries.

    Examples
    --------
    >>> p = np.zeros((4, 1, 2)); p[3, 0, 0] = 1.0  # heading east at x = 0
    >>> bayes_transition(p)[3].tolist()  # stay 1/2 + the two moves off the grid; move east 1/6
    [[0.8333333333333333, 0.16666666666666666]]
    """
    p = as_finite_array(p, "p")
    _check_state(p, "p")
    out = 0.5 * p
    for d, name in enumerate(DESTINATIONS):
        layer = p[..., d, :, :] / 6.0
        for dy, dx in _OFFSETS[name]:
            moved = _shift(layer, dy, dx)
            out[..., d, :, :] += moved
            # what did not arrive anywhere stays: layer − (mass that left and landed) = boundary loss
            out[..., d, :, :] += layer - _shift(moved, -dy, -dx)
    return out


def _move(d, y, x, pause_prob: float, H: int, W: int, rng: np.random.Generator):
    n = np.size(d)
    offs = np.array([_OFFSETS[name] for name in DESTINATIONS])  # (4, 3, 2)
    pick = rng.integers(3, size=n)
    dy, dx = offs[d, pick, 0], offs[d, pick, 1]
    move = rng.random(n) >= pause_prob
    ny, nx = y + dy * move, x + dx * move
    inside = (ny >= 0) & (ny < H) & (nx >= 0) & (nx < W)
    return np.where(inside, ny, y), np.where(inside, nx, x)


def bayes_sampler(H: int = GRID, W: int = GRID, pause_prob: float = 0.5
                  ) -> Callable[[np.ndarray, np.random.Generator], np.ndarray]:
    """Particle sampler for Eq. (3.48)–(3.49) on flat state indices (for :func:`ebf.filtering.bpf_predict`).

    Parameters
    ----------
    H, W : int
        Grid size (≥ 1).
    pause_prob : float
        Probability of staying, in [0, 1] (the Bayesian model's 1/2).

    Returns
    -------
    callable
        ``sample(particles, rng) -> particles`` on flat indices into (4, H, W).

    Raises
    ------
    EBFError
        Invalid H, W or pause_prob (and, when called, particles outside the grid or no Generator).
    """
    H, W = _side(H, "H"), _side(W, "W")
    pause_prob = check_real(pause_prob, "pause_prob", low=0.0, high=1.0)

    def sample(particles: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        ebf.check_rng(rng)
        particles = ebf.validation.check_index(particles, 4 * H * W, "particles (flat state indices)")
        d, y, x = np.unravel_index(particles, (4, H, W))
        ny, nx = _move(d, y, x, pause_prob, H, W, rng)
        return np.ravel_multi_index((d, ny, nx), (4, H, W))
    return sample


def _sensor(sensor: ArrayLike) -> tuple[float, float]:
    s = as_finite_array(sensor, "sensor (s_y, s_x)", shape=(2,))
    return (float(s[0]), float(s[1]))


def bearing(y: ArrayLike, x: ArrayLike, sensor: ArrayLike) -> np.ndarray:
    """μ = atan2(y − s_y, x − s_x) (Eq. 3.53), the angle of a position seen from the sensor (s_y, s_x).

    Parameters
    ----------
    y, x : array_like
        Finite positions (broadcastable).
    sensor : (2,) array_like
        (s_y, s_x).

    Returns
    -------
    numpy.ndarray
        Angles in (−π, π].

    Raises
    ------
    ShapeError
        Non-finite or non-real positions, or a sensor that is not two finite numbers.

    Examples
    --------
    >>> float(bearing(0.0, 1.0, (0.0, 0.0)))
    0.0
    """
    s = _sensor(sensor)
    return np.arctan2(as_finite_array(y, "y") - s[0], as_finite_array(x, "x") - s[1])


def bearing_plausibility(z: ArrayLike, mu: ArrayLike, sigma: float = SIGMA) -> np.ndarray:
    """pl[x](z; μ, σ) of Eq. (3.52) (Aregui & Denœux 2008), the angle difference wrapped to (−π, π].

    With s = |z − μ|/σ: pl = 2 s φ(s) + 2 Φ(−s) (φ, Φ the standard normal pdf and cdf), computed in
    log space (log-sum-exp of log(2sφ(s)) and log(2Φ(−s))), so values far in the tail are exact
    rather than 0. pl = 1 at z = μ.

    Parameters
    ----------
    z : array_like
        Measured bearings (radians, finite).
    mu : array_like
        Expected bearings μ (broadcastable with z).
    sigma : float
        Noise σ > 0.

    Returns
    -------
    numpy.ndarray
        Plausibilities in [0, 1].

    Raises
    ------
    ShapeError
        NaN/inf or non-real angles.
    EBFError
        σ not a positive finite number.

    Examples
    --------
    >>> float(bearing_plausibility(0.3, 0.3))
    1.0
    """
    sigma = check_real(sigma, "sigma", low=0.0, low_open=True)
    diff = np.angle(np.exp(1j * (as_finite_array(z, "z (bearings)") - as_finite_array(mu, "mu (expected bearings)"))))
    s = np.abs(diff) / sigma
    with np.errstate(divide="ignore"):
        log_a = np.log(2 * s) - 0.5 * s**2 - 0.5 * np.log(2 * np.pi)
    log_b = np.log(2.0) + log_ndtr(-s)
    return np.minimum(np.exp(np.logaddexp(log_a, log_b)), 1.0)


def likelihood_map(z: float, H: int = GRID, W: int = GRID, sensor: ArrayLike | None = None,
                   sigma: float = SIGMA) -> np.ndarray:
    """l(x) = pl[x](z) for every state, shape (4, H, W) (the bearing does not depend on d; Eq. 3.52–3.53).

    Parameters
    ----------
    z : float
        The measured bearing.
    H, W : int
        Grid size (≥ 1).
    sensor : (2,) array_like, optional
        (s_y, s_x); default the grid centre.
    sigma : float
        Noise σ > 0.

    Returns
    -------
    numpy.ndarray
        A read-only (4, H, W) view of likelihoods in [0, 1].

    Raises
    ------
    EBFError
        Invalid z, grid size, sensor or σ.
    """
    z = check_real(z, "z (the bearing)")
    H, W = _side(H, "H"), _side(W, "W")
    if H * W > MAX_CELLS:
        raise ebf.FrameTooLargeError(f"a {H}×{W} grid is larger than this generator supports")
    sensor = _default_sensor(H, W) if sensor is None else _sensor(sensor)
    yy, xx = np.mgrid[0:H, 0:W]
    pos = bearing_plausibility(z, bearing(yy, xx, sensor), sigma)
    return np.broadcast_to(pos, (4, H, W))


def _default_sensor(H: int, W: int) -> tuple[float, float]:
    return ((H - 1) / 2, (W - 1) / 2)  # the grid centre, between cells, so μ is defined everywhere


@dataclass
class TrackingRun:
    """One simulated run: true states (T+1, 3) as (d, y, x) and bearings z_1..z_T.

    Parameters
    ----------
    states : int array (T+1, 3)
        (destination index, y, x) of x_0 … x_T.
    bearings : float array (T,)
        z_1 … z_T.
    pi_r : float
        The true pause probability π_R.
    sensor : tuple
        (s_y, s_x).
    sigma : float
        Bearing noise σ.
    shape : tuple
        (4, H, W).
    seed : int, optional
        The seed it was drawn with, if known.
    """
    states: np.ndarray
    bearings: np.ndarray
    pi_r: float
    sensor: tuple
    sigma: float = SIGMA
    shape: tuple = (4, GRID, GRID)
    seed: int | None = None
    _liks: list = field(default_factory=list, repr=False)

    @property
    def steps(self) -> int:
        """T, the number of bearings."""
        return len(self.bearings)

    def likelihood(self, t: int) -> np.ndarray:
        """Likelihood map (4, H, W) of bearing z_{t+1} (t = 0 … T−1)."""
        t = check_count(t, "t (a step index)")
        if t >= self.steps:
            raise ebf.SubsetError(f"t must be a step index in [0, {self.steps}), got {t}")
        if not self._liks:
            _, H, W = self.shape
            self._liks.extend(likelihood_map(z, H, W, self.sensor, self.sigma) for z in self.bearings)
        return self._liks[t]

    @property
    def positions(self) -> np.ndarray:
        """True (y, x) positions, shape (T+1, 2)."""
        return self.states[:, 1:]


def simulate(rng: np.random.Generator, steps: int = 100, pi_r: float = 0.1, start: Sequence[int] = (48, 5),
             destination: str = "e", H: int = GRID, W: int = GRID, sensor: ArrayLike | None = None,
             sigma: float = SIGMA) -> TrackingRun:
    """Draw a trajectory from the true motion model (pause with ``pi_r``, else uniform on A) and its bearings.

    Observations z_1..z_T are taken after each transition, z_t ~ N(μ(x_t), σ²) (the pignistic
    transformation of Eq. 3.52).

    Parameters
    ----------
    rng : numpy.random.Generator
        The source of randomness.
    steps : int
        T ≥ 0.
    pi_r : float
        The true pause probability π_R in [0, 1].
    start : (int, int)
        The (y, x) cell of x_0, on the grid.
    destination : {"n", "w", "s", "e"}
        The (fixed) destination.
    H, W : int
        Grid size (≥ 1).
    sensor : (2,) array_like, optional
        (s_y, s_x); default the grid centre (between cells).
    sigma : float
        Bearing noise σ > 0.

    Returns
    -------
    TrackingRun

    Raises
    ------
    EBFError
        Invalid counts, π_R, σ or sensor; a start off the grid (SubsetError); an unknown
        destination (OptionError); no Generator (RandomStateError).

    Examples
    --------
    >>> run = simulate(np.random.default_rng(0), steps=3, H=10, W=10, start=(5, 0))
    >>> run.states.shape, run.bearings.shape
    ((4, 3), (3,))
    """
    ebf.check_rng(rng)
    steps = check_count(steps, "steps")
    if steps > MAX_CELLS:
        raise ebf.ShapeError(f"steps = {steps} is more than {MAX_CELLS}")
    pi_r = check_real(pi_r, "pi_r (a probability)", low=0.0, high=1.0)
    sigma = check_real(sigma, "sigma", low=0.0, low_open=True)
    check_option(destination, DESTINATIONS, "destination")
    H, W = _side(H, "H"), _side(W, "W")
    if H * W > MAX_CELLS:
        raise ebf.FrameTooLargeError(f"a {H}×{W} grid is larger than this generator supports")
    st = np.asarray(start)
    if st.shape != (2,) or st.dtype == bool or st.dtype.kind not in "iu":
        raise ebf.SubsetError(f"start must be a (y, x) pair of integer cells, got {start!r}")
    ebf.validation.check_index(st[0], H, "start y")
    ebf.validation.check_index(st[1], W, "start x")
    start = (int(st[0]), int(st[1]))
    d = DESTINATIONS.index(destination)
    sensor = _default_sensor(H, W) if sensor is None else _sensor(sensor)
    states = np.empty((steps + 1, 3), dtype=np.int64)
    states[0] = (d, *start)
    for t in range(1, steps + 1):
        y, x = _move(np.array([d]), states[t - 1, 1:2], states[t - 1, 2:3], pi_r, H, W, rng)
        states[t] = (d, y[0], x[0])
    mu = bearing(states[1:, 1], states[1:, 2], sensor)
    z = np.angle(np.exp(1j * (mu + sigma * rng.standard_normal(steps))))
    return TrackingRun(states, z, pi_r, sensor, sigma, (4, H, W))


def save(run: TrackingRun, path: str) -> None:
    """Write a run to ``.npz``: states, bearings, the likelihood maps per position (T, H, W) and parameters.

    Parameters
    ----------
    run : TrackingRun
        The run.
    path : str
        Output file (``.npz``).

    Raises
    ------
    EBFError
        ``run`` not a TrackingRun.
    """
    if not isinstance(run, TrackingRun):
        raise ebf.EBFError(f"run must be a TrackingRun, got {type(run).__name__}")
    _check_path(path)
    liks = np.stack([run.likelihood(t)[0] for t in range(run.steps)])
    np.savez_compressed(path, states=run.states, bearings=run.bearings, likelihoods=liks, pi_r=run.pi_r,
                        sensor=np.asarray(run.sensor), sigma=run.sigma, shape=np.asarray(run.shape),
                        destinations=np.asarray(DESTINATIONS), seed=-1 if run.seed is None else run.seed)


def _check_path(path: object) -> None:
    if not isinstance(path, (str, os.PathLike)):
        raise ebf.EBFError(f"path must be a file name (str or os.PathLike), got {type(path).__name__}")


def load(path: str) -> TrackingRun:
    """Read a run written by :func:`save` (or the CLI).

    Parameters
    ----------
    path : str
        A ``.npz`` file written by :func:`save`.

    Returns
    -------
    TrackingRun

    Raises
    ------
    EBFError
        The file lacks the fields :func:`save` writes.
    OSError
        The file cannot be read.
    """
    _check_path(path)
    with np.load(path) as f:
        missing = [k for k in ("states", "bearings", "pi_r", "sensor", "sigma", "shape", "seed") if k not in f.files]
        if missing:
            raise ebf.EBFError(f"{path} is not a tracking run written by data_generators.tracking.save: no {missing}")
        seed = int(f["seed"])
        return TrackingRun(f["states"], f["bearings"], float(f["pi_r"]), tuple(f["sensor"].tolist()), float(f["sigma"]),
                           tuple(int(v) for v in f["shape"]), None if seed < 0 else seed)


# -------------------------------------------------------------------------------------------------
# the filters on this problem (thin loops over ebf calls) and the error measure of Fig. 3.11
# -------------------------------------------------------------------------------------------------

def expected_distance(position_probabilities: ArrayLike, true_position: ArrayLike) -> float:
    """E‖T_t − X_t‖ = Σ_cells P(cell) ‖cell − T_t‖, the tracking error of Fig. 3.11 (P over (H, W)).

    Parameters
    ----------
    position_probabilities : float array (H, W)
        Non-negative weights of the cells (normalized here), with a positive sum.
    true_position : (2,) array_like
        The true (y, x).

    Returns
    -------
    float
        The expected distance in cells.

    Raises
    ------
    ShapeError
        Not a 2-d finite array, or a position that is not two finite numbers.
    MassError
        Negative weights or a zero sum.

    Examples
    --------
    >>> expected_distance(np.array([[0.5, 0.5]]), (0, 0))
    0.5
    """
    P = as_finite_array(position_probabilities, "position_probabilities", ndim=2)
    T = as_finite_array(true_position, "true_position (y, x)", shape=(2,))
    if (P < 0).any():
        raise ebf.MassError("position probabilities must be non-negative")
    top = P.max(initial=0.0)
    if top <= 0:
        raise ebf.MassError("position probabilities must have a positive sum")
    P = P / top
    H, W = P.shape
    yy, xx = np.mgrid[0:H, 0:W]
    dist = np.hypot(yy - T[0], xx - T[1])
    return float((P * dist).sum() / P.sum())


def _check_run(run: TrackingRun) -> None:
    if not isinstance(run, TrackingRun):
        raise ebf.EBFError(f"run must be a TrackingRun (from simulate or load), got {type(run).__name__}")


def track_epf(run: TrackingRun, K: int, rng: np.random.Generator, *, snapshots: Iterable[int] = (),
              method: str = "multinomial", on_total_conflict: str = "vacuous",
              callback: Callable[[int, np.ndarray], None] | None = None) -> dict:
    """Evidential particle filter from the vacuous prior (K copies of Θ) on a run (Sect. 3.6).

    Per step: :func:`ebf.filtering.epf_predict` with :func:`evidential_transition`, then
    :func:`ebf.filtering.epf_correct`.

    Parameters
    ----------
    run : TrackingRun
        The data.
    K : int
        Number of samples, K ≥ 1.
    rng : numpy.random.Generator
        The filter's randomness.
    snapshots : iterable of int
        Step numbers (1..T) at which to keep the position plausibility map.
    method : {"multinomial", "systematic"}
        The resampler.
    on_total_conflict : {"raise", "vacuous"}
        As in :func:`ebf.filtering.epf_correct`.
    callback : callable, optional
        Called as ``callback(t, samples)`` after every step.

    Returns
    -------
    dict
        ``"error"``: (T,) tracking error (pignistic transformation of the marginal position belief);
        ``"destination_pl"``: (T, 4) marginal destination plausibility (Fig. 3.10);
        ``"position_pl"``: {t: (H, W) marginal position plausibility} at ``snapshots`` (Fig. 3.9);
        ``"focal_size"``: (T,) mean number of cells in a sample's position projection, and
        ``"focal_size_se"`` its standard error over the K samples (std/√K);
        ``"bel_pl_gap"``: (T,) Σ_cells pl({cell}) − bel({cell}) of the position belief — the
        ignorance left, 0 for a Bayesian belief.

    Raises
    ------
    EBFError
        Invalid run, K, options or rng.
    """
    _check_run(run)
    K = _side(K, "K (the number of samples)")
    ebf.check_rng(rng)
    snapshots = set(int(t) for t in snapshots)
    X = ebf.vacuous_samples(K, run.shape)
    errors, dest_pl, maps, sizes, gaps = [], [], {}, [], []
    for t in range(run.steps):
        X = ebf.filtering.epf_predict(X, evidential_transition)
        X = ebf.filtering.epf_correct(X, run.likelihood(t), rng, method=method, on_total_conflict=on_total_conflict)
        pos = ebf.project_samples(X, (1, 2))
        errors.append(expected_distance(ebf.sample_pignistic(pos), run.positions[t + 1]))
        dest_pl.append(ebf.marginal_plausibility(ebf.project_samples(X, 0)))
        flat = pos.reshape(K, -1)
        size = flat.sum(axis=1)
        sizes.append((float(size.mean()), float(size.std(ddof=1) / np.sqrt(K)) if K > 1 else np.inf))
        # Σ_c pl({c}) − bel({c}) over the cells: bel({c}) is the fraction of samples equal to {c}, so the
        # sum is E|X| − P(|X| = 1) ≥ 0, and 0 exactly when every focal set is a single cell (Bayesian)
        pl_cells = ebf.marginal_plausibility(pos)
        bel_cells = np.bincount(np.argmax(flat[size == 1], axis=1), minlength=flat.shape[1]) / K
        gaps.append(float((pl_cells.ravel() - bel_cells).sum()))
        if t + 1 in snapshots:
            maps[t + 1] = pl_cells
        if callback is not None:
            callback(t + 1, X)
    return {"error": np.array(errors), "destination_pl": np.array(dest_pl), "position_pl": maps,
            "focal_size": np.array([a for a, _ in sizes]), "focal_size_se": np.array([b for _, b in sizes]),
            "bel_pl_gap": np.array(gaps)}


def track_bayes_grid(run: TrackingRun) -> dict:
    """Exact Bayesian grid filter (Eq. 3.11, 3.14 with Eq. 3.48–3.49) from the uniform prior.

    Parameters
    ----------
    run : TrackingRun
        The data.

    Returns
    -------
    dict
        ``"error"``: (T,) expected distance of the position distribution to the truth;
        ``"destination_p"``: (T, 4) destination probabilities.

    Raises
    ------
    EBFError
        ``run`` not a TrackingRun.
    """
    _check_run(run)
    p = np.full(run.shape, 1.0 / np.prod(run.shape))
    errors, dest = [], []
    for t in range(run.steps):
        p = ebf.filtering.bayes_correct(ebf.filtering.bayes_predict(p, bayes_transition), run.likelihood(t))
        errors.append(expected_distance(p.sum(axis=0), run.positions[t + 1]))
        dest.append(p.sum(axis=(1, 2)))
    return {"error": np.array(errors), "destination_p": np.array(dest)}


def track_bpf(run: TrackingRun, K: int, rng: np.random.Generator, *, method: str = "multinomial") -> dict:
    """Bayesian SIR particle filter (Eq. 3.48–3.49) from K uniform particles.

    If every particle has likelihood 0 (it has lost the target) the step raises in ebf; here that
    step keeps the particles unresampled and is counted in ``lost``.

    Parameters
    ----------
    run : TrackingRun
        The data.
    K : int
        Number of particles, K ≥ 1.
    rng : numpy.random.Generator
        The filter's randomness.
    method : {"multinomial", "systematic"}
        The resampler.

    Returns
    -------
    dict
        ``"error"``: (T,) tracking error; ``"lost"``: number of steps with every likelihood 0.

    Raises
    ------
    EBFError
        Invalid run, K, method or rng.
    """
    _check_run(run)
    K = _side(K, "K (the number of particles)")
    ebf.check_rng(rng)
    check_option(method, ("multinomial", "systematic"), "method")
    _, H, W = run.shape
    N = int(np.prod(run.shape))
    x = rng.integers(N, size=K)
    sampler = bayes_sampler(H, W)
    errors, lost = [], 0
    for t in range(run.steps):
        x = ebf.filtering.bpf_predict(x, sampler, rng)
        try:
            x = ebf.filtering.bpf_correct(x, run.likelihood(t), rng, method=method)
        except ebf.TotalConflictError:
            lost += 1
        p = ebf.filtering.particle_distribution(x, N).reshape(run.shape).sum(axis=0)
        errors.append(expected_distance(p, run.positions[t + 1]))
    return {"error": np.array(errors), "lost": lost}


def mean_errors(pi_r: float, data_seed: int, filter_seed: int, K: int = 100, steps: int = 100) -> dict:
    """One repetition of Fig. 3.12: the time-averaged tracking error of the EPF and the exact BF on one run.

    Module-level (picklable) for :func:`ebf.run_repetitions`; the run's data come from
    ``default_rng(data_seed)`` and the particle filter's randomness from ``default_rng(filter_seed)``,
    so the result does not depend on which worker computes it.

    Parameters
    ----------
    pi_r : float
        The true pause probability π_R.
    data_seed, filter_seed : int
        Seeds of the simulated run and of the EPF.
    K : int
        EPF samples.
    steps : int
        T.

    Returns
    -------
    dict
        ``{"pi_r", "epf", "bf"}``: the mean over t of E‖T_t − X_t‖ for both filters.

    Raises
    ------
    EBFError
        Invalid arguments (as :func:`simulate` and :func:`track_epf`).

    Examples
    --------
    >>> r = mean_errors(0.5, 1, 2, K=10, steps=3)
    >>> sorted(r)
    ['bf', 'epf', 'pi_r']
    """
    data_seed = check_count(data_seed, "data_seed")
    filter_seed = check_count(filter_seed, "filter_seed")
    steps = _side(steps, "steps")
    run = simulate(np.random.default_rng(data_seed), steps=steps, pi_r=pi_r)
    epf = track_epf(run, K, np.random.default_rng(filter_seed))["error"].mean()
    bf = track_bayes_grid(run)["error"].mean()
    return {"pi_r": float(pi_r), "epf": float(epf), "bf": float(bf)}


def main(argv: Sequence[str] | None = None) -> None:
    """CLI: simulate one run and write it to ``.npz``.

    Parameters
    ----------
    argv : sequence of str, optional
        Command-line arguments (default ``sys.argv[1:]``): ``--out PATH`` and the options of
        :func:`simulate`.

    Raises
    ------
    SystemExit
        On bad command-line syntax (argparse's behaviour).
    EBFError
        Invalid parameter values.
    """
    ap = argparse.ArgumentParser(prog="python -m data_generators.tracking", description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True, help="output .npz path")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--pi-r", type=float, default=0.1, help="true pause probability π_R (default 0.1)")
    ap.add_argument("--steps", type=int, default=100)
    ap.add_argument("--grid", type=int, default=GRID, help="grid side (default 100: 40 000 states)")
    ap.add_argument("--start", type=int, nargs=2, default=(48, 5), metavar=("Y", "X"))
    ap.add_argument("--destination", choices=DESTINATIONS, default="e")
    ap.add_argument("--sigma", type=float, default=SIGMA)
    a = ap.parse_args(argv)
    run = simulate(np.random.default_rng(a.seed), a.steps, a.pi_r, tuple(a.start), a.destination, a.grid, a.grid,
                   sigma=a.sigma)
    run.seed = a.seed
    save(run, a.out)
    print(f"wrote {a.out}: {run.steps} steps, start {tuple(run.states[0, 1:])}, end {tuple(run.states[-1, 1:])}")


if __name__ == "__main__":
    main()
