"""Adapter for evidencelib 1.3.0 (DST and DSmT belief functions).

A Shafer (DST) frame is ``evidencelib.Frame.dst(atoms)``; a proposition is given as an
iterable of atom names (the empty tuple is ∅) and its Venn regions on a DST frame are the
bits ``1 << i`` of the atoms. Mass functions are built with ``validate=True`` (sum 1, the
library's default tolerance).
"""

from __future__ import annotations

from evidencelib import Frame

import common as c

LIBRARY = "evidencelib"
DISTRIBUTION = "evidencelib"
EXACT = False
TOLERANCE = 1e-9


def _frame(case) -> Frame:
    return Frame.dst(list(case["frame"]))


def _mf(F, case, name="m"):
    return F.mass({tuple(sorted(A)): float(v) for A, v in c.mass(case, name).items()})


def _ms(case):
    F = _frame(case)
    names = sorted(k for k in case["inputs"] if k.startswith("m") and k[1:].isdigit())
    return F, [_mf(F, case, k) for k in names]


def _labels(case, prop) -> str:
    frame = case["frame"]
    return "".join(frame[i] for i in range(len(frame)) if (1 << i) in prop.regions)


def _out(case, m) -> dict:
    out = {}
    for prop, v in m.items():
        k = _labels(case, prop)
        out[k] = out.get(k, 0.0) + v
    return out


def _per_set(method):
    def run(case):
        F = _frame(case)
        m = _mf(F, case)
        return c.representation(case, lambda A: getattr(m, method)(tuple(sorted(A))))
    return run


def _rule(method, normal_only=False):
    def run(case):
        F, ms = _ms(case)
        if normal_only and any(c.mass(case, k).get(frozenset(), 0) for k in case["inputs"]):
            raise c.NotApplicable(f"evidencelib documents that {method} rejects sources with m(∅) > 0")
        return _out(case, getattr(ms[0], method)(*ms[1:]))
    return run


def _conflict_mass(case):
    F, ms = _ms(case)
    return ms[0].conjunctive(*ms[1:]).conflict


def _pignistic(case):
    F = _frame(case)
    return _mf(F, case).pignistic()


def _nonspecificity(case):
    F = _frame(case)
    return _mf(F, case).nonspecificity()


OPERATIONS = {
    "m": _per_set("mass"),
    "bel": _per_set("belief"),
    "pl": _per_set("plausibility"),
    "q": _per_set("commonality"),
    "conjunctive": _rule("conjunctive"),
    "dempster": _rule("dempster"),
    "disjunctive": _rule("disjunctive"),
    "yager": _rule("yager", normal_only=True),
    "dubois_prade": _rule("dubois_prade"),
    "conflict_mass": _conflict_mass,
    "pignistic": _pignistic,
    "generalized_hartley": _nonspecificity,
}

NOTES = {
    "m, bel, pl, q": "MassFunction.mass / belief / plausibility / commonality one set at a time",
    "conjunctive, dempster, disjunctive, dubois_prade": "n-ary methods m1.conjunctive(m2, m3), .dempster, .disjunctive, .dubois_prade",
    "yager": "m1.yager(m2); sources with m(∅) > 0 are documented as rejected (n/a)",
    "conflict_mass": "conjunctive(...).conflict",
    "pignistic": "pignistic()",
    "generalized_hartley": "nonspecificity()",
}
