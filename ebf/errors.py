"""Exceptions raised by ebf.

Every error a user can cause is a subclass of :class:`EBFError`, itself a
``ValueError``, and its message says what was wrong and what to do about it.
"""

from __future__ import annotations

__all__ = [
    "EBFError",
    "FrameError",
    "SubsetError",
    "MassError",
    "FrameMismatchError",
    "TotalConflictError",
    "DogmaticError",
    "LikelihoodError",
    "FrameTooLargeError",
    "AccuracyError",
]


class EBFError(ValueError):
    """Base class of every input error raised by ebf."""


class FrameError(EBFError):
    """A frame of discernment is malformed (empty, duplicate or unhashable labels)."""


class SubsetError(EBFError):
    """A subset could not be read on a frame (unknown label, mask out of range, ...)."""


class MassError(EBFError):
    """Masses are invalid: negative, NaN/inf, or not summing to 1."""


class FrameMismatchError(EBFError):
    """Belief functions defined on different frames were combined or compared."""


class TotalConflictError(EBFError):
    """The evidence is flatly contradictory, so a normalized result is undefined."""


class DogmaticError(EBFError):
    """An operation that needs a non-dogmatic mass function (m(Θ) > 0) got a dogmatic one."""


class LikelihoodError(EBFError):
    """Likelihoods (singleton plausibilities) outside [0, 1] or of the wrong shape."""


class FrameTooLargeError(EBFError):
    """A dense representation (2^n entries) of the frame would not fit in memory."""


class AccuracyError(EBFError):
    """Floating-point arithmetic cannot give a trustworthy answer here (e.g. near-total conflict in a
    dense transform); the message names the exact or pairwise alternative."""
