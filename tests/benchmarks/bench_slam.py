"""Chapter 4 benchmarks (issues 5 and 10): one evidential FastSLAM step, a whole experiment-2 run, the chapter.

Every filter here is the chapter's: the arc cause prior, resampling when ESS < K/2, and the
compiled correction step; a step's baseline is the numpy backend on the same steps.

``run(quick)`` returns rows for tests/benchmarks/run.py. Targets: one step (prediction, weights, map
update, resampling) with K = 100 particles, the thesis' 267 × 200 map of 15 cm cells and 8 sonars
in ≤ 20 ms (issue 10); a full experiment-2 run (world 2, about 2500 scans, 100 particles) in ≤ 10
minutes per rule; peak memory stated. With ``EBF_BENCH_CHAPTER=1`` it also executes the whole
Chapter 4 notebook with ``EBF_FULL=1`` (target ≤ 20 minutes, issue 10) and its quick run (< 1 min).

The machine is shared, so a step is timed many times and the row reports the best (the cost of
the step when it gets the CPU) with the median and the load average in the note. A full run is
measured in a fresh subprocess (so that its peak resident memory is its own); the quick mode
measures one rule fully and estimates the others from their median step time.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np

import ebf

GROUP = "Chapter 4: SLAM"
ROOT = Path(__file__).resolve().parents[2]
K = 100
RULES = ["conjunctive", "dempster", "yager", "cautious", "bayesian"]

# the child process of a full run: world 2 (seed 0), K = 100, rng seed 1; prints one JSON line
_FULL_RUN = """
import hashlib, json, resource, sys, time
import numpy as np
import ebf
from data_generators import sonar_world as SW

rule = sys.argv[1]
sim = SW.simulate(2, seed=0)
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
slam = {}
res = ebf.slam.run_slam(sim, 100, rule, np.random.default_rng(1), keep=slam,
                        sonar=ebf.slam.SonarModel(cause_prior="arc"), ess_threshold=0.5)
store = slam["filter"].store
print(json.dumps({"pool_mib": store.pool.nbytes / 2**20, "in_use_mib": store.nbytes_in_use / 2**20,"seconds": res.seconds, "scans": len(sim.scans), "mean_error": float(res.errors.mean()),
                  "final_error": float(res.errors[-1]), "tiles_copied": int(res.copies),
                  "rss_before_mib": before / 1024,
                  "trajectory_sha1": hashlib.sha1(res.estimates.tobytes() + res.path.tobytes()).hexdigest(),
                  "peak_rss_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
"""


def _row(benchmark, size, ms, target=None, met=None, note="", baseline=None, ratio=None):
    return {"group": GROUP, "benchmark": benchmark, "size": size, "time_ms": None if ms is None else float(ms),
            "target": target, "met": met, "baseline": baseline, "ratio": ratio, "note": note}


def _load() -> float:
    return float(open("/proc/loadavg").read().split()[0])


def _full_run(rule: str) -> dict:
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    t0 = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", _FULL_RUN, rule], cwd=ROOT, env=env, capture_output=True, text=True)
    if out.returncode != 0:
        raise RuntimeError(f"the full {rule} run failed:\n{out.stderr[-3000:]}")
    info = json.loads(out.stdout.strip().splitlines()[-1])
    info["wall_seconds"] = time.perf_counter() - t0
    return info


def run(quick: bool = False) -> list[dict]:
    from data_generators import sonar_world as SW


    rows = []
    sim = SW.simulate(2, seed=0)                      # world 2 on the thesis' 267 x 200 grid of 15 cm
    n_scans = len(sim.scans)
    rules = ["conjunctive", "cautious", "bayesian"] if quick else RULES
    n_warm, n_steps = 5, (30 if quick else 60)
    step_ms = {}
    sonar = ebf.slam.SonarModel(cause_prior="arc")    # the chapter's filter: arc prior, ESS < K/2 resampling

    def time_steps(rule, backend):
        s = ebf.slam.EvidentialFastSLAM(sim.grid, K, rule, np.random.default_rng(0), start=sim.poses[0],
                                        mounts=sim.mounts, sonar=sonar, ess_threshold=0.5, backend=backend)
        for i in range(n_warm):                   # the first steps also compile (numba) or load the cache
            s.step(sim.controls_before(i), sim.scans[i])
        times = []
        for i in range(n_warm, n_warm + n_steps):
            t0 = time.perf_counter()
            s.step(sim.controls_before(i), sim.scans[i])
            times.append(time.perf_counter() - t0)
        return s, 1000 * np.array(times)

    for rule in rules:
        load0 = _load()
        base, t_numpy = time_steps(rule, "numpy")
        s, times = time_steps(rule, "compiled")
        load1 = _load()
        best, med = float(np.min(times)), float(np.median(times))
        step_ms[rule] = med
        # memory of the step itself in a separate pass (tracemalloc slows numpy's allocations)
        tracemalloc.start()
        s.step(sim.controls_before(n_warm + n_steps), sim.scans[n_warm + n_steps])
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        rows.append(_row("SLAM step (predict, weights, update, resample)", f"K={K}, 267x200, 8 sonars, {rule}",
                         best, "<= 20 ms", best <= 20,
                         f"compiled backend (ebf.slam.compiled); best of {n_steps} steps (scans {n_warm}-"
                         f"{n_warm + n_steps - 1}) after {n_warm} warm-up steps; median {med:.1f} ms; baseline: the "
                         f"numpy backend on the same steps, best {t_numpy.min():.1f} ms, median "
                         f"{np.median(t_numpy):.1f} ms; load average {load0:.1f}-{load1:.1f} on 2 cores; "
                         f"temporaries of one step {peak / 2**20:.1f} MiB (tracemalloc peak); "
                         f"maps' tile pool {s.store.pool.nbytes / 2**20:.0f} MiB",
                         baseline="numpy backend, same steps", ratio=float(t_numpy.min() / best)))
    full_rules = ["conjunctive"] if quick else RULES
    sha = {}
    for rule in full_rules:
        info = _full_run(rule)
        secs = info["seconds"]
        sha[rule] = info["trajectory_sha1"]
        same = ""
        if rule == "dempster" and "conjunctive" in sha:   # thesis footnote 6, at full scale
            same = ("; the same estimated trajectory and path as the conjunctive run, bit for bit"
                    if sha[rule] == sha["conjunctive"] else "; NOT the same trajectory as the conjunctive run")
        rows.append(_row("experiment-2 run", f"K={K}, {info['scans']} scans, {rule}", 1000 * secs, "<= 10 min",
                         secs <= 600,
                         f"one full run in a fresh process ({1000 * secs / info['scans']:.1f} ms per scan); "
                         f"mean position error {info['mean_error']:.2f} m, final {info['final_error']:.2f} m; "
                         f"{info['tiles_copied']} tiles of 8x8 cells copied on write; the maps' tile pool ends at "
                         f"{info['pool_mib']:.0f} MiB ({info['in_use_mib']:.0f} MiB in use; {K} dense float64 maps "
                         f"would take {K * sim.grid.n_cells * 32 / 2**20:.0f} MiB); peak resident memory "
                         f"{info['peak_rss_mib']:.0f} MiB ({info['rss_before_mib']:.0f} MiB before the filter "
                         f"started: Python, numpy, the simulated run); load average {_load():.1f} at the end{same}"))
    for rule in rules:
        if rule in full_rules:
            continue
        est_s = step_ms[rule] / 1000 * n_scans
        rows.append(_row("experiment-2 run (estimated)", f"K={K}, {n_scans} scans, {rule}", est_s * 1000,
                         "<= 10 min", est_s <= 600,
                         f"ESTIMATE: median step x {n_scans} scans (quick mode; the full mode runs every rule)"))
    if os.environ.get("EBF_BENCH_CHAPTER") == "1":
        for full in (False, True):
            secs = _chapter_seconds(full)
            limit = 1200 if full else 60
            rows.append(_row("Chapter 4 notebook", "EBF_FULL=1" if full else "quick run", 1000 * secs,
                             f"<= {limit // 60} min", secs <= limit,
                             f"jupytext -> nbconvert --execute, wall time (executed notebook kept in _build/benchmarks/); "
                             f"load average {_load():.1f} at the end"))
    return rows


def _chapter_seconds(full: bool) -> float:
    """Wall time of executing book/04_evidential_slam.md as a notebook (quick or EBF_FULL=1).

    The executed notebook is kept, for reading its outputs, in
    ``_build/benchmarks/04_evidential_slam.quick.ipynb`` or ``.full.ipynb``.
    """
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    env["EBF_FULL"] = "1" if full else "0"
    bindir = Path(sys.executable).parent
    out_dir = ROOT / "_build" / "benchmarks"
    out_dir.mkdir(parents=True, exist_ok=True)
    nb = out_dir / f"04_evidential_slam.{'full' if full else 'quick'}.ipynb"
    subprocess.run([str(bindir / "jupytext"), "--to", "ipynb", "-o", str(nb), str(ROOT / "book" / "04_evidential_slam.md")],
                   check=True, capture_output=True)
    t0 = time.perf_counter()
    out = subprocess.run([str(bindir / "jupyter-nbconvert"), "--to", "notebook", "--execute", "--inplace",
                          "--ExecutePreprocessor.timeout=-1", str(nb)], cwd=ROOT / "book", env=env,
                         capture_output=True, text=True)
    if out.returncode != 0:
        raise RuntimeError(f"chapter 4 failed (EBF_FULL={env['EBF_FULL']}):\n{out.stderr[-3000:]}")
    return time.perf_counter() - t0


if __name__ == "__main__":
    for r in run(quick="--quick" in sys.argv):
        print(f"{r['benchmark']:48s} {r['size']:40s} {r['time_ms']:10.1f} ms  target {r['target']}  met {r['met']}  {r['note']}")
