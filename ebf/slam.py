"""Evidential FastSLAM (thesis Sect. 4.3, Fig. 4.2; the factorization of Eq. 4.10 is proved in Sect. A.2).

K particles, each a path hypothesis x_{0:t}^{[k]} and an evidential grid map m[x_{0:t}^{[k]}, z_{0:t}]
(:mod:`ebf.gridmap`). One step, for a scan z_t and the controls since the previous scan:

1. prediction (Eq. 4.12): each pose is moved through the controls by the motion model (4.24)–(4.28);
2. importance weight (Eq. 4.13, 4.18): w^{[k]} = Π_sonars pl[x_{0:t}^{[k]}, z_{0:t−1}](z_{t,l}) (4.41)–(4.49),
   from the *normalized* map of the particle (Sect. 4.4.2), before the scan is added;
3. map update (Eq. 4.19): every cell of every cone is combined with the inverse sensor model
   (4.50)–(4.65), with fuzzy, discounted cone borders (Fig. 4.7), by the chosen rule;
4. resampling with probability ∝ w (Fig. 4.2 lines 8–12): multinomial as in the thesis, or
   low-variance (systematic) resampling; optionally only when the effective sample size
   ESS = 1/Σ w̄² drops below ``ess_threshold``·K (weights then accumulate between resamplings).

Rules: ``"conjunctive"``, ``"dempster"``, ``"yager"`` (= ``"dubois_prade"``), ``"cautious"`` and
``"bayesian"`` (Sect. 4.5: map prior and inverse model pignistically transformed, then Dempster's
rule — this is probabilistic FastSLAM with an occupancy grid, the reduction of Sect. 4.1, tested
against an independent probabilistic implementation in ``tests/test_slam.py``).

Maps are stored in one array of shape (K, M+1, 4); the extra cell is a scratch cell that padded
cone entries read from and write to. Resampling copies only what must be copied: a particle drawn
c ≥ 1 times keeps its slot and is copied into c − 1 slots of particles that were not drawn, so a
step copies K − #distinct maps (never the whole set). Paths are not copied at all: each step
stores the poses and the parent slot of every particle, and a path is read back through the parents.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from .errors import EBFError
from .gridmap import RULES, THETA, GridSpec, bayesian_prior_map, combine_cells, pignistic_occupancy, vacuous_map
from .motion import MotionModel, sample_motion
from .sonar import SonarModel, border_discount, discount_cells, importance_weight, inverse_model, sonar_cones

__all__ = ["EvidentialFastSLAM", "SlamResult", "run_slam", "resample_indices", "effective_sample_size",
           "position_errors", "map_accuracy", "covered_cells"]


def effective_sample_size(weights) -> float:
    """ESS = 1 / Σ w̄_k² of the normalized weights w̄."""
    w = np.asarray(weights, dtype=float)
    w = w / w.sum()
    return float(1.0 / np.sum(w * w))


def resample_indices(weights, rng: np.random.Generator, method: str = "multinomial") -> np.ndarray:
    """Draw K particle indices with probability ∝ ``weights`` (Fig. 4.2, lines 9–12).

    ``"multinomial"``: K independent draws (the thesis' importance resampling).
    ``"low_variance"``: one uniform offset and K evenly spaced pointers (systematic resampling),
    which keeps every particle whose weight exceeds 1/K of the total.
    """
    w = np.asarray(weights, dtype=float)
    if w.ndim != 1 or not np.all(np.isfinite(w)) or np.any(w < 0) or not w.sum() > 0:
        raise EBFError("resampling weights must be finite, non-negative and not all zero")
    K = len(w)
    c = np.cumsum(w)
    c /= c[-1]
    if method == "multinomial":
        u = rng.random(K)
    elif method == "low_variance":
        u = (rng.random() + np.arange(K)) / K
    else:
        raise EBFError(f"unknown resampling method {method!r}; use 'multinomial' or 'low_variance'")
    return np.minimum(np.searchsorted(c, u, side="right"), K - 1)


class EvidentialFastSLAM:
    """The particle set of evidential FastSLAM (Fig. 4.2) and its step.

    Parameters
    ----------
    grid : GridSpec
        The map geometry.
    n_particles : int
        K.
    rule : str
        Map update rule, one of :data:`ebf.gridmap.RULES`.
    rng : numpy.random.Generator
        Source of all randomness (prediction noise and resampling).
    start : array (3,)
        x_0; p(x_0) is a point mass (Sect. 4.3.1).
    mounts : array (B,)
        Sonar mount angles relative to the heading.
    sonar, motion : SonarModel, MotionModel
    dt : float
        Control period.
    resampling : {"multinomial", "low_variance"}
    ess_threshold : float or None
        None resamples at every step (Fig. 4.2); a number in (0, 1] resamples only when ESS < it·K.
    """

    def __init__(self, grid: GridSpec, n_particles: int, rule: str, rng: np.random.Generator, start=(0.0, 0.0, 0.0),
                 mounts=None, sonar: SonarModel = SonarModel(), motion: MotionModel = MotionModel(), dt: float = 0.015,
                 resampling: str = "multinomial", ess_threshold: float | None = None):
        if rule not in RULES:
            raise EBFError(f"unknown combination rule {rule!r}; choose one of {', '.join(RULES)}")
        if not isinstance(rng, np.random.Generator):
            raise EBFError("pass a numpy.random.Generator as rng (np.random.default_rng(seed))")
        if int(n_particles) < 1:
            raise EBFError(f"n_particles must be at least 1, got {n_particles!r}")
        if resampling not in ("multinomial", "low_variance"):
            raise EBFError(f"unknown resampling method {resampling!r}; use 'multinomial' or 'low_variance'")
        if ess_threshold is not None and not 0 < ess_threshold <= 1:
            raise EBFError(f"ess_threshold must lie in (0, 1] or be None, got {ess_threshold!r}")
        from .sonar import eight_sonar_mounts
        self.grid, self.K, self.rule, self.rng = grid, int(n_particles), rule, rng
        self.mounts = eight_sonar_mounts() if mounts is None else np.asarray(mounts, dtype=float)
        self.sonar, self.motion, self.dt = sonar, motion, float(dt)
        self.resampling, self.ess_threshold = resampling, ess_threshold
        M = grid.n_cells
        prior = bayesian_prior_map(1) if rule == "bayesian" else vacuous_map(1)
        self.maps = np.empty((self.K, M + 1, 4))
        self.maps[...] = prior
        self.poses = np.tile(np.asarray(start, dtype=float), (self.K, 1))
        self.log_weights = np.zeros(self.K)
        self.history_poses = [self.poses.copy()]
        self.history_parents = [np.arange(self.K)]
        self.last_weights = np.full(self.K, 1.0 / self.K)
        self.copies = 0          # maps copied by resampling so far
        self.timings = {"cones": 0.0, "weights": 0.0, "update": 0.0, "resample": 0.0, "predict": 0.0}

    # -- the four steps --------------------------------------------------------------------------
    def predict(self, controls) -> None:
        """Prediction (Eq. 4.12): move every particle through the controls since the last scan."""
        t0 = time.perf_counter()
        for u in np.asarray(controls, dtype=float).reshape(-1, 2):
            self.poses = sample_motion(self.poses, u, self.dt, self.motion, self.rng)
        self.timings["predict"] += time.perf_counter() - t0

    def correct(self, scan, resample: bool = True) -> np.ndarray:
        """Weights (4.13) from the current maps, map update (4.19), then resampling; returns the step's weights."""
        z = np.asarray(scan, dtype=float).ravel()
        if z.shape != self.mounts.shape:
            raise EBFError(f"a scan needs one reading per sonar ({len(self.mounts)}), got {z.shape}")
        if np.any(~np.isfinite(z)) or np.any(z < 0):
            raise EBFError("sonar readings must be finite and non-negative")
        t0 = time.perf_counter()
        cones = sonar_cones(self.poses, self.mounts, self.grid, self.sonar)
        M = self.grid.n_cells
        idx = np.where(cones.valid, cones.cells, M)                                   # padding -> scratch cell
        flat = idx.reshape(self.K, -1)
        rows = np.arange(self.K)[:, None]
        t1 = time.perf_counter()
        cells = self.maps[rows, flat].reshape(idx.shape + (4,))
        zz = np.minimum(z, self.sonar.z_max)[None, :]
        w_beam = importance_weight(zz, cells, cones.mu, self.sonar, cones.valid)      # (K, B), Eq. (4.42)
        log_w = np.log(w_beam).sum(axis=1)                                            # Eq. (4.41)
        t2 = time.perf_counter()
        inv = inverse_model(zz, cones.mu, self.sonar, cones.valid)
        inv = discount_cells(inv, np.where(cones.valid, border_discount(cones.bearing, self.sonar), 1.0))
        # cones are disjoint, so all beams update at once; the scratch cell takes the padding
        self.maps[rows, flat] = combine_cells(cells, inv, self.rule).reshape(self.K, -1, 4)
        t3 = time.perf_counter()
        self.log_weights = self.log_weights + log_w
        w = np.exp(self.log_weights - self.log_weights.max())
        self.last_weights = w / w.sum()
        parents = np.arange(self.K)
        if resample and (self.ess_threshold is None or effective_sample_size(w) < self.ess_threshold * self.K):
            parents = self._resample(resample_indices(w, self.rng, self.resampling))
            self.log_weights = np.zeros(self.K)
        self.history_poses.append(self.poses.copy())
        self.history_parents.append(parents)
        t4 = time.perf_counter()
        for k, dt_ in zip(("cones", "weights", "update", "resample"), (t1 - t0, t2 - t1, t3 - t2, t4 - t3)):
            self.timings[k] += dt_
        return np.exp(log_w)

    def step(self, controls, scan, resample: bool = True) -> np.ndarray:
        """One step of Fig. 4.2: prediction, weights, map update, resampling."""
        self.predict(controls)
        return self.correct(scan, resample)

    def _resample(self, drawn: np.ndarray) -> np.ndarray:
        """Rearrange the particle set to the drawn one, copying only duplicated maps into freed slots."""
        counts = np.bincount(drawn, minlength=self.K)
        free = np.flatnonzero(counts == 0)
        src = np.repeat(np.arange(self.K), np.maximum(counts - 1, 0))
        parents = np.arange(self.K)
        for d, s in zip(free, src):
            np.copyto(self.maps[d], self.maps[s])
        self.poses[free] = self.poses[src]
        parents[free] = src
        self.copies += len(free)
        return parents

    # -- reading the results -----------------------------------------------------------------------
    @property
    def best(self) -> int:
        """Slot of the most likely particle: the highest weight of the last step."""
        return int(np.argmax(self.last_weights))

    def path(self, k: int | None = None) -> np.ndarray:
        """The path x_{0:t} of particle ``k`` (default: the most likely), read back through the parents."""
        k = self.best if k is None else int(k)
        out = np.empty((len(self.history_poses), 3))
        for t in range(len(self.history_poses) - 1, -1, -1):
            out[t] = self.history_poses[t][k]
            k = int(self.history_parents[t][k])
        return out

    def map(self, k: int | None = None) -> np.ndarray:
        """The map of particle ``k`` (default: the most likely) as an (H, W, 4) array."""
        k = self.best if k is None else int(k)
        return self.maps[k, :-1].reshape(self.grid.shape + (4,)).copy()


@dataclass
class SlamResult:
    """The outcome of :func:`run_slam`."""

    rule: str
    estimates: np.ndarray        # (T, 3) pose of the highest-weighted particle at every scan
    path: np.ndarray             # (T, 3) the full path of the final most likely particle
    errors: np.ndarray           # (T,) position error of ``estimates`` against the truth
    map: np.ndarray              # (H, W, 4) map of the final most likely particle
    seconds: float
    copies: int
    timings: dict = field(default_factory=dict)


def position_errors(true_poses, estimates) -> np.ndarray:
    """Euclidean position errors ‖x_true − x̂‖ per time step (Fig. 4.10, 4.13)."""
    t, e = np.asarray(true_poses), np.asarray(estimates)
    return np.hypot(t[..., 0] - e[..., 0], t[..., 1] - e[..., 1])


def map_accuracy(m, truth, rule: str = "conjunctive") -> dict:
    """Quality of a map against the ground-truth occupancy on the cells it has observed.

    Observed cells are those that differ from the prior (vacuous; P(o) = 0.5 for ``"bayesian"``).
    A cell is predicted occupied when its pignistic occupancy exceeds 0.5. Returns the accuracy, the
    balanced accuracy (mean of the rates on occupied and on free cells) and the number of observed cells.
    """
    m = np.asarray(m, dtype=float)
    truth = np.asarray(truth, dtype=bool)
    p = pignistic_occupancy(m)
    observed = (np.abs(p - 0.5) > 1e-12) if rule == "bayesian" else (m[..., THETA] < 1 - 1e-12)
    pred = p > 0.5
    t, q = truth[observed], pred[observed]
    tpr = float(np.mean(q[t])) if t.any() else float("nan")
    tnr = float(np.mean(~q[~t])) if (~t).any() else float("nan")
    return {"accuracy": float(np.mean(q == t)) if t.size else float("nan"), "balanced_accuracy": 0.5 * (tpr + tnr),
            "occupied_hit_rate": tpr, "free_hit_rate": tnr, "observed_cells": int(observed.sum())}


def run_slam(run, n_particles: int, rule: str, rng: np.random.Generator, n_scans: int | None = None,
             progress: bool = False, **options) -> SlamResult:
    """Run evidential FastSLAM over a simulated run (``data_generators.sonar_world.SonarRun``).

    The first scan is taken at the start pose (no prediction); the last step is not resampled, so
    that the most likely particle's map and path are those the last weights refer to.
    """
    n = len(run.scans) if n_scans is None else min(int(n_scans), len(run.scans))
    slam = EvidentialFastSLAM(run.grid, n_particles, rule, rng, start=run.poses[0], mounts=run.mounts, dt=run.dt,
                              **options)
    est = np.empty((n, 3))
    steps = range(n)
    if progress:
        from tqdm.auto import tqdm
        steps = tqdm(steps, desc=rule, leave=False)
    t0 = time.perf_counter()
    for i in steps:
        slam.predict(run.controls_before(i))
        best_before = slam.poses.copy()
        slam.correct(run.scans[i], resample=i < n - 1)
        est[i] = best_before[slam.best]
    seconds = time.perf_counter() - t0
    truth = run.poses[run.scan_steps[:n]]
    return SlamResult(rule, est, slam.path(), position_errors(truth, est), slam.map(), seconds, slam.copies,
                      dict(slam.timings))


def covered_cells(path, mounts, grid: GridSpec, sonar: SonarModel = SonarModel()) -> np.ndarray:
    """Cells (H, W) that a sonar cone covered from some pose of ``path``: the only cells a map built
    along that path can have changed (all others keep the prior, Eq. 4.23)."""
    seen = np.zeros(grid.n_cells, dtype=bool)
    path = np.asarray(path, dtype=float)
    for a in range(0, len(path), 256):
        c = sonar_cones(path[a:a + 256], mounts, grid, sonar)
        seen[c.cells[c.valid]] = True
    return seen.reshape(grid.shape)
