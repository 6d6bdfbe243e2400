"""A Bayesian (probabilistic) SIR particle filter on a discrete state space, for comparison (thesis Sect. 3.6).

Particles are K state indices (an int array, flat index into the state array); the filter is the
sequential importance resampling scheme of Gordon et al. (1993) for the Bayesian filter of
Eq. (3.11) and (3.14): sample each particle's successor from P(x_t | x_{t−1}), weight it by the
likelihood P(z_t | x_t), resample. The resampler is the same as the evidential filter's
(:func:`ebf.resample`).
"""

from __future__ import annotations


import numpy as np

from ..errors import EBFError, LikelihoodError, TotalConflictError
from ..samples import resample
from ..validation import check_rng

__all__ = ["bpf_predict", "bpf_correct", "bpf_update", "particle_distribution"]


def bpf_predict(particles: np.ndarray, transition, rng: np.random.Generator) -> np.ndarray:
    """Draw x_t^{[k]} ~ P(x_t | x_{t−1}^{[k]}) for every particle (the sampling form of Eq. 3.11).

    ``transition`` is a row-stochastic (n, n) matrix, or a function ``(particles, rng) -> particles``
    for structured models (e.g. the grid motion of Eq. 3.48–3.49).
    """
    check_rng(rng)
    x = np.asarray(particles)
    if not np.issubdtype(x.dtype, np.integer):
        raise EBFError(f"particles must be integer state indices, got dtype {x.dtype}")
    if callable(transition):
        out = np.asarray(transition(x, rng))
        if out.shape != x.shape:
            raise EBFError(f"the transition sampler returned shape {out.shape}, expected {x.shape}")
        return out
    P = np.asarray(transition, dtype=float)
    if P.ndim != 2 or P.shape[0] != P.shape[1]:
        raise EBFError(f"the transition matrix must be square, got shape {P.shape}")
    cum = np.cumsum(P[x], axis=1)
    cum[:, -1] = np.inf
    return (rng.random(x.size)[:, None] >= cum).sum(axis=1).reshape(x.shape)


def bpf_correct(particles: np.ndarray, likelihoods, rng: np.random.Generator, *, method: str = "multinomial") -> np.ndarray:
    """Weight every particle by P(z_t | x_t^{[k]}) (Eq. 3.14) and resample K particles.

    Raises :class:`ebf.TotalConflictError` if every particle has likelihood 0 (particle deprivation).
    """
    check_rng(rng)
    x = np.asarray(particles)
    lik = np.asarray(likelihoods, dtype=float).ravel()
    if not np.all((lik >= 0) & np.isfinite(lik)):
        raise LikelihoodError("likelihoods must be finite and non-negative")
    w = lik[x]
    if w.sum() <= 0:
        raise TotalConflictError("every particle has likelihood 0: the filter has lost the target (particle deprivation)")
    return x[resample(w, x.size, rng, method)]


def bpf_update(particles: np.ndarray, transition, likelihoods, rng: np.random.Generator, **kwargs) -> np.ndarray:
    """One SIR update: :func:`bpf_predict` then :func:`bpf_correct`."""
    return bpf_correct(bpf_predict(particles, transition, rng), likelihoods, rng, **kwargs)


def particle_distribution(particles: np.ndarray, n_states: int) -> np.ndarray:
    """The empirical distribution of the particles over the n states (relative frequencies)."""
    x = np.asarray(particles).ravel()
    return np.bincount(x, minlength=n_states) / x.size
