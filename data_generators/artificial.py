"""The artificial filtering problem of thesis Sect. 3.5 (Eq. 3.45–3.46), used for Fig. 3.8.

State space Θ = {0, …, n−1}, observation space Ω = Θ. With probability at least P_min the state
stays the same, and nothing is known about the rest:

    m[x_{t−1}]({x_{t−1}}) = P_min,   m[x_{t−1}](Θ) = 1 − P_min         (Eq. 3.45–3.46)

and the observation model has the same shape, m[x_t]({x_t}) = P_min, m[x_t](Ω) = 1 − P_min, so the
likelihood of an observation z is pl[x](z) = 1 if x = z and 1 − P_min otherwise. True states and
observations are drawn from the *pignistic* transformations of these models (Sect. 3.5):
P(x_t = x_{t−1}) = P_min + (1 − P_min)/n, every other state (1 − P_min)/n; likewise for z_t.

Besides the data this module has the small driver of the Fig. 3.8 experiment: :func:`filter_run`
is one repetition (module-level, so :func:`ebf.run_repetitions` can send it to a process pool) and
:func:`timed_filter_runs` aggregates repetitions. They only call :mod:`ebf` functions and measure them.
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass
from fractions import Fraction
from numbers import Rational

import numpy as np
import scipy.sparse as sp

import ebf
from ebf.validation import check_count, check_real

__all__ = ["P_MIN", "ArtificialRun", "frame", "transition_models", "focal_set_transition", "likelihood",
           "simulate", "filter_run", "timed_filter_runs"]

P_MIN = 0.6


#: the largest state space and number of steps accepted (the frame's labels and the loops are Python objects)
MAX_STATES = 10**6
MAX_STEPS = 10**7


def _n(n: object) -> int:
    n = check_count(n, "n (the number of states)", minimum=1)
    if n > MAX_STATES:
        raise ebf.FrameTooLargeError(f"n = {n} states is more than this generator supports ({MAX_STATES})")
    return n


def _seed(seed: object) -> int | list[int]:
    """A seed for numpy.random.default_rng: a non-negative int or a non-empty sequence of them."""
    if isinstance(seed, (list, tuple)) and seed:
        return [check_count(s, "a seed entry") for s in seed]
    return check_count(seed, "seed (a non-negative integer, or a list of them)")


def _p_min(p_min: float | Fraction) -> float | Fraction:
    """P_min as given (a Fraction stays exact), checked to be a number in [0, 1]."""
    check_real(p_min, "p_min (a probability)", low=0.0, high=1.0)
    return p_min


def frame(n: int) -> ebf.Frame:
    """Θ = {s0, …, s(n−1)}.

    Parameters
    ----------
    n : int
        Number of states, n ≥ 1.

    Returns
    -------
    Frame

    Raises
    ------
    EBFError
        n not a positive integer.

    Examples
    --------
    >>> frame(3).labels
    ('s0', 's1', 's2')
    """
    n = _n(n)
    return ebf.Frame([f"s{i}" for i in range(n)])


def transition_models(n: int, p_min: float | Fraction = P_MIN) -> list[ebf.MassFunction]:
    """m[x](·) for every x (Eq. 3.45–3.46) as mass functions (pass a Fraction ``p_min`` for exact ones).

    Parameters
    ----------
    n : int
        Number of states, n ≥ 2 ({x} and Θ must differ).
    p_min : float or Fraction
        P_min in [0, 1].

    Returns
    -------
    list of MassFunction
        m[s_i] = {s_i}: P_min, Θ: 1 − P_min, in frame order.

    Raises
    ------
    EBFError
        n < 2 or p_min outside [0, 1].

    Examples
    --------
    >>> transition_models(2, Fraction(3, 5))[0]["s0"]
    Fraction(3, 5)
    """
    n = _n(n)
    if n < 2:
        raise ebf.EBFError(f"the artificial model needs n >= 2 states ({{x}} and Θ must differ), got n = {n}")
    p_min = _p_min(p_min)
    F = frame(n)
    if not isinstance(p_min, Rational):
        p_min = float(p_min)
    return [ebf.MassFunction(F, {1 << i: p_min, F.full: 1 - p_min}) for i in range(n)]


def focal_set_transition(n: int, p_min: float = P_MIN) -> ebf.filtering.FocalSetTransition:
    """The same model for the particle filter: focal sets {x} (pool rows 0..n−1) and Θ (row n).

    Parameters
    ----------
    n : int
        Number of states, n ≥ 1.
    p_min : float
        P_min in [0, 1].

    Returns
    -------
    FocalSetTransition

    Raises
    ------
    EBFError
        Invalid n or p_min.
    """
    n = _n(n)
    p_min = float(_p_min(p_min))
    pool = sp.vstack([sp.identity(n, dtype=np.float32, format="csr"), sp.csr_matrix(np.ones((1, n), dtype=np.float32))])
    index = np.stack([np.arange(n), np.full(n, n)], axis=1)
    masses = np.tile([p_min, 1 - p_min], (n, 1))
    return ebf.filtering.FocalSetTransition(pool, index, masses)


def likelihood(z: int, n: int, p_min: float = P_MIN) -> np.ndarray:
    """pl[x](z) for every x: 1 at x = z, 1 − P_min elsewhere (plausibility of {z} under Eq. 3.45–3.46).

    Parameters
    ----------
    z : int
        The observation, 0 ≤ z < n.
    n : int
        Number of states.
    p_min : float
        P_min in [0, 1].

    Returns
    -------
    numpy.ndarray
        (n,) likelihoods.

    Raises
    ------
    SubsetError
        z outside [0, n).
    EBFError
        Invalid n or p_min.

    Examples
    --------
    >>> likelihood(1, 3)
    array([0.4, 1. , 0.4])
    """
    n = _n(n)
    z = check_count(z, "z (the observed state)")
    if z >= n:
        raise ebf.SubsetError(f"z must be a state in [0, {n}), got {z}")
    lik = np.full(n, 1 - float(_p_min(p_min)))
    lik[z] = 1.0
    return lik


@dataclass
class ArtificialRun:
    """One simulated sequence: true states x_0..x_T and observations z_1..z_T.

    Parameters
    ----------
    n : int
        Number of states.
    states : int array (T+1,)
        x_0 … x_T.
    observations : int array (T,)
        z_1 … z_T.
    p_min : float
        P_min of the models.
    """
    n: int
    states: np.ndarray        # (T+1,) int
    observations: np.ndarray  # (T,) int
    p_min: float

    def likelihoods(self) -> list[np.ndarray]:
        """The likelihood vector :func:`likelihood` of every observation."""
        return [likelihood(int(z), self.n, self.p_min) for z in self.observations]


def _pignistic_draw(centre: np.ndarray, n: int, p_min: float, rng: np.random.Generator) -> np.ndarray:
    # BetP of {c}: P_min, Θ: 1 − P_min  ->  c with P_min + (1 − P_min)/n, any state with (1 − P_min)/n
    keep = rng.random(centre.shape) < p_min
    return np.where(keep, centre, rng.integers(n, size=centre.shape))


def simulate(n: int, steps: int, rng: np.random.Generator, p_min: float = P_MIN) -> ArtificialRun:
    """Draw a state sequence and its observations from the pignistic transformations (Sect. 3.5).

    The initial state is uniform; the filters start from the vacuous belief.

    Parameters
    ----------
    n : int
        Number of states, n ≥ 1.
    steps : int
        T ≥ 0.
    rng : numpy.random.Generator
        The source of randomness.
    p_min : float
        P_min in [0, 1].

    Returns
    -------
    ArtificialRun

    Raises
    ------
    EBFError
        Invalid n, steps or p_min; no Generator (RandomStateError).

    Examples
    --------
    >>> run = simulate(4, 3, np.random.default_rng(0))
    >>> run.states.shape, run.observations.shape
    ((4,), (3,))
    """
    ebf.check_rng(rng)
    n = _n(n)
    steps = check_count(steps, "steps")
    if steps > MAX_STEPS:
        raise ebf.ShapeError(f"steps = {steps} is more than {MAX_STEPS}")
    p_min = float(_p_min(p_min))
    states = np.empty(steps + 1, dtype=np.int64)
    states[0] = rng.integers(n)
    obs = np.empty(steps, dtype=np.int64)
    for t in range(1, steps + 1):
        states[t] = _pignistic_draw(np.array(states[t - 1]), n, p_min, rng)
        obs[t - 1] = _pignistic_draw(np.array(states[t]), n, p_min, rng)
    return ArtificialRun(n, states, obs, p_min)


def _counts(sample_counts: object) -> list[int]:
    if isinstance(sample_counts, (str, bytes)) or not isinstance(sample_counts, Iterable):
        raise ebf.EBFError(f"sample_counts must be a sequence of sample counts K, got {sample_counts!r}")
    counts = [check_count(K, "K (a sample count)", minimum=1) for K in sample_counts]
    if any(K > 10**7 for K in counts):
        raise ebf.ShapeError("a sample count above 10^7 would not fit in memory")
    return counts


def filter_run(n: int, sample_counts: Sequence[int], seed: int | Sequence[int], steps: int = 10, exact: bool = True,
               p_min: float = P_MIN) -> dict:
    """One repetition of the Fig. 3.8 measurement on a fresh simulated sequence.

    ``steps`` updates (prediction + correction) of the evidential particle filter for every K in
    ``sample_counts``, then (if ``exact``) of the exact filter, all from the vacuous prior; the
    particle filters run first, because the exact filter's BLAS threads keep spinning for a moment
    after each matrix product and would slow down a timing that follows. Module-level and seeded by
    its arguments, so :func:`ebf.run_repetitions` gives the same errors on any executor.

    Parameters
    ----------
    n : int
        Number of states.
    sample_counts : sequence of int
        The K of the particle filters (each ≥ 1).
    seed : int or sequence of int
        Seed of ``numpy.random.default_rng`` for the data and the particle filters.
    steps : int
        Updates per run (the thesis: 10).
    exact : bool
        Also run (and time) the exact filter and compute the particle filters' errors.
    p_min : float
        P_min.

    Returns
    -------
    dict
        ``"time"``: {"exact" or K: wall seconds for the ``steps`` updates}; ``"cpu"``: {K: CPU
        seconds of the particle filter's own thread}; with ``exact``, ``"error"``: {K: mean over
        the updates of ‖m̂ − m‖₂} and ``"iid_rms"``: {K: mean of √((1 − Σ m²)/K), the RMS error of K
        i.i.d. draws from the exact posterior}.

    Raises
    ------
    EBFError
        Invalid arguments.
    """
    rng = np.random.default_rng(_seed(seed))
    counts = _counts(sample_counts)
    if not isinstance(exact, (bool, np.bool_)):
        raise ebf.EBFError(f"exact must be True or False, got {exact!r}")
    liks = simulate(n, check_count(steps, "steps", minimum=1), rng, p_min).likelihoods()
    tr = focal_set_transition(n, p_min)
    out: dict = {"time": {}, "cpu": {}}
    paths = {}
    for K in counts:
        X = ebf.vacuous_samples(K, n)
        path = []
        t0, c0 = time.perf_counter(), time.thread_time()
        for lik in liks:
            X = ebf.filtering.epf_update(X, tr, lik, rng)
            path.append(X)
        out["cpu"][K] = time.thread_time() - c0
        out["time"][K] = time.perf_counter() - t0
        paths[K] = path
    if exact:
        models = transition_models(n, p_min)
        t0 = time.perf_counter()
        exact_path = ebf.filtering.exact_filter(ebf.MassFunction.vacuous(frame(n), exact=False), models, liks)
        out["time"]["exact"] = time.perf_counter() - t0
        out["error"] = {K: float(np.mean([ebf.sample_error(Xs, m) for Xs, m in zip(paths[K], exact_path)]))
                        for K in counts}
        # the root-mean-square error of K i.i.d. draws from the exact m: sqrt((1 − Σ m²)/K)
        out["iid_rms"] = {K: float(np.mean([np.sqrt((1 - float(np.sum(m.masses.astype(float) ** 2))) / K)
                                            for m in exact_path])) for K in counts}
    return out


def timed_filter_runs(n: int, sample_counts: Sequence[int], runs: int, seed: int, *, steps: int = 10,
                      exact: bool = True, p_min: float = P_MIN, executor: Executor | None = None,
                      workers: int | None = 1) -> dict:
    """The Fig. 3.8 measurement for one state-space size n: ``runs`` repetitions of :func:`filter_run`.

    Run r uses the seed ``[seed, r]``. The repetitions go through :func:`ebf.run_repetitions`; the
    default is ``workers=1`` (serial) because repetitions that share the cores inflate each other's
    wall times — pass an executor (or ``workers=None`` for a process pool) when only the errors matter.

    Parameters
    ----------
    n : int
        Number of states.
    sample_counts : sequence of int
        The K of the particle filters.
    runs : int
        Number of repetitions, ≥ 1.
    seed : int
        Base seed.
    steps, exact, p_min
        As in :func:`filter_run`.
    executor : concurrent.futures.Executor, optional
        Passed to :func:`ebf.run_repetitions`.
    workers : int or None
        Passed to :func:`ebf.run_repetitions` when no executor is given (default 1: serial).

    Returns
    -------
    dict
        ``"n"``; ``"time"`` (mean wall time of the ``steps`` updates per method), ``"time_min"`` (the
        fastest run's), ``"cpu_min"`` (the particle filters' CPU time of the fastest run — the time the
        measuring thread itself computed, which other processes competing for the cores do not
        inflate); with ``exact``: ``"error"`` (mean over the updates and runs of ‖m̂ − m‖),
        ``"error_se"`` (its standard error over the runs; inf for one run) and ``"iid_rms"``.

    Raises
    ------
    EBFError
        Invalid arguments.

    Examples
    --------
    >>> res = timed_filter_runs(3, [50], 2, seed=0, steps=2)
    >>> sorted(res)
    ['cpu_min', 'error', 'error_se', 'iid_rms', 'n', 'time', 'time_min']
    """
    runs = check_count(runs, "runs", minimum=1)
    if runs > MAX_STEPS:
        raise ebf.ShapeError(f"runs = {runs} is more than {MAX_STEPS}")
    seed = check_count(seed, "seed")
    counts = tuple(_counts(sample_counts))
    if executor is not None:
        workers = None
    results = ebf.run_repetitions(filter_run, [(n, counts, [seed, r], steps, exact, p_min) for r in range(runs)],
                                  executor, workers=workers)
    keys = (["exact"] if exact else []) + list(counts)
    out = {"n": n,
           "time": {k: float(np.mean([r["time"][k] for r in results])) for k in keys},
           "time_min": {k: float(np.min([r["time"][k] for r in results])) for k in keys},
           "cpu_min": {K: float(np.min([r["cpu"][K] for r in results])) for K in counts}}
    if exact:
        errs = {K: np.array([r["error"][K] for r in results]) for K in counts}
        out["error"] = {K: float(v.mean()) for K, v in errs.items()}
        out["error_se"] = {K: float(v.std(ddof=1) / np.sqrt(v.size)) if v.size > 1 else float("inf") for K, v in errs.items()}
        out["iid_rms"] = {K: float(np.mean([r["iid_rms"][K] for r in results])) for K in counts}
    return out
