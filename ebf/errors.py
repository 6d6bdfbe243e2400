"""Exceptions raised by ebf.

Every error a user can cause is a subclass of :class:`EBFError`, itself a
``ValueError``, and its message says what was wrong and what to do about it. Each kind of
failure has one subclass, used the same way everywhere (the checks themselves live in
:mod:`ebf.validation`):

==========================  ===============================================================
:class:`FrameError`         a malformed frame (empty, duplicate or unhashable labels)
:class:`SubsetError`        a subset or element index that does not exist on the frame
:class:`MassError`          masses or weights that are negative, NaN/inf or do not sum to 1
:class:`FrameMismatchError` belief functions on different frames combined or compared
:class:`TotalConflictError` flatly contradictory evidence: a normalized result is undefined
:class:`DogmaticError`      an operation needing m(Θ) > 0 got a dogmatic mass function
:class:`LikelihoodError`    likelihoods outside [0, 1], NaN, or of the wrong shape
:class:`FrameTooLargeError` a dense 2^n representation would not fit in memory
:class:`AccuracyError`      floating point cannot give a trustworthy answer (underflow, overflow,
                            near-total conflict); the message names the exact alternative
:class:`OptionError`        an unknown ``method=``/``strategy=``/``rule=`` ... string
:class:`ShapeError`         an array argument of the wrong shape, dtype, or with NaN/inf entries
:class:`RandomStateError`   a missing or wrong random generator (pass ``np.random.default_rng(seed)``)
==========================  ===============================================================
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
    "OptionError",
    "ShapeError",
    "RandomStateError",
    "ParameterError",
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


class OptionError(EBFError):
    """An option string (``method=``, ``strategy=``, ``rule=``, ...) is not one of the accepted values."""


class ShapeError(EBFError):
    """An array argument has the wrong shape or dtype, or holds NaN/inf where finite numbers are needed."""


class RandomStateError(EBFError):
    """No explicit ``numpy.random.Generator`` was passed where randomness is needed."""


class ParameterError(EBFError):
    """A scalar parameter (a count, a rate, a tolerance, a logarithm's base ...) is not a number of the
    right kind or lies outside its range."""
