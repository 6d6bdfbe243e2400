"""Exact evidential filtering and the Bayesian filter it generalizes (thesis Sect. 3.3, Eq. 3.1–3.18).

A filter keeps the belief m[z_{0:t}] about the current state x_t ∈ Θ and updates it in two steps:

* **prediction** (Eq. 3.1–3.7): the transition model m[x_{t−1}] is given for every single
  previous state; for a set X_{t−1} it is their disjunctive combination (Eq. 3.3, i.e. Eq. 2.59–2.60
  applied to the transition model, which is what the garbled Eq. 3.4 says), and the proposal is the
  f-total law (Eq. 3.6)

      m[z_{0:t−1}](X_t) = Σ_{X_{t−1}} m[z_{0:t−1}](X_{t−1}) m[X_{t−1}](X_t);

* **correction** (Eq. 3.8–3.10): the observation z_t induces m[z_t] by the generalized Bayesian
  theorem from the likelihoods pl[x_t](z_t) (Eq. 3.9), which is combined with the proposal by
  Dempster's rule (Eq. 3.8, 3.10).

Both steps are done on dense 2^n vectors in product form, so exact filtering goes well beyond
the |Θ| = 10 of the thesis:

* the implicability of a disjunctive combination is the product of the implicabilities
  (Eq. 2.42, 2.61), so b[z_{0:t−1}](B) = Σ_A m(A) Π_{x∈A} b[x](B) — for every B this is the
  multilinear extension of the prior mass vector evaluated at the point (b[x](B))_x. Splitting the
  bits of A into a high and a low half turns the 4^n sum into one matrix product (BLAS) plus
  elementwise work (:func:`exact_predict`);
* the commonality of Dempster's rule is the normalized product of the commonalities (Eq. 2.36) and
  the GBT's commonality is q[z](A) ∝ Π_{x∈A} l(x) (Eq. 2.73), so the correction is one
  O(n·2^n) pass (:func:`exact_correct`, which is :func:`ebf.gbt_posterior`).

The definitional forms — the f-total law with :func:`ebf.set_conditional` (Eq. 3.6–3.7) and
Dempster's rule with :func:`ebf.gbt` (Eq. 3.10) — are :func:`exact_predict_by_f_total` and
:func:`exact_correct_by_dempster`, the oracles of the tests. Every function accepts exact
(:class:`fractions.Fraction`) masses and then returns exact results.

Normalization (Sect. 3.3): all beliefs are normalized. Unnormalized, each correction would
leave its conflict on ∅, m(∅) would tend to 1 and a sample representation would spend almost
all its samples on ∅. The prediction needs no normalization: the transition model built by the
disjunctive rule is vacuous on Θ_{t−1} (Eq. 3.5), so both constants of Eq. (3.2) are 1.

The Bayesian filter (Eq. 3.11, 3.14) is :func:`bayes_predict` / :func:`bayes_correct`; Sect. 3.3.3
shows that the evidential filter reduces to it for Bayesian prior, transition and likelihoods
(prediction Eq. 3.12–3.13, correction Eq. 3.15–3.18), which the tests check exactly.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from fractions import Fraction
from numbers import Rational
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .. import transforms as T
from ..errors import EBFError, FrameMismatchError, LikelihoodError, MassError, ShapeError, TotalConflictError
from ..frame import Frame, bool_to_masks, mask_dtype, masks_to_bool
from ..generalized_bayes import gbt, likelihood_vector
from ..mass import MassFunction, ZERO_TOL, as_frame
from ..rules import dempster
from ..conditional_beliefs import set_conditional
from ..validation import as_probability_vector

__all__ = [
    "transition_models",
    "exact_predict",
    "exact_predict_by_f_total",
    "exact_correct",
    "exact_correct_by_dempster",
    "exact_update",
    "exact_filter",
    "bayes_predict",
    "bayes_correct",
    "bayes_filter",
]

#: B-chunk for the multilinear evaluation in :func:`exact_predict` (bounds memory to ~3 × 2^{n/2} × chunk floats)
_CHUNK = 4096


# --------------------------------------------------------------------------------------------
# transition models
# --------------------------------------------------------------------------------------------

TransitionModels = Mapping[Any, MassFunction] | Sequence[MassFunction] | Any


def transition_models(frame: Frame | str, transition: TransitionModels) -> list[MassFunction]:
    """The singleton-conditioned transition models m[x_{t−1}] on Θ_t (Eq. 3.3), in frame order.

    Parameters
    ----------
    frame : Frame or str
        Θ (= Θ_t = Θ_{t−1}).
    transition : mapping, sequence or FocalSetTransition
        A mapping label -> :class:`MassFunction`, a sequence of mass functions in frame order, or an
        object with a ``to_mass_functions(frame)`` method (for example
        :class:`ebf.filtering.FocalSetTransition`). Every model must be normalized and live on ``frame``.

    Returns
    -------
    list of MassFunction
        m[x] for every x in frame order.

    Raises
    ------
    EBFError
        A missing model, the wrong number of models, or a model that is not a MassFunction.
    FrameMismatchError
        A model on another frame.
    MassError
        A model with mass on ∅.

    Examples
    --------
    >>> F = Frame("ab")
    >>> len(transition_models(F, {"a": MassFunction.vacuous(F), "b": MassFunction.vacuous(F)}))
    2
    """
    frame = as_frame(frame)
    if hasattr(transition, "to_mass_functions"):
        models = list(transition.to_mass_functions(frame))
    elif isinstance(transition, Mapping):
        missing = [x for x in frame if x not in transition]
        if missing:
            raise EBFError(f"no transition model m[x](·) for x = {missing[0]!r}; give one for every element of the frame")
        models = [transition[x] for x in frame]
    elif isinstance(transition, Sequence):
        models = list(transition)
    else:
        raise EBFError(
            "transition must be a mapping label -> MassFunction, a frame-order sequence of them, a FocalSetTransition, "
            f"or a set-valued function on boolean arrays; got {type(transition).__name__}"
        )
    if len(models) != frame.n:
        raise EBFError(f"expected {frame.n} transition models (one per element of Θ_(t-1)), got {len(models)}")
    for x, m in zip(frame, models):
        if not isinstance(m, MassFunction):
            raise EBFError(f"the transition model for {x!r} is a {type(m).__name__}, expected a MassFunction")
        if m.frame != frame:
            raise FrameMismatchError(f"the transition model for {x!r} lives on {m.frame!r}, not on the filter's frame {frame!r}")
        if not m.is_normalized:
            raise MassError(f"the transition model for {x!r} has mass {m.conflict_mass} on ∅; transition models must be normalized")
    return models


def _sequence(seq: Any) -> Iterable[Any]:
    """A sequence of likelihood vectors (one per observation), checked to be iterable (not one vector's number)."""
    if isinstance(seq, (str, bytes)) or not isinstance(seq, Iterable) or np.ndim(seq) == 0 and not hasattr(seq, "__next__"):
        raise LikelihoodError(f"likelihood_sequence must be a sequence of likelihood vectors (one per observation), "
                              f"got {type(seq).__name__}")
    return seq


def _check_belief(m: Any, what: str, normalized: bool = True) -> None:
    if not isinstance(m, MassFunction):
        raise EBFError(f"the {what} must be a MassFunction, got {type(m).__name__}")
    if normalized and not m.is_normalized:
        raise MassError(f"the {what} has mass {m.conflict_mass} on ∅; evidential filtering keeps beliefs normalized (Sect. 3.3)")


def _dense_mass(values: np.ndarray, frame: Frame, exact: bool) -> MassFunction:
    """Dense m vector -> MassFunction, dropping float rounding noise of the transforms."""
    if not exact:
        # the Möbius inversion leaves rounding noise of either sign; negative noise is dropped, but
        # tiny positive masses are kept — with 2^n focal sets they add up to a visible total
        values = np.where((values < 0) & (values >= -ZERO_TOL), 0.0, values)
    return MassFunction.from_dense(frame, values, normalize=False, atol=0.0)


def _multilinear(m: np.ndarray, beta: np.ndarray) -> np.ndarray:
    """out[B] = Σ_A m[A] Π_{x∈A} beta[x, B] for every column B of ``beta`` (shape (n, C)).

    The multilinear extension of the dense vector ``m`` evaluated at C points. With A = A_H ∪ A_L
    (high and low bits), out = Σ_{A_H} P_H[A_H] ⊙ (M @ P_L) where M[A_H, A_L] = m[A] and
    P[A'] = Π_{x∈A'} beta[x] are subset-product tables; the 4^n work is one matrix product.
    """
    n, C = beta.shape
    lo = n // 2
    hi = n - lo
    exact = m.dtype == object
    M = m.reshape(1 << hi, 1 << lo)
    one = Fraction(1) if exact else 1.0
    out = np.empty(C, dtype=object if exact else float)

    def table(rows: np.ndarray) -> np.ndarray:
        P = np.full((1, rows.shape[1]), one, dtype=object if exact else float)
        for r in rows:  # bit i of A' <-> row i: appending P * beta_i sets that bit
            P = np.concatenate((P, P * r), axis=0)
        return P

    step = C if exact else _CHUNK
    # small products through einsum's own loops: OpenBLAS' multi-threading costs ~15 ms per call for
    # these sizes (|Θ| = 10–12) and would hide the algorithm's growth; BLAS wins from |Θ| = 13 on
    small = exact or n <= 12
    for s in range(0, C, step):
        b = beta[:, s:s + step]
        PL, PH = table(b[:lo]), table(b[lo:])
        inner = np.einsum("hl,lb->hb", M, PL) if small and not exact else M @ PL
        out[s:s + step] = (PH * inner).sum(axis=0)
    return out


# --------------------------------------------------------------------------------------------
# exact evidential prediction
# --------------------------------------------------------------------------------------------

def exact_predict(prior: MassFunction, transition: TransitionModels | Callable[[np.ndarray], np.ndarray]) -> MassFunction:
    """Exact evidential prediction m[z_{0:t−1}] on Θ_t (Eq. 3.6–3.7), in implicability product form.

    For singleton-conditioned transition models m[x] (mapping, sequence, or
    :class:`ebf.FocalSetTransition`), the disjunctive rule gives b[X_{t−1}](B) = Π_{x∈X_{t−1}} b[x](B)
    (Eq. 2.42, 2.61, applied to Eq. 3.3), so

        b[z_{0:t−1}](B) = Σ_{X_{t−1}} m[z_{0:t−1}](X_{t−1}) Π_{x∈X_{t−1}} b[x](B),

    evaluated for all B at once as a matrix product (O(4^n) flops in BLAS, O(2^{n/2}·chunk)
    memory), then inverted by the subset Möbius transform (Eq. 2.11). |Θ| = 16 takes well under
    a second.

    ``transition`` may instead be a *set-valued* (categorical) transition: a function ``T`` on
    boolean arrays of shape (K, n) returning the image sets, m[x] = {T({x})} with mass 1 (as the
    tracking model, Eq. 3.51). Then m[X_{t−1}] is categorical on T(X_{t−1}) = ∪_{x} T({x}) and the
    prediction is the image of the prior's focal sets — no dense vector, any frame size.

    Parameters
    ----------
    prior : MassFunction
        m[z_{0:t−1}] on Θ_{t−1} (normalized).
    transition : mapping, sequence, FocalSetTransition or callable
        The transition model, see above (Θ_t = Θ_{t−1}).

    Returns
    -------
    MassFunction
        The proposal m[z_{0:t−1}] on Θ_t (exact if the prior and the models are exact).

    Raises
    ------
    EBFError
        ``prior`` not a MassFunction; invalid models (see :func:`transition_models`).
    MassError
        A prior with mass on ∅.
    FrameTooLargeError
        A frame too large for dense 2^n vectors.
    ShapeError
        A set-valued transition returning the wrong shape or dtype.

    Examples
    --------
    The artificial model of Sect. 3.5 (Eq. 3.45–3.46) with P_min = 3/5 on a vacuous prior stays vacuous:

    >>> from fractions import Fraction as Fr
    >>> F = Frame("abc")
    >>> models = {x: MassFunction(F, {x: Fr(3, 5), "abc": Fr(2, 5)}) for x in "abc"}
    >>> exact_predict(MassFunction.vacuous(F), models)["abc"]
    Fraction(1, 1)
    """
    _check_belief(prior, "prior")
    frame = prior.frame
    if callable(transition) and not hasattr(transition, "to_mass_functions"):
        return _predict_set_valued(prior, transition)
    models = transition_models(frame, transition)
    exact = prior.exact and all(m.exact for m in models)
    T.check_dense_size(frame.n, exact)
    p = prior if exact else prior.to_float()
    beta = np.stack([(m if exact else m.to_float()).to_dense("b") for m in models])  # (n, 2^n): b[x](B)
    b_pred = _multilinear(p.to_dense("m"), beta)
    return _dense_mass(T.subset_mobius(b_pred), frame, exact)


def _predict_set_valued(prior: MassFunction, transition: Callable) -> MassFunction:
    """Image of the prior's focal sets under a categorical transition (Eq. 3.6 with m[X](T(X)) = 1)."""
    n = prior.frame.n
    sets = masks_to_bool(prior.masks, n)
    image = np.asarray(transition(sets))
    if image.shape != sets.shape or image.dtype != bool:
        raise EBFError(
            f"a set-valued transition must map a boolean (K, {n}) array to a boolean array of the same shape; "
            f"got {image.dtype} {image.shape}"
        )
    if not image.any(axis=1).all():
        raise EBFError("the set-valued transition mapped a non-empty set to ∅; every m[x] must be normalized")
    masks = bool_to_masks(image).astype(mask_dtype(n))
    return MassFunction._from_arrays(prior.frame, masks, prior.masses.copy(), prior.exact)


def exact_predict_by_f_total(prior: MassFunction, transition: TransitionModels) -> MassFunction:
    """Eq. (3.6)–(3.7) literally: Σ_{X_{t−1}} m(X_{t−1}) m[X_{t−1}], with m[X_{t−1}] by Eq. (3.3).

    The transition model for each prior focal set is the disjunctive combination of the singleton
    models (:func:`ebf.set_conditional`, Eq. 2.59–2.60). Exponential; the oracle for :func:`exact_predict`.

    Parameters
    ----------
    prior : MassFunction
        m[z_{0:t−1}] on Θ_{t−1} (normalized).
    transition : mapping, sequence or FocalSetTransition
        The singleton models (see :func:`transition_models`).

    Returns
    -------
    MassFunction
        The proposal, equal to :func:`exact_predict`'s.

    Raises
    ------
    EBFError, MassError, FrameMismatchError
        As :func:`exact_predict`.

    Examples
    --------
    >>> F = Frame("ab")
    >>> stay = [MassFunction(F, {x: 1}) for x in "ab"]
    >>> exact_predict_by_f_total(MassFunction(F, {"a": 1}), stay)["a"]
    Fraction(1, 1)
    """
    _check_belief(prior, "prior")
    frame = prior.frame
    models = transition_models(frame, transition)
    by_label = dict(zip(frame.labels, models))
    exact = prior.exact and all(m.exact for m in models)
    masks, values = [], []
    for A, w in prior.items():
        cond = set_conditional(by_label, list(A))
        masks.append(cond.masks)
        values.append(cond.masses * (w if exact else float(w)))
    if not exact:
        values = [v.astype(float) for v in values]
    return MassFunction._from_arrays(frame, np.concatenate(masks), np.concatenate(values), exact)


# --------------------------------------------------------------------------------------------
# exact evidential correction
# --------------------------------------------------------------------------------------------

def exact_correct(proposal: MassFunction, likelihoods: ArrayLike | Mapping[Any, Any]) -> MassFunction:
    """Exact evidential correction m[z_{0:t}] = m[z_{0:t−1}] ⊕ m[z_t] (Eq. 3.8–3.10).

    m[z_t] is the GBT belief of the likelihoods l(x) = pl[x](z_t) (Eq. 3.9); the combination is done
    in commonality form, q[z_{0:t}](A) ∝ q[z_{0:t−1}](A) Π_{x∈A} l(x) (Eq. 2.36, 2.73), one O(n·2^n)
    pass — this is :func:`ebf.gbt_posterior`.

    The same computation as :func:`ebf.gbt_posterior`, done here on the dense vectors so that the
    Möbius inversion's rounding noise (|m| ~ 1e-15 of either sign) is cleaned up as in
    :func:`exact_predict` rather than rejected as a negative mass.

    Parameters
    ----------
    proposal : MassFunction
        m[z_{0:t−1}] on Θ_t.
    likelihoods : array_like or mapping
        l(x) = pl[x](z_t) in [0, 1] for every x (frame order, or label -> value); ints/Fractions
        with an exact proposal give an exact result.

    Returns
    -------
    MassFunction
        The normalized posterior m[z_{0:t}].

    Raises
    ------
    LikelihoodError
        Likelihoods outside [0, 1], NaN, or the wrong number of them.
    TotalConflictError
        If z_t is impossible under every focal set of the proposal.
    FrameTooLargeError
        A frame too large for dense 2^n vectors.

    Examples
    --------
    >>> F = Frame("ab")
    >>> exact_correct(MassFunction.vacuous(F), [1, 0])["a"]
    Fraction(1, 1)
    """
    _check_belief(proposal, "proposal", normalized=False)
    frame = proposal.frame
    lik = likelihood_vector(frame, likelihoods)
    exact = proposal.exact and lik.dtype == object
    p = proposal if exact else proposal.to_float()
    if not exact:
        lik = lik.astype(float)
    one = Fraction(1) if exact else 1.0
    q_z = T.dense_zeros(frame.n, exact) + one  # q[z](A) = Π_{x∈A} l(x) (Eq. 2.73, unnormalized)
    q_z[[1 << i for i in range(frame.n)]] = lik
    q_z = T.subset_zeta_mul(q_z)
    post = T.superset_mobius(p.to_dense("q") * q_z)  # Eq. (2.36): the product of commonalities
    post[0] = 0 * one  # the conflict, removed by Dempster's normalization
    if not exact:
        post = np.where((post < 0) & (post >= -ZERO_TOL), 0.0, post)
    total = post.sum()
    if total <= 0:
        raise TotalConflictError(
            "the observation z_t is impossible under every focal set of the proposal (total conflict); "
            "the evidential filter cannot be normalized — check the likelihoods, or re-seed the belief"
        )
    return _dense_mass(post / total, frame, exact)


def exact_correct_by_dempster(proposal: MassFunction, likelihoods: ArrayLike | Mapping[Any, Any]) -> MassFunction:
    """Eq. (3.10) literally: Dempster's rule of the proposal and the GBT mass function m[z_t] (Eq. 3.9).

    Parameters
    ----------
    proposal : MassFunction
        m[z_{0:t−1}] on Θ_t.
    likelihoods : array_like or mapping
        l(x) = pl[x](z_t), as in :func:`exact_correct`.

    Returns
    -------
    MassFunction
        The posterior, equal to :func:`exact_correct`'s (the oracle).

    Raises
    ------
    LikelihoodError, TotalConflictError
        As :func:`exact_correct`.

    Examples
    --------
    >>> F = Frame("ab")
    >>> exact_correct_by_dempster(MassFunction.vacuous(F), [1, 0])["a"]
    Fraction(1, 1)
    """
    _check_belief(proposal, "proposal", normalized=False)
    return dempster(proposal, gbt(proposal.frame, likelihoods))


def exact_update(prior: MassFunction, transition: TransitionModels | Callable[[np.ndarray], np.ndarray],
                 likelihoods: ArrayLike | Mapping[Any, Any]) -> MassFunction:
    """One exact update: :func:`exact_predict` (Eq. 3.6–3.7), then :func:`exact_correct` (Eq. 3.8–3.10).

    Parameters
    ----------
    prior : MassFunction
        m[z_{0:t−1}] on Θ_{t−1} (normalized).
    transition : mapping, sequence, FocalSetTransition or callable
        As in :func:`exact_predict`.
    likelihoods : array_like or mapping
        l(x) = pl[x](z_t), as in :func:`exact_correct`.

    Returns
    -------
    MassFunction
        m[z_{0:t}].

    Raises
    ------
    EBFError
        As :func:`exact_predict` and :func:`exact_correct`.
    """
    return exact_correct(exact_predict(prior, transition), likelihoods)


def exact_filter(prior: MassFunction, transition: TransitionModels | Callable[[np.ndarray], np.ndarray],
                 likelihood_sequence: Iterable[ArrayLike]) -> list[MassFunction]:
    """Run the exact evidential filter over a sequence of observations (their likelihood vectors).

    Parameters
    ----------
    prior : MassFunction
        m[z_0] (e.g. vacuous).
    transition : mapping, sequence, FocalSetTransition or callable
        As in :func:`exact_predict`.
    likelihood_sequence : iterable of array_like
        l_t(x) = pl[x](z_t) for t = 1, 2, ...

    Returns
    -------
    list of MassFunction
        The posterior m[z_{0:t}] after every update (prediction followed by correction).

    Raises
    ------
    EBFError
        As :func:`exact_update`.
    """
    out, m = [], prior
    for lik in _sequence(likelihood_sequence):
        m = exact_update(m, transition, lik)
        out.append(m)
    return out


# --------------------------------------------------------------------------------------------
# the Bayesian filter
# --------------------------------------------------------------------------------------------

def _as_prob(p: ArrayLike, what: str) -> np.ndarray:
    """``p`` as a probability array (any shape) summing to 1: float, or an object array of Fractions.

    Floats must be finite, non-negative and sum to 1 within 1e-9; exact values (int/Fraction) must
    be non-negative and sum to exactly 1. Raises :class:`ebf.MassError` otherwise.
    """
    arr = np.asarray(p)
    if arr.dtype == object:
        vals = arr.ravel().tolist()
        if not all(isinstance(v, Rational) and not isinstance(v, bool) for v in vals):
            raise MassError(f"the {what} must be numbers (an object array must hold ints or Fractions)")
        if not vals or any(v < 0 for v in vals) or sum(vals) != 1:
            raise MassError(f"the {what} must be non-negative and sum to exactly 1 (got a sum of {sum(vals)})")
        return np.array([Fraction(v) for v in vals], dtype=object).reshape(arr.shape)
    if arr.ndim == 0:
        raise MassError(f"the {what} must be an array of probabilities, got a scalar")
    return as_probability_vector(arr.reshape(-1), f"the {what}").reshape(arr.shape)


def _as_transition_matrix(P: ArrayLike, n: int) -> np.ndarray:
    """A row-stochastic (n, n) matrix P[x_{t−1}, x_t] (Eq. 3.11): float, or an object array of Fractions."""
    M = np.asarray(P)
    if M.ndim != 2 or M.shape != (n, n):
        raise ShapeError(f"the transition matrix must have shape ({n}, {n}) (one row per previous state), got {M.shape}")
    if M.dtype == object:
        for i, row in enumerate(M):
            _as_prob(row, f"transition probabilities P(x_t | x_(t-1) = {i})")
        return M
    return as_probability_vector(M, "the transition matrix's rows P(x_t | x_(t-1))", axis=1)


def _as_bayes_likelihoods(likelihoods: ArrayLike, shape: tuple) -> np.ndarray:
    """P(z_t | x_t) for every state: finite, non-negative, of the probabilities' shape; floats scaled to max 1."""
    lik = np.asarray(likelihoods)
    if lik.dtype == object:
        vals = lik.ravel().tolist()
        if not all(isinstance(v, Rational) and not isinstance(v, bool) for v in vals) or any(v < 0 for v in vals):
            raise LikelihoodError("likelihoods P(z_t | x_t) must be non-negative numbers (ints or Fractions in an object array)")
    else:
        if lik.dtype == bool or lik.dtype.kind not in "iuf":
            raise LikelihoodError(f"likelihoods P(z_t | x_t) must be real numbers, got dtype {lik.dtype}")
        lik = lik.astype(float)
        if not np.all(np.isfinite(lik)) or (lik < 0).any():
            raise LikelihoodError("likelihoods P(z_t | x_t) must be finite and non-negative (a density is fine; NaN, inf "
                                  "and negative values are not)")
        top = lik.max(initial=0.0)
        if top > 0:
            lik = lik / top  # only ratios matter (Eq. 3.14); the scaling keeps p * l from overflowing or underflowing
    if lik.shape != tuple(shape):
        raise LikelihoodError(f"likelihoods have shape {lik.shape}, the probabilities {tuple(shape)}: give one per state")
    return lik


def bayes_predict(p: ArrayLike, transition: ArrayLike | Callable[[np.ndarray], np.ndarray]) -> np.ndarray:
    """Bayesian prediction P(x_t | z_{0:t−1}) = Σ_{x_{t−1}} P(x_{t−1} | z_{0:t−1}) P(x_t | x_{t−1}) (Eq. 3.11).

    Parameters
    ----------
    p : array_like
        The prior probability vector, summing to 1 (any shape for a callable transition; 1-d for a
        matrix). Object arrays of Fractions give exact results.
    transition : (n, n) array, scipy.sparse matrix, or callable
        Row-stochastic matrix ``P[x_{t−1}, x_t]`` (every row sums to 1), or a function mapping a
        probability array to the predicted one (the fast path for structured models, e.g. the grid
        motion model of Eq. 3.49); its result is checked to be a probability array of ``p``'s shape.

    Returns
    -------
    numpy.ndarray
        The predicted probabilities, of ``p``'s shape.

    Raises
    ------
    MassError
        ``p`` or a row of the transition matrix is not a probability vector (NaN, negative, or a
        sum other than 1), or a callable transition returned one.
    ShapeError
        A transition matrix of the wrong shape, or a callable returning the wrong shape.

    Examples
    --------
    >>> bayes_predict([1.0, 0.0], [[0.9, 0.1], [0.2, 0.8]])
    array([0.9, 0.1])
    """
    p = _as_prob(p, "prior probabilities")
    if callable(transition):
        out = np.asarray(transition(p))
        if out.shape != p.shape:
            raise ShapeError(f"the transition function returned shape {out.shape}, expected {p.shape}")
        return _as_prob(out, "probabilities returned by the transition function")
    if hasattr(transition, "tocsr"):  # scipy.sparse
        if transition.shape != (p.size, p.size):
            raise ShapeError(f"the transition matrix must have shape ({p.size}, {p.size}), got {transition.shape}")
        csr = transition.tocsr()
        if not np.all(np.isfinite(csr.data)) or (csr.data < 0).any():
            raise MassError("the transition matrix's entries must be finite and non-negative")
        sums = np.asarray(csr.sum(axis=1)).ravel()
        if np.abs(sums - 1).max(initial=0.0) > 1e-9:
            raise MassError("every row of the transition matrix must sum to 1 (P(x_t | x_(t-1)) is a distribution); "
                            f"a row sums to {sums[np.argmax(np.abs(sums - 1))]:.6g}")
        return np.asarray(csr.T @ p.astype(float))
    if p.ndim != 1:
        raise ShapeError(f"with a transition matrix the probabilities must be a 1-d vector, got shape {p.shape}")
    P = _as_transition_matrix(transition, p.size)
    if p.dtype == object and P.dtype != object:
        p = p.astype(float)
    return p @ P


def bayes_correct(p: ArrayLike, likelihoods: ArrayLike) -> np.ndarray:
    """Bayesian correction P(x_t | z_{0:t}) ∝ P(z_t | x_t) P(x_t | z_{0:t−1}) (Eq. 3.14).

    Likelihoods need not sum to 1 (only ratios matter, which is why the plausibility (3.52) can be
    used as a likelihood, Sect. 3.6); float likelihoods are divided by their maximum first.

    Parameters
    ----------
    p : array_like
        The predicted probabilities (any shape, summing to 1); an object array of Fractions with
        exact likelihoods gives an exact result.
    likelihoods : array_like
        P(z_t | x_t) ≥ 0 for every state, of ``p``'s shape.

    Returns
    -------
    numpy.ndarray
        The posterior probabilities, of ``p``'s shape, summing to 1.

    Raises
    ------
    MassError
        ``p`` is not a probability array.
    LikelihoodError
        NaN, inf, negative or non-numeric likelihoods, or the wrong shape.
    TotalConflictError
        The observation has likelihood 0 under every state with positive probability.

    Examples
    --------
    >>> bayes_correct([0.5, 0.5], [0.3, 0.1])
    array([0.75, 0.25])
    """
    p = _as_prob(p, "predicted probabilities")
    lik = _as_bayes_likelihoods(likelihoods, p.shape)
    if p.dtype == object and lik.dtype != object:
        p = p.astype(float)
    post = p * lik
    total = post.sum()
    if total == 0:
        raise TotalConflictError("the observation has likelihood 0 under every state with positive probability")
    return post / total


def bayes_filter(prior: ArrayLike, transition: ArrayLike | Callable[[np.ndarray], np.ndarray],
                 likelihood_sequence: Iterable[ArrayLike]) -> list[np.ndarray]:
    """Run the Bayesian filter (Eq. 3.11, 3.14): :func:`bayes_predict` then :func:`bayes_correct` per observation.

    Parameters
    ----------
    prior : array_like
        P(x_0), summing to 1.
    transition : (n, n) array, scipy.sparse matrix, or callable
        As in :func:`bayes_predict`.
    likelihood_sequence : iterable of array_like
        P(z_t | x_t) for t = 1, 2, ...

    Returns
    -------
    list of numpy.ndarray
        The posterior after every update.

    Raises
    ------
    MassError, ShapeError, LikelihoodError, TotalConflictError
        As :func:`bayes_predict` and :func:`bayes_correct`.
    """
    out, p = [], _as_prob(prior, "prior probabilities")
    for lik in _sequence(likelihood_sequence):
        p = bayes_correct(bayes_predict(p, transition), lik)
        out.append(p)
    return out
