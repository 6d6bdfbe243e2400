"""Evidential FastSLAM (thesis Sect. 4.3, Fig. 4.2; the factorization of Eq. 4.10 is proved in Sect. A.2).

K particles, each a path hypothesis x_{0:t}^{[k]} and an evidential grid map m[x_{0:t}^{[k]}, z_{0:t}]
(:mod:`ebf.slam.gridmap`). This is the Rao–Blackwellized factorization of Sect. 4.2.1 carried over to
belief functions: the probabilistic posterior over paths and maps factors into a path posterior times
independent cell posteriors (Eq. 4.7–4.8); evidentially, the joint belief on paths × maps has a
*probabilistic* path marginal (Eq. 4.9), which the particles sample, and a map belief per path. The
path posterior follows from the motion model p(x_t | x_{t−1}, u_t) (Eq. 4.11–4.12) and, by Dempster's
rule with the map evidence and the GBT, is proportional to the scan's plausibility given the path and
the earlier scans (Eq. 4.14–4.17, derivation of the importance weight 4.13). One step, for a scan z_t
and the controls since the previous scan:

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
against an independent probabilistic implementation in ``tests/slam/test_fastslam.py``).

Maps are shared until written (:class:`TiledMaps`): the grid is cut into square tiles of
``tile`` × ``tile`` cells, each particle holds a table of tile ids into one pool, and resampling
copies only these tables. A tile is copied when a particle that shares it is about to write into
it — after resampling, a duplicated particle copies the ≈ 60 tiles under its cones, not its whole
map — and all particles start out sharing one prior tile. Paths are not copied either: each step
stores the poses and the parent of every particle, and a path is read back through the parents.

How a step stays fast (K = 100, 8 sonars, 15 cm cells: ≈ 230 000 cone cells): the cells of a cone
come from a table of candidate offsets per direction of its axis (:func:`ebf.slam.sonar_cones`);
each cone ends ``TAIL_SIGMAS`` = 10 σ_z behind its reading, where the cause plausibility is below
e^{−50} and a cell changes neither the weight nor its own masses beyond double-precision rounding;
the K·B cones are processed in groups of similar length, so padding and temporaries stay small;
the weight (closed form of Eq. 4.47–4.49) and the inverse model share the cause plausibilities;
the combination rules run on the four mass channels directly (:func:`ebf.slam.combine_channels`).
That is the ``backend="numpy"`` form, the reference. The default, ``backend="compiled"``
(:mod:`ebf.slam.compiled`), runs the same cones, formulas and copy-on-write as one numba loop over
the K·B cones, cell by cell, without the padded temporaries: 15 ms instead of 44 ms per step in
the setting above; ``tests/slam/test_compiled.py`` checks that both give the same weights and maps
up to rounding and the same trajectories. Everything stays float64, so that conjunctive and Dempster runs with one seed give identical
particle trajectories (their weights agree to rounding, ~10⁻¹⁶, and a resampling draw flips only
if a uniform number falls within that distance of a cumulative weight).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from collections.abc import Iterable
from typing import Any, NamedTuple

from numpy.typing import ArrayLike

import numpy as np

from ..errors import AccuracyError, DogmaticError, EBFError, MassError, ShapeError, TotalConflictError
from .gridmap import (EMPTY, FREE, OCC, RULES, THETA, GridSpec, check_cells, normalize_channels, bayesian_prior_map, combine_channels,
                      pignistic_occupancy, vacuous_map)
from .motion import MotionModel, sample_motion_sequence
from ..samples import RESAMPLING_METHODS, effective_sample_size
from ..samples import resample as resample_weights
from .cones import candidate_table, candidate_widths, checked_mounts, cone_geometry, cone_rows, eight_sonar_mounts, sonar_cones
from . import compiled
from .sonar import (SonarModel, border_discount, cause_plausibility, importance_weight, importance_weight_kernel,
                    inverse_model_kernel)
from ..validation import as_finite_array, check_count, check_index, check_option, check_real, check_rng

#: cones end this many σ_z behind their reading (see EvidentialFastSLAM._weigh_and_update)
TAIL_SIGMAS = 10.0

#: the two implementations of the correction step (:class:`EvidentialFastSLAM` ``backend``)
BACKENDS = ("compiled", "numpy")

__all__ = ["SlamRun", "EvidentialFastSLAM", "TiledMaps", "SlamResult", "run_slam", "slam_repetition",
           "position_errors", "map_accuracy", "covered_cells", "map_from_known_poses", "scan_plausibility",
           "LocalizationProfile", "ProfileVertex", "ProfileGain", "localization_profile", "lineage_counts"]


_CELL = np.dtype((np.void, 32))   # one cell, four float64 masses, as a single item


@dataclass(frozen=True)
class SlamRun:
    """One recorded SLAM run: what a filter needs (odometry and scans) and what its evaluation needs (truth).

    The typed record that crosses from ``data_generators.sonar_world`` (which produces it) into
    :func:`run_slam` and :func:`map_from_known_poses` (which accept it). Its arrays are made
    read-only, so a run can be shared by many filters and workers without being changed.

    Attributes
    ----------
    controls : ndarray (T, 2)
        The odometry u_t = (v, ω) of every control period (what the robot *reports*; with a
        systematic odometry error the true motion differs, see ``data_generators.sonar_world``).
    dt : float
        Control period Δt in seconds (Sect. 4.4.1).
    poses : ndarray (T + 1, 3)
        The true poses (x, y, φ) before and after each control.
    scan_steps : ndarray (N,)
        ``poses[scan_steps[n]]`` is the true pose at scan n; the controls before scan n are
        ``controls[scan_steps[n − 1]:scan_steps[n]]``.
    scans : ndarray (N, B)
        Sonar readings in [0, z_max] (z_max = no echo).
    mounts : ndarray (B,)
        Sonar mount angles relative to the heading.
    truth : ndarray (H, W) of bool
        Ground-truth occupancy of ``grid``.
    grid : GridSpec
    segments : ndarray (S, 4)
        The world's wall segments (x₁, y₁, x₂, y₂).
    z_max : float
        Maximum sonar range (Eq. 4.5), the same constant the simulator and the model use.
    info : dict
        Provenance (world, seed, simulator parameters).

    Raises
    ------
    ShapeError
        If the arrays' shapes do not fit together or hold NaN/inf.
    """

    controls: np.ndarray
    dt: float
    poses: np.ndarray
    scan_steps: np.ndarray
    scans: np.ndarray
    mounts: np.ndarray
    truth: np.ndarray
    grid: GridSpec
    segments: np.ndarray
    z_max: float
    info: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        put = lambda name, value: object.__setattr__(self, name, value)  # noqa: E731 (frozen dataclass)
        controls = as_finite_array(self.controls, "SlamRun.controls", shape=(None, 2))
        poses = as_finite_array(self.poses, "SlamRun.poses", shape=(len(controls) + 1, 3))
        steps = as_finite_array(self.scan_steps, "SlamRun.scan_steps", ndim=1, dtype=np.int64)
        mounts = as_finite_array(self.mounts, "SlamRun.mounts", ndim=1)
        scans = as_finite_array(self.scans, "SlamRun.scans", shape=(len(steps), len(mounts)))
        if not isinstance(self.grid, GridSpec):
            raise ShapeError(f"SlamRun.grid must be a GridSpec, got {type(self.grid).__name__}")
        truth = np.asarray(self.truth)
        if truth.dtype != bool or truth.shape != tuple(self.grid.shape):
            raise ShapeError(f"SlamRun.truth must be a bool array of the grid's shape {tuple(self.grid.shape)}, "
                             f"got {truth.dtype} {truth.shape}")
        if len(steps) and (steps.min() < 0 or steps.max() > len(controls) or np.any(np.diff(steps) < 0)):
            raise ShapeError("SlamRun.scan_steps must be non-decreasing indices into poses")
        put("z_max", check_real(self.z_max, "SlamRun.z_max", low=0, low_open=True))
        put("dt", check_real(self.dt, "SlamRun.dt", low=0, low_open=True))
        if np.any(scans < 0) or np.any(scans > self.z_max):
            raise ShapeError(f"SlamRun.scans must lie in [0, z_max = {self.z_max}]")
        segments = as_finite_array(self.segments, "SlamRun.segments", shape=(None, 4))
        for name, value in (("controls", controls), ("poses", poses), ("scan_steps", steps), ("scans", scans),
                            ("mounts", mounts), ("truth", truth), ("segments", segments)):
            value = np.array(value)          # a private copy, then read-only
            value.setflags(write=False)
            put(name, value)

    @property
    def n_scans(self) -> int:
        """N, the number of scans."""
        return len(self.scans)

    @property
    def true_scan_poses(self) -> np.ndarray:
        """The true pose (N, 3) at every scan."""
        return self.poses[self.scan_steps]

    def odometry_poses(self) -> np.ndarray:
        """Dead reckoning at every scan: the controls integrated by the noise-free motion g (Eq. 4.24).

        Integrated from the true start pose — the baseline a SLAM filter should beat. g turns first
        and then drives, so the heading after control t is φ₀ + Σ_{i≤t} ω_i Δt and the position adds
        v_t Δt along it: two cumulative sums instead of a loop over the controls.

        Returns
        -------
        ndarray (N, 3)
        """
        x0, y0, phi0 = self.poses[0]
        v, w = self.controls[:, 0], self.controls[:, 1]
        phi = phi0 + np.concatenate(([0.0], np.cumsum(w * self.dt)))
        x = x0 + np.concatenate(([0.0], np.cumsum(np.cos(phi[1:]) * v * self.dt)))
        y = y0 + np.concatenate(([0.0], np.cumsum(np.sin(phi[1:]) * v * self.dt)))
        return np.column_stack((x, y, phi))[self.scan_steps]

    def controls_before(self, n: int) -> np.ndarray:
        """The controls (T_n, 2) between scan n − 1 and scan n (none for n = 0).

        Raises
        ------
        SubsetError
            If ``n`` is not a scan index.
        """
        n = int(check_index(n, self.n_scans, "n"))
        if n == 0:
            return self.controls[:0]
        return self.controls[self.scan_steps[n - 1]:self.scan_steps[n]]

    def truncated(self, n_scans: int) -> "SlamRun":
        """The first ``n_scans`` scans of the run (1 ≤ n_scans ≤ N).

        Raises
        ------
        EBFError
            If ``n_scans`` is not an integer in [1, N].
        """
        n_scans = check_count(n_scans, "n_scans", 1)
        if n_scans > self.n_scans:
            raise EBFError(f"the run has {self.n_scans} scans; cannot keep {n_scans}")
        last = self.scan_steps[n_scans - 1]
        return SlamRun(self.controls[:last], self.dt, self.poses[:last + 1], self.scan_steps[:n_scans],
                       self.scans[:n_scans], self.mounts, self.truth, self.grid, self.segments, self.z_max,
                       dict(self.info, truncated_to=n_scans))

    def save(self, path) -> None:
        """Write the run to ``path`` as a compressed .npz (read back by ``data_generators.sonar_world.load_run``)."""
        np.savez_compressed(path, controls=self.controls, dt=self.dt, poses=self.poses, scan_steps=self.scan_steps,
                            scans=self.scans, mounts=self.mounts, truth=self.truth, grid_shape=np.array(self.grid.shape),
                            resolution=self.grid.resolution, origin=np.array(self.grid.origin), segments=self.segments,
                            z_max=self.z_max, info=np.array(repr(self.info)))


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

    def __init__(self, grid: GridSpec, n_maps: int, prior: ArrayLike, tile: int = 8):
        if not isinstance(grid, GridSpec):
            raise EBFError(f"grid must be a GridSpec, got {type(grid).__name__}")
        tile = check_count(tile, "tile", 1)
        prior = check_cells(as_finite_array(prior, "prior"), "prior")
        if prior.shape != (4,):
            raise ShapeError(f"prior must be one cell (4,), got shape {prior.shape}")
        self.grid, self.K, self.tile = grid, check_count(n_maps, "n_maps", 1), tile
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

    def grow(self, n: int) -> None:
        """Make sure at least ``n`` tiles of the pool are free (if it must grow, it at least doubles)."""
        free = int(np.sum(self.ref == 0))
        if free >= n:
            return
        old = len(self.pool)
        size = max(2 * old, old + n - free)
        pool = np.empty((size,) + self.pool.shape[1:])
        pool[:old] = self.pool
        self.pool = pool
        self.ref = np.concatenate((self.ref, np.zeros(size - old, dtype=self.ref.dtype)))

    def _allocate(self, n: int) -> np.ndarray:
        self.grow(n)
        return np.flatnonzero(self.ref == 0)[:n]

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
    K : int
        Number of particles K.
    rule : str
        Map update rule, one of :data:`ebf.slam.gridmap.RULES`.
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
        speed setting of the numpy backend only: the results do not depend on it).
    backend : {"compiled", "numpy"}
        How the correction step is computed: one compiled loop over the cones
        (:mod:`ebf.slam.compiled`, numba; the default, about three times faster) or the vectorised
        numpy kernels of :mod:`ebf.slam.cones`, :mod:`ebf.slam.sonar` and :mod:`ebf.slam.gridmap`
        (the reference). Both compute the same formulas; they differ by rounding (~10⁻¹⁵), so
        their trajectories agree until a resampling draw falls within that distance of a
        cumulative weight.
    """

    def __init__(self, grid: GridSpec, K: int, rule: str, rng: np.random.Generator, start: ArrayLike = (0.0, 0.0, 0.0),
                 mounts: ArrayLike | None = None, sonar: SonarModel = SonarModel(), motion: MotionModel = MotionModel(), dt: float = 0.015,
                 resampling: str = "multinomial", ess_threshold: float | None = None, tile: int = 8,
                 chunk_cells: int = 16384, backend: str = "compiled"):
        check_option(rule, RULES, "rule")
        check_rng(rng)
        K = check_count(K, "K (the number of particles)", 1)
        check_option(resampling, RESAMPLING_METHODS, "resampling")
        if ess_threshold is not None:
            ess_threshold = check_real(ess_threshold, "ess_threshold", low=0, high=1, low_open=True)
        if not isinstance(sonar, SonarModel) or not isinstance(motion, MotionModel):
            raise EBFError("sonar and motion must be a SonarModel and a MotionModel")
        if not isinstance(grid, GridSpec):
            raise EBFError(f"grid must be a GridSpec, got {type(grid).__name__}")
        start = as_finite_array(start, "start pose", shape=(3,))
        if mounts is not None:
            mounts = as_finite_array(mounts, "mounts", ndim=1)
        self.grid, self.K, self.rule, self.rng = grid, K, rule, rng
        self.mounts = checked_mounts(eight_sonar_mounts() if mounts is None else mounts, sonar)
        self.sonar, self.motion = sonar, motion
        self.dt = check_real(dt, "dt", low=0, low_open=True)
        self.resampling, self.ess_threshold = resampling, ess_threshold
        prior = bayesian_prior_map(1)[0] if rule == "bayesian" else vacuous_map(1)[0]
        self.store = TiledMaps(grid, self.K, prior, check_count(tile, "tile", 1))
        self.chunk_cells = check_count(chunk_cells, "chunk_cells", 1)
        self.backend = check_option(backend, BACKENDS, "backend")
        self.poses = np.tile(start, (self.K, 1))
        self.log_weights = np.zeros(self.K)
        self.history_poses = [self.poses.copy()]
        self.history_parents = [np.arange(self.K)]
        self.last_weights = np.full(self.K, 1.0 / self.K)
        #: per corrected scan: spread (std) of the scan's log-weights, ESS of the accumulated weights
        #: before resampling, and how many distinct particles the resampling kept (K if not resampled)
        self.diagnostics: dict[str, list] = {"log_weight_spread": [], "ess": [], "survivors": []}
        #: seconds spent per part of the step; the numpy backend also splits "correct" into "cones",
        #: "weights" and "update"
        self.timings = {"predict": 0.0, "correct": 0.0, "resample": 0.0}
        if self.backend == "numpy":
            self.timings.update(cones=0.0, weights=0.0, update=0.0)

    # -- the four steps --------------------------------------------------------------------------
    def predict(self, controls) -> None:
        """Prediction (Eq. 4.12): move every particle through the controls since the last scan.

        Parameters
        ----------
        controls : array_like (T, 2)
            The controls u = (v, ω) since the last scan, one row per control period ``dt``
            (T may be 0).

        Raises
        ------
        ShapeError
            If ``controls`` is not a finite (T, 2) array (a (2, 3) array is not read as (3, 2)).
        """
        controls = as_finite_array(controls, "controls", shape=(None, 2))
        t0 = time.perf_counter()
        try:
            self.poses = sample_motion_sequence(self.poses, controls, self.dt, self.motion, self.rng)
        except ShapeError:
            raise ShapeError("the controls drove the poses out of the floating-point range; check their units") from None
        self.timings["predict"] += time.perf_counter() - t0

    def correct(self, scan, resample: bool = True) -> np.ndarray:
        """Weights (4.13) from the current maps, map update (4.19), then resampling (Fig. 4.2 lines 4–12).

        Parameters
        ----------
        scan : array_like (B,)
            One reading per sonar, in [0, ∞); readings beyond z_max are read as z_max (no echo).
        resample : bool
            Whether this step may resample (always, or when ESS < ess_threshold·K).

        Returns
        -------
        ndarray (K,)
            The step's importance weights pl(z_t) of Eq. (4.41) (not normalized).

        Raises
        ------
        ShapeError
            If the scan has not one finite, non-negative reading per sonar.
        """
        z = as_finite_array(scan, "scan", shape=self.mounts.shape)
        if np.any(z < 0):
            raise ShapeError("sonar readings must be non-negative")
        t2 = time.perf_counter()
        z = np.minimum(z, self.sonar.z_max)
        log_w = self._weigh_and_update(z) if self.backend == "numpy" else self._weigh_and_update_compiled(z)
        t3 = time.perf_counter()
        self.timings["correct"] += t3 - t2
        self.log_weights = self.log_weights + log_w
        w = np.exp(self.log_weights - self.log_weights.max())
        self.last_weights = w / w.sum()
        ess = float(effective_sample_size(w))
        parents = np.arange(self.K)
        if resample and (self.ess_threshold is None or ess < self.ess_threshold * self.K):
            parents = resample_weights(w, self.K, self.rng, self.resampling)
            self._resample(parents)
            self.log_weights = np.zeros(self.K)
        self.history_poses.append(self.poses.copy())
        self.history_parents.append(parents)
        d = self.diagnostics
        d["log_weight_spread"].append(float(np.std(log_w)))
        d["ess"].append(ess)
        d["survivors"].append(int(len(np.unique(parents))))
        t4 = time.perf_counter()
        self.timings["resample"] += t4 - t3
        return np.exp(log_w)

    def _cone_ranges(self, z) -> np.ndarray:
        """Where each beam's cone ends: z_max for no echo, else ``TAIL_SIGMAS`` σ_z behind the reading."""
        sonar = self.sonar
        return np.where(z >= sonar.z_max, sonar.z_max, z + TAIL_SIGMAS * sonar.sigma_z)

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
        until = self._cone_ranges(z)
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
                _, no, nf, nt = normalize_channels((e, o, f, t), "vacuous", check=False)  # Sect. 4.4.2; own map
            else:                                                                 # m(∅) = 0 already
                no, nf, nt = o, f, t
            w = importance_weight_kernel(zg, l, no, nf, nt, sonar)                          # (4.42)–(4.49)
            log_w += np.bincount(k, weights=np.log(w), minlength=K)               # (4.41)
            t2 = time.perf_counter()
            scale = 1 - border_discount(bearing, sonar)                           # Fig. 4.7
            occ, free = inverse_model_kernel(zg, l, sonar, scale)                      # (4.50)–(4.65)
            theta = 1 - occ - free
            np.clip(theta, 0.0, 1.0, out=theta)
            new = combine_channels((e, o, f, t), (0.0, occ, free, theta), self.rule, check=(False, True))  # (4.19)
            out = np.empty(rows.shape + (4,))
            out[..., EMPTY], out[..., OCC], out[..., FREE], out[..., THETA] = new
            np.put(store.pool_rows, rows, out.view(_CELL).reshape(rows.shape))
            store.reset_scratch()                                                 # the padding wrote there
            t3 = time.perf_counter()
            tm["cones"] += t1 - t0
            tm["weights"] += t2 - t1
            tm["update"] += t3 - t2
        return log_w

    def _weigh_and_update_compiled(self, z) -> np.ndarray:
        """:meth:`_weigh_and_update` as one compiled loop over the K·B cones (:mod:`ebf.slam.compiled`).

        The same cones (cut ``TAIL_SIGMAS`` σ_z behind the reading), weights and map update; the
        tiles a map shares are copied inside the loop just before the map writes them. The pool of
        tiles grows here, between calls, whenever fewer free slots are left than one cone can need.
        """
        sonar, store, grid = self.sonar, self.store, self.grid
        res = float(grid.resolution)
        cells = np.floor((self.poses[:, :2] - np.asarray(grid.origin, dtype=float)) / res)
        if np.abs(cells).max() > 2 ** 30:
            raise ShapeError("a pose lies more than 2^30 cells away from the grid; check the poses' units")
        table = candidate_table(res, float(sonar.z_max), float(sonar.half_angle))
        until = self._cone_ranges(z)
        H, W = grid.shape
        T = store.tile
        reach = int(np.ceil((sonar.z_max + res / np.sqrt(2.0)) / res)) + 1
        per_cone = min(store.n_tiles, (-(-(2 * reach + 1) // T) + 1) ** 2)
        log_w = np.zeros(self.K)
        start, status = 0, compiled.OK
        while True:
            free = np.flatnonzero(store.ref == 0)
            if len(free) < per_cone:
                store.grow(per_cone + self.K * len(self.mounts))
                free = np.flatnonzero(store.ref == 0)
            start, used, status = compiled.correct_cones(
                start, self.poses, self.mounts, z, until, table.dx, table.dy, table.dr, table.dc, table.distance,
                res, float(grid.origin[0]), float(grid.origin[1]), H, W, T, store.cell_tile, store.cell_offset, store.n_tiles,
                store._table_ext, store.ref, store.pool.reshape(-1, 4), free, 0, per_cone, float(sonar.sigma_z),
                float(sonar.eps_r), float(sonar.z_max), float(sonar.pi_c), sonar.cause_prior == "arc",
                float(sonar.half_angle), float(sonar.border_start), float(sonar.border_discount),
                compiled.RULE_CODES[self.rule], log_w)
            store.copied += used
            if status != compiled.OK or start == self.K * len(self.mounts):
                break
        if status != compiled.OK:
            raise _RULE_FAILURES[status](self.rule)
        return log_w

    def step(self, controls, scan, resample: bool = True) -> np.ndarray:
        """One step of Fig. 4.2: :meth:`predict`, then :meth:`correct` (weights, map update, resampling).

        Parameters
        ----------
        controls : array_like (T, 2)
            Controls since the last scan.
        scan : array_like (B,)
            The scan.
        resample : bool
            Whether the step may resample.

        Returns
        -------
        ndarray (K,)
            The step's importance weights (Eq. 4.41).
        """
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

    def _slot(self, k) -> int:
        return self.best if k is None else int(check_index(k, self.K, "particle k"))

    def path(self, k: int | None = None) -> np.ndarray:
        """The path x_{0:t} (t + 1, 3) of particle ``k`` (default: the most likely), read back through the parents.

        Raises
        ------
        SubsetError
            If ``k`` is not in [0, K).
        """
        k = self._slot(k)
        out = np.empty((len(self.history_poses), 3))
        for t in range(len(self.history_poses) - 1, -1, -1):
            out[t] = self.history_poses[t][k]
            k = int(self.history_parents[t][k])
        return out

    def map(self, k: int | None = None) -> np.ndarray:
        """The map of particle ``k`` (default: the most likely) as an (H, W, 4) array (a copy).

        Raises
        ------
        SubsetError
            If ``k`` is not in [0, K).
        """
        return self.store.dense(self._slot(k))

    def dense_maps(self) -> np.ndarray:
        """All K maps as one (K, H, W, 4) array (a copy)."""
        return self.store.dense()

    def load_maps(self, maps) -> None:
        """Set the K maps (K, H, W, 4) or (K, M, 4), e.g. to start from a known map."""
        self.store.load(maps)


@dataclass
class SlamResult:
    """The outcome of :func:`run_slam`.

    Attributes
    ----------
    rule : str
        The map-update rule.
    estimates : ndarray (N, 3)
        Pose of the highest-weighted particle at every scan (its weight from that scan).
    path : ndarray (N, 3)
        The full path of the final most likely particle.
    errors : ndarray (N,)
        Position error of ``estimates`` against the true poses (Fig. 4.10, 4.13).
    map : ndarray (H, W, 4)
        Map of the final most likely particle.
    seconds : float
        Wall time of the filter loop.
    copies : int
        Tiles copied on write (see :class:`TiledMaps`).
    timings : dict
        Seconds spent in each part of the step.
    log_weight_spread, ess, survivors : ndarray (N,)
        Per scan: the standard deviation of the scan's log-weights over the particles, the ESS
        1/Σw̄² of the accumulated weights before resampling, and how many distinct particles the
        resampling kept (the localization diagnostic of the filter).
    lineages : ndarray (N,)
        ``lineages[t]``: how many distinct particles of scan t are ancestors of the final particle
        set (path degeneracy; see :func:`lineage_counts`).
    """

    rule: str
    estimates: np.ndarray
    path: np.ndarray
    errors: np.ndarray
    map: np.ndarray
    seconds: float
    copies: int
    timings: dict = field(default_factory=dict)
    log_weight_spread: np.ndarray = field(default_factory=lambda: np.zeros(0))
    ess: np.ndarray = field(default_factory=lambda: np.zeros(0))
    survivors: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    lineages: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))

    def __post_init__(self) -> None:
        check_option(self.rule, RULES, "SlamResult.rule")
        errors = as_finite_array(self.errors, "SlamResult.errors", ndim=1)
        as_finite_array(self.estimates, "SlamResult.estimates", shape=(len(errors), 3))
        as_finite_array(self.path, "SlamResult.path", ndim=2)
        check_cells(as_finite_array(self.map, "SlamResult.map"), "SlamResult.map")


def position_errors(true_poses: ArrayLike, estimates: ArrayLike) -> np.ndarray:
    """Euclidean position errors ‖x_true − x̂‖ per time step (Fig. 4.10, 4.13).

    Parameters
    ----------
    true_poses, estimates : array_like (..., 2) or (..., 3)
        Poses (x, y[, φ]); they broadcast against each other (e.g. (T, 1, 3) against (T, n, 3)).

    Returns
    -------
    ndarray (...)

    Raises
    ------
    ShapeError
        NaN/inf poses, fewer than two coordinates, or shapes that do not broadcast.
    """
    t = as_finite_array(true_poses, "true_poses")
    e = as_finite_array(estimates, "estimates")
    if t.ndim < 1 or e.ndim < 1 or t.shape[-1] < 2 or e.shape[-1] < 2:
        raise ShapeError(f"poses need (x, y) on their last axis, got shapes {t.shape} and {e.shape}")
    try:
        return np.hypot(t[..., 0] - e[..., 0], t[..., 1] - e[..., 1])
    except ValueError:
        raise ShapeError(f"true_poses {t.shape} and estimates {e.shape} do not broadcast") from None


def map_accuracy(m: ArrayLike, truth: ArrayLike, rule: str = "conjunctive") -> dict:
    """Quality of a map against the ground-truth occupancy on the cells it has observed.

    Observed cells are those that differ from the prior (vacuous; P(o) = 0.5 for ``"bayesian"``).
    A cell is predicted occupied when its pignistic occupancy exceeds 0.5.

    Parameters
    ----------
    m : array_like (H, W, 4)
        The map.
    truth : array_like (H, W) of bool
        Ground-truth occupancy.
    rule : str
        The map's rule (it decides what the prior looks like).

    Returns
    -------
    dict
        ``accuracy``, ``balanced_accuracy`` (mean of the rates on occupied and on free cells),
        ``occupied_hit_rate``, ``free_hit_rate`` and ``observed_cells``.

    Raises
    ------
    EBFError
        Invalid masses (MassError), a truth of another shape or dtype (ShapeError), an unknown
        rule (OptionError), or a map that has observed no occupied or no free cell (the rates are
        then undefined).
    """
    check_option(rule, RULES, "rule")
    m = check_cells(as_finite_array(m, "map"), "map")
    truth = np.asarray(truth)
    if truth.dtype != bool or truth.shape != m.shape[:-1]:
        raise ShapeError(f"truth must be a bool array of shape {m.shape[:-1]}, got {truth.dtype} {truth.shape}")
    p = pignistic_occupancy(m)
    observed = (np.abs(p - 0.5) > 1e-12) if rule == "bayesian" else (m[..., THETA] < 1 - 1e-12)
    pred = p > 0.5
    t, q = truth[observed], pred[observed]
    if not (t.any() and (~t).any()):
        raise EBFError("the map has observed no occupied or no free cell of the truth; its hit rates are undefined")
    tpr, tnr = float(np.mean(q[t])), float(np.mean(~q[~t]))
    return {"accuracy": float(np.mean(q == t)), "balanced_accuracy": 0.5 * (tpr + tnr),
            "occupied_hit_rate": tpr, "free_hit_rate": tnr, "observed_cells": int(observed.sum())}


def _total_conflict(rule: str) -> EBFError:
    return TotalConflictError(f"the {rule} map update met a cell in total conflict (m(∅) = 1), where the normalized "
                              "rule is undefined; use the conjunctive rule")


def _dogmatic(rule: str) -> EBFError:
    return DogmaticError("the cautious rule needs non-dogmatic cells (m(Θ) > 0); the map or the inverse model has a "
                         "cell with m(Θ) = 0 (keep SonarModel.eps_r > 0)")


def _overflow(rule: str) -> EBFError:
    return AccuracyError("the cautious rule: a conjunctive weight w(∅) = q(o) q(¬o) / m(Θ) overflows "
                         "(m(Θ) below ~1e-308); discount the cells first")


def _not_normalized(rule: str) -> EBFError:
    return MassError("Dubois and Prade's rule (Eq. 2.44) is defined for normalized cells, but the map has m(∅) > 0")


_RULE_FAILURES = {compiled.TOTAL_CONFLICT: _total_conflict, compiled.DOGMATIC: _dogmatic,
                  compiled.OVERFLOW: _overflow, compiled.NOT_NORMALIZED: _not_normalized}


def _checked_run(run) -> SlamRun:
    if not isinstance(run, SlamRun):
        raise EBFError(f"run must be an ebf.slam.SlamRun (made by data_generators.sonar_world.simulate), "
                       f"got {type(run).__name__}")
    return run


def _scan_count(run: SlamRun, n_scans) -> int:
    if n_scans is None:
        return run.n_scans
    return min(check_count(n_scans, "n_scans", 1), run.n_scans)


def run_slam(run: SlamRun, K: int, rule: str, rng: np.random.Generator, n_scans: int | None = None,
             progress: bool = False, keep: dict | None = None, **options: Any) -> SlamResult:
    """Run evidential FastSLAM (Fig. 4.2) over a recorded run.

    The first scan is taken at the start pose (no prediction); the last step is not resampled, so
    that the most likely particle's map and path are those the last weights refer to.

    Parameters
    ----------
    run : SlamRun
        The run (``data_generators.sonar_world.simulate``); the filter sees its controls, scans,
        mounts, Δt and start pose only.
    K : int
        K ≥ 1.
    rule : str
        Map-update rule (:data:`ebf.slam.RULES`).
    rng : numpy.random.Generator
    n_scans : int, optional
        Use only the first ``n_scans`` scans (at least 1).
    progress : bool
        Show a tqdm progress bar.
    keep : dict, optional
        If given, ``keep["filter"]`` receives the filter (e.g. to inspect its maps).
    **options
        Passed to :class:`EvidentialFastSLAM` (sonar, motion, resampling, ess_threshold, ...).

    Returns
    -------
    SlamResult

    Raises
    ------
    EBFError
        If ``run`` is not a :class:`SlamRun`, ``n_scans`` is not a positive integer, or an option
        is invalid (the filter's own checks).
    """
    run = _checked_run(run)
    n = _scan_count(run, n_scans)
    slam = EvidentialFastSLAM(run.grid, K, rule, rng, start=run.poses[0], mounts=run.mounts, dt=run.dt,
                              **options)
    if slam.sonar.z_max != run.z_max:
        raise EBFError(f"the sonar model's z_max ({slam.sonar.z_max}) differs from the run's ({run.z_max}); "
                       "readings of z_max mean 'no echo', so they must agree")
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
    d = slam.diagnostics
    return SlamResult(rule, est, slam.path(), position_errors(truth, est), slam.map(), seconds, slam.copies,
                      dict(slam.timings), np.array(d["log_weight_spread"]), np.array(d["ess"]),
                      np.array(d["survivors"]), lineage_counts(slam)[1:])


def slam_repetition(run: SlamRun, K: int, rule: str, seed: int, n_scans: int | None = None,
                    **options: Any) -> SlamResult:
    """One repetition of an experiment: :func:`run_slam` with ``np.random.default_rng(seed)``.

    A module-level function, so that :func:`ebf.run_repetitions` can send it to a process pool;
    the run's seed is an argument, so the result does not depend on the worker (Fig. 4.13's runs ×
    rules).

    Parameters
    ----------
    run, K, rule, n_scans, **options
        As for :func:`run_slam`.
    seed : int
        Seed of the filter's generator.

    Returns
    -------
    SlamResult

    Raises
    ------
    EBFError
        As :func:`run_slam`; also if ``seed`` is not a non-negative integer.

    Examples
    --------
    >>> import ebf  # doctest: +SKIP
    >>> ebf.run_repetitions(ebf.slam.slam_repetition, [(run, 10, "conjunctive", s) for s in range(4)])  # doctest: +SKIP
    """
    return run_slam(run, K, rule, np.random.default_rng(check_count(seed, "seed", 0)), n_scans, **options)


def lineage_counts(slam: EvidentialFastSLAM) -> np.ndarray:
    """For each step t, how many distinct particles of step t are ancestors of today's K particles.

    Read back through the stored parents; ``out[-1]`` is the number of distinct current particles
    (K), and a count of 1 at t means that all paths agree up to t (path degeneracy, which per-step
    resampling causes when the weights hardly differ).

    Parameters
    ----------
    slam : EvidentialFastSLAM

    Returns
    -------
    ndarray (t + 1,) of int
    """
    if not isinstance(slam, EvidentialFastSLAM):
        raise EBFError(f"lineage_counts needs an EvidentialFastSLAM, got {type(slam).__name__}")
    alive = np.arange(slam.K)
    out = np.empty(len(slam.history_parents), dtype=np.int64)
    for t in range(len(slam.history_parents) - 1, -1, -1):
        alive = np.unique(alive)
        out[t] = len(alive)
        alive = slam.history_parents[t][alive]
    return out


def map_from_known_poses(run: SlamRun, rule: str = "conjunctive", n_scans: int | None = None,
                         sonar: SonarModel | None = None) -> np.ndarray:
    """Mapping without localization: the map built by the update (4.19) from the *true* poses.

    The best map the sensor model can give from the run's scans (``run.true_scan_poses``).

    Parameters
    ----------
    run : SlamRun
    rule : str
        Map-update rule.
    n_scans : int, optional
        Use the first ``n_scans`` scans (at least 1).
    sonar : SonarModel, optional
        The sensor model (default: ``SonarModel(z_max=run.z_max)``).

    Returns
    -------
    ndarray (H, W, 4)

    Raises
    ------
    EBFError
        If ``run`` is not a :class:`SlamRun`, ``n_scans`` is invalid, or the model's z_max differs
        from the run's.
    """
    run = _checked_run(run)
    n = _scan_count(run, n_scans)
    sonar = SonarModel(z_max=run.z_max) if sonar is None else sonar
    if not isinstance(sonar, SonarModel) or sonar.z_max != run.z_max:
        raise EBFError("sonar must be a SonarModel with the run's z_max")
    # one particle that is moved to the true pose before every scan; nothing random is drawn
    s = EvidentialFastSLAM(run.grid, 1, rule, np.random.default_rng(0), start=run.poses[0], mounts=run.mounts,
                           sonar=sonar)
    truth = run.true_scan_poses
    for i in range(n):
        s.poses[:] = truth[i]
        s.correct(run.scans[i], resample=False)
    return s.map(0)


def scan_plausibility(m: ArrayLike, poses: ArrayLike, scan: ArrayLike, grid: GridSpec, mounts: ArrayLike, rule: str = "conjunctive",
                      sonar: SonarModel = SonarModel()) -> np.ndarray:
    """The importance weight pl(z_t) of one scan (Eq. 4.41–4.49) for each of ``poses``, against one fixed map.

    Parameters
    ----------
    m : array_like (H, W, 4)
        The map (cells as in :mod:`ebf.slam.gridmap`).
    poses : array_like (n, 3)
        Candidate poses.
    scan : array_like (B,)
        One reading per sonar.
    grid : GridSpec
    mounts : array_like (B,)
    rule : str
        The rule whose normalization applies (conflict is normalized away for the conjunctive and
        cautious maps, Sect. 4.4.2).
    sonar : SonarModel

    Returns
    -------
    ndarray (n,)
        pl(z_t) from each pose (not normalized) — e.g. to see how sharply a scan localizes.

    Raises
    ------
    ShapeError
        If the map does not have the grid's shape or ``poses`` is not a finite (n, 3) array.
    """
    poses = as_finite_array(np.atleast_2d(np.asarray(poses)), "poses", shape=(None, 3))
    if not isinstance(grid, GridSpec):
        raise EBFError(f"grid must be a GridSpec, got {type(grid).__name__}")
    m = as_finite_array(m, "map", shape=tuple(grid.shape) + (4,))
    check_option(rule, RULES, "rule")
    if not isinstance(sonar, SonarModel):
        raise EBFError(f"sonar must be a SonarModel, got {type(sonar).__name__}")
    mounts = checked_mounts(as_finite_array(mounts, "mounts", ndim=1), sonar)
    z = as_finite_array(scan, "scan", shape=mounts.shape)
    if np.any(z < 0):
        raise ShapeError("sonar readings must be non-negative")
    z = np.minimum(z, sonar.z_max)
    out = np.empty(len(poses))
    flat = m.reshape(-1, 4)
    for a in range(0, len(poses), 64):                # the cones of 64 poses at a time, against the one map
        c = sonar_cones(poses[a:a + 64], mounts, grid, sonar)
        cells = flat[c.cells]                            # padding reads cell 0; the mask makes it vacuous
        w = importance_weight(np.broadcast_to(z, c.cells.shape[:2]), cells, c.mu, sonar, c.valid)   # (4.42)–(4.49)
        out[a:a + 64] = w.prod(axis=1)                   # (4.41)
    return out


class LocalizationProfile(NamedTuple):
    """Log-weights of scans from shifted poses against a map built from the true poses (:func:`localization_profile`).

    Attributes
    ----------
    offsets : ndarray (O,)
        Position offsets in metres.
    angles : ndarray (A,)
        Heading offsets in radians.
    x, y : ndarray (n_scans, O)
        log pl(z_t) (Eq. 4.41) from the true pose shifted by each offset along x, along y, minus
        its value at the true pose.
    heading : ndarray (n_scans, A)
        The same for the pose turned by each angle.
    scans : ndarray (n_scans,)
        Indices of the probed scans.
    """

    offsets: np.ndarray
    angles: np.ndarray
    x: np.ndarray
    y: np.ndarray
    heading: np.ndarray
    scans: np.ndarray

    def mean(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The profiles averaged over the scans: (x, y, heading)."""
        return self.x.mean(axis=0), self.y.mean(axis=0), self.heading.mean(axis=0)

    def peaks(self) -> tuple[float, float, float]:
        """Where the averaged profiles peak: (x offset in m, y offset in m, heading offset in rad).

        The grid point of the largest mean; on a flat top (a heading profile often is within ±1–2°)
        it jumps between neighbours from one set of scans to the next — :meth:`vertices` is the
        stable estimate.
        """
        mx, my, mh = self.mean()
        return float(self.offsets[np.argmax(mx)]), float(self.offsets[np.argmax(my)]), float(self.angles[np.argmax(mh)])

    def _axes(self):
        return ((self.x, self.offsets), (self.y, self.offsets), (self.heading, self.angles))

    def vertices(self) -> tuple["ProfileVertex", "ProfileVertex", "ProfileVertex"]:
        """The vertex of a least-squares parabola through each averaged profile, with its jackknife standard error.

        One vertex per axis (x and y in metres, heading in radians; clipped to the offset range).
        The standard error is the
        delete-one-scan jackknife over the probed scans (it needs at least two). A profile whose
        parabola does not open downwards has no peak: ``concave`` is False and the vertex is the
        parabola's largest value on the offset range (an end point).

        Returns
        -------
        tuple of three ProfileVertex
            For x, y and heading.

        Raises
        ------
        EBFError
            Fewer than two scans, or fewer than three offsets on an axis.
        """
        n = len(self.scans)
        if n < 2:
            raise EBFError("the jackknife needs at least two probed scans")
        out = []
        for rows, at in self._axes():
            if len(at) < 3:
                raise EBFError("a parabola needs at least three offsets per axis")
            full, concave = _parabola_vertex(at, rows.mean(axis=0))
            loo = np.array([_parabola_vertex(at, (rows.sum(axis=0) - r) / (n - 1))[0] for r in rows])
            se = float(np.sqrt((n - 1) / n * np.sum((loo - loo.mean()) ** 2)))
            out.append(ProfileVertex(full, se, concave))
        return tuple(out)

    def gains(self) -> tuple["ProfileGain", "ProfileGain", "ProfileGain"]:
        """Per axis: the offset with the largest mean log-weight, how much it beats the truth, and the paired SE.

        The gain is the mean over the scans of log pl(z) at that offset minus at zero offset; its
        standard error is that of the paired differences. A model that agrees with the simulator
        has no offset that beats the truth by several standard errors (the offset is chosen as the
        best of many, so a gain of about two standard errors is expected by chance alone).

        Returns
        -------
        tuple of three ProfileGain
            For x, y and heading.

        Raises
        ------
        EBFError
            Fewer than two scans.
        """
        n = len(self.scans)
        if n < 2:
            raise EBFError("a standard error needs at least two probed scans")
        out = []
        for rows, at in self._axes():
            best = int(np.argmax(rows.mean(axis=0)))
            d = rows[:, best]                     # the rows are already relative to zero offset
            out.append(ProfileGain(float(at[best]), float(d.mean()), float(d.std(ddof=1) / np.sqrt(n))))
        return tuple(out)


class ProfileVertex(NamedTuple):
    """The fitted peak of one averaged localization profile (:meth:`LocalizationProfile.vertices`).

    Attributes
    ----------
    vertex : float
        Offset of the parabola's vertex (m or rad), or of its largest value on the range if not ``concave``.
    se : float
        Its delete-one-scan jackknife standard error.
    concave : bool
        Whether the fitted parabola opens downwards.
    """

    vertex: float
    se: float
    concave: bool


class ProfileGain(NamedTuple):
    """How much the best offset of one profile beats the true pose (:meth:`LocalizationProfile.gains`).

    Attributes
    ----------
    offset : float
        The offset (m or rad) with the largest mean log-weight.
    gain : float
        Mean over the scans of its log-weight minus the true pose's (≥ 0).
    se : float
        Standard error of that paired mean.
    """

    offset: float
    gain: float
    se: float


def _parabola_vertex(at: np.ndarray, values: np.ndarray) -> tuple[float, bool]:
    a, b, _ = np.polyfit(at, values, 2)
    if a < 0:
        return float(np.clip(-b / (2 * a), at.min(), at.max())), True
    ends = np.array([at.min(), at.max()])
    return float(ends[np.argmax(np.polyval((a, b, 0.0), ends))]), False


def localization_profile(run: SlamRun, i_map: int, probe: Iterable[int], offsets: ArrayLike | None = None,
                         angles: ArrayLike | None = None, rule: str = "conjunctive",
                         sonar: SonarModel | None = None) -> LocalizationProfile:
    """The localization diagnostic: how a scan's weight changes when the pose is shifted.

    The map is built from the true poses of scans 0 … i_map − 1 (:func:`map_from_known_poses`);
    each probed scan is then weighted (Eq. 4.41–4.49) from its true pose shifted along x, along y,
    and turned. Where model and simulator agree, the profiles averaged over the scans peak at zero
    offset; how much they drop within a few centimetres or degrees says how strongly one scan can
    separate the particles of one step.

    Parameters
    ----------
    run : SlamRun
    i_map : int
        Number of scans the map is built from (≥ 1).
    probe : iterable of int
        Indices of the scans to weigh (not used for the map: each must be ≥ i_map).
    offsets : array_like, optional
        Position offsets in metres (default ±0.6 m in 5 cm steps).
    angles : array_like, optional
        Heading offsets in radians (default ±10° in 1° steps).
    rule : str
    sonar : SonarModel, optional
        Default ``SonarModel(z_max=run.z_max)``.

    Returns
    -------
    LocalizationProfile

    Raises
    ------
    EBFError
        Invalid run, indices (SubsetError), or offsets that do not contain 0 (ShapeError).
    """
    run = _checked_run(run)
    i_map = check_count(i_map, "i_map", 1)
    probe = check_index(np.atleast_1d(np.asarray(list(probe) if not np.isscalar(probe) else probe)),
                        run.n_scans, "probe")
    if probe.size == 0 or probe.min() < i_map:
        raise EBFError(f"probe scans must be given and come after the {i_map} mapped scans")
    offsets = np.round(np.arange(-0.6, 0.6001, 0.05), 10) if offsets is None else offsets
    angles = np.deg2rad(np.arange(-10, 11, 1.0)) if angles is None else angles
    offsets = as_finite_array(offsets, "offsets", ndim=1)
    angles = as_finite_array(angles, "angles", ndim=1)
    if not (np.any(offsets == 0) and np.any(angles == 0)):
        raise ShapeError("offsets and angles must contain 0 (the true pose)")
    sonar = SonarModel(z_max=run.z_max) if sonar is None else sonar
    known = map_from_known_poses(run, rule, n_scans=i_map, sonar=sonar)
    truth = run.true_scan_poses
    O, A = len(offsets), len(angles)
    out = np.empty((3, len(probe), max(O, A)))
    for j, i in enumerate(probe):
        p = np.repeat(truth[i][None], 2 * O + A, axis=0)
        p[:O, 0] += offsets
        p[O:2 * O, 1] += offsets
        p[2 * O:, 2] += angles
        logw = np.log(scan_plausibility(known, p, run.scans[i], run.grid, run.mounts, rule, sonar))
        zero = logw[int(np.flatnonzero(offsets == 0)[0])]
        out[0, j, :O] = logw[:O] - zero
        out[1, j, :O] = logw[O:2 * O] - zero
        out[2, j, :A] = logw[2 * O:] - zero
    return LocalizationProfile(offsets, angles, out[0, :, :O], out[1, :, :O], out[2, :, :A], probe)


def covered_cells(path: ArrayLike, mounts: ArrayLike, grid: GridSpec, sonar: SonarModel = SonarModel()) -> np.ndarray:
    """Cells (H, W) that a sonar cone covered from some pose of ``path``.

    The only cells a map built along that path can have changed (all others keep the prior, Eq. 4.23).

    Parameters
    ----------
    path : array_like (T, 3)
        Poses.
    mounts : array_like (B,)
        Sonar mount angles.
    grid : GridSpec
    sonar : SonarModel

    Returns
    -------
    ndarray (H, W) of bool

    Raises
    ------
    ShapeError
        A path that is not a finite (T, 3) array, or NaN mounts.
    """
    if not isinstance(grid, GridSpec):
        raise EBFError(f"grid must be a GridSpec, got {type(grid).__name__}")
    path = as_finite_array(np.atleast_2d(np.asarray(path)), "path", shape=(None, 3))
    mounts = as_finite_array(mounts, "mounts", ndim=1)
    seen = np.zeros(grid.n_cells, dtype=bool)
    for a in range(0, len(path), 256):
        c = sonar_cones(path[a:a + 256], mounts, grid, sonar)
        seen[c.cells[c.valid]] = True
    return seen.reshape(grid.shape)
