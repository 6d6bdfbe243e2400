"""Check a belief-function implementation against ebf's published test vectors.

    python examples/check_against_vectors.py [VECTOR_DIR]      # default: tests/vectors

This file shows the adapter pattern for the authors of *other* libraries; it does not import
ebf. The "library under test" here is a tiny reference written directly from the thesis'
equations, with a mass function as a dict {frozenset of labels: Fraction}. To check your own
library, replace the functions in section 2 by calls into it and keep sections 1 and 3:

1. read a case: frame, subsets ("" is ∅, "ab" is {a, b}) and values ("3/7") from the JSON;
2. compute the operation with the implementation under test;
3. compare with ``expected`` — exactly for rational results when the library is exact, within
   1e-12 for floats (1e-10 for the learned mass functions, whose reference values went through
   a normal quantile) — and count passes and failures per topic. Cases whose operation the
   adapter does not implement are skipped (here: none, every operation of the vectors is
   implemented); an expected ``{"error": Name}`` must raise the library's counterpart of that
   error (the ``ERRORS`` table).

Vector files are read defensively, because a checker like this one runs on files downloaded
from elsewhere: every value must be an exact rational ``p/q`` of at most 400 digits a side
(``Fraction("1e-10000000")`` alone would spend a minute building a ten-million-digit integer),
and anything else stops the run with a :class:`VectorFormatError` naming the bad entry.

The tests/vectors/README.md describes the format; the conformance table of other libraries
(CONFORMANCE.md, made by ``python -m conformance.run``) uses the same pattern.
"""

from __future__ import annotations

import json
import math
import re
import sys
from collections import Counter
from fractions import Fraction
from itertools import combinations
from pathlib import Path
from statistics import NormalDist

VECTORS = Path(__file__).resolve().parent.parent / "tests" / "vectors"
TOL = 1e-12
LOOSE = {"mcd": 1e-10, "mcd_approx": 1e-10, "belmax_ordered": 1e-10}  # via a double-precision normal quantile

# -- 1. reading the format --------------------------------------------------------------------------

_RATIONAL = re.compile(r"-?(0|[1-9][0-9]{0,399})(/[1-9][0-9]{0,399})?")


class VectorFormatError(ValueError):
    """An entry of a vector file is not in the documented format."""


def rational(text) -> Fraction:
    """A value "p/q" (or "p"), checked before it is converted: at most 400 digits a side, no
    decimals, exponents, spaces or signs other than a leading "-"."""
    if not isinstance(text, str) or len(text) > 802 or not _RATIONAL.fullmatch(text):
        raise VectorFormatError(f"not an exact rational 'p/q' (at most 400 digits a side): {text!r:.60}")
    num, _, den = text.partition("/")
    return Fraction(int(num), int(den) if den else 1)


def subset(text: str) -> frozenset:
    if not isinstance(text, str) or len(text) > 64:
        raise VectorFormatError(f"not a subset string: {text!r:.60}")
    return frozenset(text)


def mass_function(obj: dict) -> dict:
    return {subset(s): rational(v) for s, v in obj.items()}


def all_subsets(frame: str) -> list[frozenset]:
    return [frozenset(x for i, x in enumerate(frame) if A >> i & 1) for A in range(1 << len(frame))]


def key(frame: str, A: frozenset) -> str:
    """A subset back in the vectors' spelling: its labels in frame order."""
    return "".join(x for x in frame if x in A)


# -- 2. the implementation under test (replace these by calls into your library) --------------------------


class TotalConflict(Exception):
    """Raised where a normalized result does not exist (Dempster's rule, conditioning, BetP, GBT)."""


class Dogmatic(Exception):
    """Raised for conjunctive weights (and the cautious rule) of a mass function with m(Θ) = 0."""


class NotNormalized(Exception):
    """Raised by a measure or rule defined for normalized mass functions only, given m(∅) > 0."""


ZERO = Fraction(0)


def subsets_of(A) -> list[frozenset]:
    A = sorted(A)
    return [frozenset(c) for r in range(len(A) + 1) for c in combinations(A, r)]


def b(m, A):          # Eq. (2.10)
    return sum((v for B, v in m.items() if B <= A), ZERO)


def bel(m, A):        # Eq. (2.6)
    return sum((v for B, v in m.items() if B and B <= A), ZERO)


def pl(m, A):         # Eq. (2.14)
    return sum((v for B, v in m.items() if B & A), ZERO)


def q(m, A):          # Eq. (2.17)
    return sum((v for B, v in m.items() if B >= A), ZERO)


def commonalities(m, theta) -> dict:
    """q over every subset at once, by the superset-sum transform (one pass per element)."""
    table = {A: m.get(A, ZERO) for A in subsets_of(theta)}
    for x in theta:
        for A in table:
            if x not in A:
                table[A] += table[A | {x}]
    return table


def w(m, theta):      # Eq. (2.46), in logs of q: ln w(A) = -Σ_{B⊇A} (-1)^{|B|-|A|} ln q(B), exactly
    """Conjunctive weights w(A), A ≠ Θ: the superset Möbius transform of ln q, kept exact by storing
    each ln q(B) as the rational q(B) itself and combining with products and quotients."""
    if m.get(frozenset(theta), ZERO) == 0:
        raise Dogmatic("w is undefined for a dogmatic mass function (m(Θ) = 0)")
    table = commonalities(m, theta)   # multiplicative Möbius: invert the superset "product" transform
    for x in theta:
        for A in table:
            if x not in A:
                table[A] = table[A] / table[A | {x}]
    return {A: 1 / v for A, v in table.items() if A != frozenset(theta)}


def mass_from_q(qf, theta):   # Eq. (2.18): m(A) = Σ_{B⊇A} (-1)^{|B−A|} q(B), by the inverse transform
    table = dict(qf)
    for x in theta:
        for A in table:
            if x not in A:
                table[A] -= table[A | {x}]
    return {A: v for A, v in table.items() if v != 0}


def mass_from_b(bf, theta):   # Eq. (2.11): m(A) = Σ_{B⊆A} (-1)^{|A−B|} b(B)
    table = dict(bf)
    for x in theta:
        for A in sorted(table, key=len, reverse=True):
            if x in A:
                table[A] -= table[A - {x}]
    return {A: v for A, v in table.items() if v != 0}


def q_from_w(wf, theta):      # m = ⊙_{B≠Θ} B^{w(B)}: q(A) = Π_{B≠Θ, A⊄B} w(B)
    out = {}
    for A in subsets_of(theta):
        v = Fraction(1)
        for B, x in wf.items():
            if not A <= B:
                v *= x
        out[A] = v
    return out


def combine_pairs(m1, m2, target):
    """Σ m1(B) m2(C) collected on target(B, C): the shape of the rules below."""
    out: dict = {}
    for B, x in m1.items():
        for C, y in m2.items():
            A = target(B, C)
            out[A] = out.get(A, ZERO) + x * y
    return {A: v for A, v in out.items() if v != 0}


def fold(rule, ms):
    acc = ms[0]
    for m in ms[1:]:
        acc = rule(acc, m)
    return acc


def conjunctive(m1, m2):  # Eq. (2.39)
    return combine_pairs(m1, m2, lambda B, C: B & C)


def normalize(m):         # Eq. (2.4)
    k = m.get(frozenset(), ZERO)
    if k == 1:
        raise TotalConflict("all mass on the empty set")
    return {A: v / (1 - k) for A, v in m.items() if A}


def dempster(m1, m2):     # Eq. (2.30)-(2.32)
    return normalize(conjunctive(m1, m2))


def disjunctive(m1, m2):  # Eq. (2.41)
    return combine_pairs(m1, m2, lambda B, C: B | C)


def yager(m1, m2, theta):  # Eq. (2.43): the conflict goes to Θ
    return combine_pairs(m1, m2, lambda B, C: (B & C) or theta)


def dubois_prade(m1, m2):  # Eq. (2.44): a conflicting pair goes to the union
    if m1.get(frozenset()) or m2.get(frozenset()):
        raise NotNormalized("Dubois-Prade's rule is defined for normalized inputs")
    return combine_pairs(m1, m2, lambda B, C: (B & C) or (B | C))


def cautious(ms, theta):   # Eq. (2.45)-(2.47): the minimum of the conjunctive weights
    ws = [w(m, theta) for m in ms]
    w_min = {A: min(wi[A] for wi in ws) for A in ws[0]}
    return mass_from_q(q_from_w(w_min, theta), theta)


def condition(m, A, normalized):  # Eq. (2.54)-(2.56): every focal set cut down to B ∩ A
    out: dict = {}
    for B, v in m.items():
        out[B & A] = out.get(B & A, ZERO) + v
    return normalize(out) if normalized else out


def set_conditional(models, given):  # Eq. (2.60): the disjunctive combination of m[w], w ∈ given
    return fold(disjunctive, [models[x] for x in given])


def predict(m, models):   # Eq. (3.6)-(3.7): Σ_A m(A) m[A]
    out: dict = {}
    for A, v in m.items():
        for B, x in set_conditional(models, sorted(A)).items():
            out[B] = out.get(B, ZERO) + v * x
    return out


def gbt(lik, theta, normalized):  # Eq. (2.70), (2.74): m(X) = η Π_{x∈X} l(x) Π_{x∉X} (1 − l(x))
    out = {}
    for X in subsets_of(theta):
        v = Fraction(1)
        for x in theta:
            v *= lik[x] if x in X else 1 - lik[x]
        if v:
            out[X] = v
    return normalize(out) if normalized else out


def pignistic(m, frame):  # Eq. (2.83)
    k = m.get(frozenset(), ZERO)
    if k == 1:
        raise TotalConflict("BetP is undefined when m(∅) = 1")
    return {x: sum((v / len(A) for A, v in m.items() if x in A), ZERO) / (1 - k) for x in frame}


def log(x, base):
    return math.log(x) if base == "e" else math.log(x, base)


def shannon_entropy(p, base):  # Eq. (2.85)
    return -sum(float(v) * log(float(v), base) for v in p.values() if v > 0) + 0.0


def require_normalized(m):
    if m.get(frozenset()):
        raise NotNormalized("the measure is defined for normalized mass functions (m(∅) = 0)")


def generalized_hartley(m, base):  # Eq. (2.87)
    require_normalized(m)
    return sum(float(v) * log(len(A), base) for A, v in m.items()) + 0.0


def au_distribution(m, frame):  # Eq. (2.88): Meyerowitz et al.'s algorithm, exact
    """Repeatedly take the set A of the remaining elements maximizing bel'(A)/|A| (the largest
    on ties), with bel' the belief given what is already assigned; spread bel'(A) evenly on A."""
    require_normalized(m)
    rest, done, p = frozenset(frame), frozenset(), {}
    while rest:
        best, best_ratio = None, None
        for A in subsets_of(rest):
            if not A:
                continue
            ratio = (bel(m, A | done) - bel(m, done)) / len(A)
            if best is None or ratio > best_ratio or (ratio == best_ratio and len(A) > len(best)):
                best, best_ratio = A, ratio
        for x in best:
            p[x] = best_ratio
        done, rest = done | best, rest - best
    return {x: p[x] for x in frame}


def goodman(counts, alpha):  # Eq. (5.27)-(5.29): χ²₁ quantile of order 1 − α/d
    d, n = len(counts), sum(counts)
    a = NormalDist().inv_cdf(1 - alpha / (2 * d)) ** 2
    lo, up = [], []
    for k in counts:
        root = math.sqrt(a * (a + 4 * k * (n - k) / n))
        lo.append(min(max((a + 2 * k - root) / (2 * (n + a)), 0.0), 1.0))
        up.append(min(max((a + 2 * k + root) / (2 * (n + a)), 0.0), 1.0))
    return lo, up


def consonant(frame, poss):  # Eq. (2.24)-(2.26): m(A_j) = π_j − π_{j+1} on the level sets
    order = sorted(range(len(frame)), key=lambda i: (-poss[i], i))
    out, members = {}, set()
    for j, i in enumerate(order):
        members.add(frame[i])
        v = poss[i] - (poss[order[j + 1]] if j + 1 < len(order) else 0.0)
        if v > 0:
            out[frozenset(members)] = v
    return out


def mcd_possibility(lo, up):  # Eq. (5.40), closed form (tests/vectors/README.md)
    poss = []
    for i in range(len(lo)):
        others = [k for k in range(len(lo)) if k != i]
        v = min(up[i], 1 - sum(lo[k] for k in others))
        forced = max(sum(max(lo[k] - v, 0.0) for k in others), 1 - v - sum(min(up[k], v) for k in others), 0.0)
        poss.append(min(1 - forced, 1.0))
    return poss


def belmax_ordered(frame, lo, up):  # Eq. (5.34)-(5.35)
    d = len(frame)

    def P(i, k):
        if i > k:
            return 0.0
        return min(max(sum(lo[i:k + 1]), 1 - sum(up[:i]) - sum(up[k + 1:]), 0.0), 1.0)

    return {frozenset(frame[i:k + 1]): P(i, k) - P(i + 1, k) - P(i, k - 1) + P(i + 1, k - 1)
            for i in range(d) for k in range(i, d)}


# -- 3. adapters: operation name -> function(case) returning the result in the JSON's shape ------------------


def _m(case, name="m"):
    return mass_function(case["inputs"][name])


def _ms(case):
    return [_m(case, k) for k in sorted(case["inputs"]) if k[0] == "m" and k[1:].isdigit()]


def _as_mass_json(frame, m):
    return {key(frame, A): v for A, v in m.items() if v != 0}


def _representation(fn):
    return lambda c: {key(c["frame"], A): fn(_m(c), A) for A in all_subsets(c["frame"])}


def _rule(fn):
    return lambda c: _as_mass_json(c["frame"], fold(fn, _ms(c)))


def _set_function(c, rep):
    return {subset(k): rational(v) for k, v in c["inputs"][rep].items()}


def _from_bel(c):
    f = _set_function(c, "bel")
    empty = 1 - f[frozenset(c["frame"])]  # m(∅) = 1 − bel(Θ); b = bel + m(∅)
    return mass_from_b({A: v + empty for A, v in f.items()}, c["frame"])


def _from_pl(c):
    f, theta = _set_function(c, "pl"), frozenset(c["frame"])
    return mass_from_b({A: 1 - f[theta - A] for A in f}, c["frame"])  # b(A) = 1 − pl(Ā)


def _models(c):
    return {x: mass_function(obj) for x, obj in c["inputs"]["models"].items()}


def _lik(c):
    liks = [{x: rational(v) for x, v in lik.items()} for lik in c["inputs"]["likelihoods"]]
    return {x: math.prod((lik[x] for lik in liks), start=Fraction(1)) for x in c["frame"]}  # Eq. (2.76)-(2.77)


def _gbt_form(fn):
    def run(c):
        m = gbt(_lik(c), c["frame"], c["params"]["normalize"])
        return {key(c["frame"], A): fn(m, A) for A in all_subsets(c["frame"])}
    return run


def _gbt_posterior(c):
    prior, m = _m(c, "prior"), gbt(_lik(c), c["frame"], False)
    return _as_mass_json(c["frame"], dempster(prior, m) if c["params"]["normalize"] else conjunctive(prior, m))


def _pairs(text):
    """A joint subset of the product topic ("auav": tokens "xy" of the two factors) as a set of pairs."""
    return frozenset((text[i], text[i + 1]) for i in range(0, len(text), 2))


def _marginalize(c):  # Eq. (2.50)-(2.51): project every focal set on factor `axis`
    axis, factor = c["params"]["axis"], c["params"]["factors"][c["params"]["axis"]]
    out: dict = {}
    for k, v in c["inputs"]["m"].items():
        A = frozenset(pair[axis] for pair in _pairs(k))
        out[A] = out.get(A, ZERO) + rational(v)
    return _as_mass_json(factor, out)


def _vacuous_extension(c):  # Eq. (2.48)-(2.49): A x Θ_other
    axis, (f1, f2) = c["params"]["axis"], c["params"]["factors"]
    tokens = [x + y for x in f1 for y in f2]
    return {"".join(t for t in tokens if t[axis] in A): v for A, v in _m(c).items()}


def _counts(c):
    return [c["inputs"]["counts"][x] for x in c["frame"]]


def _idm(c):
    n, s = _counts(c), Fraction(c["params"]["s"])
    out = {frozenset(x): Fraction(k) / (sum(n) + s) for x, k in zip(c["frame"], n) if k}
    theta = frozenset(c["frame"])
    out[theta] = out.get(theta, ZERO) + s / (sum(n) + s)
    return _as_mass_json(c["frame"], out)


def _learned(kind):
    def run(c):
        lo, up = goodman(_counts(c), c["params"]["alpha"])
        if kind == "mcd":
            m = consonant(c["frame"], mcd_possibility(lo, up))
        elif kind == "mcd_approx":
            m = consonant(c["frame"], [min(1.0, sum(min(u, v) for v in up)) for u in up])
        else:
            m = belmax_ordered(c["frame"], lo, up)
        return _as_mass_json(c["frame"], m)
    return run


def _base(c):
    return c["params"]["base"]


ADAPTERS = {
    "m": _representation(lambda m, A: m.get(A, ZERO)),
    "b": _representation(b),
    "bel": _representation(bel),
    "pl": _representation(pl),
    "q": _representation(q),
    "w": lambda c: {key(c["frame"], A): v for A, v in w(_m(c), c["frame"]).items()},
    "from_b": lambda c: _as_mass_json(c["frame"], mass_from_b(_set_function(c, "b"), c["frame"])),
    "from_bel": lambda c: _as_mass_json(c["frame"], _from_bel(c)),
    "from_pl": lambda c: _as_mass_json(c["frame"], _from_pl(c)),
    "from_q": lambda c: _as_mass_json(c["frame"], mass_from_q(_set_function(c, "q"), c["frame"])),
    "from_w": lambda c: _as_mass_json(c["frame"], mass_from_q(q_from_w(_set_function(c, "w"), c["frame"]), c["frame"])),
    "conjunctive": _rule(conjunctive),
    "dempster": _rule(dempster),
    "disjunctive": _rule(disjunctive),
    "yager": lambda c: _as_mass_json(c["frame"], yager(_m(c, "m1"), _m(c, "m2"), frozenset(c["frame"]))),
    "dubois_prade": lambda c: _as_mass_json(c["frame"], dubois_prade(_m(c, "m1"), _m(c, "m2"))),
    "cautious": lambda c: _as_mass_json(c["frame"], cautious(_ms(c), c["frame"])),
    "conflict_mass": lambda c: fold(conjunctive, _ms(c)).get(frozenset(), ZERO),
    "weight_of_conflict": lambda c: -math.log(1 - fold(conjunctive, _ms(c)).get(frozenset(), ZERO)) + 0.0,
    "condition": lambda c: _as_mass_json(c["frame"], condition(_m(c), subset(c["params"]["given"]), c["params"]["normalize"])),
    "set_conditional": lambda c: _as_mass_json(c["frame"], set_conditional(_models(c), c["params"]["given"])),
    "set_conditional_bel": lambda c: bel(set_conditional(_models(c), c["params"]["given"]), subset(c["params"]["subset"])),
    "set_conditional_pl": lambda c: pl(set_conditional(_models(c), c["params"]["given"]), subset(c["params"]["subset"])),
    "predict": lambda c: _as_mass_json(c["frame"], predict(_m(c), _models(c))),
    "gbt_m": lambda c: _as_mass_json(c["frame"], gbt(_lik(c), c["frame"], c["params"]["normalize"])),
    "gbt_bel": _gbt_form(bel),
    "gbt_pl": _gbt_form(pl),
    "gbt_q": _gbt_form(q),
    "gbt_posterior": _gbt_posterior,
    "pignistic": lambda c: pignistic(_m(c), c["frame"]),
    "expected_value": lambda c: sum(rational(c["inputs"]["values"][x]) * p for x, p in pignistic(_m(c), c["frame"]).items()),
    "shannon_entropy": lambda c: shannon_entropy(mass_function(c["inputs"]["p"]), _base(c)),
    "generalized_hartley": lambda c: generalized_hartley(_m(c), _base(c)),
    "aggregate_uncertainty": lambda c: shannon_entropy(au_distribution(_m(c), c["frame"]), _base(c)),
    "aggregate_uncertainty_distribution": lambda c: au_distribution(_m(c), c["frame"]),
    "pignistic_entropy": lambda c: shannon_entropy(pignistic(_m(c), c["frame"]), _base(c)),
    "marginalize": _marginalize,
    "vacuous_extension": _vacuous_extension,
    "idm": _idm,
    "mcd": _learned("mcd"),
    "mcd_approx": _learned("mcd_approx"),
    "belmax_ordered": _learned("belmax_ordered"),
}
# the vectors' error names -> the library's exceptions
ERRORS = {"TotalConflictError": TotalConflict, "DogmaticError": Dogmatic, "MassError": NotNormalized}


def same(got, expected, tol: float = TOL) -> bool:
    """Float vectors within ``tol`` (relative above 1); rational vectors exactly when the result is
    exact (Fraction or int), within ``tol`` when the implementation returns a float."""
    if isinstance(expected, float):
        return abs(float(got) - expected) <= tol * max(1.0, abs(expected))
    if isinstance(got, float):
        return abs(got - float(rational(expected))) <= tol * max(1.0, abs(float(rational(expected))))
    return Fraction(got) == rational(expected)


def check_case(case) -> bool:
    """True if the implementation under test reproduces ``case``."""
    adapter = ADAPTERS[case["operation"]]
    expected = case["expected"]
    tol = LOOSE.get(case["operation"], TOL)
    if isinstance(expected, dict) and set(expected) == {"error"}:
        try:
            adapter(case)
        except ERRORS[expected["error"]]:
            return True
        return False
    got = adapter(case)
    if isinstance(expected, dict):
        keys = set(expected) | set(got)
        return all(same(got.get(k, 0), expected.get(k, "0"), tol) for k in keys)
    return same(got, expected, tol)


def run_vectors(directory: Path = VECTORS) -> dict[str, Counter]:
    """{topic: Counter(passed=..., failed=..., skipped=...)}; failures also list their ids under "failed_ids"."""
    results: dict[str, Counter] = {}
    for path in sorted(directory.glob("*.json")):
        doc = json.loads(path.read_text(encoding="utf-8"))
        counts: Counter = Counter()
        for case in doc["cases"]:
            implemented = case["operation"] in ADAPTERS and (
                not isinstance(case["expected"], dict) or case["expected"].get("error", "TotalConflictError") in ERRORS)
            if not implemented:
                counts["skipped"] += 1
            elif check_case(case):
                counts["passed"] += 1
                counts["passed:" + case["operation"]] += 1
            else:
                counts["failed"] += 1
                counts["failed:" + case["id"]] += 1
        results[doc["topic"]] = counts
    return results


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    directory = Path(argv[0]) if argv else VECTORS
    try:
        results = run_vectors(directory)
    except VectorFormatError as exc:
        print(f"refusing {directory}: {exc}", file=sys.stderr)
        return 2
    if not results:
        print(f"no vector files in {directory}")
        return 2
    for topic, counts in results.items():
        print(f"{topic:16s} {counts['passed']:4d} passed / {counts['failed']:d} failed"
              f"   ({counts['skipped']} skipped: not implemented here)")
        for name in sorted(k for k in counts if k.startswith("failed:")):
            print(f"    FAILED {name[7:]}")
    failed = sum(c["failed"] for c in results.values())
    print(f"total: {sum(c['passed'] for c in results.values())} passed / {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
