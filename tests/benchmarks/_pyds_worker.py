"""Time PyDS's Dempster combination on the benchmark inputs; run inside PyDS's own venv.

Usage (from bench_core.py, with the venv's python):

    python _pyds_worker.py CASES.json OUT.json

``CASES.json`` lists cases ``{"name", "npz", "n", "min_reps", "budget_s"}``; each ``npz`` file
holds ``masks1, masses1, masks2, masses2`` (focal sets as bitmasks over elements 0..n-1).
For every case this script builds two ``pyds.MassFunction`` objects (not timed), times
``m1.combine_conjunctive(m2)`` — PyDS's exact (non-sampled), normalized, i.e. Dempster's,
combination — and writes the times and the combined masses (as ``[mask, mass]`` pairs) to
``OUT.json``. It must not import ebf: PyDS runs here on its own.
"""

from __future__ import annotations

import json
import platform
import statistics
import sys
import time
from importlib import metadata

import numpy as np
from pyds import MassFunction


def _mass_function(masks: np.ndarray, masses: np.ndarray) -> MassFunction:
    return MassFunction({frozenset(i for i in range(int(k).bit_length()) if int(k) >> i & 1): float(v)
                         for k, v in zip(masks, masses)})


def _load(path: str) -> tuple[MassFunction, MassFunction]:
    data = np.load(path)
    return (_mass_function(data["masks1"], data["masses1"]), _mass_function(data["masks2"], data["masses2"]))


def _mask(hypothesis: frozenset) -> int:
    return sum(1 << i for i in hypothesis)


def main(cases_path: str, out_path: str) -> None:
    with open(cases_path) as fh:
        cases = json.load(fh)
    # warm-up of the interpreter and of PyDS's code paths on a small dense pair
    rng = np.random.default_rng(0)
    small = np.arange(1, 1 << 6)
    w1, w2 = rng.random(small.size), rng.random(small.size)
    _mass_function(small, w1 / w1.sum()).combine_conjunctive(_mass_function(small, w2 / w2.sum()))

    results = {"pyds_version": metadata.version("py-dempster-shafer"), "python": platform.python_version(), "cases": {}}
    for case in cases:
        m1, m2 = _load(case["npz"])
        times, combined = [], None
        start = time.perf_counter()
        while len(times) < case["min_reps"] or time.perf_counter() - start < case["budget_s"]:
            t0 = time.perf_counter()
            combined = m1.combine_conjunctive(m2)
            times.append(time.perf_counter() - t0)
        results["cases"][case["name"]] = {
            "median_ms": statistics.median(times) * 1e3,
            "best_ms": min(times) * 1e3,
            "reps": len(times),
            "result": [[_mask(h), v] for h, v in combined.items()],
        }
        print(f"  PyDS {case['name']}: {statistics.median(times):.3f} s (median of {len(times)})", file=sys.stderr, flush=True)
    with open(out_path, "w") as fh:
        json.dump(results, fh)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
