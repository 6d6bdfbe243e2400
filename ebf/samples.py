"""Weighted focal-set samples: the sample representation of belief functions (Sect. 3.4, 5.3).

One home for everything Chapters 3, 4 and 5 do with samples. A belief on a big frame Θ is
represented by K focal-set samples X^{[k]} ⊆ Θ — a boolean array of shape (K, |Θ|), or a structured
reshape of it such as (K, 4, 100, 100) for the tracking grid of Sect. 3.6 (the trailing axes are the
state; every function here flattens them) — optionally with weights. The (weighted) relative frequency
of a set among the samples estimates its mass. Nothing here ever enumerates 2^|Θ|.

* **Drawing samples**: :func:`sample_focal_sets` (independent draws with probability m(A), Eq. 3.26),
  :func:`quantized_focal_sets` (the quantized counts of Sect. 5.3.1), :func:`vacuous_samples`.
* **Compatible samples** (Fig. 3.6, 3.7, Eq. 3.23–3.25, derivation 3.32, 3.37–3.44):
  :func:`compatible_sample` draws X̃ ⊆ X̂ from m[z, X̂]. The first included element c is drawn from
  its exact law P(c = i) = l_i Π_{j<i}(1 − l_j) / (1 − Π_j (1 − l_j)), then every later element
  independently with probability l(x) — the same distribution as the element-by-element loop of
  Fig. 3.6 (Eq. 3.43–3.44), vectorised over samples and elements, with the products as cumulative
  sums of log(1 − l), so 40 000 elements and likelihoods near 0 neither underflow nor loop.
  :class:`MemberTable` and :func:`draw_compatible` are the fast kernel behind it, public because
  Chapter 5 draws the compatible samples of many observations with it (Fig. 5.4).
* **Importance weights and resampling**: :func:`importance_log_weights` (Eq. 3.21–3.22),
  :func:`resample` (SIR resampling, multinomial or systematic, Sect. 3.4.2 and Fig. 4.2),
  :func:`effective_sample_size`.
* **Estimators**: mass, bel and pl of a set, marginal (singleton) plausibilities, pignistic
  probabilities, projections onto some axes of a structured state (Eq. 2.50), the empirical mass
  function of a weighted sample set (Fig. 5.3, line 16), the Euclidean error (Fig. 3.8) and the total
  variation against an exact mass function, and :func:`total_variation_bound`, the Monte-Carlo error
  bound that every sampled result of the book is checked with.

Randomness only through an explicit ``rng`` (checked by :func:`ebf.validation.check_rng`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from .distance import euclidean_distance
from .errors import EBFError, FrameMismatchError, LikelihoodError, MassError, ShapeError, SubsetError, TotalConflictError
from .frame import Frame, bool_to_masks, masks_to_bool, mask_dtype
from .mass import MassFunction, as_frame
from .validation import as_likelihoods, check_count, check_index, check_option, check_real, check_rng

__all__ = [
    "as_sample_matrix",
    "normalized_weights",
    "vacuous_samples",
    "sample_focal_sets",
    "quantized_focal_sets",
    "checked_likelihoods",
    "log1m",
    "MemberTable",
    "unique_rows",
    "draw_compatible",
    "importance_log_weights",
    "compatible_sample",
    "resample",
    "effective_sample_size",
    "sample_mass",
    "sample_bel",
    "sample_pl",
    "marginal_plausibility",
    "sample_pignistic",
    "project_samples",
    "empirical_mass_function",
    "sample_error",
    "sample_total_variation",
    "total_variation_bound",
]


#: the largest sample count accepted (10^8 samples of even one element are 100 MB; more is a typo)
MAX_SAMPLES = 10**8


def _sample_count(K: object, name: str = "K (the number of samples)", minimum: int = 0) -> int:
    K = check_count(K, name, minimum=minimum)
    if K > MAX_SAMPLES:
        raise ShapeError(f"{name} = {K} is more than {MAX_SAMPLES} samples, which would not fit in memory")
    return K


def as_sample_matrix(samples: np.ndarray) -> np.ndarray:
    """A sample set as a (K, |Θ|) boolean matrix: the trailing (state) axes are flattened.

    Parameters
    ----------
    samples : bool array (K, ...state)
        K focal-set samples; the trailing axes are the state (e.g. (K, 4, 100, 100) on a grid).

    Returns
    -------
    numpy.ndarray
        A (K, |Θ|) boolean view or copy.

    Raises
    ------
    SubsetError
        If ``samples`` is not boolean or has fewer than two axes.

    Examples
    --------
    >>> as_sample_matrix(np.ones((3, 2, 2), dtype=bool)).shape
    (3, 4)
    """
    X = np.asarray(samples)
    if X.dtype != bool:
        raise SubsetError(f"samples must be a boolean array of shape (K, ...state shape), got dtype {X.dtype}")
    if X.ndim < 2:
        raise SubsetError(f"samples must have shape (K, ...state shape), got shape {X.shape}")
    return X.reshape(X.shape[0], int(np.prod(X.shape[1:])))  # not -1: that is ambiguous for K = 0


def normalized_weights(weights: ArrayLike | None, K: int) -> np.ndarray:
    """Sample weights normalized to sum to 1 (uniform 1/K when ``weights`` is None).

    Parameters
    ----------
    weights : array (K,) or None
        Finite non-negative weights with a positive sum.
    K : int
        Number of samples, K ≥ 1 (an empty sample set estimates nothing).

    Returns
    -------
    numpy.ndarray
        The (K,) normalized weights.

    Raises
    ------
    ShapeError
        K = 0 (no samples), or weights of the wrong length.
    MassError
        NaN/inf or negative weights, or a zero sum.

    Examples
    --------
    >>> normalized_weights([1, 3], 2)
    array([0.25, 0.75])
    """
    K = check_count(K, "K (the number of samples)")
    if K == 0:
        raise ShapeError("the sample set is empty (K = 0): there is nothing to estimate from; draw K >= 1 samples")
    if weights is None:
        return np.full(K, 1.0 / K)
    w = np.asarray(weights)
    if w.dtype == bool or w.dtype.kind not in "iuf":
        raise MassError(f"weights must be real numbers, got dtype {w.dtype}")
    w = w.astype(float)
    if w.shape != (K,):
        raise ShapeError(f"weights must have shape ({K},) (one per sample), got {w.shape}")
    if not np.all(np.isfinite(w)) or (w < 0).any() or w.max() <= 0:
        raise MassError(f"weights must be {K} finite non-negative numbers with a positive sum")
    w = w / w.max()  # no overflow of the sum for weights near 1e308
    return w / w.sum()




# --------------------------------------------------------------------------------------------
# drawing sample sets
# --------------------------------------------------------------------------------------------

def vacuous_samples(K: int, state_shape: int | Sequence[int]) -> np.ndarray:
    """K copies of Θ: the sample representation of the vacuous prior m(Θ) = 1 (Sect. 3.3).

    Parameters
    ----------
    K : int
        Number of samples, K ≥ 1.
    state_shape : int or sequence of int
        |Θ|, or the shape of a structured state such as (4, 100, 100); every entry ≥ 1.

    Returns
    -------
    numpy.ndarray
        Boolean array of shape (K, *state_shape), all True.

    Raises
    ------
    EBFError
        K or a state dimension that is not a positive integer.

    Examples
    --------
    >>> vacuous_samples(2, 3)
    array([[ True,  True,  True],
           [ True,  True,  True]])
    """
    K = _sample_count(K, minimum=1)
    dims = [state_shape] if np.ndim(state_shape) == 0 else list(np.asarray(state_shape, dtype=object).ravel())
    shape = tuple(check_count(d, "a dimension of state_shape", minimum=1) for d in dims)
    if not shape:
        raise ShapeError("state_shape must name at least one dimension")
    if K * int(np.prod([float(d) for d in shape])) > 8 * MAX_SAMPLES:
        raise ShapeError(f"{K} samples of shape {shape} would not fit in memory")
    return np.ones((K, *shape), dtype=bool)


def sample_focal_sets(m: MassFunction, K: int, rng: np.random.Generator, *, as_masks: bool = False) -> np.ndarray:
    """Draw ``K`` focal sets independently with probability m(A): the sample representation of Sect. 3.4.

    Parameters
    ----------
    m : MassFunction
    K : int
        Number of samples K.
    rng : numpy.random.Generator
        The only source of randomness (pass ``np.random.default_rng(seed)``).
    as_masks : bool
        Return the K bitmasks instead of the boolean (K, |Θ|) membership matrix.

    Returns
    -------
    ndarray
        Boolean (K, |Θ|) matrix, row k the k-th sampled focal set (or a mask array); K = 0 gives
        an empty (0, |Θ|) array.

    Raises
    ------
    EBFError
        ``K`` not a non-negative integer, or ``m`` not a MassFunction.
    RandomStateError
        No Generator given.

    Examples
    --------
    >>> m = MassFunction(Frame("ab"), {"a": 0.5, "ab": 0.5})
    >>> sample_focal_sets(m, 4, np.random.default_rng(0)).shape
    (4, 2)
    """
    check_rng(rng)
    K = _sample_count(K)
    if not isinstance(m, MassFunction):
        raise EBFError(f"m must be a MassFunction, got {type(m).__name__}")
    p = m.masses.astype(float)
    idx = rng.choice(len(m), size=K, p=p / p.sum())
    masks = m.masks[idx]
    return masks if as_masks else masks_to_bool(masks, m.frame.n)


def quantized_focal_sets(m: MassFunction, K: int, rng: np.random.Generator, *, as_masks: bool = False) -> np.ndarray:
    """``K`` focal sets of m with quantized counts: A appears ⌊K m(A)⌋ or ⌈K m(A)⌉ times (Sect. 5.3.1).

    Systematic sampling over the focal sets (one uniform offset, K evenly spaced pointers), the
    "quantizing of the mass values" that Sect. 5.3.1 uses to reduce the variance of the sampled
    prior. Each sample is still marginally distributed as m, so estimates stay unbiased.

    Parameters
    ----------
    m : MassFunction
        The belief to sample.
    K : int
        Number of samples K ≥ 1.
    rng : numpy.random.Generator
        Source of the random offset.
    as_masks : bool
        Return bitmasks instead of the boolean matrix.

    Returns
    -------
    numpy.ndarray
        Boolean (K, |Θ|) matrix in focal-set order (or K masks).

    Raises
    ------
    EBFError
        ``K`` < 1 or ``m`` not a MassFunction.
    RandomStateError
        No Generator given.
    """
    check_rng(rng)
    K = _sample_count(K, minimum=1)
    if not isinstance(m, MassFunction):
        raise EBFError(f"m must be a MassFunction, got {type(m).__name__}")
    idx = resample(m.masses.astype(float), K, rng, method="systematic")
    masks = m.masks[idx]
    return masks if as_masks else masks_to_bool(masks, m.frame.n)


# --------------------------------------------------------------------------------------------
# compatible samples, importance weights, resampling
# --------------------------------------------------------------------------------------------

def checked_likelihoods(likelihoods: ArrayLike, N: int) -> np.ndarray:
    """One likelihood l(x) = pl[x](z) per state element, flattened, checked to lie in [0, 1].

    Parameters
    ----------
    likelihoods : array_like
        N values (in the flattened state order, or of the state shape).
    N : int
        Number of state elements |Θ|.

    Returns
    -------
    numpy.ndarray
        The (N,) float likelihoods.

    Raises
    ------
    LikelihoodError
        Wrong count, NaN, or values outside [0, 1].
    EBFError
        ``N`` not a non-negative integer.

    Examples
    --------
    >>> checked_likelihoods([[0.5, 1.0]], 2)
    array([0.5, 1. ])
    """
    return as_likelihoods(likelihoods, size=check_count(N, "N (the number of state elements)")).ravel()


def _log1m(lik: np.ndarray) -> np.ndarray:
    with np.errstate(divide="ignore"):
        return np.log1p(-lik)


def log1m(lik: ArrayLike) -> np.ndarray:
    """log(1 − l) elementwise, −inf for l = 1: the terms of the products in Eq. (3.22) and (3.23).

    Parameters
    ----------
    lik : array_like
        Likelihoods in [0, 1].

    Returns
    -------
    numpy.ndarray
        log1p(−l), computed without a divide-by-zero warning at l = 1.

    Raises
    ------
    LikelihoodError
        Values outside [0, 1] or NaN.

    Examples
    --------
    >>> log1m([0.5, 1.0])
    array([-0.69314718,        -inf])
    """
    return _log1m(as_likelihoods(lik))


def _check_table_inputs(unique: np.ndarray, log1m: np.ndarray, pair_d: np.ndarray, pair_f: np.ndarray,
                        row_pair: np.ndarray) -> tuple[np.ndarray, ...]:
    """Validate the arrays of :class:`MemberTable` (cheap next to building it: O(F·|Θ| + D·|Θ| + K))."""
    unique = np.asarray(unique)
    if unique.dtype != bool or unique.ndim != 2:
        raise SubsetError(f"unique must be a boolean (D, |Θ|) array of distinct samples, got {unique.dtype} {unique.shape}")
    D, N = unique.shape
    raw = np.asarray(log1m)
    if raw.dtype == bool or raw.dtype.kind not in "iuf" or raw.ndim != 2 or raw.shape[1] != N:
        raise ShapeError(f"log1m must be a real (F, {N}) array of log(1 − l), got {raw.dtype} {raw.shape}")
    log1m = raw.astype(float)
    if not np.all(log1m <= 0):  # also false for NaN; −inf (l = 1) is allowed
        raise LikelihoodError("log1m holds log(1 − l) for likelihoods l in [0, 1]: every entry must be <= 0 and not NaN")
    idx = []
    for name, a, n in (("pair_d", pair_d, D), ("pair_f", pair_f, log1m.shape[0])):
        idx.append(check_index(a, n, name).reshape(-1).astype(np.intp))
    if idx[0].shape != idx[1].shape:
        raise ShapeError(f"pair_d and pair_f must have the same length, got {idx[0].size} and {idx[1].size}")
    rows = check_index(row_pair, idx[0].size, "row_pair").reshape(-1).astype(np.intp)
    return unique, log1m, idx[0], idx[1], rows


class MemberTable:
    """Cumulative sums of log(1 − l) along the members of samples, for rows of samples of any size.

    The prefix products Π_{j ≤ i, j ∈ X̂} (1 − l_j) of Eq. (3.22) and (3.39)–(3.41), in log form, for
    every (sample, likelihood vector) pair in use; the kernel behind :func:`compatible_sample`,
    :func:`importance_log_weights` and Chapter 5's batched updates.

    Parameters
    ----------
    unique : bool array (D, |Θ|)
        The distinct samples (an empty one has pl[z](∅) = 0).
    log1m : float array (F, |Θ|)
        log(1 − l) of F likelihood vectors (:func:`log1m`), entries ≤ 0 (−inf for l = 1).
    pair_d, pair_f : int arrays (P,)
        Pair p combines sample ``unique[pair_d[p]]`` with likelihood row ``pair_f[p]``.
    row_pair : int array (K,)
        The pair of every row.

    Raises
    ------
    SubsetError
        ``unique`` not a boolean 2-d array, or an index out of range.
    ShapeError
        ``log1m`` of the wrong shape, or ``pair_d``/``pair_f`` of different lengths.
    LikelihoodError
        ``log1m`` entries above 0 or NaN.

    Notes
    -----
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
                 row_pair: np.ndarray) -> None:
        unique, log1m, pair_d, pair_f, row_pair = _check_table_inputs(unique, log1m, pair_d, pair_f, row_pair)
        self._build(unique, log1m, pair_d, pair_f, row_pair)

    def _build(self, unique: np.ndarray, log1m: np.ndarray, pair_d: np.ndarray, pair_f: np.ndarray,
               row_pair: np.ndarray) -> None:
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

    @classmethod
    def shared(cls, unique: np.ndarray, lik: np.ndarray, rows: np.ndarray) -> "MemberTable":
        """The table of rows ``unique[rows[k]]`` that all use the one likelihood vector ``lik``.

        Parameters
        ----------
        unique : bool array (D, |Θ|)
            The distinct samples.
        lik : float array (|Θ|,)
            Likelihoods l(x) in [0, 1].
        rows : int array (K,)
            The distinct sample of every row.

        Returns
        -------
        MemberTable

        Raises
        ------
        SubsetError, LikelihoodError, ShapeError
            As the constructor; ``lik`` must be |Θ| likelihoods in [0, 1].
        """
        unique = np.asarray(unique)
        if unique.dtype != bool or unique.ndim != 2:
            raise SubsetError(f"unique must be a boolean (D, |Θ|) array, got {unique.dtype} {unique.shape}")
        lik = checked_likelihoods(lik, unique.shape[1])
        D = unique.shape[0]
        return cls(unique, _log1m(lik)[None], np.arange(D), np.zeros(D, dtype=np.intp), rows)

    @classmethod
    def _shared(cls, unique: np.ndarray, lik: np.ndarray, rows: np.ndarray) -> "MemberTable":
        """:meth:`shared` for inputs already checked (the filter's hot path)."""
        D = unique.shape[0]
        out = object.__new__(cls)
        out._build(unique, _log1m(lik)[None], np.arange(D), np.zeros(D, dtype=np.intp), rows)
        return out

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
        """Whether some row has pl[z](X̂) = 0 (every likelihood of its members is 0).

        Returns
        -------
        bool
        """
        return bool((self.pair_total == 0)[self.row_pair].any())

    def log_weights(self) -> np.ndarray:
        """log pl[z](X̂) = log(1 − Π_{x∈X̂}(1 − l(x))) of every row (Eq. 3.21–3.22), −inf where it is 0.

        Returns
        -------
        numpy.ndarray
            (K,) float log-weights.
        """
        with np.errstate(divide="ignore"):
            return np.log(-self.pair_em1)[self.row_pair]  # log(1 − Π (1 − l)), −inf if every l is 0 (Eq. 3.22)

    def subset(self, keep: np.ndarray) -> "MemberTable":
        """The table of the rows where ``keep`` (bool, one per row) is true, in their order.

        Parameters
        ----------
        keep : bool array (K,) or int array of row indices
            The rows to keep.

        Returns
        -------
        MemberTable
            A table sharing this one's sums.
        """
        k = np.asarray(keep)
        if k.dtype == bool:
            if k.shape != self.row_pair.shape:
                raise ShapeError(f"keep must be a boolean array of shape {self.row_pair.shape}, got {k.shape}")
        else:
            check_index(k, self.row_pair.size, "keep (row indices)")
        out = object.__new__(MemberTable)
        out.__dict__.update(self.__dict__)
        out._set_rows(self.row_pair[keep])
        return out


def _split(keys: np.ndarray) -> dict[int, np.ndarray]:
    """Indices grouped by a small non-negative integer key, as {key: ascending indices}.

    One comparison pass per present key (at most log₂|Θ| + 2 here) is ~3x faster than a stable sort.
    """
    return {int(b): np.flatnonzero(keys == b) for b in np.flatnonzero(np.bincount(keys))}


def importance_log_weights(samples: np.ndarray, likelihoods: ArrayLike) -> np.ndarray:
    """log pl[z](X̂^{[k]}) up to a constant: log(1 − Π_{x∈X̂}(1 − l(x))) (Eq. 3.21–3.22); −inf if 0.

    Computed as log(−expm1(Σ log1p(−l))), accurate for tiny likelihoods on huge sets.

    Parameters
    ----------
    samples : bool array (K, ...state)
        Proposal samples X̂^{[k]}.
    likelihoods : array_like
        l(x) = pl[x](z) in [0, 1] for every state element (flattened order or the state shape).

    Returns
    -------
    numpy.ndarray
        (K,) log-weights, −inf for a sample with pl[z](X̂) = 0 (e.g. ∅).

    Raises
    ------
    SubsetError
        ``samples`` not a boolean (K, ...state) array.
    LikelihoodError
        Wrong count, NaN or values outside [0, 1].

    Examples
    --------
    >>> importance_log_weights(np.array([[True, True]]), [0.5, 0.5])  # log(1 − 0.25)
    array([-0.28768207])
    """
    X = as_sample_matrix(samples)
    lik = checked_likelihoods(likelihoods, X.shape[1])
    first, rows = unique_rows(X)
    return MemberTable._shared(X[first], lik, rows).log_weights()


def unique_rows(flat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """First occurrence of every distinct row and the map row -> distinct row.

    Particle sets are full of duplicates (resampling copies samples, a set-valued prediction keeps
    the copies equal, the vacuous prior is K copies of Θ), so the per-sample tables are built once
    per distinct sample. Rows are compared by their packed bytes, viewed as one opaque item each
    and sorted by ``np.unique`` (stable, so ``first`` is the first occurrence); the distinct rows
    come out in byte order, which no caller depends on (every random number is drawn per input row).

    Parameters
    ----------
    flat : bool array (K, |Θ|)
        The samples as a matrix (:func:`as_sample_matrix`).

    Returns
    -------
    first : numpy.ndarray
        Index of the first occurrence of every distinct row.
    inverse : numpy.ndarray
        (K,) index into ``first`` of every row.

    Raises
    ------
    SubsetError
        ``flat`` not a boolean 2-d array.

    Examples
    --------
    >>> first, inverse = unique_rows(np.array([[True, False], [False, True], [True, False]]))
    >>> first.tolist(), inverse.tolist()
    ([1, 0], [1, 0, 1])
    """
    flat = np.asarray(flat)
    if flat.dtype != bool or flat.ndim != 2:
        raise SubsetError(f"flat must be a boolean (K, |Θ|) array, got {flat.dtype} {flat.shape}")
    K = flat.shape[0]
    packed = np.ascontiguousarray(np.packbits(flat, axis=1))
    if K == 0 or packed.shape[1] == 0:  # no rows, or rows of no elements (all equal)
        return np.zeros(min(K, 1), dtype=np.int64), np.zeros(K, dtype=np.int64)
    keys = packed.view(np.dtype((np.void, packed.shape[1]))).ravel()
    _, first, inverse = np.unique(keys, return_index=True, return_inverse=True)
    return first.astype(np.int64), inverse.reshape(K).astype(np.int64)


def draw_compatible(table: MemberTable, unique: np.ndarray, lik: np.ndarray, rng: np.random.Generator, *,
                    dense: bool = True) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
    """One compatible sample for every row of ``table``: X̃ ~ m[z_k, X̂] (Fig. 3.6, Eq. 3.23, 3.40–3.44).

    X̂ = unique[rows[k]] and l = lik[which[k]]. Random numbers: one uniform per row for the first
    included element c, then, for sparse samples, one per member after c in row-major order, or, for
    dense ones, one per (row, element). They do not depend on how the rows are grouped, so every
    calling convention of :func:`compatible_sample` gives the same draws for the same rows and
    likelihoods.

    Parameters
    ----------
    table : MemberTable
        Built from ``unique`` and log(1 − ``lik``).
    unique : bool array (D, |Θ|)
        The distinct samples of the table.
    lik : float array (F, |Θ|)
        The likelihood rows of the table, in [0, 1].
    rng : numpy.random.Generator
        The source of randomness.
    dense : bool
        Return a (K, |Θ|) boolean array; with ``False`` the (row, element) index pairs (k, x) of its
        true entries (in no particular order), for callers that only sum over them.

    Returns
    -------
    numpy.ndarray or (numpy.ndarray, numpy.ndarray)
        The compatible samples, or the index pairs.

    Raises
    ------
    EBFError
        ``table`` not a MemberTable.
    ShapeError
        ``unique`` or ``lik`` not matching the table.
    LikelihoodError
        Likelihoods outside [0, 1].
    TotalConflictError
        A row with pl[z](X̂) = 0, for which m[z, X̂] is undefined.
    RandomStateError
        No Generator.
    """
    check_rng(rng)
    if not isinstance(table, MemberTable):
        raise EBFError(f"table must be a MemberTable, got {type(table).__name__}")
    unique = np.asarray(unique)
    lik = as_likelihoods(lik)
    D = int(table.pair_d.max(initial=-1)) + 1
    F = int(table.pair_f.max(initial=-1)) + 1
    if unique.dtype != bool or unique.ndim != 2 or unique.shape[0] < D:
        raise ShapeError(f"unique must be the table's boolean (D, |Θ|) samples, got {unique.dtype} {unique.shape}")
    if lik.ndim != 2 or lik.shape[1] != unique.shape[1] or lik.shape[0] < F:
        raise ShapeError(f"lik must be the table's (F, {unique.shape[1]}) likelihood rows, got shape {lik.shape}")
    if table.any_impossible():
        raise TotalConflictError("a row has plausibility pl[z](X̂) = 0 (every likelihood in it is 0): m[z, X̂] is undefined")
    return _draw_compatible(table, unique, lik, rng, dense=dense)


def _draw_later_dense(table: MemberTable, unique: np.ndarray, lik: np.ndarray, ic: np.ndarray,
                      rng: np.random.Generator, dense: bool) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
    """The members after c of dense samples: one uniform per (row, element), all at once (Eq. 3.37)."""
    K, N = ic.size, unique.shape[1]
    L = lik[0] if lik.shape[0] == 1 else lik[table.which]
    after = np.arange(N)[None, :] > ic[:, None]
    out = unique[table.rows] & ((rng.random((K, N)) < L) & after | (np.arange(N)[None, :] == ic[:, None]))
    return out if dense else np.divmod(np.flatnonzero(out), N)


def _picked_output(picked: np.ndarray, K: int, N: int, dense: bool) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
    """Flat indices k·N + x of the drawn entries as (rows, elements), or as a dense (K, N) bool array."""
    if not dense:
        return np.divmod(picked, N)
    out = np.zeros((K, N), dtype=bool)
    out.reshape(-1)[picked] = True  # flat indices: much faster than 2-d fancy indexing
    return out


def _draw_compatible(table: MemberTable, unique: np.ndarray, lik: np.ndarray, rng: np.random.Generator, *,
                     dense: bool = True) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
    """The draw of :func:`draw_compatible`, its row loops compiled (:mod:`ebf.sample_kernels`).

    The same uniform numbers, in the same order, and the same comparisons as
    :func:`_draw_compatible_numpy` (the vectorised reference), so the draws are identical.
    """
    from . import sample_kernels as kernels

    K, N = table.row_pair.size, unique.shape[1]
    u = rng.random(K)
    c = np.zeros(K, dtype=np.intp)
    ic = np.zeros(K, dtype=np.intp)
    n_after = np.zeros(K, dtype=np.intp)
    for r, pl, E, cum in table.groups:
        if E.shape[1] == 1:
            ic[r] = E[pl, 0]
            continue
        threshold = np.log1p(u[r] * table.pair_em1[table.row_pair[r]])
        kernels.first_members(r, pl, cum, threshold, E, table.pair_size[table.row_pair[r]], c, ic, n_after)
    total = int(n_after.sum())
    if total > K * N // 8:  # dense samples: one uniform per (row, element) is cheaper than gathering
        return _draw_later_dense(table, unique, lik, ic, rng, dense)
    U = rng.random(total)
    first_u = np.cumsum(n_after) - n_after
    picked = np.empty(K + total, dtype=np.intp)
    picked[:K] = np.arange(0, K * N, N) + ic
    pos = K
    lik_flat = np.ascontiguousarray(lik).reshape(-1)
    shared = lik.shape[0] == 1
    for r, pl, E, cum in table.groups:
        if E.shape[1] == 1:
            continue
        base = np.zeros(r.size, dtype=np.intp) if shared else table.pair_f[table.row_pair[r]] * N
        pos = kernels.later_members(r, pl, E, c, n_after, first_u, U, lik_flat, base, N, picked, pos)
    return _picked_output(picked[:pos], K, N, dense)


def _draw_compatible_numpy(table: MemberTable, unique: np.ndarray, lik: np.ndarray, rng: np.random.Generator, *,
                           dense: bool = True) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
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
        return _draw_later_dense(table, unique, lik, ic, rng, dense)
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
    return _picked_output(np.concatenate(picked), K, N, dense)


def _checked_compatible(table: MemberTable, unique: np.ndarray, lik: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    if table.any_impossible():
        raise TotalConflictError(
            "a proposal sample has plausibility pl[z](X̂) = 0 (every likelihood in it is 0), so m[z, X̂] is undefined; "
            "drop it first (its importance weight is 0)"
        )
    return _draw_compatible(table, unique, lik, rng)


def compatible_sample(samples: np.ndarray, likelihoods: ArrayLike, rng: np.random.Generator, *,
                      which: ArrayLike | None = None) -> np.ndarray:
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
    numpy.ndarray
        Bool array of the same shape as ``samples``. With one shared vector the draws for a seed are
        those of the loop-free algorithm above (duplicate samples share one table); one row per sample
        (or ``which``) with all rows equal to l gives the very same draws.

    Raises
    ------
    SubsetError
        ``samples`` not a boolean (K, ...state) array.
    LikelihoodError
        Likelihoods of the wrong shape, NaN or outside [0, 1]; ``which`` not K indices in [0, F).
    TotalConflictError
        A sample with pl[z](X̂) = 0 (drop it first: its importance weight is 0).
    RandomStateError
        No Generator.

    Examples
    --------
    >>> X = np.array([[True, True, False]])
    >>> compatible_sample(X, [1.0, 0.0, 0.5], np.random.default_rng(0))  # x0 certain, x1 impossible
    array([[ True, False, False]])
    """
    check_rng(rng)
    X = np.asarray(samples)
    flat = as_sample_matrix(X)
    K, N = flat.shape
    lik = as_likelihoods(likelihoods)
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
        table = object.__new__(MemberTable)
        table._build(flat, _log1m(lik), np.arange(K), idx.astype(np.intp), np.arange(K))
        return _checked_compatible(table, flat, lik, rng).reshape(X.shape)
    lik = checked_likelihoods(lik, N)
    first, rows = unique_rows(flat)
    return _checked_compatible(MemberTable._shared(flat[first], lik, rows), flat[first], lik[None], rng).reshape(X.shape)


RESAMPLING_METHODS = ("multinomial", "systematic")


def resample(weights: ArrayLike, K: int, rng: np.random.Generator, method: str = "multinomial") -> np.ndarray:
    """Indices of ``K`` draws with probability proportional to ``weights`` (SIR resampling, Sect. 3.4.2).

    The resampling step of the evidential particle filter (Sect. 3.4.2), of FastSLAM (Fig. 4.2,
    lines 9–12) and of the Bayesian SIR filter.

    Parameters
    ----------
    weights : array (n,)
        Finite non-negative importance weights with a positive sum (any scale: they are divided by
        their maximum first, so weights near 1e308 do not overflow).
    K : int
        Number of draws.
    rng : numpy.random.Generator
        Source of the random numbers.
    method : {"multinomial", "systematic"}
        ``"multinomial"``: independent draws, as in the thesis. ``"systematic"``: one uniform offset
        and ``K`` evenly spaced pointers — the low-variance resampler, in which index i is drawn
        ⌊K·w̄_i⌋ or ⌈K·w̄_i⌉ times.

    Returns
    -------
    numpy.ndarray
        ``K`` int indices into ``weights``.

    Raises
    ------
    ShapeError
        Weights that are not a non-empty 1-d array.
    MassError
        Weights that are not finite non-negative real numbers.
    TotalConflictError
        If every weight is 0.
    OptionError
        An unknown ``method``.
    """
    check_rng(rng)
    check_option(method, RESAMPLING_METHODS, "method")
    K = _sample_count(K, "K (the number of draws)")
    raw = np.asarray(weights)
    if raw.dtype == bool or raw.dtype.kind not in "iuf":
        raise MassError(f"weights must be real numbers, got dtype {raw.dtype}")
    w = raw.astype(float)
    if w.ndim != 1 or w.size == 0:
        raise ShapeError(f"weights must be a non-empty 1-d array (one weight per sample), got shape {w.shape}")
    if not np.all(np.isfinite(w)) or (w < 0).any():
        raise MassError("weights must be a 1-d array of finite non-negative numbers")
    top = w.max(initial=0.0)
    if top <= 0:
        raise TotalConflictError("every importance weight is 0: the observation contradicts every sample")
    w = w / top  # the sum of the scaled weights cannot overflow
    cum = np.cumsum(w / w.sum())
    cum[-1] = 1.0
    if method == "multinomial":
        pointers = rng.random(K)
    else:
        pointers = (rng.random() + np.arange(K)) / max(K, 1)
    return np.minimum(np.searchsorted(cum, pointers, side="right"), w.size - 1)


def effective_sample_size(weights: ArrayLike) -> float:
    """ESS = 1 / Σ_k w̄_k² of the normalized weights w̄ (the usual trigger for resampling).

    Between 1 (one sample carries all weight) and K (equal weights). FastSLAM resamples when it falls
    below a fraction of K (Sect. 4.3 option; the thesis resamples at every step, Fig. 4.2).

    Parameters
    ----------
    weights : array (K,)
        Finite non-negative weights with a positive sum.

    Returns
    -------
    float

    Raises
    ------
    ShapeError
        Weights that are not a non-empty 1-d array.
    MassError
        NaN/inf or negative weights, or a zero sum.

    Examples
    --------
    >>> effective_sample_size([1, 1, 0, 0])
    2.0
    """
    w = np.asarray(weights)
    if w.ndim != 1:
        raise ShapeError(f"weights must be a 1-d array (one weight per sample), got shape {w.shape}")
    w = normalized_weights(w, w.shape[0])
    return float(1.0 / np.sum(w * w))



# --------------------------------------------------------------------------------------------
# estimators
# --------------------------------------------------------------------------------------------

def _subset_vector(subset: ArrayLike, N: int) -> np.ndarray:
    s = np.asarray(subset)
    if s.dtype != bool:
        idx = check_index(s, N, "subset (element indices)").ravel()  # no wrap-around of -1
        s = np.zeros(N, dtype=bool)
        s[idx] = True
    s = s.ravel()
    if s.size != N:
        raise SubsetError(f"a subset must be a boolean array of {N} elements (the state), or element indices")
    return s


_ESTIMATOR_DOC = """
    Parameters
    ----------
    samples : bool array (K, ...state)
        K ≥ 1 focal-set samples.
    subset : bool array of the state's size (or shape), or int array of element indices
        The set A (flattened element order).
    weights : array (K,), optional
        Sample weights (any positive scale); default uniform.

    Returns
    -------
    float
        The estimate, in [0, 1].

    Raises
    ------
    SubsetError
        ``samples`` not a boolean (K, ...state) array, or a subset that is not one of the state.
    ShapeError
        K = 0, or weights of the wrong length.
    MassError
        Invalid weights.
"""


def sample_mass(samples: np.ndarray, subset: ArrayLike, weights: ArrayLike | None = None) -> float:
    X = as_sample_matrix(samples)
    A = _subset_vector(subset, X.shape[1])
    return float(normalized_weights(weights, X.shape[0]) @ (X == A).all(axis=1))


def sample_bel(samples: np.ndarray, subset: ArrayLike, weights: ArrayLike | None = None) -> float:
    X = as_sample_matrix(samples)
    A = _subset_vector(subset, X.shape[1])
    inside = ~(X & ~A).any(axis=1) & X.any(axis=1)
    return float(normalized_weights(weights, X.shape[0]) @ inside)


def sample_pl(samples: np.ndarray, subset: ArrayLike, weights: ArrayLike | None = None) -> float:
    X = as_sample_matrix(samples)
    A = _subset_vector(subset, X.shape[1])
    return float(normalized_weights(weights, X.shape[0]) @ (X & A).any(axis=1))


sample_mass.__doc__ = """Estimate m(A): the (weighted) fraction of samples equal to A (Sect. 3.4).
""" + _ESTIMATOR_DOC + """
    Examples
    --------
    >>> X = np.array([[True, False], [True, True]])
    >>> sample_mass(X, [0]), sample_mass(X, [0, 1])
    (0.5, 0.5)
"""
sample_bel.__doc__ = """Estimate bel(A) = Σ_{∅≠B⊆A} m(B): fraction of non-empty samples inside A (Eq. 2.6).
""" + _ESTIMATOR_DOC + """
    Examples
    --------
    >>> sample_bel(np.array([[True, False], [True, True]]), [0])
    0.5
"""
sample_pl.__doc__ = """Estimate pl(A) = Σ_{B∩A≠∅} m(B): fraction of samples meeting A (Eq. 2.14).
""" + _ESTIMATOR_DOC + """
    Examples
    --------
    >>> sample_pl(np.array([[True, False], [True, True]]), [1])
    0.5
"""


def _column_sums(flat: np.ndarray, row_weights: np.ndarray) -> np.ndarray:
    """Σ_k row_weights[k] · flat[k, i] for every column i, in O(members) (samples are usually sparse)."""
    k, i = np.divmod(np.flatnonzero(flat), flat.shape[1])
    return np.bincount(i, weights=row_weights[k], minlength=flat.shape[1])


def marginal_plausibility(samples: np.ndarray, weights: ArrayLike | None = None) -> np.ndarray:
    """pl({x}) for every element x at once (the contour function), in the state shape (Fig. 3.9, 3.10).

    Parameters
    ----------
    samples : bool array (K, ...state)
        K ≥ 1 focal-set samples.
    weights : array (K,), optional
        Sample weights; default uniform.

    Returns
    -------
    numpy.ndarray
        Float array of the state shape, values in [0, 1].

    Raises
    ------
    SubsetError
        ``samples`` not a boolean (K, ...state) array.
    ShapeError
        K = 0, or weights of the wrong length.
    MassError
        Invalid weights.

    Examples
    --------
    >>> marginal_plausibility(np.array([[True, False], [True, True]]))
    array([1. , 0.5])
    """
    X = np.asarray(samples)
    flat = as_sample_matrix(X)
    return np.minimum(_column_sums(flat, normalized_weights(weights, flat.shape[0])), 1.0).reshape(X.shape[1:])


def sample_pignistic(samples: np.ndarray, weights: ArrayLike | None = None) -> np.ndarray:
    """BetP(x) = Σ_A m(A) [x ∈ A] / |A| estimated from samples (Eq. 2.83), in the state shape.

    Parameters
    ----------
    samples : bool array (K, ...state)
        K ≥ 1 non-empty focal-set samples.
    weights : array (K,), optional
        Sample weights; default uniform.

    Returns
    -------
    numpy.ndarray
        Float array of the state shape summing to 1.

    Raises
    ------
    TotalConflictError
        A sample is ∅ (BetP needs a normalized belief).
    SubsetError, ShapeError, MassError
        As :func:`marginal_plausibility`.

    Examples
    --------
    >>> sample_pignistic(np.array([[True, False], [True, True]]))
    array([0.75, 0.25])
    """
    X = np.asarray(samples)
    flat = as_sample_matrix(X)
    w = normalized_weights(weights, flat.shape[0])
    size = np.count_nonzero(flat, axis=1)
    if (size == 0).any():
        raise TotalConflictError("a sample is ∅; BetP needs normalized samples")
    return _column_sums(flat, w / size).reshape(X.shape[1:])


def project_samples(samples: np.ndarray, axes: int | Sequence[int]) -> np.ndarray:
    """Marginalize structured samples onto the state axes ``axes`` (Eq. 2.50): a set's projection.

    ``samples`` has shape (K, *state); ``axes`` index the state dimensions (0 = first state axis).
    E.g. tracking samples (K, 4, H, W) projected on (1, 2) give position samples (K, H, W).

    Parameters
    ----------
    samples : bool array (K, ...state)
        Focal-set samples of a structured state.
    axes : int or sequence of int
        Distinct state axes to keep, in the order wanted.

    Returns
    -------
    numpy.ndarray
        Bool array (K, *kept state dimensions): the projections (Eq. 2.50).

    Raises
    ------
    SubsetError
        ``samples`` not boolean with a state axis, or ``axes`` not distinct indices of state axes.

    Examples
    --------
    >>> X = np.zeros((1, 2, 3), dtype=bool); X[0, 1, 2] = True
    >>> project_samples(X, 1)
    array([[False, False,  True]])
    """
    X = np.asarray(samples)
    if X.dtype != bool or X.ndim < 2:
        raise SubsetError("samples must be a boolean array of shape (K, ...state shape)")
    raw = np.asarray(axes)
    if raw.dtype == bool or raw.dtype.kind not in "iu" or raw.ndim > 1 or raw.size == 0:
        raise SubsetError(f"axes must be one or more integer state axes, got {axes!r}")
    keep = tuple(int(a) for a in raw.ravel())
    state_axes = range(X.ndim - 1)
    if any(a not in state_axes for a in keep) or len(set(keep)) != len(keep):
        raise SubsetError(f"axes must be distinct indices of the {X.ndim - 1} state dimensions, got {keep}")
    drop = tuple(a + 1 for a in state_axes if a not in keep)
    out = X.any(axis=drop) if drop else X
    ranked = sorted(keep)  # remaining axes are in increasing order; put them in the order asked for
    return out.transpose([0] + [1 + ranked.index(a) for a in keep])


def empirical_mass_function(samples: np.ndarray, frame: Frame | str, weights: ArrayLike | None = None) -> MassFunction:
    """The sample set as a (float) mass function: m̂(A) = (weighted) relative frequency of A (Sect. 3.4).

    Parameters
    ----------
    samples : bool array (K, ...state)
        K ≥ 1 focal-set samples with |Θ| state elements.
    frame : Frame or str
        Θ, in the flattened element order of the samples.
    weights : array (K,), optional
        Sample weights; default uniform.

    Returns
    -------
    MassFunction
        m̂ (float; m̂(∅) > 0 if some samples are ∅).

    Raises
    ------
    FrameMismatchError
        The samples do not have |Θ| elements.
    SubsetError, ShapeError, MassError
        As :func:`marginal_plausibility`.

    Examples
    --------
    >>> m = empirical_mass_function(np.array([[True, False], [True, True]]), Frame("ab"))
    >>> m["a"], m["ab"]
    (0.5, 0.5)
    """
    frame = as_frame(frame)
    X = as_sample_matrix(samples)
    if X.shape[1] != frame.n:
        raise FrameMismatchError(f"samples have {X.shape[1]} elements, the frame {frame.n}")
    w = normalized_weights(weights, X.shape[0])
    masks = bool_to_masks(X).astype(mask_dtype(frame.n))
    return MassFunction._from_arrays(frame, masks, w, False)


def sample_error(samples: np.ndarray, exact: MassFunction, weights: ArrayLike | None = None) -> float:
    """‖m̂ − m‖₂ over all subsets of Θ, the approximation error of Fig. 3.8 (via :func:`ebf.euclidean_distance`).

    Parameters
    ----------
    samples : bool array (K, |Θ|)
        K ≥ 1 focal-set samples.
    exact : MassFunction
        The exact m on Θ.
    weights : array (K,), optional
        Sample weights; default uniform.

    Returns
    -------
    float
        The Euclidean distance between the mass vectors, in [0, √2].

    Raises
    ------
    EBFError
        ``exact`` not a MassFunction; otherwise as :func:`empirical_mass_function`.

    Examples
    --------
    >>> m = MassFunction(Frame("ab"), {"a": 0.5, "ab": 0.5})
    >>> sample_error(np.array([[True, False], [True, True]]), m)
    0.0
    """
    if not isinstance(exact, MassFunction):
        raise EBFError(f"exact must be a MassFunction, got {type(exact).__name__}")
    return euclidean_distance(empirical_mass_function(samples, exact.frame, weights), exact)


def sample_total_variation(samples: np.ndarray, exact: MassFunction, weights: ArrayLike | None = None) -> float:
    """½ Σ_A |m̂(A) − m(A)|: total variation between the sample set and an exact mass function.

    The natural distance for checking a sampler: K i.i.d. draws on s focal sets give E[TV] ≤ ½ √(s/K)
    (:func:`total_variation_bound`).

    Parameters
    ----------
    samples : bool array (K, |Θ|)
        K ≥ 1 focal-set samples.
    exact : MassFunction
        The exact m on Θ.
    weights : array (K,), optional
        Sample weights; default uniform.

    Returns
    -------
    float
        The total variation, in [0, 1].

    Raises
    ------
    EBFError
        ``exact`` not a MassFunction; otherwise as :func:`empirical_mass_function`.

    Examples
    --------
    >>> m = MassFunction(Frame("ab"), {"a": 0.5, "ab": 0.5})
    >>> sample_total_variation(np.array([[True, False], [True, False]]), m)
    0.5
    """
    if not isinstance(exact, MassFunction):
        raise EBFError(f"exact must be a MassFunction, got {type(exact).__name__}")
    emp = empirical_mass_function(samples, exact.frame, weights)
    masks = np.union1d(emp.masks, exact.masks)
    return 0.5 * float(np.abs(emp.masses_at(masks).astype(float) - exact.masses_at(masks).astype(float)).sum())


def total_variation_bound(support: int, K: int, delta: float = 1e-9) -> float:
    """A bound that the total variation of K i.i.d. draws exceeds with probability at most ``delta``.

    For K independent draws from a law on ``support`` outcomes, E[TV] ≤ ½ √(support/K) (Cauchy–Schwarz
    on the multinomial standard deviations), and TV, a function of the draws with bounded differences
    1/K, exceeds its mean by more than √(log(1/δ)/(2K)) with probability at most δ (McDiarmid). This is
    the tolerance with which the book and the tests compare sampled mass functions to exact ones
    (Fig. 3.8, 5.3).

    Parameters
    ----------
    support : int
        Number of outcomes with positive probability (focal sets of the exact mass function).
    K : int
        Number of independent samples, K ≥ 1.
    delta : float
        Allowed probability of exceeding the bound, in (0, 1).

    Returns
    -------
    float
        ½ √(support/K) + √(log(1/δ)/(2K)).

    Raises
    ------
    EBFError
        Invalid ``support``, ``K`` or ``delta``.

    Examples
    --------
    >>> round(total_variation_bound(4, 10_000), 4)
    0.0422
    """
    support = check_count(support, "support", minimum=1)
    K = check_count(K, "K", minimum=1)
    delta = check_real(delta, "delta", low=0.0, high=1.0, low_open=True, high_open=True)
    return 0.5 * float(np.sqrt(support / K)) + float(np.sqrt(np.log(1 / delta) / (2 * K)))
