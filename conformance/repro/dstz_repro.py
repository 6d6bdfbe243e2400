"""Minimal reproductions of the dstz failures in CONFORMANCE.md (run with the dstz environment's python)."""
from dstz.core.atom import Element
from dstz.core.distribution import Evidence
from dstz.evpiece import dual
from dstz.evpiece.single import pignistic_probability_transformation as betp
from dstz.math.func import q
m1 = Evidence({Element({'a'}): 0.99, Element({'b'}): 0.01})
m2 = Evidence({Element({'c'}): 0.99, Element({'b'}): 0.01})
print("evpiece.dual.conjunctive_rule:", dict(dual.conjunctive_rule(m1, m2)))
print("evpiece.dual.disjunctive_rule:", dict(dual.disjunctive_rule(m1, m2)))
print("ds_rule total conflict:", dict(dual.ds_rule(Evidence({Element({'a'}): 1.0}), Evidence({Element({'b'}): 1.0}))))
m = Evidence({Element(set()): 1/3, Element({'a'}): 2/3})
print("betp of {∅: 1/3, a: 2/3}:", dict(betp(m)), " q(∅):", q(Element(set()), m))
eps = 5e-13
m1 = Evidence({Element({'a'}): 1 - eps, Element({'a', 'b', 'c'}): eps})
m2 = Evidence({Element({'b'}): 1 - eps, Element({'a', 'b', 'c'}): eps})
print("ds_rule near total conflict:", dict(dual.ds_rule(m1, m2)), "exact a: 0.4999999999998750")
