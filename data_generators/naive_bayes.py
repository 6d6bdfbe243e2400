"""Synthetic naive-Bayes classification data of thesis Sect. 5.4.6 (Eq. 5.43, Fig. 5.6).

The true joint distribution is P(x, z_1..z_F) ∝ P(x) Π_i P(z_i | x) (Eq. 5.43) with 2 classes and
10 features of 10 values. Every parameter is a uniform number in [0, 1), normalized (footnote 8);
a feature distribution P(z_i | x) is accepted only if its entropy is below 80 % of the maximum
log V (about 0.6 % of the uniform draws pass, so acceptance is done in vectorised batches).

* :func:`random_models` — R independent models at once: prior (R, C), likelihoods (R, F, C, V).
* :func:`sample_counts` — nested count vectors: the counts of the first s samples drawn from every
  P(z_i | x), for each requested s (so the accuracy curves of Fig. 5.6 vary smoothly).
* :func:`sample_items` — labelled test items (x, z_1..z_F) from the joint.
* :func:`accuracy_curves` — the experiment of Fig. 5.6: mean accuracy per construction method and
  sample count (classification as in Sect. 5.3.1 with a vacuous/uniform class prior).

CLI: ``python -m data_generators.naive_bayes --out nb.npz --models 100`` writes models and items.
"""

from __future__ import annotations

import argparse

import numpy as np

from ebf.validation import check_rng

__all__ = ["random_models", "sample_counts", "sample_items", "accuracy_curves"]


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
    """
    check_rng(rng)
    if not 0 < max_entropy_ratio <= 1:
        raise ValueError(f"max_entropy_ratio must lie in (0, 1], got {max_entropy_ratio}")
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


def sample_counts(likelihoods: np.ndarray, sample_counts, rng: np.random.Generator) -> np.ndarray:
    """Nested counts: out[..., j, :] counts the first s_j draws from each P(z_i | x) (``likelihoods`` (..., V)).

    ``sample_counts`` is the increasing sequence s_0 < s_1 < …; one sequence of max(s) draws is made
    per distribution and counted at every s_j. Returns shape (..., len(sample_counts), V).
    """
    check_rng(rng)
    shown = np.asarray(sample_counts, dtype=int)
    if shown.ndim != 1 or (np.diff(shown) <= 0).any() or shown[0] < 0:
        raise ValueError("sample_counts must be a strictly increasing sequence of non-negative integers")
    V = likelihoods.shape[-1]
    draws = _categorical(likelihoods, int(shown[-1]), rng)  # (..., S)
    out = np.zeros(likelihoods.shape[:-1] + (shown.size, V), dtype=np.int32)
    running = np.zeros(likelihoods.shape[:-1] + (V,), dtype=np.int32)
    prev = 0
    for j, s in enumerate(shown):
        if s > prev:
            running = running + (draws[..., prev:s, None] == np.arange(V)).sum(axis=-2, dtype=np.int32)
        out[..., j, :] = running
        prev = s
    return out


def sample_items(prior: np.ndarray, likelihoods: np.ndarray, size: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """``size`` labelled items per model from the joint (Eq. 5.43): classes (R, size), features (R, size, F)."""
    check_rng(rng)
    R, F, C, V = likelihoods.shape
    x = _categorical(prior, size, rng)  # (R, size)
    # P(z_i | x) for the drawn classes: (R, size, F, V)
    p = np.take_along_axis(likelihoods[:, None], x[:, :, None, None, None], axis=3)[:, :, :, 0, :]
    z = _categorical(p, 1, rng)[..., 0]
    return x, z


def accuracy_curves(methods, sample_counts_to_show, repetitions: int, rng: np.random.Generator, *,
                    alpha: float = 0.5, items_per_model: int = 20, chunk: int = 500, progress=None) -> dict:
    """The experiment of Fig. 5.6: mean accuracy of each construction for each sample count.

    For every repetition a random model (:func:`random_models`); from each P(z_i | x), s samples
    (nested over s); each feature distribution becomes singleton plausibilities with a method of
    Sect. 5.4 (:func:`ebf.recognition.singleton_plausibilities`); test items from the joint are
    classified as in Sect. 5.3.1 — vacuous prior for the evidential methods (decision argmax of the
    GBT's BetP = argmax Π_i pl[x](z_i)), uniform prior for ML and Laplace (argmax Π_i P(z_i | x));
    both are argmax_x Σ_i log pl[x](z_i), ties broken at random. ML rows without samples are uniform.

    Parameters
    ----------
    methods : sequence of (label, method name, alpha or None)
        e.g. ``[("IDM", "idm", None), ("BelMax* α=0.5", "belmax_ordered", 0.5)]``.
    sample_counts_to_show : sequence of int
    repetitions : int
        Models (20 000 in the thesis).
    items_per_model : int
        Test items per model (more items per model lowers the variance at the same cost of models).

    Returns
    -------
    dict label -> (mean accuracy array over the sample counts, standard error array).
    """
    from ebf.recognition.learning import singleton_plausibilities
    from ebf.recognition.inference import gbt_decision

    check_rng(rng)
    counts_shown = np.asarray(sample_counts_to_show, dtype=int)
    hits = {label: [] for label, _, _ in methods}
    chunks = range(0, repetitions, chunk)
    if progress is not None:
        chunks = progress(chunks)
    for lo in chunks:
        r = min(chunk, repetitions - lo)
        prior, lik = random_models(r, rng)
        x, z = sample_items(prior, lik, items_per_model, rng)  # (r, T), (r, T, F)
        counts = sample_counts(lik, counts_shown, rng)  # (r, F, C, len(shown), V)
        counts = np.moveaxis(counts, 3, 0)  # (n_shown, r, F, C, V)
        for label, method, a in methods:
            pl = singleton_plausibilities(method, counts, alpha=a if a is not None else 0.05, empty="uniform")
            with np.errstate(divide="ignore"):
                logpl = np.log(pl)  # (n_shown, r, F, C, V)
            # score[s, r, t, c] = Σ_f log pl[s, r, f, c, z[r, t, f]]
            F = lik.shape[1]
            zz = np.broadcast_to(z[None, :, :, :, None, None], (counts_shown.size, r, z.shape[1], F, lik.shape[2], 1))
            g = np.take_along_axis(np.broadcast_to(logpl[:, :, None], (counts_shown.size, r, z.shape[1]) + logpl.shape[2:]),
                                   zz, axis=-1)[..., 0]  # (n_shown, r, T, F, C)
            score = g.sum(axis=3)
            dec = gbt_decision(score, rng)
            hits[label].append((dec == x[None]).reshape(counts_shown.size, -1))
    out = {}
    for label, h in hits.items():
        h = np.concatenate(h, axis=1).astype(float)
        out[label] = (h.mean(axis=1), h.std(axis=1, ddof=1) / np.sqrt(h.shape[1]))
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
