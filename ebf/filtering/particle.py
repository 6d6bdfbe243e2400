"""The evidential particle filter (thesis Sect. 3.4–3.5, Fig. 3.2–3.7, Eq. 3.19–3.44).

The filter's two steps on focal-set samples (the representation and the estimators are in
:mod:`ebf.samples`):

* **Prediction** (Fig. 3.2, Eq. 3.19, derivation 3.26–3.31): every element x of every sample draws a
  focal set from m[x](·) and the draws are united (the disjunctive rule). Two interfaces:
  :class:`FocalSetTransition` (general: per element, focal sets and masses) and a set-valued fast
  path, a function on boolean arrays for categorical transitions (Eq. 3.51 is a dilation on the grid).
* **Correction** (Sect. 3.4.2; the pseudocode of Fig. 3.4 is missing from the text — the section and
  the derivation 3.32–3.36 define it): each proposal sample X̂ gets the importance weight
  pl[z](X̂) ∝ 1 − Π_{x∈X̂} (1 − l(x)) (Eq. 3.21–3.22) and a compatible sample X̃ ⊆ X̂ drawn from
  m[z, X̂] (Eq. 3.23, whose second product runs over X̂ \\ X̃), then the weighted set is resampled
  (multinomial as in the thesis, or systematic). Zero-weight samples are dropped; if all weights are
  0 the update raises, or re-seeds with vacuous samples (Θ) as Sect. 3.7 suggests.

Costs are O(K·|Θ|) per step (Sect. 3.5). Randomness only through an explicit ``rng``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
import scipy.sparse as sp
from numpy.typing import ArrayLike

from ..errors import EBFError, FrameMismatchError, MassError, ShapeError, SubsetError, TotalConflictError
from ..frame import Frame, bool_to_masks, masks_to_bool, mask_dtype
from ..mass import MassFunction, as_frame
from ..samples import (MemberTable, as_sample_matrix, checked_likelihoods, draw_compatible, resample,
                       unique_rows)
from ..validation import check_count, check_option, check_rng

SetValuedTransition = Callable[[np.ndarray], np.ndarray]

__all__ = ["FocalSetTransition", "epf_predict", "epf_correct", "epf_update"]


class FocalSetTransition:
    """Singleton-conditioned transition models m[x](·) for every x ∈ Θ as focal sets and masses (Eq. 3.3, 3.19).

    The focal sets of all elements are stored once, in a *pool* of distinct sets (a sparse (F, |Θ|)
    matrix); element x has focal sets ``pool[index[x, j]]`` with masses ``masses[x, j]`` (rows padded
    with zero masses).

    Parameters
    ----------
    pool : (F, N) bool array or scipy.sparse matrix
        The distinct focal sets.
    index : (N, J) int array
        Pool row of the j-th focal set of element x.
    masses : (N, J) float array
        m[x](pool[index[x, j]]); every row sums to 1.

    Raises
    ------
    SubsetError
        A pool that is not a 2-d boolean (or 0/1) matrix, or index entries outside the pool.
    ShapeError
        ``index`` and ``masses`` not both of shape (N, J) with J ≥ 1.
    MassError
        Negative, NaN or non-normalized masses, or mass on an empty pool set.

    Examples
    --------
    The artificial model of Sect. 3.5 on two states: stay with 0.6, Θ with 0.4 (Eq. 3.45–3.46).

    >>> pool = np.array([[True, False], [False, True], [True, True]])
    >>> tr = FocalSetTransition(pool, [[0, 2], [1, 2]], [[0.6, 0.4], [0.6, 0.4]])
    >>> tr.n
    2
    """

    def __init__(self, pool: ArrayLike | sp.spmatrix, index: ArrayLike, masses: ArrayLike) -> None:
        if sp.issparse(pool):
            pool = sp.csr_matrix(pool)
            values = pool.data
        else:
            pool = np.asarray(pool)
            values = pool.ravel() if pool.ndim == 2 else np.zeros(0)
        if pool.ndim != 2 or pool.dtype.kind not in "biuf" or not np.all((values == 0) | (values == 1)):
            raise SubsetError(f"the pool must be a boolean (F, N) membership matrix (0/1 entries), got {pool.dtype} {pool.shape}")
        pool = sp.csr_matrix(pool, dtype=np.float32)
        pool.eliminate_zeros()  # explicit zeros of a sparse input are not members
        pool.data[:] = 1.0
        F, N = pool.shape
        if N == 0:
            raise SubsetError("the pool's sets must live on a state of at least one element")
        index = np.asarray(index)
        if index.dtype == bool or index.dtype.kind not in "iu":
            raise SubsetError(f"index must hold integer pool rows, got dtype {index.dtype}")
        index = index.astype(np.int64)
        masses = np.asarray(masses)
        if masses.dtype == bool or masses.dtype.kind not in "iuf":
            raise MassError(f"masses must be real numbers, got dtype {masses.dtype}")
        masses = masses.astype(float)
        if index.ndim != 2 or index.shape != masses.shape or index.shape[0] != N or index.shape[1] == 0:
            raise ShapeError(f"index and masses must both have shape (N, J) with N = {N}, J >= 1, got {index.shape} and {masses.shape}")
        if index.size and (index.min() < 0 or index.max() >= F):
            raise SubsetError(f"index entries must be rows of the pool, 0 <= index < {F}")
        if not np.all(np.isfinite(masses)) or (masses < 0).any() or np.abs(masses.sum(axis=1) - 1).max(initial=0) > 1e-9:
            raise MassError("every element's transition masses must be non-negative and sum to 1 (Eq. 3.19)")
        sizes = np.diff(pool.indptr)
        used = np.unique(index[masses > 0])
        if (sizes[used] == 0).any():
            raise MassError("a transition model puts mass on ∅; transition models must be normalized")
        self.pool, self.index, self.masses = pool, index, masses
        self.n = N
        self._full = sizes == N  # pool sets equal to Θ: a sample drawing one becomes Θ at once
        self._cum = np.cumsum(masses, axis=1)
        self._cum[:, -1] = np.inf  # a draw u < 1 always lands in a column, whatever the rounding

    @classmethod
    def from_mass_functions(cls, frame: Frame | str, models: Mapping[Any, MassFunction] | Sequence[MassFunction]
                            ) -> "FocalSetTransition":
        """From singleton-conditioned mass functions (mapping label -> MassFunction or frame-order sequence).

        Parameters
        ----------
        frame : Frame or str
            Θ (= Θ_t = Θ_{t−1}).
        models : mapping or sequence of MassFunction
            m[x] for every x, normalized, on ``frame`` (:func:`ebf.filtering.transition_models`).

        Returns
        -------
        FocalSetTransition

        Raises
        ------
        EBFError
            As :func:`ebf.filtering.transition_models`.
        """
        from .exact import transition_models
        frame = as_frame(frame)
        ms = transition_models(frame, models)
        all_masks = np.concatenate([m.masks for m in ms])
        uniq, inverse = np.unique(all_masks, return_inverse=True)
        J = max(len(m) for m in ms)
        index = np.zeros((frame.n, J), dtype=np.int64)
        masses = np.zeros((frame.n, J))
        pos = 0
        for x, m in enumerate(ms):
            index[x, : len(m)] = inverse[pos : pos + len(m)]
            masses[x, : len(m)] = m.masses.astype(float)
            pos += len(m)
        return cls(masks_to_bool(uniq, frame.n), index, masses)

    def to_mass_functions(self, frame: Frame | str) -> list[MassFunction]:
        """The models m[x] as float mass functions on ``frame`` (for the exact filter, small frames).

        Parameters
        ----------
        frame : Frame or str
            A frame of ``n`` elements.

        Returns
        -------
        list of MassFunction
            m[x] in frame order.

        Raises
        ------
        FrameMismatchError
            ``frame`` does not have ``n`` elements.
        """
        frame = as_frame(frame)
        if frame.n != self.n:
            raise FrameMismatchError(f"this transition is on {self.n} elements, the frame has {frame.n}")
        pool_masks = bool_to_masks(self.pool.toarray() > 0).astype(mask_dtype(frame.n))
        return [MassFunction._from_arrays(frame, pool_masks[self.index[x]], self.masses[x], False, check_sum=True)
                for x in range(self.n)]

    def __call__(self, samples: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """:func:`epf_predict` with this transition."""
        return epf_predict(samples, self, rng)


def _predict_focal(X: np.ndarray, tr: FocalSetTransition, rng: np.random.Generator) -> np.ndarray:
    K, N = X.shape
    k, x = np.nonzero(X)  # every (sample, element) pair draws a focal set of m[x] (Fig. 3.2, line 5)
    u = rng.random(k.size)
    j = (u[:, None] >= tr._cum[x]).sum(axis=1)
    f = tr.index[x, j]
    # Sect. 3.5: once a sample has drawn Θ it is Θ, and drawing a set twice adds nothing, so the union
    # costs Σ |distinct drawn sets| (linear in |Θ| per sample) instead of |Θ|² in the worst case
    full_rows = np.zeros(K, dtype=bool)
    full_rows[k[tr._full[f]]] = True
    part = ~full_rows[k]
    C = sp.csr_matrix((np.ones(int(part.sum()), dtype=np.float32), (k[part], f[part])), shape=(K, tr.pool.shape[0]))
    C.sum_duplicates()
    C.data[:] = 1.0
    U = C @ tr.pool
    out = np.zeros((K, N), dtype=bool)
    rows = np.repeat(np.arange(K), np.diff(U.indptr))
    out[rows, U.indices] = True
    out[full_rows] = True
    return out


def epf_predict(samples: np.ndarray, transition: FocalSetTransition | SetValuedTransition,
                rng: np.random.Generator | None = None) -> np.ndarray:
    """Monte-Carlo prediction step (Fig. 3.2, Eq. 3.19): proposal samples X̂_t^{[k]} = ∪_{x ∈ X_{t−1}^{[k]}} X̂_{t;x}.

    Parameters
    ----------
    samples : bool array (K, ...state)
        The prior samples X_{t−1}^{[k]}.
    transition : FocalSetTransition or callable
        General models (each element draws a focal set X̂_{t;x} ~ m[x], Eq. 3.19, and the draws are
        united), or a *set-valued* transition: a function mapping a boolean array of shape
        (K, ...state) to the image sets of the same shape, for categorical models m[x](T(x)) = 1
        (the union over x ∈ X of T(x) needs no randomness; Eq. 3.51 is of this kind).
    rng : numpy.random.Generator
        Needed for a FocalSetTransition.

    Returns
    -------
    numpy.ndarray
        Bool array of the same shape: samples of the proposal m[z_{0:t−1}] (Eq. 3.31).

    Raises
    ------
    SubsetError
        ``samples`` not a boolean (K, ...state) array.
    FrameMismatchError
        Samples on a different number of elements than the transition.
    ShapeError
        A set-valued transition returning the wrong shape or dtype.
    RandomStateError
        A FocalSetTransition without a Generator.
    EBFError
        ``transition`` of neither kind.

    Examples
    --------
    >>> step = lambda X: X | np.roll(X, 1, axis=-1)  # T(x_i) = {x_i, x_(i+1)}
    >>> epf_predict(np.array([[True, False, False]]), step)
    array([[ True,  True, False]])
    """
    X = np.asarray(samples)
    flat = as_sample_matrix(X)
    if isinstance(transition, FocalSetTransition):
        check_rng(rng)
        if flat.shape[1] != transition.n:
            raise FrameMismatchError(f"samples have {flat.shape[1]} elements, the transition {transition.n}")
        return _predict_focal(flat, transition, rng).reshape(X.shape)
    if callable(transition):
        # deterministic, so equal samples have equal images: map each distinct sample once
        first, inverse = unique_rows(flat)
        distinct = X[first]
        out = np.asarray(transition(distinct))
        if out.shape != distinct.shape or out.dtype != bool:
            raise ShapeError(f"a set-valued transition must return a boolean array of shape {distinct.shape}, "
                           f"got {out.dtype} {out.shape}")
        return out if first.size == flat.shape[0] and (first == np.arange(first.size)).all() else out[inverse]
    raise EBFError("transition must be a FocalSetTransition or a set-valued function on boolean arrays")




def epf_correct(samples: np.ndarray, likelihoods: ArrayLike, rng: np.random.Generator, *, method: str = "multinomial",
                on_total_conflict: str = "raise", K_out: int | None = None) -> np.ndarray:
    """Monte-Carlo correction step (Sect. 3.4.2 and the missing Fig. 3.4; derivation Eq. 3.33–3.36).

    For each proposal sample X̂^{[k]}: importance weight w^{[k]} = pl[z](X̂^{[k]}) (Eq. 3.21–3.22),
    samples with weight 0 dropped, a compatible sample X̃^{[k]} ~ m[z, X̂^{[k]}] (Fig. 3.6); then
    ``K_out`` (default K) samples are drawn from the weighted set {(X̃^{[k]}, w^{[k]})}.
    The result is distributed as m[z_{0:t−1}] ⊕ m[z_t] (Eq. 3.36).

    Parameters
    ----------
    samples : bool array (K, ...state)
        Proposal samples.
    likelihoods : array
        l(x) = pl[x](z_t) for every state element (flattened order or the state shape).
    rng : numpy.random.Generator
    method : {"multinomial", "systematic"}
        Resampling scheme (see :func:`resample`).
    on_total_conflict : {"raise", "vacuous"}
        What to do if every weight is 0 (no sample is compatible with z_t, e.g. particle deprivation):
        raise :class:`ebf.TotalConflictError`, or re-seed every proposal with Θ and correct those
        (the vacuous samples of Sect. 3.7, which always contain the true state).
    K_out : int, optional
        Number of output samples (default: as many as the input; 0 gives an empty set).

    Returns
    -------
    numpy.ndarray
        Bool array (K_out, ...state): samples of m[z_{0:t−1}] ⊕ m[z_t].

    Raises
    ------
    SubsetError
        ``samples`` not a boolean (K, ...state) array.
    ShapeError
        No samples (K = 0): there is nothing to correct, nor to re-seed (the size of the vacuous set
        is the number of samples).
    LikelihoodError
        Wrong count, NaN or values outside [0, 1].
    TotalConflictError
        Every weight is 0 and ``on_total_conflict="raise"``, or every likelihood is 0 (then even Θ
        is incompatible with z_t).
    OptionError
        An unknown ``method`` or ``on_total_conflict``.
    RandomStateError
        No Generator.

    Examples
    --------
    >>> X = np.ones((4, 3), dtype=bool)  # vacuous prior
    >>> Y = epf_correct(X, [1.0, 0.0, 0.0], np.random.default_rng(0))  # the sensor rules out x1, x2
    >>> Y.tolist() == [[True, False, False]] * 4
    True
    """
    check_rng(rng)
    check_option(method, ("multinomial", "systematic"), "method")
    check_option(on_total_conflict, ("raise", "vacuous"), "on_total_conflict")
    if K_out is not None:
        K_out = check_count(K_out, "K_out (the number of output samples)")
        if K_out > 10**8:
            raise ShapeError(f"K_out = {K_out} output samples would not fit in memory")
    X = np.asarray(samples)
    flat = as_sample_matrix(X)
    K, N = flat.shape
    lik = checked_likelihoods(likelihoods, N)
    if K == 0:
        raise ShapeError("epf_correct got no samples (K = 0); the evidential particle filter needs K >= 1 "
                         "(start from ebf.vacuous_samples(K, state_shape))")
    first, inverse = unique_rows(flat)
    unique = flat[first]
    table = MemberTable.shared(unique, lik, inverse)
    logw = table.log_weights()
    ok = np.flatnonzero(np.isfinite(logw))
    if ok.size == 0:
        if on_total_conflict == "vacuous" and (lik > 0).any():
            unique = np.ones((1, N), dtype=bool)
            table = MemberTable.shared(unique, lik, np.zeros(K, dtype=np.intp))
            logw = table.log_weights()
            ok = np.arange(K)
        else:
            raise TotalConflictError(
                "every proposal sample has importance weight pl[z](X̂) = 0: the observation contradicts all samples; "
                "use on_total_conflict='vacuous' to re-seed with Θ (Sect. 3.7) or more samples"
            )
    compatible = draw_compatible(table if ok.size == K else table.subset(ok), unique, lik[None], rng)
    w = np.exp(logw[ok] - logw[ok].max())
    idx = resample(w, K if K_out is None else K_out, rng, method)
    return compatible[idx].reshape((idx.size, *X.shape[1:]))


def epf_update(samples: np.ndarray, transition: FocalSetTransition | SetValuedTransition, likelihoods: ArrayLike,
               rng: np.random.Generator, **kwargs: Any) -> np.ndarray:
    """One evidential particle filter update: :func:`epf_predict` then :func:`epf_correct` (Fig. 3.2, Sect. 3.4.2).

    Parameters
    ----------
    samples : bool array (K, ...state)
        The prior samples X_{t−1}^{[k]}.
    transition : FocalSetTransition or callable
        As in :func:`epf_predict`.
    likelihoods : array_like
        l(x) = pl[x](z_t), as in :func:`epf_correct`.
    rng : numpy.random.Generator
        The source of randomness.
    **kwargs
        ``method``, ``on_total_conflict``, ``size`` of :func:`epf_correct`.

    Returns
    -------
    numpy.ndarray
        The posterior samples.

    Raises
    ------
    EBFError
        As :func:`epf_predict` and :func:`epf_correct`.
    """
    return epf_correct(epf_predict(samples, transition, rng), likelihoods, rng, **kwargs)


