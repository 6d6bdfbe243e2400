"""Speed of Chapter 5 (issue §5): action choice, importance-sampling inference, BelMax / BelMax* / MCD*.

``run(quick)`` returns rows for tests/benchmarks/run.py. Targets from the issue:

* choosing one action with |Θ| = 10 classes, 50 actions, 100 features, K = 1000 samples: ≤ 1 s
  (the Monte-Carlo gain of Fig. 5.4 for every action; the exact closed form for GBT beliefs is the
  baseline);
* one importance-sampling inference update (Fig. 5.3) with K = 10 000: ≤ 50 ms (baseline: the exact
  update in commonality form, which is feasible at |Θ| = 10);
* BelMax LP for d = 6 and BelMax* / MCD* for d = 100: timed, no target.
"""

from __future__ import annotations

import time

import numpy as np

import ebf


GROUP = "Chapter 5: recognition"


def _best(fn, repeat: int) -> float:
    fn()  # warm-up
    best = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best * 1000


def _row(benchmark, size, ms, target_ms=None, baseline=None, baseline_ms=None, note=""):
    return {"group": GROUP, "benchmark": benchmark, "size": size, "time_ms": round(ms, 3),
            "target": None if target_ms is None else f"<= {target_ms:g} ms",
            "met": None if target_ms is None else bool(ms <= target_ms),
            "baseline": baseline, "ratio": None if baseline_ms is None else round(baseline_ms / ms, 4),
            "note": note if "one run" in note else note + f"{'; ' if note else ''}best of the repetitions after a warm-up"}


def _belief(rng, C=10, steps=3):
    """A non-GBT belief with many focal sets: a consonant prior after a few exact updates."""
    F = ebf.Frame(range(C))
    m = ebf.MassFunction.from_possibility(F, list(np.linspace(1, 0.2, C)))
    for _ in range(steps):
        m = ebf.recognition.update_exact(m, rng.random(C))
    return m


def run(quick: bool = False) -> list[dict]:
    rng = np.random.default_rng(0)
    rows = []
    C, A, Z, K = 10, 50, 100, 1000
    pl = rng.random((C, A, Z)) * 0.8 + 0.1
    belief = _belief(rng)
    repeat = 1 if quick else 3

    # action choice, closed form (vacuous-prior beliefs): all 50 gains + argmax
    logl = np.log(rng.random(C))
    closed = _best(lambda: ebf.recognition.choose_action(ebf.recognition.gbt_expected_gain(logl, pl)), 3 if quick else 5)
    rows.append(_row("choose one action, exact closed form (GBT belief)", f"|Θ|=10, |Θu|=50, |Θz|=100", closed, 1000,
                     note="ebf.recognition.gbt_expected_gain + choose_action; exact, no samples"))

    # action choice, Monte Carlo (Fig. 5.4) for a general belief
    n_act = 5 if quick else A

    def choose_mc():
        ebf.recognition.choose_action([ebf.recognition.expected_gain_sampled(belief, pl[:, u, :], K, np.random.default_rng(u)) for u in range(n_act)])

    if quick:
        t = time.perf_counter()
        choose_mc()
        mc = (time.perf_counter() - t) * 1000 * A / n_act
    else:
        mc = _best(choose_mc, 3)
    rows.append(_row("choose one action, Monte-Carlo gain (Fig. 5.4)", f"|Θ|=10, |Θu|=50, |Θz|=100, K=1000, {len(belief)} focal sets",
                     mc, 1000, "closed form (GBT belief)", closed,
                     note=("one run of 5 of the 50 actions, extrapolated to 50 (quick)" if quick else "all 50 actions") +
                          "; per action the 100 importance-sampling posteriors are one vectorised call "
                          "(ebf.recognition.importance_sampling_posteriors), its row loops compiled (ebf.sample_kernels); cumulative sums once per (feature, distinct "
                          "sample) pair, per-row work proportional to the samples' sizes (not |Θ|), BetP summed over the "
                          "(row, element) pairs of the compatible samples without a dense array"))

    # one importance-sampling inference update, K = 10 000
    lik = rng.random(C)
    is_ms = _best(lambda: ebf.recognition.update_sampled(belief, lik, 10_000, np.random.default_rng(1)), 3 if quick else 10)
    ex_ms = _best(lambda: ebf.recognition.update_exact(belief, lik), 3 if quick else 10)
    rows.append(_row("importance-sampling inference update (Fig. 5.3)", f"|Θ|=10, K=10000, prior {len(belief)} focal sets", is_ms, 50,
                     "exact update (ebf.gbt_posterior)", ex_ms, note="quantized prior samples, compatible_sample, MassFunction output"))

    # BelMax LP, d = 6
    counts6 = np.array([5, 3, 0, 2, 7, 1])
    bm = _best(lambda: ebf.recognition.belmax(ebf.Frame("abcdef"), counts6, alpha=0.5), repeat + 1)
    rows.append(_row("BelMax exact LP (HiGHS)", "d=6 (63 variables, 62 constraints)", bm, note="Eq. 5.30-5.33"))

    # BelMax* and MCD*, d = 100
    counts100 = rng.integers(0, 20, 100)
    F100 = ebf.Frame(range(100))
    rows.append(_row("BelMax* mass function", "d=100 (5050 interval focal sets)",
                     _best(lambda: ebf.recognition.belmax_ordered(F100, counts100, alpha=0.5), repeat + 1), note="Eq. 5.34-5.35"))
    rows.append(_row("MCD* mass function", "d=100", _best(lambda: ebf.recognition.mcd_approx(F100, counts100, alpha=0.5), repeat + 1),
                     note="Eq. 5.42, 5.39"))
    batch = rng.integers(0, 20, (10, 50, 100))
    rows.append(_row("BelMax* singleton plausibilities, batched", "10x50 rows of d=100 (a Sect. 5.5 model)",
                     _best(lambda: ebf.recognition.singleton_plausibilities("belmax_ordered", batch, alpha=0.5), repeat + 1),
                     note="O(d) per row via the telescoped sum"))
    rows.append(_row("MCD* singleton plausibilities, batched", "10x50 rows of d=100",
                     _best(lambda: ebf.recognition.singleton_plausibilities("mcd_approx", batch, alpha=0.5), repeat + 1), note="O(d^2) per row"))
    return rows


if __name__ == "__main__":
    import sys
    for r in run(quick="--quick" in sys.argv):
        print(f"{r['benchmark']:<55} {r['size']:<55} {r['time_ms']:>10.2f} ms  target {r['target']}  met {r['met']}  "
              f"ratio {r['ratio']}  {r['note']}")
