"""Helpers shared by the adapters: reading a vector case without ebf (standard library only).

An adapter runs inside the virtual environment of the library it checks, where neither ebf
nor this repository's packages are installed; it may import this module (the harness puts
this directory on ``sys.path``) and its own library, nothing else of the project.

Values in the vectors are exact rationals written ``"p/q"``; :func:`rational` parses them
with a strict format check (a decimal or exponent spelling such as ``"1e-10000000"`` would
make :class:`fractions.Fraction` build a ten-million-digit integer).
"""

from __future__ import annotations

import re
from fractions import Fraction
from itertools import combinations
from typing import Callable, Iterable

#: a vector value: optional sign, digits, optionally "/" and a positive denominator
_RATIONAL = re.compile(r"-?(0|[1-9][0-9]*)(/[1-9][0-9]*)?")
MAX_DIGITS = 400  # far above what the vectors need (their largest numerator has < 40 digits)


class NotApplicable(Exception):
    """The case lies outside what the library documents as its domain.

    Raised by an adapter (never by the library) when the library's documentation restricts
    an operation, e.g. to normalized inputs or to small frames, and the case is outside that
    restriction. Such cases are counted as "n/a" with the given reason, neither passed nor
    failed.
    """


class VectorFormatError(ValueError):
    """A value in a vector file is not an exact rational in the ``p/q`` format."""


def rational(text: str) -> Fraction:
    """Parse a vector value ``"p/q"`` (or an integer ``"p"``) strictly and quickly.

    Parameters
    ----------
    text : str
        The value as written in the vectors.

    Returns
    -------
    fractions.Fraction

    Raises
    ------
    VectorFormatError
        If ``text`` is not a string of the form ``-?digits(/digits)?`` with at most
        :data:`MAX_DIGITS` digits on each side (decimals, exponents, spaces, ``inf`` and
        ``nan`` are refused).
    """
    if not isinstance(text, str):
        raise VectorFormatError(f"a vector value must be a string 'p/q', got {type(text).__name__} {text!r:.40}")
    if len(text) > 2 * MAX_DIGITS + 2 or not _RATIONAL.fullmatch(text):
        raise VectorFormatError(f"not an exact rational 'p/q' with at most {MAX_DIGITS} digits: {text!r:.40}")
    num, _, den = text.partition("/")
    if len(num.lstrip("-")) > MAX_DIGITS or len(den) > MAX_DIGITS:
        raise VectorFormatError(f"more than {MAX_DIGITS} digits: {text!r:.40}")
    return Fraction(int(num), int(den) if den else 1)


def subset(text: str) -> frozenset:
    """A subset written as the string of its labels ("" is the empty set)."""
    return frozenset(text)


def key(frame: str, A: Iterable) -> str:
    """A subset back in the vectors' spelling: its labels in frame order."""
    A = set(A)
    return "".join(x for x in frame if x in A)


def mask_key(frame: str, mask: int) -> str:
    """The vectors' spelling of the subset whose bit i stands for ``frame[i]``."""
    return "".join(frame[i] for i in range(len(frame)) if mask >> i & 1)


def mask_of(frame: str, text: str) -> int:
    """Bit mask (bit i = ``frame[i]``) of a subset written as labels."""
    return sum(1 << frame.index(x) for x in text)


def mass(case: dict, name: str = "m") -> dict:
    """Input ``name`` of the case as ``{frozenset: Fraction}``."""
    return {subset(s): rational(v) for s, v in case["inputs"][name].items()}


def mass_inputs(case: dict) -> list[dict]:
    """The inputs m1, m2[, m3] of a rule case, in order."""
    names = sorted(k for k in case["inputs"] if k.startswith("m") and k[1:].isdigit())
    return [mass(case, k) for k in names]


def floats(m: dict) -> dict:
    """The same mapping with float values."""
    return {k: float(v) for k, v in m.items()}


def all_subsets(frame: str) -> list[frozenset]:
    """Every subset of the frame, in bit-mask order (bit i = ``frame[i]``)."""
    return [frozenset(x for i, x in enumerate(frame) if A >> i & 1) for A in range(1 << len(frame))]


def powerset(items) -> Iterable[tuple]:
    items = list(items)
    for r in range(len(items) + 1):
        yield from combinations(items, r)


def set_function(case: dict, name: str) -> dict:
    """A set-function input (a representation over all subsets) as ``{frozenset: Fraction}``."""
    return {subset(s): rational(v) for s, v in case["inputs"][name].items()}


def dense(frame: str, values: dict, default=0.0) -> list:
    """A ``{frozenset: value}`` mapping as a list indexed by bit mask."""
    out = [default] * (1 << len(frame))
    for A, v in values.items():
        out[mask_of(frame, key(frame, A))] = v
    return out


def from_dense(frame: str, vector, skip_zero: bool = True) -> dict:
    """A list/array indexed by bit mask as ``{subset string: value}``."""
    out = {}
    for i, v in enumerate(vector):
        v = float(v) if not isinstance(v, (int, Fraction)) else v
        if skip_zero and v == 0:
            continue
        out[mask_key(frame, i)] = v
    return out


def as_json_mass(frame: str, m: dict) -> dict:
    """``{frozenset: value}`` as ``{subset string: value}`` without zero masses."""
    out = {}
    for A, v in m.items():
        k = key(frame, A)
        out[k] = out.get(k, 0) + v
    return {k: v for k, v in out.items() if v != 0}


def likelihoods(case: dict) -> list[dict]:
    """The GBT case's observations as ``[{label: Fraction}, ...]``."""
    return [{x: rational(v) for x, v in lik.items()} for lik in case["inputs"]["likelihoods"]]


def multiply_likelihoods(liks: list[dict]) -> dict:
    """Several conditionally independent observations: their likelihoods multiply (Eq. 2.76-2.77)."""
    out = dict(liks[0])
    for lik in liks[1:]:
        out = {x: out[x] * lik[x] for x in out}
    return out


def fold(binary: Callable, items: list):
    """Left fold of a binary rule over two or more inputs (for the associative rules)."""
    acc = items[0]
    for x in items[1:]:
        acc = binary(acc, x)
    return acc


class Undefined(Exception):
    """Raised by an adapter when the library returns its *documented* "no result" value.

    Some libraries signal an undefined result by a special return value instead of an
    exception (PyDS documents that flatly contradicting sources give an empty mass
    function). The adapter turns that value into this exception, so that the case counts
    as "raised"; an undocumented placeholder (zeros, NaN) is left as the result and fails.
    """


class Sampled:
    """A Monte-Carlo estimate, compared within its binomial standard error.

    Each entry p̂ of ``value`` (a mapping subset -> estimate) must satisfy
    ``|p̂ - p| <= 6 sqrt(p (1 - p) / n) + 2 / n`` for the exact value p, where ``n`` is the
    number of samples behind the estimate (after rejections). Six standard errors make a
    false alarm over all the vectors' entries far less likely than 1e-6, and the 2/n term
    covers the rounding of the quantized samplers.
    """

    def __init__(self, value, n: int):
        self.value = value
        self.n = int(n)


def representation(case: dict, fn, skip_full: bool = False) -> dict:
    """``{subset string: fn(frozenset)}`` over every subset of the case's frame."""
    frame = case["frame"]
    full = frozenset(frame)
    return {key(frame, A): fn(A) for A in all_subsets(frame) if not (skip_full and A == full)}
