"""Minimal reproductions of the evidencelib failures in CONFORMANCE.md (run with the evidencelib environment's python)."""
from evidencelib import Frame
F = Frame.dst(['a', 'b', 'c'])
eps = 5e-13
m1 = F.mass({('a',): 1 - eps, ('a', 'b', 'c'): eps}); m2 = F.mass({('b',): 1 - eps, ('a', 'b', 'c'): eps})
print("stored m1:", m1)
try: print(m1.dempster(m2))
except Exception as e: print("dempster:", type(e).__name__, e)
m1 = F.mass({('a',): 1 - eps, ('a', 'b', 'c'): eps}, tolerance=0.0); m2 = F.mass({('b',): 1 - eps, ('a', 'b', 'c'): eps}, tolerance=0.0)
print("tolerance=0:", m1.dempster(m2))
