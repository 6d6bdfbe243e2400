"""Combination rules (thesis Sect. 2.2, Eq. 2.30–2.47).

Each rule has a *definitional* form that follows its equation over pairs of focal sets
(``*_by_masses``) and, where the thesis gives one, a *product* form over a dense
representation (``*_by_commonalities``, ``*_by_implicabilities``, ``*_by_weights``).
The public functions (:func:`conjunctive`, :func:`dempster`, :func:`disjunctive`, ...)
pick the cheaper form for the inputs at hand; the tests check every form against the
others, on floats and on exact Fractions.

All rules take two or more mass functions on the same frame. Conjunctive, Dempster,
disjunctive and cautious combination are associative, so the n-ary call equals folding
pairwise. Yager's and Dubois–Prade's rules are not associative; their n-ary forms
apply the rule once to all sources (conflict of the joint intersection goes to Θ,
respectively to the union of the focal sets involved).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from fractions import Fraction
from functools import reduce

import numpy as np

from .errors import AccuracyError, MassError, ParameterError, TotalConflictError
from .frame import mask_dtype, popcount
from .mass import ZERO_TOL, MassFunction, aggregate, same_frame, weights_to_commonalities
from .validation import check_option, check_real
from . import transforms as T

__all__ = [
    "conjunctive", "conjunctive_by_masses", "conjunctive_by_commonalities",
    "dempster", "dempster_by_masses", "dempster_by_commonalities",
    "disjunctive", "disjunctive_by_masses", "disjunctive_by_implicabilities",
    "yager", "dubois_prade", "cautious", "cautious_by_weights", "cautious_by_simple_functions",
    "conflict", "conflict_mass", "combine",
]


# -- shared machinery -----------------------------------------------------------------

def _common(ms: tuple[MassFunction, ...]) -> tuple[tuple[MassFunction, ...], bool]:
    """Check the frames; convert everything to float unless every input is exact."""
    if len(ms) < 2:
        raise MassError("a combination rule needs at least two mass functions")
    same_frame(*ms)
    exact = all(m.exact for m in ms)
    return (ms if exact else tuple(m.to_float() for m in ms)), exact


def _pairwise(masks1, vals1, masks2, vals2, op, n: int) -> tuple[np.ndarray, np.ndarray]:
    """All pairs of focal sets: combined masks ``op(B, C)`` and products m1(B)·m2(C), aggregated."""
    if masks1.dtype == object or masks2.dtype == object:
        pyop = {np.bitwise_and: lambda x, y: x & y, np.bitwise_or: lambda x, y: x | y}[op]
        masks = np.array([pyop(int(x), int(y)) for x in masks1 for y in masks2], dtype=object)
    else:
        masks = op.outer(masks1, masks2).ravel()
    values = np.multiply.outer(vals1, vals2).ravel()
    return aggregate(masks, values, n, vals1.dtype == object)


def _fold_pairwise(ms: tuple[MassFunction, ...], op) -> tuple[np.ndarray, np.ndarray]:
    n = ms[0].frame.n
    masks, vals = ms[0].masks, ms[0].masses
    for m in ms[1:]:
        masks, vals = _pairwise(masks, vals, m.masks, m.masses, op, n)
        keep = vals != 0
        masks, vals = masks[keep], vals[keep]
    return masks, vals


def _flatly_contradictory(ms: tuple[MassFunction, ...]) -> bool:
    """K = 1 exactly: no element lies in a non-empty focal set of every input.

    Some tuple of focal sets B_1, ..., B_k has a non-empty intersection iff some x lies in a focal
    set of each m_i, i.e. iff ∩_i (∪ F_i) ≠ ∅. Decided on the masks alone, free of rounding.
    """
    common = ms[0].frame.full
    for m in ms:
        masks = m.masks
        union = reduce(lambda a, b: a | int(b), masks.tolist(), 0) if masks.dtype == object else \
            (int(np.bitwise_or.reduce(masks)) if masks.size else 0)
        common &= union
    return common == 0


def _float_underflows(ms: tuple[MassFunction, ...]) -> bool:
    """Whether a float product of masses along the fold can leave the normal float range (< 2^-1022)."""
    low = 0.0
    for m in ms:
        if m.exact or not len(m):
            continue
        low += math.log2(float(m.masses.min()))
    return low < -1000


def _wide_nonempty_fold(ms: tuple[MassFunction, ...]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The non-empty part of the conjunctive fold (Eq. 2.39) of float inputs, without underflow.

    Every product is held as a mantissa in [0.5, 1) and an unbounded integer exponent, so products
    of masses far below the float range (1e-300 · 1e-300) stay exact up to one rounding each; equal
    intersections are summed after aligning them to the largest exponent of their group, where a
    term 2^-1074 below the group's largest is genuinely negligible. Empty intersections are dropped
    as they appear (∅ ∩ C = ∅: they never return). Returns the sorted non-empty masks, mantissas
    and exponents; no masks at all means flat contradiction.
    """
    n = ms[0].frame.n

    def split(m):
        masks, vals = m.masks, m.masses.astype(np.float64)
        if masks.size and masks[0] == 0:
            masks, vals = masks[1:], vals[1:]
        mant, ex = np.frexp(vals)
        return masks, mant, ex.astype(np.int64)

    masks, mant, ex = split(ms[0])
    for m in ms[1:]:
        om, omant, oex = split(m)
        if masks.dtype == object or om.dtype == object:
            pm = np.array([int(x) & int(y) for x in masks for y in om], dtype=object)
        else:
            pm = np.bitwise_and.outer(masks, om).ravel()
        pmant = np.multiply.outer(mant, omant).ravel()
        pex = np.add.outer(ex, oex).ravel()
        keep = pm != 0
        pm, pmant, pex = pm[keep], pmant[keep], pex[keep]
        if not pm.size:
            return pm.astype(mask_dtype(n)), pmant, pex
        order = np.argsort(pm, kind="stable")
        pm, pmant, pex = pm[order], pmant[order], pex[order]
        starts = np.flatnonzero(np.concatenate(([True], pm[1:] != pm[:-1])))
        top = np.maximum.reduceat(pex, starts)
        group = np.repeat(np.arange(starts.size), np.diff(np.append(starts, pm.size)))
        shift = np.maximum(pex - top[group], -2000).astype(np.int32)
        sums = np.add.reduceat(np.ldexp(pmant, shift), starts)
        mant, e = np.frexp(sums)
        masks, ex = pm[starts], top + e.astype(np.int64)
    return masks, mant, ex


def _wide_total(mant: np.ndarray, ex: np.ndarray) -> tuple[np.ndarray, float, int]:
    """Values 2^-top · mant·2^ex (largest in [0.5, 1)), their sum, and ``top``."""
    top = int(ex.max())
    scaled = np.ldexp(mant, np.maximum(ex - top, -2000).astype(np.int32))
    return scaled, math.fsum(scaled.tolist()), top


#: below this 1 − K, dense (float) Dempster and conjunctive fall back to the pairwise form (see ``dempster``)
DENSE_CONFLICT_LIMIT = 1e-3
#: dempster_by_commonalities refuses (AccuracyError) when its estimated relative error exceeds this
DENSE_REL_ACCURACY = 1e-6
#: the largest pairwise fallback (pairs of focal sets, ~40 bytes each in temporaries)
MAX_FALLBACK_PAIRS = 20_000_000


def _pair_cost(ms: tuple[MassFunction, ...]) -> int:
    """Number of focal-set pairs the pairwise forms visit when folding ``ms``."""
    size = 1 << ms[0].frame.n
    acc, pair_cost = len(ms[0]), 0
    for m in ms[1:]:
        pair_cost += acc * len(m)
        acc = min(acc * len(m), size)
    return pair_cost


def _dense_is_cheaper(ms: tuple[MassFunction, ...]) -> bool:
    """Cost model: pairwise ~ Σ |F_acc|·|F_i| pairs, dense ~ (k+1)·n·2^n butterfly steps."""
    n = ms[0].frame.n
    if n > T.MAX_DENSE_BITS or (ms[0].exact and n > T.MAX_EXACT_DENSE_BITS):
        return False
    dense_cost = (len(ms) + 1) * max(n, 1) * (1 << n)
    return _pair_cost(ms) > dense_cost


def _result(ms, masks, vals, exact, normalize=False) -> MassFunction:
    # every caller passes masks that went through aggregate() (sorted, unique), so the
    # constructor need not sort them again
    return MassFunction._from_arrays(ms[0].frame, masks, vals, exact, normalize=normalize, unique=True)


def _dense_product(ms, representation: str) -> np.ndarray:
    # to_dense() returns a fresh vector each time, so the product accumulates in place
    # (same values as prod * other, one 2^n temporary fewer)
    prod = ms[0].to_dense(representation)
    for m in ms[1:]:
        prod *= m.to_dense(representation)
    return prod


def _from_dense(ms, vector, exact, normalize=False, atol: float = ZERO_TOL) -> MassFunction:
    """The result of a dense rule from its mass vector, which was computed here and is handed over.

    Same checks and result as ``MassFunction.from_dense`` (masses sum to 1 unless ``normalize``),
    without its defensive copy of the 2^n vector.
    """
    if exact:
        # re-coerce every entry to Fraction, as from_dense does (cheap next to the exact transforms)
        vector = np.array([Fraction(v) for v in vector], dtype=object)
    elif not np.isfinite(vector).all():
        # the inputs were checked, so a non-finite entry here is an overflow of the float computation
        raise AccuracyError("the dense float computation overflowed (a NaN or inf appeared in the result's "
                            "mass vector); combine exact inputs instead (m.to_exact())")
    try:
        return MassFunction._from_dense_m(ms[0].frame, vector, exact, normalize=normalize, check_sum=not normalize,
                                          atol=atol)
    except TotalConflictError:
        raise
    except MassError as err:
        if exact:
            raise
        # valid inputs, an invalid float result (a negative mass, a wrong sum): rounding, not the caller
        raise AccuracyError(f"float rounding made the combined masses invalid ({err}); combine exact inputs "
                            "instead (m.to_exact())") from None


def _superset_mobius(q: np.ndarray) -> np.ndarray:
    """q → m (Eq. 2.18) in place on a commonality vector built here (saves a 2^n copy)."""
    return T.transform_inplace(q, superset=True, op="-")


# -- conjunctive rule (2.39, 2.40) ---------------------------------------------------------

def conjunctive_by_masses(m1: MassFunction, m2: MassFunction, *more: MassFunction) -> MassFunction:
    """Conjunctive rule by its definition, m(A) = Σ_{B ∩ C = A} m1(B) m2(C) (Eq. 2.39).

    Vectorised over all pairs of focal sets; O(|F1|·|F2|) per pair of inputs. Products of float masses
    are rounded once each, so the result is accurate to a few ulp even under near-total conflict.

    Parameters
    ----------
    m1, m2, *more : MassFunction
        Two or more mass functions on the same frame (Fractions throughout for an exact result;
        one float input makes the result float).

    Returns
    -------
    MassFunction
        The unnormalized combination (conflict on ∅).

    Raises
    ------
    FrameMismatchError
        If the frames differ.
    MassError
        If an argument is not a MassFunction.
    """
    ms, exact = _common((m1, m2) + more)
    masks, vals = _fold_pairwise(ms, np.bitwise_and)
    return _result(ms, masks, vals, exact)


def conjunctive_by_commonalities(m1: MassFunction, m2: MassFunction, *more: MassFunction) -> MassFunction:
    """Conjunctive rule as a product of commonalities, q(A) = q1(A) q2(A) (Eq. 2.40).

    Dense: O(k·n·2^n) for k inputs on a frame of n elements. Float masses below the rounding error of
    the transform back to m (Eq. 2.18) are dropped: ``ZERO_TOL`` = 1e-12, or (n + 1) ulp of
    Σ_{B ≠ ∅} |q(B)| where that is smaller — under near-total conflict the non-empty masses come from
    small commonalities and are accurate far below 1e-12, so they are kept and normalizing the result
    stays accurate. If nothing non-empty is left for inputs that are not flatly contradictory, it
    refuses rather than report a contradiction they do not have.

    Parameters
    ----------
    m1, m2, *more : MassFunction
        Two or more mass functions on the same frame (Fractions throughout for an exact result;
        one float input makes the result float).

    Returns
    -------
    MassFunction
        The unnormalized combination (conflict on ∅).

    Raises
    ------
    FrameMismatchError
        If the frames differ.
    MassError
        If an argument is not a MassFunction.
    FrameTooLargeError
        If the frame is too large for dense vectors.
    AccuracyError
        (float inputs) If 1 − K sinks into the transform's rounding noise although K < 1.
    """
    ms, exact = _common((m1, m2) + more)
    q = _dense_product(ms, "q")
    # float entries below the transform's rounding error are dropped: ZERO_TOL, or less where the
    # non-empty commonalities are small (near-total conflict), so that the small non-empty masses
    # survive and normalizing the result stays accurate
    atol = ZERO_TOL if exact else min(ZERO_TOL, _dense_noise(q, ms[0].frame.n))
    result = _from_dense(ms, _superset_mobius(q), exact, atol=atol)
    if not exact and not np.any(result.masks != 0) and not _flatly_contradictory(ms):
        # nothing non-empty is left although the inputs are not flatly contradictory
        raise _dense_accuracy_error(0.0, "the conjunctive rule")
    return result


def _dense_noise(q: np.ndarray, n: int) -> float:
    """Rounding error of sums over the non-empty commonalities, (n + 1) ulp of Σ_{B ≠ ∅} |q(B)|."""
    return (n + 1) * 2.0 ** -52 * float(np.abs(q[1:]).sum())


def _dense_accuracy_error(kept: float, what: str) -> AccuracyError:
    return AccuracyError(
        f"the conflict is so high (1 − K ≈ {kept:.3g}) that the dense commonality form of {what} loses the "
        "non-empty masses to rounding (they are not flatly contradictory); use the pairwise form "
        "(ebf.conjunctive_by_masses / ebf.dempster_by_masses) or exact inputs (m.to_exact())"
    )


def conjunctive(m1: MassFunction, m2: MassFunction, *more: MassFunction) -> MassFunction:
    """Smets' conjunctive rule ⊙ (Eq. 2.39–2.40): Dempster's rule without normalization.

    Always defined; conflict stays on ∅ (flatly contradictory inputs give m(∅) = 1).
    Computed in whichever of the mass form (2.39) and the commonality form (2.40) is cheaper; for float
    inputs under near-total conflict (1 − K < ``DENSE_CONFLICT_LIMIT``) the dense form falls back to the
    pairwise one, whose non-empty masses stay accurate, so that ``conjunctive(...).normalize()`` equals
    Dempster's rule.

    Parameters
    ----------
    m1, m2, *more : MassFunction
        Two or more mass functions on the same frame (Fractions throughout for an exact result;
        one float input makes the result float).

    Returns
    -------
    MassFunction
        The unnormalized combination.

    Raises
    ------
    FrameMismatchError
        If the frames differ.
    MassError
        If an argument is not a MassFunction.
    AccuracyError
        (float inputs) If the conflict is so high that the dense form would lose the non-empty masses
        to rounding; the message names the pairwise and exact alternatives.

    Examples
    --------
    >>> from ebf import Frame, MassFunction
    >>> F = Frame("abc")
    >>> m = conjunctive(MassFunction(F, {"a": 0.99, "b": 0.01}), MassFunction(F, {"c": 0.99, "b": 0.01}))
    >>> round(m[""], 4), round(m["b"], 4)
    (0.9999, 0.0001)
    """
    ms = (m1, m2) + more
    ms, exact = _common(ms)
    if not _dense_is_cheaper(ms):
        return conjunctive_by_masses(*ms)
    q = _dense_product(ms, "q")
    atol = ZERO_TOL if exact else min(ZERO_TOL, _dense_noise(q, ms[0].frame.n))
    m = _superset_mobius(q)
    if not exact:
        # as in dempster(): near-total conflict sinks the non-empty masses into the transform's
        # rounding noise, and normalizing the result would then be wrong or claim flat contradiction
        kept = float(m[1:].sum())
        if kept < DENSE_CONFLICT_LIMIT and not _flatly_contradictory(ms):
            if _pair_cost(ms) <= MAX_FALLBACK_PAIRS:
                return conjunctive_by_masses(*ms)
            raise _dense_accuracy_error(kept, "the conjunctive rule")
    return _from_dense(ms, m, exact, atol=atol)


# -- Dempster's rule (2.30–2.32, 2.36–2.38) -----------------------------------------------------

def _total_conflict() -> TotalConflictError:
    return TotalConflictError(
        "total conflict: the mass functions are flatly contradictory (every intersection of focal sets is empty), "
        "so Dempster's rule is undefined; use ebf.conjunctive() to keep the conflict on ∅"
    )


def _normalized(m: MassFunction) -> MassFunction:
    try:
        return m.normalize()
    except TotalConflictError:
        raise _total_conflict() from None


def dempster_by_masses(m1: MassFunction, m2: MassFunction, *more: MassFunction) -> MassFunction:
    """Dempster's rule by its definition (Eq. 2.30–2.32).

    m(A) = η Σ_{B ∩ C = A} m1(B) m2(C) for A ≠ ∅, m(∅) = 0, with
    η⁻¹ = 1 − Σ_{B ∩ C = ∅} m1(B) m2(C), computed as the sum of the non-empty products (no cancellation).
    Where float products of masses could underflow (below 1e-308), each product carries its own
    unbounded exponent, so the normalized result stays accurate (e.g. three sources with masses 1e-170).

    Parameters
    ----------
    m1, m2, *more : MassFunction
        Two or more mass functions on the same frame (Fractions throughout for an exact result;
        one float input makes the result float).

    Returns
    -------
    MassFunction
        The normalized combination.

    Raises
    ------
    FrameMismatchError
        If the frames differ.
    MassError
        If an argument is not a MassFunction.
    TotalConflictError
        If the inputs are flatly contradictory (K = 1).
    """
    ms, exact = _common((m1, m2) + more)
    if exact or not _float_underflows(ms):
        return _normalized(conjunctive_by_masses(*ms))
    # products of float masses may underflow (below 1e-308): carry an unbounded exponent instead
    masks, mant, ex = _wide_nonempty_fold(ms)
    if not masks.size:
        raise _total_conflict()
    scaled, total, _ = _wide_total(mant, ex)
    return _result(ms, masks, scaled / total, False)


def dempster_by_commonalities(m1: MassFunction, m2: MassFunction, *more: MassFunction) -> MassFunction:
    """Dempster's rule in commonality form (Eq. 2.36–2.38).

    q(A) = η q1(A) q2(A) for A ≠ ∅, q(∅) = 1, η⁻¹ = Σ_{B ≠ ∅} (−1)^{|B|+1} q1(B) q2(B).

    Parameters
    ----------
    m1, m2, *more : MassFunction
        Two or more mass functions on the same frame (Fractions throughout for an exact result;
        one float input makes the result float).

    Returns
    -------
    MassFunction
        The normalized combination.

    Raises
    ------
    FrameMismatchError
        If the frames differ.
    MassError
        If an argument is not a MassFunction.
    TotalConflictError
        If the inputs are flatly contradictory (K = 1).
    AccuracyError
        (float inputs) If η⁻¹ = 1 − K is so small that the alternating sum's rounding error,
        (n + 1) ulp of Σ_{B ≠ ∅} |q(B)|, would exceed ``DENSE_REL_ACCURACY`` = 1e-6 of it although
        K < 1; use :func:`dempster_by_masses` or exact inputs.
    FrameTooLargeError
        If the frame is too large for dense vectors.
    """
    ms, exact = _common((m1, m2) + more)
    q = _dense_product(ms, "q")
    sign = np.where(popcount(np.arange(q.size)) % 2 == 1, 1, -1)
    sign[0] = 0
    inv_eta = (q * sign.astype(object if exact else float)).sum()
    # η⁻¹ = Σ ±q(B) over B ≠ ∅ carries a rounding error of about (n + 1) ulp of Σ|q(B)|: refuse when that
    # would exceed DENSE_REL_ACCURACY of η⁻¹ itself (the result's relative error)
    if inv_eta == 0 or (not exact and inv_eta <= _dense_noise(q, ms[0].frame.n) / DENSE_REL_ACCURACY):
        if exact or _flatly_contradictory(ms):
            raise _total_conflict()
        raise _dense_accuracy_error(float(inv_eta), "Dempster's rule")
    q = q / inv_eta
    q[0] = Fraction(1) if exact else 1.0
    return _from_dense(ms, _superset_mobius(q), exact)


def dempster(m1: MassFunction, m2: MassFunction, *more: MassFunction) -> MassFunction:
    """Dempster's rule of combination ⊕ (Eq. 2.30–2.32; product form 2.36–2.38).

    The conjunctive combination (in its cheaper form) renormalized by 1 − conflict.
    Meant for normalized inputs from distinct evidence (Sect. 2.5); unnormalized inputs
    are accepted and their ∅ mass counts as conflict.

    Parameters
    ----------
    m1, m2, *more : MassFunction
        Two or more mass functions on the same frame (Fractions throughout for an exact result;
        one float input makes the result float).

    Returns
    -------
    MassFunction
        The normalized combination.

    Raises
    ------
    FrameMismatchError
        If the frames differ.
    MassError
        If an argument is not a MassFunction.
    TotalConflictError
        If the inputs are flatly contradictory; the conjunctive rule is defined there.
    AccuracyError
        (float inputs) If the conflict is so high that the dense form would lose the non-empty masses
        to rounding; the message names the pairwise and exact alternatives.

    Examples
    --------
    Zadeh's example (Sect. 2.2): both doctors think b unlikely, yet Dempster's rule is certain of it.

    >>> from ebf import Frame, MassFunction
    >>> F = Frame("abc")
    >>> dempster(MassFunction(F, {"a": 0.99, "b": 0.01}), MassFunction(F, {"c": 0.99, "b": 0.01}))["b"]
    1.0
    """
    ms = (m1, m2) + more
    _common(ms)
    if not _dense_is_cheaper(ms):
        return dempster_by_masses(*ms)
    # Dense: the conjunctive combination in commonality form (Eq. 2.40), normalized while still a
    # vector. This yields exactly conjunctive(...).normalize() — the same masses dropped as
    # rounding noise, the same sum of the non-empty masses as divisor — without building the
    # intermediate 2^n-focal-set mass function and copying it again to normalize.
    ms, exact = _common(ms)
    m = _superset_mobius(_dense_product(ms, "q"))
    if not exact:
        # The transform's absolute rounding error (~n·1e-16) is divided by 1 − K when normalizing,
        # so under near-total conflict the dense form loses the small masses (they sink below the
        # noise threshold). Then the pairwise form, whose products are exact up to one rounding,
        # is the accurate one: use it if affordable, otherwise refuse rather than answer wrongly.
        kept = float(m[1:].sum())
        if kept < DENSE_CONFLICT_LIMIT:
            if _flatly_contradictory(ms):
                raise _total_conflict()
            if _pair_cost(ms) <= MAX_FALLBACK_PAIRS:
                return dempster_by_masses(*ms)
            raise AccuracyError(
                f"the conflict is so high (1 − K = {kept:.3g}) that the dense commonality form of Dempster's "
                "rule would lose the small masses to rounding, and the pairwise form is too large; "
                "combine exact inputs (m.to_exact()) or reduce the number of focal sets"
            )
    try:
        return _from_dense(ms, m, exact, normalize=True)
    except TotalConflictError:
        raise _total_conflict() from None


# -- weight of conflict (2.33–2.34) --------------------------------------------------------------

def conflict_mass(m1: MassFunction, m2: MassFunction, *more: MassFunction) -> float | Fraction:
    """The conflict K = Σ_{B ∩ C = ∅} m1(B) m2(C) = m_{1⊙2}(∅) (the sum in Eq. 2.32/2.33).

    Parameters
    ----------
    m1, m2, *more : MassFunction
        Two or more mass functions on the same frame (Fractions throughout for an exact result;
        one float input makes the result float).

    Returns
    -------
    float or Fraction
        K (a Fraction for exact inputs).

    Raises
    ------
    FrameMismatchError
        If the frames differ.
    AccuracyError
        As :func:`conjunctive`.

    Examples
    --------
    >>> from ebf import Frame, MassFunction
    >>> F = Frame("ab")
    >>> conflict_mass(MassFunction(F, {"a": 0.5, "ab": 0.5}), MassFunction(F, {"b": 0.5, "ab": 0.5}))
    0.25
    """
    k = conjunctive(m1, m2, *more)[0]
    # float K sums products of masses whose own sums are 1 ± a few ulp: keep it in [0, 1]
    return k if isinstance(k, Fraction) else min(max(k, 0.0), 1.0)


def conflict(m1: MassFunction, m2: MassFunction, *more: MassFunction, base: float | None = None) -> float:
    """Shafer's weight of conflict Con = −log(1 − K) (Eq. 2.33), natural log unless ``base``.

    0 without empty intersections, ``inf`` for flatly contradictory inputs; additive,
    Con(m1..m_{n+1}) = Con(m1..mn) + Con(m1⊕…⊕mn, m_{n+1}) (Eq. 2.34).

    Under high conflict 1 − K is not computed as one minus K (that cancels): it is the total
    mass of the non-empty intersections, summed in the pairwise form with an unbounded exponent
    for float inputs (accurate to a few ulp for 1 − K down to 1e-300 and beyond), or exactly for
    Fraction inputs.

    Parameters
    ----------
    m1, m2, *more : MassFunction
        Two or more mass functions on the same frame.
    base : float, optional
        Base of the logarithm (> 0 and ≠ 1); natural logarithm if omitted.

    Returns
    -------
    float
        Con ≥ 0, ``math.inf`` for K = 1.

    Raises
    ------
    FrameMismatchError
        If the frames differ.
    ParameterError
        If ``base`` is not a finite number > 0 other than 1.
    AccuracyError
        If the conflict is so high that only the dense form is affordable and it cannot resolve 1 − K.

    Examples
    --------
    >>> from ebf import Frame, MassFunction
    >>> F = Frame("ab")
    >>> round(conflict(MassFunction(F, {"a": 0.5, "ab": 0.5}), MassFunction(F, {"b": 0.5, "ab": 0.5})), 6)
    0.287682
    """
    if base is not None:
        base = check_real(base, "base", low=0.0, low_open=True)
        if base == 1:
            raise ParameterError("the logarithm's base must not be 1 (log 1 = 0); use e.g. base=2 for bits")
    ms, exact = _common((m1, m2) + more)
    if _flatly_contradictory(ms):
        return math.inf
    if exact:
        k = conjunctive(*ms)[0]
        if k < 0.5:  # log1p keeps small conflicts accurate (log(1 − K) would round 1 − K first)
            value = -math.log1p(-float(k))
        else:  # log of numerator and denominator: exact 1 − K may be far below the float range
            rest = Fraction(1) - k
            value = math.log(rest.denominator) - math.log(rest.numerator)
    else:
        joint = conjunctive(*ms)  # raises AccuracyError if 1 − K sinks into the dense form's rounding noise
        k = float(joint[0])
        if k < 0.5:  # small K: −log1p(−K) keeps its relative accuracy
            value = -math.log1p(-k)
        elif _pair_cost(ms) <= MAX_FALLBACK_PAIRS:  # 1 − K as the non-empty total, without underflow
            masks, mant, ex = _wide_nonempty_fold(ms)
            _, total, top = _wide_total(mant, ex)
            value = -(math.log(total) + top * math.log(2))
        else:  # only the dense form is affordable; its non-empty total is >= DENSE_CONFLICT_LIMIT here
            nonempty = joint.masses[1:] if len(joint) and int(joint.masks[0]) == 0 else joint.masses
            value = -math.log(math.fsum(nonempty.tolist()))
    value = value + 0.0  # -0.0 -> 0.0
    return value / math.log(base) if base is not None else value


# -- disjunctive rule (2.41, 2.42) -------------------------------------------------------------

def disjunctive_by_masses(m1: MassFunction, m2: MassFunction, *more: MassFunction) -> MassFunction:
    """Disjunctive rule by its definition, m(A) = Σ_{B ∪ C = A} m1(B) m2(C) (Eq. 2.41).

    Parameters
    ----------
    m1, m2, *more : MassFunction
        Two or more mass functions on the same frame (Fractions throughout for an exact result;
        one float input makes the result float).

    Returns
    -------
    MassFunction
        The disjunctive combination.

    Raises
    ------
    FrameMismatchError
        If the frames differ.
    MassError
        If an argument is not a MassFunction.
    """
    ms, exact = _common((m1, m2) + more)
    masks, vals = _fold_pairwise(ms, np.bitwise_or)
    return _result(ms, masks, vals, exact)


def disjunctive_by_implicabilities(m1: MassFunction, m2: MassFunction, *more: MassFunction) -> MassFunction:
    """Disjunctive rule as a product of implicabilities, b(A) = b1(A) b2(A) (Eq. 2.42).

    Parameters
    ----------
    m1, m2, *more : MassFunction
        Two or more mass functions on the same frame (Fractions throughout for an exact result;
        one float input makes the result float).

    Returns
    -------
    MassFunction
        The disjunctive combination.

    Raises
    ------
    FrameMismatchError
        If the frames differ.
    MassError
        If an argument is not a MassFunction.
    FrameTooLargeError
        If the frame is too large for dense vectors.
    """
    ms, exact = _common((m1, m2) + more)
    b = _dense_product(ms, "b")
    return _from_dense(ms, T.transform_inplace(b, superset=False, op="-"), exact)


def disjunctive(m1: MassFunction, m2: MassFunction, *more: MassFunction) -> MassFunction:
    """The disjunctive rule (Dubois & Prade 1986; Eq. 2.41–2.42): "one of the sources is right".

    Computed in whichever of the mass form (2.41) and the implicability form (2.42) is cheaper.
    (The converted thesis text prints the rule's circled ∪ as ⊕ in Sect. 2.2.3.)

    Parameters
    ----------
    m1, m2, *more : MassFunction
        Two or more mass functions on the same frame (Fractions throughout for an exact result;
        one float input makes the result float).

    Returns
    -------
    MassFunction
        The disjunctive combination.

    Raises
    ------
    FrameMismatchError
        If the frames differ.
    MassError
        If an argument is not a MassFunction.

    Examples
    --------
    >>> from ebf import Frame, MassFunction
    >>> F = Frame("abc")
    >>> disjunctive(MassFunction(F, {"a": 1.0}), MassFunction(F, {"b": 1.0}))["ab"]
    1.0
    """
    ms = (m1, m2) + more
    _common(ms)
    if _dense_is_cheaper(ms):
        return disjunctive_by_implicabilities(*ms)
    return disjunctive_by_masses(*ms)


# -- Yager and Dubois–Prade (2.43, 2.44) --------------------------------------------------------

def yager(m1: MassFunction, m2: MassFunction, *more: MassFunction) -> MassFunction:
    """Yager's rule (Eq. 2.43): the conjunctive combination with the conflict m⊙(∅) moved to Θ.

    (The thesis writes ⊗ in Eq. 2.43 where the conjunctive ⊙ is meant.) For more than two
    inputs the conflict of the joint conjunctive combination goes to Θ (Yager's rule is not
    associative, so this differs from folding it pairwise).

    Parameters
    ----------
    m1, m2, *more : MassFunction
        Two or more mass functions on the same frame (Fractions throughout for an exact result;
        one float input makes the result float).

    Returns
    -------
    MassFunction
        A normalized mass function.

    Raises
    ------
    FrameMismatchError
        If the frames differ.
    MassError
        If an argument is not a MassFunction.
    AccuracyError
        (float inputs) If the conflict is so high that the dense form would lose the non-empty masses
        to rounding; the message names the pairwise and exact alternatives.

    Examples
    --------
    >>> from ebf import Frame, MassFunction
    >>> F = Frame("ab")
    >>> yager(MassFunction(F, {"a": 1.0}), MassFunction(F, {"b": 1.0})).is_vacuous
    True
    """
    m = conjunctive(m1, m2, *more)
    masks, vals = m.masks.copy(), m.masses.copy()
    masks = np.where(masks == 0, m.frame.full, masks) if masks.dtype != object else np.array(
        [m.frame.full if int(x) == 0 else int(x) for x in masks], dtype=object)
    return MassFunction._from_arrays(m.frame, masks, vals, m.exact)


def dubois_prade(m1: MassFunction, m2: MassFunction, *more: MassFunction) -> MassFunction:
    """Dubois and Prade's rule (Eq. 2.44): conflicting pairs give their mass to B ∪ C.

    m(A) = Σ_{B∩C=A} m1(B)m2(C) + Σ_{B∩C=∅, B∪C=A} m1(B)m2(C) for A ≠ ∅, m(∅) = 0.
    For more than two inputs each tuple of focal sets gives its product to the joint
    intersection, or to the joint union if that intersection is empty (the rule is not
    associative). Equals Yager's rule on a two-element frame.

    Parameters
    ----------
    m1, m2, *more : MassFunction
        Two or more mass functions on the same frame (Fractions throughout for an exact result;
        one float input makes the result float).

    Returns
    -------
    MassFunction
        A normalized mass function.

    Raises
    ------
    FrameMismatchError
        If the frames differ.
    MassError
        If an argument is not a MassFunction.
    MassError
        If an input is not normalized (m(∅) > 0).

    Examples
    --------
    >>> from ebf import Frame, MassFunction
    >>> F = Frame("abc")
    >>> dubois_prade(MassFunction(F, {"a": 1.0}), MassFunction(F, {"b": 1.0}))["ab"]
    1.0
    """
    ms, exact = _common((m1, m2) + more)
    for m in ms:
        if not m.is_normalized:
            raise MassError(
                "Dubois and Prade's rule (Eq. 2.44) is defined for normalized mass functions; "
                "normalize the inputs first (m.normalize())"
            )
    n = ms[0].frame.n
    inter, union, vals = ms[0].masks, ms[0].masks, ms[0].masses
    for m in ms[1:]:
        if inter.dtype == object or m.masks.dtype == object:
            inter = np.array([int(x) & int(y) for x in inter for y in m.masks], dtype=object)
            union = np.array([int(x) | int(y) for x in union for y in m.masks], dtype=object)
        else:
            inter = np.bitwise_and.outer(inter, m.masks).ravel()
            union = np.bitwise_or.outer(union, m.masks).ravel()
        vals = np.multiply.outer(vals, m.masses).ravel()
    target = np.where(inter != 0, inter, union) if inter.dtype != object else np.array(
        [int(i) if int(i) != 0 else int(u) for i, u in zip(inter, union)], dtype=object)
    masks, vals = aggregate(target, vals, n, exact)
    return _result(ms, masks, vals, exact)


# -- cautious rule (2.45–2.47) ---------------------------------------------------------------------

def _weights(ms) -> list[np.ndarray]:
    for m in ms:
        m._require_nondogmatic("the cautious rule and conjunctive weights")
    return [m.to_dense("w") for m in ms]


def cautious_by_weights(m1: MassFunction, m2: MassFunction, *more: MassFunction) -> MassFunction:
    """Cautious rule via dense conjunctive weights: w12(A) = min(w1(A), w2(A)) (Eq. 2.46–2.47).

    The weights come from multiplicative Möbius transforms of the commonalities (no logs),
    so exact inputs give exact results.

    Parameters
    ----------
    m1, m2, *more : MassFunction
        Two or more mass functions on the same frame (Fractions throughout for an exact result;
        one float input makes the result float).

    Returns
    -------
    MassFunction
        The (unnormalized) cautious combination.

    Raises
    ------
    FrameMismatchError
        If the frames differ.
    MassError
        If an argument is not a MassFunction.
    DogmaticError
        If an input has m(Θ) = 0.
    AccuracyError
        (float inputs) If the products of weights leave the float range (m(Θ) tiny, e.g. 1e-40 on
        five elements); exact inputs work.
    FrameTooLargeError
        If the frame is too large for dense vectors.
    """
    ms, exact = _common((m1, m2) + more)
    ws = _weights(ms)
    w = ws[0]
    for other in ws[1:]:
        w = np.minimum(w, other) if not exact else np.array([min(a, b) for a, b in zip(w, other)], dtype=object)
    q = weights_to_commonalities(w)  # AccuracyError if the float products overflow
    return _from_dense(ms, _superset_mobius(q), exact)


def cautious_by_simple_functions(m1: MassFunction, m2: MassFunction, *more: MassFunction) -> MassFunction:
    """Cautious rule by its definition: the conjunctive combination ⊙_{A ⊂ Θ} A^{min w1(A), w2(A)}
    of (generalized) simple mass functions (Eq. 2.45, 2.47).

    A^w has m(A) = 1 − w and m(Θ) = w; for w > 1 its "mass" on A is negative (Smets 1995), so the
    combination runs on raw arrays. Exponential in 2^n pairs; the tests' oracle.

    Parameters
    ----------
    m1, m2, *more : MassFunction
        Two or more mass functions on the same frame (Fractions throughout for an exact result;
        one float input makes the result float).

    Returns
    -------
    MassFunction
        The (unnormalized) cautious combination.

    Raises
    ------
    FrameMismatchError
        If the frames differ.
    MassError
        If an argument is not a MassFunction.
    DogmaticError
        If an input has m(Θ) = 0.
    AccuracyError
        (float inputs) If the conjunctive weights leave the float range.
    """
    ms, exact = _common((m1, m2) + more)
    ws = _weights(ms)
    n, full = ms[0].frame.n, ms[0].frame.full
    one = Fraction(1) if exact else 1.0
    masks, vals = np.array([full], dtype=mask_dtype(n)), np.array([one], dtype=object if exact else float)
    size, steps = 1.0, 0  # floats: Σ|products| bounds the cancellation among the signed "masses"
    for A in range(full):
        wA = min(w[A] for w in ws)
        if wA == 1:
            continue
        sm = np.array([A, full], dtype=mask_dtype(n))
        sv = np.array([one - wA, wA], dtype=object if exact else float)
        masks, vals = _pairwise(masks, vals, sm, sv, np.bitwise_and, n)
        if not exact:
            size, steps = size * (abs(1 - wA) + abs(wA)), steps + 1
    if not exact and (steps + 1) * 2.0 ** -52 * size > 1e-10:
        raise AccuracyError(f"the generalized simple functions' signed masses cancel (Σ|products| = {size:.3g}): "
                            "float rounding would be visible in the result; use cautious_by_weights or exact "
                            "inputs (m.to_exact())")
    if not exact:
        # generalized simple functions (w > 1) have negative "masses", so the float sums carry
        # rounding noise of either sign: drop it as the dense forms do, refuse what is clearly negative
        keep = np.abs(vals) > ZERO_TOL
        masks, vals = masks[keep], vals[keep]
        if np.any(vals < 0):
            raise AccuracyError(f"float rounding left a negative mass ({vals.min():.3g}) in the cautious "
                                "combination; combine exact inputs instead (m.to_exact())")
    return _result(ms, masks, vals, exact)


def cautious(m1: MassFunction, m2: MassFunction, *more: MassFunction) -> MassFunction:
    """Denœux's cautious conjunctive rule (Eq. 2.45–2.47), for non-distinct evidence.

    Takes the minimum of the conjunctive weights. Commutative, associative and idempotent
    (m ∧ m = m). Inputs must be non-dogmatic (m(Θ) > 0). The result is unnormalized (the
    conjunctive ⊙ of simple functions, Denœux 2008). The vacuous function is neutral only for
    separable m (all w(A) ≤ 1): where some w(A) > 1, min(w(A), 1) = 1 discards that weight.

    Parameters
    ----------
    m1, m2, *more : MassFunction
        Two or more mass functions on the same frame (Fractions throughout for an exact result;
        one float input makes the result float).

    Returns
    -------
    MassFunction
        The (unnormalized) cautious combination.

    Raises
    ------
    FrameMismatchError
        If the frames differ.
    MassError
        If an argument is not a MassFunction.
    DogmaticError
        If an input has m(Θ) = 0 (its weights are undefined); discount it first.
    AccuracyError
        (float inputs) If the products of weights leave the float range; exact inputs work.

    Examples
    --------
    >>> from ebf import Frame, MassFunction
    >>> m = MassFunction(Frame("ab"), {"a": 0.5, "ab": 0.5})
    >>> cautious(m, m) == m
    True
    """
    return cautious_by_weights(m1, m2, *more)


_RULES = {
    "conjunctive": conjunctive, "dempster": dempster, "disjunctive": disjunctive,
    "yager": yager, "dubois_prade": dubois_prade, "cautious": cautious,
}


def combine(masses: Iterable[MassFunction], rule: str = "dempster") -> MassFunction:
    """Combine a sequence of mass functions with the named rule of Sect. 2.2 (n-ary; see the module docstring).

    Parameters
    ----------
    masses : iterable of MassFunction
        One or more mass functions on the same frame (a single one is returned as it is).
    rule : {"conjunctive", "dempster", "disjunctive", "yager", "dubois_prade", "cautious"}
        The rule: :func:`conjunctive` (Eq. 2.39), :func:`dempster` (2.30), :func:`disjunctive` (2.41),
        :func:`yager` (2.43), :func:`dubois_prade` (2.44) or :func:`cautious` (2.47).

    Returns
    -------
    MassFunction
        The combination.

    Raises
    ------
    OptionError
        For an unknown ``rule``.
    MassError
        If ``masses`` is empty or holds something other than mass functions.
    TotalConflictError, DogmaticError, FrameMismatchError, AccuracyError
        As raised by the rule itself.

    Examples
    --------
    >>> from ebf import Frame, MassFunction
    >>> F = Frame("ab")
    >>> m = MassFunction(F, {"a": 0.5, "ab": 0.5})
    >>> combine([m, m], "conjunctive")["a"]
    0.75
    """
    check_option(rule, tuple(_RULES), "rule")
    try:
        ms = tuple(masses)
    except TypeError:
        raise MassError(f"combine() needs an iterable of mass functions, got {type(masses).__name__}") from None
    if not ms:
        raise MassError("combine() needs at least one mass function, got none")
    same_frame(*ms)
    if len(ms) == 1:
        return ms[0]
    return _RULES[rule](*ms)
