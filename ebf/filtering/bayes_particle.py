"""A Bayesian (probabilistic) SIR particle filter on a discrete state space, for comparison (thesis Sect. 3.6).

Particles are K state indices (an int array, flat index into the state array); the filter is the
sequential importance resampling scheme of Gordon et al. (1993) for the Bayesian filter of
Eq. (3.11) and (3.14): sample each particle's successor from P(x_t | x_{t−1}), weight it by the
likelihood P(z_t | x_t), resample. The resampler is the same as the evidential filter's
(:func:`ebf.resample`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..errors import LikelihoodError, ShapeError, SubsetError, TotalConflictError
from ..samples import resample
from ..validation import as_probability_vector, check_count, check_index, check_rng

__all__ = ["bpf_predict", "bpf_correct", "bpf_update", "particle_distribution"]

Sampler = Callable[[np.ndarray, np.random.Generator], np.ndarray]


def _as_particles(particles: ArrayLike, n_states: int | None = None) -> np.ndarray:
    """Particles as a non-empty int array of state indices (in [0, n_states) when that is known)."""
    x = np.asarray(particles)
    if x.dtype == bool or x.dtype.kind not in "iu":
        raise SubsetError(f"particles must be integer state indices, got dtype {x.dtype}")
    if x.ndim == 0 or x.size == 0:
        raise ShapeError(f"particles must be a non-empty array of state indices (K >= 1), got shape {x.shape}")
    if n_states is not None:
        check_index(x, n_states, "particles (state indices)")
    return x.astype(np.int64, copy=False)


def bpf_predict(particles: ArrayLike, transition: ArrayLike | Sampler, rng: np.random.Generator) -> np.ndarray:
    """Draw x_t^{[k]} ~ P(x_t | x_{t−1}^{[k]}) for every particle (the sampling form of Eq. 3.11).

    Parameters
    ----------
    particles : int array (K,) or any shape
        State indices x_{t−1}^{[k]}, K ≥ 1.
    transition : (n, n) array or callable
        A row-stochastic matrix P[x_{t−1}, x_t] (every row sums to 1), or a function
        ``(particles, rng) -> particles`` for structured models (e.g. the grid motion of
        Eq. 3.48–3.49), whose result must be integer indices of the same shape.
    rng : numpy.random.Generator
        The source of randomness.

    Returns
    -------
    numpy.ndarray
        The predicted particles, same shape.

    Raises
    ------
    SubsetError
        Particles that are not integer indices of the matrix's states.
    ShapeError
        No particles, a non-square matrix, or a sampler returning the wrong shape.
    MassError
        A row of the matrix that is not a probability vector.
    RandomStateError
        No Generator.

    Examples
    --------
    >>> import numpy as np
    >>> bpf_predict(np.array([0, 1]), np.eye(2), np.random.default_rng(0))
    array([0, 1])
    """
    check_rng(rng)
    if callable(transition):
        x = _as_particles(particles)
        out = np.asarray(transition(x, rng))
        if out.shape != x.shape:
            raise ShapeError(f"the transition sampler returned shape {out.shape}, expected {x.shape}")
        if out.dtype == bool or out.dtype.kind not in "iu":
            raise SubsetError(f"the transition sampler must return integer state indices, got dtype {out.dtype}")
        return out
    P = np.asarray(transition)
    if P.ndim != 2 or P.shape[0] != P.shape[1] or P.shape[0] == 0:
        raise ShapeError(f"the transition matrix must be square (n, n), got shape {P.shape}")
    P = as_probability_vector(P, "the transition matrix's rows P(x_t | x_(t-1))", axis=1)
    x = _as_particles(particles, P.shape[0])
    cum = np.cumsum(P[x], axis=-1)
    cum[..., -1] = np.inf
    return (rng.random(x.shape)[..., None] >= cum).sum(axis=-1)


def bpf_correct(particles: ArrayLike, likelihoods: ArrayLike, rng: np.random.Generator, *,
                method: str = "multinomial") -> np.ndarray:
    """Weight every particle by P(z_t | x_t^{[k]}) (Eq. 3.14) and resample K particles.

    Parameters
    ----------
    particles : int array (K,)
        State indices into the (flattened) likelihood array, K ≥ 1.
    likelihoods : array_like
        P(z_t | x) ≥ 0 for every state (any shape; flattened), finite; need not sum to 1.
    rng : numpy.random.Generator
        The source of randomness.
    method : {"multinomial", "systematic"}
        The resampler (:func:`ebf.resample`).

    Returns
    -------
    numpy.ndarray
        K resampled particles.

    Raises
    ------
    LikelihoodError
        NaN, inf or negative likelihoods.
    SubsetError
        Particles outside the states.
    ShapeError
        No particles.
    TotalConflictError
        Every particle has likelihood 0 (particle deprivation).
    OptionError
        An unknown ``method``.
    """
    check_rng(rng)
    raw = np.asarray(likelihoods)
    if raw.dtype == bool or raw.dtype.kind not in "iuf":
        raise LikelihoodError(f"likelihoods must be real numbers, got dtype {raw.dtype}")
    lik = raw.astype(float).ravel()
    if not np.all(np.isfinite(lik)) or (lik < 0).any():
        raise LikelihoodError("likelihoods must be finite and non-negative")
    x = _as_particles(particles, lik.size)
    w = lik[x]
    if w.max() <= 0:
        raise TotalConflictError("every particle has likelihood 0: the filter has lost the target (particle deprivation)")
    return x[resample(w.ravel(), x.size, rng, method)].reshape(x.shape)


def bpf_update(particles: ArrayLike, transition: ArrayLike | Sampler, likelihoods: ArrayLike,
               rng: np.random.Generator, **kwargs: Any) -> np.ndarray:
    """One SIR update: :func:`bpf_predict` then :func:`bpf_correct`.

    Parameters
    ----------
    particles, transition, likelihoods, rng
        As in :func:`bpf_predict` and :func:`bpf_correct`.
    **kwargs
        Passed to :func:`bpf_correct` (``method``).

    Returns
    -------
    numpy.ndarray
        The K updated particles.

    Raises
    ------
    EBFError
        As :func:`bpf_predict` and :func:`bpf_correct`.
    """
    return bpf_correct(bpf_predict(particles, transition, rng), likelihoods, rng, **kwargs)


def particle_distribution(particles: ArrayLike, n_states: int) -> np.ndarray:
    """The empirical distribution of the particles over the n states (relative frequencies).

    Parameters
    ----------
    particles : int array
        K ≥ 1 state indices in [0, n_states).
    n_states : int
        Number of states n ≥ 1.

    Returns
    -------
    numpy.ndarray
        (n_states,) frequencies summing to 1.

    Raises
    ------
    SubsetError
        Particles outside [0, n_states) or not integers.
    ShapeError
        No particles.
    EBFError
        ``n_states`` not a positive integer.

    Examples
    --------
    >>> particle_distribution([0, 2, 2, 2], 3)
    array([0.25, 0.  , 0.75])
    """
    n_states = check_count(n_states, "n_states", minimum=1)
    if n_states > 10**9:
        raise ShapeError(f"n_states = {n_states} states would not fit in memory")
    x = _as_particles(particles, n_states).ravel()
    return np.bincount(x, minlength=n_states) / x.size
