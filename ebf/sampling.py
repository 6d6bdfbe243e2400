"""Drawing focal-set samples from a mass function (the sample representation of Chapters 3 and 5)."""

from __future__ import annotations

import numpy as np

from .errors import EBFError
from .frame import masks_to_bool
from .mass import MassFunction

__all__ = ["sample_focal_sets"]


def sample_focal_sets(m: MassFunction, size: int, rng: np.random.Generator, *, as_masks: bool = False) -> np.ndarray:
    """Draw ``size`` focal sets independently with probability m(A): the sample representation of Sect. 3.4.

    Parameters
    ----------
    m : MassFunction
    size : int
        Number of samples K.
    rng : numpy.random.Generator
        The only source of randomness (pass ``np.random.default_rng(seed)``).
    as_masks : bool
        Return the K bitmasks instead of the boolean (K, |Θ|) membership matrix.

    Returns
    -------
    ndarray
        Boolean (K, |Θ|) matrix, row k the k-th sampled focal set (or a mask array).
    """
    if not isinstance(rng, np.random.Generator):
        raise EBFError("pass an explicit numpy.random.Generator, e.g. rng=np.random.default_rng(0)")
    if size < 0:
        raise EBFError(f"the number of samples must be >= 0, got {size}")
    p = m.masses.astype(float)
    idx = rng.choice(len(m), size=size, p=p / p.sum())
    masks = m.masks[idx]
    return masks if as_masks else masks_to_bool(masks, m.frame.n)
