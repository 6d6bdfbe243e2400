"""Write the published test vectors in tests/vectors/ from ebf's exact definitional forms.

    python tools/make_vectors.py            # (re)write tests/vectors/*.json
    python tools/make_vectors.py --check    # regenerate in memory; exit 1 if the files differ
    python tools/make_vectors.py --out DIR  # write somewhere else

Every case is drawn with ``numpy.random.default_rng(seed)`` (one seed per topic, stored in
the file) as a mass function (or likelihoods, or a probability distribution) with small
``fractions.Fraction`` masses, and its expected result is computed with Fractions by the
*definitional* form of the operation in ebf — the form that follows the thesis' equation
literally (``ebf.conjunctive_by_masses`` for Eq. 2.39, ``m.bel(A)`` summing Eq. 2.6 over the
focal sets, ``ebf.condition_by_combination`` for Eq. 2.54, ...), never the fast transform
that the tests then check. Float quantities (entropies, the weight of conflict) are
evaluated from the exact inputs in 60-digit decimal arithmetic and written correctly
rounded with 17 significant digits.

The output is deterministic: the same numpy and ebf give byte-identical files (keys sorted,
cases sorted by id, a fixed serializer). The format is described in tests/vectors/README.md.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections import defaultdict
from decimal import Decimal, localcontext
from fractions import Fraction
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:  # run from a checkout without installing ebf
    sys.path.insert(0, str(ROOT))

import ebf  # noqa: E402
from ebf import MassFunction  # noqa: E402

VECTORS = ROOT / "tests" / "vectors"
FORMAT = "ebf-vectors/1"
GENERATOR = "tools/make_vectors.py"
LABELS = "abcdefghijkl"  # frames are prefixes of this: 1 to 6 elements, and a few of 10 to 12
OMEGA = "uvwxyz"      # the conditioning frame Ω of the conditional topic
REPRESENTATIONS = ("m", "b", "bel", "pl", "q", "w")

# -- subsets, values and mass functions as JSON --------------------------------------------------


def subset_str(frame: str, mask: int) -> str:
    """A subset as the string of its labels in frame order ("" for ∅)."""
    return "".join(frame[i] for i in range(len(frame)) if mask >> i & 1)


def rational(x) -> str:
    """An exact value as "p/q" (integers as "1", "0"); refuses anything that is not exact."""
    if not isinstance(x, (int, Fraction)) or isinstance(x, bool):
        raise TypeError(f"expected an exact value, got {x!r} ({type(x).__name__})")
    return str(Fraction(x))


def mass_json(m: MassFunction) -> dict:
    """Focal sets only: {subset: "p/q"}."""
    frame = "".join(m.frame.labels)
    if not m.exact:
        raise TypeError("the vectors are built from exact mass functions only")
    return {subset_str(frame, mask): rational(v) for mask, v in m.to_dict().items()}


def all_subsets_json(frame: str, value_of, skip_full: bool = False) -> dict:
    """{subset: "p/q"} over all 2^n subsets (without Θ if ``skip_full``)."""
    full = (1 << len(frame)) - 1
    return {subset_str(frame, A): rational(value_of(A)) for A in range(1 << len(frame)) if not (skip_full and A == full)}


def to_float17(x: Decimal) -> float:
    """The double nearest to a high-precision Decimal (written later with 17 significant digits)."""
    return float(x) + 0.0


def _dec(x: Fraction) -> Decimal:
    return Decimal(x.numerator) / Decimal(x.denominator)


def dec_log(x: Fraction, base) -> Decimal:
    """log_base(x) in the current decimal context; base 2 or "e"."""
    value = _dec(x).ln()
    return value if base == "e" else value / Decimal(base).ln()


def entropy_dec(probabilities, base) -> Decimal:
    """−Σ p log p (Eq. 2.85) for exact p, 0·log 0 = 0, in 60-digit decimals."""
    with localcontext() as ctx:
        ctx.prec = 60
        total = Decimal(0)
        for p in probabilities:
            if p > 0:
                total -= _dec(p) * dec_log(p, base)
        return +total


def error_json(exc: BaseException) -> dict:
    """{"error": ClassName} for an ebf error (the class must be exported by ebf)."""
    name = type(exc).__name__
    if not (isinstance(exc, ebf.EBFError) and getattr(ebf, name, None) is type(exc)):
        raise TypeError(f"unexpected exception {exc!r} while generating the vectors") from exc
    return {"error": name}


def expect(fn):
    """Evaluate ``fn()``; an ebf error becomes the expected {"error": ...}."""
    try:
        return fn()
    except ebf.EBFError as exc:
        return error_json(exc)


# -- deterministic JSON ---------------------------------------------------------------------------


def _scalar_json(x) -> str:
    if isinstance(x, bool) or x is None:
        return json.dumps(x)
    if isinstance(x, float):
        if not np.isfinite(x):
            raise ValueError("non-finite floats have no JSON form; leave such cases out")
        text = format(x, ".17g")
        return text if any(c in text for c in ".eE") else text + ".0"
    if isinstance(x, int):
        return str(x)
    if isinstance(x, str):
        return json.dumps(x, ensure_ascii=False)
    raise TypeError(f"cannot serialize {x!r}")


def _is_scalar(x) -> bool:
    return not isinstance(x, (dict, list))


#: the file header's and each case's fields come first, in this order; every other key is sorted
FIELD_ORDER = ("format", "topic", "description", "generator", "seed", "cases",
               "id", "operation", "frame", "params", "inputs", "expected")


def _key_rank(item) -> tuple:
    k = item[0]
    return (0, FIELD_ORDER.index(k), "") if k in FIELD_ORDER else (1, 0, k)


def dumps(x, indent: int = 0) -> str:
    """JSON: the fields of FIELD_ORDER in that order, other keys sorted; objects and arrays of
    scalars on one line; floats with ``'%.17g'`` (17 significant digits, trailing zeros dropped)."""
    pad, inner = " " * indent, " " * (indent + 2)
    if isinstance(x, dict):
        items = sorted(x.items(), key=_key_rank)
        if all(_is_scalar(v) for _, v in items):
            return "{" + ", ".join(f"{json.dumps(k, ensure_ascii=False)}: {_scalar_json(v)}" for k, v in items) + "}"
        body = ",\n".join(f"{inner}{json.dumps(k, ensure_ascii=False)}: {dumps(v, indent + 2)}" for k, v in items)
        return "{\n" + body + "\n" + pad + "}"
    if isinstance(x, list):
        if all(_is_scalar(v) for v in x):
            return "[" + ", ".join(_scalar_json(v) for v in x) + "]"
        return "[\n" + ",\n".join(inner + dumps(v, indent + 2) for v in x) + "\n" + pad + "]"
    return _scalar_json(x)


# -- random exact inputs -----------------------------------------------------------------------------


def fractions_summing_to_one(rng: np.random.Generator, k: int, total=Fraction(1)) -> list[Fraction]:
    """k positive Fractions with small denominators summing to ``total``."""
    weights = [int(w) for w in rng.integers(1, 10, size=k)]
    s = sum(weights)
    return [total * Fraction(w, s) for w in weights]


def pick(rng: np.random.Generator, pool: list[int], k: int) -> list[int]:
    """k distinct elements of ``pool`` (sorted)."""
    k = min(k, len(pool))
    idx = rng.choice(len(pool), size=k, replace=False)
    return sorted(pool[int(i)] for i in idx)


def make_mass(frame: str, masses: dict[int, Fraction]) -> MassFunction:
    m = MassFunction(frame, masses)
    if not (m.exact and sum(masses.values()) == 1):
        raise RuntimeError(f"generator bug: {masses} is not an exact mass function")
    return m


KINDS = ("generic", "nondogmatic", "unnormalized", "unnormalized_nondogmatic", "dogmatic", "bayesian",
         "consonant", "simple", "vacuous", "categorical", "total_conflict")


def random_mass(rng: np.random.Generator, n: int, kind: str) -> MassFunction:
    """An exact mass function of the given kind on the frame LABELS[:n]."""
    frame, full = LABELS[:n], (1 << n) - 1
    nonempty = list(range(1, full + 1))
    most = min(2 + n, len(nonempty))
    if kind == "vacuous":
        return MassFunction.vacuous(frame)
    if kind == "total_conflict":
        return make_mass(frame, {0: Fraction(1)})
    if kind == "categorical":
        return MassFunction.categorical(frame, int(rng.integers(1, full + 1)))
    if kind == "simple":
        if n == 1:
            raise ValueError("no simple mass function with a strict non-empty focal set on one element")
        A = int(rng.integers(1, full))
        w = Fraction(int(rng.integers(1, 10)), 10)
        return make_mass(frame, {A: 1 - w, full: w})
    if kind == "bayesian":
        sets = pick(rng, [1 << i for i in range(n)], int(rng.integers(1, n + 1)))
    elif kind == "consonant":
        order = [int(i) for i in rng.permutation(n)]
        chain = [sum(1 << order[j] for j in range(length)) for length in range(1, n + 1)]
        sets = pick(rng, chain, int(rng.integers(1, n + 1)))
    elif kind == "dogmatic":
        if n == 1:
            raise ValueError("a normalized dogmatic mass function needs at least two elements")
        sets = pick(rng, nonempty[:-1], int(rng.integers(1, most + 1)))
    elif kind in ("generic", "unnormalized"):
        sets = pick(rng, nonempty, int(rng.integers(1, most + 1)))
    elif kind in ("nondogmatic", "unnormalized_nondogmatic"):
        sets = sorted(set(pick(rng, nonempty, int(rng.integers(1, most + 1)))) | {full})
    else:
        raise ValueError(f"unknown kind {kind!r}")
    if kind.startswith("unnormalized"):
        sets = [0] + sets
    return make_mass(frame, dict(zip(sets, fractions_summing_to_one(rng, len(sets)))))


def kinds_for(n: int) -> list[str]:
    out = [k for k in KINDS if not (n == 1 and k in ("simple", "dogmatic"))]
    return out


def conflicting_pair(rng: np.random.Generator, n: int, eps_range=(20, 100)) -> tuple[MassFunction, MassFunction]:
    """Highly (not totally) conflicting: m1 lives mostly inside S, m2 mostly inside Θ \\ S."""
    frame, full = LABELS[:n], (1 << n) - 1
    S = int(rng.integers(1, full))
    T = full ^ S
    out = []
    for inside in (S, T):
        subs = [A for A in range(1, full + 1) if A & ~inside == 0]
        sets = pick(rng, subs, int(rng.integers(1, min(3, len(subs)) + 1)))
        eps = Fraction(1, int(rng.integers(*eps_range)))
        masses = dict(zip(sets, fractions_summing_to_one(rng, len(sets), 1 - eps)))
        leak = int(rng.choice([A for A in range(1, full + 1) if A & ~inside]))  # reaches the other side
        masses[leak] = masses.get(leak, 0) + eps
        out.append(make_mass(frame, masses))
    return out[0], out[1]


def disjoint_pair(rng: np.random.Generator, n: int) -> tuple[MassFunction, MassFunction]:
    """Totally conflicting: every focal set of m1 is disjoint from every focal set of m2."""
    frame, full = LABELS[:n], (1 << n) - 1
    S = int(rng.integers(1, full))
    out = []
    for inside in (S, full ^ S):
        subs = [A for A in range(1, full + 1) if A & ~inside == 0]
        sets = pick(rng, subs, int(rng.integers(1, min(3, len(subs)) + 1)))
        out.append(make_mass(frame, dict(zip(sets, fractions_summing_to_one(rng, len(sets))))))
    return out[0], out[1]


def random_fraction01(rng: np.random.Generator) -> Fraction:
    """A likelihood in [0, 1]: 0 and 1 sometimes, otherwise p/q with q <= 12."""
    r = rng.random()
    if r < 0.12:
        return Fraction(0)
    if r < 0.24:
        return Fraction(1)
    q = int(rng.integers(2, 13))
    return Fraction(int(rng.integers(1, q)), q)


# -- case bookkeeping ----------------------------------------------------------------------------


class Cases:
    """Collects the cases of one topic and numbers them per operation."""

    def __init__(self, topic: str):
        self.topic = topic
        self.cases: list[dict] = []
        self._count: dict[str, int] = defaultdict(int)
        self._seen: set[str] = set()

    def add(self, operation: str, frame: str, inputs: dict, expected, params: dict | None = None) -> None:
        """Append a case (a repeat of an earlier operation, frame, inputs and params is dropped)."""
        key = dumps([operation, frame, inputs, params or {}])
        if key in self._seen:
            return
        self._seen.add(key)
        self._count[operation] += 1
        self.cases.append({
            "id": f"{self.topic}/{operation}/{self._count[operation]:03d}",
            "operation": operation,
            "frame": frame,
            "inputs": inputs,
            "params": params or {},
            "expected": expected,
        })


def frame_of(m: MassFunction) -> str:
    return "".join(m.frame.labels)


# -- topics ------------------------------------------------------------------------------------------


def representations(rng: np.random.Generator) -> list[dict]:
    c = Cases("representations")
    for n in range(1, 7):
        kinds = kinds_for(n)
        if n >= 5:  # bigger frames: fewer kinds, the vectors stay small
            kinds = ["generic", "nondogmatic", "unnormalized_nondogmatic", "dogmatic", "bayesian", "consonant"]
        for kind in kinds:
            m = random_mass(rng, n, kind)
            frame = frame_of(m)
            definitional = {"m": m.__getitem__, "b": m.b, "bel": m.bel, "pl": m.pl, "q": m.q, "w": m.w}
            for rep in REPRESENTATIONS:
                expected = expect(lambda: all_subsets_json(frame, definitional[rep], skip_full=rep == "w"))
                c.add(rep, frame, {"m": mass_json(m)}, expected)
    m = random_mass(rng, 10, "unnormalized_nondogmatic")  # one frame of 10 elements: 1 024 subsets
    frame = frame_of(m)
    definitional = {"m": m.__getitem__, "b": m.b, "bel": m.bel, "pl": m.pl, "q": m.q, "w": m.w}
    for rep in REPRESENTATIONS:
        c.add(rep, frame, {"m": mass_json(m)}, expect(lambda: all_subsets_json(frame, definitional[rep], skip_full=rep == "w")))
    return c.cases


def conversions(rng: np.random.Generator) -> list[dict]:
    c = Cases("conversions")
    for n in range(1, 7):
        kinds = ["generic", "nondogmatic", "unnormalized", "unnormalized_nondogmatic", "dogmatic", "bayesian", "consonant"]
        if n == 1:
            kinds = ["generic", "unnormalized", "total_conflict"]
        if n >= 5:
            kinds = ["nondogmatic", "unnormalized_nondogmatic", "dogmatic"]
        for kind in kinds:
            m = random_mass(rng, n, kind)
            frame = frame_of(m)
            definitional = {"b": m.b, "bel": m.bel, "pl": m.pl, "q": m.q, "w": m.w}
            for rep in ("b", "bel", "pl", "q", "w"):
                if rep == "w" and m.is_dogmatic:
                    continue  # w exists only for m(Θ) > 0
                vector = all_subsets_json(frame, definitional[rep], skip_full=rep == "w")
                c.add(f"from_{rep}", frame, {rep: vector}, mass_json(m))
    return c.cases


def _yager_by_masses(m1: MassFunction, m2: MassFunction) -> MassFunction:
    """Eq. (2.43) literally: the conjunctive combination (2.39) with m⊙(∅) moved onto Θ."""
    conj = ebf.conjunctive_by_masses(m1, m2).to_dict()
    full = m1.frame.full
    empty = conj.pop(0, Fraction(0))
    conj[full] = conj.get(full, Fraction(0)) + empty
    return MassFunction(m1.frame, conj)


def _weight_of_conflict(ms) -> float:
    """Con = −ln(1 − K) (Eq. 2.33) with K = m⊙(∅) from the definitional conjunctive rule."""
    K = ebf.conjunctive_by_masses(*ms)[0]
    with localcontext() as ctx:
        ctx.prec = 60
        return to_float17(-dec_log(1 - K, "e"))


RULES = {
    "conjunctive": lambda *ms: mass_json(ebf.conjunctive_by_masses(*ms)),
    "dempster": lambda *ms: mass_json(ebf.dempster_by_masses(*ms)),
    "disjunctive": lambda *ms: mass_json(ebf.disjunctive_by_masses(*ms)),
    "yager": lambda m1, m2: mass_json(_yager_by_masses(m1, m2)),
    "dubois_prade": lambda m1, m2: mass_json(ebf.dubois_prade(m1, m2)),
    "cautious": lambda *ms: mass_json(ebf.cautious_by_simple_functions(*ms)),
    "conflict_mass": lambda *ms: rational(ebf.conjunctive_by_masses(*ms)[0]),
    "weight_of_conflict": lambda *ms: _weight_of_conflict(ms),
}
ASSOCIATIVE = ("conjunctive", "dempster", "disjunctive", "cautious", "conflict_mass", "weight_of_conflict")


def rules(rng: np.random.Generator) -> list[dict]:
    c = Cases("rules")
    groups: list[tuple[MassFunction, ...]] = []
    F = "abc"
    groups.append((make_mass(F, {1: Fraction(99, 100), 2: Fraction(1, 100)}),   # Zadeh's example (Sect. 2.2)
                   make_mass(F, {4: Fraction(99, 100), 2: Fraction(1, 100)})))
    pair_kinds = [("generic", "generic"), ("nondogmatic", "nondogmatic"), ("unnormalized_nondogmatic", "nondogmatic"),
                  ("bayesian", "bayesian"), ("consonant", "consonant"), ("dogmatic", "nondogmatic"),
                  ("simple", "simple"), ("vacuous", "generic"), ("categorical", "nondogmatic"), ("bayesian", "consonant"),
                  ("nondogmatic", "simple"), ("unnormalized_nondogmatic", "unnormalized_nondogmatic")]
    for n in range(1, 7):
        for k1, k2 in pair_kinds:
            if n == 1 and "simple" in (k1, k2) or n == 1 and "dogmatic" in (k1, k2):
                continue
            if n >= 5 and (k1, k2) not in (("generic", "generic"), ("nondogmatic", "nondogmatic"), ("dogmatic", "nondogmatic"),
                                           ("unnormalized_nondogmatic", "nondogmatic"), ("nondogmatic", "simple")):
                continue
            groups.append((random_mass(rng, n, k1), random_mass(rng, n, k2)))
        if n >= 2:
            groups.append(conflicting_pair(rng, n))
            groups.append(disjoint_pair(rng, n))
    m = random_mass(rng, 3, "nondogmatic")
    groups.append((m, m))  # idempotence of the cautious rule
    for n in (2, 3, 4):  # three sources for the associative rules
        groups.append(tuple(random_mass(rng, n, k) for k in ("nondogmatic", "unnormalized_nondogmatic", "nondogmatic")))
    groups.append(tuple(random_mass(rng, 3, k) for k in ("generic", "dogmatic", "bayesian")))
    # near-total conflict, 1 - K = 2 eps - eps^2 with eps = 1/2 * 10^-12 (and 10^-6): Dempster's rule is
    # still defined, but 1 - K computed as 1 - sum of conflicting products cancels to nothing in floats
    for n, eps in ((3, Fraction(1, 2 * 10**12)), (3, Fraction(1, 10**6)), (12, Fraction(1, 2 * 10**12))):
        full = (1 << n) - 1
        groups.append((make_mass(LABELS[:n], {1: 1 - eps, full: eps}), make_mass(LABELS[:n], {2: 1 - eps, full: eps})))
    for n in (10, 11, 12):  # big frames, a handful of focal sets each
        for k1, k2 in (("nondogmatic", "nondogmatic"), ("unnormalized_nondogmatic", "generic")):
            groups.append((random_mass(rng, n, k1), random_mass(rng, n, k2)))
    for ms in groups:
        frame = frame_of(ms[0])
        inputs = {f"m{i + 1}": mass_json(m) for i, m in enumerate(ms)}
        for op, fn in RULES.items():
            if len(ms) > 2 and op not in ASSOCIATIVE:
                continue  # Yager's and Dubois-Prade's rules are not associative: binary cases only
            if op == "weight_of_conflict" and ebf.conjunctive_by_masses(*ms)[0] == 1:
                continue  # Con = +inf has no JSON number; conflict_mass covers total conflict
            if op == "cautious" and len(frame) > 6:
                continue  # up to 2^n - 1 focal sets: too big for the files
            c.add(op, frame, inputs, expect(lambda: fn(*ms)), {"base": "e"} if op == "weight_of_conflict" else None)
    return c.cases


def conditioning(rng: np.random.Generator) -> list[dict]:
    c = Cases("conditioning")
    for n in range(1, 7):
        kinds = ["generic", "unnormalized", "dogmatic", "bayesian", "consonant", "nondogmatic"]
        if n == 1:
            kinds = ["generic", "unnormalized"]
        if n >= 5:
            kinds = ["generic", "unnormalized_nondogmatic", "consonant"]
        for kind in kinds:
            m = random_mass(rng, n, kind)
            frame, full = frame_of(m), m.frame.full
            givens = pick(rng, list(range(1, full + 1)), 2)
            if kind == "bayesian" and n >= 2:  # a given set of plausibility 0 (when there is one)
                impossible = full ^ int(np.bitwise_or.reduce(m.masks))
                if impossible:
                    givens.append(impossible)
            for A in givens:
                for normalize in (True, False):
                    expected = expect(lambda: mass_json(ebf.condition_by_combination(m, A, normalize=normalize)))
                    c.add("condition", frame, {"m": mass_json(m)}, expected,
                          {"given": subset_str(frame, A), "normalize": normalize})
    m = random_mass(rng, 3, "generic")
    for A in (0, 7):  # conditioning on ∅ and on Θ
        for normalize in (True, False):
            expected = expect(lambda: mass_json(ebf.condition_by_combination(m, A, normalize=normalize)))
            c.add("condition", "abc", {"m": mass_json(m)}, expected, {"given": subset_str("abc", A), "normalize": normalize})
    return c.cases


def conditional(rng: np.random.Generator) -> list[dict]:
    c = Cases("conditional")
    for n in range(1, 6):
        for k in (1, 2, 3, 4):
            if n == 5 and k == 4:
                continue
            omega, frame = OMEGA[:k], LABELS[:n]
            kinds = ["generic", "consonant", "bayesian", "nondogmatic", "unnormalized"] if n > 1 else ["generic", "unnormalized"]
            models = {w: random_mass(rng, n, kinds[int(rng.integers(len(kinds)))]) for w in omega}
            inputs = {"models": {w: mass_json(m) for w, m in models.items()}}
            for _ in range(2):
                given = subset_str(omega, int(rng.integers(1, 1 << k)))
                res = ebf.set_conditional_by_masses(models, given)  # Eq. (2.60)
                c.add("set_conditional", frame, inputs, mass_json(res), {"omega": omega, "given": given})
                if not all(models[w].is_normalized for w in given):
                    continue  # Eq. (2.61)-(2.62) hold for normalized singleton conditionals
                B = int(rng.integers(0, 1 << n))
                params = {"omega": omega, "given": given, "subset": subset_str(frame, B)}
                c.add("set_conditional_bel", frame, inputs, rational(res.bel(B)), params)  # bel (2.6) of (2.60)
                c.add("set_conditional_pl", frame, inputs, rational(res.pl(B)), params)
    # the evidential prediction (Eq. 3.6-3.7): m'(B) = sum over A of m(A) m[A](B), m[A] the disjunctive
    # combination of the singleton transition models m[x], x in A (Eq. 2.60); Theta_t = Theta_{t-1}
    for n in range(1, 6):
        kinds = ["generic", "consonant", "bayesian", "nondogmatic"] if n > 1 else ["generic"]
        for _ in range(2 if n <= 4 else 1):
            frame = LABELS[:n]
            models = {x: random_mass(rng, n, kinds[int(rng.integers(len(kinds)))]) for x in frame}
            prior = random_mass(rng, n, kinds[int(rng.integers(len(kinds)))])
            c.add("predict", frame, {"m": mass_json(prior), "models": {x: mass_json(m) for x, m in models.items()}},
                  mass_json(_predict_by_masses(prior, models)))
    return c.cases


def _predict_by_masses(prior: MassFunction, models: dict) -> MassFunction:
    """Eq. (3.6) literally: sum over the prior's focal sets A of m(A) times m[A] of Eq. (2.60)."""
    frame = frame_of(prior)
    out: dict[int, Fraction] = defaultdict(Fraction)
    for A, v in prior.to_dict().items():
        given = subset_str(frame, A)
        for B, w in ebf.set_conditional_by_masses(models, given).to_dict().items():
            out[B] += v * w
    return make_mass(frame, {B: w for B, w in out.items() if w})


def _likelihoods_json(frame: str, lik: list[Fraction]) -> dict:
    return {x: rational(v) for x, v in zip(frame, lik)}


def gbt(rng: np.random.Generator) -> list[dict]:
    c = Cases("gbt")
    observations = []
    for n in range(1, 7):
        for n_obs in (1, 1, 2, 3) if n <= 4 else (1, 2):
            observations.append((LABELS[:n], [[random_fraction01(rng) for _ in range(n)] for _ in range(n_obs)]))
    observations.append(("abc", [[Fraction(0)] * 3]))                                   # impossible observation
    observations.append(("abc", [[Fraction(1, 2), Fraction(0), Fraction(1, 3)], [Fraction(0), Fraction(1), Fraction(0)]]))  # jointly impossible
    observations.append(("abcd", [[Fraction(1)] * 4]))                                  # uninformative
    observations.append(("abcd", [[Fraction(1), Fraction(0), Fraction(1, 2), Fraction(1)]]))  # 0/1 likelihoods mixed
    observations.append(("abc", [[Fraction(0), Fraction(1), Fraction(0)]]))             # a certain observation
    for frame, liks in observations:
        inputs = {"likelihoods": [_likelihoods_json(frame, lik) for lik in liks]}
        for normalize in (True, False):
            params = {"normalize": normalize}

            def per_set(form):
                g = ebf.GBT(frame, *liks, normalize=normalize)  # Eq. (2.70)-(2.74) for one set at a time
                return all_subsets_json(frame, lambda A: getattr(g, form)(A))

            c.add("gbt_m", frame, inputs,
                  expect(lambda: {k: v for k, v in per_set("m").items() if v != "0"}), params)
            for form in ("bel", "pl", "q"):
                c.add(f"gbt_{form}", frame, inputs, expect(lambda: per_set(form)), params)
    # with a prior, Eq. (2.75): m[y, e0] = m[y] ⊕ m[e0]
    for n in range(1, 6):
        for kind in ("generic", "bayesian", "vacuous", "consonant"):
            if n == 1 and kind in ("consonant", "bayesian"):
                continue
            prior = random_mass(rng, n, kind)
            frame = frame_of(prior)
            liks = [[random_fraction01(rng) for _ in range(n)] for _ in range(int(rng.integers(1, 3)))]
            inputs = {"prior": mass_json(prior), "likelihoods": [_likelihoods_json(frame, lik) for lik in liks]}
            for normalize in (True, False):
                expected = expect(lambda: mass_json(ebf.gbt_posterior_by_dempster(prior, *liks, normalize=normalize)))
                c.add("gbt_posterior", frame, inputs, expected, {"normalize": normalize})
    prior = make_mass("abc", {1: Fraction(1, 2), 2: Fraction(1, 2)})
    liks = [[Fraction(0), Fraction(0), Fraction(1)]]  # impossible under every focal set of the prior
    for normalize in (True, False):
        expected = expect(lambda: mass_json(ebf.gbt_posterior_by_dempster(prior, *liks, normalize=normalize)))
        c.add("gbt_posterior", "abc", {"prior": mass_json(prior), "likelihoods": [_likelihoods_json("abc", liks[0])]},
              expected, {"normalize": normalize})
    return c.cases


def _betp_json(m: MassFunction) -> dict:
    return {x: rational(v) for x, v in ebf.pignistic(m).items()}


def decision(rng: np.random.Generator) -> list[dict]:
    c = Cases("decision")
    for n in range(1, 7):
        for kind in kinds_for(n) if n <= 4 else ["generic", "unnormalized", "consonant"]:
            m = random_mass(rng, n, kind)
            frame = frame_of(m)
            c.add("pignistic", frame, {"m": mass_json(m)}, expect(lambda: _betp_json(m)))
            if kind == "total_conflict":
                continue
            values = {x: Fraction(int(rng.integers(-10, 11)), int(rng.integers(1, 5))) for x in frame}
            expected = expect(lambda: rational(ebf.expected_value(m, values)))
            c.add("expected_value", frame, {"m": mass_json(m), "values": {x: rational(v) for x, v in values.items()}}, expected)
    return c.cases


def _float_of(fn):
    with localcontext() as ctx:
        ctx.prec = 60
        return to_float17(fn())


def uncertainty(rng: np.random.Generator) -> list[dict]:
    c = Cases("uncertainty")
    base = 2
    for n in range(1, 7):
        dists = [[Fraction(1, n)] * n]                                               # uniform: log2 n
        for _ in range(2):
            dists.append(fractions_summing_to_one(rng, n))
        if n >= 2:
            p = fractions_summing_to_one(rng, n - 1) + [Fraction(0)]                    # with a zero
            dists.append([p[int(i)] for i in rng.permutation(n)])
        for p in dists:
            c.add("shannon_entropy", LABELS[:n], {"p": {x: rational(v) for x, v in zip(LABELS, p)}},
                  _float_of(lambda: entropy_dec(p, base)), {"base": base})
    c.add("shannon_entropy", "abcd", {"p": {x: "1/4" for x in "abcd"}}, _float_of(lambda: entropy_dec([Fraction(1, 4)] * 4, "e")),
          {"base": "e"})
    for n in range(1, 7):
        kinds = [k for k in kinds_for(n) if not k.startswith("unnormalized") and k != "total_conflict"]
        if n >= 5:
            kinds = ["generic", "nondogmatic", "consonant", "bayesian"]
        for kind in kinds:
            m = random_mass(rng, n, kind)
            frame = frame_of(m)
            inputs = {"m": mass_json(m)}

            def gh():  # Eq. (2.87)
                return sum((_dec(v) * dec_log(Fraction(bin(A).count("1")), base) for A, v in m.to_dict().items()), Decimal(0))

            c.add("generalized_hartley", frame, inputs, _float_of(gh), {"base": base})
            p_au = ebf.aggregate_uncertainty_distribution(m)  # exact maximizer (Eq. 2.88)
            c.add("aggregate_uncertainty_distribution", frame, inputs, {x: rational(v) for x, v in p_au.items()})
            c.add("aggregate_uncertainty", frame, inputs, _float_of(lambda: entropy_dec(p_au.values(), base)), {"base": base})
            betp = ebf.pignistic(m)
            c.add("pignistic_entropy", frame, inputs, _float_of(lambda: entropy_dec(betp.values(), base)), {"base": base})
    m = random_mass(rng, 3, "unnormalized")  # the measures are defined for normalized m only
    for op in ("generalized_hartley", "aggregate_uncertainty"):
        fn = getattr(ebf, op)
        expected = expect(lambda: fn(m))
        if not isinstance(expected, dict):  # the vectors never hold a float computed by ebf itself
            raise RuntimeError(f"{op} of an unnormalized m was expected to raise MassError")
        c.add(op, "abc", {"m": mass_json(m)}, expected, {"base": base})
    return c.cases


# -- product frames (Sect. 2.3): marginalization and vacuous extension -------------------------------

SECOND = "uvwxyz"  # labels of the second factor of a product frame


def _token(x: str, y: str) -> str:
    return x + y


def product_tokens(f1: str, f2: str) -> list[str]:
    """The elements of f1 x f2 as two-character tokens "xy", in row-major order."""
    return [_token(x, y) for x in f1 for y in f2]


def relation_str(tokens: list[str], rel) -> str:
    """A subset of the product frame (a set of tokens) in row-major token order."""
    return "".join(t for t in tokens if t in rel)


def product(rng: np.random.Generator) -> list[dict]:
    c = Cases("product")
    for n1, n2 in ((1, 2), (2, 2), (2, 3), (3, 2), (3, 3)):
        f1, f2 = LABELS[:n1], SECOND[:n2]
        tokens = product_tokens(f1, f2)
        frame = "".join(tokens)
        factors = [f1, f2]
        for _ in range(3):
            # a joint mass function on random relations, and the cylinder and rectangle shapes
            k = int(rng.integers(1, 5))
            rels = set()
            while len(rels) < k:
                mask = int(rng.integers(0, 1 << len(tokens)))
                rels.add(frozenset(t for i, t in enumerate(tokens) if mask >> i & 1))
            masses = fractions_summing_to_one(rng, k)
            joint = {relation_str(tokens, r): rational(v) for r, v in zip(sorted(rels, key=sorted), masses)}
            for axis, names in ((0, f1), (1, f2)):
                marg: dict[str, Fraction] = defaultdict(Fraction)
                for r, v in zip(sorted(rels, key=sorted), masses):  # Eq. (2.50)-(2.51): project each focal set
                    proj = {t[axis] for t in r}
                    marg["".join(x for x in names if x in proj)] += v
                c.add("marginalize", frame, {"m": joint}, {k2: rational(v) for k2, v in marg.items() if v},
                      {"factors": factors, "axis": axis})
            for axis, names in ((0, f1), (1, f2)):
                m = random_mass(rng, len(names), "generic")
                # relabel the factor's m onto its own labels (random_mass draws on LABELS)
                marginal = {"".join(names[LABELS.index(x)] for x in key): val for key, val in mass_json(m).items()}
                ext = {}
                for key, val in marginal.items():  # Eq. (2.48)-(2.49): A x Theta_other (a cylinder)
                    cyl = {t for t in tokens if t[axis] in key}
                    ext[relation_str(tokens, cyl)] = val
                c.add("vacuous_extension", frame, {"m": marginal}, ext, {"factors": factors, "axis": axis})
    return c.cases


# -- learning (Chapter 5): counts -> mass functions ---------------------------------------------------


def _mp():
    import mpmath

    mpmath.mp.dps = 60
    return mpmath


def goodman_mp(counts: list[int], alpha: Fraction):
    """Goodman's simultaneous intervals (Eq. 5.27-5.29) in 60-digit arithmetic, with a the chi-square(1)
    quantile of order 1 - alpha/d = 2 erfinv(1 - alpha/d)^2 (Goodman 1965; ebf's quantile="goodman")."""
    mp = _mp()
    d, n = len(counts), sum(counts)
    a = 2 * mp.erfinv(1 - mp.mpf(alpha.numerator) / alpha.denominator / d) ** 2
    lo, up = [], []
    for k in counts:
        root = mp.sqrt(a * (a + 4 * mp.mpf(k) * (n - k) / n))
        lo.append(min(max((a + 2 * k - root) / (2 * (n + a)), mp.mpf(0)), mp.mpf(1)))
        up.append(min(max((a + 2 * k + root) / (2 * (n + a)), mp.mpf(0)), mp.mpf(1)))
    return lo, up


def consonant_json(frame: str, poss) -> dict:
    """The consonant mass function of a possibility distribution (Eq. 2.24-2.26), floats: m(A_j) = pi_j - pi_(j+1)."""
    mp = _mp()
    order = sorted(range(len(frame)), key=lambda i: (-poss[i], i))
    out, members = {}, ""
    for j, i in enumerate(order):
        members += frame[i]
        nxt = poss[order[j + 1]] if j + 1 < len(order) else mp.mpf(0)
        v = poss[i] - nxt
        if v > mp.mpf(10) ** -40:
            out["".join(x for x in frame if x in members)] = to_float17(Decimal(mp.nstr(v, 50)))
    if poss[order[0]] < 1:
        raise RuntimeError("generator bug: a possibility distribution of max < 1")
    return out


def mcd_possibility_mp(lo, up):
    """poss*(x_i) = max over P in Goodman's box of sum_k min(P_i, P_k) (Eq. 5.40), in closed form.

    For P_i = v the others must carry 1 - v inside their boxes; sum_k min(P_i, P_k) = 1 - E(v) with
    E(v) the mass the others are forced to hold above v, E(v) = max(sum_k (l_k - v)^+,
    1 - v - sum_k min(u_k, v)) (k != i). E decreases in v, so the optimum is v* = min(u_i, 1 - sum_k l_k)."""
    mp = _mp()
    d = len(lo)
    poss = []
    for i in range(d):
        others = [k for k in range(d) if k != i]
        v = min(up[i], 1 - sum((lo[k] for k in others), mp.mpf(0)))
        forced = max(sum((max(lo[k] - v, mp.mpf(0)) for k in others), mp.mpf(0)),
                     1 - v - sum((min(up[k], v) for k in others), mp.mpf(0)), mp.mpf(0))
        poss.append(min(1 - forced, mp.mpf(1)))
    return poss


def belmax_ordered_json(frame: str, lo, up) -> dict | None:
    """BelMax* on the ordered frame (Eq. 5.34-5.35) from P-(X_ik) = max(sum_i..k l, 1 - sum_outside u)."""
    mp = _mp()
    d = len(frame)

    def P(i, k):
        if i > k:
            return mp.mpf(0)
        inside = sum(lo[i:k + 1], mp.mpf(0))
        outside = sum(up[:i], mp.mpf(0)) + sum(up[k + 1:], mp.mpf(0))
        return min(max(inside, 1 - outside, mp.mpf(0)), mp.mpf(1))

    out = {}
    for i in range(d):
        for k in range(i, d):
            v = P(i, k) - P(i + 1, k) - P(i, k - 1) + P(i + 1, k - 1)
            if v < -mp.mpf(10) ** -40:
                return None  # not a belief function: leave the case out
            if v > mp.mpf(10) ** -40:
                out[frame[i:k + 1]] = to_float17(Decimal(mp.nstr(v, 50)))
    return out


def learning(rng: np.random.Generator) -> list[dict]:
    c = Cases("learning")
    samples = []
    for d in (2, 3, 4, 5):
        for _ in range(3):
            samples.append([int(x) for x in rng.integers(0, 25, size=d)])
    samples += [[0, 7, 3], [40, 1, 1, 1], [5, 5, 5], [1, 0]]
    from ebf.recognition import learning as L  # the fast implementations, only to cross-check the closed forms

    for counts in samples:
        if sum(counts) == 0:
            continue
        frame = LABELS[:len(counts)]
        inputs = {"counts": {x: k for x, k in zip(frame, counts)}}
        for s_ in (1, 2):
            c.add("idm", frame, inputs, mass_json(_idm_by_definition(frame, counts, s_)), {"s": s_})
        for alpha in (Fraction(1, 20), Fraction(1, 10)):
            lo, up = goodman_mp(counts, alpha)
            params = {"alpha": float(alpha)}
            mcd = consonant_json(frame, mcd_possibility_mp(lo, up))
            approx = consonant_json(frame, [min(sum((min(up[i], u) for u in up), 0 * up[0]), 1) for i in range(len(up))])
            for name, got, fast in (("mcd", mcd, L.mcd), ("mcd_approx", approx, L.mcd_approx)):
                _cross_check(name, got, fast(frame, counts, alpha=float(alpha)), frame)
                c.add(name, frame, inputs, got, params)
            bo = belmax_ordered_json(frame, lo, up)
            if bo is not None:
                _cross_check("belmax_ordered", bo, L.belmax_ordered(frame, counts, alpha=float(alpha)), frame)
                c.add("belmax_ordered", frame, inputs, bo, params)
    return c.cases


def _idm_by_definition(frame: str, counts: list[int], s: int) -> MassFunction:
    """Eq. (5.21)-(5.24): m({x_i}) = n_i / (n + s), m(Theta) = s / (n + s)."""
    n = sum(counts)
    masses = {1 << i: Fraction(k, n + s) for i, k in enumerate(counts) if k}
    full = (1 << len(frame)) - 1
    masses[full] = masses.get(full, Fraction(0)) + Fraction(s, n + s)
    return make_mass(frame, masses)


def _cross_check(name: str, got: dict, fast: MassFunction, frame: str) -> None:
    """The closed forms above against ebf's fast (LP / float) implementations: a generator bug guard."""
    theirs = {subset_str(frame, A): float(v) for A, v in fast.to_dict().items()}
    for k in set(got) | set(theirs):
        if abs(got.get(k, 0.0) - theirs.get(k, 0.0)) > 1e-9:
            raise RuntimeError(f"{name}: the 60-digit closed form and ebf disagree at {k!r}: {got} vs {theirs}")


TOPICS = {
    # topic: (seed, builder, description)
    "representations": (2014_01, representations,
        "Every representation of a mass function over all 2^n subsets, from its definition for one set at a time: "
        "m; implicability b(A) = sum over B subset of A of m(B), empty set included (Eq. 2.10); belief bel(A) = "
        "sum over non-empty B subset of A (Eq. 2.6-2.7); plausibility pl(A) = sum over B meeting A (Eq. 2.14-2.15); "
        "commonality q(A) = sum over B superset of A (Eq. 2.17); conjunctive weight w(A) = product over B superset of A "
        "of q(B)^((-1)^(|B|-|A|+1)) for A != Theta (Eq. 2.46; Theta is not listed; DogmaticError if m(Theta) = 0). "
        "Inputs include unnormalized (m(empty) > 0), dogmatic, Bayesian, consonant, simple, vacuous and categorical m."),
    "conversions": (2014_02, conversions,
        "Every conversion back to m: the input is one representation (b, bel, pl, q over all 2^n subsets; w over all "
        "subsets but Theta) of the expected mass function (inverse transforms Eq. 2.11, 2.12, 2.18, 2.45; for bel, "
        "m(empty) = 1 - bel(Theta); for pl, b(complement of A) = 1 - pl(A))."),
    "rules": (2014_03, rules,
        "Combination rules: conjunctive (Eq. 2.39), Dempster (Eq. 2.30-2.32; TotalConflictError under total conflict), "
        "disjunctive (Eq. 2.41), Yager (Eq. 2.43: conflict to Theta), Dubois-Prade (Eq. 2.44: conflicting pairs to "
        "the union; MassError for unnormalized inputs), the cautious rule (Eq. 2.45-2.47: minimum of conjunctive weights; "
        "DogmaticError if an input has m(Theta) = 0), the conflict K = m_conjunctive(empty) and Shafer's weight of "
        "conflict Con = -ln(1 - K) (Eq. 2.33; float, natural log; total conflict, Con = inf, is left out). Cases with "
        "three inputs only for the associative rules (and K, Con)."),
    "conditioning": (2014_04, conditioning,
        "Dempster's rule of conditioning m[A] = m (+) m_A with m_A(A) = 1 (Eq. 2.54-2.56), normalized, and the "
        "unnormalized m (conjunctive) m_A keeping the conflict on the empty set; TotalConflictError when normalized and "
        "pl(A) = 0."),
    "conditional": (2014_05, conditional,
        "Conditional belief functions from singleton conditionals m[w] on Theta, one per element w of a second frame "
        "Omega (labels u..z): m[A] is the disjunctive combination of m[w], w in A (Eq. 2.59-2.60; unnormalized m[w] "
        "allowed); bel[A](B) and pl[A](B) of that mass function, given for normalized m[w] only, where they equal "
        "Eq. 2.61-2.62; and the evidential prediction m'(B) = sum over A of m(A) m[A](B) with transition models "
        "m[x] on the same frame, one per element x (Eq. 3.6-3.7), for a normalized m."),
    "gbt": (2014_06, gbt,
        "Smets' generalized Bayesian theorem from singleton likelihoods l(x) = pl[x](y) in [0, 1]: m (Eq. 2.70), bel "
        "(2.71), pl (2.72), q (2.73), normalized by eta (2.74) or not; several conditionally independent observations "
        "multiply their likelihoods (2.76-2.77); gbt_posterior combines the GBT mass function with a prior by Dempster's "
        "rule (2.75; conjunctive rule when not normalized). TotalConflictError if the normalized result is undefined."),
    "decision": (2014_07, decision,
        "The pignistic transformation BetP(a) = sum over A containing a of m(A) / (|A| (1 - m(empty))) (Eq. 2.83; "
        "TotalConflictError if m(empty) = 1), and the pignistic expected value E(X) = sum of X(a) BetP(a) (Eq. 2.84)."),
    "product": (2014_10, product,
        "Product frames Theta_1 x Theta_2 (Sect. 2.3): params.factors gives the two factor frames (labels a.. and "
        "u..); an element (x, y) of the product is the two-character token \"xy\", the frame is the tokens in "
        "row-major order and a joint subset is the string of its tokens in that order (\"auav\" is {(a,u), (a,v)}). "
        "marginalize: the joint m projected on factor params.axis, m(A) = sum of m(B) over the B whose projection "
        "is A (Eq. 2.50-2.51); vacuous_extension: m on factor params.axis taken to the cylinders A x Theta_other "
        "(Eq. 2.48-2.49)."),
    "learning": (2014_09, learning,
        "Mass functions learned from counts n_i of the elements (Chapter 5): the imprecise Dirichlet model "
        "m({x_i}) = n_i / (n + s), m(Theta) = s / (n + s) (Eq. 5.21-5.24; exact); and, from Goodman's simultaneous "
        "confidence intervals [l_i, u_i] (Eq. 5.27-5.29, chi-square(1) quantile of order 1 - alpha/d), as floats "
        "(17 significant digits, evaluated in 60-digit arithmetic): the most committed consonant mass function "
        "dominating the pignistic confidence set, MCD (Eq. 5.40-5.41), its upper bound MCD* with "
        "poss(x_i) = min(1, sum_k min(u_i, u_k)) (Eq. 5.42), and BelMax* on the ordered frame a < b < ..., whose "
        "focal sets are intervals (Eq. 5.34-5.35, with P-(X) = max(sum over X of l, 1 - sum outside X of u))."),
    "uncertainty": (2014_08, uncertainty,
        "Uncertainty measures as floats (17 significant digits, the double nearest to the exact value): Shannon entropy "
        "(Eq. 2.85), generalized Hartley non-specificity GH (Eq. 2.87), aggregate uncertainty AU = max entropy over the "
        "probabilities compatible with bel (Eq. 2.88) and the pignistic entropy H(BetP) (Eq. 2.89), in base 2 unless "
        "params.base says \"e\"; the maximizing distribution of AU exactly. Measures of unnormalized m raise MassError."),
}


def build(topic: str) -> dict:
    seed, builder, description = TOPICS[topic]
    cases = sorted(builder(np.random.default_rng(seed)), key=lambda case: case["id"])
    return {"format": FORMAT, "topic": topic, "description": description, "generator": GENERATOR, "seed": seed,
            "cases": cases}


def render(doc: dict) -> str:
    return dumps(doc) + "\n"


def generate() -> dict[str, str]:
    """{file name: file text} for every topic."""
    return {f"{topic}.json": render(build(topic)) for topic in TOPICS}


def check(directory: Path = VECTORS) -> list[str]:
    """Problems found comparing freshly generated vectors with the files in ``directory`` (empty: none)."""
    problems = []
    for name, text in generate().items():
        path = directory / name
        if not path.exists():
            problems.append(f"{path} is missing")
        elif path.read_text(encoding="utf-8") != text:
            problems.append(f"{path} differs from what {GENERATOR} generates")
    expected = {f"{t}.json" for t in TOPICS}
    for path in sorted(directory.glob("*.json")):
        if path.name not in expected:
            problems.append(f"{path} is not generated by {GENERATOR}")
    return problems


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true", help="regenerate in memory and exit 1 if the committed files differ")
    parser.add_argument("--out", type=Path, default=VECTORS, help="directory of the vector files (default tests/vectors)")
    args = parser.parse_args(argv)
    if args.check:
        problems = check(args.out)
        for p in problems:
            print(p, file=sys.stderr)
        if problems:
            print(f"run `python {GENERATOR}` to regenerate", file=sys.stderr)
            return 1
        print(f"{len(TOPICS)} vector files in {args.out} are up to date")
        return 0
    args.out.mkdir(parents=True, exist_ok=True)
    total = 0
    for name, text in generate().items():
        (args.out / name).write_text(text, encoding="utf-8")
        n_cases = text.count('"id": ')
        total += n_cases
        print(f"{args.out / name}: {n_cases} cases, {len(text.encode()) / 1024:.0f} KiB")
    print(f"{total} cases")
    return 0


if __name__ == "__main__":
    sys.exit(main())
