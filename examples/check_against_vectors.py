"""Check a belief-function implementation against ebf's published test vectors.

    python examples/check_against_vectors.py [VECTOR_DIR]      # default: tests/vectors

This file shows the adapter pattern for the authors of *other* libraries; it does not import
ebf. The "library under test" here is a tiny reference written directly from the thesis'
equations, with a mass function as a dict {frozenset of labels: Fraction}. To check your own
library, replace the functions in section 2 by calls into it and keep sections 1 and 3:

1. read a case: frame, subsets ("" is ∅, "ab" is {a, b}) and values ("3/7") from the JSON;
2. compute the operation with the implementation under test;
3. compare with ``expected`` — exactly for rational results when the library is exact, within
   1e-12 for floats — and count passes and failures per topic. Cases whose operation the
   adapter does not implement are skipped; an expected ``{"error": Name}`` must raise the
   library's counterpart of that error (the ``ERRORS`` table).

The tests/vectors/README.md describes the format.
"""

from __future__ import annotations

import json
import math
import sys
from collections import Counter
from fractions import Fraction
from pathlib import Path

VECTORS = Path(__file__).resolve().parent.parent / "tests" / "vectors"
TOL = 1e-12

# -- 1. reading the format --------------------------------------------------------------------------


def subset(text: str) -> frozenset:
    return frozenset(text)


def mass_function(obj: dict) -> dict:
    return {subset(s): Fraction(v) for s, v in obj.items()}


def all_subsets(frame: str) -> list[frozenset]:
    return [frozenset(x for i, x in enumerate(frame) if A >> i & 1) for A in range(1 << len(frame))]


def key(frame: str, A: frozenset) -> str:
    """A subset back in the vectors' spelling: its labels in frame order."""
    return "".join(x for x in frame if x in A)


# -- 2. the implementation under test (replace these by calls into your library) --------------------------


class TotalConflict(Exception):
    """Raised where a normalized result does not exist (Dempster's rule, conditioning, BetP)."""


def b(m, A):          # Eq. (2.10)
    return sum((v for B, v in m.items() if B <= A), Fraction(0))


def bel(m, A):        # Eq. (2.6)
    return sum((v for B, v in m.items() if B and B <= A), Fraction(0))


def pl(m, A):         # Eq. (2.14)
    return sum((v for B, v in m.items() if B & A), Fraction(0))


def q(m, A):          # Eq. (2.17)
    return sum((v for B, v in m.items() if B >= A), Fraction(0))


def combine_pairs(m1, m2, target):
    """Σ m1(B) m2(C) collected on target(B, C): the shape of every rule below."""
    out: dict = {}
    for B, x in m1.items():
        for C, y in m2.items():
            A = target(B, C)
            out[A] = out.get(A, Fraction(0)) + x * y
    return {A: v for A, v in out.items() if v != 0}


def conjunctive(m1, m2):  # Eq. (2.39)
    return combine_pairs(m1, m2, lambda B, C: B & C)


def normalize(m):         # Eq. (2.4)
    k = m.get(frozenset(), Fraction(0))
    if k == 1:
        raise TotalConflict("all mass on the empty set")
    return {A: v / (1 - k) for A, v in m.items() if A}


def dempster(m1, m2):     # Eq. (2.30)-(2.32)
    return normalize(conjunctive(m1, m2))


def disjunctive(m1, m2):  # Eq. (2.41)
    return combine_pairs(m1, m2, lambda B, C: B | C)


def yager(m1, m2, theta):  # Eq. (2.43): the conflict goes to Θ
    return combine_pairs(m1, m2, lambda B, C: (B & C) or theta)


def condition(m, A, normalized):  # Eq. (2.54)-(2.56): every focal set cut down to B ∩ A
    out: dict = {}
    for B, v in m.items():
        out[B & A] = out.get(B & A, Fraction(0)) + v
    return normalize(out) if normalized else out


def pignistic(m, frame):  # Eq. (2.83)
    k = m.get(frozenset(), Fraction(0))
    if k == 1:
        raise TotalConflict("BetP is undefined when m(∅) = 1")
    return {x: sum((v / len(A) for A, v in m.items() if x in A), Fraction(0)) / (1 - k) for x in frame}


def shannon_entropy(p, base):  # Eq. (2.85)
    log = math.log if base == "e" else (lambda x: math.log(x, base))
    return -sum(float(v) * log(float(v)) for v in p.values() if v > 0) + 0.0


# -- 3. adapters: operation name -> function(case) returning the result in the JSON's shape ------------------


def _m(case, name="m"):
    return mass_function(case["inputs"][name])


def _as_mass_json(frame, m):
    return {key(frame, A): v for A, v in m.items() if v != 0}


def _representation(fn):
    return lambda c: {key(c["frame"], A): fn(_m(c), A) for A in all_subsets(c["frame"])}


def _rule(fn):
    return lambda c: _as_mass_json(c["frame"], fn(_m(c, "m1"), _m(c, "m2")))


ADAPTERS = {
    "m": _representation(lambda m, A: m.get(A, Fraction(0))),
    "b": _representation(b),
    "bel": _representation(bel),
    "pl": _representation(pl),
    "q": _representation(q),
    "conjunctive": _rule(conjunctive),
    "dempster": _rule(dempster),
    "disjunctive": _rule(disjunctive),
    "yager": lambda c: _as_mass_json(c["frame"], yager(_m(c, "m1"), _m(c, "m2"), frozenset(c["frame"]))),
    "conflict_mass": lambda c: conjunctive(_m(c, "m1"), _m(c, "m2")).get(frozenset(), Fraction(0)),
    "condition": lambda c: _as_mass_json(c["frame"], condition(_m(c), subset(c["params"]["given"]), c["params"]["normalize"])),
    "pignistic": lambda c: pignistic(_m(c), c["frame"]),
    "expected_value": lambda c: sum(Fraction(c["inputs"]["values"][x]) * p for x, p in pignistic(_m(c), c["frame"]).items()),
    "shannon_entropy": lambda c: shannon_entropy(mass_function(c["inputs"]["p"]), c["params"]["base"]),
}
ERRORS = {"TotalConflictError": TotalConflict}  # the vectors' error names -> the library's exceptions


def _rule_arity_ok(case) -> bool:
    return case["operation"] not in ("conjunctive", "dempster", "disjunctive", "conflict_mass") or len(case["inputs"]) == 2


def same(got, expected) -> bool:
    if isinstance(expected, float):
        return abs(float(got) - expected) <= TOL * max(1.0, abs(expected))
    return Fraction(got) == Fraction(expected)


def check_case(case) -> bool:
    """True if the implementation under test reproduces ``case``."""
    adapter = ADAPTERS[case["operation"]]
    expected = case["expected"]
    if isinstance(expected, dict) and set(expected) == {"error"}:
        try:
            adapter(case)
        except ERRORS[expected["error"]]:
            return True
        return False
    got = adapter(case)
    if isinstance(expected, dict):
        keys = set(expected) | set(got)
        return all(same(got.get(k, 0), expected.get(k, "0")) for k in keys)
    return same(got, expected)


def run_vectors(directory: Path = VECTORS) -> dict[str, Counter]:
    """{topic: Counter(passed=..., failed=..., skipped=...)}; failures also list their ids under "failed_ids"."""
    results: dict[str, Counter] = {}
    for path in sorted(directory.glob("*.json")):
        doc = json.loads(path.read_text(encoding="utf-8"))
        counts: Counter = Counter()
        for case in doc["cases"]:
            implemented = case["operation"] in ADAPTERS and _rule_arity_ok(case) and (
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
    results = run_vectors(directory)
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
