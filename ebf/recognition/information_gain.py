"""Expected information gain of an action and greedy action choice (thesis Sect. 5.3.2, Eq. 5.5–5.18, Fig. 5.4).

The expected information gain of action u is the expected drop of the class uncertainty U after
observing its feature z (Eq. 5.5),

    I(u) = U(m_Θ[z_{1:t−1}, u_{1:t−1}]) − Σ_z U(m_Θ[z_{1:t−1}, z, u_{1:t−1}, u]) · P(z)      (5.5, 5.9)

and the agent performs the not yet performed action of largest gain (Eq. 5.6–5.8). U is the
pignistic entropy H_BetP (Eq. 2.89) by default; any function MassFunction → float can be passed.
What P(z) is depends on how the feature is predicted:

* **exact** (Eq. 5.10–5.13): P(z) is the pignistic probability of the predicted feature belief
  m_{Θ_z}[z_{1:t−1}, u] = Σ_X m(X) m[X, u], with m[X, u] the disjunctive combination of the class
  conditionals m[x, u] over Θ_z (Eq. 2.60, :func:`ebf.set_conditional`). It needs the whole mass
  functions m[x, u] on 2^{Θ_z} and is only feasible for tiny frames: :func:`feature_distribution_exact`,
  the oracle.
* **uniform feature prior e_z** (Eq. 5.14–5.18), the thesis' approximation: combining with a uniform
  Bayesian prior on z makes P(z) ∝ pl[z_{1:t−1}, u](z) = Σ_X m(X) (1 − Π_{x∈X}(1 − pl[x, u](z))),
  which needs only the singleton plausibilities of the model: :func:`feature_distribution`.
* **Monte Carlo** (Fig. 5.4): the sum over X by K samples of the belief (lines 2–11) and the
  posteriors by the importance-sampling combination of Fig. 5.3 (lines 12–17):
  :func:`expected_gain_sampled`, which converges to :func:`expected_gain` with the uniform prior.
* **GBT closed form** (vacuous prior; every experiment of the thesis): the belief is GBT(L) and so is
  every posterior, GBT(L·pl[·, u](z)); then P(z) ∝ η⁻¹(L·pl_z) and each U is a closed form
  (:mod:`ebf.recognition.inference`), so the gains of all actions of many beliefs at once are one vectorised
  expression: :func:`gbt_expected_gain`. Exact, O(|Θ_u| |Θ_z| |Θ|²) per belief.

The model is an array ``pl`` with ``pl[x, u, z]`` = pl[x, u](z) of shape (|Θ|, |Θ_u|, |Θ_z|);
functions for one action take ``pl_u = pl[:, u, :]`` of shape (|Θ|, |Θ_z|).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from scipy.special import logsumexp

from ..errors import EBFError, FrameMismatchError, LikelihoodError, ShapeError, TotalConflictError
from ..frame import masks_to_bool
from .inference import as_log_likelihoods, gbt_log_normalizer, gbt_pignistic_entropy, log_likelihoods, update_exact
from ..samples import empirical_mass_function, quantized_focal_sets
from ..mass import MassFunction
from ..samples import unique_rows
from ..uncertainty import pignistic_entropy
from ..validation import as_finite_array, as_likelihoods, check_count, check_index, check_rng


__all__ = [
    "feature_plausibility", "feature_distribution", "feature_distribution_exact", "feature_distribution_sampled",
    "expected_gain", "expected_gain_sampled", "gbt_expected_gain", "choose_action", "ranking_agreement",
]


def _pl_u(belief: MassFunction, pl_u: Any) -> np.ndarray:
    if not isinstance(belief, MassFunction):
        raise EBFError(f"belief must be a MassFunction on the class frame, got {type(belief).__name__}")
    P = as_likelihoods(pl_u, "pl_u")
    if P.ndim != 2 or P.shape[0] != belief.frame.n or P.shape[1] == 0:
        raise LikelihoodError(f"pl_u must have shape (|Θ| = {belief.frame.n}, |Θ_z|), got {P.shape}")
    if not np.all((P >= 0) & (P <= 1)):
        raise LikelihoodError("pl_u holds singleton plausibilities pl[x, u](z) and must lie in [0, 1]")
    return P


def _set_plausibilities(X: np.ndarray, P: np.ndarray) -> np.ndarray:
    """pl[X, u](z) = 1 − Π_{x∈X}(1 − pl[x, u](z)) (Eq. 5.18) for boolean sets X (K, |Θ|) -> (K, |Θ_z|)."""
    with np.errstate(divide="ignore"):
        log1m = np.log1p(-P)
    # −inf·0 must be 0 (x ∉ X); do the product as a masked sum
    S = np.einsum("kx,xz->kz", X.astype(float), np.where(np.isneginf(log1m), 0.0, log1m))
    certain = X.astype(float) @ np.isneginf(log1m).astype(float) > 0  # some x ∈ X with pl = 1
    return np.where(certain, 1.0, -np.expm1(S))


def feature_plausibility(belief: MassFunction, pl_u: np.ndarray) -> np.ndarray:
    """pl[z_{1:t−1}, u_t](z) = Σ_X pl[X, u_t](z) m(X) for every feature z, exactly (Eq. 5.16–5.18).

    Parameters
    ----------
    belief : MassFunction
        The class belief at t − 1.
    pl_u : array (|Θ|, |Θ_z|)
        The model of action u_t, pl[x, u_t](z) ∈ [0, 1].

    Returns
    -------
    numpy.ndarray
        The plausibility of every feature, shape (|Θ_z|,), values in [0, 1].

    Raises
    ------
    LikelihoodError
        ``pl_u`` of the wrong shape or outside [0, 1].
    """
    P = _pl_u(belief, pl_u)
    X = masks_to_bool(belief.masks, belief.frame.n)
    return belief.masses.astype(float) @ _set_plausibilities(X, P)


def feature_distribution(belief: MassFunction, pl_u: np.ndarray) -> np.ndarray:
    """BetP[z_{1:t−1}, u_t, e_z](z) ∝ pl[z_{1:t−1}, u_t](z) with the uniform feature prior (Eq. 5.14–5.15).

    Parameters
    ----------
    belief : MassFunction
        The class belief at t − 1.
    pl_u : array (|Θ|, |Θ_z|)
        The model of action u_t.

    Returns
    -------
    numpy.ndarray
        P(z), shape (|Θ_z|,), summing to 1.

    Raises
    ------
    TotalConflictError
        Every feature is impossible under the belief.
    LikelihoodError
        Invalid ``pl_u``.
    """
    p = feature_plausibility(belief, pl_u)
    if p.sum() <= 0:
        raise TotalConflictError("every feature is impossible under the belief for this action")
    return p / p.sum()


def feature_distribution_exact(belief: MassFunction, conditionals: Sequence[MassFunction]) -> np.ndarray:
    """BetP[z_{1:t−1}, u_t](z) of m_{Θ_z}[z_{1:t−1}, u_t] = Σ_X m(X) m[X, u_t] exactly (Eq. 5.10–5.13).

    Parameters
    ----------
    belief : MassFunction
        The class belief at t − 1.
    conditionals : sequence of MassFunction
        m[x, u_t] over Θ_z for every class x in frame order (normalized). m[X, u_t] is their
        disjunctive combination over x ∈ X (Eq. 5.13, 2.60). The cost is exponential in |Θ_z|.

    Returns
    -------
    numpy.ndarray
        P(z) over Θ_z (frame order of the conditionals), summing to 1.

    Raises
    ------
    ShapeError
        Not one conditional per class.
    FrameMismatchError
        Conditionals on different feature frames.
    """
    from ..conditional_beliefs import set_conditional
    from ..decision import pignistic_vector

    if len(conditionals) != belief.frame.n:
        raise ShapeError(f"need one conditional m[x, u] per class ({belief.frame.n}), got {len(conditionals)}")
    Fz = conditionals[0].frame
    if any(c.frame != Fz for c in conditionals):
        raise FrameMismatchError("all conditionals m[x, u] must be on the same feature frame Θ_z")
    models = dict(zip(belief.frame, conditionals))
    total = np.zeros(Fz.n)
    for A, mass in belief.items():
        total += float(mass) * pignistic_vector(set_conditional(models, A)).astype(float)  # BetP is linear in m
    return total / total.sum()


def _posterior_uncertainty(belief: MassFunction, lik: np.ndarray, uncertainty) -> float:
    return float(uncertainty(update_exact(belief, lik)))


def expected_gain(belief: MassFunction, pl_u: np.ndarray, *,
                  uncertainty: Callable[[MassFunction], float] = pignistic_entropy,
                  conditionals: Sequence[MassFunction] | None = None) -> float:
    """Expected information gain I(u_t) of one action, with exact inference (Eq. 5.5, 5.9).

    Parameters
    ----------
    belief : MassFunction
        The class belief at t − 1 (small frame: every posterior is computed exactly).
    pl_u : array (|Θ|, |Θ_z|)
        The model of the action.
    uncertainty : callable MassFunction -> float
        U (default H_BetP, Eq. 2.89; any measure works, footnote 3 of Sect. 5.3.2).
    conditionals : sequence of MassFunction, optional
        The class-conditional mass functions m[x, u_t] over Θ_z; then P(z) is the exact feature
        distribution (Eq. 5.10–5.13) instead of the uniform-feature-prior one (Eq. 5.14–5.18).

    Returns
    -------
    float
        U(now) − Σ_z P(z) U(posterior after z), each posterior by
        :func:`ebf.recognition.update_exact`.

    Raises
    ------
    TotalConflictError
        Every feature impossible under the belief.
    ShapeError, LikelihoodError
        Mismatched conditionals or invalid ``pl_u``.
    """
    P = _pl_u(belief, pl_u)
    pz = feature_distribution(belief, P) if conditionals is None else feature_distribution_exact(belief, conditionals)
    if pz.shape != (P.shape[1],):
        raise ShapeError(f"the conditionals are over {pz.size} features, pl_u over {P.shape[1]}")
    if not callable(uncertainty):
        raise EBFError(f"uncertainty must be a function MassFunction -> float, got {type(uncertainty).__name__}")
    expected = sum(p * _posterior_uncertainty(belief, P[:, z], uncertainty) for z, p in enumerate(pz) if p > 0)
    return float(uncertainty(belief)) - expected


def feature_distribution_sampled(belief: MassFunction, pl_u: np.ndarray, K: int, rng: np.random.Generator,
                                 *, quantize: bool = True, samples: np.ndarray | None = None) -> np.ndarray:
    """Lines 2–11 of Fig. 5.4: P(z) ∝ (1/K) Σ_k pl[X^{[k]}, u_t](z) with X^{[k]} drawn from the belief.

    Parameters
    ----------
    belief : MassFunction
        The class belief at t − 1.
    pl_u : array (|Θ|, |Θ_z|)
        The model of the action.
    K : int
        K, the number of samples (≥ 1).
    rng : numpy.random.Generator
        Draws the samples.
    quantize : bool
        Quantized samples (:func:`ebf.quantized_focal_sets`, the default) or independent ones.
    samples : bool array (K, |Θ|), optional
        Reuse given samples instead of drawing them.

    Returns
    -------
    numpy.ndarray
        Estimated P(z), summing to 1. O(K |Θ| |Θ_z|).

    Raises
    ------
    TotalConflictError
        Every feature impossible under the samples.
    """
    P = _pl_u(belief, pl_u)
    if samples is not None:
        X = np.asarray(samples)
        if X.dtype != bool or X.ndim != 2 or X.shape[1] != belief.frame.n or X.shape[0] == 0:
            raise ShapeError(f"samples must be a boolean array (K >= 1, |Θ| = {belief.frame.n}), got {X.dtype} {X.shape}")
    else:
        X = _draw(belief, check_count(K, "K", 1), rng, quantize)
    first, inverse = unique_rows(X)  # the samples repeat (quantized counts): evaluate each distinct set once
    p = np.bincount(inverse, minlength=first.size) @ _set_plausibilities(X[first], P) / X.shape[0]
    if p.sum() <= 0:
        raise TotalConflictError("every feature is impossible under the sampled belief")
    return p / p.sum()


def _draw(belief: MassFunction, K: int, rng: np.random.Generator, quantize: bool) -> np.ndarray:
    from ..samples import sample_focal_sets
    return quantized_focal_sets(belief, K, rng) if quantize else sample_focal_sets(belief, K, rng)


_CHUNK_ELEMENTS = 1 << 21  # features per vectorised batch: at most this many (feature, sample, class) triples


def expected_gain_sampled(belief: MassFunction, pl_u: np.ndarray, K: int, rng: np.random.Generator, *,
                          inference_K: int | None = None, uncertainty: Callable[[MassFunction], float] | None = None,
                          quantize: bool = True) -> float:
    """The Monte-Carlo expected information gain of Fig. 5.4.

    Lines 2–11: P(z) from ``K`` samples of the belief (:func:`feature_distribution_sampled`).
    Lines 12–17: for every feature with P(z) > 0, the posterior by the importance-sampling
    combination of Fig. 5.3 with ``inference_K`` (default ``K``) samples and its uncertainty.
    The prior samples of lines 12–17 are drawn once and shared by all features (common random
    numbers: the features are compared on the same sample), and the posteriors of all features are
    drawn together (:func:`ebf.recognition.importance_sampling_posteriors`, one vectorised call per
    batch of about 2·10⁶ feature·sample·class triples). With the default U = H_BetP the pignistic
    probabilities of every posterior are read off the weighted samples at once, without building
    mass functions. A feature possible under the belief but under none of the samples is skipped
    (it adds nothing that can be estimated).

    Converges to :func:`expected_gain` (uniform feature prior) as the sample sizes grow (tested).

    Parameters
    ----------
    belief : MassFunction
        The class belief at t − 1 (any frame size).
    pl_u : array (|Θ|, |Θ_z|)
        The model of the action.
    K : int
        K of lines 2–11 (≥ 1).
    rng : numpy.random.Generator
        The source of randomness.
    inference_K : int, optional
        K of lines 12–17 (default ``K``).
    uncertainty : callable, optional
        U (default H_BetP, computed from the weighted samples directly).
    quantize : bool
        Quantized prior samples (default) or independent ones.

    Returns
    -------
    float
        The estimated gain (in bits for the default U).

    Raises
    ------
    TotalConflictError
        Every feature impossible under the samples.
    """
    from .inference import importance_sampling_posteriors

    P = _pl_u(belief, pl_u)
    check_rng(rng)
    K = check_count(K, "K", 1)
    K2 = K if inference_K is None else check_count(inference_K, "inference_K", 1)
    if uncertainty is not None and not callable(uncertainty):
        raise EBFError(f"uncertainty must be a function MassFunction -> float, got {type(uncertainty).__name__}")
    pz = feature_distribution_sampled(belief, P, K, rng, quantize=quantize)
    X = _draw(belief, K2, rng, quantize)
    U_now = pignistic_entropy(belief) if uncertainty is None else float(uncertainty(belief))
    feats = np.flatnonzero(pz > 0)
    per_call = max(1, _CHUNK_ELEMENTS // max(1, X.shape[0] * X.shape[1]))
    expected = 0.0
    for lo in range(0, feats.size, per_call):
        zs = feats[lo:lo + per_call]
        comp, logw, obs = importance_sampling_posteriors(X, P[:, zs].T, rng, dense=uncertainty is not None)
        if obs.size == 0:
            continue
        new_run = np.r_[True, obs[1:] != obs[:-1]]  # obs is non-decreasing: one run of rows per feature
        starts, run = np.flatnonzero(new_run), np.cumsum(new_run) - 1
        present = zs[obs[starts]]
        w = np.exp(logw - np.maximum.reduceat(logw, starts)[run])  # per feature, the largest weight is 1
        if uncertainty is None:
            # BetP of each posterior (Eq. 2.83): Σ_k w_k X̃_k / |X̃_k| over the feature's rows, normalized,
            # summed over the true entries k·|Θ| + x of the compatible samples
            N = X.shape[1]
            row, x = comp
            share = (w / np.bincount(row, minlength=obs.size))[row]
            betp = np.bincount(run[row] * N + x, weights=share, minlength=starts.size * N).reshape(starts.size, N)
            betp /= betp.sum(axis=1, keepdims=True)
            with np.errstate(divide="ignore", invalid="ignore"):
                u = -np.sum(np.where(betp > 0, betp * np.log2(betp), 0.0), axis=1)  # H_BetP in bits (Eq. 2.89)
        else:
            ends = np.r_[starts[1:], obs.size]
            u = np.array([float(uncertainty(empirical_mass_function(comp[s:e], belief.frame, w[s:e])))
                          for s, e in zip(starts, ends)])
        expected += float(pz[present] @ u)
    return U_now - expected


def gbt_expected_gain(log_l: np.ndarray, pl: np.ndarray | None = None, *, log_pl: np.ndarray | None = None,
                      base: float | None = 2) -> np.ndarray:
    """Exact expected information gain (uniform feature prior, U = H_BetP) of every action, for GBT beliefs.

    For the belief GBT(L) (vacuous prior after features with product likelihood L, Eq. 2.77) and
    the model ``pl[x, u, z]``: the posterior after (z, u) is GBT(L·pl[·, u, z]) (Eq. 5.2–5.3),
    P(z | u) ∝ pl[z_{1:t−1}, u](z) = η⁻¹(L·pl_{u,z}) / η⁻¹(L) (Eq. 5.15–5.18), and

        I(u) = H_BetP(L) − Σ_z P(z | u) H_BetP(L·pl_{u,z})                          (5.5, 5.9)

    Parameters
    ----------
    log_l : array (..., |Θ|)
        log L of one or many beliefs (0 for the vacuous belief).
    pl, log_pl : array (|Θ|, |Θ_u|, |Θ_z|)
        The model, or its logarithm.

    base : float or None
        Base of the logarithm (2: bits; None: nats).

    Returns
    -------
    numpy.ndarray
        Gains of shape (..., |Θ_u|) (in bits for ``base=2``).

    Raises
    ------
    LikelihoodError
        A model of the wrong shape or outside [0, 1], or invalid log-likelihoods.
    TotalConflictError
        A belief with every likelihood 0.
    """
    if (pl is None) == (log_pl is None):
        raise EBFError("pass the model either as pl or as log_pl (exactly one of them)")
    a = as_log_likelihoods(log_l)
    lp = log_likelihoods(pl) if log_pl is None else as_log_likelihoods(log_pl)
    if lp.ndim != 3 or lp.shape[0] != a.shape[-1]:
        raise LikelihoodError(f"the model must have shape (|Θ| = {a.shape[-1]}, |Θ_u|, |Θ_z|), got {lp.shape}")
    post = a[..., None, None, :] + np.moveaxis(lp, 0, -1)  # (..., A, Z, C)
    logN = gbt_log_normalizer(post)  # (..., A, Z)
    possible = np.isfinite(logN)
    logp = logN - logsumexp(logN, axis=-1, keepdims=True)
    safe = np.where(possible[..., None], post, 0.0)  # impossible features have P(z) = 0; any finite row will do
    H = gbt_pignistic_entropy(safe, np.where(possible, logN, 0.0), base=base)  # a zero row: L = 1, log η⁻¹ = 0
    expected = np.sum(np.where(possible, np.exp(logp) * H, 0.0), axis=-1)
    return gbt_pignistic_entropy(a, base=base)[..., None] - expected


def choose_action(gains: Sequence[float] | np.ndarray, performed: Sequence[int] = ()) -> int:
    """u* = argmax over the actions not yet performed of I(u) (Eq. 5.6–5.8); ties -> the first.

    Parameters
    ----------
    gains : array (|Θ_u|,)
        Expected gain of every action (finite).
    performed : sequence of int
        Actions already performed (excluded).

    Returns
    -------
    int
        The chosen action.

    Raises
    ------
    ShapeError
        Gains not a finite 1-d array.
    SubsetError
        A performed action out of range.
    EBFError
        If every action has been performed.
    """
    g = as_finite_array(gains, "gains", ndim=1).copy()
    done = np.zeros(g.size, dtype=bool)
    done[check_index(np.asarray(list(performed), dtype=np.int64), g.size, "performed")] = True
    if done.all():
        raise EBFError("every action has been performed; nothing is left to choose (Θ_{u;t} is empty)")
    g[done] = -np.inf
    return int(np.argmax(g))


def ranking_agreement(reference: Sequence[float] | np.ndarray, other: Sequence[float] | np.ndarray) -> dict[str, Any]:
    """How well the gains ``other`` rank the actions like ``reference`` does (one problem).

    Parameters
    ----------
    reference, other : arrays (n,), n ≥ 2
        Two gain vectors of the same actions (e.g. exact and approximated gains).

    Returns
    -------
    dict
        ``{"top1": bool, "spearman": float, "regret": float}``: whether both pick the same best
        action, Spearman's rank correlation of the two gain vectors (ordinal ranks, in [−1, 1]),
        and the reference gain lost by following ``other`` (reference max − reference gain of
        other's choice, ≥ 0).

    Raises
    ------
    ShapeError
        Vectors of different lengths, shorter than 2, or not finite.
    """
    a, b = as_finite_array(reference, "reference", ndim=1), as_finite_array(other, "other", ndim=1)
    if a.shape != b.shape or a.ndim != 1 or a.size < 2:
        raise ShapeError("need two finite gain vectors of the same length >= 2")
    ra, rb = np.argsort(np.argsort(a)), np.argsort(np.argsort(b))
    n = a.size
    rho = 1 - 6 * float(((ra - rb) ** 2).sum()) / (n * (n * n - 1))
    pick = int(np.argmax(b))
    return {"top1": pick == int(np.argmax(a)), "spearman": rho, "regret": float(a.max() - a[pick])}
