"""The stand-in library of standin_adapter.py with injected bugs (tests/test_conformance.py).

* ``pl`` computes 1 - bel(complement), which is off by m(∅) for unnormalized inputs (pybelief's
  plausibility_function): every representations/pl case with m(∅) > 0 must fail, at ∅ first;
* ``dempster`` divides by 1 - K without checking K = 1 and returns {} (zeros) under total
  conflict: exactly the cases expecting TotalConflictError must fail;
* ``q`` raises KeyError on frames of one element: those cases must be errors of type KeyError;
* ``pignistic`` hangs on one case and ``conjunctive`` kills its process on one case: the
  watchdog must report a Timeout and a Crash for exactly those ids and go on with the rest;
* the float variant ``bel@float`` returns floats from an exact library: every case must fail.
"""

from __future__ import annotations

from fractions import Fraction

import common as c

LIBRARY = "standin-buggy"
VERSION = "1.0"
EXACT = True


class TotalConflict(Exception):
    pass


def bel(m, A):
    return sum((v for B, v in m.items() if B and B <= A), Fraction(0))


def pl(m, A, frame=None):
    full = frozenset().union(*m) | A if frame is None else frozenset(frame)
    return 1 - bel(m, full - A)  # BUG: 1 - bel(complement) = pl(A) + m(∅)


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
        return {}  # BUG: an empty result instead of an error under total conflict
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


HANG_ID = "decision/pignistic/003"
CRASH_ID = "rules/conjunctive/002"


def _pl(case):
    return c.representation(case, lambda A: pl(c.mass(case), A, case["frame"]))


def _q(case):
    if len(case["frame"]) == 1:
        return {}["frame of one element"]  # BUG: KeyError
    return _rep(q)(case)


def _conjunctive(case):
    if case["id"] == CRASH_ID:
        import os
        os._exit(3)  # BUG: the process dies
    return _rule(conjunctive)(case)


def _pignistic(case):
    if case["id"] == HANG_ID:
        import time
        time.sleep(3600)  # BUG: never returns
    return pignistic(c.mass(case), case["frame"])


OPERATIONS = {
    "bel": _rep(bel),
    "bel@float": lambda case: {k: float(v) for k, v in _rep(bel)(case).items()},
    "pl": _pl,
    "q": _q,
    "conjunctive": _conjunctive,
    "dempster": _rule(dempster),
    "condition": _condition,
    "pignistic": _pignistic,
}
