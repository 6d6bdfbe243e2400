"""Oracles shared by the sample tests (tests/test_samples.py) and the particle-filter tests.

Tolerances come from the sample size. For K i.i.d. draws from a distribution on s outcomes the
total variation distance TV of the empirical distribution satisfies E[TV] <= sqrt(s/K)/2, and TV
changes by at most 1/K when one draw changes, so by McDiarmid's inequality
P(TV > sqrt(s/K)/2 + sqrt(log(1/δ)/(2K))) <= δ. We use δ = 1e-9 (`tv_bound`). Resampled sets are
not i.i.d.; there the bound gets a factor for the importance-weight spread (stated in each test).
"""

import numpy as np

import ebf

tv_bound = ebf.total_variation_bound


def tv(samples: np.ndarray, exact: ebf.MassFunction) -> float:
    """Total variation by its definition, over the union of the focal sets (oracle for sample_total_variation)."""
    emp = ebf.empirical_mass_function(samples, exact.frame)
    sets = set(emp.focal_sets()) | set(exact.focal_sets())
    value = 0.5 * sum(abs(float(emp[A]) - float(exact[A])) for A in sets)
    assert abs(value - ebf.sample_total_variation(samples, exact)) < 1e-12
    return value


def random_mass(frame, rng, n_focal):
    """A random float mass function with ``n_focal`` (not necessarily distinct) non-empty focal sets."""
    masks = rng.integers(1, 1 << frame.n, size=n_focal)
    w = rng.integers(1, 10, size=n_focal).astype(float)
    return ebf.MassFunction.from_arrays(frame, masks, w / w.sum())
