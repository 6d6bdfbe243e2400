"""Probabilistic motion model of a differential-drive robot (thesis Sect. 4.4.1, Eq. 4.24–4.28).

A pose is x = (x, y, φ) (Eq. 4.2), a control u = (v, ω) (Eq. 4.6). The noise-free motion g first
turns by ωΔt and then drives vΔt along the new heading (Eq. 4.24); the actual pose adds Gaussian
noise ε_u ~ N(0, Σ_u) with Σ_u = diag(σ_x², σ_y², σ_φ²)·Δt (Eq. 4.25–4.27), so the noise of a
stretch of motion grows with its duration, not with the number of steps it is cut into.
The thesis' values are σ_x = σ_y ≈ 1.6·10⁻² m and σ_φ ≈ 0.48° (per √s) and Δt ≈ 15 ms.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import EBFError
from ..validation import check_rng

__all__ = ["MotionModel", "motion_g", "sample_motion", "sample_paths", "motion_density", "wrap_angle"]


def wrap_angle(a):
    """Angles mapped to [−π, π)."""
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


@dataclass(frozen=True)
class MotionModel:
    """Parameters of Eq. (4.27): noise standard deviations per √second.

    Attributes
    ----------
    sigma_x, sigma_y : float
        Position noise in m/√s (thesis: 1.6·10⁻²).
    sigma_phi : float
        Heading noise in rad/√s (thesis: 0.48°).
    """

    sigma_x: float = 1.6e-2
    sigma_y: float = 1.6e-2
    sigma_phi: float = float(np.deg2rad(0.48))

    def __post_init__(self):
        for name in ("sigma_x", "sigma_y", "sigma_phi"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v >= 0):
                raise EBFError(f"{name} must be a finite non-negative number, got {v!r}")

    def covariance(self, dt: float) -> np.ndarray:
        """Σ_u of Eq. (4.27) for a time step ``dt`` (seconds)."""
        if not dt >= 0:
            raise EBFError(f"the time step must be non-negative, got {dt!r}")
        return np.diag([self.sigma_x ** 2, self.sigma_y ** 2, self.sigma_phi ** 2]) * dt


def motion_g(pose, control, dt: float) -> np.ndarray:
    """The noise-free motion g(x_{t−1}, u_t) of Eq. (4.24), vectorised over leading axes.

    Parameters
    ----------
    pose : array (..., 3)
        x_{t−1} = (x, y, φ).
    control : array (..., 2)
        u_t = (v, ω), broadcast against ``pose``.
    dt : float
        Δt in seconds.

    Examples
    --------
    >>> motion_g([0.0, 0.0, 0.0], [1.0, np.pi / 2], 1.0).round(12).tolist()
    [0.0, 1.0, 1.570796326795]
    """
    pose = np.asarray(pose, dtype=float)
    control = np.asarray(control, dtype=float)
    if pose.shape[-1] != 3 or control.shape[-1] != 2:
        raise EBFError(f"poses need a last axis of 3 (x, y, φ) and controls of 2 (v, ω); got {pose.shape}, {control.shape}")
    v, w = control[..., 0], control[..., 1]
    heading = pose[..., 2] + w * dt
    return np.stack(np.broadcast_arrays(pose[..., 0] + np.cos(heading) * v * dt,
                                        pose[..., 1] + np.sin(heading) * v * dt,
                                        heading), axis=-1)


def sample_motion(poses, control, dt: float, model: MotionModel, rng: np.random.Generator) -> np.ndarray:
    """Draw x_t ~ p(x_t | x_{t−1}, u_t) = N(g(x_{t−1}, u_t), Σ_u) for all particles at once (Eq. 4.25–4.28).

    ``poses`` has shape (K, 3); one (K, 3) block of standard normals is drawn from ``rng`` per call.
    """
    check_rng(rng)
    mean = motion_g(poses, control, dt)
    scale = np.sqrt(np.array([model.sigma_x ** 2, model.sigma_y ** 2, model.sigma_phi ** 2]) * dt)
    return mean + rng.standard_normal(mean.shape) * scale


def sample_paths(start, controls, dt: float, model: MotionModel, n_paths: int, rng: np.random.Generator) -> np.ndarray:
    """``n_paths`` paths x_{0:T} drawn from the motion model alone (Eq. 4.25–4.28), all at once.

    The draws are those of T calls of :func:`sample_motion` on ``n_paths`` poses with the same
    ``rng`` (one (n, 3) block of normals per control), but computed as cumulative sums over time:
    the heading after control t is φ₀ + Σ_{i≤t}(ω_i Δt + ε_φ,i), and step t translates along the
    heading before its noise, φ_{t−1} + ω_t Δt (g turns, then drives, Eq. 4.24).

    This is the path a particle filter follows when its weights carry no information: its most
    likely particle is one such path, whose error is about √2 times the error of dead reckoning
    (the true path and the sampled one each add independent noise of the same size to g).

    Returns
    -------
    array (T + 1, n_paths, 3)
    """
    check_rng(rng)
    if int(n_paths) < 1:
        raise EBFError(f"n_paths must be at least 1, got {n_paths!r}")
    start = np.asarray(start, dtype=float)
    u = np.asarray(controls, dtype=float)
    if start.shape != (3,):
        raise EBFError(f"start must be one pose (x, y, φ), got shape {start.shape}")
    if u.ndim != 2 or u.shape[1] != 2:
        raise EBFError(f"controls must have shape (T, 2), one (v, ω) per time step; got shape {u.shape}")
    scale = np.sqrt(np.diag(model.covariance(dt)))
    eps = rng.standard_normal((u.shape[0], int(n_paths), 3)) * scale
    turn = np.cumsum(u[:, 1] * dt)[:, None]                       # Σ_{i≤t} ω_i Δt
    noise_phi = np.cumsum(eps[..., 2], axis=0)                      # Σ_{i≤t} ε_φ,i
    heading = start[2] + turn + np.vstack((np.zeros((1, int(n_paths))), noise_phi[:-1]))  # φ_{t−1} + ω_t Δt
    step = u[:, :1] * dt
    x = start[0] + np.cumsum(np.cos(heading) * step + eps[..., 0], axis=0)
    y = start[1] + np.cumsum(np.sin(heading) * step + eps[..., 1], axis=0)
    out = np.empty((u.shape[0] + 1, int(n_paths), 3))
    out[0] = start
    out[1:, :, 0], out[1:, :, 1], out[1:, :, 2] = x, y, start[2] + turn + noise_phi
    return out


def motion_density(pose, previous, control, dt: float, model: MotionModel) -> np.ndarray:
    """p(x_t | x_{t−1}, u_t) of Eq. (4.28), with the heading difference wrapped to [−π, π)."""
    d = np.asarray(pose, dtype=float) - motion_g(previous, control, dt)
    d[..., 2] = wrap_angle(d[..., 2])
    var = np.diag(model.covariance(dt))
    if np.any(var <= 0):
        raise EBFError("the density needs positive noise variances (dt > 0 and all sigmas > 0)")
    return np.exp(-0.5 * np.sum(d ** 2 / var, axis=-1)) / np.sqrt((2 * np.pi) ** 3 * np.prod(var))
