"""Sonar cone geometry: which grid cells lie inside each measurement cone (thesis Sect. 4.4.2, Fig. 4.7).

The sensor models of :mod:`ebf.slam.sonar` work on a *cone*: the cells Y'_1, …, Y'_{M'} inside a
sonar's opening angle, sorted by their distance μ_i from the sensor (Sect. 4.4.2). This module finds
them for many poses and sonars at once: :func:`sonar_cones` (the public form, padded arrays) and the
fast kernels the FastSLAM update calls per particle — :func:`candidate_widths`, :func:`cone_geometry`
and :func:`cone_rows` — which reuse precomputed candidate tables instead of testing the whole disc.

Every public function checks its arguments: finite poses, mounts, axes and ranges (ShapeError),
a :class:`~ebf.slam.GridSpec` and a :class:`~ebf.slam.SonarModel`, cones that do not overlap,
and a range small enough, in cells, for the candidate tables to fit in memory.
"""

from __future__ import annotations

from functools import lru_cache
from typing import NamedTuple

import numpy as np

from numpy.typing import ArrayLike

from ..errors import EBFError, ShapeError
from ..validation import as_finite_array, check_count, check_real
from .gridmap import GridSpec
from .sonar import SonarModel

__all__ = ["Cones", "ConeGeometry", "CandidateTable", "eight_sonar_mounts", "checked_mounts", "candidate_table",
           "candidate_widths", "cone_geometry", "cone_rows", "sonar_cones"]


class Cones(NamedTuple):
    """The cells of K × B sonar cones, padded to a common length M'max (Sect. 4.4.2's Y'_{1:M'}).

    Every array has shape (K, B, M'max) and is sorted by distance along the last axis.

    Attributes
    ----------
    cells : numpy.ndarray of int64
        Flat indices r·W + c into the grid (0 where padded).
    mu : numpy.ndarray of float
        The distances μ_i of the cell centres from the sensor (inf where padded).
    bearing : numpy.ndarray of float
        The cells' angles from the cone's axis (0 where padded).
    valid : numpy.ndarray of bool
        The mask of real entries.
    """

    cells: np.ndarray
    mu: np.ndarray
    bearing: np.ndarray
    valid: np.ndarray


def eight_sonar_mounts() -> np.ndarray:
    """Mount angles of eight sonars spaced evenly around the robot (the thesis' Pioneer set-up).

    Returns
    -------
    numpy.ndarray
        Shape (8,): 0°, 45°, …, 315° in radians, relative to the heading.
    """
    return np.deg2rad(np.arange(8) * 45.0)


_AXIS_BINS = 720      # cone-axis directions of the candidate tables (0.5° each)
_TABLE_LIMIT = 1 << 20  # largest table (bins × candidates); finer grids test the whole disc instead
_DISC_LIMIT = 1 << 22  # largest square of candidate offsets around the sensor ((2r + 1)² cells)


@lru_cache(maxsize=8)
def _cone_candidates(resolution: float, z_max: float, half_angle: float):
    """Candidate cells of a cone, per direction bin of its axis, as offsets from the sensor's cell.

    For bin h (axis angle θ ∈ [θ_h − δ/2, θ_h + δ/2), δ = 2π/_AXIS_BINS) the table lists every cell
    offset (dr, dc) whose centre can lie inside the cone for *some* sensor position in its cell
    (|e| ≤ ρ = res/√2 from the cell centre) and some θ in the bin: |v| ≤ z_max + ρ and the angle
    of v = (dc, dr)·res within half_angle + δ/2 + asin(ρ/|v|) of θ_h. A per-pose test then keeps
    the exact cone. Rows are sorted by |v| and padded with a far-away sentinel offset. When the
    table would exceed ``_TABLE_LIMIT`` entries (cells much smaller than the range, e.g. Fig. 4.7)
    it has a single row, the whole disc, used for every direction.

    Returns (dx, dy, dr, dc, reach): float32 cell-centre offsets in metres and int32 cell offsets,
    each of shape (n_bins, M_c), and the largest |offset| of a real entry.
    """
    rho = resolution / np.sqrt(2.0) * (1 + 1e-6) + 1e-9
    r = int(np.ceil((z_max + rho) / resolution)) + 1
    dr, dc = np.mgrid[-r:r + 1, -r:r + 1]
    dr, dc = dr.ravel(), dc.ravel()
    vx, vy = dc * resolution, dr * resolution
    v = np.hypot(vx, vy)
    keep = v <= z_max + rho
    dr, dc, vx, vy, v = dr[keep], dc[keep], vx[keep], vy[keep], v[keep]
    order = np.argsort(v, kind="stable")
    dr, dc, vx, vy, v = dr[order], dc[order], vx[order], vy[order], v[order]
    delta = 2 * np.pi / _AXIS_BINS
    estimate = len(v) * min(1.0, (2 * half_angle + delta) / (2 * np.pi)) + 4 * r
    if _AXIS_BINS * estimate > _TABLE_LIMIT:
        cand = np.ones((1, len(v)), dtype=bool)
    else:
        centers = -np.pi + (np.arange(_AXIS_BINS) + 0.5) * delta
        ang = np.arctan2(vy, vx)
        with np.errstate(divide="ignore", invalid="ignore"):
            slack = np.where(v > rho, np.arcsin(np.clip(rho / v, 0, 1)), np.pi)
        allow = half_angle + delta / 2 + slack + 1e-6
        diff = np.abs((ang[None, :] - centers[:, None] + np.pi) % (2 * np.pi) - np.pi)
        cand = diff <= allow[None, :]                          # (_AXIS_BINS, n_window)
    counts = cand.sum(axis=1)
    mc = int(counts.max())
    pos = np.argsort(~cand, axis=1, kind="stable")[:, :mc]     # candidates first, in |v| order
    ok = np.take_along_axis(cand, pos, 1)
    far = 1 << 20                                              # sentinel: outside any grid and range
    t_dr = np.where(ok, dr[pos], far).astype(np.int32)
    t_dc = np.where(ok, dc[pos], 0).astype(np.int32)
    t_dx = (t_dc * resolution).astype(np.float32)
    t_dy = (t_dr * resolution).astype(np.float32)
    for a in (t_dx, t_dy, t_dr, t_dc):
        a.setflags(write=False)
    return t_dx, t_dy, t_dr, t_dc, r


def _check_geometry(resolution: float, z_max: float, half_angle: float) -> tuple[float, float, float]:
    """The three numbers that define the candidate tables, checked (finite, in range, tables that fit)."""
    res = check_real(resolution, "the grid resolution", low=0, low_open=True)
    z_max = check_real(z_max, "the maximum range z_max", low=0, low_open=True)
    half = check_real(half_angle, "the cone half angle", low=0, high=np.pi, low_open=True, high_open=True)
    r = np.ceil((z_max + res / np.sqrt(2.0)) / res) + 1
    if (2 * r + 1) ** 2 > _DISC_LIMIT:
        raise EBFError(f"a range of {z_max:g} m on cells of {res:g} m spans {int(r)} cells; the cone tables are "
                       f"limited to {int((np.sqrt(_DISC_LIMIT) - 1) // 2)} cells of range (use coarser cells)")
    return res, z_max, half


def _check_models(grid: GridSpec, model: SonarModel) -> tuple[float, float, float]:
    if not isinstance(grid, GridSpec):
        raise EBFError(f"grid must be an ebf.slam.GridSpec, got {type(grid).__name__}")
    if not isinstance(model, SonarModel):
        raise EBFError(f"model must be an ebf.slam.SonarModel, got {type(model).__name__}")
    return _check_geometry(grid.resolution, model.z_max, model.half_angle)


def _check_disjoint(mounts: np.ndarray, half_angle: float) -> None:
    if len(mounts) > 1:
        sm = np.sort(np.mod(mounts, 2 * np.pi))
        gaps = np.diff(np.concatenate((sm, sm[:1] + 2 * np.pi)))
        if gaps.min() <= 2 * half_angle + 1e-9:
            raise EBFError("sonar cones overlap or touch (mount spacing <= opening angle); leave a gap between them")


class ConeGeometry(NamedTuple):
    """The candidate cells of n cones (flat arrays of n·w entries, w candidates each) and their order.

    Produced by :func:`cone_geometry`, read by :func:`cone_rows`.

    Attributes
    ----------
    order : numpy.ndarray (n, w) of int
        Candidate positions per cone: the cells inside the cone first, by distance.
    n_in : numpy.ndarray (n,) of int
        Number of cells inside each cone.
    flat : numpy.ndarray (n·w,) of int32
        Flat cell index r·W + c of each candidate.
    d : numpy.ndarray (n·w,) of float32
        Distance of each candidate's centre from the sensor.
    bearing : numpy.ndarray (n·w,) of float32
        Angle of each candidate from the cone's axis.
    """

    order: np.ndarray
    n_in: np.ndarray
    flat: np.ndarray
    d: np.ndarray
    bearing: np.ndarray


class CandidateTable(NamedTuple):
    """The candidate cells of a cone per direction of its axis (read-only, cached per geometry).

    Row h lists, in order of distance from the sensor's cell centre, every cell offset whose centre
    can lie inside a cone whose axis falls in direction bin h (0.5° bins from −π), for any sensor
    position inside its cell; rows are padded with a far-away sentinel offset.

    Attributes
    ----------
    dx, dy : numpy.ndarray (n_bins, M) of float32
        Offsets of the candidates' centres from the sensor's cell centre, in metres.
    dr, dc : numpy.ndarray (n_bins, M) of int32
        The same offsets in rows and columns.
    distance : numpy.ndarray (n_bins, M) of float
        |(dx, dy)|, non-decreasing along each row.
    reach : int
        The largest row or column offset of a real candidate.
    """

    dx: np.ndarray
    dy: np.ndarray
    dr: np.ndarray
    dc: np.ndarray
    distance: np.ndarray
    reach: int


def candidate_table(resolution: float, z_max: float, half_angle: float) -> CandidateTable:
    """The table of candidate cells that :func:`cone_geometry` and the compiled SLAM step test per cone (Sect. 4.4.2).

    Parameters
    ----------
    resolution : float
        Cell size in metres (> 0).
    z_max : float
        Maximum range in metres (> 0, Eq. 4.5).
    half_angle : float
        Half the opening angle of a cone, in (0, π) radians.

    Returns
    -------
    CandidateTable

    Raises
    ------
    EBFError
        Numbers that are not finite or out of range, or a range of more than ~1000 cells.
    """
    return _candidate_table(*_check_geometry(resolution, z_max, half_angle))


@lru_cache(maxsize=8)
def _candidate_table(resolution: float, z_max: float, half_angle: float) -> CandidateTable:
    t_dx, t_dy, t_dr, t_dc, reach = _cone_candidates(resolution, z_max, half_angle)
    distance = np.hypot(t_dx.astype(float), t_dy.astype(float))
    distance.setflags(write=False)
    return CandidateTable(t_dx, t_dy, t_dr, t_dc, distance, int(reach))


def candidate_widths(resolution: float, z_max: float, half_angle: float) -> np.ndarray:
    """For ranges r = 0, 1 cm, 2 cm, …, z_max: how many leading candidates of any table row can lie within r.

    The SLAM filter uses it to size the groups of cones it processes together (cones cut at
    range r need only this many candidates each).

    Parameters
    ----------
    resolution : float
        Cell size in metres (> 0).
    z_max : float
        Maximum range in metres (> 0, Eq. 4.5).
    half_angle : float
        Half the opening angle of a cone, in (0, π) radians.

    Returns
    -------
    numpy.ndarray of int
        Entry i is the number of candidates needed for a cone cut at i cm (at least 1); read-only
        (cached per geometry).

    Raises
    ------
    EBFError
        Numbers that are not finite or out of range, or a range of more than ~1000 cells.
    """
    return _candidate_widths(*_check_geometry(resolution, z_max, half_angle))


@lru_cache(maxsize=8)
def _candidate_widths(resolution: float, z_max: float, half_angle: float) -> np.ndarray:
    v = _candidate_table(resolution, z_max, half_angle).distance          # rows are sorted by v
    rho = resolution / np.sqrt(2.0) * (1 + 1e-6) + 1e-9
    r = np.arange(0.0, z_max + 0.02, 0.01)
    need = np.array([(v <= x + rho + 1e-6).sum(axis=1).max() for x in r])
    need = np.maximum(need, 1)
    need.setflags(write=False)
    return need


def cone_geometry(x: ArrayLike, y: ArrayLike, axis: ArrayLike, limit: ArrayLike, grid: GridSpec,
                  model: SonarModel) -> ConeGeometry:
    """The candidate cells of n cones and which of them lie inside each cone (Sect. 4.4.2, Fig. 4.7).

    The fast kernel of :func:`sonar_cones`, called by the SLAM filter for groups of cones: a cell
    is inside a cone when its centre lies at a distance d ∈ (0, limit] from the sensor and at a
    bearing |β| ≤ half_angle from the axis (float32 geometry), and inside the grid.

    Parameters
    ----------
    x, y : array_like (n,)
        Sensor positions in metres, finite and within 2³⁰ cells of the grid.
    axis : array_like (n,)
        Directions of the cones' axes in radians (heading + mount), finite.
    limit : array_like (n,)
        Ranges in metres (≥ 0; cut at z_max).
    grid : GridSpec
        The map's geometry.
    model : SonarModel
        Its ``z_max`` and ``half_angle`` define the cones.

    Returns
    -------
    ConeGeometry
        For :func:`cone_rows`.

    Raises
    ------
    ShapeError
        Arrays that are not finite, not 1-d, or of different lengths; negative ranges; sensors
        absurdly far from the grid.
    EBFError
        A ``grid`` or ``model`` of the wrong type, or a geometry whose tables would not fit.
    """
    key = _check_models(grid, model)
    x, y, axis, limit = (as_finite_array(a, name, ndim=1) for a, name in
                         ((x, "x"), (y, "y"), (axis, "axis"), (limit, "limit")))
    if not len(x) == len(y) == len(axis) == len(limit):
        raise ShapeError(f"x, y, axis and limit need one entry per cone, got lengths {len(x)}, {len(y)}, "
                         f"{len(axis)}, {len(limit)}")
    if len(limit) and limit.min() < 0:
        raise ShapeError(f"cone ranges (limit) must be >= 0, got {limit.min()!r}")
    H, W = grid.shape
    res = key[0]
    t_dx, t_dy, t_dr, t_dc, reach = _cone_candidates(*key)
    limit = np.minimum(limit, model.z_max)
    # only the candidates that can lie within the largest range (the rows are sorted by distance)
    widths = _candidate_widths(*key)
    w = int(widths[min(int(np.ceil(limit.max() / 0.01)) if len(limit) else 0, len(widths) - 1)])
    w = min(w, t_dx.shape[1])
    r0, c0 = grid.cell_of(np.stack((x, y), axis=-1))
    f32 = np.float32
    n_bins = t_dx.shape[0]
    h = (np.floor((axis + np.pi) * (n_bins / (2 * np.pi))).astype(np.int64)) % n_bins
    # the sensor relative to its cell centre, and the cone axis, per cone
    ex = (grid.origin[0] + (c0 + 0.5) * res - x).astype(f32)[:, None]
    ey = (grid.origin[1] + (r0 + 0.5) * res - y).astype(f32)[:, None]
    ca, sa = np.cos(axis).astype(f32)[:, None], np.sin(axis).astype(f32)[:, None]
    dx = t_dx[:, :w][h]
    dx += ex
    dy = t_dy[:, :w][h]
    dy += ey
    fx = dx * ca
    fx += dy * sa                                                                  # along the axis
    fy = dy * ca
    fy -= dx * sa                                                                  # across it
    d = np.hypot(dx, dy)
    bearing = np.arctan2(fy, fx)
    inside = np.abs(bearing) <= f32(model.half_angle)
    inside &= d <= limit.astype(f32)[:, None]
    inside &= d > f32(1e-6)
    rows = t_dr[:, :w][h]
    rows += r0[:, None].astype(np.int32)
    cols = t_dc[:, :w][h]
    cols += c0[:, None].astype(np.int32)
    near_edge = (r0 - reach < 0) | (r0 + reach >= H) | (c0 - reach < 0) | (c0 + reach >= W)
    if np.any(near_edge):
        inside &= (rows >= 0) & (rows < H) & (cols >= 0) & (cols < W)
    else:
        inside &= rows < H                                                         # drops the sentinel padding
    # distance order within each cone (float32 distances; exact ties keep the table's order, i.e.
    # of the distance from the sensor's cell centre); cells outside go to the end
    key = np.where(inside, d, f32(np.inf))
    order = np.argsort(key, axis=-1, kind="stable")
    n_in = inside.sum(axis=-1)
    flat = rows
    flat *= np.int32(W)
    flat += cols
    return ConeGeometry(order, n_in, flat.ravel(), d.ravel(), bearing.ravel())


def cone_rows(geom: ConeGeometry, width: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The cells inside the cones of ``geom``, by distance, padded to ``width`` (Sect. 4.4.2's Y'_{1:M'}).

    Parameters
    ----------
    geom : ConeGeometry
        From :func:`cone_geometry`.
    width : int
        Entries per cone (at least 1; at most the number of candidates is used). Cones with more
        cells inside than ``width`` keep their ``width`` nearest.

    Returns
    -------
    cells, mu, bearing, valid : numpy.ndarray, each (n, min(width, w))
        Flat cell indices (int64, 0 where padded), distances (inf where padded), bearings (0 where
        padded) and the mask of real entries.

    Raises
    ------
    ShapeError
        A ``geom`` that is not a consistent :class:`ConeGeometry`.
    EBFError
        A ``width`` that is not an integer >= 1.
    """
    width = check_count(width, "width", 1)
    if not isinstance(geom, ConeGeometry):
        raise ShapeError(f"geom must be an ebf.slam.ConeGeometry (from cone_geometry), got {type(geom).__name__}")
    order = np.asarray(geom.order)
    if order.ndim != 2 or order.dtype.kind not in "iu":
        raise ShapeError(f"geom.order must be an (n, w) integer array, got shape {order.shape}, dtype {order.dtype}")
    n, w = order.shape
    n_in = np.asarray(geom.n_in)
    used = order[:, :min(width, w)]                 # only the positions gathered below are checked
    if n_in.shape != (n,) or any(np.shape(a) != (n * w,) for a in (geom.flat, geom.d, geom.bearing)) or \
            (used.size and (used.min() < 0 or used.max() >= w)) or (n and (n_in.min() < 0 or n_in.max() > w)):
        raise ShapeError("geom is not a consistent ConeGeometry (use the one cone_geometry returns)")
    width = min(width, w)
    gather = geom.order[:, :width] + (np.arange(n) * w)[:, None]
    valid = np.arange(width) < geom.n_in[:, None]
    cells = np.take(geom.flat, gather).astype(np.int64)
    cells[~valid] = 0
    mu = np.take(geom.d, gather).astype(float)
    mu[~valid] = np.inf
    brg = np.take(geom.bearing, gather).astype(float)
    brg[~valid] = 0.0
    return cells, mu, brg, valid


def checked_mounts(mounts: ArrayLike, model: SonarModel) -> np.ndarray:
    """Sonar mount angles, checked and wrapped to [−π, π): the cones must not overlap.

    Parameters
    ----------
    mounts : array_like (B,)
        Mount angles in radians relative to the heading, finite; at least one.
    model : SonarModel
        Its ``half_angle`` is the half opening angle of every cone.

    Returns
    -------
    numpy.ndarray
        Shape (B,), the angles wrapped to [−π, π).

    Raises
    ------
    ShapeError
        Non-finite mounts, or none.
    EBFError
        Cones that overlap or touch (mount spacing ≤ opening angle), or a ``model`` that is not a
        :class:`SonarModel`.
    """
    if not isinstance(model, SonarModel):
        raise EBFError(f"model must be an ebf.slam.SonarModel, got {type(model).__name__}")
    mounts = as_finite_array(mounts, "mounts").ravel()
    if mounts.size == 0:
        raise ShapeError("at least one sonar mount angle is needed")
    mounts = (mounts + np.pi) % (2 * np.pi) - np.pi
    mounts = np.where(mounts >= np.pi, -np.pi, mounts)
    _check_disjoint(mounts, float(model.half_angle))
    return mounts


def sonar_cones(poses: ArrayLike, mounts: ArrayLike, grid: GridSpec, model: SonarModel,
                max_range: ArrayLike | None = None) -> Cones:
    """The cells inside every sonar cone for every pose (cell centres within z_max and ±half_angle).

    A cell belongs to a cone when its centre lies at a distance d ∈ (0, z_max] from the sensor and
    at a bearing |β| ≤ half_angle from the cone's axis. The candidates come from a table indexed by
    the direction of the axis (:func:`_cone_candidates`, a superset of every cone whose axis lies
    in the bin, for any sensor position in its cell), so each step only tests ≈ 1.3 M' cells per
    cone instead of the whole disc of radius z_max; the geometry of the test is float32.

    Parameters
    ----------
    poses : array (K, 3)
        Robot poses (x, y, φ); the sonars sit at the robot's centre.
    mounts : array (B,)
        Mount angles relative to the heading. Cones must be disjoint (mount spacing > opening angle).
    grid : GridSpec
    model : SonarModel
    max_range : array broadcastable to (K, B), optional
        Leave out cells farther than this (at most z_max) — the SLAM filter cuts each cone a few
        σ_z behind its reading, where the cells no longer matter.

    Returns
    -------
    Cones
        Cells sorted by their (float32) distance from the sensor; exact ties keep the order of the
        distance from the sensor's cell centre. Cells outside the grid are left out. Distances and
        bearings are float32 values cast to float.

    Raises
    ------
    ShapeError
        Poses that are not a finite (K, 3) array (or one pose (3,)), non-finite mounts, a
        ``max_range`` that is not finite, negative, or not broadcastable to (K, B).
    EBFError
        Overlapping cones, a ``grid``/``model`` of the wrong type, or a geometry whose tables
        would not fit.
    """
    _check_models(grid, model)
    poses = as_finite_array(poses, "poses")
    if poses.ndim == 1:
        poses = poses[None, :]
    if poses.ndim != 2 or poses.shape[1] != 3:
        raise ShapeError(f"poses must have shape (K, 3), one (x, y, φ) per row, got {poses.shape}")
    mounts = checked_mounts(mounts, model)
    K, B = poses.shape[0], len(mounts)
    axis = (poses[:, 2:3] + mounts[None, :]).ravel()
    if max_range is None:
        limit = np.full(K * B, float(model.z_max))
    else:
        mr = as_finite_array(max_range, "max_range")
        try:
            limit = np.broadcast_to(mr, (K, B)).ravel()
        except ValueError:
            raise ShapeError(f"max_range of shape {mr.shape} does not broadcast to (K, B) = {(K, B)}") from None
    geom = cone_geometry(np.repeat(poses[:, 0], B), np.repeat(poses[:, 1], B), axis, limit, grid, model)
    width = max(int(geom.n_in.max()) if geom.n_in.size else 0, 1)
    cells, mu, brg, valid = cone_rows(geom, width)
    shape = (K, B, cells.shape[1])
    return Cones(cells.reshape(shape), mu.reshape(shape), brg.reshape(shape), valid.reshape(shape))
