"""Minimal reproductions of the torchbelief failures in CONFORMANCE.md (run with the torchbelief environment's python)."""
import torch, torchbelief as tb
F = tb.Frame(2, ['a', 'b'])
t = lambda *v: torch.tensor(v, dtype=torch.float64)
a, b = t(0, 1, 0, 0), t(0, 0, 1, 0)       # m = {a: 1}, m = {b: 1}
print("dempster total conflict:", tb.dempster(a, b, F))
print("condition {a} on {b}:", tb.condition(a, 2, F))
print("pignistic of m(∅)=1:", tb.pignistic(t(1, 0, 0, 0), F))
print("w of {a: 1}:", torch.exp(tb.conjunctive_weights(a, F)))
print("cautious of dogmatic:", tb.cautious(a, b, F, normalise=False))
F1 = tb.Frame(1, ['a'])
print("dubois_prade m1={∅:5/13, a:8/13}, m2={a:1}:", tb.dubois_prade(t(5/13, 8/13), t(0, 1), F1))
print("nonspecificity m={∅:1/2, ab:1/2}:", tb.nonspecificity(t(0.5, 0, 0, 0.5), F))
eps = 5e-13
F3 = tb.Frame(3, list('abc'))
m1 = torch.zeros(8, dtype=torch.float64); m1[1] = 1 - eps; m1[7] = eps
m2 = torch.zeros(8, dtype=torch.float64); m2[2] = 1 - eps; m2[7] = eps
k = tb.conflict(m1, m2, F3)
print("1-K:", float(1 - k), "conflict_weight:", float(tb.conflict_weight(k)), "exact: 27.6310211159288")
print("dempster near total conflict (clamp=True):", tb.dempster(m1, m2, F3)[0][[1, 2, 7]], "exact: 0.4999999999998750 ×2, 2.5e-13")
