"""Probabilistic motion model of a differential-drive robot (thesis Sect. 4.4.1, Eq. 4.24–4.28).

A pose is x = (x, y, φ) (Eq. 4.2), a control u = (v, ω) (Eq. 4.6). The noise-free motion g first
turns by ωΔt and then drives vΔt along the new heading (Eq. 4.24); the actual pose adds Gaussian
noise ε_u ~ N(0, Σ_u) with Σ_u = diag(σ_x², σ_y², σ_φ²)·Δt (Eq. 4.25–4.27), so the noise of a
stretch of motion grows with its duration, not with the number of steps it is cut into.
The thesis' values are σ_x = σ_y ≈ 1.6·10⁻² m and σ_φ ≈ 0.48° (per √s) and Δt ≈ 15 ms.

Every function checks its arguments: poses and controls must be finite arrays whose last axis
is 3 (x, y, φ) and 2 (v, ω) (:class:`ShapeError` otherwise — a (2, 3) array of controls is not
read as three controls), Δt a finite number ≥ 0, and the model a :class:`MotionModel`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..errors import EBFError, ShapeError
from ..validation import as_finite_array, check_count, check_real, check_rng

__all__ = ["MotionModel", "motion_g", "sample_motion", "sample_motion_sequence", "sample_paths", "motion_density",
           "wrap_angle"]


def wrap_angle(a: ArrayLike) -> np.ndarray:
    """Angles mapped to [−π, π).

    Parameters
    ----------
    a : array_like
        Finite angles in radians.

    Returns
    -------
    numpy.ndarray
        The angles modulo 2π, in [−π, π); same shape.

    Raises
    ------
    ShapeError
        Non-real or non-finite angles.

    Examples
    --------
    >>> wrap_angle([np.pi, 3 * np.pi / 2]).tolist()
    [-3.141592653589793, -1.5707963267948966]
    """
    out = (as_finite_array(a, "the angles") + np.pi) % (2 * np.pi) - np.pi
    return np.where(out >= np.pi, -np.pi, out)[()]  # (a + π) % 2π can round up to 2π for tiny negative a


@dataclass(frozen=True)
class MotionModel:
    """Parameters of Eq. (4.27): noise standard deviations per √second.

    Attributes
    ----------
    sigma_x, sigma_y : float
        Position noise in m/√s (thesis: 1.6·10⁻²), finite and ≥ 0.
    sigma_phi : float
        Heading noise in rad/√s (thesis: 0.48°), finite and ≥ 0.

    Raises
    ------
    EBFError
        A standard deviation that is not a finite number ≥ 0.
    """

    sigma_x: float = 1.6e-2
    sigma_y: float = 1.6e-2
    sigma_phi: float = float(np.deg2rad(0.48))

    def __post_init__(self) -> None:
        for name in ("sigma_x", "sigma_y", "sigma_phi"):
            object.__setattr__(self, name, check_real(getattr(self, name), name, low=0))

    def covariance(self, dt: float) -> np.ndarray:
        """Σ_u of Eq. (4.27) for a time step ``dt`` (seconds, finite and ≥ 0), shape (3, 3)."""
        return np.diag([self.sigma_x ** 2, self.sigma_y ** 2, self.sigma_phi ** 2]) * _check_dt(dt)


def _check_dt(dt: Any) -> float:
    return check_real(dt, "the time step dt (seconds)", low=0)


def _check_model(model: Any) -> MotionModel:
    if not isinstance(model, MotionModel):
        raise EBFError(f"model must be an ebf.slam.MotionModel, got {type(model).__name__}")
    return model


def _poses(pose: Any, name: str) -> np.ndarray:
    arr = as_finite_array(pose, name)
    if arr.ndim < 1 or arr.shape[-1] != 3:
        raise ShapeError(f"{name} need a last axis of length 3 (x, y, φ) (Eq. 4.2), got shape {arr.shape}")
    return arr


def _controls(control: Any, name: str = "controls") -> np.ndarray:
    arr = as_finite_array(control, name)
    if arr.ndim < 1 or arr.shape[-1] != 2:
        raise ShapeError(f"{name} need a last axis of length 2 (v, ω) (Eq. 4.6), got shape {arr.shape}")
    return arr


def _broadcast(*shapes: tuple[int, ...]) -> tuple[int, ...]:
    try:
        return np.broadcast_shapes(*shapes)
    except ValueError:
        raise ShapeError(f"poses and controls of shapes {', '.join(map(str, shapes))} do not broadcast") from None


def _g(pose: np.ndarray, control: np.ndarray, dt: float) -> np.ndarray:
    v, w = control[..., 0], control[..., 1]
    heading = pose[..., 2] + w * dt
    return np.stack(np.broadcast_arrays(pose[..., 0] + np.cos(heading) * v * dt,
                                        pose[..., 1] + np.sin(heading) * v * dt,
                                        heading), axis=-1)


def _control_sequence(controls) -> np.ndarray:
    """A finite (T, 2) array of controls, one (v, ω) per time step."""
    u = as_finite_array(controls, "controls")
    if u.ndim != 2 or u.shape[1] != 2:
        raise ShapeError(f"controls must have shape (T, 2), one (v, ω) per time step; got shape {u.shape}")
    return u


def _finite(out: np.ndarray, what: str) -> np.ndarray:
    if not np.all(np.isfinite(out)):
        raise ShapeError(f"{what} is not finite: the poses, controls or noise are beyond floating-point range "
                         "(magnitudes near 1e308, or standard deviations near 1e-150); use realistic values")
    return out


def motion_g(pose: ArrayLike, control: ArrayLike, dt: float) -> np.ndarray:
    """The noise-free motion g(x_{t−1}, u_t) of Eq. (4.24), vectorised over leading axes.

    Parameters
    ----------
    pose : array_like (..., 3)
        x_{t−1} = (x, y, φ) (Eq. 4.2), finite.
    control : array_like (..., 2)
        u_t = (v, ω) (Eq. 4.6), finite, broadcast against ``pose``.
    dt : float
        Δt in seconds, finite and ≥ 0.

    Returns
    -------
    numpy.ndarray
        x_t, shape ``broadcast(pose[..., 0], control[..., 0]) + (3,)``; the heading is not wrapped.

    Raises
    ------
    ShapeError
        Non-finite poses or controls, wrong last axes, shapes that do not broadcast.
    EBFError
        A negative or non-finite ``dt``.

    Examples
    --------
    >>> motion_g([0.0, 0.0, 0.0], [1.0, np.pi / 2], 1.0).round(12).tolist()
    [0.0, 1.0, 1.570796326795]
    """
    pose, control, dt = _poses(pose, "poses"), _controls(control), _check_dt(dt)
    _broadcast(pose.shape[:-1], control.shape[:-1])
    return _finite(_g(pose, control, dt), "the motion g")


def sample_motion(poses: ArrayLike, control: ArrayLike, dt: float, model: MotionModel,
                  rng: np.random.Generator) -> np.ndarray:
    """Draw x_t ~ p(x_t | x_{t−1}, u_t) = N(g(x_{t−1}, u_t), Σ_u) for all particles at once (Eq. 4.25–4.28).

    Parameters
    ----------
    poses : array_like (K, 3)
        The particles' poses x_{t−1} (any leading shape is accepted).
    control : array_like (2,) or broadcastable to (K, 2)
        u_t = (v, ω).
    dt : float
        Δt in seconds, finite and ≥ 0.
    model : MotionModel
        The noise of Eq. (4.27).
    rng : numpy.random.Generator
        One block of standard normals of the shape of the result is drawn per call.

    Returns
    -------
    numpy.ndarray
        The new poses, shape ``broadcast(poses, control)`` with a last axis of 3.

    Raises
    ------
    ShapeError, EBFError
        As :func:`motion_g`; a ``model`` that is not a :class:`MotionModel`.
    RandomStateError
        ``rng`` is not a Generator.
    """
    check_rng(rng)
    model = _check_model(model)
    mean = motion_g(poses, control, dt)
    scale = np.sqrt(np.array([model.sigma_x ** 2, model.sigma_y ** 2, model.sigma_phi ** 2]) * float(dt))
    return mean + rng.standard_normal(mean.shape) * scale


def sample_motion_sequence(poses: ArrayLike, controls: ArrayLike, dt: float, model: MotionModel,
                           rng: np.random.Generator) -> np.ndarray:
    """T successive draws of :func:`sample_motion`, one per control, checked once (Eq. 4.25–4.28).

    The prediction of a particle filter between two scans (Eq. 4.12): the same random numbers
    (one block of shape ``(T,) + poses.shape`` is the T blocks of T calls, in order) and the same
    arithmetic as a loop of :func:`sample_motion`, so the result is bit for bit that loop's; only
    the argument checks run once instead of T times.

    Parameters
    ----------
    poses : array_like (K, 3)
        The particles' poses x_{t−1}, finite.
    controls : array_like (T, 2)
        One control (v, ω) per period Δt; T may be 0 (the poses are returned unchanged, as a copy).
    dt : float
        Δt in seconds, finite and ≥ 0.
    model : MotionModel
        The noise of Eq. (4.27).
    rng : numpy.random.Generator

    Returns
    -------
    numpy.ndarray
        The poses after the T controls, shape of ``poses``.

    Raises
    ------
    ShapeError
        Non-finite poses or controls, or controls that are not a (T, 2) array; poses driven beyond
        floating-point range.
    EBFError
        A bad ``dt`` or ``model``.
    RandomStateError
        ``rng`` is not a Generator.
    """
    check_rng(rng)
    model = _check_model(model)
    pose, dt = _poses(poses, "poses"), _check_dt(dt)
    u = _control_sequence(controls)
    scale = np.sqrt(np.array([model.sigma_x ** 2, model.sigma_y ** 2, model.sigma_phi ** 2]) * float(dt))
    eps = rng.standard_normal((len(u),) + pose.shape) if len(u) else ()
    pose = np.array(pose, dtype=float)
    with np.errstate(over="ignore", invalid="ignore"):      # beyond the float range: refused just below
        for control, e in zip(u, eps):
            pose = _g(pose, control, dt) + e * scale
    return _finite(pose, "the predicted poses")


def sample_paths(start: ArrayLike, controls: ArrayLike, dt: float, model: MotionModel, K: int,
                 rng: np.random.Generator) -> np.ndarray:
    """``K`` paths x_{0:T} drawn from the motion model alone (Eq. 4.25–4.28), all at once.

    The draws are those of T calls of :func:`sample_motion` on ``K`` poses with the same
    ``rng`` (one (n, 3) block of normals per control), but computed as cumulative sums over time:
    the heading after control t is φ₀ + Σ_{i≤t}(ω_i Δt + ε_φ,i), and step t translates along the
    heading before its noise, φ_{t−1} + ω_t Δt (g turns, then drives, Eq. 4.24).

    This is the path a particle filter follows when its weights carry no information: its most
    likely particle is one such path, whose error is about √2 times the error of dead reckoning
    (the true path and the sampled one each add independent noise of the same size to g).

    Parameters
    ----------
    start : array_like (3,)
        The pose x_0 (Eq. 4.2), finite.
    controls : array_like (T, 2)
        One control (v, ω) per time step (Eq. 4.6), finite; T may be 0.
    dt : float
        Δt in seconds, finite and ≥ 0.
    model : MotionModel
        The noise of Eq. (4.27).
    K : int
        Number of paths, at least 1.
    rng : numpy.random.Generator
        The source of the noise.

    Returns
    -------
    numpy.ndarray
        Shape (T + 1, K, 3); entry 0 is ``start``.

    Raises
    ------
    ShapeError
        A start that is not one finite pose, controls that are not a finite (T, 2) array.
    EBFError
        A bad ``dt``, ``K`` < 1, or a ``model`` that is not a :class:`MotionModel`.
    RandomStateError
        ``rng`` is not a Generator.
    """
    check_rng(rng)
    model = _check_model(model)
    n = check_count(K, "K (the number of paths)", 1)
    start = as_finite_array(start, "start")
    if start.shape != (3,):
        raise ShapeError(f"start must be one pose (x, y, φ), got shape {start.shape}")
    u = _control_sequence(controls)
    scale = np.sqrt(np.diag(model.covariance(dt)))
    eps = rng.standard_normal((u.shape[0], n, 3)) * scale
    turn = np.cumsum(u[:, 1] * dt)[:, None]                       # Σ_{i≤t} ω_i Δt
    noise_phi = np.cumsum(eps[..., 2], axis=0)                      # Σ_{i≤t} ε_φ,i
    heading = start[2] + turn + np.vstack((np.zeros((1, n)), noise_phi[:-1]))  # φ_{t−1} + ω_t Δt
    step = u[:, :1] * dt
    x = start[0] + np.cumsum(np.cos(heading) * step + eps[..., 0], axis=0)
    y = start[1] + np.cumsum(np.sin(heading) * step + eps[..., 1], axis=0)
    out = np.empty((u.shape[0] + 1, n, 3))
    out[0] = start
    out[1:, :, 0], out[1:, :, 1], out[1:, :, 2] = x, y, start[2] + turn + noise_phi
    return _finite(out, "the sampled paths")


def motion_density(pose: ArrayLike, previous: ArrayLike, control: ArrayLike, dt: float,
                   model: MotionModel) -> np.ndarray:
    """p(x_t | x_{t−1}, u_t) of Eq. (4.28), with the heading difference wrapped to [−π, π).

    Parameters
    ----------
    pose : array_like (..., 3)
        x_t.
    previous : array_like (..., 3)
        x_{t−1}, broadcast against ``pose``.
    control : array_like (..., 2)
        u_t, broadcast against both.
    dt : float
        Δt in seconds, finite and > 0.
    model : MotionModel
        The noise of Eq. (4.27), with all three standard deviations > 0.

    Returns
    -------
    numpy.ndarray
        The Gaussian density, shape of the broadcast leading axes; it may underflow to 0 far
        from g(x_{t−1}, u_t).

    Raises
    ------
    ShapeError
        As :func:`motion_g`.
    EBFError
        ``dt`` = 0 or a zero standard deviation (the density does not exist), a bad ``dt`` or
        ``model``.
    """
    model = _check_model(model)
    pose = _poses(pose, "poses")
    mean = motion_g(previous, control, dt)
    _broadcast(pose.shape, mean.shape)
    d = pose - mean
    d[..., 2] = (d[..., 2] + np.pi) % (2 * np.pi) - np.pi
    var = np.diag(model.covariance(dt))
    if np.any(var <= 0):
        raise EBFError("the density needs positive noise variances (dt > 0 and all sigmas > 0)")
    with np.errstate(over="ignore", invalid="ignore"):
        q = np.sum(d ** 2 / var, axis=-1)
    q = np.where(np.isnan(q), np.inf, q)   # a heading difference that overflowed: density 0
    norm = np.sqrt((2 * np.pi) ** 3 * np.prod(var))
    return _finite(np.exp(-0.5 * q) / norm, "the motion density")
