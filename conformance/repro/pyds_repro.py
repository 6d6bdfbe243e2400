"""Minimal reproductions of the PyDS 0.7 failures in CONFORMANCE.md (run with the pyds environment's python)."""
from pyds import MassFunction, gbt_q
m = MassFunction({'ab': 1.0})
T = {'a': MassFunction({'a': 0.5, 'b': 0.5}), 'b': MassFunction({'b': 0.5, 'ab': 0.5})}
p = m.markov(lambda e: T[e])
print("markov:", dict(p), "sum", sum(p.values()))
print("T after:", dict(T['a']))
T = {'a': MassFunction({'a': 0.5, 'b': 0.5}), 'b': MassFunction({'b': 0.5, 'ab': 0.5})}
print("expected (disjunctive):", dict(T['a'].combine_disjunctive(T['b'])))
import random; random.seed(0)
g = MassFunction.gbt({'a': 0.0, 'b': 0.0}, normalization=True, sample_count=1000)
print("gbt MC impossible:", dict(g))
print("gbt exact impossible:", dict(MassFunction.gbt({'a': 0.0, 'b': 0.0}, normalization=True)))
prior = MassFunction({'a': 0.5, 'b': 0.5})
print("posterior unnorm:", dict(prior.combine_gbt({'a': 0.2, 'b': 0.0}, normalization=False)))
print("expected:", dict(prior.combine_conjunctive(MassFunction.gbt({'a': 0.2, 'b': 0.0}, normalization=False), normalization=False)))
print("gbt_q(empty):", gbt_q(frozenset(), [('a', 0.5)], normalization=True), MassFunction.gbt([('a', 0.5)]).q(frozenset()))
eps = 5e-13
m1 = MassFunction({'a': 1 - eps, 'abc': eps}); m2 = MassFunction({'b': 1 - eps, 'abc': eps})
print("conflict:", m1.conflict(m2), "dempster:", dict(m1.combine_conjunctive(m2)))
h = {'a': 10, 'b': 3, 'c': 0}  # exact MCD: {ab: 0.1337, abc: 0.8663}
print("mcd:", dict(MassFunction.from_samples(h, method='mcd', alpha=0.05)))
m1 = MassFunction({'': 1/8, 'a': 3/8, 'ab': 1/4, 'b': 1/4}); m2 = MassFunction({'': 1/26, 'a': 9/26, 'ab': 4/13, 'b': 4/13})
try: print(m1.combine_cautious(m2))
except Exception as e: print("cautious:", type(e).__name__, e)
print("mcd 24/11:", dict(MassFunction.from_samples({'a': 24, 'b': 11}, method='mcd', alpha=0.05)))
