"""The evidential particle filter (thesis Sect. 3.4–3.5, Fig. 3.2–3.7, Eq. 3.19–3.44).

A belief m[z_{0:t}] on a big frame Θ is represented by K focal-set samples X^{[k]} ⊆ Θ: a boolean
array of shape (K, |Θ|), or a structured reshape of it such as (K, 4, 100, 100) for the tracking
grid of Sect. 3.6 (the trailing axes are the state; every function here flattens them). The relative
frequency of a set among the samples estimates its mass. Nothing ever enumerates 2^|Θ|.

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
* **compatible_sample** (Fig. 3.6, 3.7, Eq. 3.23–3.25, derivation 3.32, 3.37–3.44): the first included element c is drawn
  from its exact law P(c = i) = l_i Π_{j<i}(1 − l_j) / (1 − Π_j (1 − l_j)), then every later element
  independently with probability l(x). This is the same distribution as the element-by-element loop
  of Fig. 3.6 (Eq. 3.43–3.44) but vectorised over samples and elements, with the products as
  cumulative sums of log(1 − l) — no underflow with 40 000 elements and likelihoods near 0.
* **Estimators**: mass, bel and pl of a set, marginal (singleton) plausibilities, pignistic
  probabilities, projections onto some axes of a structured state (Eq. 2.50), and the Euclidean
  error against an exact mass function (Fig. 3.8).

Costs are O(K·|Θ|) per step (Sect. 3.5). Randomness only through an explicit ``rng``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

import numpy as np
import scipy.sparse as sp

from .distance import euclidean_distance
from .errors import EBFError, LikelihoodError, MassError, SubsetError, TotalConflictError
from .frame import Frame, bool_to_masks, masks_to_bool, mask_dtype
from .mass import MassFunction, as_frame

__all__ = [
    "FocalSetTransition",
    "vacuous_samples",
    "samples_from_mass_function",
    "predict_samples",
    "importance_log_weights",
    "compatible_sample",
    "resample",
    "correct_samples",
    "epf_update",
    "sample_mass",
    "sample_bel",
    "sample_pl",
    "marginal_plausibility",
    "sample_pignistic",
    "project_samples",
    "empirical_mass_function",
    "sample_error",
    "sample_total_variation",
]


def _check_rng(rng) -> None:
    if not isinstance(rng, np.random.Generator):
        raise EBFError("pass an explicit numpy.random.Generator, e.g. rng=np.random.default_rng(0)")


def _flat(samples) -> np.ndarray:
    X = np.asarray(samples)
    if X.dtype != bool:
        raise SubsetError(f"samples must be a boolean array of shape (K, ...state shape), got dtype {X.dtype}")
    if X.ndim < 2:
        raise SubsetError(f"samples must have shape (K, ...state shape), got shape {X.shape}")
    return X.reshape(X.shape[0], int(np.prod(X.shape[1:])))  # not -1: that is ambiguous for K = 0


def _weights(weights, K: int) -> np.ndarray:
    if weights is None:
        return np.full(K, 1.0 / K) if K else np.zeros(0)
    w = np.asarray(weights, dtype=float)
    if w.shape != (K,) or not np.all(np.isfinite(w)) or (w < 0).any() or w.sum() <= 0:
        raise MassError(f"weights must be {K} finite non-negative numbers with a positive sum")
    return w / w.sum()


# --------------------------------------------------------------------------------------------
# creating sample sets
# --------------------------------------------------------------------------------------------

def vacuous_samples(K: int, state_shape: int | Sequence[int]) -> np.ndarray:
    """K copies of Θ: the sample representation of the vacuous prior m(Θ) = 1 (Sect. 3.3)."""
    shape = (state_shape,) if np.isscalar(state_shape) else tuple(state_shape)
    if K < 1:
        raise EBFError(f"the number of samples K must be >= 1, got {K}")
    return np.ones((K, *shape), dtype=bool)


def samples_from_mass_function(m: MassFunction, K: int, rng: np.random.Generator) -> np.ndarray:
    """K independent focal sets of m, drawn with probability m(A) (Eq. 3.26), as a (K, |Θ|) boolean matrix."""
    from .sampling import sample_focal_sets
    return sample_focal_sets(m, K, rng)


# --------------------------------------------------------------------------------------------
# prediction
# --------------------------------------------------------------------------------------------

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
    """

    def __init__(self, pool, index, masses):
        pool = sp.csr_matrix(pool, dtype=np.float32)
        pool.eliminate_zeros()  # explicit zeros of a sparse input are not members
        pool.data[:] = 1.0
        index = np.asarray(index, dtype=np.int64)
        masses = np.asarray(masses, dtype=float)
        F, N = pool.shape
        if index.ndim != 2 or index.shape != masses.shape or index.shape[0] != N:
            raise EBFError(f"index and masses must both have shape (N, J) with N = {N}, got {index.shape} and {masses.shape}")
        if index.size and (index.min() < 0 or index.max() >= F):
            raise EBFError(f"index entries must be rows of the pool, 0 <= index < {F}")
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
    def from_mass_functions(cls, frame: Frame | str, models) -> "FocalSetTransition":
        """From singleton-conditioned mass functions (mapping label -> MassFunction or frame-order sequence)."""
        from .filtering import transition_models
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
        """The models m[x] as float mass functions on ``frame`` (for the exact filter, small frames)."""
        frame = as_frame(frame)
        if frame.n != self.n:
            raise EBFError(f"this transition is on {self.n} elements, the frame has {frame.n}")
        pool_masks = bool_to_masks(self.pool.toarray() > 0).astype(mask_dtype(frame.n))
        return [MassFunction._from_arrays(frame, pool_masks[self.index[x]], self.masses[x], False, check_sum=True)
                for x in range(self.n)]

    def __call__(self, samples: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        return predict_samples(samples, self, rng)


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


def predict_samples(samples: np.ndarray, transition, rng: np.random.Generator | None = None) -> np.ndarray:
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
    bool array of the same shape: samples of the proposal m[z_{0:t−1}] (Eq. 3.31).
    """
    X = np.asarray(samples)
    flat = _flat(X)
    if isinstance(transition, FocalSetTransition):
        _check_rng(rng)
        if flat.shape[1] != transition.n:
            raise EBFError(f"samples have {flat.shape[1]} elements, the transition {transition.n}")
        return _predict_focal(flat, transition, rng).reshape(X.shape)
    if callable(transition):
        # deterministic, so equal samples have equal images: map each distinct sample once
        first, inverse = _unique_rows(flat)
        distinct = X[first]
        out = np.asarray(transition(distinct))
        if out.shape != distinct.shape or out.dtype != bool:
            raise EBFError(f"a set-valued transition must return a boolean array of shape {distinct.shape}, "
                           f"got {out.dtype} {out.shape}")
        return out if first.size == flat.shape[0] and (first == np.arange(first.size)).all() else out[inverse]
    raise EBFError("transition must be a FocalSetTransition or a set-valued function on boolean arrays")


# --------------------------------------------------------------------------------------------
# correction
# --------------------------------------------------------------------------------------------

def _likelihoods(likelihoods, N: int) -> np.ndarray:
    lik = np.asarray(likelihoods, dtype=float).ravel()
    if lik.size != N:
        raise LikelihoodError(f"expected {N} likelihoods (one per state element), got {lik.size}")
    if not np.all((lik >= 0) & (lik <= 1)):
        raise LikelihoodError("likelihoods pl[x](z) must lie in [0, 1]; rescale densities, e.g. divide by their maximum")
    return lik


def _log1m(lik: np.ndarray) -> np.ndarray:
    with np.errstate(divide="ignore"):
        return np.log1p(-lik)


class _Members:
    """Cumulative sums of log(1 − l) along the members of samples, for rows of samples of any size.

    A *pair* p is a distinct sample ``unique[pair_d[p]]`` with a likelihood row ``log1m[pair_f[p]]``;
    row k of the table uses pair ``row_pair[k]``. The sums are computed once per pair (copies of a
    sample with the same likelihoods share them) and every row reads its pair's. A pair's members are
    listed in element order; pairs are grouped into buckets of sizes (2^(b−1), 2^b] and padded to the
    bucket's width with a neutral element (log(1 − 0) = 0), so the work is at most twice the total
    size of the samples, not |Θ| per sample, with at most log₂|Θ| + 2 buckets. Each pair has its own
    cumulative sum, so a tiny term (1e-300) is never absorbed by another sample's total; np.cumsum adds
    sequentially, so the sums are those of a dense cumulative sum with zeros at the non-members, bit
    for bit.
    """

    def __init__(self, unique: np.ndarray, log1m: np.ndarray, pair_d: np.ndarray, pair_f: np.ndarray,
                 row_pair: np.ndarray):
        D, N = unique.shape
        d, i = np.divmod(np.flatnonzero(unique), N)  # members, row-major: element order within a sample
        sizes = np.bincount(d, minlength=D)
        starts = np.cumsum(sizes) - sizes
        i = np.append(i, N)  # i[starts + p] for p >= size reads the padding element
        # log(1 − l) is −inf only for l = 1; any value below log(2^-1074) gives the same products, and a
        # finite one keeps the cumulative sums free of inf − inf. Column N is the padding element.
        ext = np.zeros((log1m.shape[0], N + 1))
        ext[:, :N] = np.maximum(log1m, -1e4)
        bucket_d = np.searchsorted(1 << np.arange(max(N, 1).bit_length() + 1), sizes).astype(np.uint8)
        self.pair_d, self.pair_f, self.pair_size = pair_d, pair_f, sizes[pair_d]
        self.bucket = bucket_d[pair_d]
        self.pair_total = np.zeros(pair_d.size)
        self.local = np.zeros(pair_d.size, dtype=np.intp)  # a pair's index within its bucket
        self.tables = {}  # bucket -> (members (P_b, width) padded with N, cumulative sums (P_b, width))
        local_d = np.zeros(D, dtype=np.intp)
        for b, ps in _split(self.bucket).items():
            ds = np.flatnonzero(bucket_d == b)
            local_d[ds] = np.arange(ds.size)
            self.local[ps] = np.arange(ps.size)
            p = np.arange(min(1 << b, max(N, 1)))
            members = i[np.where(p < sizes[ds, None], starts[ds, None] + p, i.size - 1)]
            E = members[local_d[pair_d[ps]]]
            # log Π_{j ≤ position, j ∈ X̂} (1 − l_j); flat takes are several times faster than 2-d fancy indexing
            terms = np.take(ext[0], E) if ext.shape[0] == 1 else np.take(ext, pair_f[ps, None] * (N + 1) + E)
            cum = np.cumsum(terms, axis=1)
            self.pair_total[ps] = cum[:, -1]
            self.tables[b] = (E, cum)
        self.pair_em1 = np.expm1(self.pair_total)  # −(1 − Π (1 − l)) = −pl[z](X̂) of every pair
        self._set_rows(row_pair)

    def _set_rows(self, row_pair: np.ndarray) -> None:
        self.row_pair = row_pair
        # (row indices, their pairs' indices within the bucket, the bucket's members and sums)
        self.groups = [(r, self.local[row_pair[r]], *self.tables[b]) for b, r in _split(self.bucket[row_pair]).items()]

    @property
    def rows(self) -> np.ndarray:
        """The distinct sample of every row."""
        return self.pair_d[self.row_pair]

    @property
    def which(self) -> np.ndarray:
        """The likelihood row of every row."""
        return self.pair_f[self.row_pair]

    def any_impossible(self) -> bool:
        """Whether some row has pl[z](X̂) = 0 (every likelihood of its members is 0)."""
        return bool((self.pair_total == 0)[self.row_pair].any())

    def log_weights(self) -> np.ndarray:
        with np.errstate(divide="ignore"):
            return np.log(-self.pair_em1)[self.row_pair]  # log(1 − Π (1 − l)), −inf if every l is 0 (Eq. 3.22)

    def subset(self, keep: np.ndarray) -> "_Members":
        """The table of the rows where ``keep`` (bool, one per row) is true, in their order."""
        out = object.__new__(_Members)
        out.__dict__.update(self.__dict__)
        out._set_rows(self.row_pair[keep])
        return out


def _split(keys: np.ndarray) -> dict[int, np.ndarray]:
    """Indices grouped by a small non-negative integer key, as {key: ascending indices}.

    One comparison pass per present key (at most log₂|Θ| + 2 here) is ~3x faster than a stable sort.
    """
    return {int(b): np.flatnonzero(keys == b) for b in np.flatnonzero(np.bincount(keys))}


def importance_log_weights(samples: np.ndarray, likelihoods) -> np.ndarray:
    """log pl[z](X̂^{[k]}) up to a constant: log(1 − Π_{x∈X̂}(1 − l(x))) (Eq. 3.21–3.22); −inf if 0.

    Computed as log(−expm1(Σ log1p(−l))), accurate for tiny likelihoods on huge sets.
    """
    X = _flat(samples)
    lik = _likelihoods(likelihoods, X.shape[1])
    first, rows = _unique_rows(X)
    return _shared_table(X[first], lik, rows).log_weights()


def _unique_rows(flat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """First occurrence of every distinct row and the map row -> distinct row.

    Particle sets are full of duplicates (resampling copies samples, a set-valued prediction keeps
    the copies equal, the vacuous prior is K copies of Θ), so the per-sample tables are built once
    per distinct sample. Rows are compared by their packed bytes, viewed as one opaque item each
    and sorted by ``np.unique`` (stable, so ``first`` is the first occurrence); the distinct rows
    come out in byte order, which no caller depends on (every random number is drawn per input row).
    """
    K = flat.shape[0]
    packed = np.ascontiguousarray(np.packbits(flat, axis=1))
    if K == 0 or packed.shape[1] == 0:  # no rows, or rows of no elements (all equal)
        return np.zeros(min(K, 1), dtype=np.int64), np.zeros(K, dtype=np.int64)
    keys = packed.view(np.dtype((np.void, packed.shape[1]))).ravel()
    _, first, inverse = np.unique(keys, return_index=True, return_inverse=True)
    return first.astype(np.int64), inverse.reshape(K).astype(np.int64)


def _compatible(table: _Members, unique: np.ndarray, lik: np.ndarray, rng: np.random.Generator, *,
                dense: bool = True) -> np.ndarray:
    """One compatible sample for every row of ``table``: X̃ ~ m[z_k, X̂] with X̂ = unique[rows[k]] and
    l = lik[which[k]] (``lik`` is (F, |Θ|)). A (K, |Θ|) boolean array, or with ``dense=False`` the
    (row, element) index pairs (k, x) of its true entries (in no particular order), for callers that
    only sum over them.

    Random numbers: one uniform per row for the first included element c, then, for sparse samples,
    one per member after c in row-major order, or, for dense ones, one per (row, element). They do not
    depend on how the rows are grouped, so every calling convention of :func:`compatible_sample` gives
    the same draws for the same rows and likelihoods.
    """
    K, N = table.row_pair.size, unique.shape[1]
    u = rng.random(K)
    c = np.zeros(K, dtype=np.intp)
    ic = np.zeros(K, dtype=np.intp)  # the element x_c
    n_after = np.zeros(K, dtype=np.intp)
    for r, pl, E, cum in table.groups:
        w = E.shape[1]
        if w == 1:  # a single member is always c
            ic[r] = E[pl, 0]
            continue
        # c = first member with 1 − Π_{j≤c}(1 − l_j) > u (1 − Π_{X̂}(1 − l_j))  ⟺  cum_c < log(1 − u (1 − e^S));
        # if rounding leaves no member below the threshold, argmax gives the first member
        threshold = np.log1p(u[r] * table.pair_em1[table.row_pair[r]])
        cr = np.argmax(cum[pl] < threshold[:, None], axis=1)
        c[r] = cr
        ic[r] = np.take(E, pl * w + cr)
        n_after[r] = table.pair_size[table.row_pair[r]] - cr - 1
    # members after c enter independently with probability l (Eq. 3.37)
    total = int(n_after.sum())
    if total > K * N // 8:  # dense samples: one uniform per (row, element) is cheaper than gathering
        L = lik[0] if lik.shape[0] == 1 else lik[table.which]
        after = np.arange(N)[None, :] > ic[:, None]
        out = unique[table.rows] & ((rng.random((K, N)) < L) & after | (np.arange(N)[None, :] == ic[:, None]))
        return out if dense else np.divmod(np.flatnonzero(out), N)
    U = rng.random(total)
    first_u = np.cumsum(n_after) - n_after  # row k's members after c use U[first_u[k]], U[first_u[k] + 1], ...
    picked = [np.arange(0, K * N, N) + ic]  # flat indices k·|Θ| + x of the true entries
    shared = lik.shape[0] == 1
    for r, pl, E, cum in table.groups:
        w = E.shape[1]
        na = n_after[r]
        tot = int(na.sum())
        if tot == 0:
            continue
        # one entry per member after c, row by row: each row has a run of na consecutive positions (and
        # uniforms), so an index is a per-row base repeated along the run plus 0, 1, 2, ... overall
        run0 = np.cumsum(na) - na
        t = np.arange(tot)
        el = np.take(E, np.repeat(pl * w + c[r] + 1 - run0, na) + t)
        lk = el if shared else np.repeat(table.pair_f[table.row_pair[r]] * N, na) + el
        keep = U[np.repeat(first_u[r] - run0, na) + t] < np.take(lik, lk)
        picked.append((np.repeat(r * N, na) + el)[keep])
    picked = np.concatenate(picked)
    if not dense:
        return np.divmod(picked, N)
    out = np.zeros((K, N), dtype=bool)
    out.reshape(-1)[picked] = True  # flat indices: much faster than 2-d fancy indexing
    return out


def _shared_table(unique: np.ndarray, lik: np.ndarray, rows: np.ndarray) -> _Members:
    """The table of rows unique[rows[k]] that all use the one likelihood vector ``lik``."""
    D = unique.shape[0]
    return _Members(unique, _log1m(lik)[None], np.arange(D), np.zeros(D, dtype=np.intp), rows)


def _checked_compatible(table: _Members, unique: np.ndarray, lik: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    if table.any_impossible():
        raise TotalConflictError(
            "a proposal sample has plausibility pl[z](X̂) = 0 (every likelihood in it is 0), so m[z, X̂] is undefined; "
            "drop it first (its importance weight is 0)"
        )
    return _compatible(table, unique, lik, rng)


def compatible_sample(samples: np.ndarray, likelihoods, rng: np.random.Generator, *, which=None) -> np.ndarray:
    """Draw X̃^{[k]} ⊆ X̂^{[k]}, X̃ ≠ ∅, from m[z, X̂^{[k]}] for every sample (Fig. 3.6, Eq. 3.23–3.25).

    m[z, X̂](X̃) = η Π_{x∈X̃} l(x) Π_{x∈X̂\\X̃} (1 − l(x)) with η⁻¹ = 1 − Π_{x∈X̂}(1 − l(x)) (Eq. 3.23, 2.74).
    The first included element c (Eq. 3.40) is drawn from P(c ≤ i) = (1 − Π_{j≤i}(1 − l_j)) η, i.e. by
    one uniform number and a cumulative sum of log(1 − l) over the sample; every later element of X̂
    enters independently with probability l(x) (Eq. 3.37), so X̃ ~ m[z, Θ_c] as in Eq. (3.43–3.44).
    The work is linear in the total size of the samples.

    The likelihoods are one vector l for all samples (one observation z, as in the filter), or one
    vector l_k per sample: then X̃^{[k]} ~ m[z_k, X̂^{[k]}]. This draws the compatible samples of many
    observations (e.g. of every feature of an action in Fig. 5.4) in one vectorised call; with
    ``which`` the F distinct vectors are passed once and sample k uses row ``which[k]``.

    Parameters
    ----------
    samples : bool array (K, ...state)
        Proposal samples X̂^{[k]}; each must have pl[z](X̂) > 0 (drop the others first).
    likelihoods : array of |Θ| values in [0, 1]; or (K, |Θ|); or (F, |Θ|) with ``which``
        l(x) = pl[x](z), in the flattened state order (or already of the state shape). With a
        leading axis of length K (and no ``which``), row k holds the likelihoods l_k of sample k;
        the trailing axes may again be the state shape.
    rng : numpy.random.Generator
    which : int array (K,), optional
        Sample k uses the likelihood row ``likelihoods[which[k]]``, 0 <= which[k] < F.

    Returns
    -------
    bool array of the same shape as ``samples``. With one shared vector the draws for a seed are
    those of the loop-free algorithm above (duplicate samples share one table); one row per sample
    (or ``which``) with all rows equal to l gives the very same draws.
    """
    _check_rng(rng)
    X = np.asarray(samples)
    flat = _flat(X)
    K, N = flat.shape
    lik = np.asarray(likelihoods, dtype=float)
    if which is not None:
        idx = np.asarray(which)
        F = lik.shape[0] if lik.ndim >= 2 else -1
        if lik.ndim < 2 or lik.size != F * N:
            raise LikelihoodError(f"with which=, likelihoods must have shape (F, {N}) (one row per distinct vector), got {lik.shape}")
        if idx.shape != (K,) or not np.issubdtype(idx.dtype, np.integer) or (K and (idx.min() < 0 or idx.max() >= F)):
            raise LikelihoodError(f"which must hold {K} integers in [0, {F}) (a likelihood row per sample)")
    elif lik.size != N and lik.ndim >= 2 and lik.shape[0] == K and lik.size == K * N:  # one vector per sample
        F, idx = K, np.arange(K)
    elif lik.size != N and lik.ndim >= 2:
        raise LikelihoodError(f"expected {N} likelihoods (one per state element) or an array of shape ({K}, {N}) "
                              f"(one row per sample), got shape {lik.shape}")
    else:
        idx = None
    if idx is not None:
        lik = lik.reshape(F, N)
        if not np.all((lik >= 0) & (lik <= 1)):
            raise LikelihoodError("likelihoods pl[x](z) must lie in [0, 1]; rescale densities, e.g. divide by their maximum")
        table = _Members(flat, _log1m(lik), np.arange(K), idx.astype(np.intp), np.arange(K))
        return _checked_compatible(table, flat, lik, rng).reshape(X.shape)
    lik = _likelihoods(lik, N)
    first, rows = _unique_rows(flat)
    return _checked_compatible(_shared_table(flat[first], lik, rows), flat[first], lik[None], rng).reshape(X.shape)


def resample(weights, size: int, rng: np.random.Generator, method: str = "multinomial") -> np.ndarray:
    """Indices of ``size`` draws with probability proportional to ``weights`` (SIR resampling, Sect. 3.4.2).

    ``method``: ``"multinomial"`` (independent draws, as in the thesis) or ``"systematic"`` (one
    uniform offset, K evenly spaced pointers: the low-variance resampler; each index is drawn
    ⌊K w⌋ or ⌈K w⌉ times).
    """
    _check_rng(rng)
    w = np.asarray(weights, dtype=float)
    if w.ndim != 1 or not np.all(np.isfinite(w)) or (w < 0).any():
        raise EBFError("weights must be a 1-d array of finite non-negative numbers")
    total = w.sum()
    if total <= 0:
        raise TotalConflictError("every importance weight is 0: the observation contradicts every sample")
    cum = np.cumsum(w / total)
    cum[-1] = 1.0
    if method == "multinomial":
        pointers = rng.random(size)
    elif method == "systematic":
        pointers = (rng.random() + np.arange(size)) / size
    else:
        raise EBFError(f"unknown resampling method {method!r}; use 'multinomial' or 'systematic'")
    return np.minimum(np.searchsorted(cum, pointers, side="right"), w.size - 1)


def correct_samples(samples: np.ndarray, likelihoods, rng: np.random.Generator, *, method: str = "multinomial",
                    on_total_conflict: str = "raise", size: int | None = None) -> np.ndarray:
    """Monte-Carlo correction step (Sect. 3.4.2 and the missing Fig. 3.4; derivation Eq. 3.33–3.36).

    For each proposal sample X̂^{[k]}: importance weight w^{[k]} = pl[z](X̂^{[k]}) (Eq. 3.21–3.22),
    samples with weight 0 dropped, a compatible sample X̃^{[k]} ~ m[z, X̂^{[k]}] (Fig. 3.6); then
    ``size`` (default K) samples are drawn from the weighted set {(X̃^{[k]}, w^{[k]})}.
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
    size : int, optional
        Number of output samples (default: as many as the input).
    """
    _check_rng(rng)
    if on_total_conflict not in ("raise", "vacuous"):
        raise EBFError(f"on_total_conflict must be 'raise' or 'vacuous', got {on_total_conflict!r}")
    X = np.asarray(samples)
    flat = _flat(X)
    K, N = flat.shape
    lik = _likelihoods(likelihoods, N)
    first, inverse = _unique_rows(flat)
    unique = flat[first]
    table = _shared_table(unique, lik, inverse)
    logw = table.log_weights()
    ok = np.flatnonzero(np.isfinite(logw))
    if ok.size == 0:
        if on_total_conflict == "vacuous" and (lik > 0).any():
            unique = np.ones((1, N), dtype=bool)
            table = _shared_table(unique, lik, np.zeros(K, dtype=np.intp))
            logw = table.log_weights()
            ok = np.arange(K)
        else:
            raise TotalConflictError(
                "every proposal sample has importance weight pl[z](X̂) = 0: the observation contradicts all samples; "
                "use on_total_conflict='vacuous' to re-seed with Θ (Sect. 3.7) or more samples"
            )
    compatible = _compatible(table if ok.size == K else table.subset(ok), unique, lik[None], rng)
    w = np.exp(logw[ok] - logw[ok].max())
    idx = resample(w, K if size is None else size, rng, method)
    return compatible[idx].reshape((idx.size, *X.shape[1:]))


def epf_update(samples: np.ndarray, transition, likelihoods, rng: np.random.Generator, **kwargs) -> np.ndarray:
    """One evidential particle filter update: :func:`predict_samples` then :func:`correct_samples`."""
    return correct_samples(predict_samples(samples, transition, rng), likelihoods, rng, **kwargs)


# --------------------------------------------------------------------------------------------
# estimators
# --------------------------------------------------------------------------------------------

def _subset_vector(subset, N: int) -> np.ndarray:
    s = np.asarray(subset)
    if s.dtype != bool:
        idx = s.astype(np.int64).ravel()
        s = np.zeros(N, dtype=bool)
        s[idx] = True
    s = s.ravel()
    if s.size != N:
        raise SubsetError(f"a subset must be a boolean array of {N} elements (the state), or element indices")
    return s


def sample_mass(samples: np.ndarray, subset, weights=None) -> float:
    """Estimate m(A): the (weighted) fraction of samples equal to A (Sect. 3.4)."""
    X = _flat(samples)
    A = _subset_vector(subset, X.shape[1])
    return float(_weights(weights, X.shape[0]) @ (X == A).all(axis=1))


def sample_bel(samples: np.ndarray, subset, weights=None) -> float:
    """Estimate bel(A) = Σ_{∅≠B⊆A} m(B): fraction of non-empty samples inside A (Eq. 2.6)."""
    X = _flat(samples)
    A = _subset_vector(subset, X.shape[1])
    inside = ~(X & ~A).any(axis=1) & X.any(axis=1)
    return float(_weights(weights, X.shape[0]) @ inside)


def sample_pl(samples: np.ndarray, subset, weights=None) -> float:
    """Estimate pl(A) = Σ_{B∩A≠∅} m(B): fraction of samples meeting A (Eq. 2.14)."""
    X = _flat(samples)
    A = _subset_vector(subset, X.shape[1])
    return float(_weights(weights, X.shape[0]) @ (X & A).any(axis=1))


def _column_sums(flat: np.ndarray, row_weights: np.ndarray) -> np.ndarray:
    """Σ_k row_weights[k] · flat[k, i] for every column i, in O(members) (samples are usually sparse)."""
    k, i = np.divmod(np.flatnonzero(flat), flat.shape[1])
    return np.bincount(i, weights=row_weights[k], minlength=flat.shape[1])


def marginal_plausibility(samples: np.ndarray, weights=None) -> np.ndarray:
    """pl({x}) for every element x at once (the contour function), in the state shape (Fig. 3.9, 3.10)."""
    X = np.asarray(samples)
    flat = _flat(X)
    return _column_sums(flat, _weights(weights, flat.shape[0])).reshape(X.shape[1:])


def sample_pignistic(samples: np.ndarray, weights=None) -> np.ndarray:
    """BetP(x) = Σ_A m(A) [x ∈ A] / |A| estimated from samples (Eq. 2.83), in the state shape."""
    X = np.asarray(samples)
    flat = _flat(X)
    size = np.count_nonzero(flat, axis=1)
    if (size == 0).any():
        raise TotalConflictError("a sample is ∅; BetP needs normalized samples")
    return _column_sums(flat, _weights(weights, flat.shape[0]) / size).reshape(X.shape[1:])


def project_samples(samples: np.ndarray, axes: int | Sequence[int]) -> np.ndarray:
    """Marginalize structured samples onto the state axes ``axes`` (Eq. 2.50): a set's projection.

    ``samples`` has shape (K, *state); ``axes`` index the state dimensions (0 = first state axis).
    E.g. tracking samples (K, 4, H, W) projected on (1, 2) give position samples (K, H, W).
    """
    X = np.asarray(samples)
    if X.dtype != bool or X.ndim < 2:
        raise SubsetError("samples must be a boolean array of shape (K, ...state shape)")
    keep = (axes,) if isinstance(axes, (int, np.integer)) else tuple(axes)
    state_axes = range(X.ndim - 1)
    if any(a not in state_axes for a in keep):
        raise SubsetError(f"axes must index the {X.ndim - 1} state dimensions, got {keep}")
    drop = tuple(a + 1 for a in state_axes if a not in keep)
    out = X.any(axis=drop) if drop else X
    ranked = sorted(keep)  # remaining axes are in increasing order; put them in the order asked for
    return out.transpose([0] + [1 + ranked.index(a) for a in keep])


def empirical_mass_function(samples: np.ndarray, frame: Frame | str, weights=None) -> MassFunction:
    """The sample set as a (float) mass function: m̂(A) = (weighted) relative frequency of A (Sect. 3.4)."""
    frame = as_frame(frame)
    X = _flat(samples)
    if X.shape[1] != frame.n:
        raise SubsetError(f"samples have {X.shape[1]} elements, the frame {frame.n}")
    masks = bool_to_masks(X).astype(mask_dtype(frame.n))
    return MassFunction._from_arrays(frame, masks, _weights(weights, X.shape[0]), False)


def sample_error(samples: np.ndarray, exact: MassFunction, weights=None) -> float:
    """‖m̂ − m‖₂ over all subsets of Θ, the approximation error of Fig. 3.8 (via :func:`ebf.euclidean_distance`)."""
    return euclidean_distance(empirical_mass_function(samples, exact.frame, weights), exact)


def sample_total_variation(samples: np.ndarray, exact: MassFunction, weights=None) -> float:
    """½ Σ_A |m̂(A) − m(A)|: total variation between the sample set and an exact mass function.

    The natural distance for checking a sampler: K i.i.d. draws on s focal sets give E[TV] ≤ ½ √(s/K).
    """
    emp = empirical_mass_function(samples, exact.frame, weights)
    masks = np.union1d(emp.masks, exact.masks)
    return 0.5 * float(np.abs(emp._lookup(masks).astype(float) - exact._lookup(masks).astype(float)).sum())
