"""Evidential inference for recognition (thesis Sect. 5.3.1, Eq. 5.1–5.4, Fig. 5.3).

The class X ∈ Θ is observed through sensorimotor features (z_t, u_t), conditionally independent
given the class (Fig. 5.2). Each feature induces, by the generalized Bayesian theorem, the belief
m_Θ[z_t, u_t] from the likelihoods l(x) = pl[x, u_t](z_t) (Eq. 5.3–5.4), and the beliefs are
combined with the prior m_Θ[e₀] by Dempster's rule (Eq. 5.1), recursively (Eq. 5.2).

Three ways to do one update are provided, and they agree (tests/recognition/test_inference.py):

* :func:`update_exact` — Eq. (5.2)–(5.3) for any prior on a small frame: ``ebf.gbt_posterior``
  (commonality form, O(|Θ|·2^|Θ|)). Exact for Fraction input.
* :func:`update_sampled` — the importance-sampling combination of Fig. 5.3 for large frames:
  K samples drawn from the prior with *quantized* masses (each focal set A gets ⌊K m(A)⌋ or
  ⌈K m(A)⌉ samples — systematic sampling, the variance reduction the thesis mentions but does
  not show), importance weight w = pl[z](X) = 1 − Π_{x∈X}(1 − l(x)) (line 4), a compatible sample
  X̃ ⊆ X drawn by Chapter 3's :func:`ebf.compatible_sample` (lines 5–15 are Fig. 3.6),
  and no resampling: the weights are added to the masses of the new focal sets (line 16; the
  thesis' line reads m(X_t) ← m(X_{t−1}) + w, meaning m(X_t) ← m(X_t) + w).
* the **GBT closed form** (:func:`gbt_pignistic`, :func:`gbt_log_normalizer`): with a vacuous prior
  — the case of every experiment in the thesis — the posterior after t features is itself a GBT
  belief, of the product of all likelihoods L(x) = Π_i pl[x, u_i](z_i) (Eq. 2.77–2.78). Its
  normalizer and pignistic probabilities have closed forms that cost O(|Θ|²) and never build a
  mass function, so exact inference is cheap for any |Θ|::

      η⁻¹ = 1 − Π_x (1 − L(x)) = Σ_x L(x) Π_{y<x} (1 − L(y))           (telescoping; every term ≥ 0)
      BetP(x) = η L(x) E[1 / (1 + S_x)],  S_x = Σ_{y≠x} Bernoulli(L(y))
              = η L(x) ∫₀¹ Π_{y≠x} (1 − L(y) (1 − t)) dt                 (E[s^S] = Π(1 − L + L s))

  The integrand is a polynomial of degree |Θ| − 1, so Gauss–Legendre quadrature with ⌈|Θ|/2⌉
  nodes is exact. Everything is in log space (log L may be −2000 after 50 features).
  Since BetP(x) − BetP(y) ∝ (L(x) − L(y)) ∫ Π_{w≠x,y}(…) dt, the pignistic decision is the class
  of largest L (:func:`gbt_decision`).

The beliefs are normalized throughout (Sect. 5.3.1: "all belief functions are assumed to be normalized").
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from functools import lru_cache
from typing import Any

import numpy as np

from ..errors import EBFError, FrameTooLargeError, LikelihoodError, MassError, ShapeError, TotalConflictError
from ..frame import bool_to_masks, mask_dtype, masks_to_bool
from ..generalized_bayes import gbt_posterior, likelihood_vector
from ..mass import MassFunction
from ..samples import empirical_mass_function
from ..validation import as_likelihoods, check_count, check_real, check_rng

__all__ = [
    "update_exact", "update_sampled", "importance_sampling_combination",
    "importance_sampling_posteriors",
    "gbt_log_normalizer", "gbt_log_pignistic", "gbt_pignistic", "gbt_pignistic_entropy", "gbt_decision",
    "log_likelihoods", "as_log_likelihoods", "MAX_CLOSED_FORM_ELEMENTS",
]


# --------------------------------------------------------------------------------------------
# exact update, any prior (small frames)
# --------------------------------------------------------------------------------------------

def update_exact(belief: MassFunction, likelihoods: Sequence[Any] | Mapping[Any, Any] | np.ndarray) -> MassFunction:
    """m[e₀, z_{1:t}, u_{1:t}] = m[e₀, z_{1:t−1}, u_{1:t−1}] ⊕ m[z_t, u_t] exactly (Eq. 5.2–5.4).

    Parameters
    ----------
    belief : MassFunction
        The belief at t − 1 (the prior m[e₀] at t = 1; vacuous if there is no prior evidence).
    likelihoods : sequence or mapping
        pl[x, u_t](z_t) for every class x (frame order), the learned sensorimotor model (Eq. 5.4).

    Returns
    -------
    MassFunction
        The normalized posterior (exact for Fraction input).

    Raises
    ------
    TotalConflictError
        If z_t is impossible under every focal set of the belief.
    """
    return gbt_posterior(belief, likelihoods)


# --------------------------------------------------------------------------------------------
# importance-sampling combination (Fig. 5.3)
# --------------------------------------------------------------------------------------------

def importance_sampling_combination(samples: np.ndarray, likelihoods: Sequence[float] | np.ndarray,
                                    rng: np.random.Generator,
                                    weights: Sequence[float] | np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Lines 4–16 of Fig. 5.3 on given prior samples: compatible samples X̃ and their weights.

    For each prior sample X^{[k]} (with prior weight ω_k, default 1): importance weight
    w_k = ω_k · pl[z](X^{[k]}) = ω_k (1 − Π_{x∈X}(1 − l(x))) (line 4), and X̃^{[k]} ⊆ X^{[k]} drawn
    from m[z, X^{[k]}] by :func:`ebf.compatible_sample` (lines 5–15, Fig. 3.6).
    Samples of weight 0 (z impossible under X) are dropped. No resampling.

    Parameters
    ----------
    samples : bool array (K, |Θ|)
        Prior focal-set samples X^{[k]}.
    likelihoods : array (|Θ|,)
        l(x) = pl[x, u](z) ∈ [0, 1].
    rng : numpy.random.Generator
        Draws the compatible samples.
    weights : array (K,), optional
        Prior weights ω_k ≥ 0 (default 1).

    Returns
    -------
    (compatible, w) : (K', |Θ|) bool array and (K',) weights (not normalized; the largest is 1)

    Raises
    ------
    TotalConflictError
        If every weight is 0.
    MassError
        Negative, NaN/inf or mis-shaped prior weights.
    """
    from ..samples import compatible_sample, importance_log_weights

    X = np.asarray(samples)
    logw = importance_log_weights(X, likelihoods)
    if weights is not None:
        raw = np.asarray(weights)
        if raw.dtype == bool or raw.dtype.kind not in "iuf":
            raise MassError(f"weights must be {X.shape[0]} finite non-negative numbers, got dtype {raw.dtype}")
        om = raw.astype(float)
        if om.shape != (X.shape[0],) or (om < 0).any() or not np.all(np.isfinite(om)):
            raise MassError(f"weights must be {X.shape[0]} finite non-negative numbers")
        with np.errstate(divide="ignore"):
            logw = logw + np.log(om)
    ok = np.isfinite(logw)
    if not ok.any():
        raise TotalConflictError(
            "the feature is impossible under every sampled focal set (all importance weights are 0); "
            "the exact combination is undefined or the sample is too small"
        )
    Xk = X[ok]
    return compatible_sample(Xk, likelihoods, rng), np.exp(logw[ok] - logw[ok].max())


def importance_sampling_posteriors(samples: np.ndarray, likelihoods: np.ndarray, rng: np.random.Generator, *,
                                   dense: bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Lines 4–16 of Fig. 5.3 for F observations at once, each combined with the same prior samples.

    Row f of ``likelihoods`` is l_f(x) = pl[x](z_f). For every pair (f, k) of an observation and a prior
    sample X^{[k]}: the log importance weight log pl[z_f](X^{[k]}) = log(1 − Π_{x∈X}(1 − l_f(x)))
    (line 4, Eq. 3.21–3.22) and, for the pairs of positive weight, a compatible sample X̃ ~ m[z_f, X^{[k]}]
    (lines 5–15), drawn as :func:`ebf.compatible_sample` draws them with likelihood row f
    for the samples of observation f (``which=``); the cumulative sums are computed once per
    (observation, distinct prior sample). Observation f alone gives the same distribution as
    :func:`importance_sampling_combination` (``samples``, l_f). This is the inner loop of Fig. 5.4
    (lines 12–17) over every feature of an action. Time O(F·Σ_k |X^{[k]}|) for the draws, memory
    O(F·K·|Θ|) for the dense result (O(F·Σ_k |X^{[k]}|) with ``dense=False``).

    Parameters
    ----------
    samples : bool array (K, |Θ|)
        Prior focal-set samples, shared by all observations.
    likelihoods : array (F, |Θ|)
        One likelihood vector per observation, values in [0, 1].
    rng : numpy.random.Generator
    dense : bool
        With ``False``, ``compatible`` is given as the index pairs (rows, elements) of the true entries
        of the (M, |Θ|) array (unordered), for sums over them without building the array.

    Returns
    -------
    (compatible, log_w, obs) : (M, |Θ|) bool, (M,) float, (M,) int
        The M pairs of positive weight, observation-major: ``obs`` is non-decreasing and names the
        observation of each row; ``log_w`` its log weight (not normalized). An observation with no
        row is impossible under every sample (the caller decides what that means).
    """
    from ..samples import MemberTable, draw_compatible, log1m, unique_rows

    check_rng(rng)
    X = np.asarray(samples)
    if X.dtype != bool or X.ndim != 2:
        raise ShapeError(f"samples must be a boolean array of shape (K, |Θ|), got {X.dtype} {X.shape}")
    L = as_likelihoods(likelihoods)
    if L.ndim != 2 or L.shape[1] != X.shape[1]:
        raise LikelihoodError(f"likelihoods must have shape (F, |Θ| = {X.shape[1]}), one row per observation; got {L.shape}")
    if not np.all((L >= 0) & (L <= 1)):
        raise LikelihoodError("likelihoods pl[x](z) must lie in [0, 1]; rescale densities, e.g. divide by their maximum")
    F, K = L.shape[0], X.shape[0]
    first, inverse = unique_rows(X)
    # rows (f, k), observation-major; their cumulative sums of log(1 − l_f) give the weights and the draws
    D = first.size
    table = MemberTable(X[first], log1m(L), np.tile(np.arange(D), F), np.repeat(np.arange(F, dtype=np.intp), D),
                     (np.arange(F)[:, None] * D + inverse[None, :]).ravel())  # pair (f, d) has index f·D + d
    logw = table.log_weights()
    ok = np.isfinite(logw)  # −inf where every l_f(x), x ∈ X, is 0
    if not ok.all():
        table = table.subset(ok)
    return draw_compatible(table, X[first], L, rng, dense=dense), logw[ok], table.which


def update_sampled(belief: MassFunction, likelihoods: Sequence[Any] | Mapping[Any, Any] | np.ndarray, K: int,
                   rng: np.random.Generator,
                   *, quantize: bool = True) -> MassFunction:
    """The importance-sampling combination of Fig. 5.3: m[e₀, z_{1:t−1}, u_{1:t−1}] ⊕ m[z_t, u_t], sampled.

    Parameters
    ----------
    belief : MassFunction
        The belief at t − 1 (any frame size; only its focal sets are touched).
    likelihoods : array
        pl[x, u_t](z_t) for every class x, frame order.
    K : int
        Number of samples K (10 000 in Sect. 5.5).
    rng : numpy.random.Generator
    quantize : bool, default True
        Draw the prior samples with quantized masses (:func:`quantized_focal_sets`); False draws them
        independently (:func:`ebf.sample_focal_sets`).

    Returns
    -------
    MassFunction
        At most K focal sets; converges to :func:`update_exact` as K grows (tested). O(K·|Θ|).

    Raises
    ------
    TotalConflictError
        The feature is impossible under every sampled focal set.
    """
    from ..samples import quantized_focal_sets, sample_focal_sets

    check_rng(rng)
    K = check_count(K, "K", 1)
    if not isinstance(belief, MassFunction):
        raise EBFError(f"belief must be a MassFunction, got {type(belief).__name__}")
    lik = as_likelihoods(np.asarray(likelihood_vector(belief.frame, likelihoods), dtype=float), size=belief.frame.n)
    X = quantized_focal_sets(belief, K, rng) if quantize else sample_focal_sets(belief, K, rng)
    compatible, w = importance_sampling_combination(X, lik, rng)
    return empirical_mass_function(compatible, belief.frame, w)


# --------------------------------------------------------------------------------------------
# closed forms for GBT beliefs (vacuous prior)
# --------------------------------------------------------------------------------------------

def log_likelihoods(pl: np.ndarray) -> np.ndarray:
    """log of a likelihood array pl[x, u](z) ∈ [0, 1] (−inf where 0), validated.

    Parameters
    ----------
    pl : array_like
        Singleton plausibilities (likelihoods, Eq. 5.4), any shape.

    Returns
    -------
    numpy.ndarray
        log pl, float, −inf where pl = 0.

    Raises
    ------
    LikelihoodError
        Values outside [0, 1], NaN, or non-numeric input.
    """
    P = as_likelihoods(pl, "likelihoods pl[x, u](z)")
    with np.errstate(divide="ignore"):
        return np.log(P)


def as_log_likelihoods(log_l: Any) -> np.ndarray:
    """Validate log-likelihoods log L(x) (values ≤ 0, −inf for L = 0) of one or many GBT beliefs.

    Parameters
    ----------
    log_l : array_like (..., |Θ|)
        log L(x), |Θ| ≥ 1 on the last axis.

    Returns
    -------
    numpy.ndarray
        A float array, clipped to ≤ 0 (rounding of +1e-12 and below is accepted).

    Raises
    ------
    LikelihoodError
        Non-numeric values, NaN, positive values, a scalar or an empty last axis.
    """
    try:
        raw = np.asarray(log_l)
    except (TypeError, ValueError) as err:  # ragged nesting
        raise LikelihoodError(f"log-likelihoods must be a rectangular array of numbers: {err}") from None
    if raw.dtype == bool or raw.dtype.kind not in "iuf":
        raise LikelihoodError(f"log-likelihoods must be real numbers, got dtype {raw.dtype}")
    a = raw.astype(float)
    if a.ndim == 0 or a.shape[-1] == 0 or np.isnan(a).any() or (a > 1e-12).any():
        raise LikelihoodError("log-likelihoods must be an array (..., |Θ|), |Θ| >= 1, of values <= 0 "
                              "(log of numbers in [0, 1]; -inf for 0)")
    return np.minimum(a, 0.0)


#: the closed-form BetP needs ⌈|Θ|/2⌉ quadrature nodes and |Θ|²/2 terms per belief; refuse beyond this
MAX_CLOSED_FORM_ELEMENTS = 5000
_BLOCK = 1 << 22  # at most this many (belief, node, element) terms in memory at once


def gbt_log_normalizer(log_l: np.ndarray) -> np.ndarray:
    """log η⁻¹ = log(1 − Π_x (1 − L(x))) of the GBT (Eq. 2.74), batched over leading axes.

    Computed as log Σ_x L(x) Π_{y<x} (1 − L(y)) (a sum of non-negative terms: "the first success
    is at x"), so it is accurate when every L(x) is tiny. For a GBT belief with likelihoods L, the
    plausibility of a further feature with likelihoods l is pl(z) = η⁻¹(L·l) / η⁻¹(L) — one minus
    the conflict of the update. O(|Θ|) per belief.

    Parameters
    ----------
    log_l : array (..., |Θ|)
        log L(x), values ≤ 0 (−inf for L = 0).

    Returns
    -------
    numpy.ndarray
        log η⁻¹, shape (...); −inf means total conflict (every L(x) = 0).

    Raises
    ------
    LikelihoodError
        NaN, positive values, or a scalar.
    """
    a = as_log_likelihoods(log_l)
    with np.errstate(divide="ignore"):
        log1m = np.log1p(-np.exp(a))
    cum = np.cumsum(log1m, axis=-1)
    terms = a.copy()  # log L(x) + Σ_{y<x} log(1 − L(y)); both ≤ 0, so no inf − inf
    terms[..., 1:] += cum[..., :-1]
    top = terms.max(axis=-1, keepdims=True)  # log-sum-exp by hand (scipy's is several times slower here)
    top = np.where(np.isfinite(top), top, 0.0)
    with np.errstate(divide="ignore"):
        return np.log(np.exp(terms - top).sum(axis=-1)) + top[..., 0]


@lru_cache(maxsize=64)
def _gauss_legendre01(n: int) -> tuple[np.ndarray, np.ndarray]:
    from scipy.special import roots_legendre  # O(n) asymptotic nodes for large n (numpy's eigen-solver is O(n³))

    x, w = roots_legendre(n)
    return (x + 1) / 2, w / 2


def gbt_log_pignistic(log_l: np.ndarray, log_normalizer: np.ndarray | None = None) -> np.ndarray:
    """log BetP(x) of the GBT belief with likelihoods L = exp(log_l) (Eq. 2.70, 2.83), batched.

    BetP(x) = η L(x) ∫₀¹ Π_{y≠x}(1 − L(y)(1 − t)) dt, the integral by exact Gauss–Legendre
    quadrature with ⌈|Θ|/2⌉ nodes (see the module docstring). Time O(|Θ|²) per belief; memory
    bounded (the nodes are processed in blocks of at most 2²² terms).

    Parameters
    ----------
    log_l : array (..., |Θ|)
        log L(x), values ≤ 0.
    log_normalizer : array (...), optional
        log η⁻¹ if already known (:func:`gbt_log_normalizer`).

    Returns
    -------
    numpy.ndarray
        log BetP(x), shape (..., |Θ|); −inf where L(x) = 0.

    Raises
    ------
    TotalConflictError
        If some row has every likelihood 0.
    FrameTooLargeError
        |Θ| > :data:`MAX_CLOSED_FORM_ELEMENTS` (5000); sample instead (:func:`update_sampled`).
    LikelihoodError
        Invalid log-likelihoods.
    """
    a = as_log_likelihoods(log_l)
    n = a.shape[-1]
    if n > MAX_CLOSED_FORM_ELEMENTS:
        raise FrameTooLargeError(f"the closed-form BetP of a GBT belief costs |Θ|² = {n}² terms; it is limited to "
                                 f"|Θ| <= {MAX_CLOSED_FORM_ELEMENTS}. For larger frames sample the belief "
                                 "(ebf.recognition.update_sampled, ebf.sample_focal_sets)")
    if log_normalizer is None:
        logN = gbt_log_normalizer(a)
    else:
        logN = np.asarray(log_normalizer, dtype=float)
        if logN.shape != a.shape[:-1] or np.isnan(logN).any() or (logN > 1e-12).any():
            raise LikelihoodError(f"log_normalizer must be log η⁻¹ <= 0 of shape {a.shape[:-1]}, got {logN.shape}")
    if np.isneginf(logN).any():
        raise TotalConflictError("every likelihood is 0 (total conflict): the normalized GBT belief is undefined")
    t, w = _gauss_legendre01(max(1, (n + 1) // 2))  # exact for degree n − 1 ≤ 2J − 1
    L = np.exp(a)
    batch = int(np.prod(a.shape[:-1], dtype=np.int64))
    step = max(1, _BLOCK // max(1, batch * n))
    integral = np.zeros(a.shape)
    for lo in range(0, t.size, step):
        tj, wj = t[lo:lo + step], w[lo:lo + step]
        g = 1.0 - L[..., None, :] * (1 - tj)[:, None]  # (..., J', n); 1 − L(1 − t) ≥ t > 0 at the interior nodes
        total = np.prod(g, axis=-1, keepdims=True)
        if np.all(total > 1e-280):
            rest = total / g  # Π_{y≠x}, by division: no logarithms on the hot path
        else:  # a product underflows (large |Θ|): the same in log space
            f = np.log(g)
            rest = np.exp(f.sum(axis=-1, keepdims=True) - f)
        integral += np.einsum("j,...jx->...x", wj, rest)
    with np.errstate(divide="ignore"):
        return a + np.log(integral) - logN[..., None]


def gbt_pignistic(log_l: np.ndarray) -> np.ndarray:
    """BetP of the GBT belief of likelihoods exp(log_l), batched over leading axes (Eq. 2.83).

    Parameters
    ----------
    log_l : array (..., |Θ|)
        log L(x), values ≤ 0.

    Returns
    -------
    numpy.ndarray
        BetP(x), shape (..., |Θ|); every row sums to 1.

    Raises
    ------
    TotalConflictError, FrameTooLargeError, LikelihoodError
        As :func:`gbt_log_pignistic`.
    """
    p = np.exp(gbt_log_pignistic(log_l))
    return p / p.sum(axis=-1, keepdims=True)  # remove the last ulp of rounding


def gbt_pignistic_entropy(log_l: np.ndarray, log_normalizer: np.ndarray | None = None,
                          base: float | None = 2) -> np.ndarray:
    """H_BetP (Eq. 2.89) of the GBT belief of likelihoods exp(log_l), batched; the thesis' U for Chapter 5.

    Parameters
    ----------
    log_l : array (..., |Θ|)
        log L(x), values ≤ 0.
    log_normalizer : array (...), optional
        log η⁻¹ if already known.
    base : float or None
        Base of the logarithm (2: bits); ``None`` for nats.

    Returns
    -------
    numpy.ndarray
        H_BetP, shape (...), in [0, log |Θ|].

    Raises
    ------
    TotalConflictError, FrameTooLargeError, LikelihoodError
        As :func:`gbt_log_pignistic`.
    EBFError
        ``base`` not a real number > 0 other than 1.
    """
    if base is not None:
        base = check_real(base, "base", low=0, low_open=True)
        if base == 1:
            raise EBFError("base must not be 1 (log 1 = 0); use 2 for bits or None for nats")
    lp = gbt_log_pignistic(log_l, log_normalizer)
    p = np.exp(lp)
    h = -np.sum(p * np.where(p > 0, lp, 0.0), axis=-1)  # 0 log 0 = 0
    h = np.maximum(h, 0.0)  # rounding below 0 for a certain belief
    return h / np.log(base) if base else h


def gbt_decision(log_l: np.ndarray, rng: np.random.Generator | None = None) -> np.ndarray:
    """argmax_x BetP(x) of the GBT belief, which is argmax_x L(x) (module docstring); batched.

    Parameters
    ----------
    log_l : array (..., |Θ|)
        log L(x) (any real scores work: only their order matters).
    rng : numpy.random.Generator, optional
        Breaks ties (e.g. at t = 0, or if every likelihood is equal) uniformly at random; without
        it the first index wins.

    Returns
    -------
    numpy.ndarray
        int64 decisions, shape (...).

    Raises
    ------
    LikelihoodError
        NaN or non-numeric scores, or an empty last axis.
    RandomStateError
        ``rng`` given but not a Generator.
    """
    raw = np.asarray(log_l)
    if raw.dtype == bool or raw.dtype.kind not in "iuf":
        raise LikelihoodError(f"log-likelihoods must be real numbers, got dtype {raw.dtype}")
    a = raw.astype(float)
    if a.ndim == 0 or a.shape[-1] == 0 or np.isnan(a).any():
        raise LikelihoodError("log-likelihoods must be an array (..., |Θ|), |Θ| >= 1, without NaN")
    if rng is None:
        return np.argmax(a, axis=-1)
    check_rng(rng)
    top = a == a.max(axis=-1, keepdims=True)
    u = rng.random(a.shape) * top
    return np.argmax(u, axis=-1)
