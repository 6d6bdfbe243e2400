"""Hypothesis strategies shared by the unit tests of the ebf core (Chapter 2).

Frames have 1–6 one-character labels (drawn from a pool, so the labels and their order vary).
Mass functions come in every class of Sect. 2.1.5 — general, unnormalized (mass on ∅),
dogmatic, non-dogmatic, Bayesian, consonant, simple, categorical, vacuous — with exact
``Fraction`` masses or float masses. Exact masses are ratios of small integer weights, so
exact identities can be asserted with ``==``; float masses use real-valued weights.
"""

from __future__ import annotations

from fractions import Fraction

from hypothesis import strategies as st

from ebf import Frame, MassFunction, ProductFrame

LABEL_POOL = "abcdefghkxyz"

#: every class the mass function strategy can produce
KINDS = (
    "general", "unnormalized", "dogmatic", "nondogmatic", "bayesian",
    "consonant", "simple", "categorical", "vacuous",
)
#: kinds that are normalized (m(∅) = 0)
NORMALIZED_KINDS = tuple(k for k in KINDS if k != "unnormalized")


def frames(min_size: int = 1, max_size: int = 6) -> st.SearchStrategy[Frame]:
    """Frames of ``min_size``..``max_size`` distinct one-character labels."""
    return st.lists(st.sampled_from(LABEL_POOL), min_size=min_size, max_size=max_size, unique=True).map(
        lambda labels: Frame("".join(labels))
    )


def _weights(draw, count: int, exact: bool) -> list:
    """``count`` positive masses summing to 1 (exactly for ``exact``)."""
    if exact:
        w = draw(st.lists(st.integers(1, 30), min_size=count, max_size=count))
        total = sum(w)
        return [Fraction(x, total) for x in w]
    w = draw(st.lists(st.floats(1e-3, 1.0, allow_nan=False, allow_infinity=False), min_size=count, max_size=count))
    total = sum(w)
    return [x / total for x in w]


def _masks(draw, lo: int, hi: int, max_count: int, min_count: int = 1) -> list[int]:
    """Distinct masks in [lo, hi]."""
    size = hi - lo + 1
    return draw(st.lists(st.integers(lo, hi), min_size=min(min_count, size), max_size=min(max_count, size), unique=True))


def _chain(draw, frame: Frame, max_count: int) -> list[int]:
    """Nested masks A0 ⊂ A1 ⊂ … : prefixes of a random ordering of the elements."""
    order = draw(st.permutations(range(frame.n)))
    prefixes = [sum(1 << i for i in order[:k]) for k in range(1, frame.n + 1)]
    chosen = draw(st.lists(st.sampled_from(prefixes), min_size=1, max_size=min(max_count, len(prefixes)), unique=True))
    return sorted(chosen)


def _kind_masks(draw, frame: Frame, kind: str, max_focal: int) -> list[int]:
    full = frame.full
    if kind == "general":
        return _masks(draw, 1, full, max_focal)
    if kind == "unnormalized":
        return [0] + _masks(draw, 1, full, max_focal - 1)
    if kind == "dogmatic":
        return _masks(draw, 1, full - 1, max_focal)
    if kind == "nondogmatic":
        return sorted(set(_masks(draw, 1, full - 1, max_focal - 1, min_count=0)) | {full}) if full > 1 else [full]
    if kind == "bayesian":
        return draw(st.lists(st.sampled_from(frame.singletons()), min_size=1, max_size=min(max_focal, frame.n), unique=True))
    if kind == "consonant":
        return _chain(draw, frame, max_focal)
    if kind == "simple":
        return [draw(st.integers(1, full - 1)), full]
    if kind == "categorical":
        return [draw(st.integers(1, full))]
    if kind == "vacuous":
        return [full]
    raise ValueError(f"unknown kind {kind!r}")


@st.composite
def mass_functions(draw, frame: Frame | None = None, *, exact: bool | None = None, kind: str | None = None,
                   kinds=KINDS, max_focal: int = 8, min_size: int = 1, max_size: int = 6) -> MassFunction:
    """A mass function of class ``kind`` (default: any of ``kinds``) on ``frame`` (default: a random frame).

    ``exact``: Fraction masses (True), float masses (False) or either (None).
    Kinds needing a strict non-empty subset of Θ (dogmatic, simple) get at least two elements.
    """
    if kind is None:
        kind = draw(st.sampled_from(kinds))
    if frame is None:
        need_two = kind in ("dogmatic", "simple")
        frame = draw(frames(max(min_size, 2) if need_two else min_size, max_size))
    if exact is None:
        exact = draw(st.booleans())
    if frame.n == 1 and kind in ("dogmatic", "simple"):
        kind = "vacuous"  # a one-element frame has no non-empty strict subset
    masks = _kind_masks(draw, frame, kind, max_focal)
    masses = _weights(draw, len(masks), exact)
    return MassFunction(frame, dict(zip(masks, masses)))


@st.composite
def mass_function_lists(draw, count: int, *, exact: bool | None = None, kind: str | None = None, kinds=KINDS,
                        max_focal: int = 6, min_size: int = 1, max_size: int = 5) -> list[MassFunction]:
    """``count`` mass functions on one common random frame, all exact or all float."""
    need_two = kind in ("dogmatic", "simple") or (kind is None and any(k in ("dogmatic", "simple") for k in kinds))
    frame = draw(frames(max(min_size, 2) if need_two else min_size, max_size))
    if exact is None:
        exact = draw(st.booleans())
    return [draw(mass_functions(frame, exact=exact, kind=kind, kinds=kinds, max_focal=max_focal)) for _ in range(count)]


@st.composite
def conflicting_pairs(draw, *, exact: bool | None = None, total: bool = False, min_size: int = 2, max_size: int = 6):
    """Two mass functions whose focal sets lie in disjoint halves P and Θ \\ P of the frame.

    With ``total`` the conflict is K = 1 (flat contradiction); otherwise m1 keeps a small mass
    ε on Θ, so K = 1 − ε (highly, not totally, conflicting).
    """
    frame = draw(frames(min_size, max_size))
    if exact is None:
        exact = draw(st.booleans())
    P = draw(st.integers(1, frame.full - 1))
    Q = frame.full ^ P

    def subsets_of(part):
        subs = [s for s in range(1, frame.full + 1) if s & ~part == 0]
        return draw(st.lists(st.sampled_from(subs), min_size=1, max_size=min(4, len(subs)), unique=True))

    f1, f2 = subsets_of(P), subsets_of(Q)
    w1, w2 = _weights(draw, len(f1), exact), _weights(draw, len(f2), exact)
    if not total:
        eps = Fraction(1, draw(st.sampled_from([20, 100, 1000]))) if exact else draw(st.sampled_from([0.05, 1e-2, 1e-4]))
        w1 = [x * (1 - eps) for x in w1]
        f1, w1 = f1 + [frame.full], w1 + [eps]
    return MassFunction(frame, dict(zip(f1, w1))), MassFunction(frame, dict(zip(f2, w2)))


def product_frames(max_factor: int = 3, factors: int = 2, max_total: int = 6, min_factor: int = 1) -> st.SearchStrategy[ProductFrame]:
    """Product frames of ``factors`` small factors (each min_factor..max_factor labels, total size <= max_total)."""
    pools = ["abc", "xyz", "uvw", "pqr"]

    def build(sizes):
        return ProductFrame(*(Frame(pools[i][:s]) for i, s in enumerate(sizes)))

    def small(sizes):
        total = 1
        for s in sizes:
            total *= s
        return total <= max_total

    return st.lists(st.integers(min_factor, max_factor), min_size=factors, max_size=factors).filter(small).map(build)


def probability_vectors(n: int, exact: bool) -> st.SearchStrategy[list]:
    """Probability vectors of length ``n`` (all entries > 0), exact or float."""
    @st.composite
    def build(draw):
        return _weights(draw, n, exact)
    return build()


def likelihoods(n: int, exact: bool, allow_zero: bool = True) -> st.SearchStrategy[list]:
    """Likelihood vectors l ∈ [0, 1]^n (exact: multiples of 1/12; float: any value, the ends included)."""
    if exact:
        lo = 0 if allow_zero else 1
        return st.lists(st.integers(lo, 12).map(lambda k: Fraction(k, 12)), min_size=n, max_size=n)
    lo = 0.0 if allow_zero else 1e-6
    return st.lists(st.one_of(st.floats(lo, 1.0), st.sampled_from([lo, 1.0])), min_size=n, max_size=n)
