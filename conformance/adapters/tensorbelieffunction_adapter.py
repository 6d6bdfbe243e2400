"""Adapter for TensorBeliefFunction 0.0.8 (``import TensorBeliefFunction``).

``TensorMassFunction.SetFrame(labels)`` fixes one global frame (class attributes) and builds
a dense 4^n × 2^n projection matrix for Dempster's rule, so the frame is set anew for every
case. A mass function is built from ``{frozenset: float}`` and held as a dense vector;
``Combine`` is Dempster's rule, ``bel`` / ``pl`` are per set, ``pignistic`` returns
``{frozenset({x}): p}``.
"""

from __future__ import annotations

from TensorBeliefFunction.tensords import TensorMassFunction as TMF

import common as c

LIBRARY = "tensorbelieffunction"
DISTRIBUTION = "TensorBeliefFunction"
EXACT = False
TOLERANCE = 1e-9


def _mf(m: dict) -> TMF:
    return TMF({A: float(v) for A, v in m.items()})


def _setup(case):
    TMF.SetFrame(list(case["frame"]))


def _per_set(method):
    def run(case):
        _setup(case)
        m = _mf(c.mass(case))
        return c.representation(case, lambda A: getattr(m, method)(A))
    return run


def _m(case):
    _setup(case)
    m = _mf(c.mass(case))
    m.ConvertToOriginalMassFunction()
    return c.representation(case, lambda A: m[A])


def _dempster(case):
    _setup(case)
    ms = [_mf(m) for m in c.mass_inputs(case)]
    out = c.fold(lambda a, b: a.Combine(b), ms)
    return c.from_dense(case["frame"], out.vec)


def _pignistic(case):
    _setup(case)
    p = _mf(c.mass(case)).pignistic()
    return {x: p.get(frozenset(x), 0.0) for x in case["frame"]}


OPERATIONS = {
    "m": _m,
    "bel": _per_set("bel"),
    "pl": _per_set("pl"),
    "dempster": _dempster,
    "pignistic": _pignistic,
}

NOTES = {
    "m": "TensorMassFunction(...) then ConvertToOriginalMassFunction()[A]",
    "bel, pl": "bel(A), pl(A)",
    "dempster": "Combine (the only rule), folded over three inputs",
    "pignistic": "pignistic()",
}
