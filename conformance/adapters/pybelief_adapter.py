"""Adapter for pybelief 0.1.0.

pybelief's ``MassFunction(frame, {bitmask: mass})`` stores focal sets as bit masks with bit i
for ``frame[i]`` (the vectors' order). Its set functions exist one set at a time
(``belief``, ``plausibility``, ``commonality``) and for all subsets at once
(``belief_function`` by a zeta transform, ``plausibility_function`` as 1 − bel of the
complement, ``commonality_function``); both are checked, as variants.
"""

from __future__ import annotations

from pybelief import MassFunction

import common as c

LIBRARY = "pybelief"
DISTRIBUTION = "pybelief"
EXACT = False
TOLERANCE = 1e-9


def _mf(case, name="m") -> MassFunction:
    frame = case["frame"]
    return MassFunction(list(frame), {c.mask_of(frame, c.key(frame, A)): float(v) for A, v in c.mass(case, name).items()})


def _ms(case):
    names = sorted(k for k in case["inputs"] if k.startswith("m") and k[1:].isdigit())
    return [_mf(case, k) for k in names]


def _out(case, m: MassFunction) -> dict:
    return {c.mask_key(case["frame"], k): v for k, v in m.focal_elements().items()}


def _per_set(method):
    def run(case):
        m = _mf(case)
        fn = getattr(m, method)
        return {c.mask_key(case["frame"], A): fn(A) for A in range(1 << len(case["frame"]))}
    return run


def _bulk(method):
    def run(case):
        return {c.mask_key(case["frame"], A): v for A, v in getattr(_mf(case), method)().items()}
    return run


def _rule(method):
    def run(case):
        return _out(case, c.fold(lambda a, b: getattr(a, method)(b), _ms(case)))
    return run


def _binary(method):
    def run(case):
        ms = _ms(case)
        if len(ms) != 2:
            raise c.NotApplicable("binary rule")
        return _out(case, getattr(ms[0], method)(ms[1]))
    return run


def _conflict_mass(case):
    ms = _ms(case)
    if len(ms) == 2:
        return ms[0].conflict(ms[1])
    return c.fold(lambda a, b: a.combine_conjunctive(b), ms)[0]


def _condition(case):
    p = case["params"]
    if not p["normalize"]:
        raise c.NotApplicable("pybelief's condition is Dempster's (normalized) conditioning only")
    if not p["given"]:
        raise c.NotApplicable("pybelief documents that conditioning on the empty set is refused")
    m = _mf(case)
    return _out(case, m.condition(c.mask_of(case["frame"], p["given"])))


def _pignistic(case):
    return _mf(case).pignistic()


def _nonspecificity(case):
    return _mf(case).specificity()


OPERATIONS = {
    "m": _per_set("__getitem__"),
    "bel": _per_set("belief"),
    "bel@belief_function": _bulk("belief_function"),
    "pl": _per_set("plausibility"),
    "pl@plausibility_function": _bulk("plausibility_function"),
    "q": _per_set("commonality"),
    "q@commonality_function": _bulk("commonality_function"),
    "conjunctive": _rule("combine_conjunctive"),
    "dempster": _rule("combine_dempster"),
    "yager": _binary("combine_yager"),
    "conflict_mass": _conflict_mass,
    "condition": _condition,
    "pignistic": _pignistic,
    "generalized_hartley": _nonspecificity,
}

NOTES = {
    "bel, pl, q": "belief / plausibility / commonality one set at a time; variants: belief_function, "
                  "plausibility_function, commonality_function (all subsets at once)",
    "conjunctive, dempster": "combine_conjunctive / combine_dempster, folded over three inputs",
    "yager": "combine_yager",
    "conflict_mass": "conflict() (binary), or the ∅ mass of the folded conjunctive",
    "condition": "condition(A): normalized only",
    "pignistic": "pignistic()",
    "generalized_hartley": "specificity() (documented as the non-specificity Σ m(A) log2 |A|)",
}
