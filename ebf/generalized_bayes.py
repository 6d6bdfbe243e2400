"""The generalized Bayesian theorem (GBT) of Smets (thesis Sect. 2.6, Eq. 2.70–2.82).

From the singleton likelihoods l(x) = pl[x](Y) of an observation Y, one per x ∈ Θ_X, the
GBT gives the belief on Θ_X induced by the observation, with no prior:

* m[Y](X)   = η Π_{x∈X} l(x) Π_{x∉X} (1 − l(x))            (2.70)
* bel[Y](X) = η Π_{x∉X} (1 − l(x)) − η Π_{x∈Θ} (1 − l(x))     (2.71)
* pl[Y](X)  = η (1 − Π_{x∈X} (1 − l(x)))                     (2.72)
* q[Y](X)   = η Π_{x∈X} l(x)                                 (2.73)
* η⁻¹       = 1 − Π_{x∈Θ} (1 − l(x))                          (2.74)

(unnormalized: η = 1, and the mass Π(1 − l) stays on ∅). m[Y] is a product measure over the
elements, so its dense vector is a Kronecker product; single-set queries are sums of logs
(``log1p``/``expm1``) and never underflow, whatever the frame size. Several conditionally
independent observations multiply their likelihoods (2.76–2.77), which equals combining the
individual GBT beliefs by Dempster's rule (2.78). A prior is combined by Dempster's rule (2.75).
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping, Sequence
from fractions import Fraction
from numbers import Rational
from typing import Any, Union

import numpy as np

from .mass import require_mass_function
from .errors import AccuracyError, LikelihoodError, OptionError, ShapeError, TotalConflictError
from .frame import Frame, masks_to_bool, mask_dtype
from .mass import ZERO_TOL, MassFunction, as_frame
from .rules import dempster
from . import transforms as T

__all__ = ["GBT", "gbt", "gbt_posterior", "gbt_posterior_by_dempster", "likelihood_vector"]

#: what a likelihood argument may be: a mapping label -> l(x), or a frame-order sequence/array
Likelihoods = Union[Mapping[Any, Any], Sequence[Any], np.ndarray]


def _likelihood_value(v: Any) -> Any:
    """One likelihood as given: an int/Fraction (exact) or a real float; anything else is refused."""
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (numbers.Real, np.integer, np.floating)):
        raise LikelihoodError(f"likelihoods must be real numbers in [0, 1], got {v!r} ({type(v).__name__})")
    return v


def likelihood_vector(frame: Frame, likelihoods: Likelihoods) -> np.ndarray:
    """Validate ``likelihoods`` (mapping label -> l(x), or a sequence in frame order) as a vector.

    Exactness rule: the vector is exact (an object array of Fractions) only if **every** value is an
    int or a Fraction; one float (or numpy float) among them makes the whole vector float64, so a
    mix of float and Fraction likelihoods gives a float result downstream, never a result flagged
    exact that holds floats.

    Parameters
    ----------
    frame : Frame
        Θ_X, whose elements the likelihoods are indexed by.
    likelihoods : mapping or sequence
        l(x) = pl[x](y) ∈ [0, 1] for every x: a mapping label -> value covering the frame, or a
        one-dimensional sequence/array of ``frame.n`` values in frame order.

    Returns
    -------
    numpy.ndarray
        Shape (n,): object Fractions (all values exact) or float64.

    Raises
    ------
    LikelihoodError
        Missing or unknown labels, the wrong number or shape of values, values that are not real
        numbers (strings, bools, complex, None), NaN, or values outside [0, 1].

    Examples
    --------
    >>> from fractions import Fraction as Fr
    >>> likelihood_vector(Frame("ab"), {"a": Fr(1, 2), "b": 1})
    array([Fraction(1, 2), Fraction(1, 1)], dtype=object)
    >>> likelihood_vector(Frame("ab"), [Fr(1, 2), 0.25])
    array([0.5 , 0.25])
    """
    frame = as_frame(frame)
    if isinstance(likelihoods, Mapping):
        try:
            extra = [k for k in likelihoods if k not in frame]
        except TypeError:
            raise LikelihoodError("the likelihood mapping has unhashable keys; key it by the frame's labels") from None
        missing = [x for x in frame if x not in likelihoods]
        if extra:
            raise LikelihoodError(f"likelihood given for {extra[0]!r}, which is not in the frame {frame!r}")
        if missing:
            raise LikelihoodError(
                f"no likelihood pl[x](y) for x = {missing[0]!r}; give one for every element of the frame "
                "(0 if the observation is impossible under x)"
            )
        values = [likelihoods[x] for x in frame]
    else:
        if isinstance(likelihoods, (str, bytes)):
            raise LikelihoodError(f"likelihoods must be numbers in [0, 1], got the string {likelihoods!r}")
        try:
            arr = np.asarray(likelihoods, dtype=object) if not isinstance(likelihoods, np.ndarray) else likelihoods
        except ValueError:  # ragged nested sequences
            raise LikelihoodError("likelihoods must be a flat sequence of numbers, one per element") from None
        if arr.ndim != 1:
            raise LikelihoodError(f"likelihoods must be one-dimensional (one per element, frame order), got shape {arr.shape}")
        values = list(arr)
        if len(values) != frame.n:
            raise LikelihoodError(f"expected {frame.n} likelihoods (one per element, frame order), got {len(values)}")
    values = [_likelihood_value(v) for v in values]
    exact = all(isinstance(v, (int, Rational, np.integer)) for v in values)
    if exact:
        vec = np.array([Fraction(int(v)) if isinstance(v, np.integer) else Fraction(v) for v in values], dtype=object)
        bad = [v for v in vec if not 0 <= v <= 1]
    else:
        vec = np.array([float(v) for v in values], dtype=float).reshape(len(values))
        bad = vec[~((vec >= 0) & (vec <= 1))].tolist()
    if bad:
        raise LikelihoodError(
            f"likelihood {bad[0]} is outside [0, 1]; pl[x](y) is a plausibility — rescale densities, "
            "e.g. divide by their maximum (Eq. 3.52, 4.36)"
        )
    return vec


class GBT:
    """The belief function induced on Θ by singleton likelihoods through the GBT (Eq. 2.70–2.74).

    Sets may be given as any subset form or, for vectorised queries on big frames, as a boolean
    array of shape (..., n); then an array of values is returned. Float queries work in log space
    and never underflow, whatever the frame size; exact likelihoods give exact Fractions.

    Parameters
    ----------
    frame : Frame or str
        Θ_X.
    likelihoods : mapping or sequence
        l(x) = pl[x](Y) ∈ [0, 1] for every x (mapping label -> value or frame-order sequence).
    *more : mapping or sequence
        Likelihoods of further conditionally independent observations; multiplied in (Eq. 2.76–2.77),
        which is Dempster's combination m[y₁, y₂] = m[y₁] ⊕ m[y₂] of the separate GBT beliefs
        (Eq. 2.58, 2.78).
    normalize : bool, default True
        Apply η of Eq. (2.74); False gives the unnormalized versions.

    Attributes
    ----------
    likelihoods : numpy.ndarray
        The (multiplied) likelihoods: object Fractions if every given value was an int or Fraction,
        else float64 — a single float anywhere makes the GBT a float one (:attr:`exact` False).
    exact : bool
        Whether the values returned are exact Fractions.

    Raises
    ------
    LikelihoodError
        Invalid likelihoods (see :func:`likelihood_vector`).
    OptionError
        If ``normalize`` is not a bool.

    Examples
    --------
    >>> g = GBT("abc", [0.9, 0.5, 0.1])
    >>> round(g.pl("a"), 4), round(g.bel("ab"), 4)
    (0.9424, 0.8953)
    """

    def __init__(self, frame: Frame | str, likelihoods: Likelihoods, *more: Likelihoods, normalize: bool = True) -> None:
        self.frame = as_frame(frame)
        if not isinstance(normalize, (bool, np.bool_)):
            raise OptionError(f"normalize must be True or False, got {normalize!r}")
        vectors = [likelihood_vector(self.frame, likelihoods)] + [likelihood_vector(self.frame, extra) for extra in more]
        self.exact = all(v.dtype == object for v in vectors)
        lik = vectors[0] if self.exact else vectors[0].astype(float)
        for other in vectors[1:]:
            lik = lik * (other if self.exact else other.astype(float))
        self.likelihoods = lik
        self.normalize = bool(normalize)
        if self.exact:
            self._none = _prod(1 - x for x in lik)  # Π (1 − l): the unnormalized mass of ∅
        else:
            with np.errstate(divide="ignore"):
                self._log_l = np.log(lik)
                self._log_1ml = np.log1p(-lik)
            self._log_none = float(self._log_1ml.sum())

    # -- normalization ------------------------------------------------------------------
    def _inv_eta(self) -> Any:
        """1/η = 1 − Π_Θ (1 − l(x)) (Eq. 2.74), or 1 if unnormalized; TotalConflictError if 0."""
        if not self.normalize:
            return Fraction(1) if self.exact else 1.0
        inv = (1 - self._none) if self.exact else float(-np.expm1(self._log_none))
        if inv == 0:
            raise TotalConflictError(
                "every likelihood is 0: the observation is impossible under every x, so the normalized GBT is "
                "undefined; use normalize=False to keep the mass on ∅"
            )
        return inv

    @property
    def eta(self) -> Any:
        """η = 1 / (1 − Π_Θ (1 − l(x))) (Eq. 2.74), or 1 if unnormalized.

        Raises
        ------
        TotalConflictError
            If normalized and every likelihood is 0.
        AccuracyError
            If η is too large for a float (1/η below ~1e-308; the set queries still work, they
            divide by 1/η instead of multiplying by η).
        """
        inv = self._inv_eta()
        if self.exact:
            return 1 / inv
        if inv < 1 / np.finfo(float).max:
            raise AccuracyError(f"η = 1/{inv:.3g} overflows a float; use the set queries (m, bel, pl, q, log_q), "
                                "which divide by 1/η, or exact Fraction likelihoods")
        return 1.0 / inv

    def _sel(self, subset: Any) -> np.ndarray:
        if isinstance(subset, np.ndarray) and subset.dtype == bool:
            if subset.ndim == 0 or subset.shape[-1] != self.frame.n:
                raise ShapeError(f"boolean sets need last dimension {self.frame.n}, got shape {subset.shape}")
            return subset
        return masks_to_bool([self.frame.mask(subset)], self.frame.n)[0]

    @staticmethod
    def _each(query: Any, X: np.ndarray) -> np.ndarray:
        """An exact query over a boolean array (..., n) of sets, one set at a time (object array of Fractions)."""
        rows = X.reshape(-1, X.shape[-1])
        out = np.empty(len(rows), dtype=object)
        for k, row in enumerate(rows):
            out[k] = query(row)
        return out.reshape(X.shape[:-1])

    def _out(self, value: Any, subset: Any) -> Any:
        if isinstance(subset, np.ndarray) and subset.dtype == bool:
            return value
        return value if self.exact else float(value)

    # -- the four representations -------------------------------------------------------------
    def log_q(self, subset: Any) -> Any:
        """log q[Y](X) = log η + Σ_{x∈X} log l(x) (Eq. 2.73 in log space; −inf if some l(x) = 0; 0 at ∅).

        Parameters
        ----------
        subset : subset-like or numpy.ndarray of bool
            X, or a boolean array (..., n) of sets.

        Returns
        -------
        float or numpy.ndarray
            Natural logarithm of q[Y](X) (a float also for exact likelihoods: logs are not rational).
        """
        X = self._sel(subset)
        if self.exact and X.ndim > 1:
            return self._each(self.log_q, X)
        if self.exact:
            if not X.any():
                return 0.0
            terms = [l for l, s in zip(self.likelihoods, X) if s]
            if any(l == 0 for l in terms):
                return -math.inf
            return sum(_log_fraction(l) for l in terms) - _log_fraction(self._inv_eta())
        with np.errstate(invalid="ignore"):
            value = np.where(X, self._log_l, 0.0).sum(axis=-1) - math.log(self._inv_eta())
        value = np.where(X.any(axis=-1), value, 0.0)  # q(∅) = 1: all the mass
        return self._out(value, subset)

    def q(self, subset: Any) -> Any:
        """q[Y](X) = η Π_{x∈X} l(x) for X ≠ ∅ (Eq. 2.73); q(∅) = 1.

        Parameters
        ----------
        subset : subset-like or numpy.ndarray of bool
            X, or a boolean array (..., n) of sets.

        Returns
        -------
        Fraction, float or numpy.ndarray
        """
        X = self._sel(subset)
        if self.exact and X.ndim > 1:
            return self._each(self.q, X)
        if self.exact:
            return _prod(l for l, s in zip(self.likelihoods, X) if s) / self._inv_eta() if X.any() else Fraction(1)
        return self._out(np.exp(self.log_q(X)), subset)

    def m(self, subset: Any) -> Any:
        """m[Y](X) = η Π_{x∈X} l(x) Π_{x∉X} (1 − l(x)) (Eq. 2.70).

        Parameters
        ----------
        subset : subset-like or numpy.ndarray of bool
            X, or a boolean array (..., n) of sets.

        Returns
        -------
        Fraction, float or numpy.ndarray
        """
        X = self._sel(subset)
        if self.exact and X.ndim > 1:
            return self._each(self.m, X)
        if self.exact:
            if self.normalize and not X.any():
                return Fraction(0)
            return _prod(l if s else 1 - l for l, s in zip(self.likelihoods, X)) / self._inv_eta()
        with np.errstate(invalid="ignore"):
            log = np.where(X, self._log_l, self._log_1ml).sum(axis=-1)
        value = np.exp(log - math.log(self._inv_eta()))
        if not self.normalize:
            return self._out(value, subset)
        return self._out(np.where(X.any(axis=-1), value, 0.0), subset)

    def pl(self, subset: Any) -> Any:
        """pl[Y](X) = η (1 − Π_{x∈X} (1 − l(x))) (Eq. 2.72), via −expm1 of a sum of log1p.

        Parameters
        ----------
        subset : subset-like or numpy.ndarray of bool
            X, or a boolean array (..., n) of sets.

        Returns
        -------
        Fraction, float or numpy.ndarray
        """
        X = self._sel(subset)
        if self.exact and X.ndim > 1:
            return self._each(self.pl, X)
        if self.exact:
            return (1 - _prod(1 - l for l, s in zip(self.likelihoods, X) if s)) / self._inv_eta()
        value = -np.expm1(np.where(X, self._log_1ml, 0.0).sum(axis=-1)) / self._inv_eta()
        return self._out(np.minimum(value, 1.0), subset)

    def bel(self, subset: Any) -> Any:
        """bel[Y](X) = η Π_{x∉X} (1 − l(x)) − η Π_{x∈Θ} (1 − l(x)) (Eq. 2.71), bel[x](Ȳ) = 1 − l(x).

        Parameters
        ----------
        subset : subset-like or numpy.ndarray of bool
            X, or a boolean array (..., n) of sets.

        Returns
        -------
        Fraction, float or numpy.ndarray
        """
        X = self._sel(subset)
        if self.exact and X.ndim > 1:
            return self._each(self.bel, X)
        if self.exact:
            outside = _prod(1 - l for l, s in zip(self.likelihoods, X) if not s)
            return (outside - self._none) / self._inv_eta()
        outside = np.where(X, 0.0, self._log_1ml).sum(axis=-1)
        # e^a − e^b = e^a (1 − e^{b−a}) with b ≤ a; stable for tiny products
        with np.errstate(invalid="ignore"):
            value = np.exp(outside) * -np.expm1(self._log_none - outside)
        value = np.where(np.isfinite(outside), value, 0.0) / self._inv_eta()
        return self._out(np.minimum(value, 1.0), subset)

    # -- as a mass function ----------------------------------------------------------------------
    def to_mass_function(self) -> MassFunction:
        """The GBT mass function (Eq. 2.70) with only its focal sets.

        Elements with l(x) = 1 are in every focal set and those with l(x) = 0 in none, so the
        focal sets are the 2^u subsets of the u "uncertain" elements (Kronecker product, no
        loop over sets); u must allow a dense vector.

        Returns
        -------
        MassFunction
            Exact if :attr:`exact`; normalized unless ``normalize=False``.

        Raises
        ------
        TotalConflictError
            If normalized and every likelihood is 0.
        FrameTooLargeError
            If more than 2^26 (float) or 2^20 (exact) focal sets would be needed.
        """
        if self.normalize:
            self._inv_eta()  # raises TotalConflictError (naming normalize=False) if every likelihood is 0
        lik = self.likelihoods
        n = self.frame.n
        sure = np.array([l == 1 for l in lik], dtype=bool)
        uncertain = np.flatnonzero(np.array([0 < l < 1 for l in lik], dtype=bool))
        T.check_dense_size(len(uncertain), self.exact)
        one = Fraction(1) if self.exact else 1.0
        v = np.array([one], dtype=object if self.exact else float)
        for i in uncertain:
            v = np.concatenate((v * (one - lik[i]), v * lik[i]))
        # map the local index (bit j <-> uncertain element j) to frame masks
        local = np.arange(v.size, dtype=np.int64)
        base = int(sum(1 << int(i) for i in np.flatnonzero(sure)))
        if n <= 63:
            masks = np.full(v.size, base, dtype=np.int64)
            for j, i in enumerate(uncertain):
                masks |= ((local >> j) & 1) << int(i)
        else:
            masks = np.array([base | sum(1 << int(i) for j, i in enumerate(uncertain) if k >> j & 1) for k in local], dtype=object)
        return MassFunction._from_arrays(self.frame, masks.astype(mask_dtype(n)), v, self.exact, normalize=self.normalize)


def _log_fraction(x: Fraction) -> float:
    """log of a positive Fraction without the float underflow of log(float(x))."""
    return math.log(x.numerator) - math.log(x.denominator)


def _prod(values: Any) -> Fraction:
    out = Fraction(1)
    for v in values:
        out *= v
    return out


def gbt(frame: Frame | str, likelihoods: Likelihoods, *more: Likelihoods, normalize: bool = True) -> MassFunction:
    """The GBT mass function m[y](X) of Eq. (2.70) (normalized by η of 2.74 unless ``normalize=False``).

    For single-set queries on big frames use :class:`GBT` directly.

    Parameters
    ----------
    frame : Frame or str
        Θ_X.
    likelihoods : mapping or sequence
        l(x) = pl[x](y) ∈ [0, 1] for every x ∈ Θ.
    *more : mapping or sequence
        Likelihoods of further conditionally independent observations (Eq. 2.76–2.77).
    normalize : bool, default True
        Apply η (Eq. 2.74).

    Returns
    -------
    MassFunction
        Exact only if every likelihood is an int or Fraction; any float among them gives a float
        result (see :func:`likelihood_vector`).

    Raises
    ------
    LikelihoodError
        Invalid likelihoods.
    TotalConflictError
        If normalized and every likelihood is 0.
    FrameTooLargeError
        If more than 26 (float) or 20 (exact) likelihoods lie strictly between 0 and 1.

    Examples
    --------
    >>> from fractions import Fraction as Fr
    >>> m = gbt("ab", {"a": Fr(1, 2), "b": Fr(1, 4)})
    >>> m["a"], m["b"], m["ab"]
    (Fraction(3, 5), Fraction(1, 5), Fraction(1, 5))
    """
    return GBT(frame, likelihoods, *more, normalize=normalize).to_mass_function()


def gbt_posterior_by_dempster(prior: MassFunction, likelihoods: Likelihoods, *more: Likelihoods,
                              normalize: bool = True) -> MassFunction:
    """m[y, e₀] = m[y] ⊕ m[e₀] (Eq. 2.75, an instance of Eq. 2.58) literally: the GBT mass function combined with the prior.

    The oracle for :func:`gbt_posterior`.

    Parameters
    ----------
    prior : MassFunction
        m[e₀] on Θ_X.
    likelihoods : mapping or sequence
        l(x) = pl[x](y) for every x.
    *more : mapping or sequence
        Likelihoods of further observations (Eq. 2.77).
    normalize : bool, default True
        Dempster's rule (True) or the conjunctive rule (False).

    Returns
    -------
    MassFunction
        Exact only if the prior and every likelihood are exact.

    Raises
    ------
    MassError
        If ``prior`` is not a MassFunction.
    LikelihoodError
        Invalid likelihoods.
    TotalConflictError
        If normalized and the observation is impossible under every focal set of the prior.
    """
    from .rules import conjunctive
    require_mass_function(prior, "prior")
    m = gbt(prior.frame, likelihoods, *more, normalize=False)
    if not (m.exact and prior.exact):  # mixed exact/float input gives a float result
        m, prior = m.to_float(), prior.to_float()
    return dempster(m, prior) if normalize else conjunctive(m, prior)


def gbt_posterior(prior: MassFunction, likelihoods: Likelihoods, *more: Likelihoods, normalize: bool = True) -> MassFunction:
    """Posterior m[y, e₀] from a prior m[e₀] and likelihoods pl[x](y) (Eq. 2.75, 2.80–2.81).

    m[y, e₀] = m[y] ⊕ m[e₀] is Eq. (2.58) with the observation and the prior as the two pieces of
    evidence. In commonality form: q[y, e₀](A) ∝ q[e₀](A) Π_{x∈A} l(x), the GBT's q (2.73) times
    the prior's (2.36); one dense pass, O(n·2^n). With a Bayesian prior and probabilistic
    likelihoods this is Bayes' theorem (2.79–2.82).

    Parameters
    ----------
    prior : MassFunction
        m[e₀] on Θ_X (a dense 2^n pass: small frames).
    likelihoods : mapping or sequence
        l(x) = pl[x](y) for every x.
    *more : mapping or sequence
        Likelihoods of further observations (Eq. 2.77).
    normalize : bool, default True
        Normalize the posterior (Dempster's rule) or keep the conflict on ∅ (conjunctive rule).

    Returns
    -------
    MassFunction
        Exact only if the prior and every likelihood are exact (a float anywhere gives floats).

    Raises
    ------
    MassError
        If ``prior`` is not a MassFunction.
    LikelihoodError
        Invalid likelihoods.
    FrameTooLargeError
        If the frame is too large for dense vectors.
    TotalConflictError
        If ``normalize`` and the observation is impossible under every focal set of the prior.
    AccuracyError
        If the posterior's non-empty masses all underflow in floating point although the
        observation is possible (e.g. prior masses and likelihoods of 1e-300); use exact inputs.
    """
    require_mass_function(prior, "prior")
    g = GBT(prior.frame, likelihoods, *more, normalize=False)
    exact = prior.exact and g.exact
    p = prior if exact else prior.to_float()
    lik = g.likelihoods if exact else g.likelihoods.astype(float)
    q_prior = p.to_dense("q")
    # q of the unnormalized GBT for every set: subset-multiplicative zeta of the singletons
    qg = T.dense_zeros(prior.frame.n, exact) + (Fraction(1) if exact else 1.0)
    qg[[1 << i for i in range(prior.frame.n)]] = lik
    qg = T.subset_zeta_mul(qg)
    post = T.superset_mobius(q_prior * qg)
    if not normalize:
        return MassFunction.from_dense(prior.frame, post, atol=ZERO_TOL)  # post is a Möbius transform: drop its noise
    # normalize before from_dense, which drops |m| <= 1e-12 as rounding noise: small likelihoods
    # give small unnormalized masses that are not noise
    post[0] = Fraction(0) if exact else 0.0
    total = post.sum()
    if exact and total <= 0:
        raise TotalConflictError(_IMPOSSIBLE)
    if not exact and not total > np.finfo(float).tiny:  # zero, subnormal (few digits left) or negative noise
        # is the observation really impossible? some focal set of the prior must hold an x with l(x) > 0
        possible = masks_to_bool(p.masks, p.frame.n) @ (lik > 0)
        if not np.any(possible & (p.masks != 0)):
            raise TotalConflictError(_IMPOSSIBLE)
        raise AccuracyError(
            f"the posterior's non-empty masses sum to {float(total):.3g}: they underflow in floating point although the "
            "observation is possible; pass exact inputs (prior.to_exact(), Fraction likelihoods) for this case"
        )
    return MassFunction.from_dense(prior.frame, post / total, normalize=True, atol=ZERO_TOL)


_IMPOSSIBLE = ("the observation is impossible under every focal set of the prior (total conflict); "
               "use normalize=False to keep the conflict on ∅")
