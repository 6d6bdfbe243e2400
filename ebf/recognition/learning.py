"""Belief functions from data: counts -> mass functions (thesis Sect. 5.4, Eq. 5.19–5.42).

From the count vector n = (n_1, …, n_d) of an i.i.d. sample over a frame of d elements:

* :func:`ml_estimate` — relative frequencies (5.19);
* :func:`laplace` — additive smoothing with parameter s (5.20);
* :func:`idm` — Walley's Imprecise Dirichlet Model as a belief function (5.21–5.24);
* :func:`goodman_intervals` — Goodman's simultaneous confidence intervals (5.27–5.29);
* :func:`belmax` — Denœux's maximal-belief function under the lower probabilities, an exact
  linear program solved with HiGHS (5.30–5.33); :func:`belmax_ordered` — the closed form for
  ordered frames with interval focal sets (BelMax*, 5.34–5.35);
* :func:`isopignistic_consonant` — the q-least committed isopignistic (consonant) function (5.38–5.39);
* :func:`mcd` — Aregui and Denœux's most committed dominating consonant function, exact, one small LP
  per element (5.40–5.41); :func:`mcd_approx` — its upper-bound approximation MCD* (5.42);
* :func:`singleton_plausibilities` — pl({x_i}) of ML, Laplace, IDM, BelMax*, MCD* without a mass
  function, for whole batches of count vectors (the class × action × feature histograms of
  Sect. 5.5); BelMax*'s in O(d) per row, because the interval masses of (5.34) telescope to
  pl(x_j) = 1 − P⁻(X_{1:j−1}) − P⁻(X_{j+1:d}).

The χ² quantile of Goodman's intervals
--------------------------------------
The thesis (Sect. 5.4.4) takes ``a`` as the χ²₁ quantile of order 1 − α. Goodman (1965) and
Denœux (2006) use order 1 − α/d (a Bonferroni correction, which makes the d intervals hold
*simultaneously*). ``quantile="goodman"`` (the default) follows the primary sources;
``quantile="thesis"`` is the other reading. Which of them reproduces the thesis' statements
about Fig. 5.5 is checked in tests/recognition/test_learning.py and reported in Chapter 5.
"""

from __future__ import annotations

import numbers
from collections.abc import Mapping, Sequence
from fractions import Fraction

from typing import Any

import numpy as np

from ..errors import AccuracyError, EBFError, FrameTooLargeError, MassError, OptionError, ShapeError, SubsetError
from ..frame import Frame, popcount
from ..mass import MassFunction, as_frame
from ..validation import as_finite_array, as_probability_vector, check_option, check_real

__all__ = [
    "ml_estimate", "laplace", "idm", "goodman_intervals", "lower_probabilities",
    "belmax", "belmax_ordered", "isopignistic_consonant", "possibility_of", "mcd", "mcd_approx",
    "singleton_plausibilities",
]

#: the exact LPs enumerate all 2^d subsets; refuse beyond this
MAX_LP_ELEMENTS = 14


def _count_array(counts: Any) -> np.ndarray:
    """Counts as a numeric array (..., d), d ≥ 1, finite and non-negative; integer dtype kept (exact results)."""
    try:
        n = np.asarray(counts)
    except (TypeError, ValueError) as err:  # ragged nesting
        raise ShapeError(f"counts must be a rectangular array of numbers: {err}") from None
    if n.dtype == bool or n.dtype.kind not in "iuf":
        raise ShapeError(f"counts must be non-negative numbers, got dtype {n.dtype}")
    if n.ndim == 0 or n.shape[-1] == 0:
        raise ShapeError(f"counts must be an array (..., d) with d >= 1 elements, got shape {n.shape}")
    if not np.all(np.isfinite(n)) or np.any(n < 0):
        raise ShapeError("counts must be finite, non-negative numbers")
    return n


def _counts(frame: Frame, counts: Any) -> np.ndarray:
    n = _count_array(counts)
    if n.shape != (frame.n,):
        raise ShapeError(f"expected {frame.n} counts (one per element, frame order), got shape {n.shape}")
    return n


def _smoothing(s: Any) -> Any:
    """The parameter s of Laplace / IDM: a real number > 0 (Fractions and ints kept for exact results)."""
    if isinstance(s, Fraction) and s > 0:
        return s
    check_real(s, "s (the smoothing parameter)", low=0, low_open=True)
    return s


def _exact_counts(n: np.ndarray) -> bool:
    return np.issubdtype(n.dtype, np.integer)


def ml_estimate(frame: Frame | str, counts: Sequence[float] | np.ndarray) -> MassFunction:
    """Maximum likelihood: P(x_i | n) = n_i / n as a Bayesian mass function (Eq. 5.19).

    Parameters
    ----------
    frame : Frame or str
        The frame Θ = {x_1, …, x_d}.
    counts : array (d,)
        Non-negative counts n_i of the sample, frame order (integers give exact Fraction results).

    Returns
    -------
    MassFunction
        Bayesian; exact (Fractions) for integer counts.

    Raises
    ------
    MassError
        No observations at all (n = 0).
    ShapeError
        Counts of the wrong shape, negative or not finite.
    """
    frame = as_frame(frame)
    n = _counts(frame, counts)
    if n.sum() == 0:
        raise MassError("maximum likelihood needs at least one observation (the counts sum to 0); "
                        "use laplace() or idm() for n = 0")
    if _exact_counts(n):
        return MassFunction.bayesian(frame, [Fraction(int(k), int(n.sum())) for k in n])
    return MassFunction.bayesian(frame, n / n.sum())


def laplace(frame: Frame | str, counts: Sequence[float] | np.ndarray, s: float | Fraction = 1) -> MassFunction:
    """Laplace (additive) smoothing: P(x_i | n) = (n_i + s) / (n + s·d) (Eq. 5.20).

    Parameters
    ----------
    frame : Frame or str
        The frame Θ = {x_1, …, x_d}.
    counts : array (d,)
        Non-negative counts n_i of the sample, frame order (integers give exact Fraction results).
    s : float or Fraction
        The pseudo-count added to every element, > 0.

    Returns
    -------
    MassFunction
        Bayesian; exact for integer counts and an int/Fraction ``s``.

    Raises
    ------
    ShapeError
        Invalid counts.
    EBFError
        ``s`` not a number > 0.
    """
    frame = as_frame(frame)
    n = _counts(frame, counts)
    s = _smoothing(s)
    d, total = frame.n, n.sum()
    if _exact_counts(n) and isinstance(s, (int, Fraction)):
        return MassFunction.bayesian(frame, [(int(k) + Fraction(s)) / (int(total) + Fraction(s) * d) for k in n])
    return MassFunction.bayesian(frame, (n + s) / (total + s * d))


def idm(frame: Frame | str, counts: Sequence[float] | np.ndarray, s: float | Fraction = 1) -> MassFunction:
    """Imprecise Dirichlet Model: m(x_i) = n_i / (n + s), m(Θ) = s / (n + s) (Eq. 5.21–5.24).

    Its bel and pl of singletons are Walley's lower and upper probabilities (5.21–5.22).

    Parameters
    ----------
    frame : Frame or str
        The frame Θ = {x_1, …, x_d}.
    counts : array (d,)
        Non-negative counts n_i of the sample, frame order (integers give exact Fraction results).
    s : float or Fraction
        Walley's prior strength, > 0.

    Returns
    -------
    MassFunction
        Focal sets: the observed singletons and Θ; exact for integer counts and int/Fraction ``s``.

    Raises
    ------
    ShapeError
        Invalid counts.
    EBFError
        ``s`` not a number > 0.
    """
    frame = as_frame(frame)
    n = _counts(frame, counts)
    s = _smoothing(s)
    total = n.sum()
    exact = _exact_counts(n) and isinstance(s, (int, Fraction))
    denom = (int(total) + Fraction(s)) if exact else float(total + s)
    masses = {1 << i: (int(k) / denom if exact else k / denom) for i, k in enumerate(n) if k}
    masses[frame.full] = masses.get(frame.full, 0) + (Fraction(s) / denom if exact else s / denom)
    return MassFunction(frame, masses)


def _chi2_quantile(alpha: float, d: int, quantile: str) -> float:
    # chdtri(k, p) is the χ²_k quantile of order 1 − p; scipy.special avoids importing scipy.stats
    from scipy.special import chdtri

    alpha = check_real(alpha, "alpha", low=0, high=1, low_open=True, high_open=True)
    if quantile == "goodman":
        return float(chdtri(1, alpha / d))
    if quantile == "thesis":
        return float(chdtri(1, alpha))
    raise OptionError(f"quantile must be 'goodman' (order 1 − α/d, Goodman 1965) or 'thesis' (order 1 − α), got {quantile!r}")


def goodman_intervals(counts: np.ndarray, alpha: float = 0.05, quantile: str = "goodman") -> tuple[np.ndarray, np.ndarray]:
    """Goodman's simultaneous confidence intervals [P⁻(x_i), P⁺(x_i)] (Eq. 5.27–5.29).

    P^∓(x_i) = (a + 2n_i ∓ √Δ_i) / (2(n + a)), Δ_i = a (a + 4 n_i (n − n_i) / n), with ``a``
    the χ²₁ quantile of order 1 − α/d (``quantile="goodman"``) or 1 − α (``"thesis"``); see the
    module docstring. For n = 0 the intervals are [0, 1].

    Parameters
    ----------
    counts : array (..., d)
        Counts; a batch gets one set of intervals per row (vectorised).
    alpha : float
        Confidence level parameter in (0, 1).
    quantile : {"goodman", "thesis"}
        Which χ² quantile.

    Returns
    -------
    (lower, upper) : arrays of the shape of ``counts``
        0 ≤ lower ≤ n_i/n ≤ upper ≤ 1.

    Raises
    ------
    ShapeError
        Invalid counts.
    OptionError
        An unknown ``quantile``.
    EBFError
        ``alpha`` outside (0, 1).
    """
    n = _count_array(counts).astype(float)
    total, d = n.sum(axis=-1, keepdims=True), n.shape[-1]
    a = _chi2_quantile(alpha, d, quantile)
    empty = total == 0
    safe = np.where(empty, 1.0, total)
    delta = a * (a + 4 * n * (safe - n) / safe)
    root = np.sqrt(np.maximum(delta, 0.0))
    lower = np.clip((a + 2 * n - root) / (2 * (safe + a)), 0.0, 1.0)
    upper = np.clip((a + 2 * n + root) / (2 * (safe + a)), 0.0, 1.0)
    return np.where(empty, 0.0, lower), np.where(empty, 1.0, upper)


def lower_probabilities(lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """P⁻(X) for every X ⊆ Θ (dense, by mask) induced by singleton intervals: the bounds of constraint (5.31).

    For probability intervals the lower probability of a set is
    P⁻(X) = max(Σ_{x∈X} P⁻(x), 1 − Σ_{x∉X} P⁺(x)) (de Campos, Huete and Moral 1994), the bound
    Denœux (2006) uses in constraint (5.31).

    Parameters
    ----------
    lower, upper : arrays (d,)
        Singleton bounds in [0, 1] with lower ≤ upper (e.g. :func:`goodman_intervals`).

    Returns
    -------
    numpy.ndarray
        P⁻ of all 2^d subsets, indexed by mask, in [0, 1].

    Raises
    ------
    ShapeError
        Mismatched or non-finite bounds, or bounds outside [0, 1] / lower > upper.
    FrameTooLargeError
        d > 20 (2^d values).
    """
    lo = as_finite_array(lower, "lower", ndim=1)
    up = as_finite_array(upper, "upper", shape=lo.shape)
    if lo.size == 0 or (lo < 0).any() or (up > 1).any() or (lo > up).any():
        raise ShapeError("lower and upper must be non-empty bounds with 0 <= lower <= upper <= 1")
    d = lo.size
    if d > MAX_LP_ELEMENTS + 6:
        raise FrameTooLargeError(f"lower probabilities of all 2^{d} sets are too many (limit d <= {MAX_LP_ELEMENTS + 6}); "
                                 "use belmax_ordered for large frames")
    masks = np.arange(1 << d, dtype=np.int64)
    member = ((masks[:, None] >> np.arange(d)) & 1).astype(bool)
    inside = member @ lo
    outside = (~member) @ up
    return np.clip(np.maximum(inside, 1 - outside), 0.0, 1.0)


def _clean(frame: Frame, masks: np.ndarray, masses: np.ndarray) -> MassFunction:
    """A mass function from LP output: clip solver noise (|m| < 1e-10), renormalize the rounding."""
    masses = np.where(np.abs(masses) < 1e-10, 0.0, masses)
    if np.any(masses < 0):
        raise MassError("the solution has negative masses (solver failure); please report this input")
    return MassFunction.from_arrays(frame, masks, masses / masses.sum())


def belmax(frame: Frame | str, counts: Sequence[float] | np.ndarray, alpha: float = 0.05,
           quantile: str = "goodman") -> MassFunction:
    """Denœux's BelMax: the belief function maximizing Σ_X bel(X) subject to bel ≤ P⁻ (Eq. 5.30–5.33).

    Solved exactly as a linear program over the masses of all non-empty subsets with
    ``scipy.optimize.linprog`` (HiGHS). The objective Σ_X bel(X) = Σ_A m(A)·2^{d−|A|}, because A
    contributes to every superset. The lower probabilities of all sets come from
    :func:`lower_probabilities` of Goodman's intervals.

    Parameters
    ----------
    frame : Frame or str
        The frame Θ = {x_1, …, x_d}.
    counts : array (d,)
        Non-negative counts n_i of the sample, frame order (integers give exact Fraction results).
    alpha : float
        Goodman's confidence parameter in (0, 1).
    quantile : {"goodman", "thesis"}
        Which χ² quantile (module docstring).

    Returns
    -------
    MassFunction
        Normalized, float masses.

    Raises
    ------
    FrameTooLargeError
        d > 14 (use :func:`belmax_ordered`).
    AccuracyError
        The LP solver failed.
    """
    from scipy.optimize import linprog

    frame = as_frame(frame)
    n = _counts(frame, counts)
    d = frame.n
    if d > MAX_LP_ELEMENTS:
        raise FrameTooLargeError(f"the BelMax LP has 2^{d} variables; for d > {MAX_LP_ELEMENTS} use belmax_ordered (BelMax*)")
    lo, up = goodman_intervals(n, alpha, quantile)
    Plow = lower_probabilities(lo, up)
    A = np.arange(1, 1 << d, dtype=np.int64)  # variables: non-empty focal sets
    X = np.arange(1, (1 << d) - 1, dtype=np.int64)  # constraints: ∅ ≠ X ⊂ Θ
    # bel(X) = Σ_{A ⊆ X} m(A): constraint matrix entry [X, A] = (A ⊆ X)
    sub = (A[None, :] & ~X[:, None]) == 0
    cost = -(2.0 ** (d - popcount(A)))
    res = linprog(cost, A_ub=sub.astype(float), b_ub=Plow[X], A_eq=np.ones((1, A.size)), b_eq=[1.0],
                  bounds=(0, None), method="highs")
    if res.status != 0:
        raise AccuracyError(f"the BelMax linear program failed: {res.message}; please report this input")
    return _clean(frame, A, res.x)


def _interval_masks(d: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    i, k = np.triu_indices(d)
    masks = np.array([((1 << (int(kk) + 1)) - 1) ^ ((1 << int(ii)) - 1) for ii, kk in zip(i, k)], dtype=object if d > 63 else np.int64)
    return i, k, masks


def _interval_lower(lo: np.ndarray, up: np.ndarray) -> np.ndarray:
    """P⁻(X_{i:k}) for all intervals, as a (d+1, d+1) table with zeros for empty intervals (i > k)."""
    d = lo.size
    clo = np.concatenate(([0.0], np.cumsum(lo)))
    cup = np.concatenate(([0.0], np.cumsum(up)))
    i, k = np.meshgrid(np.arange(d + 1), np.arange(d + 1), indexing="ij")
    inside = clo[np.minimum(k + 1, d)] - clo[np.minimum(i, d)]
    outside = cup[d] - (cup[np.minimum(k + 1, d)] - cup[np.minimum(i, d)])
    P = np.clip(np.maximum(inside, 1 - outside), 0.0, 1.0)
    return np.where(i <= k, P, 0.0)


def belmax_ordered(frame: Frame | str, counts: Sequence[float] | np.ndarray, alpha: float = 0.05,
                   quantile: str = "goodman") -> MassFunction:
    """BelMax* for an ordered frame x_1 < … < x_d: only intervals X_{i:k} are focal (Eq. 5.34–5.35).

    m(X_{i:k}) = P⁻_{i:k} − P⁻_{i+1:k} − P⁻_{i:k−1} + P⁻_{i+1:k−1} (with the terms of empty
    intervals 0), the closed-form solution of the BelMax LP restricted to d(d+1)/2 interval focal
    sets. Linear algebra on a (d, d) table: d = 100 is instant.

    Parameters
    ----------
    frame : Frame or str
        The frame Θ = {x_1, …, x_d}.
    counts : array (d,)
        Non-negative counts n_i of the sample, frame order (integers give exact Fraction results).
    alpha : float
        Goodman's confidence parameter in (0, 1).
    quantile : {"goodman", "thesis"}
        Which χ² quantile.

    Returns
    -------
    MassFunction
        Normalized, with interval focal sets.

    Raises
    ------
    ShapeError, OptionError, EBFError
        Invalid counts, quantile or alpha.
    """
    frame = as_frame(frame)
    n = _counts(frame, counts)
    d = frame.n
    lo, up = goodman_intervals(n, alpha, quantile)
    P = _interval_lower(lo, up)
    i, k, masks = _interval_masks(d)
    def at(a, b):
        return np.where((a <= b) & (a < d) & (b >= 0), P[np.clip(a, 0, d), np.clip(b, 0, d)], 0.0)
    m = at(i, k) - at(i + 1, k) - at(i, k - 1) + at(i + 1, k - 1)
    # Eq. (5.34) spells out the cases i = k and i + 1 = k; with P⁻ of the empty interval = 0 they are this one formula
    return _clean(frame, masks, m)


def _probabilities(probabilities: Any, frame: Frame | None = None) -> tuple[list[Any], bool]:
    """A probability distribution as a list in frame order (a mapping is read by its keys); exact or float."""
    if isinstance(probabilities, Mapping):
        if frame is None:
            raise ShapeError("a mapping of probabilities needs a frame to order its keys")
        probs: list[Any] = [0] * frame.n
        for lab, p in probabilities.items():
            try:
                probs[frame.index(lab)] = p
            except EBFError:
                raise
            except Exception as err:  # an unhashable key, ...
                raise SubsetError(f"probability key {lab!r} is not an element of the frame") from err
    else:
        if isinstance(probabilities, (str, bytes)):
            raise ShapeError("probabilities must be a sequence or mapping of numbers, got a string")
        probs = list(np.asarray(probabilities, dtype=object).ravel()) if np.ndim(probabilities) else [probabilities]
    if not probs:
        raise MassError("probabilities must not be empty")
    exact = all(isinstance(p, (int, Fraction)) and not isinstance(p, bool) for p in probs) and \
        any(isinstance(p, Fraction) for p in probs)
    if exact:
        if any(p < 0 for p in probs) or sum(probs) != 1:
            raise MassError(f"exact probabilities must be >= 0 and sum to exactly 1, they sum to {sum(probs)}")
        return [Fraction(p) for p in probs], True
    if any(isinstance(p, (bool, np.bool_)) or not isinstance(p, (numbers.Real, np.number)) for p in probs):
        raise MassError("probabilities must be real numbers (or Fractions)")
    arr = as_probability_vector(np.array([float(p) for p in probs]), "probabilities")
    return list(arr / arr.sum()), False


def _min_sums(p: np.ndarray) -> np.ndarray:
    """Σ_k min(p_i, p_k) for every i (the sum of Eq. 5.38 and 5.42), O(d log d) by sorting."""
    order = np.argsort(p, kind="stable")
    q = p[order]
    d = q.size
    # for the j-th smallest: Σ_{k<=j} q_k + (d − 1 − j) q_j  (ties give equal sums either way)
    out_sorted = np.cumsum(q) + (d - 1 - np.arange(d)) * q
    # equal values must get equal sums: take the value of the last of each run of ties
    last = np.searchsorted(q, q, side="right") - 1
    out = np.empty(d)
    out[order] = out_sorted[last]
    return out


def possibility_of(probabilities: Sequence[Any] | np.ndarray) -> np.ndarray:
    """poss(x_i) = Σ_k min(P(x_i), P(x_k)) (Eq. 5.38), the possibility of the q-least committed
    isopignistic function of P.

    Parameters
    ----------
    probabilities : sequence of float or Fraction
        A probability distribution (non-negative, summing to 1; Fractions give exact results).

    Returns
    -------
    numpy.ndarray
        poss(x_i) in [0, 1] (object dtype of Fractions for exact input); the most probable
        elements get exactly 1 (in floats the sum rounds to 1 ± 1 ulp; it is 1 by Eq. 5.38).

    Raises
    ------
    MassError
        Not a probability distribution.
    """
    probs, exact = _probabilities(probabilities)
    if exact:
        return np.array([sum(min(a, b) for b in probs) for a in probs], dtype=object)
    p = np.asarray(probs, dtype=float)
    poss = np.minimum(_min_sums(p), 1.0)
    poss[p == p.max()] = 1.0  # Σ_k min(max P, P(x_k)) = Σ_k P(x_k) = 1 exactly
    return poss


def isopignistic_consonant(frame: Frame | str, probabilities: Sequence[Any] | Mapping[Any, Any] | np.ndarray) -> MassFunction:
    """The q-least committed consonant mass function whose pignistic transform is P (Eq. 5.38–5.39).

    Built from the possibility distribution of :func:`possibility_of` through its level sets
    (5.39); exact for Fraction probabilities. The result is normalized (m(∅) = 0): the most
    probable elements have possibility exactly 1.

    Parameters
    ----------
    frame : Frame or str
        The frame Θ.
    probabilities : sequence (frame order) or mapping label -> probability
        P on Θ; a mapping is read by its keys (missing labels get 0).

    Returns
    -------
    MassFunction
        Consonant, normalized, with BetP = P.

    Raises
    ------
    MassError
        Not a probability distribution, or the wrong number of values.
    SubsetError
        A key that is not an element of the frame.
    """
    frame = as_frame(frame)
    probs, _ = _probabilities(probabilities, frame)
    if len(probs) != frame.n:
        raise MassError(f"expected {frame.n} probabilities, got {len(probs)}")
    return MassFunction.from_possibility(frame, list(possibility_of(probs)))


def mcd(frame: Frame | str, counts: Sequence[float] | np.ndarray, alpha: float = 0.05,
        quantile: str = "goodman") -> MassFunction:
    """Most committed dominating consonant function, exact (Eq. 5.40–5.41).

    poss*(x_i) = max_{P ∈ S(n)} Σ_k min(P(x_i), P(x_k)): with auxiliary t_k ≤ P(x_i), t_k ≤ P(x_k)
    this is a linear program in 2d variables (P inside Goodman's box, Σ P = 1), one per element.

    Parameters
    ----------
    frame : Frame or str
        The frame Θ = {x_1, …, x_d}.
    counts : array (d,)
        Non-negative counts n_i of the sample, frame order (integers give exact Fraction results).
    alpha : float
        Goodman's confidence parameter in (0, 1).
    quantile : {"goodman", "thesis"}
        Which χ² quantile.

    Returns
    -------
    MassFunction
        Consonant (nested focal sets).

    Raises
    ------
    AccuracyError
        An LP solver failure.
    ShapeError, OptionError, EBFError
        Invalid counts, quantile or alpha.
    """
    frame = as_frame(frame)
    n = _counts(frame, counts)
    lo, up = goodman_intervals(n, alpha, quantile)
    # the LP optimum carries solver rounding (~1e-16); snap it so equal levels stay equal
    poss = np.round(np.minimum(_mcd_possibility(lo, up), 1.0), 12)
    return MassFunction.from_possibility(frame, list(poss))


def _mcd_possibility(lo: np.ndarray, up: np.ndarray) -> np.ndarray:
    from scipy.optimize import linprog

    d = lo.size
    poss = np.empty(d)
    eye = np.eye(d)
    for i in range(d):
        # variables [P_1..P_d, t_1..t_d]; maximize Σ t
        cost = np.concatenate((np.zeros(d), -np.ones(d)))
        A_ub = np.vstack((
            np.hstack((-np.outer(np.ones(d), eye[i]), eye)),  # t_k − P_i ≤ 0
            np.hstack((-eye, eye)),                            # t_k − P_k ≤ 0
        ))
        A_eq = np.concatenate((np.ones(d), np.zeros(d)))[None, :]
        bounds = [(l, u) for l, u in zip(lo, up)] + [(0, None)] * d
        res = linprog(cost, A_ub=A_ub, b_ub=np.zeros(2 * d), A_eq=A_eq, b_eq=[1.0], bounds=bounds, method="highs")
        if res.status != 0:
            raise AccuracyError(f"the MCD linear program failed for element {i}: {res.message}; please report this input")
        poss[i] = -res.fun
    return poss


def mcd_approx(frame: Frame | str, counts: Sequence[float] | np.ndarray, alpha: float = 0.05,
               quantile: str = "goodman") -> MassFunction:
    """MCD*, the upper bound poss~*(x_i) = min(1, Σ_k min(P⁺(x_i), P⁺(x_k))) of poss* (Eq. 5.42).

    Parameters
    ----------
    frame : Frame or str
        The frame Θ = {x_1, …, x_d}.
    counts : array (d,)
        Non-negative counts n_i of the sample, frame order (integers give exact Fraction results).
    alpha : float
        Goodman's confidence parameter in (0, 1).
    quantile : {"goodman", "thesis"}
        Which χ² quantile.

    Returns
    -------
    MassFunction
        Consonant; its possibilities dominate those of :func:`mcd`.

    Raises
    ------
    ShapeError, OptionError, EBFError
        Invalid counts, quantile or alpha.
    """
    frame = as_frame(frame)
    n = _counts(frame, counts)
    _, up = goodman_intervals(n, alpha, quantile)
    return MassFunction.from_possibility(frame, list(np.minimum(1.0, _min_sums(up))))


def singleton_plausibilities(method: str, counts: np.ndarray, alpha: float = 0.05, s: float = 1,
                             quantile: str = "goodman", empty: str = "raise") -> np.ndarray:
    """pl({x_i}) of a construction without building the mass function — what classification needs.

    Linear or quadratic in d, so d = 100 (or more) is cheap. These are the likelihoods that the
    naive-Bayes model of Eq. (5.43) and the sensorimotor model of Eq. (5.4) are built from.

    Parameters
    ----------
    method : {"ml", "laplace", "idm", "belmax_ordered", "mcd_approx"}
        The construction (Eq. 5.19, 5.20, 5.21–5.24, 5.34–5.35, 5.42).
    counts : array (..., d)
        Counts; a batch — e.g. the class × action × feature histograms of Sect. 5.5 — is done
        row by row at once.
    alpha : float
        Goodman's parameter for BelMax* and MCD*.
    s : float
        Smoothing of Laplace and IDM, > 0.
    quantile : {"goodman", "thesis"}
        Which χ² quantile.
    empty : {"raise", "uniform"}
        What ML does with a row without observations (5.19 is undefined there): raise, or 1/d
        (the no-information answer of a probabilist). The other methods are defined at n = 0
        (Laplace uniform, IDM, BelMax* and MCD* vacuous).

    Returns
    -------
    numpy.ndarray
        pl({x_i}) ∈ [0, 1] of the shape of ``counts``.

    Raises
    ------
    OptionError
        An unknown ``method``, ``quantile`` or ``empty``.
    MassError
        ML on a row without observations with ``empty="raise"``.
    ShapeError
        Invalid counts.
    """
    check_option(method, ("ml", "laplace", "idm", "belmax_ordered", "mcd_approx"), "method")
    check_option(empty, ("raise", "uniform"), "empty")
    n = _count_array(counts).astype(float)
    total, d = n.sum(axis=-1, keepdims=True), n.shape[-1]
    if method == "ml":
        if (total == 0).any():
            if empty == "uniform":
                return np.where(total == 0, 1.0 / d, n / np.where(total == 0, 1.0, total))
            raise MassError("maximum likelihood needs at least one observation (a row of counts sums to 0); "
                            "pass empty='uniform'")
        return n / total
    s = float(_smoothing(s))
    if method == "laplace":
        return (n + s) / (total + s * d)
    if method == "idm":
        return (n + s) / (total + s)
    if method == "mcd_approx":
        _, up = goodman_intervals(n, alpha, quantile)
        return np.minimum(1.0, np.minimum(up[..., :, None], up[..., None, :]).sum(axis=-1))
    if method == "belmax_ordered":
        # pl(x_j) = Σ_{i ≤ j ≤ k} m(X_{i:k}); with the masses of (5.34) the double sum telescopes to
        # P⁻(Θ) − P⁻(X_{1:j−1}) − P⁻(X_{j+1:d}) = 1 − P⁻(left of x_j) − P⁻(right of x_j): O(d) per row.
        # (The masses are ≥ 0 because P⁻ of probability intervals is 2-monotone; checked against
        # the mass function of belmax_ordered in the tests.)
        lo, up = goodman_intervals(n, alpha, quantile)
        zero = np.zeros(lo.shape[:-1] + (1,))
        clo = np.concatenate((zero, np.cumsum(lo, axis=-1)), axis=-1)  # Σ_{i<j} lo_i
        cup = np.concatenate((zero, np.cumsum(up, axis=-1)), axis=-1)
        Lo, Up = clo[..., -1:], cup[..., -1:]
        left = np.maximum(clo[..., :-1], 1 - (Up - cup[..., :-1]))          # P⁻(X_{1:j−1}), 0-based X_{0:j−1}
        right = np.maximum(Lo - clo[..., 1:], 1 - cup[..., 1:])              # P⁻(X_{j+1:d})
        left = np.where(np.arange(d) == 0, 0.0, np.clip(left, 0.0, 1.0))    # the empty interval has P⁻ = 0
        right = np.where(np.arange(d) == d - 1, 0.0, np.clip(right, 0.0, 1.0))
        return np.clip(1.0 - left - right, 0.0, 1.0)
    raise AssertionError(method)  # unreachable: check_option above
