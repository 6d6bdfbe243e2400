"""The artificial filtering problem of thesis Sect. 3.5 (Eq. 3.45–3.46), used for Fig. 3.8.

State space Θ = {0, …, n−1}, observation space Ω = Θ. With probability at least P_min the state
stays the same, and nothing is known about the rest:

    m[x_{t−1}]({x_{t−1}}) = P_min,   m[x_{t−1}](Θ) = 1 − P_min         (Eq. 3.45–3.46)

and the observation model has the same shape, m[x_t]({x_t}) = P_min, m[x_t](Ω) = 1 − P_min, so the
likelihood of an observation z is pl[x](z) = 1 if x = z and 1 − P_min otherwise. True states and
observations are drawn from the *pignistic* transformations of these models (Sect. 3.5):
P(x_t = x_{t−1}) = P_min + (1 − P_min)/n, every other state (1 − P_min)/n; likewise for z_t.

Besides the data this module has the small driver of the Fig. 3.8 experiment
(:func:`timed_filter_runs`): it only calls :mod:`ebf` functions and measures them.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

import ebf

__all__ = ["P_MIN", "ArtificialRun", "frame", "transition_models", "focal_set_transition", "likelihood",
           "simulate", "timed_filter_runs"]

P_MIN = 0.6


def frame(n: int) -> ebf.Frame:
    """Θ = {s0, …, s(n−1)}."""
    if n < 1:
        raise ebf.EBFError(f"the state space needs at least one element, got n = {n}")
    return ebf.Frame([f"s{i}" for i in range(n)])


def transition_models(n: int, p_min=P_MIN) -> list[ebf.MassFunction]:
    """m[x](·) for every x (Eq. 3.45–3.46) as mass functions (pass a Fraction ``p_min`` for exact ones)."""
    if n < 2:
        raise ebf.EBFError(f"the artificial model needs n >= 2 states ({{x}} and Θ must differ), got n = {n}")
    F = frame(n)
    return [ebf.MassFunction(F, {1 << i: p_min, F.full: 1 - p_min}) for i in range(n)]


def focal_set_transition(n: int, p_min: float = P_MIN) -> ebf.filtering.FocalSetTransition:
    """The same model for the particle filter: focal sets {x} (pool rows 0..n−1) and Θ (row n)."""
    pool = np.vstack([np.eye(n, dtype=bool), np.ones((1, n), dtype=bool)])
    index = np.stack([np.arange(n), np.full(n, n)], axis=1)
    masses = np.tile([p_min, 1 - p_min], (n, 1))
    return ebf.filtering.FocalSetTransition(pool, index, masses)


def likelihood(z: int, n: int, p_min: float = P_MIN) -> np.ndarray:
    """pl[x](z) for every x: 1 at x = z, 1 − P_min elsewhere (plausibility of {z} under Eq. 3.45–3.46)."""
    lik = np.full(n, 1 - p_min)
    lik[z] = 1.0
    return lik


@dataclass
class ArtificialRun:
    """One simulated sequence: true states x_0..x_T and observations z_1..z_T."""
    n: int
    states: np.ndarray        # (T+1,) int
    observations: np.ndarray  # (T,) int
    p_min: float

    def likelihoods(self) -> list[np.ndarray]:
        return [likelihood(int(z), self.n, self.p_min) for z in self.observations]


def _pignistic_draw(centre: np.ndarray, n: int, p_min: float, rng: np.random.Generator) -> np.ndarray:
    # BetP of {c}: P_min, Θ: 1 − P_min  ->  c with P_min + (1 − P_min)/n, any state with (1 − P_min)/n
    keep = rng.random(centre.shape) < p_min
    return np.where(keep, centre, rng.integers(n, size=centre.shape))


def simulate(n: int, steps: int, rng: np.random.Generator, p_min: float = P_MIN) -> ArtificialRun:
    """Draw a state sequence and its observations from the pignistic transformations (Sect. 3.5).

    The initial state is uniform; the filters start from the vacuous belief.
    """
    ebf.check_rng(rng)
    states = np.empty(steps + 1, dtype=np.int64)
    states[0] = rng.integers(n)
    obs = np.empty(steps, dtype=np.int64)
    for t in range(1, steps + 1):
        states[t] = _pignistic_draw(np.array(states[t - 1]), n, p_min, rng)
        obs[t - 1] = _pignistic_draw(np.array(states[t]), n, p_min, rng)
    return ArtificialRun(n, states, obs, p_min)


def timed_filter_runs(n: int, sample_counts, runs: int, rng: np.random.Generator, *, steps: int = 10,
                      exact: bool = True, p_min: float = P_MIN) -> dict:
    """The Fig. 3.8 measurement for one state-space size n.

    For each of ``runs`` simulated sequences, ``steps`` updates (prediction + correction) of the exact
    filter (if ``exact``) and of the evidential particle filter for every K in ``sample_counts``,
    all from the vacuous prior. Returns mean wall time per ``steps`` updates (seconds; ``time_min``
    is the fastest run), the particle filter's CPU time of the fastest run (``cpu_min``: the time the
    measuring thread itself computed, which other processes competing for the cores do not inflate
    — unlike wall time, which can double when the cores are shared), and — when
    the exact filter runs — the mean Euclidean error ‖m̂ − m‖ after each update, averaged over the
    updates and runs, its standard error, and for reference the root-mean-square error that K
    i.i.d. draws from the exact mass function would have (``iid_rms``).
    """
    models = transition_models(n, p_min) if exact else None
    tr = focal_set_transition(n, p_min)
    F = frame(n)
    times = {"exact": [], **{K: [] for K in sample_counts}}
    cpu = {K: [] for K in sample_counts}
    errors = {K: [] for K in sample_counts}
    iid = {K: [] for K in sample_counts}
    runs_liks = [simulate(n, steps, rng, p_min).likelihoods() for _ in range(runs)]
    # all particle-filter timings first, then the exact filter: the exact filter's BLAS threads keep
    # spinning for a moment after each matrix product and would slow down a timing that follows
    paths = []
    for liks in runs_liks:
        per_K = {}
        for K in sample_counts:
            X = ebf.vacuous_samples(K, n)
            path = []
            t0, c0 = time.perf_counter(), time.thread_time()
            for lik in liks:
                X = ebf.filtering.epf_update(X, tr, lik, rng)
                path.append(X)
            cpu[K].append(time.thread_time() - c0)
            times[K].append(time.perf_counter() - t0)
            per_K[K] = path
        paths.append(per_K)
    if exact:
        for liks, per_K in zip(runs_liks, paths):
            t0 = time.perf_counter()
            exact_path = ebf.filtering.exact_filter(ebf.MassFunction.vacuous(F, exact=False), models, liks)
            times["exact"].append(time.perf_counter() - t0)
            for K, path in per_K.items():
                errors[K].append(np.mean([ebf.sample_error(Xs, m) for Xs, m in zip(path, exact_path)]))
                # the root-mean-square error of K i.i.d. draws from the exact m: sqrt((1 − Σ m²)/K)
                iid[K].append(np.mean([np.sqrt((1 - float(np.sum(m.masses.astype(float) ** 2))) / K) for m in exact_path]))
    out = {"n": n, "time": {k: float(np.mean(v)) for k, v in times.items() if v},
           "time_min": {k: float(np.min(v)) for k, v in times.items() if v},
           "cpu_min": {k: float(np.min(v)) for k, v in cpu.items()}}
    if exact:
        out["error"] = {K: float(np.mean(v)) for K, v in errors.items()}
        out["error_se"] = {K: float(np.std(v, ddof=1) / np.sqrt(len(v))) if len(v) > 1 else float("nan")
                           for K, v in errors.items()}
        out["iid_rms"] = {K: float(np.mean(v)) for K, v in iid.items()}
    return out
