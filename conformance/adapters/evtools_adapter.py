"""Adapter for evtools (evtools-dst 0.27.1, ``import evtools``).

evtools stores a belief function as a dense numpy vector of length 2^n in the binary order
of Smets (2002): index i is the subset of the atoms at the 1-bits of i, which is the bit
order of the vectors (bit i = ``frame[i]``). The representations and conversions are its
``evtools.conversions`` functions (``mtobel``, ``qtom``, ...), the rules those of
``evtools.combinations`` on ``DSVector`` objects (sparse by default, ``method="dense"``
through the fast Möbius transform as a variant).
"""

from __future__ import annotations

import numpy as np
from evtools import combinations as comb
from evtools import conversions as conv
from evtools.dsvector import DSVector, Kind

import common as c

LIBRARY = "evtools"
DISTRIBUTION = "evtools-dst"
EXACT = False
TOLERANCE = 1e-9


def _dense_m(case, name="m"):
    return np.array(c.dense(case["frame"], c.floats(c.mass(case, name))), dtype=float)


def _vec(frame, m: dict) -> DSVector:
    return DSVector.from_sparse(list(frame), {A: float(v) for A, v in m.items()}, kind=Kind.M)


def _out(case, v: DSVector) -> dict:
    return c.as_json_mass(case["frame"], dict(v.sparse))


def _rep(fn, skip_full=False):
    def run(case):
        out = fn(_dense_m(case))
        res = c.from_dense(case["frame"], out, skip_zero=False)
        if skip_full:
            res.pop(case["frame"], None)
        return res
    return run


def _from(fn, rep):
    def run(case):
        f = c.set_function(case, rep)
        frame = case["frame"]
        default = 1.0 if rep == "w" else 0.0  # w(Θ) is not in the vectors; evtools' wtom expects w[-1] = 1
        vec = np.array(c.dense(frame, c.floats(f), default=default), dtype=float)
        return c.from_dense(frame, fn(vec))
    return run


def _rule(fn, method="sparse"):
    def run(case):
        frame = case["frame"]
        ms = [_vec(frame, m) for m in c.mass_inputs(case)]
        return _out(case, c.fold(lambda a, b: fn(a, b, method=method), ms))
    return run


def _cautious(case):
    frame = case["frame"]
    ms = [_vec(frame, m) for m in c.mass_inputs(case)]
    return _out(case, c.fold(comb.cautious, ms))


def _conflict_mass(case):
    frame = case["frame"]
    ms = [_vec(frame, m) for m in c.mass_inputs(case)]
    return c.fold(comb.crc, ms)[frozenset()]


def _condition(method):
    def run(case):
        p = case["params"]
        if p["normalize"]:
            raise c.NotApplicable("evtools.combinations.condition is the unnormalized (TBM) conditioning only")
        if not p["given"]:
            raise c.NotApplicable("evtools.combinations.condition documents that A must be non-empty")
        m = _vec(case["frame"], c.mass(case))
        return _out(case, comb.condition(m, frozenset(p["given"]), method=method))
    return run


def _pignistic(case):
    p = conv.betp(_dense_m(case))
    return dict(zip(case["frame"], p))


OPERATIONS = {
    "m": _rep(lambda m: m),
    "b": _rep(conv.mtob),
    "bel": _rep(conv.mtobel),
    "pl": _rep(conv.mtopl),
    "q": _rep(conv.mtoq),
    "w": _rep(conv.mtow, skip_full=True),
    "from_b": _from(conv.btom, "b"),
    "from_bel": _from(conv.beltom, "bel"),
    "from_pl": _from(conv.pltom, "pl"),
    "from_q": _from(conv.qtom, "q"),
    "from_w": _from(conv.wtom, "w"),
    "conjunctive": _rule(comb.crc),
    "conjunctive@dense": _rule(comb.crc, "dense"),
    "dempster": _rule(comb.dempster),
    "dempster@dense": _rule(comb.dempster, "dense"),
    "disjunctive": _rule(comb.drc),
    "disjunctive@dense": _rule(comb.drc, "dense"),
    "cautious": _cautious,
    "conflict_mass": _conflict_mass,
    "condition": _condition("sparse"),
    "condition@dense": _condition("dense"),
    "pignistic": _pignistic,
}

NOTES = {
    "m, b, bel, pl, q, w": "evtools.conversions.mtob / mtobel / mtopl / mtoq / mtow on the dense vector",
    "from_*": "evtools.conversions.btom / beltom / pltom / qtom / wtom",
    "conjunctive, dempster, disjunctive": "evtools.combinations.crc / dempster / drc (sparse; dense variant: method='dense'), "
                                          "folded over three inputs",
    "cautious": "evtools.combinations.cautious",
    "conflict_mass": "crc(...)[frozenset()]",
    "condition": "evtools.combinations.condition (unnormalized only; normalized cases n/a)",
    "pignistic": "evtools.conversions.betp",
}
