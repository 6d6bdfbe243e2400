"""Minimal reproductions of the pybelief failures in CONFORMANCE.md (run with the pybelief environment's python)."""
from pybelief import MassFunction
m = MassFunction(['a', 'b'], {0: 0.2, 1: 0.5, 3: 0.3})   # m(∅) = 0.2, m({a}) = 0.5, m(Θ) = 0.3
print("plausibility_function:", m.plausibility_function())
print("plausibility per set: ", {A: m.plausibility(A) for A in range(4)})
print("specificity with m(∅)=0.2:", m.specificity())
eps = 5e-13
m1 = MassFunction(list('abc'), {1: 1 - eps, 7: eps}); m2 = MassFunction(list('abc'), {2: 1 - eps, 7: eps})
print("dempster near total conflict:", m1.combine_dempster(m2).focal_elements(), "exact a: 0.49999999999987500...")
