"""Bearings-only tracking on a grid (thesis Sect. 3.6, Eq. 3.47–3.53), and the filters run on it.

State x = (d, y, x): a destination d ∈ {n, w, s, e} and a cell of an H × W grid (100 × 100 in the
thesis, 40 000 states). Arrays over the state have shape (4, H, W), indexed ``[d, y, x]``; y grows
southwards, so "north" is y − 1 as in Eq. (3.47). A set of states is a boolean (4, H, W) array and a
sample set of K sets a (K, 4, H, W) array.

* Motion area A(x) (Eq. 3.47): the three cells one step towards the destination.
* The object pauses (R = 1) with the true, unknown probability π_R; otherwise it moves to a cell of
  A(x) drawn uniformly. A move that would leave the grid leaves the state unchanged.
* Evidential transition (Eq. 3.50–3.51): vacuous on R, so m[x](·) is categorical on
  (A(x) × {d}) ∪ {x} — the sample's dilation by A on each destination layer
  (:func:`evidential_transition`, the set-valued fast path of :func:`ebf.filtering.epf_predict`).
* Probabilistic transition (Eq. 3.48–3.49): uniform on R and on A: stay with 1/2, each cell of A with
  1/6 (:func:`bayes_transition` for the exact grid filter, :func:`bayes_sampler` for particles).
* Bearing sensor at a fixed position (the grid centre, between cells), z = atan2(y − s_y, x − s_x)
  + noise with σ = 0.15 (Eq. 3.53); both filters use the consonant plausibility of Aregui & Denœux
  (Eq. 3.52), whose pignistic transformation is the Gaussian N(μ, σ²) the measurements are drawn from.

Run ``python -m data_generators.tracking --out run.npz --seed 1 --pi-r 0.1`` to write one run (true
states, bearings, likelihood maps and parameters) for other implementations.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass, field

import numpy as np
from scipy.special import log_ndtr

import ebf

__all__ = [
    "DESTINATIONS", "SIGMA", "GRID", "TrackingRun", "motion_offsets", "evidential_transition",
    "evidential_focal_set_transition", "bayes_transition", "bayes_sampler", "bearing",
    "bearing_plausibility", "likelihood_map", "simulate", "load", "save", "expected_distance",
    "track_epf", "track_bayes_grid", "track_bpf", "main",
]

DESTINATIONS = ("n", "w", "s", "e")
SIGMA = 0.15
GRID = 100

#: (dy, dx) of the three cells of A(x) for each destination (Eq. 3.47)
_OFFSETS = {
    "n": ((-1, -1), (-1, 0), (-1, 1)),
    "s": ((1, -1), (1, 0), (1, 1)),
    "w": ((-1, -1), (0, -1), (1, -1)),
    "e": ((-1, 1), (0, 1), (1, 1)),
}


def motion_offsets(destination: str) -> tuple:
    """The (dy, dx) offsets of A(x) for a destination (Eq. 3.47)."""
    if destination not in _OFFSETS:
        raise ebf.EBFError(f"unknown destination {destination!r}; choose one of {DESTINATIONS}")
    return _OFFSETS[destination]


def _shift(a: np.ndarray, dy: int, dx: int) -> np.ndarray:
    """out[..., y, x] = a[..., y − dy, x − dx] (zero where that is outside the grid): move mass by (dy, dx)."""
    out = np.zeros_like(a)
    H, W = a.shape[-2:]
    ys, yd = (slice(0, H - dy), slice(dy, H)) if dy >= 0 else (slice(-dy, H), slice(0, H + dy))
    xs, xd = (slice(0, W - dx), slice(dx, W)) if dx >= 0 else (slice(-dx, W), slice(0, W + dx))
    out[..., yd, xd] = a[..., ys, xs]
    return out


def _check_state(a: np.ndarray, what: str) -> None:
    if a.ndim < 3 or a.shape[-3] != 4:
        raise ebf.EBFError(f"{what} must have shape (..., 4, H, W) (destination, y, x), got {a.shape}")


def evidential_transition(samples: np.ndarray) -> np.ndarray:
    """Set-valued evidential transition (Eq. 3.50–3.51): X ↦ ∪_{x∈X} (A(x) × {x_d}) ∪ {x}.

    ``samples`` is a boolean array (..., 4, H, W); cells of A outside the grid are dropped (the
    object stays, and x itself is in the focal set anyway). Vacuous on R: staying and moving are
    both possible, with no commitment to either.
    """
    X = np.asarray(samples)
    _check_state(X, "samples")
    out = X.copy()
    H, W = X.shape[-2:]
    for d, name in enumerate(DESTINATIONS):
        for dy, dx in _OFFSETS[name]:  # out[y + dy, x + dx] |= X[y, x] where both are on the grid
            dst = out[..., d, max(dy, 0):H + min(dy, 0), max(dx, 0):W + min(dx, 0)]
            dst |= X[..., d, max(-dy, 0):H + min(-dy, 0), max(-dx, 0):W + min(-dx, 0)]
    return out


def evidential_focal_set_transition(H: int, W: int) -> ebf.filtering.FocalSetTransition:
    """The same model through the general interface: one categorical focal set per state (small grids; tests)."""
    N = 4 * H * W
    eye = np.eye(N, dtype=bool).reshape(N, 4, H, W)
    pool = evidential_transition(eye).reshape(N, N)
    return ebf.filtering.FocalSetTransition(pool, np.arange(N)[:, None], np.ones((N, 1)))


def bayes_transition(p: np.ndarray) -> np.ndarray:
    """Probabilistic prediction with Eq. (3.48)–(3.49): stay 1/2, each cell of A(x) 1/6.

    Probability that would leave the grid stays where it is. ``p`` has shape (..., 4, H, W).
    """
    p = np.asarray(p)
    _check_state(p, "p")
    out = 0.5 * p
    for d, name in enumerate(DESTINATIONS):
        layer = p[..., d, :, :] / 6.0
        for dy, dx in _OFFSETS[name]:
            moved = _shift(layer, dy, dx)
            out[..., d, :, :] += moved
            # what did not arrive anywhere stays: layer − (mass that left and landed) = boundary loss
            out[..., d, :, :] += layer - _shift(moved, -dy, -dx)
    return out


def _move(d, y, x, pause_prob: float, H: int, W: int, rng: np.random.Generator):
    n = np.size(d)
    offs = np.array([_OFFSETS[name] for name in DESTINATIONS])  # (4, 3, 2)
    pick = rng.integers(3, size=n)
    dy, dx = offs[d, pick, 0], offs[d, pick, 1]
    move = rng.random(n) >= pause_prob
    ny, nx = y + dy * move, x + dx * move
    inside = (ny >= 0) & (ny < H) & (nx >= 0) & (nx < W)
    return np.where(inside, ny, y), np.where(inside, nx, x)


def bayes_sampler(H: int = GRID, W: int = GRID, pause_prob: float = 0.5):
    """Particle sampler for Eq. (3.48)–(3.49) on flat state indices (for :func:`ebf.filtering.bpf_predict`)."""
    def sample(particles: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        d, y, x = np.unravel_index(particles, (4, H, W))
        ny, nx = _move(d, y, x, pause_prob, H, W, rng)
        return np.ravel_multi_index((d, ny, nx), (4, H, W))
    return sample


def bearing(y, x, sensor) -> np.ndarray:
    """μ = atan2(y − s_y, x − s_x) (Eq. 3.53), the angle of a position seen from the sensor (s_y, s_x)."""
    return np.arctan2(np.asarray(y) - sensor[0], np.asarray(x) - sensor[1])


def bearing_plausibility(z, mu, sigma: float = SIGMA) -> np.ndarray:
    """pl[x](z; μ, σ) of Eq. (3.52) (Aregui & Denœux 2008), the angle difference wrapped to (−π, π].

    With s = |z − μ|/σ: pl = 2 s φ(s) + 2 Φ(−s) (φ, Φ the standard normal pdf and cdf), computed in
    log space (log-sum-exp of log(2sφ(s)) and log(2Φ(−s))), so values far in the tail are exact
    rather than 0. pl = 1 at z = μ.
    """
    diff = np.angle(np.exp(1j * (np.asarray(z, dtype=float) - np.asarray(mu, dtype=float))))
    s = np.abs(diff) / sigma
    with np.errstate(divide="ignore"):
        log_a = np.log(2 * s) - 0.5 * s**2 - 0.5 * np.log(2 * np.pi)
    log_b = np.log(2.0) + log_ndtr(-s)
    return np.minimum(np.exp(np.logaddexp(log_a, log_b)), 1.0)


def likelihood_map(z: float, H: int = GRID, W: int = GRID, sensor=None, sigma: float = SIGMA) -> np.ndarray:
    """l(x) = pl[x](z) for every state, shape (4, H, W) (the bearing does not depend on d)."""
    sensor = _default_sensor(H, W) if sensor is None else sensor
    yy, xx = np.mgrid[0:H, 0:W]
    pos = bearing_plausibility(z, bearing(yy, xx, sensor), sigma)
    return np.broadcast_to(pos, (4, H, W))


def _default_sensor(H: int, W: int) -> tuple[float, float]:
    return ((H - 1) / 2, (W - 1) / 2)  # the grid centre, between cells, so μ is defined everywhere


@dataclass
class TrackingRun:
    """One simulated run: true states (T+1, 3) as (d, y, x) and bearings z_1..z_T."""
    states: np.ndarray
    bearings: np.ndarray
    pi_r: float
    sensor: tuple
    sigma: float = SIGMA
    shape: tuple = (4, GRID, GRID)
    seed: int | None = None
    _liks: list = field(default_factory=list, repr=False)

    @property
    def steps(self) -> int:
        return len(self.bearings)

    def likelihood(self, t: int) -> np.ndarray:
        """Likelihood map (4, H, W) of bearing z_{t+1} (t = 0 … T−1)."""
        if not self._liks:
            _, H, W = self.shape
            self._liks.extend(likelihood_map(z, H, W, self.sensor, self.sigma) for z in self.bearings)
        return self._liks[t]

    @property
    def positions(self) -> np.ndarray:
        """True (y, x) positions, shape (T+1, 2)."""
        return self.states[:, 1:]


def simulate(rng: np.random.Generator, steps: int = 100, pi_r: float = 0.1, start=(48, 5), destination: str = "e",
             H: int = GRID, W: int = GRID, sensor=None, sigma: float = SIGMA) -> TrackingRun:
    """Draw a trajectory from the true motion model (pause with ``pi_r``, else uniform on A) and its bearings.

    ``start`` is the (y, x) cell of x_0; observations z_1..z_T are taken after each transition,
    z_t ~ N(μ(x_t), σ²) (the pignistic transformation of Eq. 3.52).
    """
    ebf.check_rng(rng)
    if not 0 <= pi_r <= 1:
        raise ebf.EBFError(f"pi_r is a probability, got {pi_r}")
    d = DESTINATIONS.index(destination) if destination in DESTINATIONS else motion_offsets(destination)
    sensor = _default_sensor(H, W) if sensor is None else tuple(sensor)
    states = np.empty((steps + 1, 3), dtype=np.int64)
    states[0] = (d, *start)
    for t in range(1, steps + 1):
        y, x = _move(np.array([d]), states[t - 1, 1:2], states[t - 1, 2:3], pi_r, H, W, rng)
        states[t] = (d, y[0], x[0])
    mu = bearing(states[1:, 1], states[1:, 2], sensor)
    z = np.angle(np.exp(1j * (mu + sigma * rng.standard_normal(steps))))
    return TrackingRun(states, z, pi_r, sensor, sigma, (4, H, W))


def save(run: TrackingRun, path: str) -> None:
    """Write a run to ``.npz``: states, bearings, the likelihood maps per position (T, H, W) and parameters."""
    liks = np.stack([run.likelihood(t)[0] for t in range(run.steps)])
    np.savez_compressed(path, states=run.states, bearings=run.bearings, likelihoods=liks, pi_r=run.pi_r,
                        sensor=np.asarray(run.sensor), sigma=run.sigma, shape=np.asarray(run.shape),
                        destinations=np.asarray(DESTINATIONS), seed=-1 if run.seed is None else run.seed)


def load(path: str) -> TrackingRun:
    """Read a run written by :func:`save` (or the CLI)."""
    with np.load(path) as f:
        seed = int(f["seed"])
        return TrackingRun(f["states"], f["bearings"], float(f["pi_r"]), tuple(f["sensor"].tolist()), float(f["sigma"]),
                           tuple(int(v) for v in f["shape"]), None if seed < 0 else seed)


# -------------------------------------------------------------------------------------------------
# the filters on this problem (thin loops over ebf calls) and the error measure of Fig. 3.11
# -------------------------------------------------------------------------------------------------

def expected_distance(position_probabilities: np.ndarray, true_position) -> float:
    """E‖T_t − X_t‖ = Σ_cells P(cell) ‖cell − T_t‖, the tracking error of Fig. 3.11 (P over (H, W))."""
    H, W = position_probabilities.shape
    yy, xx = np.mgrid[0:H, 0:W]
    dist = np.hypot(yy - true_position[0], xx - true_position[1])
    return float((position_probabilities * dist).sum() / position_probabilities.sum())


def track_epf(run: TrackingRun, K: int, rng: np.random.Generator, *, snapshots=(), method: str = "multinomial",
              on_total_conflict: str = "vacuous", callback=None) -> dict:
    """Evidential particle filter from the vacuous prior (K copies of Θ) on a run.

    Per step: :func:`ebf.filtering.epf_predict` with :func:`evidential_transition`, then
    :func:`ebf.filtering.epf_correct`. Returns the tracking error (pignistic transformation of the marginal
    position belief, Sect. 3.6), the marginal destination plausibility (Fig. 3.10) per step, and the
    marginal position plausibility (Fig. 3.9) at the requested ``snapshots`` (step numbers 1..T).
    """
    X = ebf.vacuous_samples(K, run.shape)
    errors, dest_pl, maps = [], [], {}
    for t in range(run.steps):
        X = ebf.filtering.epf_predict(X, evidential_transition)
        X = ebf.filtering.epf_correct(X, run.likelihood(t), rng, method=method, on_total_conflict=on_total_conflict)
        pos = ebf.project_samples(X, (1, 2))
        errors.append(expected_distance(ebf.sample_pignistic(pos), run.positions[t + 1]))
        dest_pl.append(ebf.marginal_plausibility(ebf.project_samples(X, 0)))
        if t + 1 in snapshots:
            maps[t + 1] = ebf.marginal_plausibility(pos)
        if callback is not None:
            callback(t + 1, X)
    return {"error": np.array(errors), "destination_pl": np.array(dest_pl), "position_pl": maps}


def track_bayes_grid(run: TrackingRun) -> dict:
    """Exact Bayesian grid filter (Eq. 3.11, 3.14 with Eq. 3.48–3.49) from the uniform prior."""
    p = np.full(run.shape, 1.0 / np.prod(run.shape))
    errors, dest = [], []
    for t in range(run.steps):
        p = ebf.filtering.bayes_correct(ebf.filtering.bayes_predict(p, bayes_transition), run.likelihood(t))
        errors.append(expected_distance(p.sum(axis=0), run.positions[t + 1]))
        dest.append(p.sum(axis=(1, 2)))
    return {"error": np.array(errors), "destination_p": np.array(dest)}


def track_bpf(run: TrackingRun, K: int, rng: np.random.Generator, *, method: str = "multinomial") -> dict:
    """Bayesian SIR particle filter (Eq. 3.48–3.49) from K uniform particles.

    If every particle has likelihood 0 (it has lost the target) the step raises in ebf; here that
    step keeps the particles unresampled and is counted in ``lost``.
    """
    _, H, W = run.shape
    N = int(np.prod(run.shape))
    x = rng.integers(N, size=K)
    sampler = bayes_sampler(H, W)
    errors, lost = [], 0
    for t in range(run.steps):
        x = ebf.filtering.bpf_predict(x, sampler, rng)
        try:
            x = ebf.filtering.bpf_correct(x, run.likelihood(t), rng, method=method)
        except ebf.TotalConflictError:
            lost += 1
        p = ebf.filtering.particle_distribution(x, N).reshape(run.shape).sum(axis=0)
        errors.append(expected_distance(p, run.positions[t + 1]))
    return {"error": np.array(errors), "lost": lost}


def main(argv=None) -> None:
    """CLI: simulate one run and write it to ``.npz``."""
    ap = argparse.ArgumentParser(prog="python -m data_generators.tracking", description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True, help="output .npz path")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--pi-r", type=float, default=0.1, help="true pause probability π_R (default 0.1)")
    ap.add_argument("--steps", type=int, default=100)
    ap.add_argument("--grid", type=int, default=GRID, help="grid side (default 100: 40 000 states)")
    ap.add_argument("--start", type=int, nargs=2, default=(48, 5), metavar=("Y", "X"))
    ap.add_argument("--destination", choices=DESTINATIONS, default="e")
    ap.add_argument("--sigma", type=float, default=SIGMA)
    a = ap.parse_args(argv)
    run = simulate(np.random.default_rng(a.seed), a.steps, a.pi_r, tuple(a.start), a.destination, a.grid, a.grid,
                   sigma=a.sigma)
    run.seed = a.seed
    save(run, a.out)
    print(f"wrote {a.out}: {run.steps} steps, start {tuple(run.states[0, 1:])}, end {tuple(run.states[-1, 1:])}")


if __name__ == "__main__":
    main()
