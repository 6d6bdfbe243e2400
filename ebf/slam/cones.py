"""Sonar cone geometry: which grid cells lie inside each measurement cone (thesis Sect. 4.4.2, Fig. 4.7).

The sensor models of :mod:`ebf.slam.sonar` work on a *cone*: the cells Y'_1, …, Y'_{M'} inside a
sonar's opening angle, sorted by their distance μ_i from the sensor (Sect. 4.4.2). This module finds
them for many poses and sonars at once: :func:`sonar_cones` (the public form, padded arrays) and the
fast kernels the FastSLAM update calls per particle — :func:`candidate_widths`, :func:`cone_geometry`
and :func:`cone_rows` — which reuse precomputed candidate tables instead of testing the whole disc.
"""

from __future__ import annotations

from functools import lru_cache
from typing import NamedTuple

import numpy as np

from ..errors import EBFError
from .gridmap import GridSpec
from .sonar import SonarModel

__all__ = ["Cones", "ConeGeometry", "eight_sonar_mounts", "checked_mounts", "candidate_widths", "cone_geometry",
           "cone_rows", "sonar_cones"]


class Cones(NamedTuple):
    """The cells of K × B sonar cones, padded to a common length M'max (Sect. 4.4.2's Y'_{1:M'}).

    ``cells`` are flat indices r·W + c into the grid (0 where padded), ``mu`` the distances of the
    cell centres from the sensor, ``bearing`` their angle from the cone's axis, ``valid`` the mask of
    real entries; every array has shape (K, B, M'max) and is sorted by distance along the last axis.
    """

    cells: np.ndarray
    mu: np.ndarray
    bearing: np.ndarray
    valid: np.ndarray


def eight_sonar_mounts() -> np.ndarray:
    """Mount angles (rad, relative to the heading) of eight sonars spaced evenly around the robot."""
    return np.deg2rad(np.arange(8) * 45.0)


_AXIS_BINS = 720      # cone-axis directions of the candidate tables (0.5° each)
_TABLE_LIMIT = 1 << 20  # largest table (bins × candidates); finer grids test the whole disc instead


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


def _check_disjoint(mounts: np.ndarray, half_angle: float) -> None:
    if len(mounts) > 1:
        sm = np.sort(np.mod(mounts, 2 * np.pi))
        gaps = np.diff(np.concatenate((sm, sm[:1] + 2 * np.pi)))
        if gaps.min() <= 2 * half_angle + 1e-9:
            raise EBFError("sonar cones overlap or touch (mount spacing <= opening angle); leave a gap between them")


class ConeGeometry(NamedTuple):
    """The candidate cells of n cones (flat arrays of n·w entries, w candidates each) and their order."""

    order: np.ndarray      # (n, w) candidate positions per cone: inside cells first, by distance
    n_in: np.ndarray       # (n,) cells inside each cone
    flat: np.ndarray       # (n·w,) int32 flat cell index
    d: np.ndarray          # (n·w,) float32 distance from the sensor
    bearing: np.ndarray    # (n·w,) float32 angle from the cone axis


@lru_cache(maxsize=8)
def candidate_widths(resolution: float, z_max: float, half_angle: float):
    """For ranges r = 0, 1 cm, 2 cm, …: how many leading candidates of any table row can lie within r."""
    t_dx, t_dy = _cone_candidates(resolution, z_max, half_angle)[:2]
    v = np.hypot(t_dx.astype(float), t_dy.astype(float))                 # rows are sorted by v
    rho = resolution / np.sqrt(2.0) * (1 + 1e-6) + 1e-9
    r = np.arange(0.0, z_max + 0.02, 0.01)
    need = np.array([(v <= x + rho + 1e-6).sum(axis=1).max() for x in r])
    return np.maximum(need, 1)


def cone_geometry(x, y, axis, limit, grid: GridSpec, model: SonarModel) -> ConeGeometry:
    """The cells of n cones with sensors at (x, y), axes ``axis`` and ranges ``limit`` (each (n,))."""
    H, W = grid.shape
    res = float(grid.resolution)
    key = (res, float(model.z_max), float(model.half_angle))
    t_dx, t_dy, t_dr, t_dc, reach = _cone_candidates(*key)
    limit = np.minimum(limit, model.z_max)
    # only the candidates that can lie within the largest range (the rows are sorted by distance)
    w = int(candidate_widths(*key)[min(int(np.ceil(limit.max() / 0.01)) if len(limit) else 0,
                                        len(candidate_widths(*key)) - 1)])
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


def cone_rows(geom: ConeGeometry, width: int):
    """cells, mu, bearing, valid (n, width) of the cones of ``geom``, padded to ``width``."""
    n, w = geom.order.shape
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


def checked_mounts(mounts, model: SonarModel) -> np.ndarray:
    mounts = (np.asarray(mounts, dtype=float).ravel() + np.pi) % (2 * np.pi) - np.pi
    _check_disjoint(mounts, float(model.half_angle))
    return mounts


def sonar_cones(poses, mounts, grid: GridSpec, model: SonarModel, max_range=None) -> Cones:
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
    """
    poses = np.atleast_2d(np.asarray(poses, dtype=float))
    mounts = checked_mounts(mounts, model)
    K, B = poses.shape[0], len(mounts)
    axis = (poses[:, 2:3] + mounts[None, :]).ravel()
    limit = np.full(K * B, float(model.z_max)) if max_range is None else \
        np.broadcast_to(np.asarray(max_range, dtype=float), (K, B)).ravel()
    geom = cone_geometry(np.repeat(poses[:, 0], B), np.repeat(poses[:, 1], B), axis, limit, grid, model)
    width = max(int(geom.n_in.max()) if geom.n_in.size else 0, 1)
    cells, mu, brg, valid = cone_rows(geom, width)
    shape = (K, B, cells.shape[1])
    return Cones(cells.reshape(shape), mu.reshape(shape), brg.reshape(shape), valid.reshape(shape))
