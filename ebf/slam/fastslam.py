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

Maps are shared until written (:class:`TiledMaps`): the grid is cut into square tiles of
``tile`` × ``tile`` cells, each particle holds a table of tile ids into one pool, and resampling
copies only these tables. A tile is copied when a particle that shares it is about to write into
it — after resampling, a duplicated particle copies the ≈ 60 tiles under its cones, not its whole
map — and all particles start out sharing one prior tile. Paths are not copied either: each step
stores the poses and the parent of every particle, and a path is read back through the parents.

How a step stays fast (K = 100, 8 sonars, 15 cm cells: ≈ 230 000 cone cells): the cells of a cone
come from a table of candidate offsets per direction of its axis (:func:`ebf.sonar.sonar_cones`);
each cone ends ``TAIL_SIGMAS`` = 10 σ_z behind its reading, where the cause plausibility is below
e^{−50} and a cell changes neither the weight nor its own masses beyond double-precision rounding;
the K·B cones are processed in groups of similar length, so padding and temporaries stay small;
the weight (closed form of Eq. 4.47–4.49) and the inverse model share the cause plausibilities;
the combination rules run on the four mass channels directly (:func:`ebf.gridmap.combine_channels`).
Everything stays float64, so that conjunctive and Dempster runs with one seed give identical
particle trajectories (their weights agree to rounding, ~10⁻¹⁶, and a resampling draw flips only
if a uniform number falls within that distance of a cumulative weight).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import EBFError
from .gridmap import (EMPTY, FREE, OCC, RULES, THETA, GridSpec, normalize_channels, bayesian_prior_map, combine_channels,
                      pignistic_occupancy, vacuous_map)
from .motion import MotionModel, sample_motion
from ..samples import RESAMPLING_METHODS, effective_sample_size
from ..samples import resample as resample_weights
from .cones import candidate_widths, checked_mounts, cone_geometry, cone_rows, eight_sonar_mounts, sonar_cones
from .sonar import SonarModel, border_discount, cause_plausibility, importance_weight_kernel, inverse_model_kernel
from ..validation import check_option, check_rng

#: cones end this many σ_z behind their reading (see EvidentialFastSLAM._weigh_and_update)
TAIL_SIGMAS = 10.0

__all__ = ["EvidentialFastSLAM", "TiledMaps", "SlamResult", "run_slam",
           "position_errors", "map_accuracy", "covered_cells", "map_from_known_poses", "scan_plausibility"]


_CELL = np.dtype((np.void, 32))   # one cell, four float64 masses, as a single item


class TiledMaps:
    """K evidential grid maps that share tiles until written (copy on write).

    The (H, W) grid is cut into tiles of ``tile`` × ``tile`` cells (the last row and column of
    tiles may stick out of the grid). ``pool`` holds tiles, shape (P, tile², 4); ``table[k, j]`` is
    the pool slot of tile j of map k. Pool slot 0 is a scratch tile that no map uses: padded cone
    entries read from and write to it. A map is never copied as a whole; :meth:`resample` only
    rearranges the tables and :meth:`unshare` copies a tile just before a map that shares it is
    written.

    Parameters
    ----------
    grid : GridSpec
    n_maps : int
        K.
    prior : array (4,)
        The cell every map starts with (one shared tile).
    tile : int
        Side of a tile in cells.
    """

    def __init__(self, grid: GridSpec, n_maps: int, prior, tile: int = 8):
        if int(tile) < 1:
            raise EBFError(f"tile must be a positive number of cells, got {tile!r}")
        self.grid, self.K, self.tile = grid, int(n_maps), int(tile)
        H, W = grid.shape
        T = self.tile
        self.tiles_shape = (-(-H // T), -(-W // T))
        self.n_tiles = self.tiles_shape[0] * self.tiles_shape[1]
        r, c = np.divmod(np.arange(H * W), W)
        #: tile index and offset inside the tile of every grid cell
        self.cell_tile = ((r // T) * self.tiles_shape[1] + c // T).astype(np.int64)
        self.cell_offset = ((r % T) * T + c % T).astype(np.int64)
        self.pool = np.empty((4, T * T, 4))
        self.pool[0] = (0.0, 0.0, 0.0, 1.0)
        self.pool[1] = np.asarray(prior, dtype=float)
        self.table = np.ones((self.K, self.n_tiles), dtype=np.int64)
        self.copied = 0                # tiles copied so far
        self._count()

    # -- storage ---------------------------------------------------------------------------------
    @property
    def pool_rows(self) -> np.ndarray:
        """The pool as a 1-D array of cells (one 32-byte item per cell) for ``np.take``/``np.put``."""
        return self.pool.reshape(-1, 4).view(_CELL).reshape(-1)

    def reset_scratch(self) -> None:
        self.pool[0] = (0.0, 0.0, 0.0, 1.0)

    def _count(self) -> None:
        self.ref = np.bincount(self.table.ravel(), minlength=len(self.pool))
        self.ref[0] = 1 << 40          # the scratch tile is never free

    def _allocate(self, n: int) -> np.ndarray:
        free = np.flatnonzero(self.ref == 0)
        if len(free) < n:
            old = len(self.pool)
            size = max(2 * old, old + n - len(free))
            pool = np.empty((size,) + self.pool.shape[1:])
            pool[:old] = self.pool
            self.pool = pool
            self.ref = np.concatenate((self.ref, np.zeros(size - old, dtype=self.ref.dtype)))
            free = np.concatenate((free, np.arange(old, size)))
        return free[:n]

    def entries(self, cells, valid, maps=None) -> np.ndarray:
        """Table entries k·n_tiles + tile of the cone cells ``cells`` (n, ...) of maps ``maps`` (n,)
        (default: one row per map, 0 … K−1); ``K·n_tiles`` where not ``valid``."""
        ent = self.cell_tile[cells]
        maps = np.arange(len(ent)) if maps is None else np.asarray(maps)
        ent += (maps * self.n_tiles).reshape((len(ent),) + (1,) * (ent.ndim - 1))
        ent[~valid] = self.K * self.n_tiles
        return ent

    def unshare(self, entries) -> int:
        """Give every map its own copy of each shared tile it is about to write (the listed ``entries``).

        A tile shared by r maps of which all r write here gets r − 1 copies (the first writer keeps
        it); otherwise every writer gets a copy. Returns the number of tiles copied.
        """
        flat = self._table_ext
        # the entries lie in a few maps' ranges: mark them in that window only
        e = entries.ravel()
        real = e[e < self.K * self.n_tiles]
        if real.size == 0:
            return 0
        lo, hi = int(real.min()), int(real.max()) + 1
        mark = np.zeros(hi - lo, dtype=bool)
        mark[real - lo] = True
        ent = np.flatnonzero(mark) + lo
        pid = flat[ent]
        shared = self.ref[pid] > 1
        if not shared.any():
            return 0
        ent, pid = ent[shared], pid[shared]
        order = np.argsort(pid, kind="stable")
        ent, pid = ent[order], pid[order]
        writers = np.bincount(pid, minlength=len(self.ref))
        first = np.ones(len(pid), dtype=bool)
        first[1:] = pid[1:] != pid[:-1]
        keep = first & (writers[pid] == self.ref[pid])
        ent, pid = ent[~keep], pid[~keep]
        if len(ent) == 0:
            return 0
        new = self._allocate(len(ent))
        self.pool[new] = self.pool[pid]
        flat[ent] = new
        self.ref -= np.bincount(pid, minlength=len(self.ref))
        self.ref[new] = 1
        self.copied += len(ent)
        return len(ent)

    def rows(self, entries, cells, valid) -> np.ndarray:
        """Rows of ``pool.reshape(-1, 4)`` holding the given cone cells (row 0, scratch, where padded)."""
        slot = self._table_ext[entries]
        slot *= self.tile * self.tile
        slot += self.cell_offset[cells]
        slot[~valid] = 0
        return slot

    @property
    def table(self) -> np.ndarray:
        """(K, n_tiles) pool slots of the tiles of every map."""
        return self._table_ext[:-1].reshape(self.K, self.n_tiles)

    @table.setter
    def table(self, value) -> None:
        ext = np.zeros(self.K * self.n_tiles + 1, dtype=np.int64)   # the extra entry: padding -> scratch
        ext[:-1] = np.asarray(value, dtype=np.int64).ravel()
        self._table_ext = ext

    def resample(self, drawn) -> None:
        """Map k becomes the old map ``drawn[k]``: only the tables move."""
        self.table = self.table[np.asarray(drawn)]
        self._count()

    # -- reading and writing whole maps ----------------------------------------------------------
    def dense(self, k: int | None = None) -> np.ndarray:
        """Map ``k`` as (H, W, 4), or all maps as (K, H, W, 4) when ``k`` is None (copies)."""
        H, W = self.grid.shape
        T = self.tile
        th, tw = self.tiles_shape
        tab = self.table if k is None else self.table[int(k)][None]
        t = self.pool[tab].reshape(len(tab), th, tw, T, T, 4).transpose(0, 1, 3, 2, 4, 5)
        out = t.reshape(len(tab), th * T, tw * T, 4)[:, :H, :W]
        return np.ascontiguousarray(out if k is None else out[0])

    def load(self, maps) -> None:
        """Replace all maps by ``maps`` (K, H, W, 4) or (K, M, 4); every map gets its own tiles."""
        H, W = self.grid.shape
        T = self.tile
        th, tw = self.tiles_shape
        maps = np.asarray(maps, dtype=float).reshape(self.K, H, W, 4)
        full = np.zeros((self.K, th * T, tw * T, 4))
        full[..., THETA] = 1.0
        full[:, :H, :W] = maps
        tiles = full.reshape(self.K, th, T, tw, T, 4).transpose(0, 1, 3, 2, 4, 5).reshape(-1, T * T, 4)
        self.pool = np.concatenate((self.pool[:1], tiles))
        self.table = np.arange(1, 1 + self.K * self.n_tiles, dtype=np.int64).reshape(self.K, self.n_tiles)
        self._count()

    @property
    def nbytes_in_use(self) -> int:
        """Bytes of the tiles some map uses (shared tiles counted once)."""
        return int(len(np.unique(self.table))) * self.pool[0].nbytes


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
    resampling : {"multinomial", "systematic"}
    ess_threshold : float or None
        None resamples at every step (Fig. 4.2); a number in (0, 1] resamples only when ESS < it·K.
    tile : int
        Side (cells) of the tiles the maps share until written (:class:`TiledMaps`).
    chunk_cells : int
        The K·B cones of a step are processed in groups of about this many candidate cells (a
        speed setting only: the results do not depend on it).
    """

    def __init__(self, grid: GridSpec, n_particles: int, rule: str, rng: np.random.Generator, start=(0.0, 0.0, 0.0),
                 mounts=None, sonar: SonarModel = SonarModel(), motion: MotionModel = MotionModel(), dt: float = 0.015,
                 resampling: str = "multinomial", ess_threshold: float | None = None, tile: int = 8,
                 chunk_cells: int = 16384):
        if rule not in RULES:
            raise EBFError(f"unknown combination rule {rule!r}; choose one of {', '.join(RULES)}")
        check_rng(rng)
        if int(n_particles) < 1:
            raise EBFError(f"n_particles must be at least 1, got {n_particles!r}")
        check_option(resampling, RESAMPLING_METHODS, "resampling")
        if ess_threshold is not None and not 0 < ess_threshold <= 1:
            raise EBFError(f"ess_threshold must lie in (0, 1] or be None, got {ess_threshold!r}")
        self.grid, self.K, self.rule, self.rng = grid, int(n_particles), rule, rng
        self.mounts = checked_mounts(eight_sonar_mounts() if mounts is None else mounts, sonar)
        self.sonar, self.motion, self.dt = sonar, motion, float(dt)
        self.resampling, self.ess_threshold = resampling, ess_threshold
        prior = bayesian_prior_map(1)[0] if rule == "bayesian" else vacuous_map(1)[0]
        self.store = TiledMaps(grid, self.K, prior, tile)
        if int(chunk_cells) < 1:
            raise EBFError(f"chunk_cells must be a positive number of cells, got {chunk_cells!r}")
        self.chunk_cells = int(chunk_cells)
        self.poses = np.tile(np.asarray(start, dtype=float), (self.K, 1))
        self.log_weights = np.zeros(self.K)
        self.history_poses = [self.poses.copy()]
        self.history_parents = [np.arange(self.K)]
        self.last_weights = np.full(self.K, 1.0 / self.K)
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
        log_w = self._weigh_and_update(np.minimum(z, self.sonar.z_max))     # times itself
        t3 = time.perf_counter()
        self.log_weights = self.log_weights + log_w
        w = np.exp(self.log_weights - self.log_weights.max())
        self.last_weights = w / w.sum()
        parents = np.arange(self.K)
        if resample and (self.ess_threshold is None or effective_sample_size(w) < self.ess_threshold * self.K):
            parents = resample_weights(w, self.K, self.rng, self.resampling)
            self._resample(parents)
            self.log_weights = np.zeros(self.K)
        self.history_poses.append(self.poses.copy())
        self.history_parents.append(parents)
        t4 = time.perf_counter()
        self.timings["resample"] += t4 - t3
        return np.exp(log_w)

    def _weigh_and_update(self, z) -> np.ndarray:
        """Weights (4.41)–(4.49) of all particles from their maps, then the map update (4.19).

        Every cone is cut ``TAIL_SIGMAS`` σ_z behind its reading (unless the reading is z_max):
        farther cells have l_i < e^{−50} ≈ 2·10⁻²², so they change neither the weight nor their own
        masses beyond double-precision rounding. The K·B cones are then sorted by this range and
        processed in groups of about ``chunk_cells`` candidate cells, which keeps the padding and
        the temporaries small. Cones are disjoint, so each beam reads and writes only its own cells
        and the order of the groups does not matter.
        """
        sonar, store, tm = self.sonar, self.store, self.timings
        K, B = self.K, len(self.mounts)
        until = np.where(z >= sonar.z_max, sonar.z_max, z + TAIL_SIGMAS * sonar.sigma_z)
        # cones sorted by their range, then cut into groups of about chunk_cells candidate cells
        by_range = np.argsort(np.tile(until, K), kind="stable")
        beam = by_range % B
        need = candidate_widths(float(self.grid.resolution), float(sonar.z_max), float(sonar.half_angle))
        width = need[np.minimum(np.ceil(until[beam] / 0.01).astype(np.int64), len(need) - 1)]
        starts = [0]
        while starts[-1] < len(by_range):
            s = starts[-1]
            cost = (np.arange(1, len(by_range) - s + 1)) * width[s:]
            starts.append(s + max(1, int(np.searchsorted(cost, self.chunk_cells, side="right"))))
        axis = self.poses[:, 2:3] + self.mounts[None, :]
        log_w = np.zeros(K)
        for s, e in zip(starts[:-1], starts[1:]):
            t0 = time.perf_counter()
            sel = by_range[s:e]
            k, b = sel // B, sel % B
            zg = z[b]
            geom = cone_geometry(self.poses[k, 0], self.poses[k, 1], axis[k, b], until[b], self.grid, sonar)
            cells, mu, bearing, valid = cone_rows(geom, max(int(geom.n_in.max()), 1))
            t1 = time.perf_counter()
            ent = store.entries(cells, valid, k)
            # shared tiles about to be written are copied first (same content, so reading the copy
            # is the same); the padding reads the scratch tile, a vacuous cell
            store.unshare(ent)
            rows = store.rows(ent, cells, valid)
            cur = np.take(store.pool_rows, rows).view(float).reshape(rows.shape + (4,))
            e, o, f, t = cur[..., EMPTY], cur[..., OCC], cur[..., FREE], cur[..., THETA]
            l = cause_plausibility(zg[:, None], mu, sonar.sigma_z)                  # (4.36); 0 on padding (μ = ∞)
            if self.rule in ("conjunctive", "cautious"):                          # maps with conflict
                _, no, nf, nt = normalize_channels((e, o, f, t), "vacuous")               # Sect. 4.4.2
            else:                                                                 # m(∅) = 0 already
                no, nf, nt = o, f, t
            w = importance_weight_kernel(zg, l, no, nf, nt, sonar)                          # (4.42)–(4.49)
            log_w += np.bincount(k, weights=np.log(w), minlength=K)               # (4.41)
            t2 = time.perf_counter()
            scale = 1 - border_discount(bearing, sonar)                           # Fig. 4.7
            occ, free = inverse_model_kernel(zg, l, sonar, scale)                      # (4.50)–(4.65)
            theta = 1 - occ - free
            np.clip(theta, 0.0, 1.0, out=theta)
            new = combine_channels((e, o, f, t), (0.0, occ, free, theta), self.rule)   # (4.19)
            out = np.empty(rows.shape + (4,))
            out[..., EMPTY], out[..., OCC], out[..., FREE], out[..., THETA] = new
            np.put(store.pool_rows, rows, out.view(_CELL).reshape(rows.shape))
            store.reset_scratch()                                                 # the padding wrote there
            t3 = time.perf_counter()
            tm["cones"] += t1 - t0
            tm["weights"] += t2 - t1
            tm["update"] += t3 - t2
        return log_w

    def step(self, controls, scan, resample: bool = True) -> np.ndarray:
        """One step of Fig. 4.2: prediction, weights, map update, resampling."""
        self.predict(controls)
        return self.correct(scan, resample)

    def _resample(self, drawn: np.ndarray) -> None:
        """Particle k becomes the old particle ``drawn[k]``; the maps' tile tables move, no map is copied."""
        drawn = np.asarray(drawn)
        self.store.resample(drawn)
        self.poses = self.poses[drawn]

    @property
    def copies(self) -> int:
        """Tiles copied so far (each ``tile``² cells) because a shared tile was written."""
        return self.store.copied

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
        """The map of particle ``k`` (default: the most likely) as an (H, W, 4) array (a copy)."""
        return self.store.dense(self.best if k is None else int(k))

    def dense_maps(self) -> np.ndarray:
        """All K maps as one (K, H, W, 4) array (a copy)."""
        return self.store.dense()

    def load_maps(self, maps) -> None:
        """Set the K maps (K, H, W, 4) or (K, M, 4), e.g. to start from a known map."""
        self.store.load(maps)


@dataclass
class SlamResult:
    """The outcome of :func:`run_slam`."""

    rule: str
    estimates: np.ndarray        # (T, 3) pose of the highest-weighted particle at every scan
    path: np.ndarray             # (T, 3) the full path of the final most likely particle
    errors: np.ndarray           # (T,) position error of ``estimates`` against the truth
    map: np.ndarray              # (H, W, 4) map of the final most likely particle
    seconds: float
    copies: int                  # tiles copied on write (see TiledMaps)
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
             progress: bool = False, keep: dict | None = None, **options) -> SlamResult:
    """Run evidential FastSLAM over a simulated run (``data_generators.sonar_world.SonarRun``).

    The first scan is taken at the start pose (no prediction); the last step is not resampled, so
    that the most likely particle's map and path are those the last weights refer to. Pass a dict
    as ``keep`` to get the filter itself back in ``keep["filter"]`` (e.g. to inspect its maps).
    """
    n = len(run.scans) if n_scans is None else min(int(n_scans), len(run.scans))
    slam = EvidentialFastSLAM(run.grid, n_particles, rule, rng, start=run.poses[0], mounts=run.mounts, dt=run.dt,
                              **options)
    if keep is not None:
        keep["filter"] = slam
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


def map_from_known_poses(run, rule: str = "conjunctive", n_scans: int | None = None,
                         sonar: SonarModel = SonarModel()) -> np.ndarray:
    """Mapping without localization: the map (H, W, 4) built by the update (4.19) from the *true*
    poses of a simulated run (``run.true_scan_poses``) — the best map the sensor model can give."""
    n = len(run.scans) if n_scans is None else min(int(n_scans), len(run.scans))
    # one particle that is moved to the true pose before every scan; nothing random is drawn
    s = EvidentialFastSLAM(run.grid, 1, rule, np.random.default_rng(0), start=run.poses[0], mounts=run.mounts,
                           sonar=sonar)
    truth = run.true_scan_poses
    for i in range(n):
        s.poses[:] = truth[i]
        s.correct(run.scans[i], resample=False)
    return s.map(0)


def scan_plausibility(m, poses, scan, grid: GridSpec, mounts, rule: str = "conjunctive",
                      sonar: SonarModel = SonarModel()) -> np.ndarray:
    """The importance weight pl(z_t) of one scan (Eq. 4.41–4.49) for each of ``poses`` (n, 3),
    all against the same fixed map ``m`` (H, W, 4) — e.g. to see how sharply a scan localizes."""
    poses = np.atleast_2d(np.asarray(poses, dtype=float))
    n = len(poses)
    s = EvidentialFastSLAM(grid, n, rule, np.random.default_rng(0), mounts=mounts, sonar=sonar)
    s.load_maps(np.broadcast_to(np.asarray(m, dtype=float), (n,) + tuple(grid.shape) + (4,)))
    s.poses[:] = poses
    return s.correct(scan, resample=False)           # weights from the maps before their update


def covered_cells(path, mounts, grid: GridSpec, sonar: SonarModel = SonarModel()) -> np.ndarray:
    """Cells (H, W) that a sonar cone covered from some pose of ``path``: the only cells a map built
    along that path can have changed (all others keep the prior, Eq. 4.23)."""
    seen = np.zeros(grid.n_cells, dtype=bool)
    path = np.asarray(path, dtype=float)
    for a in range(0, len(path), 256):
        c = sonar_cones(path[a:a + 256], mounts, grid, sonar)
        seen[c.cells[c.valid]] = True
    return seen.reshape(grid.shape)
