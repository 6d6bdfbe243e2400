"""Adapter for dstz 0.0.7 (evidence theory and random permutation sets).

A dstz mass function is an ``Evidence`` (a dict) from ``Element(set_of_labels)`` to float;
its frame is the union of the focal sets. dstz has two sets of combination rules: the
focal-set loops of ``dstz.evpiece.dual`` and the matrix (Kronecker transform) versions of
``dstz.math.matrix.dual``; both are checked (variant ``matrix``).
"""

from __future__ import annotations

from dstz.core.atom import Element
from dstz.core.distribution import Evidence
from dstz.evpiece import dual as ev_dual
from dstz.evpiece.single import pignistic_probability_transformation
from dstz.math import func
from dstz.math.matrix import dual as mx_dual

import common as c

LIBRARY = "dstz"
DISTRIBUTION = "dstz"
EXACT = False
TOLERANCE = 1e-9


def _ev(m: dict) -> Evidence:
    ev = Evidence()
    for A, v in m.items():
        ev[Element(set(A))] = float(v)
    return ev


def _ms(case):
    return [_ev(m) for m in c.mass_inputs(case)]


def _out(case, ev) -> dict:
    out = {}
    for e, v in ev.items():
        k = c.key(case["frame"], e.value)
        out[k] = out.get(k, 0.0) + v
    return out


def _per_set(fn):
    def run(case):
        ev = _ev(c.mass(case))
        return c.representation(case, lambda A: fn(Element(set(A)), ev))
    return run


def _m(case):
    ev = _ev(c.mass(case))
    return c.representation(case, lambda A: ev.get(Element(set(A)), 0.0))


def _rule(fn):
    def run(case):
        return _out(case, c.fold(fn, _ms(case)))
    return run


def _pignistic(case):
    p = pignistic_probability_transformation(_ev(c.mass(case)))
    return {x: p.get(Element(x), 0.0) for x in case["frame"]}


OPERATIONS = {
    "m": _m,
    "bel": _per_set(func.bel),
    "pl": _per_set(func.pl),
    "q": _per_set(func.q),
    "dempster": _rule(ev_dual.ds_rule),
    "conjunctive": _rule(ev_dual.conjunctive_rule),
    "conjunctive@matrix": _rule(mx_dual.conjunctive_rule),
    "disjunctive": _rule(ev_dual.disjunctive_rule),
    "disjunctive@matrix": _rule(mx_dual.disjunctive_rule),
    "pignistic": _pignistic,
}

NOTES = {
    "bel, pl, q": "dstz.math.func.bel / pl / q one set at a time",
    "dempster": "dstz.evpiece.dual.ds_rule, folded over three inputs",
    "conjunctive, disjunctive": "dstz.evpiece.dual.conjunctive_rule / disjunctive_rule; variant matrix: "
                                "dstz.math.matrix.dual.conjunctive_rule / disjunctive_rule",
    "pignistic": "dstz.evpiece.single.pignistic_probability_transformation",
}
