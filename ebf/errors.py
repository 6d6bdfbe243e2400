"""Exceptions raised by ebf.

Every error a user can cause is a subclass of :class:`EBFError`, itself a
``ValueError``, and its message says what was wrong and what to do about it. Each kind of
failure has one subclass, used the same way everywhere (the checks themselves live in
:mod:`ebf.validation`):

==============================  ===============================================================
:class:`FrameError`             a malformed frame (empty, duplicate or unhashable labels), or a
                                frame size that is not a non-negative integer
:class:`SubsetError`            a subset or element index that does not exist on the frame, or
                                masks that are not non-negative integers
:class:`MassError`              masses or weights that are not real numbers (bools, strings,
                                complex), negative, NaN/inf or do not sum to 1; a non-MassFunction
                                where a mass function is needed
:class:`FrameMismatchError`     belief functions on different frames combined or compared
:class:`TotalConflictError`     flatly contradictory evidence: a normalized result is undefined
:class:`DogmaticError`          an operation needing m(Θ) > 0 got a dogmatic mass function
:class:`LikelihoodError`        likelihoods outside [0, 1], NaN, or of the wrong shape
:class:`FrameTooLargeError`     a dense 2^n representation would not fit in memory
:class:`AccuracyError`          floating point cannot give a trustworthy answer (underflow, overflow,
                                near-total conflict); the message names the exact alternative
:class:`OptionError`            an unknown ``method=``/``strategy=``/``rule=`` ... string
:class:`ShapeError`             an array argument of the wrong shape, dtype, or with NaN/inf entries
                                (or zeros where the operation divides by them)
:class:`RandomStateError`       a missing or wrong random generator (pass ``np.random.default_rng(seed)``)
:class:`ParameterError`         a scalar parameter (a count, a rate, a logarithm's base) that is not a
                                number of the right kind or lies outside its range
==============================  ===============================================================

Who raises what
---------------
The main raisers of each class (every public function validates its arguments with the checkers
of :mod:`ebf.validation`, so the checker named here is behind many more functions):

``FrameError``
    :class:`~ebf.frame.Frame`, :class:`~ebf.product.ProductFrame`, :func:`~ebf.frame.mask_dtype`,
    :func:`~ebf.transforms.check_dense_size`.
``SubsetError``
    :meth:`Frame.mask <ebf.frame.Frame.mask>` (so every function taking a subset),
    :meth:`MassFunction.from_arrays <ebf.mass.MassFunction.from_arrays>`,
    :func:`~ebf.frame.popcount`, :func:`~ebf.frame.masks_to_bool`,
    :func:`~ebf.validation.check_index`.
``MassError``
    :class:`~ebf.mass.MassFunction` and its constructors (``from_arrays``, ``from_dense``,
    ``simple``, ``bayesian``, ``consonant``, ``from_possibility``) through
    :func:`~ebf.validation.as_masses`; :func:`~ebf.validation.as_probability_vector`;
    :func:`~ebf.rules.combine` and every rule given a non-MassFunction;
    :func:`~ebf.rules.dubois_prade` (unnormalized inputs); :func:`~ebf.discounting.discount`.
``FrameMismatchError``
    :func:`~ebf.mass.same_frame`, hence every combination rule and comparison;
    :func:`~ebf.product.vacuous_extension`.
``TotalConflictError``
    :func:`~ebf.rules.dempster` (and its two forms), :meth:`MassFunction.normalize
    <ebf.mass.MassFunction.normalize>`, :func:`~ebf.conditioning.condition`,
    :func:`~ebf.decision.pignistic_vector` of m(∅) = 1.
``DogmaticError``
    :func:`~ebf.rules.cautious` (and its two forms), ``MassFunction.w`` and
    ``to_dense("w")``.
``LikelihoodError``
    :func:`~ebf.validation.as_likelihoods`, hence the generalized Bayesian theorem
    (:mod:`ebf.generalized_bayes`) and the filters' correction steps.
``FrameTooLargeError``
    :func:`~ebf.transforms.check_dense_size`, hence every dense transform, ``to_dense``,
    ``from_dense`` and the dense forms of the rules; ``MassFunction.w`` on large frames.
``AccuracyError``
    :func:`~ebf.rules.conjunctive`, :func:`~ebf.rules.dempster` and :func:`~ebf.rules.conflict`
    when near-total conflict defeats the dense form and the pairwise one is too large;
    :func:`~ebf.rules.conjunctive_by_commonalities` / :func:`~ebf.rules.dempster_by_commonalities`
    when 1 − K sinks into rounding; :func:`~ebf.rules.cautious` and ``to_dense("w")`` when float
    products of weights overflow; the dense transforms on float overflow.
``OptionError``
    :func:`~ebf.validation.check_option`: :func:`~ebf.rules.combine` (``rule=``),
    ``to_dense``/``from_dense`` (``representation=``), :func:`~ebf.transforms.transform_inplace`
    (``op=``), the samplers' ``method=``.
``ShapeError``
    :func:`~ebf.validation.as_finite_array`; the dense transforms (:mod:`ebf.transforms`);
    :func:`~ebf.frame.bool_to_masks`.
``RandomStateError``
    :func:`~ebf.validation.check_rng`, hence every sampling function (``rng`` argument).
``ParameterError``
    :func:`~ebf.validation.check_count`, :func:`~ebf.validation.check_real` (unless the caller names
    a more specific class); :func:`~ebf.rules.conflict` (``base``).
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
