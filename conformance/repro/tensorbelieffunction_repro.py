"""Minimal reproductions of the tensorbelieffunction failures in CONFORMANCE.md (run with the tensorbelieffunction environment's python)."""
import warnings
from TensorBeliefFunction.tensords import TensorMassFunction as T
T.SetFrame(['a', 'b'])
m = T({frozenset(): 1/3, frozenset('a'): 2/3})
print("pignistic of {∅: 1/3, a: 2/3}:", m.pignistic())
print("Combine under total conflict:", T({frozenset('a'): 1.0}).Combine(T({frozenset('b'): 1.0})).vec)
try:
    T.SetFrame(list('abcdefghij'))
except MemoryError as e: print("SetFrame(10 labels):", type(e).__name__, e)
