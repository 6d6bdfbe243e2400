"""A seeded sonar-robot simulator for the SLAM experiments of thesis Sect. 4.5 (our own; the thesis used MRPT).

Worlds are lists of wall segments; the ground truth occupancy grid is their rasterization.
A differential-drive robot follows a list of waypoints with a simple feedback controller,
issuing controls u = (v, ω) every Δt = 15 ms (the thesis' Δt, Sect. 4.4.1). Its true motion is
the thesis' motion model, x_t = g(x_{t−1}, u_t) + ε_u with Σ_u = diag(σ_x², σ_y², σ_φ²)·Δt
(Eq. 4.24–4.27, σ_x = σ_y = 1.6 cm/√s, σ_φ = 0.48°/√s), so the recorded controls are the odometry
and the filter's motion model is exactly right.

Every ``scan_every`` control steps (10, i.e. a scan every 150 ms) eight sonars at the robot's
centre, mounted every 45°, fire 30° cones. A sonar's range is the closest wall hit by any of
``rays`` rays spread evenly across its cone, plus Gaussian noise (σ = 5 cm); with probability
``p_random`` (2 %) the reading is replaced by a uniform one on [0, z_max]; readings at or beyond
z_max = 5 m (no echo) are reported as exactly z_max.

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

from ebf.errors import EBFError
from ebf.slam.gridmap import GridSpec
from ebf.slam.motion import MotionModel, motion_g, wrap_angle
from ebf.slam.cones import eight_sonar_mounts

__all__ = ["World", "SonarRun", "world1", "world2", "make_world", "rasterize", "follow_waypoints",
           "simulate_scans", "simulate", "load_run", "main"]

DT = 0.015          #: control period Δt in seconds (thesis Sect. 4.4.1)
SCAN_EVERY = 10     #: control steps per sonar scan (150 ms)
Z_MAX = 5.0         #: sonar maximum range in metres


@dataclass(frozen=True)
class World:
    """Wall segments (S, 4) as rows (x₁, y₁, x₂, y₂), a waypoint path (P, 2), the start pose and a grid."""

    name: str
    segments: np.ndarray
    waypoints: np.ndarray
    start: np.ndarray
    grid: GridSpec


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
    """The loop world of experiment 1 (our design, see the module docstring)."""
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
    """The hallway-and-eight-rooms building of experiment 2 (Fig. 4.11), 30 m × 19 m."""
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
    """World 1 or 2."""
    if number == 1:
        return world1(resolution)
    if number == 2:
        return world2(resolution)
    raise EBFError(f"there are worlds 1 and 2, not {number!r}")


def rasterize(world: World, grid: GridSpec | None = None) -> np.ndarray:
    """The ground-truth occupancy grid (H, W) of bools: every cell a wall segment passes through."""
    grid = grid or world.grid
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


def follow_waypoints(world: World, rng: np.random.Generator, motion: MotionModel = MotionModel(),
                     v_max: float = 0.6, w_max: float = 0.9, dt: float = DT, tol: float = 0.25,
                     max_steps: int = 200_000):
    """Drive the waypoints with a feedback controller on the true pose; true motion is Eq. (4.25).

    Returns ``controls`` (T, 2) and ``poses`` (T+1, 3) with poses[t] = g(poses[t−1], controls[t−1]) + ε_u.
    """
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
            pose = motion_g(pose, u, dt) + rng.standard_normal(3) * scale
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


def simulate_scans(poses, world: World, rng: np.random.Generator, mounts=None, half_angle=np.deg2rad(15.0),
                   rays: int = 7, noise: float = 0.05, p_random: float = 0.02, z_max: float = Z_MAX) -> np.ndarray:
    """Sonar readings (N, B) for poses (N, 3): closest hit over ``rays`` rays per cone, noise, random readings."""
    poses = np.atleast_2d(poses)
    mounts = eight_sonar_mounts() if mounts is None else np.asarray(mounts, float)
    offsets = np.linspace(-half_angle, half_angle, rays)
    angles = poses[:, 2, None, None] + mounts[None, :, None] + offsets[None, None, :]      # (N, B, R)
    N, B, R = angles.shape
    origins = np.repeat(poses[:, :2], B * R, axis=0)
    d = _ray_hits(origins, angles.ravel(), world.segments, z_max).reshape(N, B, R).min(axis=-1)
    z = d + rng.standard_normal(d.shape) * noise
    rand = rng.random(d.shape) < p_random
    z = np.where(rand, rng.uniform(0, z_max, d.shape), z)
    return np.clip(np.where(z >= z_max, z_max, z), 0.0, z_max)


@dataclass
class SonarRun:
    """One simulated run: everything a SLAM filter and its evaluation need.

    ``scan_steps[n]`` is the control-time index of scan n (poses[scan_steps[n]] is the true pose
    when it was taken); the controls before scan n are controls[scan_steps[n−1]:scan_steps[n]].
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

    @property
    def true_scan_poses(self) -> np.ndarray:
        return self.poses[self.scan_steps]

    def odometry_poses(self) -> np.ndarray:
        """Dead reckoning at every scan: the controls integrated by the noise-free motion g (Eq. 4.24)
        from the true start pose — the baseline a SLAM filter should beat.

        g turns first and then drives, so the heading after control t is φ₀ + Σ_{i≤t} ω_i Δt and
        the position adds v_t Δt along it: two cumulative sums instead of a loop over the controls.
        """
        x0, y0, phi0 = self.poses[0]
        v, w = self.controls[:, 0], self.controls[:, 1]
        phi = phi0 + np.concatenate(([0.0], np.cumsum(w * self.dt)))
        x = x0 + np.concatenate(([0.0], np.cumsum(np.cos(phi[1:]) * v * self.dt)))
        y = y0 + np.concatenate(([0.0], np.cumsum(np.sin(phi[1:]) * v * self.dt)))
        return np.column_stack((x, y, phi))[self.scan_steps]

    def controls_before(self, n: int) -> np.ndarray:
        """The controls between scan n−1 and scan n (empty for n = 0)."""
        if n == 0:
            return self.controls[:0]
        return self.controls[self.scan_steps[n - 1]:self.scan_steps[n]]

    def truncated(self, n_scans: int) -> "SonarRun":
        """The first ``n_scans`` scans of the run."""
        last = self.scan_steps[n_scans - 1]
        return SonarRun(self.controls[:last], self.dt, self.poses[:last + 1], self.scan_steps[:n_scans],
                        self.scans[:n_scans], self.mounts, self.truth, self.grid, self.segments, self.z_max,
                        dict(self.info, truncated_to=n_scans))

    def save(self, path) -> None:
        np.savez_compressed(path, controls=self.controls, dt=self.dt, poses=self.poses, scan_steps=self.scan_steps,
                            scans=self.scans, mounts=self.mounts, truth=self.truth, grid_shape=np.array(self.grid.shape),
                            resolution=self.grid.resolution, origin=np.array(self.grid.origin), segments=self.segments,
                            z_max=self.z_max, info=np.array(repr(self.info)))


def load_run(path) -> SonarRun:
    """Read a run written by :meth:`SonarRun.save` (or the CLI)."""
    f = np.load(path)
    grid = GridSpec(tuple(int(v) for v in f["grid_shape"]), float(f["resolution"]), tuple(float(v) for v in f["origin"]))
    return SonarRun(f["controls"], float(f["dt"]), f["poses"], f["scan_steps"], f["scans"], f["mounts"], f["truth"],
                    grid, f["segments"], float(f["z_max"]), {"saved_info": str(f["info"])})


def simulate(world: int | World = 1, seed: int = 0, resolution: float = 0.15, scan_every: int = SCAN_EVERY,
             **scan_options) -> SonarRun:
    """Simulate a whole run in ``world`` (1, 2 or a :class:`World`) with ``np.random.default_rng(seed)``."""
    w = make_world(world, resolution) if isinstance(world, int) else world
    rng = np.random.default_rng(seed)
    controls, poses = follow_waypoints(w, rng)
    steps = np.arange(0, len(poses), scan_every)
    z_max = scan_options.get("z_max", Z_MAX)
    mounts = scan_options.pop("mounts", None)
    mounts = eight_sonar_mounts() if mounts is None else np.asarray(mounts, float)
    scans = simulate_scans(poses[steps], w, rng, mounts=mounts, **scan_options)
    return SonarRun(controls, DT, poses, steps, scans, mounts, rasterize(w), w.grid, w.segments, z_max,
                    {"world": w.name, "seed": seed, "scan_every": scan_every})


def main(argv=None) -> None:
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
