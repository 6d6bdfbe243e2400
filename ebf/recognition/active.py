"""Active evidential recognition: the sensorimotor model and the recognition loop (thesis Sect. 5.3, 5.5).

The architecture of Fig. 5.1 repeats: choose the action of largest expected information gain
(Eq. 5.6–5.8, :mod:`ebf.recognition.information_gain`), observe its feature, update the class belief
(Eq. 5.2–5.4, :mod:`ebf.recognition.inference`), until the largest pignistic probability reaches a
threshold (0.99 in Sect. 5.5.4) or every action has been performed.

* :class:`RecognitionData` — the typed record of a recognition data set (what
  :func:`data_generators.sensorimotor.generate` produces and :func:`evaluate` reads).
* :func:`sensorimotor_model` — pl[x, u](z) from class × action × feature histograms with a
  construction of Sect. 5.4 (ML, Laplace, IDM, BelMax*, MCD*) applied to every (x, u) row;
  ``motor=False`` pools the actions (the "no motor" row of Fig. 5.12).
* :func:`sensorimotor_histograms` — the histograms of Sect. 5.5.3 from randomly drawn training
  samples (image, position) -> (action prototype, feature prototype).
* :func:`recognize` — one run (Fig. 5.10) with one of the :data:`STRATEGIES` — information gain,
  a random order, or a fixed (user-given) order — and three inference back ends: ``"closed_form"``
  (vacuous prior, exact, any |Θ|), ``"exact"`` (any prior, small frames) and ``"sampled"``
  (Fig. 5.3 inference with K samples and the Monte-Carlo gain of Fig. 5.4).
* :func:`recognition_curves` / :func:`classify` — many test items at once, vectorised over items
  (Fig. 5.11–5.13); :func:`nearest_neighbour` — the NN baseline of Fig. 5.12.
* :func:`evaluate` — cross-validated correctness (Sect. 5.5.5), a module-level function that
  :func:`ebf.run_repetitions` can spread over processes; :func:`ebf.paired_difference` — the mean
  difference of two methods' correctness on the same items and its paired standard error.

Throughout, the model is an array ``pl`` of shape (|Θ|, |Θ_u|, |Θ_z|) and a test item is the
feature index observed at each action, an int array of shape (|Θ_u|,) (the descriptor at the
action's prototype position: at test time a feature is computed only at the centre of each action
cluster, Sect. 5.5.3).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import EBFError, ShapeError, SubsetError, TotalConflictError
from ..frame import Frame
from ..mass import MassFunction
from ..uncertainty import pignistic_entropy
from ..validation import as_finite_array, check_count, check_index, check_option, check_real, check_rng
from .inference import (gbt_decision, gbt_log_normalizer, gbt_pignistic, gbt_pignistic_entropy, log_likelihoods,
                        update_exact, update_sampled)
from .information_gain import choose_action, expected_gain, expected_gain_sampled, gbt_expected_gain
from .learning import singleton_plausibilities

__all__ = [
    "METHODS", "STRATEGIES", "RecognitionData", "sensorimotor_model", "sensorimotor_histograms", "RecognitionRun",
    "recognize", "recognition_curves", "classify", "nearest_neighbour", "stratified_folds", "evaluate",
    "evaluate_curves",
]

#: the constructions of Sect. 5.4 usable on large feature frames (|Θ_z| = 100), by their names in
#: :func:`ebf.recognition.singleton_plausibilities`
METHODS = ("ml", "laplace", "idm", "belmax_ordered", "mcd_approx")

#: the action-selection strategies: greedy expected information gain (Eq. 5.6–5.8), a random order
#: per item, and a fixed order given by the user (the same for every item; default 0, 1, 2, ...)
STRATEGIES = ("information_gain", "random", "fixed")


def _int_array(a: Any, name: str, ndim: int) -> np.ndarray:
    try:
        arr = np.asarray(a)
    except (TypeError, ValueError) as err:  # ragged nesting
        raise ShapeError(f"{name} must be a rectangular integer array: {err}") from None
    if arr.dtype == bool or arr.dtype.kind not in "iu":
        raise ShapeError(f"{name} must be an integer array, got dtype {arr.dtype}")
    if arr.ndim != ndim:
        raise ShapeError(f"{name} must be a {ndim}-d array, got shape {arr.shape}")
    return arr.astype(np.int64)


@dataclass(frozen=True, eq=False)
class RecognitionData:
    """A sensorimotor recognition data set (Sect. 5.5.1–5.5.3), as it crosses from a generator into ebf.

    Produced by :func:`data_generators.sensorimotor.generate`; read by :func:`evaluate` and the
    chapter. The arrays are validated on construction (shapes agree, indices in range) and the sizes
    of the frames are stated once, here: |Θ| = ``n_classes``, |Θ_u| = ``n_actions``, |Θ_z| = ``n_features``.

    Parameters
    ----------
    labels : int array (N,)
        Class of every image, in 0..``n_classes`` − 1.
    grid_features : int array (N, P)
        Sensory prototype (feature z) of every image at every one of the P candidate patch positions.
    grid_actions : int array (P,)
        Action prototype (nearest action position) of every candidate position.
    action_features : int array (N, A)
        Feature of every image at the position of every action prototype (what a test run observes).
    n_features : int
        |Θ_z|, the number of sensory prototypes (the codebook size; a feature index is below it).
    class_names : sequence of str, optional
        Names of the classes (default "0", "1", ...); their number is |Θ| if given.
    grid_positions : int array (P, 2), optional
        (row, col) of every candidate position.
    action_positions : int array (A, 2), optional
        (row, col) of every action prototype.
    action_descriptors : float array (N, A, D), optional
        The (whitened) descriptors at the action positions (the nearest-neighbour baseline).
    codebook : float array (n_features, D), optional
        The sensory prototypes.
    patch : int
        Side of a square patch in pixels (32 by default).
    seed : int or None
        The generator's seed.
    images : uint8 array (N, H, W), optional
        The images themselves.

    Raises
    ------
    ShapeError
        Arrays of the wrong shape or dtype, or inconsistent sizes.
    SubsetError
        A label, action or feature index out of range.
    """

    labels: np.ndarray
    grid_features: np.ndarray
    grid_actions: np.ndarray
    action_features: np.ndarray
    n_features: int
    class_names: tuple[str, ...] = ()
    grid_positions: np.ndarray | None = None
    action_positions: np.ndarray | None = None
    action_descriptors: np.ndarray | None = None
    codebook: np.ndarray | None = None
    patch: int = 32
    seed: int | None = None
    images: np.ndarray | None = None

    def __post_init__(self) -> None:
        set_ = lambda k, v: object.__setattr__(self, k, v)  # noqa: E731  (frozen: validated copies)
        labels = _int_array(self.labels, "labels", 1)
        gf = _int_array(self.grid_features, "grid_features", 2)
        ga = _int_array(self.grid_actions, "grid_actions", 1)
        af = _int_array(self.action_features, "action_features", 2)
        Z = check_count(self.n_features, "n_features", 1)
        N = labels.size
        if N == 0:
            raise ShapeError("a recognition data set needs at least one image (labels is empty)")
        if gf.shape[0] != N or af.shape[0] != N:
            raise ShapeError(f"grid_features {gf.shape} and action_features {af.shape} need one row per image ({N})")
        if ga.shape != (gf.shape[1],):
            raise ShapeError(f"grid_actions must have one entry per candidate position ({gf.shape[1]}), got {ga.shape}")
        A = af.shape[1]
        if A == 0:
            raise ShapeError("action_features must have at least one action (column)")
        names = tuple(str(c) for c in self.class_names)
        C = len(names) if names else int(labels.max()) + 1
        check_index(labels, C, "labels")
        check_index(ga, A, "grid_actions")
        check_index(gf, Z, "grid_features")
        check_index(af, Z, "action_features")
        if not names:
            names = tuple(str(c) for c in range(C))
        for k, v in (("labels", labels), ("grid_features", gf), ("grid_actions", ga), ("action_features", af),
                     ("n_features", Z), ("class_names", names), ("patch", check_count(self.patch, "patch", 1))):
            set_(k, v)
        for k, shape in (("grid_positions", (gf.shape[1], 2)), ("action_positions", (A, 2)),
                         ("action_descriptors", (N, A, None)), ("codebook", (Z, None))):
            v = getattr(self, k)
            if v is not None:
                set_(k, as_finite_array(v, k, shape=shape, dtype=np.asarray(v).dtype if np.asarray(v).dtype.kind in "iuf" else float))
        if self.images is not None:
            im = np.asarray(self.images)
            if im.ndim != 3 or im.shape[0] != N:
                raise ShapeError(f"images must have shape ({N}, H, W), got {im.shape}")
            set_("images", im)
        if self.seed is not None:
            set_("seed", check_count(self.seed, "seed"))

    @property
    def n_classes(self) -> int:
        """The number of classes, ``|Θ|``."""
        return len(self.class_names)

    @property
    def n_actions(self) -> int:
        """The number of actions (action prototypes), ``|Θ_u|``."""
        return int(self.action_features.shape[1])

    @property
    def n_images(self) -> int:
        """N, the number of images."""
        return int(self.labels.size)

    def without_images(self) -> "RecognitionData":
        """The same record without the images (cheap to send to worker processes).

        Returns
        -------
        RecognitionData
        """
        from dataclasses import replace
        return replace(self, images=None)


def sensorimotor_model(counts: np.ndarray, method: str = "idm", *, alpha: float = 0.5, s: float = 1,
                       quantile: str = "goodman", motor: bool = True) -> np.ndarray:
    """The sensorimotor likelihoods pl[x, u](z) (Eq. 5.4) from histograms ``counts[x, u, z]`` (Sect. 5.5.3).

    Parameters
    ----------
    counts : array (|Θ|, |Θ_u|, |Θ_z|)
        Non-negative finite counts of (class, action, feature) training samples.
    method : str
        One of :data:`METHODS` (Sect. 5.4); ML rows without samples are uniform.
    alpha : float
        Confidence parameter of BelMax* and MCD* (Eq. 5.27–5.29).
    s : float
        Smoothing parameter of Laplace and the IDM (Eq. 5.20–5.24).
    quantile : {"goodman", "thesis"}
        The χ² quantile of Goodman's intervals (see :mod:`ebf.recognition.learning`).
    motor : bool
        ``False`` ignores the action: the histograms are summed over u and the same pl[x](z) is
        used for every action.

    Returns
    -------
    numpy.ndarray
        pl[x, u](z), of the shape of ``counts``, values in [0, 1].

    Raises
    ------
    ShapeError
        ``counts`` not 3-d, or with NaN/inf.
    OptionError
        An unknown ``method``.
    """
    c = as_finite_array(counts, "counts", ndim=3)
    check_option(method, METHODS, "method")
    if not motor:
        pooled = singleton_plausibilities(method, c.sum(axis=1), alpha=alpha, s=s, quantile=quantile, empty="uniform")
        return np.broadcast_to(pooled[:, None, :], c.shape).copy()
    return singleton_plausibilities(method, c, alpha=alpha, s=s, quantile=quantile, empty="uniform")


def sensorimotor_histograms(labels: np.ndarray, position_features: np.ndarray, position_actions: np.ndarray,
                            sample_count: int, rng: np.random.Generator, *, n_classes: int, n_actions: int,
                            n_features: int, images: np.ndarray | None = None) -> np.ndarray:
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
        The source of randomness.
    n_classes, n_actions, n_features : int
        |Θ|, |Θ_u|, |Θ_z|.
    images : int array, optional
        Restrict to these images (the training fold).

    Returns
    -------
    numpy.ndarray
        int64 counts of shape (n_classes, n_actions, n_features); each class's sum is ``sample_count``.

    Raises
    ------
    ShapeError, SubsetError
        Inconsistent shapes, or labels/actions/features/images out of range.
    EBFError
        A class without training images, or a negative ``sample_count``.
    """
    check_rng(rng)
    C = check_count(n_classes, "n_classes", 1)
    A = check_count(n_actions, "n_actions", 1)
    Z = check_count(n_features, "n_features", 1)
    sample_count = check_count(sample_count, "sample_count")
    labels = _int_array(labels, "labels", 1)
    feats = _int_array(position_features, "position_features", 2)
    acts = _int_array(position_actions, "position_actions", 1)
    if feats.shape != (labels.size, acts.size):
        raise ShapeError(f"position_features must have shape (images, positions) = ({labels.size}, {acts.size}), got {feats.shape}")
    check_index(labels, C, "labels")
    check_index(acts, A, "position_actions")
    check_index(feats, Z, "position_features")
    idx = np.arange(labels.size) if images is None else check_index(np.atleast_1d(np.asarray(images)), labels.size, "images")
    counts = np.zeros((C, A, Z), dtype=np.int64)
    if sample_count == 0:
        return counts
    if acts.size == 0:
        raise ShapeError("there are no candidate positions (position_actions is empty)")
    for x in range(C):
        pool = idx[labels[idx] == x]
        if pool.size == 0:
            raise EBFError(f"class {x} has no training image; every class needs one")
        img = pool[rng.integers(0, pool.size, sample_count)]
        pos = rng.integers(0, acts.size, sample_count)
        flat = acts[pos] * Z + feats[img, pos]
        counts[x] = np.bincount(flat, minlength=A * Z).reshape(A, Z)
    return counts


@dataclass
class RecognitionRun:
    """The record of one recognition run (what Fig. 5.10 draws).

    Parameters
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
        Whether the run stopped because max BetP reached the threshold.
    beliefs : list of MassFunction
        The belief after every step (only with ``keep_beliefs=True`` and the "exact"/"sampled" back ends).
    """

    actions: np.ndarray
    features: np.ndarray
    pignistic: np.ndarray
    entropy: np.ndarray
    gains: np.ndarray
    decision: int
    reached_threshold: bool
    beliefs: list = field(default_factory=list)


def _observer(observe: Any, n_actions: int, n_features: int) -> Callable[[int], int]:
    if callable(observe):
        def ask(u: int) -> int:
            z = observe(u)
            if isinstance(z, (bool, np.bool_)) or not isinstance(z, (int, np.integer)):
                raise ShapeError(f"observe({u}) must return a feature index (int), got {z!r}")
            return int(check_index(z, n_features, f"the feature observed after action {u}"))
        return ask
    f = np.asarray(observe)
    if f.shape != (n_actions,) or f.dtype == bool or f.dtype.kind not in "iu":
        raise ShapeError(f"observe must be a callable u -> z or the integer feature at each of the {n_actions} actions, "
                         f"got {f.dtype} of shape {f.shape}")
    check_index(f, n_features, "observe")
    return lambda u: int(f[u])


def _fixed_order(order: Any, A: int) -> np.ndarray:
    """A user-given order of distinct actions (default 0..A−1)."""
    if order is None:
        return np.arange(A, dtype=np.int64)
    o = np.asarray(order)
    if o.ndim != 1 or o.size == 0:
        raise ShapeError(f"order must be a non-empty 1-d sequence of action indices, got shape {o.shape}")
    o = check_index(o, A, "order")
    if np.unique(o).size != o.size:
        raise SubsetError("order must not repeat an action (an action is performed at most once, Sect. 5.5.4)")
    return o


def _model(pl: Any) -> np.ndarray:
    P = as_finite_array(pl, "pl", ndim=3)
    if 0 in P.shape:
        raise ShapeError(f"pl must have at least one class, action and feature, got shape {P.shape}")
    return P


def _max_actions(max_actions: Any, A: int) -> int:
    return A if max_actions is None else min(check_count(max_actions, "max_actions"), A)


_CONFLICT = ("is impossible under every class (total conflict); use a construction that never gives "
             "plausibility 0 (e.g. IDM or Laplace)")


def recognize(pl: np.ndarray, observe: Callable[[int], int] | Sequence[int] | np.ndarray, *,
              strategy: str = "information_gain", threshold: float = 0.99, max_actions: int | None = None,
              rng: np.random.Generator | None = None, order: Sequence[int] | None = None,
              inference: str = "closed_form", prior: MassFunction | None = None, samples: int = 10_000,
              ig_samples: int = 1000, record_gains: bool = True, keep_beliefs: bool = False) -> RecognitionRun:
    """One run of the active recognition loop of Fig. 5.1 (Sect. 5.3, 5.5.4).

    Parameters
    ----------
    pl : array (|Θ|, |Θ_u|, |Θ_z|)
        The sensorimotor model pl[x, u](z).
    observe : callable or int array (|Θ_u|,)
        The environment: the feature seen after performing action u.
    strategy : {"information_gain", "random", "fixed"}
        Greedy expected information gain without repeated actions (Eq. 5.6–5.8), a random order
        (``rng``), or the fixed order ``order``.
    threshold : float
        Stop once max_x BetP(x) ≥ threshold (0.99 in the thesis); more than 1 never stops early.
    max_actions : int, optional
        At most this many actions (default: all; with ``strategy="fixed"`` at most ``len(order)``).
    rng : numpy.random.Generator
        Needed for ``strategy="random"`` and ``inference="sampled"``.
    order : sequence of int, optional
        The action order of ``strategy="fixed"`` (distinct action indices; default 0, 1, ..., |Θ_u| − 1).
    inference : {"closed_form", "exact", "sampled"}
        "closed_form": vacuous prior, the belief is GBT(L) and everything is exact and cheap
        (:mod:`ebf.recognition.inference`). "exact": any ``prior`` on a small frame (Eq. 5.2 by
        ``ebf.gbt_posterior``, gains by :func:`ebf.recognition.expected_gain`). "sampled":
        Fig. 5.3 with ``samples`` samples and the Monte-Carlo gain of Fig. 5.4 with ``ig_samples``.
    prior : MassFunction, optional
        m[e₀] on the class frame for "exact" and "sampled" (default vacuous).
    samples, ig_samples : int
        K of the sampled inference (Fig. 5.3) and of the sampled gain (Fig. 5.4).
    record_gains : bool
        Record the gains of all actions before each step (for Fig. 5.10; with the random and fixed
        strategies they are computed too, which costs time).
    keep_beliefs : bool
        Keep the MassFunction after each step ("exact"/"sampled" only).

    Returns
    -------
    RecognitionRun
        Actions, features, BetP and H_BetP after every step, the gains, the decision.

    Raises
    ------
    OptionError
        An unknown ``strategy`` or ``inference``.
    TotalConflictError
        An observed feature impossible under every class (same class for every back end).
    ShapeError, SubsetError, LikelihoodError, RandomStateError
        Malformed model, observations, order or generator.
    """
    P = _model(pl)
    C, A, Z = P.shape
    check_option(strategy, STRATEGIES, "strategy")
    check_option(inference, ("closed_form", "exact", "sampled"), "inference")
    threshold = check_real(threshold, "threshold")
    logP = log_likelihoods(P)
    obs = _observer(observe, A, Z)
    T = _max_actions(max_actions, A)
    if strategy == "random" or inference == "sampled":
        check_rng(rng)
    if strategy == "random":
        order_ = rng.permutation(A)
    elif strategy == "fixed":
        order_ = _fixed_order(order, A)
        T = min(T, order_.size)
    else:
        order_ = None
    if inference == "sampled":
        samples = check_count(samples, "samples", 1)
        ig_samples = check_count(ig_samples, "ig_samples", 1)

    if inference == "closed_form":
        if prior is not None and not prior.is_vacuous:
            raise EBFError("the closed form needs a vacuous prior; use inference='exact' or 'sampled' for m[e0]")
        state = np.zeros(C)
        betp = lambda: gbt_pignistic(state)  # noqa: E731
        unc = lambda: float(gbt_pignistic_entropy(state))  # noqa: E731
        gains_of = lambda: gbt_expected_gain(state, log_pl=logP)  # noqa: E731
    else:
        from ..decision import pignistic_vector
        if prior is not None and not isinstance(prior, MassFunction):
            raise EBFError(f"prior must be a MassFunction on the class frame, got {type(prior).__name__}")
        frame = prior.frame if prior is not None else Frame(range(C))
        if frame.n != C:
            raise ShapeError(f"the prior is on {frame.n} classes, the model on {C}")
        state = prior.to_float() if prior is not None else MassFunction.vacuous(frame, exact=False)
        betp = lambda: pignistic_vector(state).astype(float)  # noqa: E731
        unc = lambda: float(pignistic_entropy(state))  # noqa: E731
        if inference == "exact":
            gains_of = lambda: np.array([expected_gain(state, P[:, u, :]) for u in range(A)])  # noqa: E731
        else:
            gains_of = lambda: np.array([expected_gain_sampled(state, P[:, u, :], ig_samples, rng)  # noqa: E731
                                         for u in range(A)])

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
        u = choose_action(g, done) if strategy == "information_gain" else int(order_[t])
        z = obs(u)
        if inference == "closed_form":
            state = state + logP[:, u, z]
            if not np.isfinite(gbt_log_normalizer(state)):
                raise TotalConflictError(f"feature {z} after action {u} {_CONFLICT}")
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


def _batch_setup(pl: Any, features: Any, max_actions: Any) -> tuple[np.ndarray, np.ndarray, int, int, int, int]:
    """Log-likelihoods, features and sizes (C, A, N, T) shared by the batched evaluations."""
    P = _model(pl)
    C, A, Z = P.shape
    f = _int_array(features, "features", 2)
    if f.shape[1] != A:
        raise ShapeError(f"features must have shape (items, {A} actions), got {f.shape}")
    check_index(f, Z, "features")
    return log_likelihoods(P), f, C, A, f.shape[0], _max_actions(max_actions, A)


def _orders(strategy: str, rng: Any, order: Any, N: int, A: int, T: int) -> np.ndarray:
    """The (N, T) actions of the non-adaptive strategies: a random order per item, or the fixed order."""
    if strategy == "random":
        check_rng(rng)
        return np.argsort(rng.random((N, A)), axis=1)[:, :T]
    o = _fixed_order(order, A)[:T]
    return np.broadcast_to(o, (N, o.size)).copy()


def _cumulative(logP: np.ndarray, f: np.ndarray, actions: np.ndarray) -> np.ndarray:
    """Σ_{i ≤ t} log pl[x, u_i](z_i) for t = 0..T of every item: shape (N, T + 1, C)."""
    N, C = f.shape[0], logP.shape[0]
    z = np.take_along_axis(f, actions, axis=1)
    steps = logP[:, actions, z]  # (C, N, T)
    return np.concatenate((np.zeros((N, 1, C)), np.cumsum(np.moveaxis(steps, 0, -1), axis=1)), axis=1)


def recognition_curves(pl: np.ndarray, features: np.ndarray, *, strategy: str = "random",
                       rng: np.random.Generator | None = None, max_actions: int | None = None,
                       order: Sequence[int] | None = None, chunk: int = 16) -> dict[str, np.ndarray]:
    """BetP and H_BetP after 0..T actions for many test items, without early stopping (Fig. 5.13).

    Closed-form inference (vacuous prior, Eq. 5.2–5.4 as a GBT of the product likelihood).

    Parameters
    ----------
    pl : array (|Θ|, |Θ_u|, |Θ_z|)
        The sensorimotor model.
    features : int array (N, |Θ_u|)
        The feature every item shows at every action.
    strategy : {"random", "information_gain", "fixed"}
        ``"information_gain"`` chooses each item's actions greedily (Eq. 5.6–5.8), vectorised over
        ``chunk`` items at a time; ``"random"`` a random order per item (``rng``); ``"fixed"``
        the same ``order`` for every item.
    rng : numpy.random.Generator, optional
        For the random order; if given, also breaks tied decisions (t = 0) at random (else the
        first class wins ties).
    max_actions : int, optional
        T, the number of actions (default all, at most ``len(order)`` for "fixed").
    order : sequence of int, optional
        The order of ``strategy="fixed"`` (default 0..|Θ_u| − 1).
    chunk : int
        Items per vectorised batch of the information-gain strategy.

    Returns
    -------
    dict
        "pignistic" (N, T+1, |Θ|), "entropy" (N, T+1) in bits, "decision" (N, T+1), "actions" (N, T).

    Raises
    ------
    OptionError
        An unknown ``strategy``.
    TotalConflictError
        Some item observed a feature impossible under every class.
    """
    logP, f, C, A, N, T = _batch_setup(pl, features, max_actions)
    check_option(strategy, STRATEGIES, "strategy")
    chunk = check_count(chunk, "chunk", 1)
    if strategy != "information_gain":
        actions = _orders(strategy, rng, order, N, A, T)
        logl = _cumulative(logP, f, actions)
    else:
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
                state = state + logP[:, u, f[sl][rows, u]].T
                actions[sl, t] = u
                logl[sl, t + 1] = state
    if not np.isfinite(gbt_log_normalizer(logl)).all():
        raise TotalConflictError(f"a feature some test item observed {_CONFLICT}")
    pig = gbt_pignistic(logl)
    ent = gbt_pignistic_entropy(logl)
    dec = gbt_decision(logl, rng if isinstance(rng, np.random.Generator) else None)
    return {"pignistic": pig, "entropy": ent, "decision": dec, "actions": actions}


def classify(pl: np.ndarray, features: np.ndarray, *, strategy: str = "random", threshold: float = 0.99,
             rng: np.random.Generator, max_actions: int | None = None, order: Sequence[int] | None = None,
             chunk: int = 16) -> tuple[np.ndarray, np.ndarray]:
    """Decisions for many test items with the stopping rule of Sect. 5.5.4 (max BetP ≥ ``threshold``).

    Parameters
    ----------
    pl : array (|Θ|, |Θ_u|, |Θ_z|)
        The sensorimotor model.
    features : int array (N, |Θ_u|)
        The feature every item shows at every action.
    strategy : {"random", "information_gain", "fixed"}
        As in :func:`recognition_curves`.
    threshold : float
        Stop an item once its max BetP reaches it.
    rng : numpy.random.Generator
        For the random order and to break ties of the final belief (e.g. a vacuous model).
    max_actions : int, optional
        At most this many actions per item.
    order : sequence of int, optional
        The order of ``strategy="fixed"``.
    chunk : int
        Items per vectorised batch of the information-gain strategy.

    Returns
    -------
    (decision, used) : int arrays (N,)
        The pignistic decision and the number of actions used. ML models can make every class
        impossible (total conflict); such items stop there and are decided at random among all
        classes (the thesis' ML classifier is at chance there too).

    Raises
    ------
    OptionError
        An unknown ``strategy``.
    RandomStateError
        ``rng`` is not a Generator.
    """
    logP, f, C, A, N, T = _batch_setup(pl, features, max_actions)
    check_option(strategy, STRATEGIES, "strategy")
    check_rng(rng)
    threshold = check_real(threshold, "threshold")
    chunk = check_count(chunk, "chunk", 1)
    if strategy != "information_gain":
        actions = _orders(strategy, rng, order, N, A, T)
        logl = _cumulative(logP, f, actions)
        used = _stop(logl, threshold)
        last = logl[np.arange(N), used]
    else:
        used = np.zeros(N, dtype=np.int64)
        last = np.zeros((N, C))
        for lo in range(0, N, chunk):
            sl = np.arange(lo, min(N, lo + chunk))
            state = np.zeros((sl.size, C))
            done = np.zeros((sl.size, A), dtype=bool)
            active = ~_reached(state, threshold)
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


def nearest_neighbour(train_x: np.ndarray, train_y: Sequence[Any] | np.ndarray, test_x: np.ndarray) -> np.ndarray:
    """1-nearest-neighbour labels by Euclidean distance (the "NN" baseline of Fig. 5.12).

    Parameters
    ----------
    train_x : array (M, D)
        Training descriptors.
    train_y : sequence (M,)
        Their labels.
    test_x : array (N, D)
        Test descriptors.

    Returns
    -------
    numpy.ndarray
        The label of the nearest training descriptor of every test descriptor, shape (N,).

    Raises
    ------
    ShapeError
        Non-finite arrays, mismatched widths, no training item, or a label per training item missing.
    """
    a = as_finite_array(train_x, "train_x", ndim=2)
    b = as_finite_array(test_x, "test_x", ndim=2)
    y = np.asarray(train_y)
    if a.shape[1] != b.shape[1] or a.shape[0] == 0 or y.shape != (a.shape[0],):
        raise ShapeError(f"train_x {a.shape}, train_y {y.shape} and test_x {b.shape} must be (M, D), (M,) and (N, D) "
                         "with M >= 1")
    # |b − a|² = |b|² − 2 b·a + |a|², in a common scale so that huge values do not overflow
    scale = max(float(np.abs(a).max(initial=0.0)), float(np.abs(b).max(initial=0.0)), 1e-300)
    a, b = a / scale, b / scale
    d2 = (b * b).sum(1)[:, None] - 2 * b @ a.T + (a * a).sum(1)[None, :]
    return y[np.argmin(d2, axis=1)]


# --------------------------------------------------------------------------------------------
# cross-validated evaluation (Sect. 5.5.5)
# --------------------------------------------------------------------------------------------

def stratified_folds(labels: Sequence[int] | np.ndarray, k: int, rng: np.random.Generator) -> np.ndarray:
    """Fold number (0..k−1) of every item, each class spread evenly over the folds (k-fold CV).

    Parameters
    ----------
    labels : int array (N,)
        Class of every item.
    k : int
        Number of folds (≥ 1).
    rng : numpy.random.Generator
        Shuffles the items of each class.

    Returns
    -------
    numpy.ndarray
        int64 fold of every item; within a class the fold sizes differ by at most one.
    """
    check_rng(rng)
    k = check_count(k, "k", 1)
    labels = _int_array(labels, "labels", 1)
    folds = np.empty(labels.size, dtype=np.int64)
    for c in np.unique(labels):
        idx = np.flatnonzero(labels == c)
        folds[rng.permutation(idx)] = np.arange(idx.size) % k
    return folds


def evaluate(data: RecognitionData, method: str, sample_count: int, folds: np.ndarray, rng: np.random.Generator, *,
             alpha: float = 0.5, motor: bool = True, strategy: str = "random", threshold: float = 0.99,
             on: str = "test", max_actions: int | None = None, order: Sequence[int] | None = None,
             items: np.ndarray | None = None) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
    """Cross-validated correctness of every item (Sect. 5.5.5, Fig. 5.11–5.12).

    For every fold f: histograms from ``sample_count`` random samples per class of the other folds'
    images (:func:`sensorimotor_histograms`), the model (:func:`sensorimotor_model` with ``method``,
    ``alpha``, ``motor``), then recognition of the fold's images (``on="test"``) or of as many
    training images (``on="train"``, the "training" row) with ``strategy`` and the stopping
    ``threshold``. A module-level function: :func:`ebf.run_repetitions` can spread calls over
    processes (pass ``data.without_images()`` to keep the pickles small).

    Parameters
    ----------
    data : RecognitionData
        The data set (e.g. from :func:`data_generators.sensorimotor.generate`).
    method : str
        One of :data:`METHODS`.
    sample_count : int
        Training samples per class (the x axis of Fig. 5.11).
    folds : int array (N,)
        Fold of every image (:func:`stratified_folds`).
    rng : numpy.random.Generator
        The run's randomness (its seed makes the run reproducible wherever it is executed).
    alpha, motor : float, bool
        As in :func:`sensorimotor_model`.
    strategy, threshold, max_actions, order
        As in :func:`classify`.
    on : {"test", "train"}
        Recognize the held-out fold, or as many training images.
    items : int array, optional
        Restrict the test items (e.g. a subset for the costly information-gain strategy); folds
        without such items are skipped.

    Returns
    -------
    numpy.ndarray or tuple
        ``correct``, a bool array (N,); for ``on="train"`` or with ``items``, a tuple
        (correct, evaluated) of bool arrays (``evaluated`` marks the items that were classified).

    Raises
    ------
    EBFError
        ``data`` not a :class:`RecognitionData`, folds of the wrong shape, an unknown option.
    """
    if not isinstance(data, RecognitionData):
        raise EBFError(f"data must be a RecognitionData (e.g. from data_generators.sensorimotor.generate), "
                       f"got {type(data).__name__}")
    check_rng(rng)
    check_option(on, ("test", "train"), "on")
    check_option(method, METHODS, "method")
    check_option(strategy, STRATEGIES, "strategy")
    labels, feats = data.labels, data.action_features
    N = labels.size
    folds = _int_array(folds, "folds", 1)
    if folds.shape != (N,):
        raise ShapeError(f"folds must give the fold of each of the {N} images, got shape {folds.shape}")
    correct = np.zeros(N, dtype=bool)
    evaluated = np.zeros(N, dtype=bool)
    chosen = np.ones(N, dtype=bool)
    if items is not None:
        chosen[:] = False
        chosen[check_index(np.atleast_1d(np.asarray(items)), N, "items")] = True
    for f in np.unique(folds):
        train = np.flatnonzero(folds != f)
        test = np.flatnonzero((folds == f) & chosen)
        if test.size == 0:
            continue
        if train.size == 0:
            raise EBFError("a single fold leaves no training images; use at least 2 folds")
        if on == "train":
            test = rng.choice(train, size=min(test.size, train.size), replace=False)
        counts = sensorimotor_histograms(labels, data.grid_features, data.grid_actions, sample_count, rng,
                                         n_classes=data.n_classes, n_actions=data.n_actions, n_features=data.n_features,
                                         images=train)
        pl = sensorimotor_model(counts, method, alpha=alpha, motor=motor)
        dec, _ = classify(pl, feats[test], strategy=strategy, threshold=threshold, rng=rng, max_actions=max_actions,
                          order=order)
        correct[test] = dec == labels[test]
        evaluated[test] = True
    return (correct, evaluated) if (on == "train" or items is not None) else correct


def evaluate_curves(data: RecognitionData, method: str, sample_count: int, folds: np.ndarray,
                    rng: np.random.Generator, *, strategy: str = "random", max_actions: int | None = None,
                    order: Sequence[int] | None = None, alpha: float = 0.5,
                    items: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """Cross-validated per-step curves of every image: H_BetP and correctness after 0..T actions (Fig. 5.13).

    For every fold: the model from ``sample_count`` samples per class of the other folds
    (:func:`sensorimotor_histograms`, :func:`sensorimotor_model`), then :func:`recognition_curves`
    of the fold's images with ``strategy`` and no stopping rule. Ties of the decision (t = 0) are
    broken at random. The models are drawn from a child stream of ``rng`` of their own, so that runs
    of different strategies with the same seed use the same models (their per-image differences are
    paired).

    Parameters
    ----------
    data : RecognitionData
        The data set.
    method : str
        One of :data:`METHODS`.
    sample_count : int
        Training samples per class.
    folds : int array (N,)
        Fold of every image.
    rng : numpy.random.Generator
        The run's randomness.
    strategy : {"random", "information_gain", "fixed"}
        The action selection.
    max_actions : int, optional
        T (default all actions).
    order : sequence of int, optional
        The order of ``strategy="fixed"``.
    alpha : float
        As in :func:`sensorimotor_model`.
    items : int array, optional
        Evaluate only these images (default all); the models are still trained on the other folds.

    Returns
    -------
    dict
        "items" (M,) — the evaluated images in increasing order (all N by default) — and, row by
        row for them, "entropy" (M, T+1) in bits, "correct" (M, T+1) bool, "actions" (M, T).

    Raises
    ------
    EBFError
        As :func:`evaluate`.
    """
    if not isinstance(data, RecognitionData):
        raise EBFError(f"data must be a RecognitionData, got {type(data).__name__}")
    check_rng(rng)
    check_option(method, METHODS, "method")
    check_option(strategy, STRATEGIES, "strategy")
    folds = _int_array(folds, "folds", 1)
    N = data.n_images
    if folds.shape != (N,):
        raise ShapeError(f"folds must give the fold of each of the {N} images, got shape {folds.shape}")
    if np.unique(folds).size < 2:
        raise EBFError("cross-validation needs at least 2 folds")
    T = _max_actions(max_actions, data.n_actions)
    if strategy == "fixed":
        T = min(T, _fixed_order(order, data.n_actions).size)
    chosen = np.ones(N, dtype=bool)
    if items is not None:
        chosen[:] = False
        chosen[check_index(np.atleast_1d(np.asarray(items)), N, "items")] = True
    out = {"entropy": np.zeros((N, T + 1)), "correct": np.zeros((N, T + 1), dtype=bool),
           "actions": np.zeros((N, T), dtype=np.int64)}
    # two streams: the models depend on the seed alone, not on what the strategy draws, so that
    # strategies run with the same seed are compared on the same models (paired comparisons)
    model_rng, run_rng = rng.spawn(2)
    for f in np.unique(folds):
        train, test = np.flatnonzero(folds != f), np.flatnonzero((folds == f) & chosen)
        if test.size == 0:
            continue
        counts = sensorimotor_histograms(data.labels, data.grid_features, data.grid_actions, sample_count, model_rng,
                                         n_classes=data.n_classes, n_actions=data.n_actions,
                                         n_features=data.n_features, images=train)
        pl = sensorimotor_model(counts, method, alpha=alpha)
        cur = recognition_curves(pl, data.action_features[test], strategy=strategy, rng=run_rng, max_actions=T,
                                 order=order)
        out["entropy"][test] = cur["entropy"]
        out["correct"][test] = cur["decision"] == data.labels[test, None]
        out["actions"][test] = cur["actions"]
    keep = np.flatnonzero(chosen)
    return {"items": keep, **{k: v[keep] for k, v in out.items()}}


