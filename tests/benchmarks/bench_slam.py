"""Chapter 4 benchmarks (issue §6): one evidential FastSLAM step and a whole experiment-2 run.

``run(quick)`` returns rows for tests/benchmarks/run.py. Targets: one step (prediction, weights, map
update, resampling) with K = 100 particles, a 267 × 200 map and 8 sonars in ≤ 60 ms; a full
experiment-2 run (world 2, 100 particles) in ≤ 10 minutes per rule; peak memory stated.
In quick mode the full run is *estimated* from a shorter one (time per step × number of scans).
"""

from __future__ import annotations

import time
import tracemalloc

import numpy as np

GROUP = "Chapter 4: SLAM"


def _row(benchmark, size, ms, target=None, met=None, note="", baseline=None, ratio=None):
    return {"group": GROUP, "benchmark": benchmark, "size": size, "time_ms": float(ms), "target": target,
            "met": met, "baseline": baseline, "ratio": ratio, "note": note}


def run(quick: bool = False) -> list[dict]:
    from data_generators import sonar_world as SW
    from ebf import slam as L

    rows = []
    sim = SW.simulate(2, seed=0)                      # world 2 on the thesis' 267 x 200 grid of 15 cm
    K = 100
    rules = ["conjunctive", "bayesian"] if quick else ["conjunctive", "dempster", "yager", "cautious", "bayesian"]
    for rule in rules:
        s = L.EvidentialFastSLAM(sim.grid, K, rule, np.random.default_rng(0), start=sim.poses[0], mounts=sim.mounts)
        n_warm, n_steps = 5, (20 if quick else 60)
        for i in range(n_warm):
            s.step(sim.controls_before(i), sim.scans[i])
        times = []
        for i in range(n_warm, n_warm + n_steps):
            t0 = time.perf_counter()
            s.step(sim.controls_before(i), sim.scans[i])
            times.append(time.perf_counter() - t0)
        # peak memory in a separate pass (tracemalloc slows numpy's allocations, so not while timing)
        tracemalloc.start()
        s2 = L.EvidentialFastSLAM(sim.grid, K, rule, np.random.default_rng(0), start=sim.poses[0], mounts=sim.mounts)
        for i in range(3):
            s2.step(sim.controls_before(i), sim.scans[i])
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        del s2
        step_ms = 1000 * float(np.median(times))
        rows.append(_row("SLAM step (predict, weights, update, resample)", f"K={K}, 267x200, 8 sonars, {rule}",
                         step_ms, "<= 60 ms", step_ms <= 60,
                         f"median of {n_steps} steps; peak traced memory {peak / 2**20:.0f} MiB "
                         f"(maps {s.maps.nbytes / 2**20:.0f} MiB); machine shared, timings vary"))
        n_scans = len(sim.scans)
        if quick:
            est_s = step_ms / 1000 * n_scans
            rows.append(_row("experiment-2 run (estimated)", f"K={K}, {n_scans} scans, {rule}", est_s * 1000,
                             "<= 10 min", est_s <= 600,
                             f"ESTIMATE: median step x {n_scans} scans (quick mode, not a full run)"))
        else:
            t0 = time.perf_counter()
            L.run_slam(sim, K, rule, np.random.default_rng(1))
            full = time.perf_counter() - t0
            rows.append(_row("experiment-2 run", f"K={K}, {n_scans} scans, {rule}", full * 1000, "<= 10 min",
                             full <= 600, "one full run, measured"))
    return rows


if __name__ == "__main__":
    import sys
    for r in run(quick="--quick" in sys.argv):
        print(f"{r['benchmark']:48s} {r['size']:40s} {r['time_ms']:10.1f} ms  target {r['target']}  met {r['met']}  {r['note']}")
