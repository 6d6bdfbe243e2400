"""Synthetic naive-Bayes classification data of thesis Sect. 5.4.6 (Eq. 5.43, Fig. 5.6).

The true joint distribution is P(x, z_1..z_F) ∝ P(x) Π_i P(z_i | x) (Eq. 5.43) with 2 classes and
10 features of 10 values. Every parameter is a uniform number in [0, 1), normalized (footnote 8);
a feature distribution P(z_i | x) is accepted only if its entropy is below 80 % of the maximum
log V (about 0.6 % of the uniform draws pass, so acceptance is done in vectorised batches).

* :func:`random_models` — R independent models at once: prior (R, C), likelihoods (R, F, C, V).
* :func:`sample_counts` — nested count vectors: the counts of the first s samples drawn from every
  P(z_i | x), for each requested s (so the accuracy curves of Fig. 5.6 vary smoothly).
* :func:`sample_items` — labelled test items (x, z_1..z_F) from the joint.
* :func:`accuracy_hits` — one run of the experiment of Fig. 5.6 (correctness of every item per
  construction method and sample count; classification as in Sect. 5.3.1 with a vacuous/uniform
  class prior); :func:`accuracy_curves` — many runs through :func:`ebf.run_repetitions`, averaged.

CLI: ``python -m data_generators.naive_bayes --out nb.npz --models 100`` writes models and items.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from concurrent.futures import Executor
from typing import Any

import numpy as np

from ebf.errors import EBFError, ShapeError
from ebf.validation import as_probability_vector, check_count, check_option, check_real, check_rng

__all__ = ["random_models", "sample_counts", "sample_items", "accuracy_hits", "accuracy_curves"]


def _accepted_distributions(count: int, values: int, max_entropy_ratio: float, rng: np.random.Generator) -> np.ndarray:
    from scipy.special import entr

    out = np.empty((0, values))
    limit = max_entropy_ratio * np.log(values)
    while out.shape[0] < count:
        need = count - out.shape[0]
        batch = max(1024, int(need / 0.004))
        # candidates in float32 (twice as fast; ~0.6 % are accepted), accepted ones kept as float64
        p = rng.random((min(batch, 2_000_000), values), dtype=np.float32)
        p /= p.sum(axis=1, keepdims=True)
        H = entr(p).sum(axis=1)  # −Σ p log p with 0 log 0 = 0
        out = np.concatenate((out, p[H < limit][:need].astype(np.float64)))
    out /= out.sum(axis=1, keepdims=True)
    return out


def random_models(repetitions: int, rng: np.random.Generator, *, n_classes: int = 2, n_features: int = 10,
                  n_values: int = 10, max_entropy_ratio: float = 0.8) -> tuple[np.ndarray, np.ndarray]:
    """R random naive-Bayes models (Eq. 5.43): prior (R, C) and likelihoods (R, F, C, V).

    The prior is a normalized uniform vector; each P(z_i | x) a normalized uniform vector accepted
    only if its entropy is < ``max_entropy_ratio`` · log V (Sect. 5.4.6).

    Parameters
    ----------
    repetitions : int
        R, the number of models (≥ 0).
    rng : numpy.random.Generator
        The source of randomness.
    n_classes, n_features, n_values : int
        C (≥ 1), F (≥ 1), V (≥ 2): classes, features per item, values per feature.
    max_entropy_ratio : float
        Acceptance threshold in (0, 1] relative to log V (0.8 in the thesis). Low thresholds
        accept few uniform draws and take long; below 0.75 the sampler refuses.

    Returns
    -------
    (prior, likelihoods) : arrays (R, C) and (R, F, C, V)
        Every prior and every P(z_i | x) sums to 1.

    Raises
    ------
    EBFError
        Counts out of range, a ratio outside [0.75, 1].
    """
    check_rng(rng)
    repetitions = check_count(repetitions, "repetitions")
    n_classes = check_count(n_classes, "n_classes", 1)
    n_features = check_count(n_features, "n_features", 1)
    n_values = check_count(n_values, "n_values", 2)
    max_entropy_ratio = check_real(max_entropy_ratio, "max_entropy_ratio", low=0.75, high=1.0)
    if repetitions * n_features * n_classes * n_values > 50_000_000:
        raise EBFError(f"{repetitions} models of {n_features}·{n_classes}·{n_values} values are too many at once; "
                       "draw them in chunks")
    prior = rng.random((repetitions, n_classes))
    prior /= prior.sum(axis=1, keepdims=True)
    lik = _accepted_distributions(repetitions * n_features * n_classes, n_values, max_entropy_ratio, rng)
    return prior, lik.reshape(repetitions, n_features, n_classes, n_values)


def _categorical(p: np.ndarray, size: int, rng: np.random.Generator) -> np.ndarray:
    """``size`` draws from each categorical distribution in the last axis of p: shape p.shape[:-1] + (size,)."""
    cum = np.cumsum(p, axis=-1)
    cum[..., -1] = 1.0
    u = rng.random(p.shape[:-1] + (size,))
    return (u[..., :, None] >= cum[..., None, :]).sum(axis=-1)


def sample_counts(likelihoods: np.ndarray, sample_counts: Sequence[int] | np.ndarray,
                  rng: np.random.Generator) -> np.ndarray:
    """Nested counts: out[..., j, :] counts the first s_j draws from each P(z_i | x).

    One sequence of max(s) draws is made per distribution and counted at every s_j, so the
    accuracy curves of Fig. 5.6 vary smoothly with s.

    Parameters
    ----------
    likelihoods : array (..., V)
        Categorical distributions in the last axis.
    sample_counts : sequence of int
        The strictly increasing sample sizes s_0 < s_1 < … (s_0 ≥ 0).
    rng : numpy.random.Generator
        The source of randomness.

    Returns
    -------
    numpy.ndarray
        int32 counts of shape (..., len(sample_counts), V); row j sums to s_j.

    Raises
    ------
    MassError
        ``likelihoods`` not probability vectors.
    ShapeError
        ``sample_counts`` not a strictly increasing sequence of non-negative integers.
    """
    check_rng(rng)
    lik = as_probability_vector(likelihoods, "likelihoods")
    raw = np.asarray(sample_counts)
    if raw.dtype == bool or raw.dtype.kind not in "iu" or raw.ndim != 1 or raw.size == 0 \
            or (np.diff(raw) <= 0).any() or raw[0] < 0:
        raise ShapeError("sample_counts must be a strictly increasing sequence of non-negative integers")
    shown = raw.astype(np.int64)
    if lik[..., 0].size * int(shown[-1]) * lik.shape[-1] > 200_000_000:
        raise EBFError(f"{lik[..., 0].size} distributions × {int(shown[-1])} draws are too many at once; use fewer")
    V = lik.shape[-1]
    draws = _categorical(lik, int(shown[-1]), rng)  # (..., S)
    out = np.zeros(lik.shape[:-1] + (shown.size, V), dtype=np.int32)
    running = np.zeros(lik.shape[:-1] + (V,), dtype=np.int32)
    prev = 0
    for j, s in enumerate(shown):
        if s > prev:
            running = running + (draws[..., prev:s, None] == np.arange(V)).sum(axis=-2, dtype=np.int32)
        out[..., j, :] = running
        prev = s
    return out


def sample_items(prior: np.ndarray, likelihoods: np.ndarray, size: int,
                 rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """``size`` labelled items per model from the joint P(x) Π_i P(z_i | x) (Eq. 5.43).

    Parameters
    ----------
    prior : array (R, C)
        P(x) of every model.
    likelihoods : array (R, F, C, V)
        P(z_i | x) of every model.
    size : int
        Items per model.
    rng : numpy.random.Generator
        The source of randomness.

    Returns
    -------
    (classes, features) : int arrays (R, size) and (R, size, F)

    Raises
    ------
    MassError
        ``prior`` or ``likelihoods`` not probability vectors.
    ShapeError
        Inconsistent shapes.
    """
    check_rng(rng)
    size = check_count(size, "size")
    prior = as_probability_vector(prior, "prior")
    likelihoods = as_probability_vector(likelihoods, "likelihoods")
    if prior.ndim != 2 or likelihoods.ndim != 4 or likelihoods.shape[0] != prior.shape[0] \
            or likelihoods.shape[2] != prior.shape[1]:
        raise ShapeError(f"prior must be (R, C) and likelihoods (R, F, C, V) with the same R and C, "
                         f"got {prior.shape} and {likelihoods.shape}")
    R, F, C, V = likelihoods.shape
    x = _categorical(prior, size, rng)  # (R, size)
    # P(z_i | x) for the drawn classes: (R, size, F, V)
    p = np.take_along_axis(likelihoods[:, None], x[:, :, None, None, None], axis=3)[:, :, :, 0, :]
    z = _categorical(p, 1, rng)[..., 0]
    return x, z


def _methods(methods: Any) -> list[tuple[str, str, float | None]]:
    from ebf.recognition.active import METHODS

    out = []
    try:
        items = list(methods)
    except TypeError as err:
        raise ShapeError("methods must be a sequence of (label, method, alpha or None) triples") from err
    if not items:
        raise ShapeError("methods must name at least one construction")
    for m in items:
        if not isinstance(m, (tuple, list)) or len(m) != 3 or not isinstance(m[0], str):
            raise ShapeError(f"methods must be (label, method, alpha or None) triples, got {m!r}")
        check_option(m[1], METHODS, "method")
        a = None if m[2] is None else check_real(m[2], "alpha", low=0, high=1, low_open=True, high_open=True)
        out.append((m[0], m[1], a))
    return out


def accuracy_hits(methods: Sequence[tuple[str, str, float | None]], sample_counts_to_show: Sequence[int] | np.ndarray,
                  repetitions: int, rng: np.random.Generator, items_per_model: int = 20) -> dict[str, np.ndarray]:
    """One run of the Fig. 5.6 experiment: correctness of every test item, per construction and sample count.

    For every one of ``repetitions`` random models (:func:`random_models`): s samples from each
    P(z_i | x) (nested over s, :func:`sample_counts`); each feature distribution becomes singleton
    plausibilities with a method of Sect. 5.4 (:func:`ebf.recognition.singleton_plausibilities`);
    ``items_per_model`` test items from the joint (Eq. 5.43) are classified as in Sect. 5.3.1 —
    vacuous prior for the evidential methods (decision argmax of the GBT's BetP = argmax
    Π_i pl[x](z_i)), uniform prior for ML and Laplace (argmax Π_i P(z_i | x)); both are
    argmax_x Σ_i log pl[x](z_i), ties broken at random. ML rows without samples are uniform.
    A module-level function, so that :func:`accuracy_curves` can spread runs over processes.

    Parameters
    ----------
    methods : sequence of (label, method name, alpha or None)
        e.g. ``[("IDM", "idm", None), ("BelMax* α=0.5", "belmax_ordered", 0.5)]`` (None: α = 0.05).
    sample_counts_to_show : sequence of int
        Strictly increasing sample sizes.
    repetitions : int
        Models in this run.
    rng : numpy.random.Generator
        The run's randomness.
    items_per_model : int
        Test items per model.

    Returns
    -------
    dict
        label -> bool array (len(sample_counts_to_show), repetitions · items_per_model).

    Raises
    ------
    ShapeError, OptionError
        Malformed ``methods`` or sample counts.
    """
    from ebf.recognition.inference import gbt_decision
    from ebf.recognition.learning import singleton_plausibilities

    check_rng(rng)
    methods = _methods(methods)
    repetitions = check_count(repetitions, "repetitions")
    items_per_model = check_count(items_per_model, "items_per_model", 1)
    counts_shown = np.asarray(sample_counts_to_show)
    if counts_shown.dtype == bool or counts_shown.dtype.kind not in "iu" or counts_shown.ndim != 1 or counts_shown.size == 0:
        raise ShapeError("sample_counts_to_show must be a non-empty sequence of non-negative integers")
    prior, lik = random_models(repetitions, rng)
    x, z = sample_items(prior, lik, items_per_model, rng)  # (r, T), (r, T, F)
    counts = sample_counts(lik, counts_shown, rng)  # (r, F, C, len(shown), V)
    counts = np.moveaxis(counts, 3, 0)  # (n_shown, r, F, C, V)
    S, r, T = counts_shown.size, repetitions, items_per_model
    F, C = lik.shape[1], lik.shape[2]
    hits = {}
    for label, method, a in methods:
        pl = singleton_plausibilities(method, counts, alpha=a if a is not None else 0.05, empty="uniform")
        with np.errstate(divide="ignore"):
            logpl = np.log(pl)  # (n_shown, r, F, C, V)
        # score[s, r, t, c] = Σ_f log pl[s, r, f, c, z[r, t, f]]
        zz = np.broadcast_to(z[None, :, :, :, None, None], (S, r, T, F, C, 1))
        g = np.take_along_axis(np.broadcast_to(logpl[:, :, None], (S, r, T) + logpl.shape[2:]), zz, axis=-1)[..., 0]
        dec = gbt_decision(g.sum(axis=3), rng)
        hits[label] = (dec == x[None]).reshape(S, -1)
    return hits


def accuracy_curves(methods: Sequence[tuple[str, str, float | None]], sample_counts_to_show: Sequence[int] | np.ndarray,
                    repetitions: int, rng: np.random.Generator, *, items_per_model: int = 20, chunk: int = 500,
                    executor: Executor | None = None, workers: int | None = None) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """The experiment of Fig. 5.6: mean accuracy of each construction for each sample count.

    The ``repetitions`` models are split into runs of ``chunk`` models; run k gets the k-th child of
    ``rng`` (``rng.spawn``) and is computed by :func:`accuracy_hits` through
    :func:`ebf.run_repetitions`, so the result is the same serially, on a thread pool or a process
    pool.

    Parameters
    ----------
    methods : sequence of (label, method name, alpha or None)
        As in :func:`accuracy_hits`.
    sample_counts_to_show : sequence of int
        Strictly increasing sample sizes.
    repetitions : int
        Models (20 000 in the thesis).
    rng : numpy.random.Generator
        Seeds the runs.
    items_per_model : int
        Test items per model (more items per model lowers the variance at the same cost of models).
    chunk : int
        Models per run.
    executor : concurrent.futures.Executor, optional
        Where the runs go (default: a process pool over the local cores, see :func:`ebf.run_repetitions`).
    workers : int, optional
        Size of the default pool; ``workers=1`` runs serially in this process.

    Returns
    -------
    dict
        label -> (mean accuracy array over the sample counts, its standard error array).

    Raises
    ------
    EBFError
        Invalid arguments (see :func:`accuracy_hits`).
    """
    from ebf.repetitions import run_repetitions

    check_rng(rng)
    methods = _methods(methods)
    repetitions = check_count(repetitions, "repetitions", 1)
    chunk = check_count(chunk, "chunk", 1)
    sizes = [min(chunk, repetitions - lo) for lo in range(0, repetitions, chunk)]
    runs = [(methods, sample_counts_to_show, r, child, items_per_model) for r, child in zip(sizes, rng.spawn(len(sizes)))]
    results = run_repetitions(accuracy_hits, runs, executor, workers=workers)
    out = {}
    for label, _, _ in methods:
        h = np.concatenate([res[label] for res in results], axis=1).astype(float)
        se = h.std(axis=1, ddof=1) / np.sqrt(h.shape[1]) if h.shape[1] > 1 else np.zeros(h.shape[0])
        out[label] = (h.mean(axis=1), se)
    return out


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description="Write random naive-Bayes models (Sect. 5.4.6) and test items to .npz")
    ap.add_argument("--out", required=True)
    ap.add_argument("--models", type=int, default=100)
    ap.add_argument("--items", type=int, default=20)
    ap.add_argument("--samples", type=int, default=100, help="training samples per feature distribution (nested counts)")
    ap.add_argument("--seed", type=int, default=2014)
    args = ap.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    prior, lik = random_models(args.models, rng)
    x, z = sample_items(prior, lik, args.items, rng)
    counts = sample_counts(lik, np.arange(args.samples + 1), rng)
    np.savez_compressed(args.out, prior=prior, likelihoods=lik, item_classes=x, item_features=z, counts=counts)
    print(f"wrote {args.out}: {args.models} models, {args.items} items each, counts up to {args.samples} samples")


if __name__ == "__main__":
    main()
