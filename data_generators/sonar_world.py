"""A seeded sonar-robot simulator for the SLAM experiments of thesis Sect. 4.5 (our own code; the thesis used MRPT).

Worlds are lists of wall segments; the ground truth occupancy grid is their rasterization. A
differential-drive robot follows a list of waypoints with a simple feedback controller, issuing
controls u = (v, ω) every Δt = 15 ms (the thesis' Δt, Sect. 4.4.1). The output is an
:class:`ebf.slam.SlamRun`, the record :func:`ebf.slam.run_slam` accepts.

Where each parameter comes from (fixed before any SLAM result was looked at):

* **Sonars** — as the thesis (Sect. 4.5): eight sonars at the robot's centre, every 45°, 30° cones,
  z_max = ``ebf.slam.Z_MAX`` = 5 m (the thesis gives no range; one constant for simulator and
  model). Like MRPT's ``COccupancyGridMap2D::sonarSimulator`` (the simulator of the thesis' MRPT
  Gridmap Navigation Simulator), each cone casts round(1 + 30°/1°) = 31 rays spread over the
  opening, adds Gaussian range noise to each ray and reports the *shortest* ray. The noise
  (σ = 5 cm per ray) is our choice: MRPT takes it from its configuration, the thesis does not
  state it. A reading beyond z_max (no echo) is reported as z_max; with probability ``p_random``
  = 2 % a reading is replaced by a uniform one on [0, z_max] (our choice, the random readings of
  Eq. 4.29–4.30).
* **Odometry error** — MRPT's simulated robot (``CVehicleSimul_DiffDriven``) separates the true
  motion from the reported odometry by a random and a systematic (bias) part. Here the random part
  is the thesis' motion model (Eq. 4.25–4.27: Σ_u = diag(σ_x², σ_y², σ_φ²)·Δt, σ_x = σ_y = 1.6 cm/√s,
  σ_φ = 0.48°/√s), which the filter knows; the systematic part (:class:`OdometryError`) is not
  known to the filter: per run, the true speed is the reported one scaled by 1 + s_v, the true turn
  rate the reported one scaled by 1 + s_ω plus a bias b_ω, with s_v, s_ω ~ N(0, 1 %²) and
  b_ω ~ N(0, (0.05°/s)²) — our choice, of the size of the uncalibrated wheel-diameter and wheel-base
  errors of differential-drive robots (a few per cent at most), so that dead reckoning drifts by
  metres over a run of minutes but stays a fair baseline. MRPT's own defaults (1 mm/s and
  0.001°/s of bias) are far smaller; the thesis does not give the values it used.
  ``OdometryError(0, 0, 0)`` gives the old behaviour (the filter's motion model exactly right).

World 1 (the thesis' Fig. 4.8 is missing; this one is ours): a rectangular ring corridor,
24 m × 16 m outside, 2.6 m wide, with niches and pillars along its walls so that the corridor
has structure; the robot drives around it once and a little past its start, closing the loop.
World 2 (Fig. 4.11): a 30 m × 19 m building, a 3 m hallway along its length with four rooms on
each side, each with a 1.2 m door; the robot enters each room, drives a loop in it, returns to
the hallway, and finally drives the hallway back to where it started. Its grid is the thesis'
267 × 200 cells of 15 cm (40 m × 30 m, the building in the middle).

Command line::

    python -m data_generators.sonar_world --world 1 --out run.npz [--seed 0] [--resolution 0.15]
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass, field

import numpy as np

from ebf.errors import EBFError, ShapeError
from ebf.slam.cones import eight_sonar_mounts
from ebf.slam.fastslam import SlamRun
from ebf.slam.gridmap import GridSpec
from ebf.slam.motion import MotionModel, motion_g, wrap_angle
from ebf.slam.sonar import Z_MAX
from ebf.validation import as_finite_array, check_count, check_real, check_rng

__all__ = ["World", "OdometryError", "world1", "world2", "make_world", "rasterize", "follow_waypoints",
           "simulate_scans", "simulate", "load_run", "main"]

DT = 0.015          #: control period Δt in seconds (thesis Sect. 4.4.1)
SCAN_EVERY = 10     #: control steps per sonar scan (150 ms)
MRPT_RAYS = 31      #: rays per 30° cone, round(1 + aperture / 1°) as in MRPT's sonar simulator


@dataclass(frozen=True)
class World:
    """Wall segments (S, 4) as rows (x₁, y₁, x₂, y₂), a waypoint path (P, 2), the start pose and a grid."""

    name: str
    segments: np.ndarray
    waypoints: np.ndarray
    start: np.ndarray
    grid: GridSpec

    def __post_init__(self) -> None:
        if not isinstance(self.grid, GridSpec):
            raise EBFError(f"World.grid must be a GridSpec, got {type(self.grid).__name__}")
        object.__setattr__(self, "segments", as_finite_array(self.segments, "World.segments", shape=(None, 4)))
        object.__setattr__(self, "waypoints", as_finite_array(self.waypoints, "World.waypoints", shape=(None, 2)))
        object.__setattr__(self, "start", as_finite_array(self.start, "World.start", shape=(3,)))


def _box(x0, y0, x1, y1):
    return [(x0, y0, x1, y0), (x1, y0, x1, y1), (x1, y1, x0, y1), (x0, y1, x0, y0)]


def _wall_with_doors(x0, y0, x1, y1, doors, width):
    """A straight wall from (x0, y0) to (x1, y1) with gaps of ``width`` centred at the arc lengths ``doors``."""
    length = np.hypot(x1 - x0, y1 - y0)
    ux, uy = (x1 - x0) / length, (y1 - y0) / length
    cuts = [0.0]
    for d in sorted(doors):
        cuts += [d - width / 2, d + width / 2]
    cuts.append(length)
    return [(x0 + ux * a, y0 + uy * a, x0 + ux * b, y0 + uy * b) for a, b in zip(cuts[::2], cuts[1::2]) if b > a]


def world1(resolution: float = 0.15) -> World:
    """The loop world of experiment 1 (our design, see the module docstring).

    Parameters
    ----------
    resolution : float
        Cell size in metres (≥ 0.01).

    Returns
    -------
    World

    Raises
    ------
    EBFError
        A resolution that is not a number ≥ 0.01.
    """
    resolution = check_real(resolution, "resolution", low=0.01)
    ox, oy, W, H, c = 2.0, 2.0, 24.0, 16.0, 2.6
    segs = _box(ox, oy, ox + W, oy + H) + _box(ox + c, oy + c, ox + W - c, oy + H - c)
    # boxes jutting from the outer wall and pillars on the inner wall give the corridor landmarks
    niches = [(ox + 5.0, oy, 1.5, "bottom"), (ox + 14.0, oy, 2.0, "bottom"), (ox + W, oy + 6.0, 1.5, "right"),
              (ox + 9.0, oy + H, 1.5, "top"), (ox + 18.0, oy + H, 1.0, "top"), (ox, oy + 10.0, 2.0, "left")]
    for x, y, w, side in niches:  # a box jutting 0.6 m into the corridor
        if side == "bottom":
            segs += [(x, y, x, y + 0.6), (x, y + 0.6, x + w, y + 0.6), (x + w, y + 0.6, x + w, y)]
        elif side == "top":
            segs += [(x, y, x, y - 0.6), (x, y - 0.6, x + w, y - 0.6), (x + w, y - 0.6, x + w, y)]
        elif side == "right":
            segs += [(x, y, x - 0.6, y), (x - 0.6, y, x - 0.6, y + w), (x - 0.6, y + w, x, y + w)]
        else:
            segs += [(x, y, x + 0.6, y), (x + 0.6, y, x + 0.6, y + w), (x + 0.6, y + w, x, y + w)]
    # square pillars standing on the inner wall
    segs += _box(ox + 10.2, oy + c, ox + 10.8, oy + c + 0.5)
    segs += _box(ox + W - c - 0.5, oy + 9.0, ox + W - c, oy + 9.6)
    segs += _box(ox + 4.0, oy + H - c - 0.5, ox + 4.6, oy + H - c)
    m = c / 2
    wp = np.array([
        (ox + 3.0, oy + m), (ox + W - m, oy + m), (ox + W - m, oy + H - m), (ox + m, oy + H - m),
        (ox + m, oy + m), (ox + 6.0, oy + m),
    ])
    start = np.array([ox + 2.0, oy + m, 0.0])
    shape = (int(np.ceil((oy * 2 + H) / resolution)), int(np.ceil((ox * 2 + W) / resolution)))
    return World("world 1 (loop)", np.array(segs, dtype=float), wp, start, GridSpec(shape, resolution))


def world2(resolution: float = 0.15) -> World:
    """The hallway-and-eight-rooms building of experiment 2 (Fig. 4.11), 30 m × 19 m.

    Parameters
    ----------
    resolution : float
        Cell size in metres (≥ 0.01).

    Returns
    -------
    World

    Raises
    ------
    EBFError
        A resolution that is not a number ≥ 0.01.
    """
    resolution = check_real(resolution, "resolution", low=0.01)
    ox, oy = 5.0, 5.5                     # building placed inside the 40 m × 30 m grid
    W, H, y_lo, y_hi, door = 30.0, 19.0, 8.0, 11.0, 1.2
    rw = W / 4
    centers = [rw * (i + 0.5) for i in range(4)]
    segs = _box(ox, oy, ox + W, oy + H)
    segs += _wall_with_doors(ox, oy + y_lo, ox + W, oy + y_lo, centers, door)
    segs += _wall_with_doors(ox, oy + y_hi, ox + W, oy + y_hi, centers, door)
    for i in range(1, 4):                 # walls between rooms
        segs += [(ox + rw * i, oy, ox + rw * i, oy + y_lo), (ox + rw * i, oy + y_hi, ox + rw * i, oy + H)]
    # some furniture: a box in every room, at different places
    for i, cx in enumerate(centers):
        dx = (-1.5, 1.2, -0.8, 1.8)[i]
        segs += _box(ox + cx + dx - 0.4, oy + 2.0, ox + cx + dx + 0.4, oy + 2.8)
        segs += _box(ox + cx - dx - 0.4, oy + H - 2.8, ox + cx - dx + 0.4, oy + H - 2.0)
    ym = oy + (y_lo + y_hi) / 2
    wp = [(ox + 1.5, ym)]
    for cx in centers:
        x = ox + cx
        for side in (+1, -1):             # the room above, then the one below
            door_y = oy + (y_hi if side > 0 else y_lo)
            inner = door_y + side * 1.2
            deep = door_y + side * 5.5
            wp += [(x, ym), (x, door_y - side * 0.6), (x, inner), (x + 1.8, inner + side * 1.5), (x + 1.8, deep),
                   (x - 1.8, deep), (x - 1.8, inner + side * 1.5), (x, inner), (x, door_y - side * 0.6), (x, ym)]
    wp += [(ox + W - 1.5, ym), (ox + 1.5, ym)]  # the long final stretch through the hallway
    start = np.array([ox + 1.5, ym, 0.0])
    return World("world 2 (hallway and eight rooms)", np.array(segs, dtype=float), np.array(wp[1:]), start,
                 GridSpec((int(round(30.0 / resolution)), int(round(40.0 / resolution))), resolution))


def make_world(number: int, resolution: float = 0.15) -> World:
    """World 1 or 2.

    Parameters
    ----------
    number : int
        1 or 2.
    resolution : float
        Cell size in metres (> 0).

    Returns
    -------
    World

    Raises
    ------
    EBFError
        Another number, or a resolution that is not a positive number.
    """
    resolution = check_real(resolution, "resolution", low=0.01)
    if isinstance(number, bool):
        raise EBFError(f"there are worlds 1 and 2, not {number!r}")
    if number == 1:
        return world1(resolution)
    if number == 2:
        return world2(resolution)
    raise EBFError(f"there are worlds 1 and 2, not {number!r}")


def rasterize(world: World, grid: GridSpec | None = None) -> np.ndarray:
    """The ground-truth occupancy grid (H, W) of bools: every cell a wall segment passes through.

    Parameters
    ----------
    world : World
    grid : GridSpec, optional
        Default: the world's own grid.

    Returns
    -------
    ndarray (H, W) of bool

    Raises
    ------
    EBFError
        If ``world`` is not a World or ``grid`` not a GridSpec.
    """
    if not isinstance(world, World):
        raise EBFError(f"world must be a World, got {type(world).__name__}")
    grid = world.grid if grid is None else grid
    if not isinstance(grid, GridSpec):
        raise EBFError(f"grid must be a GridSpec, got {type(grid).__name__}")
    pts = []
    for x1, y1, x2, y2 in world.segments:
        n = max(2, int(np.ceil(np.hypot(x2 - x1, y2 - y1) / (grid.resolution / 4))) + 1)
        s = np.linspace(0, 1, n)
        pts.append(np.column_stack([x1 + s * (x2 - x1), y1 + s * (y2 - y1)]))
    pts = np.concatenate(pts)
    r, c = grid.cell_of(pts)
    ok = (r >= 0) & (r < grid.shape[0]) & (c >= 0) & (c < grid.shape[1])
    occ = np.zeros(grid.shape, dtype=bool)
    occ[r[ok], c[ok]] = True
    return occ


@dataclass(frozen=True)
class OdometryError:
    """The systematic odometry error of a simulated robot, unknown to the filter (see the module docstring).

    Per run, s_v ~ N(0, v_scale_sd²), s_ω ~ N(0, omega_scale_sd²) and b_ω ~ N(0, omega_bias_sd²) are
    drawn once; the robot reports u = (v, ω) but moves with (v (1 + s_v), ω (1 + s_ω) + b_ω).

    Attributes
    ----------
    v_scale_sd : float
        Standard deviation of the relative speed error (default 1 %).
    omega_scale_sd : float
        Standard deviation of the relative turn-rate error (default 1 %).
    omega_bias_sd : float
        Standard deviation of the turn-rate bias in rad/s (default 0.05°/s).

    Raises
    ------
    EBFError
        If a value is negative or not finite.
    """

    v_scale_sd: float = 0.01
    omega_scale_sd: float = 0.01
    omega_bias_sd: float = float(np.deg2rad(0.05))

    def __post_init__(self) -> None:
        for name in ("v_scale_sd", "omega_scale_sd", "omega_bias_sd"):
            check_real(getattr(self, name), f"OdometryError.{name}", low=0.0)

    def draw(self, rng: np.random.Generator) -> tuple[float, float, float]:
        """One run's (s_v, s_ω, b_ω).

        Parameters
        ----------
        rng : numpy.random.Generator

        Returns
        -------
        tuple of float
        """
        check_rng(rng)
        z = rng.standard_normal(3)
        return (float(z[0] * self.v_scale_sd), float(z[1] * self.omega_scale_sd), float(z[2] * self.omega_bias_sd))


def follow_waypoints(world: World, rng: np.random.Generator, motion: MotionModel = MotionModel(),
                     v_max: float = 0.6, w_max: float = 0.9, dt: float = DT, tol: float = 0.25,
                     max_steps: int = 200_000, bias: tuple[float, float, float] = (0.0, 0.0, 0.0)):
    """Drive the waypoints with a feedback controller on the true pose; true motion is Eq. (4.25).

    Parameters
    ----------
    world : World
    rng : numpy.random.Generator
        Source of the motion noise.
    motion : MotionModel
        The random part of the motion (the thesis' model, Eq. 4.25–4.27).
    v_max, w_max : float
        Speed limits (m/s, rad/s).
    dt : float
        Control period.
    tol : float
        Distance at which a waypoint counts as reached.
    max_steps : int
        Step limit (per waypoint and in total).
    bias : (s_v, s_ω, b_ω)
        The systematic odometry error (:meth:`OdometryError.draw`): the true motion uses
        (v (1 + s_v), ω (1 + s_ω) + b_ω) while the reported control is (v, ω).

    Returns
    -------
    controls : ndarray (T, 2)
        The reported controls (odometry).
    poses : ndarray (T + 1, 3)
        True poses: poses[t] = g(poses[t−1], true control) + ε_u.

    Raises
    ------
    EBFError
        If a waypoint is not reached within ``max_steps``.
    """
    check_rng(rng)
    s_v, s_w, b_w = (float(b) for b in bias)
    pose = world.start.astype(float).copy()
    scale = np.sqrt(np.diag(motion.covariance(dt)))
    controls, poses = [], [pose.copy()]
    for target in world.waypoints:
        for _ in range(max_steps):
            dx, dy = target - pose[:2]
            dist = np.hypot(dx, dy)
            if dist < tol:
                break
            err = float(wrap_angle(np.arctan2(dy, dx) - pose[2]))
            w = float(np.clip(2.0 * err, -w_max, w_max))
            v = v_max * max(0.0, np.cos(err)) ** 4 * min(1.0, dist / 0.5 + 0.3) if abs(err) < np.pi / 3 else 0.0
            u = np.array([v, w])
            true_u = np.array([v * (1 + s_v), w * (1 + s_w) + b_w])
            pose = motion_g(pose, true_u, dt) + rng.standard_normal(3) * scale
            controls.append(u)
            poses.append(pose.copy())
        else:
            raise EBFError(f"the robot did not reach waypoint {target} within {max_steps} steps")
        if len(controls) > max_steps:
            raise EBFError("the path is too long for max_steps")
    return np.array(controls), np.array(poses)


def _ray_hits(origins, angles, segments, z_max, chunk: int = 20_000):
    """Distances along rays (origins (M, 2), angles (M,)) to the nearest segment; z_max + 1 for no hit."""
    out = np.empty(len(angles))
    x1, y1, x2, y2 = (segments[None, :, i] for i in range(4))
    ex, ey = x2 - x1, y2 - y1
    for a in range(0, len(angles), chunk):
        ox, oy = origins[a:a + chunk, 0:1], origins[a:a + chunk, 1:2]
        dx, dy = np.cos(angles[a:a + chunk])[:, None], np.sin(angles[a:a + chunk])[:, None]
        den = dx * ey - dy * ex
        ok = np.abs(den) > 1e-12
        safe = np.where(ok, den, 1.0)
        t = ((x1 - ox) * ey - (y1 - oy) * ex) / safe
        s = ((x1 - ox) * dy - (y1 - oy) * dx) / safe
        hit = ok & (t > 0) & (s >= 0) & (s <= 1)
        out[a:a + chunk] = np.where(hit, t, z_max + 1).min(axis=-1)
    return out


def simulate_scans(poses, world: World, rng: np.random.Generator, mounts=None, half_angle: float = np.deg2rad(15.0),
                   rays: int = MRPT_RAYS, noise: float = 0.05, p_random: float = 0.02, z_max: float = Z_MAX) -> np.ndarray:
    """Sonar readings (N, B) for poses (N, 3), as MRPT's sonar simulator: the shortest of ``rays`` noisy rays.

    Parameters
    ----------
    poses : array_like (N, 3)
        True poses.
    world : World
    rng : numpy.random.Generator
    mounts : array_like (B,), optional
        Mount angles (default: eight sonars every 45°).
    half_angle : float
        Half the opening angle (15°: 30° cones).
    rays : int
        Rays per cone, spread evenly over [−half_angle, half_angle).
    noise : float
        Standard deviation of each ray's range noise in metres.
    p_random : float
        Chance that a reading is replaced by a uniform one on [0, z_max].
    z_max : float
        Maximum range; farther readings are reported as exactly z_max.

    Returns
    -------
    ndarray (N, B)
        Readings in [0, z_max].

    Raises
    ------
    EBFError
        Invalid poses, counts or parameters.
    """
    check_rng(rng)
    poses = as_finite_array(np.atleast_2d(np.asarray(poses)), "poses", shape=(None, 3))
    mounts = eight_sonar_mounts() if mounts is None else as_finite_array(mounts, "mounts", ndim=1)
    rays = check_count(rays, "rays", 1)
    half_angle = check_real(half_angle, "half_angle", low=0.0, high=np.pi, high_open=True)
    p_random = check_real(p_random, "p_random", low=0.0, high=1.0)
    z_max = check_real(z_max, "z_max", low=0.0, low_open=True, high=1e6)
    noise = check_real(noise, "noise", low=0.0, high=z_max)
    if np.abs(poses[:, :2]).max(initial=0.0) > 1e6:
        raise ShapeError("poses must lie within 1000 km of the origin (the worlds are metres across)")
    offsets = -half_angle + 2 * half_angle * np.arange(rays) / rays if rays > 1 else np.zeros(1)
    angles = poses[:, 2, None, None] + mounts[None, :, None] + offsets[None, None, :]      # (N, B, R)
    N, B, R = angles.shape
    origins = np.repeat(poses[:, :2], B * R, axis=0)
    d = _ray_hits(origins, angles.ravel(), world.segments, z_max).reshape(N, B, R)
    d = d + rng.standard_normal(d.shape) * noise
    z = d.min(axis=-1)
    rand = rng.random(z.shape) < p_random
    z = np.where(rand, rng.uniform(0, z_max, z.shape), z)
    return np.clip(np.where(z >= z_max, z_max, z), 0.0, z_max)


def load_run(path) -> SlamRun:
    """Read a run written by :meth:`ebf.slam.SlamRun.save` (or the command line).

    Parameters
    ----------
    path : str or path-like
        The .npz file.

    Returns
    -------
    SlamRun

    Raises
    ------
    EBFError
        If the file's arrays do not form a valid run.
    """
    try:
        f = np.load(path)
        f["controls"]
    except (OSError, ValueError, KeyError, TypeError) as err:
        raise EBFError(f"{path!r} is not a run saved by SlamRun.save: {err}") from None
    grid = GridSpec(tuple(int(v) for v in f["grid_shape"]), float(f["resolution"]), tuple(float(v) for v in f["origin"]))
    return SlamRun(f["controls"], float(f["dt"]), f["poses"], f["scan_steps"], f["scans"], f["mounts"], f["truth"],
                   grid, f["segments"], float(f["z_max"]), {"saved_info": str(f["info"])})


def simulate(world: int | World = 1, seed: int = 0, resolution: float = 0.15, scan_every: int = SCAN_EVERY,
             odometry: OdometryError = OdometryError(), **scan_options) -> SlamRun:
    """Simulate a whole run in ``world`` (1, 2 or a :class:`World`) with ``np.random.default_rng(seed)``.

    Parameters
    ----------
    world : int or World
    seed : int
        Seed of everything random in the run (odometry error, motion noise, readings).
    resolution : float
        Cell size of the worlds' grids (when ``world`` is a number).
    scan_every : int
        Control periods per scan (10: a scan every 150 ms).
    odometry : OdometryError
        The systematic odometry error (``OdometryError(0, 0, 0)``: none).
    **scan_options
        Passed to :func:`simulate_scans` (mounts, half_angle, rays, noise, p_random, z_max).

    Returns
    -------
    SlamRun
        ``info`` records the world, the seed, scan_every and the drawn odometry error.

    Raises
    ------
    EBFError
        Invalid arguments.
    """
    w = make_world(world, resolution) if isinstance(world, (int, np.integer)) and not isinstance(world, bool) else world
    if not isinstance(w, World):
        raise EBFError(f"world must be 1, 2 or a World, got {world!r}")
    seed = check_count(seed, "seed", 0)
    scan_every = check_count(scan_every, "scan_every", 1)
    if not isinstance(odometry, OdometryError):
        raise EBFError(f"odometry must be an OdometryError, got {type(odometry).__name__}")
    rng = np.random.default_rng(seed)
    bias = odometry.draw(rng)
    controls, poses = follow_waypoints(w, rng, bias=bias)
    steps = np.arange(0, len(poses), scan_every)
    z_max = scan_options.get("z_max", Z_MAX)
    mounts = scan_options.pop("mounts", None)
    mounts = eight_sonar_mounts() if mounts is None else np.asarray(mounts, float)
    scans = simulate_scans(poses[steps], w, rng, mounts=mounts, **scan_options)
    return SlamRun(controls, DT, poses, steps, scans, mounts, rasterize(w), w.grid, w.segments, z_max,
                   {"world": w.name, "seed": seed, "scan_every": scan_every,
                    "odometry_bias": dict(zip(("s_v", "s_omega", "b_omega"), bias))})


def main(argv=None) -> None:
    """Command line: simulate a run and save it as .npz (see the module docstring).

    Parameters
    ----------
    argv : list of str, optional
        Arguments (default: ``sys.argv[1:]``).
    """
    p = argparse.ArgumentParser(description="Simulate a sonar robot run (thesis Sect. 4.5) and save it as .npz")
    p.add_argument("--world", type=int, default=1, choices=(1, 2))
    p.add_argument("--out", required=True)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--resolution", type=float, default=0.15)
    a = p.parse_args(argv)
    run = simulate(a.world, a.seed, a.resolution)
    run.save(a.out)
    print(f"{run.info['world']}: {len(run.controls)} controls, {len(run.scans)} scans, "
          f"grid {run.grid.shape[0]}x{run.grid.shape[1]} -> {a.out}")


if __name__ == "__main__":
    main()
