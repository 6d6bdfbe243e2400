"""Distances between mass functions (used for the approximation error of Fig. 3.8)."""

from __future__ import annotations

import math

import numpy as np

from .mass import require_mass_function
from .mass import MassFunction, same_frame

__all__ = ["euclidean_distance"]


def euclidean_distance(m1: MassFunction, m2: MassFunction) -> float:
    """‖m1 − m2‖₂ over all subsets: the Euclidean distance of the two 2^n mass vectors (the error of Fig. 3.8).

    Computed on the union of the focal sets, so it never builds a 2^n vector. Chapter 3 reports
    the error of a sampled mass function against the exact one this way.

    Parameters
    ----------
    m1, m2 : MassFunction
        Mass functions on the same frame (exact or float; the distance is a float).

    Returns
    -------
    float
        0 ≤ d ≤ √2.

    Raises
    ------
    MassError
        If an argument is not a MassFunction.
    FrameMismatchError
        If the frames differ.
    """
    require_mass_function(m1, "m1")
    require_mass_function(m2, "m2")
    same_frame(m1, m2)
    masks = np.union1d(m1.masks, m2.masks)
    d = m1.masses_at(masks).astype(float) - m2.masses_at(masks).astype(float)
    return math.sqrt(float(d @ d))
