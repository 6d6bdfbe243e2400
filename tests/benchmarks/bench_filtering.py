"""Chapter 3 speed targets (issue §5): the evidential particle filter and exact evidential filtering.

``run(quick)`` returns rows for tests/benchmarks/run.py:

* one EPF update (prediction + correction) on the artificial model of Sect. 3.5, |Θ| = 100, K = 1000,
  target ≤ 20 ms;
* one bearings-only tracking step (Sect. 3.6), 40 000 states, K = 100, target ≤ 50 ms (steady state;
  the first step from the vacuous prior, where every sample is all of Θ, is reported separately);
* one exact evidential update (Eq. 3.6–3.10 in product form), |Θ| = 16, target ≤ 2 s;
* PyDS (py-dempster-shafer): its Monte-Carlo ``markov`` + ``combine_gbt`` on the same artificial model
  as the EPF row, as a ratio, if the PyDS venv at tests/benchmarks/.pyds-venv exists. The worker also
  checks PyDS's *deterministic* ``markov`` against ebf's exact prediction and reports what it sees.

Times are medians of repeated runs (wall clock, this machine, other jobs possibly running).
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import ebf
from data_generators import artificial, tracking

GROUP = "Chapter 3: filtering"
HERE = Path(__file__).resolve().parent
PYDS_PYTHON = HERE / ".pyds-venv" / "bin" / "python"


def _row(benchmark, size, time_ms, target_ms=None, baseline=None, ratio=None, note=""):
    return {
        "group": GROUP,
        "benchmark": benchmark,
        "size": size,
        "time_ms": None if time_ms is None else float(time_ms),
        "target": None if target_ms is None else f"≤ {target_ms:g} ms",
        "met": None if target_ms is None or time_ms is None else bool(time_ms <= target_ms),
        "baseline": baseline,
        "ratio": ratio,
        "note": note,
    }


def _median_ms(fn, reps: int) -> tuple[float, str]:
    """Median wall time in ms, and a note with the best time and the load (the machine may be shared)."""
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    return statistics.median(times) * 1e3, f"median of {reps}, best {min(times) * 1e3:.1f} ms, load {load:.1f}"


def _artificial_epf_setup(n=100, K=1000, seed=0):
    rng = np.random.default_rng(seed)
    tr = artificial.focal_set_transition(n)
    run = artificial.simulate(n, 60, np.random.default_rng(seed + 1))
    liks = run.likelihoods()
    X = ebf.vacuous_samples(K, n)
    for lik in liks[:10]:  # reach the steady state (samples of ~40 elements)
        X = ebf.filtering.epf_update(X, tr, lik, rng)
    return rng, tr, liks, X


def bench_epf_update(quick: bool) -> dict:
    rng, tr, liks, X = _artificial_epf_setup()
    state = {"X": X, "t": 10}

    def step():
        state["X"] = ebf.filtering.epf_update(state["X"], tr, liks[state["t"] % len(liks)], rng)
        state["t"] += 1

    ms, timing = _median_ms(step, 20 if quick else 50)
    return _row("EPF update (prediction + correction), artificial model Eq. 3.45-3.46", "|Θ| = 100, K = 1000", ms, 20,
                note=f"FocalSetTransition (general interface), multinomial resampling; {timing}")


def bench_tracking(quick: bool) -> list[dict]:
    run = tracking.simulate(np.random.default_rng(1), steps=100, pi_r=0.1)
    rng = np.random.default_rng(2)
    for t in range(run.steps):
        run.likelihood(t)  # the likelihood maps (Eq. 3.52) are data, computed before timing
    X = ebf.vacuous_samples(100, run.shape)
    t0 = time.perf_counter()
    X = ebf.filtering.epf_update(X, tracking.evidential_transition, run.likelihood(0), rng)
    first_ms = (time.perf_counter() - t0) * 1e3
    state = {"X": X, "t": 1}

    def step():
        state["X"] = ebf.filtering.epf_update(state["X"], tracking.evidential_transition, run.likelihood(state["t"]), rng)
        state["t"] += 1

    for _ in range(4):
        step()
    ms, timing = _median_ms(step, 20 if quick else 60)
    return [
        _row("EPF bearings-only tracking step (Sect. 3.6)", "40 000 states, K = 100", ms, 50,
             note=f"steady state (t = 6..); set-valued transition (Eq. 3.51 as a grid dilation) + correction; {timing}"),
        _row("EPF tracking: first step from the vacuous prior", "40 000 states, K = 100", first_ms,
             note="one run (no repetition possible from the same state); every proposal is all of Θ (4·10^6 members); no target"),
    ]


def bench_exact(quick: bool) -> list[dict]:
    rows = []
    for n, target in ((10, None), (16, 2000)):
        models = artificial.transition_models(n)
        F = artificial.frame(n)
        lik = artificial.likelihood(0, n)
        prior = ebf.filtering.exact_correct(ebf.MassFunction.vacuous(F, exact=False), lik)  # dense: 2^n − 1 focal sets
        ms, timing = _median_ms(lambda: ebf.filtering.exact_update(prior, models, artificial.likelihood(1, n)),
                                1 if (quick and n == 16) else 3)
        rows.append(_row("Exact evidential update (b-product prediction + q-form correction)", f"|Θ| = {n}", ms, target,
                         note=f"prior with {len(prior)} focal sets; the thesis stopped exact filtering at |Θ| = 10; {timing}"))
    return rows


_PYDS_WORKER = r'''
import json, random, statistics, sys, time
from importlib import metadata
from pyds import MassFunction
cfg = json.loads(sys.argv[1])
n, K, reps = cfg["n"], cfg["K"], cfg["reps"]
random.seed(0)
full = tuple(range(n))
def tm(e, k=None):
    if k is None:
        return MassFunction({(e,): 0.6, full: 0.4})
    return [(e,) if random.random() < 0.6 else full for _ in range(k)]
def lik(z):
    return [(i, 1.0 if i == z else 0.4) for i in range(n)]
m = MassFunction({full: 1.0})
for t in range(10):
    m = m.markov(tm, sample_count=K).combine_gbt(lik(t % n), sample_count=K)
times = []
for t in range(reps):
    t0 = time.perf_counter()
    m = m.markov(tm, sample_count=K).combine_gbt(lik((3 * t) % n), sample_count=K)
    times.append(time.perf_counter() - t0)
# the deterministic path on a 4-element frame, to compare with ebf's exact prediction
small = (0, 1, 2, 3)
tm4 = lambda e: MassFunction({(e,): 0.6, small: 0.4})
prior = MassFunction({(0, 1): 0.5, (2,): 0.25, small: 0.25})
det = {"".join(map(str, sorted(h))): v for h, v in prior.markov(tm4).items()}
print(json.dumps({"median_ms": statistics.median(times) * 1e3, "version": metadata.version("py-dempster-shafer"),
                  "python": sys.version.split()[0], "deterministic": det}))
'''


def bench_pyds(quick: bool, ours_ms: float) -> list[dict]:
    if not PYDS_PYTHON.exists():
        return [_row("PyDS markov + combine_gbt (Monte-Carlo)", "|Θ| = 100, K = 1000", None,
                     note="skipped: no PyDS venv at tests/benchmarks/.pyds-venv (bench_core.py creates it)")]
    cfg = json.dumps({"n": 100, "K": 1000, "reps": 5 if quick else 20})
    try:
        out = subprocess.run([str(PYDS_PYTHON), "-c", _PYDS_WORKER, cfg], capture_output=True, text=True, timeout=600,
                             check=True, cwd=tempfile.gettempdir())
        res = json.loads(out.stdout.strip().splitlines()[-1])
    except (subprocess.SubprocessError, json.JSONDecodeError, IndexError) as exc:
        return [_row("PyDS markov + combine_gbt (Monte-Carlo)", "|Θ| = 100, K = 1000", None,
                     note=f"skipped: the PyDS worker failed ({type(exc).__name__})")]
    # ebf's exact prediction of the same small case
    F = ebf.Frame("0123")
    models = [ebf.MassFunction(F, {1 << i: 0.6, F.full: 0.4}) for i in range(4)]
    exact = ebf.filtering.exact_predict(ebf.MassFunction(F, {0b0011: 0.5, 0b0100: 0.25, F.full: 0.25}), models)
    det = res["deterministic"]
    total = sum(det.values())
    wrong = abs(total - 1) > 1e-9 or any(abs(det.get("".join(sorted(A)), 0.0) - float(v)) > 1e-9 for A, v in exact.items())
    det_note = (f"PyDS's deterministic markov is wrong here (Python {res['python']}): its masses sum to {total:.2f} "
                "(the disjunctive `predicted |= ...` on a dict subclass runs dict's in-place union on Python >= 3.9)"
                if wrong else f"PyDS's deterministic markov agrees with ebf.filtering.exact_predict (Python {res['python']})")
    return [_row("PyDS markov + combine_gbt (Monte-Carlo), same model as the EPF row", "|Θ| = 100, K = 1000",
                 res["median_ms"], baseline=f"py-dempster-shafer {res['version']}", ratio=res["median_ms"] / ours_ms,
                 note=f"median of {5 if quick else 20} updates after 10 warm-up updates; ratio = PyDS time / ebf EPF time; {det_note}")]


def run(quick: bool = False) -> list[dict]:
    rows = [bench_epf_update(quick)]
    rows += bench_tracking(quick)
    rows += bench_exact(quick)
    rows += bench_pyds(quick, rows[0]["time_ms"])
    return rows


if __name__ == "__main__":
    quick = "--quick" in sys.argv
    for r in run(quick):
        status = "" if r["met"] is None else ("met" if r["met"] else "NOT MET")
        ratio = "" if r["ratio"] is None else f" ratio {r['ratio']:.1f}"
        t = float("nan") if r["time_ms"] is None else r["time_ms"]
        print(f"{r['benchmark']:<72} {r['size']:<24} {t:10.2f} ms {r['target'] or '':<10} {status:<8}{ratio}  {r['note']}")
