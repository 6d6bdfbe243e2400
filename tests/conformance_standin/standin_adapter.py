"""A stand-in "library under test" for the conformance harness: a tiny, correct implementation.

Exact (Fraction) arithmetic straight from the definitions, for a handful of operations; it
provides ``condition`` for the normalized form only (the unnormalized cases are declared
outside its domain), and nothing else. tests/test_conformance.py runs the harness on it and
on ``buggy_adapter.py`` (the same code with injected bugs).
"""

from __future__ import annotations

from fractions import Fraction

import common as c

LIBRARY = "standin"
VERSION = "1.0"
EXACT = True


class TotalConflict(Exception):
    pass


def bel(m, A):
    return sum((v for B, v in m.items() if B and B <= A), Fraction(0))


def pl(m, A):
    return sum((v for B, v in m.items() if B & A), Fraction(0))


def q(m, A):
    return sum((v for B, v in m.items() if B >= A), Fraction(0))


def conjunctive(m1, m2):
    out = {}
    for B, x in m1.items():
        for C, y in m2.items():
            out[B & C] = out.get(B & C, Fraction(0)) + x * y
    return out


def normalize(m):
    k = m.get(frozenset(), Fraction(0))
    if k == 1:
        raise TotalConflict("total conflict")
    return {A: v / (1 - k) for A, v in m.items() if A and v}


def dempster(m1, m2):
    return normalize(conjunctive(m1, m2))


def pignistic(m, frame):
    k = m.get(frozenset(), Fraction(0))
    if k == 1:
        raise TotalConflict("m(∅) = 1")
    return {x: sum((v / len(A) for A, v in m.items() if x in A), Fraction(0)) / (1 - k) for x in frame}


def _rep(fn):
    return lambda case: c.representation(case, lambda A: fn(c.mass(case), A))


def _rule(fn):
    return lambda case: c.as_json_mass(case["frame"], c.fold(fn, c.mass_inputs(case)))


def _condition(case):
    p = case["params"]
    if not p["normalize"]:
        raise c.NotApplicable("normalized conditioning only")
    A = c.subset(p["given"])
    return c.as_json_mass(case["frame"], dempster(c.mass(case), {A: Fraction(1)}))


OPERATIONS = {
    "bel": _rep(bel),
    "pl": _rep(pl),
    "q": _rep(q),
    "conjunctive": _rule(conjunctive),
    "dempster": _rule(dempster),
    "condition": _condition,
    "pignistic": lambda case: pignistic(c.mass(case), case["frame"]),
}
