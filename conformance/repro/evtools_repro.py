"""Minimal reproductions of the evtools failures in CONFORMANCE.md (run with the evtools environment's python)."""
import numpy as np, warnings
from evtools import conversions as conv, combinations as comb
from evtools.dsvector import DSVector, Kind
print("w of dogmatic m = {a: 1} on (a, b):", conv.mtow(np.array([0.0, 1.0, 0.0, 0.0])))
eps = 5e-13
m1 = DSVector.from_sparse(['a','b','c'], {frozenset('a'): 1 - eps, frozenset('abc'): eps}, kind=Kind.M)
m2 = DSVector.from_sparse(['a','b','c'], {frozenset('b'): 1 - eps, frozenset('abc'): eps}, kind=Kind.M)
for f in (comb.dempster, comb.cautious):
    try: print(f.__name__, f(m1, m2).sparse)
    except Exception as e: print(f.__name__, type(e).__name__, e)
