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

from collections.abc import Mapping
from fractions import Fraction
from numbers import Rational

import numpy as np

from .errors import LikelihoodError, TotalConflictError
from .frame import Frame, masks_to_bool, mask_dtype
from .mass import ZERO_TOL, MassFunction, as_frame
from .rules import dempster
from . import transforms as T

__all__ = ["GBT", "gbt", "gbt_posterior", "gbt_posterior_by_dempster", "likelihood_vector"]


def likelihood_vector(frame: Frame, likelihoods) -> np.ndarray:
    """Validate ``likelihoods`` (mapping label -> l(x), or a sequence in frame order) as a vector.

    Exact (object array of Fractions) if every value is an int or Fraction, else float64.
    """
    if isinstance(likelihoods, Mapping):
        missing = [x for x in frame if x not in likelihoods]
        extra = [k for k in likelihoods if k not in frame]
        if extra:
            raise LikelihoodError(f"likelihood given for {extra[0]!r}, which is not in the frame {frame!r}")
        if missing:
            raise LikelihoodError(
                f"no likelihood pl[x](y) for x = {missing[0]!r}; give one for every element of the frame "
                "(0 if the observation is impossible under x)"
            )
        values = [likelihoods[x] for x in frame]
    else:
        values = list(np.asarray(likelihoods, dtype=object).ravel()) if not isinstance(likelihoods, np.ndarray) or likelihoods.dtype == object else list(likelihoods.ravel())
        if len(values) != frame.n:
            raise LikelihoodError(f"expected {frame.n} likelihoods (one per element, frame order), got {len(values)}")
    exact = all(isinstance(v, (int, Rational, np.integer)) and not isinstance(v, (bool, np.bool_)) for v in values)
    if exact:
        vec = np.array([Fraction(int(v)) if isinstance(v, np.integer) else Fraction(v) for v in values], dtype=object)
        bad = [v for v in vec if not 0 <= v <= 1]
    else:
        try:
            vec = np.array([float(v) for v in values])
        except (TypeError, ValueError):
            raise LikelihoodError("likelihoods must be numbers in [0, 1]") from None
        bad = vec[~((vec >= 0) & (vec <= 1))].tolist()
    if bad:
        raise LikelihoodError(
            f"likelihood {bad[0]} is outside [0, 1]; pl[x](y) is a plausibility — rescale densities, "
            "e.g. divide by their maximum (Eq. 3.52, 4.36)"
        )
    return vec


class GBT:
    """The belief function induced on Θ by singleton likelihoods through the GBT (Eq. 2.70–2.74).

    Parameters
    ----------
    frame : Frame
        Θ_X.
    likelihoods : mapping or sequence
        l(x) = pl[x](Y) ∈ [0, 1] for every x (mapping label -> value or frame-order sequence).
    *more : mapping or sequence
        Likelihoods of further conditionally independent observations; multiplied in (Eq. 2.77).
    normalize : bool, default True
        Apply η of Eq. (2.74); False gives the unnormalized versions.

    Sets may be given as any subset form or, for vectorised queries on big frames, as a boolean
    array of shape (..., n); then an array of values is returned.
    """

    def __init__(self, frame: Frame | str, likelihoods, *more, normalize: bool = True):
        self.frame = as_frame(frame)
        lik = likelihood_vector(self.frame, likelihoods)
        for extra in more:
            other = likelihood_vector(self.frame, extra)
            if lik.dtype == object and other.dtype != object:
                lik = lik.astype(float)
            lik = lik * other
        self.likelihoods = lik
        self.exact = lik.dtype == object
        self.normalize = normalize
        if self.exact:
            self._none = _prod(1 - x for x in lik)  # Π (1 − l): the unnormalized mass of ∅
        else:
            with np.errstate(divide="ignore"):
                self._log_l = np.log(lik)
                self._log_1ml = np.log1p(-lik)
            self._log_none = float(self._log_1ml.sum())

    # -- normalization ------------------------------------------------------------------
    @property
    def eta(self):
        """η = 1 / (1 − Π_Θ (1 − l(x))) (Eq. 2.74), or 1 if unnormalized."""
        if not self.normalize:
            return Fraction(1) if self.exact else 1.0
        inv = (1 - self._none) if self.exact else -np.expm1(self._log_none)
        if inv == 0:
            raise TotalConflictError(
                "every likelihood is 0: the observation is impossible under every x, so the normalized GBT is "
                "undefined; use normalize=False to keep the mass on ∅"
            )
        return 1 / inv if self.exact else float(1 / inv)

    def _sel(self, subset) -> np.ndarray:
        if isinstance(subset, np.ndarray) and subset.dtype == bool:
            if subset.shape[-1] != self.frame.n:
                raise LikelihoodError(f"boolean sets need last dimension {self.frame.n}, got shape {subset.shape}")
            return subset
        return masks_to_bool([self.frame.mask(subset)], self.frame.n)[0]

    def _out(self, value, subset):
        if isinstance(subset, np.ndarray) and subset.dtype == bool:
            return value
        return value if self.exact else float(value)

    # -- the four representations -------------------------------------------------------------
    def log_q(self, subset):
        """log q[Y](X) = log η + Σ_{x∈X} log l(x) (Eq. 2.73 in log space; −inf if some l(x) = 0; 0 at ∅)."""
        X = self._sel(subset)
        if self.exact:
            raise TypeError("log_q is for float likelihoods; use q() for exact values")
        with np.errstate(invalid="ignore"):
            value = np.where(X, self._log_l, 0.0).sum(axis=-1) + np.log(self.eta)
        value = np.where(X.any(axis=-1), value, 0.0)  # q(∅) = 1: all the mass
        return self._out(value, subset)

    def q(self, subset):
        """q[Y](X) = η Π_{x∈X} l(x) for X ≠ ∅ (Eq. 2.73); q(∅) = 1."""
        X = self._sel(subset)
        if self.exact:
            return self.eta * _prod(l for l, s in zip(self.likelihoods, X) if s) if X.any() else Fraction(1)
        return self._out(np.exp(self.log_q(X)), subset)

    def m(self, subset):
        """m[Y](X) = η Π_{x∈X} l(x) Π_{x∉X} (1 − l(x)) (Eq. 2.70)."""
        X = self._sel(subset)
        if self.exact:
            if self.normalize and not X.any():
                return Fraction(0)
            return self.eta * _prod(l if s else 1 - l for l, s in zip(self.likelihoods, X))
        with np.errstate(invalid="ignore"):
            log = np.where(X, self._log_l, self._log_1ml).sum(axis=-1)
        value = np.exp(log) * self.eta
        if not self.normalize:
            return self._out(value, subset)
        return self._out(np.where(X.any(axis=-1), value, 0.0), subset)

    def pl(self, subset):
        """pl[Y](X) = η (1 − Π_{x∈X} (1 − l(x))) (Eq. 2.72), via −expm1 of a sum of log1p."""
        X = self._sel(subset)
        if self.exact:
            return self.eta * (1 - _prod(1 - l for l, s in zip(self.likelihoods, X) if s))
        value = -np.expm1(np.where(X, self._log_1ml, 0.0).sum(axis=-1)) * self.eta
        return self._out(value, subset)

    def bel(self, subset):
        """bel[Y](X) = η Π_{x∉X} (1 − l(x)) − η Π_{x∈Θ} (1 − l(x)) (Eq. 2.71), bel[x](Ȳ) = 1 − l(x)."""
        X = self._sel(subset)
        if self.exact:
            outside = _prod(1 - l for l, s in zip(self.likelihoods, X) if not s)
            return self.eta * (outside - self._none)
        outside = np.where(X, 0.0, self._log_1ml).sum(axis=-1)
        # e^a − e^b = e^a (1 − e^{b−a}) with b ≤ a; stable for tiny products
        with np.errstate(invalid="ignore"):
            value = np.exp(outside) * -np.expm1(self._log_none - outside)
        value = np.where(np.isfinite(outside), value, 0.0) * self.eta
        return self._out(value, subset)

    # -- as a mass function ----------------------------------------------------------------------
    def to_mass_function(self) -> MassFunction:
        """The GBT mass function (Eq. 2.70) with only its focal sets.

        Elements with l(x) = 1 are in every focal set and those with l(x) = 0 in none, so the
        focal sets are the 2^u subsets of the u "uncertain" elements (Kronecker product, no
        loop over sets); u must allow a dense vector.
        """
        if self.normalize:
            _ = self.eta  # raises TotalConflictError (naming normalize=False) if every likelihood is 0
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


def _prod(values):
    out = Fraction(1)
    for v in values:
        out *= v
    return out


def gbt(frame: Frame | str, likelihoods, *more, normalize: bool = True) -> MassFunction:
    """The GBT mass function m[y](X) of Eq. (2.70) (normalized by η of 2.74 unless ``normalize=False``).

    ``likelihoods`` maps each x ∈ Θ to pl[x](y); further arguments are the likelihoods of more
    conditionally independent observations (Eq. 2.76–2.77). For single-set queries on big frames
    use :class:`GBT` directly.

    Examples
    --------
    >>> from fractions import Fraction as Fr
    >>> m = gbt("ab", {"a": Fr(1, 2), "b": Fr(1, 4)})
    >>> m["a"], m["b"], m["ab"]
    (Fraction(3, 5), Fraction(1, 5), Fraction(1, 5))
    """
    return GBT(frame, likelihoods, *more, normalize=normalize).to_mass_function()


def gbt_posterior_by_dempster(prior: MassFunction, likelihoods, *more, normalize: bool = True) -> MassFunction:
    """m[y, e₀] = m[y] ⊕ m[e₀] (Eq. 2.75) literally: the GBT mass function combined with the prior."""
    from .rules import conjunctive
    m = gbt(prior.frame, likelihoods, *more, normalize=False)
    return dempster(m, prior) if normalize else conjunctive(m, prior)


def gbt_posterior(prior: MassFunction, likelihoods, *more, normalize: bool = True) -> MassFunction:
    """Posterior m[y, e₀] from a prior m[e₀] and likelihoods pl[x](y) (Eq. 2.75, 2.80–2.81).

    In commonality form: q[y, e₀](A) ∝ q[e₀](A) Π_{x∈A} l(x), the GBT's q (2.73) times the
    prior's (2.36); one dense pass, O(n·2^n). With a Bayesian prior and probabilistic
    likelihoods this is Bayes' theorem (2.79–2.82).

    Raises
    ------
    TotalConflictError
        If ``normalize`` and the observation is impossible under every focal set of the prior.
    """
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
    if total <= 0:
        raise TotalConflictError(
            "the observation is impossible under every focal set of the prior (total conflict); "
            "use normalize=False to keep the conflict on ∅"
        )
    return MassFunction.from_dense(prior.frame, post / total, normalize=True, atol=ZERO_TOL)
