"""Adapter for PyDS (py-dempster-shafer 0.7, ``import pyds``), T. Reineking's library (thesis App. B).

A PyDS mass function is a dict ``{frozenset: float}``; its frame is the union of the stored
hypotheses (not given explicitly: the adapter stores Θ with mass 0), every value a float (``math.fsum`` sums). Flatly
contradicting sources give an empty mass function (documented), which this adapter reports
as "undefined". Monte-Carlo variants use PyDS's own ``random``-module sampling, seeded here.
"""

from __future__ import annotations

import random

import pyds
from pyds import MassFunction

import common as c

LIBRARY = "pyds"
DISTRIBUTION = "py-dempster-shafer"
EXACT = False
TOLERANCE = 1e-9
MC_SAMPLES = 20000


def _mf(m: dict, frame: str | None = None) -> MassFunction:
    """A PyDS mass function. PyDS takes the frame to be the union of the stored hypotheses; where the
    frame matters (w, the cautious rule) ``frame`` is given and Θ is stored with mass 0 (zero masses
    are allowed and change no sum)."""
    out = MassFunction({A: float(v) for A, v in m.items()})
    if frame is not None:
        out[frozenset(frame)] += 0.0
    return out


def _inputs(case, with_frame: bool = False):
    return [_mf(m, case["frame"] if with_frame else None) for m in c.mass_inputs(case)]


def _out(case, m) -> dict:
    return c.as_json_mass(case["frame"], dict(m.items()))


def _defined(m: MassFunction) -> MassFunction:
    if len(m) == 0:
        raise c.Undefined("PyDS returned an empty mass function (its documented result for flat contradiction)")
    return m


def _rep(method):
    def run(case):
        m = _mf(c.mass(case))
        return c.representation(case, lambda A: getattr(m, method)(A))
    return run


def _w(case):
    m = _mf(c.mass(case), case["frame"])
    w = m.weight_function()
    return {c.key(case["frame"], A): v for A, v in w.items()}


def _from(method, rep):
    def run(case):
        f = {A: float(v) for A, v in c.set_function(case, rep).items()}
        return _out(case, getattr(MassFunction, method)(f))
    return run


def _resolvable(case, n: int) -> None:
    """A Monte-Carlo estimate from n samples cannot see a focal set of mass far below 1/n, nor
    normalize when fewer than ~100 of its samples escape the conflict: such cases are n/a."""
    masses = [v for m in c.mass_inputs(case) for v in m.values()] if any(
        k.startswith("m") and k[1:].isdigit() for k in case["inputs"]) else []
    if masses and min(masses) * n < 100:
        raise c.NotApplicable(f"a focal mass below 100/n: not resolvable with n = {n} samples")
    if case["operation"] == "dempster" and n * float(1 - _conflict(case)) < 100:
        raise c.NotApplicable(f"n (1 - K) < 100: fewer than 100 of n = {n} samples escape the conflict")


def _conflict(case):
    ms = c.mass_inputs(case)
    conj = c.fold(lambda a, b: {A: sum((x * y for B, x in a.items() for C, y in b.items() if B & C == A), 0)
                                for A in {B & C for B in a for C in b}}, ms)
    return conj.get(frozenset(), 0)


def _combine(normalization, sample_count=None, importance_sampling=False):
    def run(case):
        if sample_count:
            _resolvable(case, sample_count)
        ms = _inputs(case)
        random.seed(2014)
        out = ms[0].combine_conjunctive(ms[1:], normalization=normalization, sample_count=sample_count,
                                        importance_sampling=importance_sampling)
        if normalization:
            _defined(out)
        result = _out(case, out)
        return c.Sampled(result, _effective(case, sample_count, normalization, importance_sampling)) if sample_count else result
    return run


def _effective(case, n, normalization, importance_sampling):
    """Samples behind a normalized direct-sampling estimate: those not lost to conflict, n·(1 - K)."""
    if not normalization or importance_sampling:
        return n
    return max(1, int(n * (1 - float(_conflict(case)))))


def _disjunctive(sample_count=None):
    def run(case):
        if sample_count:
            _resolvable(case, sample_count)
        ms = _inputs(case)
        random.seed(2014)
        out = _out(case, ms[0].combine_disjunctive(ms[1:], sample_count=sample_count))
        return c.Sampled(out, sample_count) if sample_count else out
    return run


def _cautious(case):
    ms = _inputs(case, with_frame=True)
    return _out(case, c.fold(lambda a, b: a.combine_cautious(b), ms))


def _weight_of_conflict(case):
    ms = _inputs(case)
    return ms[0].conflict(ms[1:])


def _condition(case):
    m = _mf(c.mass(case))
    p = case["params"]
    out = m.condition(c.subset(p["given"]), normalization=p["normalize"])
    if p["normalize"]:
        _defined(out)
    return _out(case, out)


def _lik(case):
    return [(x, float(v)) for x, v in c.multiply_likelihoods(c.likelihoods(case)).items()]


def _gbt_mass(case, sample_count=None):
    random.seed(2014)
    m = MassFunction.gbt(_lik(case), normalization=case["params"]["normalize"], sample_count=sample_count)
    if case["params"]["normalize"]:
        _defined(m)
    return m


def _gbt_m(case):
    return _out(case, _gbt_mass(case))


def _gbt_m_mc(case):
    return c.Sampled(_out(case, _gbt_mass(case, MC_SAMPLES)), MC_SAMPLES)


def _gbt_rep(form):
    def run(case):
        m = _gbt_mass(case)
        return c.representation(case, lambda A: getattr(m, form)(A))
    return run


def _gbt_per_set(form):
    fn = getattr(pyds, f"gbt_{form}")

    def run(case):
        lik = _lik(case)
        norm = case["params"]["normalize"]
        return c.representation(case, lambda A: fn(A, lik, normalization=norm))
    return run


def _gbt_posterior(sample_count=None):
    def run(case):
        prior = _mf(c.mass(case, "prior"))
        norm = case["params"]["normalize"]
        random.seed(2014)
        out = prior.combine_gbt(_lik(case), normalization=norm, sample_count=sample_count)
        if norm:
            _defined(out)
        return _out(case, out)
    return run


def _pignistic(case):
    m = _mf(c.mass(case))
    p = _defined(m.pignistic())
    return {x: p[frozenset(x)] for x in case["frame"]}


def _hartley(case):
    m = _mf(c.mass(case))
    if c.mass(case).get(frozenset(), 0):
        pass  # PyDS computes log(0) for m(∅) > 0: ValueError ("math domain error")
    return m.hartley_measure()


def _predict(sample_count=None):
    def run(case):
        prior = _mf(c.mass(case))
        models = {x: _mf({c.subset(k): c.rational(v) for k, v in o.items()}) for x, o in case["inputs"]["models"].items()}
        random.seed(2014)
        if sample_count is None:
            out = prior.markov(lambda e: models[e].copy())
            return _out(case, out)
        out = prior.markov(lambda e, n: models[e].sample(n), sample_count=sample_count)
        return c.Sampled(_out(case, out), sample_count)
    return run


def _learn(method):
    def run(case):
        hist = {x: int(k) for x, k in case["inputs"]["counts"].items()}
        p = case["params"]
        if method == "idm":
            return _out(case, MassFunction.from_samples(hist, method="idm", s=float(p["s"])))
        return _out(case, MassFunction.from_samples(hist, method=method, alpha=p["alpha"]))
    return run


def _pairs(text):
    return frozenset((text[i], text[i + 1]) for i in range(0, len(text), 2))


def _marginalize(case):
    """MassFunction.map with the projection its docstring shows (t[axis] for t in h)."""
    axis, factor = case["params"]["axis"], case["params"]["factors"][case["params"]["axis"]]
    m = MassFunction({_pairs(k): float(c.rational(v)) for k, v in case["inputs"]["m"].items()})
    return c.as_json_mass(factor, dict(m.map(lambda h: (t[axis] for t in h)).items()))


def _vacuous_extension(case):
    """MassFunction.map with the cylinder its docstring shows (itertools.product(h, B))."""
    import itertools

    axis, (f1, f2) = case["params"]["axis"], case["params"]["factors"]
    m = _mf(c.mass(case))
    ext = m.map(lambda h: itertools.product(h, f2) if axis == 0 else itertools.product(f1, h))
    tokens = [x + y for x in f1 for y in f2]
    return {"".join(t for t in tokens if (t[0], t[1]) in h): v for h, v in ext.items() if v}


OPERATIONS = {
    "m": _rep("__getitem__"),
    "bel": _rep("bel"),
    "pl": _rep("pl"),
    "q": _rep("q"),
    "w": _w,
    "from_bel": _from("from_bel", "bel"),
    "from_pl": _from("from_pl", "pl"),
    "from_q": _from("from_q", "q"),
    "conjunctive": _combine(False),
    "conjunctive@monte-carlo": _combine(False, MC_SAMPLES),
    "dempster": _combine(True),
    "dempster@monte-carlo": _combine(True, MC_SAMPLES),
    "dempster@importance-sampling": _combine(True, MC_SAMPLES, True),
    "disjunctive": _disjunctive(),
    "disjunctive@monte-carlo": _disjunctive(MC_SAMPLES),
    "cautious": _cautious,
    "weight_of_conflict": _weight_of_conflict,
    "condition": _condition,
    "gbt_m": _gbt_m,
    "gbt_m@monte-carlo": _gbt_m_mc,
    "gbt_bel": _gbt_rep("bel"),
    "gbt_bel@per-set": _gbt_per_set("bel"),
    "gbt_pl": _gbt_rep("pl"),
    "gbt_pl@per-set": _gbt_per_set("pl"),
    "gbt_q": _gbt_rep("q"),
    "gbt_q@per-set": _gbt_per_set("q"),
    "gbt_posterior": _gbt_posterior(),
    "pignistic": _pignistic,
    "generalized_hartley": _hartley,
    "predict": _predict(),
    "predict@monte-carlo": _predict(MC_SAMPLES),
    "marginalize": _marginalize,
    "vacuous_extension": _vacuous_extension,
    "idm": _learn("idm"),
    "mcd": _learn("mcd"),
    "mcd_approx": _learn("mcd-approximate"),
    "belmax_ordered": _learn("maxbel-ordered"),
}

NOTES = {
    "m, bel, pl, q": "MassFunction(...)[A], .bel(A), .pl(A), .q(A) one set at a time",
    "w": "MassFunction.weight_function()",
    "from_bel/pl/q": "MassFunction.from_bel / from_pl / from_q on {frozenset: float} over all subsets",
    "conjunctive, dempster": "combine_conjunctive(normalization=False/True); monte-carlo: sample_count=20000 "
                             "(importance_sampling=False/True), compared within 6 binomial standard errors",
    "disjunctive": "combine_disjunctive (monte-carlo: sample_count=20000)",
    "cautious": "combine_cautious, folded over three inputs",
    "weight_of_conflict": "conflict()",
    "condition": "condition(A, normalization=...)",
    "gbt_*": "MassFunction.gbt(likelihoods) and its .bel/.pl/.q; per-set: module functions gbt_bel/gbt_pl/gbt_q; "
             "several observations enter as the product of their likelihoods",
    "gbt_posterior": "prior.combine_gbt(likelihoods, normalization=...)",
    "pignistic": "pignistic()",
    "generalized_hartley": "hartley_measure()",
    "predict": "prior.markov(transition_model) with transition_model(x) = m[x]; monte-carlo: sample_count=20000, "
               "transition_model(x, n) = m[x].sample(n)",
    "marginalize, vacuous_extension": "MassFunction.map with the projection / cylinder of its docstring",
    "idm, mcd, mcd_approx, belmax_ordered": "MassFunction.from_samples(histogram, method='idm' (s), 'mcd', "
                                            "'mcd-approximate', 'maxbel-ordered' (alpha))",
}
