"""Adapter for torchbelief 0.3.0 (differentiable belief functions in PyTorch).

torchbelief stores a mass function as a dense tensor of length 2^n whose index has bit i
for element i (``torchbelief.Frame(n)``), the vectors' bit order. The adapter builds
float64 tensors (the library follows the input dtype). Rules that discard conflict return
``(m, κ)``; the adapter compares ``m``.
"""

from __future__ import annotations

import torch
import torchbelief as tb

import common as c

LIBRARY = "torchbelief"
DISTRIBUTION = "torchbelief"
EXACT = False
TOLERANCE = 1e-9

torch.set_num_threads(1)


def _frame(case):
    return tb.Frame(len(case["frame"]), list(case["frame"]))


def _m(case, name="m"):
    return torch.tensor(c.dense(case["frame"], c.floats(c.mass(case, name))), dtype=torch.float64)


def _ms(case):
    names = sorted(k for k in case["inputs"] if k.startswith("m") and k[1:].isdigit())
    return [_m(case, k) for k in names]


def _vec(case, t, skip_zero=True) -> dict:
    return c.from_dense(case["frame"], t.tolist(), skip_zero=skip_zero)


def _rep(fn):
    def run(case):
        return _vec(case, fn(_m(case), _frame(case)), skip_zero=False)
    return run


def _w(case):
    F = _frame(case)
    lw = tb.conjunctive_weights(_m(case), F)
    out = _vec(case, torch.exp(lw), skip_zero=False)
    out.pop(case["frame"], None)
    return out


def _from(fn, rep):
    def run(case):
        if rep == "bel" and c.rational(case["inputs"]["bel"][case["frame"]]) != 1:
            raise c.NotApplicable("mass_from_belief is documented as the inverse for a normalised mass (m(∅) = 0)")
        f = torch.tensor(c.dense(case["frame"], c.floats(c.set_function(case, rep))), dtype=torch.float64)
        return _vec(case, fn(f, _frame(case)))
    return run


def _from_w(case):
    frame = case["frame"]
    w = c.dense(frame, c.floats(c.set_function(case, "w")), default=1.0)
    lw = torch.log(torch.tensor(w, dtype=torch.float64))
    return _vec(case, tb.from_conjunctive_weights(lw, _frame(case)))


def _pair(fn, takes_first=False):
    """A binary rule; ``takes_first``: it returns (m, conflict)."""
    def run(case):
        F = _frame(case)
        def step(a, b):
            r = fn(a, b, F)
            return r[0] if takes_first else r
        return _vec(case, c.fold(step, _ms(case)))
    return run


def _binary_only(fn):
    def run(case):
        ms = _ms(case)
        if len(ms) != 2:
            raise c.NotApplicable("binary rule")
        return _vec(case, fn(ms[0], ms[1], _frame(case))[0])
    return run


def _cautious(case):
    F = _frame(case)
    return _vec(case, c.fold(lambda a, b: tb.cautious(a, b, F, normalise=False)[0], _ms(case)))


def _conflict_mass(case):
    F = _frame(case)
    ms = _ms(case)
    if len(ms) == 2:
        return float(tb.conflict(ms[0], ms[1], F))
    return float(c.fold(lambda a, b: tb.conjunctive(a, b, F), ms)[0])


def _weight_of_conflict(case):
    return float(tb.conflict_weight(torch.tensor(_conflict_mass(case), dtype=torch.float64)))


def _condition(case):
    p = case["params"]
    F = _frame(case)
    A = c.mask_of(case["frame"], p["given"])
    return _vec(case, tb.condition(_m(case), A, F, normalise=p["normalize"])[0])


def _pignistic(case):
    return dict(zip(case["frame"], tb.pignistic(_m(case), _frame(case)).tolist()))


def _expected_value(case):
    frame = case["frame"]
    util = torch.tensor([[float(c.rational(case["inputs"]["values"][x])) for x in frame]], dtype=torch.float64)
    return float(tb.decision_scores(_m(case), util, _frame(case), criterion="pignistic")[0])


def _nonspecificity(case):
    return float(tb.nonspecificity(_m(case), _frame(case)))


def _pignistic_entropy(case):
    return float(tb.pignistic_entropy(_m(case), _frame(case)))


def _dubois_prade(case):
    return _binary_only(tb.dubois_prade)(case)


OPERATIONS = {
    "m": _rep(lambda m, F: m),
    "b": _rep(tb.implicability),
    "bel": _rep(tb.belief),
    "pl": _rep(tb.plausibility),
    "q": _rep(tb.commonality),
    "w": _w,
    "from_b": _from(tb.mass_from_implicability, "b"),
    "from_bel": _from(tb.mass_from_belief, "bel"),
    "from_pl": _from(tb.mass_from_plausibility, "pl"),
    "from_q": _from(tb.mass_from_commonality, "q"),
    "from_w": _from_w,
    "conjunctive": _pair(tb.conjunctive),
    "dempster": _pair(tb.dempster, takes_first=True),
    "disjunctive": _pair(tb.disjunctive),
    "yager": _binary_only(tb.yager),
    "dubois_prade": _dubois_prade,
    "cautious": _cautious,
    "conflict_mass": _conflict_mass,
    "weight_of_conflict": _weight_of_conflict,
    "condition": _condition,
    "pignistic": _pignistic,
    "expected_value": _expected_value,
    "generalized_hartley": _nonspecificity,
    "pignistic_entropy": _pignistic_entropy,
}

NOTES = {
    "m, b, bel, pl, q": "implicability / belief / plausibility / commonality on float64 dense tensors",
    "w": "exp(conjunctive_weights(m)) (the library returns log w)",
    "from_*": "mass_from_implicability / _belief / _plausibility / _commonality; from_w: from_conjunctive_weights(log w)",
    "conjunctive, dempster, disjunctive": "conjunctive / dempster / disjunctive, folded over three inputs",
    "yager, dubois_prade": "yager / dubois_prade (binary)",
    "cautious": "cautious(normalise=False) (the default normalise=True is the normalized cautious rule)",
    "conflict_mass, weight_of_conflict": "conflict (binary) or the ∅ entry of the folded conjunctive; conflict_weight",
    "condition": "condition(m, A, normalise=...)",
    "pignistic, expected_value": "pignistic; decision_scores(criterion='pignistic')",
    "generalized_hartley, pignistic_entropy": "nonspecificity; pignistic_entropy (base 2)",
}
