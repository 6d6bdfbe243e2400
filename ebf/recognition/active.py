"""Active evidential recognition: the sensorimotor model and the recognition loop (thesis Sect. 5.3, 5.5).

The architecture of Fig. 5.1 repeats: choose the action of largest expected information gain
(Eq. 5.6–5.8, :mod:`ebf.information_gain`), observe its feature, update the class belief
(Eq. 5.2–5.4, :mod:`ebf.inference`), until the largest pignistic probability reaches a threshold
(0.99 in Sect. 5.5.4) or every action has been performed.

* :func:`sensorimotor_model` — pl[x, u](z) from class × action × feature histograms with a
  construction of Sect. 5.4 (ML, Laplace, IDM, BelMax*, MCD*) applied to every (x, u) row;
  ``motor=False`` pools the actions (the "no motor" row of Fig. 5.12).
* :func:`sensorimotor_histograms` — the histograms of Sect. 5.5.3 from randomly drawn training
  samples (image, position) -> (action prototype, feature prototype).
* :func:`recognize` — one run (Fig. 5.10): information gain or random actions, with three
  inference back ends: ``"closed_form"`` (vacuous prior, exact, any |Θ|), ``"exact"`` (any prior,
  small frames) and ``"sampled"`` (Fig. 5.3 inference with K samples and the Monte-Carlo gain of
  Fig. 5.4).
* :func:`recognition_curves` / :func:`classify` — many test items at once, vectorised over items
  (Fig. 5.11–5.13); :func:`nearest_neighbour` — the NN baseline of Fig. 5.12.

Throughout, the model is an array ``pl`` of shape (|Θ|, |Θ_u|, |Θ_z|) and a test item is the
feature index observed at each action, an int array of shape (|Θ_u|,) (the descriptor at the
action's prototype position: at test time a feature is computed only at the centre of each action
cluster, Sect. 5.5.3).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..errors import EBFError
from .inference import (gbt_decision, gbt_log_normalizer, gbt_pignistic, gbt_pignistic_entropy, log_likelihoods,
                        update_exact, update_sampled)
from .information_gain import choose_action, expected_gain, expected_gain_sampled, gbt_expected_gain
from .learning import singleton_plausibilities
from ..mass import MassFunction
from ..uncertainty import pignistic_entropy
from ..validation import check_rng

__all__ = [
    "METHODS", "sensorimotor_model", "sensorimotor_histograms", "RecognitionRun", "recognize",
    "recognition_curves", "classify", "nearest_neighbour", "stratified_folds", "evaluate",
]

#: the constructions of Sect. 5.4 usable on large feature frames (|Θ_z| = 100), by their names in
#: :func:`ebf.learning.singleton_plausibilities`
METHODS = ("ml", "laplace", "idm", "belmax_ordered", "mcd_approx")


def sensorimotor_model(counts, method: str = "idm", *, alpha: float = 0.5, s=1, quantile: str = "goodman",
                       motor: bool = True) -> np.ndarray:
    """The sensorimotor likelihoods pl[x, u](z) (Eq. 5.4) from histograms ``counts[x, u, z]`` (Sect. 5.5.3).

    Each row counts[x, u, :] is turned into singleton plausibilities over Θ_z by ``method`` (one of
    :data:`METHODS`, Sect. 5.4; ML rows without samples are uniform). ``motor=False`` ignores the
    action: the histograms are summed over u and the same pl[x](z) is used for every action.
    Returns an array of the shape of ``counts``.
    """
    c = np.asarray(counts, dtype=float)
    if c.ndim != 3:
        raise EBFError(f"counts must have shape (classes, actions, features), got {c.shape}")
    if method not in METHODS:
        raise EBFError(f"unknown method {method!r}; choose one of {METHODS}")
    if not motor:
        pooled = singleton_plausibilities(method, c.sum(axis=1), alpha=alpha, s=s, quantile=quantile, empty="uniform")
        return np.broadcast_to(pooled[:, None, :], c.shape).copy()
    return singleton_plausibilities(method, c, alpha=alpha, s=s, quantile=quantile, empty="uniform")


def sensorimotor_histograms(labels, position_features, position_actions, sample_count: int, rng: np.random.Generator,
                            *, n_classes: int, n_actions: int, n_features: int, images=None) -> np.ndarray:
    """Class × action × feature histograms from random training samples (Sect. 5.5.3, Fig. 5.9).

    For every class, ``sample_count`` pairs (image of that class, position) are drawn uniformly with
    replacement; a sample adds 1 to counts[class, action of the position, feature there].

    Parameters
    ----------
    labels : int array (N,)
        Class of each image.
    position_features : int array (N, P)
        Feature prototype of each image at each of P candidate positions.
    position_actions : int array (P,)
        Action prototype (nearest position prototype) of each candidate position.
    sample_count : int
        Samples per class (the x axis of Fig. 5.11).
    rng : numpy.random.Generator
    images : int array, optional
        Restrict to these images (the training fold).
    """
    check_rng(rng)
    labels = np.asarray(labels)
    feats = np.asarray(position_features)
    acts = np.asarray(position_actions)
    if feats.shape != (labels.size, acts.size):
        raise EBFError(f"position_features must have shape (images, positions) = ({labels.size}, {acts.size}), got {feats.shape}")
    idx = np.arange(labels.size) if images is None else np.asarray(images)
    counts = np.zeros((n_classes, n_actions, n_features), dtype=np.int64)
    if sample_count <= 0:
        return counts
    for x in range(n_classes):
        pool = idx[labels[idx] == x]
        if pool.size == 0:
            raise EBFError(f"class {x} has no training image")
        img = pool[rng.integers(0, pool.size, sample_count)]
        pos = rng.integers(0, acts.size, sample_count)
        flat = acts[pos] * n_features + feats[img, pos]
        counts[x] = np.bincount(flat, minlength=n_actions * n_features).reshape(n_actions, n_features)
    return counts


@dataclass
class RecognitionRun:
    """The record of one recognition run (what Fig. 5.10 draws).

    Attributes
    ----------
    actions, features : int arrays (T,)
        The performed actions u_1..u_T and the observed features z_1..z_T.
    pignistic : array (T + 1, |Θ|)
        BetP of the class belief before the first and after every action (Fig. 5.10g).
    entropy : array (T + 1,)
        H_BetP of the belief (bits).
    gains : array (T, |Θ_u|)
        Expected information gain of every action before each step (0 for performed ones), or an
        empty array if not recorded.
    decision : int
        argmax BetP at the end.
    reached_threshold : bool
    """

    actions: np.ndarray
    features: np.ndarray
    pignistic: np.ndarray
    entropy: np.ndarray
    gains: np.ndarray
    decision: int
    reached_threshold: bool
    beliefs: list = field(default_factory=list)


def _observer(observe, n_actions: int) -> Callable[[int], int]:
    if callable(observe):
        return observe
    f = np.asarray(observe)
    if f.shape != (n_actions,):
        raise EBFError(f"observe must be a callable u -> z or the feature at each of the {n_actions} actions, got shape {f.shape}")
    return lambda u: int(f[u])


def recognize(pl, observe, *, strategy: str = "information_gain", threshold: float = 0.99,
              max_actions: int | None = None, rng: np.random.Generator | None = None,
              inference: str = "closed_form", prior: MassFunction | None = None, samples: int = 10_000,
              ig_samples: int = 1000, record_gains: bool = True, keep_beliefs: bool = False) -> RecognitionRun:
    """One run of the active recognition loop of Fig. 5.1 (Sect. 5.3, 5.5.4).

    Parameters
    ----------
    pl : array (|Θ|, |Θ_u|, |Θ_z|)
        The sensorimotor model pl[x, u](z).
    observe : callable or int array (|Θ_u|,)
        The environment: the feature seen after performing action u.
    strategy : {"information_gain", "random"}
        Greedy expected information gain without repeated actions (Eq. 5.6–5.8), or a random order.
    threshold : float
        Stop once max_x BetP(x) ≥ threshold (0.99 in the thesis); 1.0 or more never stops early.
    max_actions : int, optional
        At most this many actions (default: all).
    rng : numpy.random.Generator
        Needed for ``strategy="random"`` and ``inference="sampled"``.
    inference : {"closed_form", "exact", "sampled"}
        "closed_form": vacuous prior, the belief is GBT(L) and everything is exact and cheap
        (:mod:`ebf.inference`). "exact": any ``prior`` on a small frame (Eq. 5.2 by
        ``ebf.gbt_posterior``, gains by :func:`ebf.information_gain.expected_gain`). "sampled":
        Fig. 5.3 with ``samples`` samples and the Monte-Carlo gain of Fig. 5.4 with ``ig_samples``.
    prior : MassFunction, optional
        m[e₀] on the class frame for "exact" and "sampled" (default vacuous).
    record_gains : bool
        Record the gains of all actions before each step (for Fig. 5.10; with the random strategy
        they are computed too, which costs time).
    keep_beliefs : bool
        Keep the MassFunction after each step ("exact"/"sampled" only).
    """
    P = np.asarray(pl, dtype=float)
    if P.ndim != 3:
        raise EBFError(f"pl must have shape (classes, actions, features), got {P.shape}")
    C, A, Z = P.shape
    logP = log_likelihoods(P)
    obs = _observer(observe, A)
    T = A if max_actions is None else min(int(max_actions), A)
    if strategy not in ("information_gain", "random"):
        raise EBFError(f"strategy must be 'information_gain' or 'random', got {strategy!r}")
    if strategy == "random" or inference == "sampled":
        check_rng(rng)
    order = rng.permutation(A) if strategy == "random" else None

    if inference == "closed_form":
        if prior is not None and not prior.is_vacuous:
            raise EBFError("the closed form needs a vacuous prior; use inference='exact' or 'sampled' for m[e0]")
        state = np.zeros(C)
        betp = lambda: gbt_pignistic(state)
        unc = lambda: float(gbt_pignistic_entropy(state))
        gains_of = lambda: gbt_expected_gain(state, log_pl=logP)
    elif inference in ("exact", "sampled"):
        from ..frame import Frame
        frame = prior.frame if prior is not None else Frame(range(C))
        if frame.n != C:
            raise EBFError(f"the prior is on {frame.n} classes, the model on {C}")
        state = prior.to_float() if prior is not None else MassFunction.vacuous(frame, exact=False)
        from ..decision import pignistic_vector
        betp = lambda: pignistic_vector(state).astype(float)
        unc = lambda: float(pignistic_entropy(state))
        if inference == "exact":
            gains_of = lambda: np.array([expected_gain(state, P[:, u, :]) for u in range(A)])
        else:
            gains_of = lambda: np.array([expected_gain_sampled(state, P[:, u, :], ig_samples, rng) for u in range(A)])
    else:
        raise EBFError(f"inference must be 'closed_form', 'exact' or 'sampled', got {inference!r}")

    actions, features, pig, ent, gains, beliefs = [], [], [betp()], [unc()], [], []
    done: list[int] = []
    reached = pig[-1].max() >= threshold
    for t in range(T):
        if reached:
            break
        if strategy == "information_gain" or record_gains:
            g = gains_of()
            g[done] = 0.0  # performed actions give nothing (Sect. 5.5.4)
            gains.append(g)
        u = choose_action(g, done) if strategy == "information_gain" else int(order[t])
        z = obs(u)
        if not 0 <= z < Z:
            raise EBFError(f"observed feature {z} is not in 0..{Z - 1}")
        if inference == "closed_form":
            state = state + logP[:, u, z]
            if not np.isfinite(gbt_log_normalizer(state)):
                raise EBFError(f"feature {z} after action {u} is impossible under every class (total conflict); "
                               "use a construction that never gives plausibility 0 (e.g. IDM or Laplace)")
        elif inference == "exact":
            state = update_exact(state, P[:, u, z])
        else:
            state = update_sampled(state, P[:, u, z], samples, rng)
        if keep_beliefs:
            beliefs.append(state)
        done.append(u)
        actions.append(u)
        features.append(z)
        pig.append(betp())
        ent.append(unc())
        reached = pig[-1].max() >= threshold
    pig_arr = np.array(pig)
    return RecognitionRun(np.array(actions, dtype=np.int64), np.array(features, dtype=np.int64), pig_arr,
                          np.array(ent), np.array(gains) if gains else np.zeros((0, A)),
                          int(np.argmax(pig_arr[-1])), bool(reached), beliefs)


def _features(features, A: int) -> np.ndarray:
    f = np.asarray(features)
    if f.ndim != 2 or f.shape[1] != A:
        raise EBFError(f"features must have shape (items, {A} actions), got {f.shape}")
    return f.astype(np.int64)


def recognition_curves(pl, features, *, strategy: str = "random", rng: np.random.Generator | None = None,
                       max_actions: int | None = None, chunk: int = 16) -> dict:
    """BetP and H_BetP after 0..T actions for many test items, without early stopping (Fig. 5.13).

    Closed-form inference (vacuous prior). ``strategy="information_gain"`` chooses each item's
    actions greedily (Eq. 5.6–5.8), vectorised over ``chunk`` items at a time; ``"random"`` uses a
    random order per item (``rng``). Tied decisions (t = 0) are broken at random if ``rng`` is given,
    else by the first class.

    Returns
    -------
    dict with "pignistic" (N, T+1, |Θ|), "entropy" (N, T+1), "decision" (N, T+1), "actions" (N, T).
    """
    logP, f, C, A, N, T = _batch_setup(pl, features, max_actions)
    if strategy == "random":
        check_rng(rng)
        actions = np.argsort(rng.random((N, A)), axis=1)[:, :T]
        z = np.take_along_axis(f, actions, axis=1)
        steps = logP[:, actions, z]  # (C, N, T)
        logl = np.concatenate((np.zeros((N, 1, C)), np.cumsum(np.moveaxis(steps, 0, -1), axis=1)), axis=1)
    elif strategy == "information_gain":
        actions = np.zeros((N, T), dtype=np.int64)
        logl = np.zeros((N, T + 1, C))
        for lo in range(0, N, chunk):
            sl = slice(lo, min(N, lo + chunk))
            state = np.zeros((sl.stop - sl.start, C))
            done = np.zeros((state.shape[0], A), dtype=bool)
            rows = np.arange(state.shape[0])
            for t in range(T):
                g = gbt_expected_gain(state, log_pl=logP)
                g[done] = -np.inf
                u = np.argmax(g, axis=1)
                done[rows, u] = True
                zz = f[sl][rows, u]
                state = state + logP[:, u, zz].T
                actions[sl, t] = u
                logl[sl, t + 1] = state
    else:
        raise EBFError(f"strategy must be 'information_gain' or 'random', got {strategy!r}")
    if not np.isfinite(gbt_log_normalizer(logl)).all():
        raise EBFError("some test item observed a feature impossible under every class (total conflict); "
                       "use a construction that never gives plausibility 0 (e.g. IDM or Laplace)")
    pig = gbt_pignistic(logl)
    ent = gbt_pignistic_entropy(logl)
    dec = gbt_decision(logl, rng if isinstance(rng, np.random.Generator) else None)  # ties: random with rng, else first
    return {"pignistic": pig, "entropy": ent, "decision": dec, "actions": actions}


def _batch_setup(pl, features, max_actions):
    """Log-likelihoods, features and sizes (C, A, N, T) shared by the batched evaluations."""
    P = np.asarray(pl, dtype=float)
    C, A, _ = P.shape
    f = _features(features, A)
    T = A if max_actions is None else min(int(max_actions), A)
    return log_likelihoods(P), f, C, A, f.shape[0], T


def classify(pl, features, *, strategy: str = "random", threshold: float = 0.99, rng: np.random.Generator,
             max_actions: int | None = None, chunk: int = 16) -> tuple[np.ndarray, np.ndarray]:
    """Decisions for many test items with the stopping rule of Sect. 5.5.4 (max BetP ≥ ``threshold``).

    Returns (decision (N,), number of actions used (N,)). Ties of the final belief (e.g. a model
    that is vacuous everywhere) are broken at random with ``rng``. ML models can make every class
    impossible (total conflict); such items are decided at random among all classes and counted
    as such (the thesis' ML classifier is at chance there too).
    """
    logP, f, C, A, N, T = _batch_setup(pl, features, max_actions)
    if strategy == "random":
        actions = np.argsort(rng.random((N, A)), axis=1)[:, :T]
        z = np.take_along_axis(f, actions, axis=1)
        logl = np.concatenate((np.zeros((N, 1, C)), np.cumsum(np.moveaxis(logP[:, actions, z], 0, -1), axis=1)), axis=1)
        final = _stop(logl, threshold)
        used = final
        last = logl[np.arange(N), final]
    elif strategy == "information_gain":
        used = np.zeros(N, dtype=np.int64)
        last = np.zeros((N, C))
        for lo in range(0, N, chunk):
            sl = np.arange(lo, min(N, lo + chunk))
            state = np.zeros((sl.size, C))
            done = np.zeros((sl.size, A), dtype=bool)
            active = np.ones(sl.size, dtype=bool)
            active &= ~_reached(state, threshold)
            for t in range(T):
                if not active.any():
                    break
                ia = np.flatnonzero(active)
                g = gbt_expected_gain(state[ia], log_pl=logP)
                g[done[ia]] = -np.inf
                u = np.argmax(g, axis=1)
                done[ia, u] = True
                state[ia] += logP[:, u, f[sl[ia], u]].T
                used[sl[ia]] += 1
                # a conflicting item (every class impossible, possible with ML) has nothing left to learn
                active[ia] = ~_reached(state[ia], threshold) & np.isfinite(gbt_log_normalizer(state[ia]))
            last[sl] = state
    else:
        raise EBFError(f"strategy must be 'information_gain' or 'random', got {strategy!r}")
    return gbt_decision(last, rng), used


def _reached(logl: np.ndarray, threshold: float) -> np.ndarray:
    logN = gbt_log_normalizer(logl)
    ok = np.isfinite(logN)
    out = np.zeros(logl.shape[:-1], dtype=bool)
    if ok.any():
        out[ok] = gbt_pignistic(logl[ok]).max(axis=-1) >= threshold
    return out


def _stop(logl: np.ndarray, threshold: float) -> np.ndarray:
    """First step t (0..T) at which max BetP ≥ threshold, or T; conflicting items stop where the conflict arises."""
    N, T1, C = logl.shape
    logN = gbt_log_normalizer(logl)
    ok = np.isfinite(logN)
    hit = np.zeros((N, T1), dtype=bool)
    if ok.any():
        hit[ok] = gbt_pignistic(logl[ok]).max(axis=-1) >= threshold
    hit |= ~ok
    hit[:, -1] = True
    return np.argmax(hit, axis=1)


def nearest_neighbour(train_x, train_y, test_x) -> np.ndarray:
    """1-nearest-neighbour labels by Euclidean distance (the "NN" baseline of Fig. 5.12)."""
    a, b = np.asarray(train_x, dtype=float), np.asarray(test_x, dtype=float)
    if a.ndim != 2 or b.ndim != 2 or a.shape[1] != b.shape[1]:
        raise EBFError("train_x and test_x must be 2-d with the same number of columns")
    d2 = (b * b).sum(1)[:, None] - 2 * b @ a.T + (a * a).sum(1)[None, :]
    return np.asarray(train_y)[np.argmin(d2, axis=1)]


# --------------------------------------------------------------------------------------------
# cross-validated evaluation (Sect. 5.5.5)
# --------------------------------------------------------------------------------------------

def stratified_folds(labels, k: int, rng: np.random.Generator) -> np.ndarray:
    """Fold number (0..k−1) of every item, each class spread evenly over the folds (k-fold CV)."""
    labels = np.asarray(labels)
    folds = np.empty(labels.size, dtype=np.int64)
    for c in np.unique(labels):
        idx = np.flatnonzero(labels == c)
        folds[rng.permutation(idx)] = np.arange(idx.size) % k
    return folds


def evaluate(data, method: str, sample_count: int, folds, rng: np.random.Generator, *, alpha: float = 0.5,
             motor: bool = True, strategy: str = "random", threshold: float = 0.99, on: str = "test",
             max_actions: int | None = None, items=None) -> np.ndarray:
    """Cross-validated correctness of every item (Sect. 5.5.5, Fig. 5.11–5.12).

    For every fold f: histograms from ``sample_count`` random samples per class of the other folds'
    images (:func:`sensorimotor_histograms`), the model (:func:`sensorimotor_model` with ``method``,
    ``alpha``, ``motor``), then recognition of the fold's images (``on="test"``) or of as many
    training images (``on="train"``, the "training" row) with ``strategy`` and the stopping
    ``threshold``.

    ``data`` is a mapping with ``labels``, ``grid_features``, ``grid_actions``, ``action_features``
    (e.g. from :func:`data_generators.sensorimotor.generate`). ``items`` (indices) restricts the test
    items (e.g. a subset for the costly information-gain strategy); folds without such items are skipped.

    Returns
    -------
    correct : bool array (N,); for ``on="train"`` or with ``items``, a tuple (correct, evaluated) of
    bool arrays (``evaluated`` marks the items that were classified).
    """
    labels = np.asarray(data["labels"])
    feats = np.asarray(data["action_features"])
    C = int(labels.max()) + 1
    A = feats.shape[1]
    Z = int(np.asarray(data["grid_features"]).max()) + 1
    Z = max(Z, int(feats.max()) + 1)
    if "codebook" in data:
        Z = np.asarray(data["codebook"]).shape[0]
    folds = np.asarray(folds)
    correct = np.zeros(labels.size, dtype=bool)
    evaluated = np.zeros(labels.size, dtype=bool)
    chosen = np.ones(labels.size, dtype=bool)
    if items is not None:
        chosen[:] = False
        chosen[np.asarray(items)] = True
    for f in np.unique(folds):
        train = np.flatnonzero(folds != f)
        test = np.flatnonzero((folds == f) & chosen)
        if test.size == 0:
            continue
        if on == "train":
            test = rng.choice(train, size=min(test.size, train.size), replace=False)
        elif on != "test":
            raise EBFError(f"on must be 'test' or 'train', got {on!r}")
        counts = sensorimotor_histograms(labels, data["grid_features"], data["grid_actions"], sample_count, rng,
                                         n_classes=C, n_actions=A, n_features=Z, images=train)
        pl = sensorimotor_model(counts, method, alpha=alpha, motor=motor)
        dec, _ = classify(pl, feats[test], strategy=strategy, threshold=threshold, rng=rng, max_actions=max_actions)
        correct[test] = dec == labels[test]
        evaluated[test] = True
    return (correct, evaluated) if (on == "train" or items is not None) else correct
