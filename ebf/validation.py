"""Checks of arguments at the public boundary of ebf — one place for each kind of check.

Every public function of :mod:`ebf` and :mod:`data_generators` validates what it is given with
these helpers, so the same mistake gives the same error class (see :mod:`ebf.errors`) and a
message that says what was wrong and what to do, wherever it is made. Nothing here computes a
thesis quantity.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from fractions import Fraction

from .errors import EBFError, LikelihoodError, MassError, OptionError, ParameterError, RandomStateError, ShapeError, SubsetError

__all__ = [
    "check_rng",
    "check_option",
    "check_count",
    "check_real",
    "as_finite_array",
    "as_probability_vector",
    "as_likelihoods",
    "check_index",
    "as_masses",
]


def _asarray_no_bools(a: Any, name: str, error: type[EBFError]) -> np.ndarray:
    """``np.asarray(a)``, but a (nested) list holding a bool is refused rather than read as 0/1."""
    if isinstance(a, np.ndarray):
        return a
    try:
        raw = np.asarray(a)
    except (TypeError, ValueError) as exc:  # ragged nesting, unconvertible objects
        raise error(f"{name} must be a rectangular array of numbers: {exc}") from None
    if raw.dtype.kind in "iuf" and raw.size and not isinstance(a, (numbers.Number, np.generic)):
        try:
            flat = np.asarray(a, dtype=object).ravel().tolist()
        except (TypeError, ValueError):
            flat = []
        if any(isinstance(x, (bool, np.bool_)) for x in flat):
            raise error(f"{name} must hold numbers, not booleans")
    return raw


def check_rng(rng: Any, name: str = "rng") -> np.random.Generator:
    """Return ``rng`` if it is a :class:`numpy.random.Generator`, else raise :class:`RandomStateError`.

    Parameters
    ----------
    rng : object
        The argument to check.
    name : str
        The parameter's name, for the message.

    Returns
    -------
    numpy.random.Generator
        ``rng`` itself.

    Raises
    ------
    RandomStateError
        If ``rng`` is not a Generator (e.g. ``None``, a seed, or a legacy ``RandomState``).

    Examples
    --------
    >>> import numpy as np
    >>> check_rng(np.random.default_rng(0)) is not None
    True
    """
    if not isinstance(rng, np.random.Generator):
        raise RandomStateError(f"pass an explicit numpy.random.Generator as {name}, e.g. {name}=np.random.default_rng(0) "
                               f"(got {type(rng).__name__})")
    return rng


def check_option(value: Any, options: Sequence[str], name: str) -> str:
    """Return ``value`` if it is one of ``options``, else raise :class:`OptionError` listing them.

    Parameters
    ----------
    value : object
        The option given by the caller.
    options : sequence of str
        The accepted values.
    name : str
        The parameter's name, for the message.

    Returns
    -------
    str
        ``value``.

    Raises
    ------
    OptionError
        If ``value`` is not one of ``options``.

    Examples
    --------
    >>> check_option("systematic", ("multinomial", "systematic"), "method")
    'systematic'
    """
    if not isinstance(value, str) or value not in options:
        listed = ", ".join(repr(o) for o in options)
        raise OptionError(f"unknown {name}={value!r}; use one of {listed}")
    return value


def check_count(n: Any, name: str, minimum: int = 0, *, error: type[EBFError] = ParameterError) -> int:
    """Return ``n`` as an int if it is an integer ≥ ``minimum`` (a number of samples, steps, ...).

    Parameters
    ----------
    n : object
        The count. Booleans and non-integral floats are refused.
    name : str
        The parameter's name, for the message.
    minimum : int
        The smallest accepted value.
    error : subclass of EBFError
        The class raised (default :class:`~ebf.errors.ParameterError`); pass a more specific one
        where the count has a meaning of its own.

    Returns
    -------
    int

    Raises
    ------
    ParameterError
        (or ``error``) If ``n`` is not an integer or is below ``minimum``.

    Examples
    --------
    >>> check_count(3, "K")
    3
    """
    if isinstance(n, (bool, np.bool_)) or not isinstance(n, (numbers.Integral, np.integer)):
        raise error(f"{name} must be an integer >= {minimum}, got {n!r}")
    if n < minimum:
        raise error(f"{name} must be >= {minimum}, got {n}")
    return int(n)


def check_real(x: Any, name: str, *, low: float | None = None, high: float | None = None,
               low_open: bool = False, high_open: bool = False, error: type[EBFError] = ParameterError) -> float:
    """Return ``x`` as a float if it is a finite real number in the given range.

    Parameters
    ----------
    x : object
        The number.
    name : str
        The parameter's name, for the message.
    low, high : float, optional
        Bounds of the accepted range (inclusive unless ``low_open``/``high_open``).
    low_open, high_open : bool
        Whether the bounds themselves are excluded.
    error : subclass of EBFError
        The class raised (default :class:`~ebf.errors.ParameterError`).

    Returns
    -------
    float

    Raises
    ------
    ParameterError
        (or ``error``) If ``x`` is not a real number, is NaN/inf, or lies outside the range.

    Examples
    --------
    >>> check_real(0.5, "alpha", low=0, high=1)
    0.5
    """
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, (numbers.Real, np.floating, np.integer)):
        raise error(f"{name} must be a real number, got {x!r}")
    try:
        v = float(x)
    except OverflowError:  # a huge int or Fraction
        raise error(f"{name} = {x} is too large for a float") from None
    if not math.isfinite(v):
        raise error(f"{name} must be finite, got {v}")
    if low is not None and (v < low or (low_open and v == low)):
        raise error(f"{name} must be {'>' if low_open else '>='} {low}, got {v}")
    if high is not None and (v > high or (high_open and v == high)):
        raise error(f"{name} must be {'<' if high_open else '<='} {high}, got {v}")
    return v


def as_finite_array(a: Any, name: str, *, shape: tuple[int | None, ...] | None = None, ndim: int | None = None,
                    dtype: Any = float) -> np.ndarray:
    """Convert ``a`` to a numpy array of ``dtype`` with only finite entries, checking its shape.

    Parameters
    ----------
    a : array_like
        Real numbers (booleans, strings and complex numbers are refused).
    name : str
        The parameter's name, for the message.
    shape : tuple of int or None, optional
        Required shape; ``None`` entries accept any length on that axis.
    ndim : int, optional
        Required number of dimensions (when ``shape`` is not given).
    dtype : numpy dtype
        Target dtype (default float).

    Returns
    -------
    numpy.ndarray

    Raises
    ------
    ShapeError
        Wrong shape or number of dimensions, a non-real dtype, or NaN/inf entries.
    """
    raw = _asarray_no_bools(a, name, ShapeError)
    if raw.dtype == bool or raw.dtype.kind not in "iuf":
        raise ShapeError(f"{name} must hold real numbers, got dtype {raw.dtype}")
    if np.dtype(dtype).kind in "iu" and raw.dtype.kind == "f":
        if not np.all(np.isfinite(raw)):
            raise ShapeError(f"{name} must be finite, but contains NaN or inf")
        if np.any(raw != np.round(raw)):
            raise ShapeError(f"{name} must hold whole numbers (dtype {np.dtype(dtype)}), got fractional values")
    arr = raw.astype(dtype, copy=False)
    if shape is not None:
        if arr.ndim != len(shape) or any(s is not None and s != n for s, n in zip(shape, arr.shape)):
            want = "(" + ", ".join("any" if s is None else str(s) for s in shape) + ("," if len(shape) == 1 else "") + ")"
            raise ShapeError(f"{name} must have shape {want}, got {arr.shape}")
    elif ndim is not None and arr.ndim != ndim:
        raise ShapeError(f"{name} must be a {ndim}-d array, got shape {arr.shape}")
    if arr.dtype.kind == "f" and not np.all(np.isfinite(arr)):
        raise ShapeError(f"{name} must be finite, but contains NaN or inf")
    return arr


def as_probability_vector(p: Any, name: str, *, axis: int = -1, atol: float = 1e-9) -> np.ndarray:
    """Check that ``p`` holds probability vectors (non-negative, finite, summing to 1 along ``axis``).

    Parameters
    ----------
    p : array_like
        One probability vector, or an array of them along ``axis`` (e.g. rows of a transition matrix).
    name : str
        The parameter's name, for the message.
    axis : int
        The axis that sums to 1.
    atol : float
        Tolerance of the sum.

    Returns
    -------
    numpy.ndarray
        ``p`` as a float array.

    Raises
    ------
    MassError
        NaN/inf or negative entries, non-real entries (booleans included), or sums other than 1.
    ShapeError
        If ``p`` has no axis ``axis``.

    Examples
    --------
    >>> as_probability_vector([0.25, 0.75], "p").tolist()
    [0.25, 0.75]
    """
    raw = _asarray_no_bools(p, name, MassError)
    if raw.dtype == bool or raw.dtype.kind not in "iuf":
        raise MassError(f"{name} must hold probabilities (real numbers), got dtype {raw.dtype}")
    arr = raw.astype(float)
    if arr.ndim == 0 or not -arr.ndim <= axis < arr.ndim:
        raise ShapeError(f"{name} must have an axis {axis} to sum over, got shape {arr.shape}")
    if arr.shape[axis] == 0:
        raise MassError(f"{name} must be a non-empty probability vector, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)) or (arr < 0).any():
        raise MassError(f"{name} must be finite and non-negative")
    sums = arr.sum(axis=axis)
    bad = np.abs(sums - 1) > atol
    if np.any(bad):
        worst = float(np.ravel(sums)[np.argmax(np.ravel(np.abs(sums - 1)))])
        raise MassError(f"{name} must sum to 1 along axis {axis}, but a sum is {worst:.6g}; normalize it first")
    return arr


def as_likelihoods(l: Any, name: str = "likelihoods", *, size: int | None = None) -> np.ndarray:
    """Check likelihoods l(x) = pl[x](z): finite numbers in [0, 1] (Eq. 2.70), optionally ``size`` of them.

    Parameters
    ----------
    l : array_like
        The likelihoods (any shape; ``size`` counts all entries).
    name : str
        The parameter's name, for the message.
    size : int, optional
        Required number of entries.

    Returns
    -------
    numpy.ndarray
        A float array of the input's shape.

    Raises
    ------
    LikelihoodError
        Wrong number of entries, NaN, or values outside [0, 1].
    """
    raw = _asarray_no_bools(l, name, LikelihoodError)
    if raw.dtype == bool or raw.dtype.kind not in "iuf":
        raise LikelihoodError(f"{name} must hold real numbers in [0, 1], got dtype {raw.dtype}")
    arr = raw.astype(float)
    if size is not None and arr.size != size:
        raise LikelihoodError(f"expected {size} {name} (one per state element), got {arr.size}")
    if not np.all((arr >= 0) & (arr <= 1)):  # also false for NaN
        raise LikelihoodError(f"{name} pl[x](z) must lie in [0, 1] (and not be NaN); rescale densities, "
                              "e.g. divide by their maximum")
    return arr


def check_index(i: Any, n: int, name: str) -> np.ndarray:
    """Check integer indices into a sequence of length ``n`` (no negative wrap-around).

    Parameters
    ----------
    i : int or array_like of int
        The indices.
    n : int
        Length of the indexed sequence.
    name : str
        The parameter's name, for the message.

    Returns
    -------
    numpy.ndarray
        The indices as an int64 array (0-d for a scalar).

    Raises
    ------
    SubsetError
        A non-integer index, or one outside [0, n).
    """
    arr = _asarray_no_bools(i, name, SubsetError)
    if arr.dtype == bool or (arr.size and arr.dtype.kind not in "iu"):
        raise SubsetError(f"{name} must be integer indices in [0, {n}), got dtype {arr.dtype}")
    arr = arr.astype(np.int64)
    if arr.size and (arr.min() < 0 or arr.max() >= n):
        raise SubsetError(f"{name} must lie in [0, {n}), got values from {arr.min()} to {arr.max()}")
    return arr


def _is_exact_mass(x: Any) -> bool:
    return isinstance(x, (int, Fraction, np.integer)) and not isinstance(x, (bool, np.bool_))


def as_masses(values: Any, name: str = "masses", *, nonnegative: bool = True,
              error: type[EBFError] = MassError) -> tuple[np.ndarray, bool]:
    """Check masses (or another dense set function's values) and convert them, exactly where possible.

    The one mass-value check behind :class:`~ebf.mass.MassFunction`, ``MassFunction.from_arrays`` and
    ``MassFunction.from_dense``: every entry must be a real number (``int``, ``fractions.Fraction``,
    ``float`` or a numpy integer/float); booleans, strings, complex numbers and ``None`` are refused
    (numpy would silently read ``True`` as 1, ``"0.5"`` as 0.5, and drop an imaginary part).
    If every entry is an ``int`` or a ``Fraction`` (or the array has an integer dtype), the result
    holds exact Fractions; otherwise float64.

    Parameters
    ----------
    values : array_like
        The values, any shape.
    name : str
        What they are, for the message.
    nonnegative : bool
        Also refuse negative values (masses are >= 0, Sect. 2.1.1); False for representations such as
        the conjunctive weights whose entries are checked later.
    error : subclass of EBFError
        The class raised (default :class:`~ebf.errors.MassError`; the dense transforms, which take
        any real vector, pass :class:`~ebf.errors.ShapeError`).

    Returns
    -------
    values : numpy.ndarray
        float64, or object holding ``Fraction``.
    exact : bool
        Whether the values are exact Fractions.

    Raises
    ------
    MassError
        (or ``error``) A non-real entry, NaN/inf, a float too large to hold, or (with
        ``nonnegative``) a negative value.

    Examples
    --------
    >>> from fractions import Fraction
    >>> v, exact = as_masses([Fraction(1, 2), 1])
    >>> v.tolist(), exact
    ([Fraction(1, 2), Fraction(1, 1)], True)
    """
    if isinstance(values, np.ndarray) and values.dtype.kind in "iuf":
        raw = values
    else:
        try:
            raw = np.asarray(values, dtype=object) if not isinstance(values, np.ndarray) else values
        except (TypeError, ValueError) as exc:
            raise error(f"{name} must be an array of real numbers: {exc}") from None
    kind = raw.dtype.kind
    if kind == "b":
        raise error(f"{name} must be real numbers, got booleans; write 1.0/0.0 (or Fractions) explicitly")
    if kind not in "iufO":
        raise error(f"{name} must be real numbers, got an array of dtype {raw.dtype} "
                        "(strings and complex numbers are not masses)")
    if kind == "O":
        flat = raw.ravel().tolist()
        for v in flat:
            if isinstance(v, (bool, np.bool_)) or not isinstance(v, (numbers.Real, np.integer, np.floating)):
                hint = " (complex numbers are not masses)" if isinstance(v, (complex, np.complexfloating)) else ""
                raise error(f"{name} must be real numbers; {v!r} ({type(v).__name__}) is not one{hint}")
        exact = all(_is_exact_mass(v) for v in flat)
        if exact:
            arr = np.array([Fraction(int(v)) if isinstance(v, np.integer) else Fraction(v) for v in flat],
                           dtype=object).reshape(raw.shape)
        else:
            try:
                arr = np.array([float(v) for v in flat], dtype=np.float64).reshape(raw.shape)
            except OverflowError:
                raise error(f"{name}: a value is too large for a float; scale the masses down "
                                "(or give them all as Fractions)") from None
    elif kind in "iu":
        exact = True
        arr = np.array([Fraction(int(v)) for v in raw.ravel().tolist()], dtype=object).reshape(raw.shape)
    else:
        exact = False
        arr = raw.astype(np.float64)
    if not exact:
        bad = ~np.isfinite(arr)
        if bad.any():
            raise error(f"{name}: {float(arr[bad].ravel()[0])} is not a finite number (NaN or inf); "
                            "masses must be finite and in [0, 1]")
    if nonnegative and arr.size:
        neg = arr < 0
        if np.any(neg):
            raise error(f"{name}: {arr[neg].ravel()[0]} is negative; masses must be >= 0")
    return arr, exact
