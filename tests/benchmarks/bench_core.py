"""Speed of the ebf core: exact (non-sampled) float Dempster combination, dense and sparse.

Run it through the runner, ``python tests/benchmarks/run.py [--only core] [--quick]``.

Inputs (seeded, rebuilt identically on every run):

* dense — two mass functions on a frame of n elements with *every* non-empty subset focal
  (2^n − 1 focal sets) and uniform random masses, n = 10, 12, 14, 16, 20;
* sparse — two mass functions with 200 random distinct non-empty focal sets each on a frame
  of 20 elements.

Compared implementations: ``ebf.dempster`` (the public rule, which picks the commonality form
Eq. 2.36–2.40 for dense inputs and the pairwise mass form Eq. 2.30–2.32 for sparse ones),
``ebf.dempster_by_masses`` (ebf's definitional pairwise form) where it fits in memory and
time, and PyDS (PyPI ``py-dempster-shafer``, ``MassFunction.combine_conjunctive``, exact and
normalized), installed into its own virtual environment ``tests/benchmarks/.pyds-venv`` and
timed in a subprocess there on the same inputs (written to a temporary file).

Targets (from the project's issue, for this 2-core machine): n = 14 ≤ 1 ms; n = 20 ≤ 150 ms
and ≤ 100 MB peak memory (tracemalloc, in a fresh subprocess, for the combination alone);
≥ 10^4 × faster than PyDS at n = 12; sparse ≥ 10 × faster than PyDS.

``python tests/benchmarks/bench_core.py --peak FILE.npz`` is the memory probe used by ``run``.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
VENV = HERE / ".pyds-venv"
WORKER = HERE / "_pyds_worker.py"

DENSE_SIZES = (10, 12, 14, 16, 20)
SPARSE_N, SPARSE_FOCAL = 20, 200
BY_MASSES_MAX_N = 12   # 4095² ≈ 1.7·10^7 pairs (~0.7 GB of temporaries); n = 14: 2.7·10^8 pairs, ~11 GB
PYDS_MAX_N = 12        # PyDS loops over pairs in Python: ~20 s at n = 12, ~6 min at n = 14

GROUP_DENSE = "Dempster's rule, dense float mass functions (all 2^n − 1 focal sets, random masses)"
GROUP_SPARSE = f"Dempster's rule, sparse float mass functions ({SPARSE_FOCAL} random focal sets each, |Θ| = {SPARSE_N})"
GROUP_BLOCKS = "Dense building blocks, n = 20 (float)"


# -- inputs ---------------------------------------------------------------------------------------

def dense_inputs(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """masks1, masses1, masks2, masses2 of two dense random mass functions on n elements."""
    rng = np.random.default_rng(1000 + n)
    masks = np.arange(1, 1 << n, dtype=np.int64)
    w1, w2 = rng.random(masks.size), rng.random(masks.size)
    return masks, w1 / w1.sum(), masks.copy(), w2 / w2.sum()


def sparse_inputs() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(2000)
    out = []
    for _ in range(2):
        masks = rng.choice((1 << SPARSE_N) - 1, size=SPARSE_FOCAL, replace=False).astype(np.int64) + 1
        w = rng.random(SPARSE_FOCAL)
        out += [masks, w / w.sum()]
    return tuple(out)


def _mass_functions(n, masks1, masses1, masks2, masses2):
    import ebf

    frame = ebf.Frame(range(n))
    return (ebf.MassFunction.from_arrays(frame, masks1, masses1), ebf.MassFunction.from_arrays(frame, masks2, masses2))


# -- timing ---------------------------------------------------------------------------------------

def time_call(fn, quick: bool, min_reps: int = 5) -> dict:
    """One warm-up call, then repetitions until ``min_reps`` and a time budget are both reached.

    Rows report the *best* repetition: the machine is shared, and the minimum is the estimate
    least disturbed by other processes (the median goes into the note).
    """
    budget = 0.25 if quick else 1.0
    t0 = time.perf_counter()
    fn()
    warm = time.perf_counter() - t0
    if warm > budget:  # slow calls (seconds each): a few repetitions are plenty
        min_reps = 1 if quick else 3
    times, cpu, start = [], [], time.perf_counter()
    while len(times) < min_reps or (time.perf_counter() - start < budget and len(times) < 10_000):
        c0, t0 = time.thread_time(), time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
        cpu.append(time.thread_time() - c0)
    return {"median_ms": statistics.median(times) * 1e3, "best_ms": min(times) * 1e3, "reps": len(times),
            "cpu_best_ms": min(cpu) * 1e3}


def _timing_note(t: dict) -> str:
    # CPU time of this thread excludes the time other jobs held the CPU: a hint on a busy machine
    return (f"best of {t['reps']} after a warm-up (median {_fmt_ms(t['median_ms'])}, "
            f"best CPU time {_fmt_ms(t['cpu_best_ms'])})")


def _fmt_ms(ms: float) -> str:
    if ms < 1:
        return f"{ms:.3f} ms"
    if ms < 1000:
        return f"{ms:.3g} ms"
    return f"{ms / 1000:.3g} s"


def _max_diff(a: dict, b: dict) -> float:
    keys = set(a) | set(b)
    return max((abs(a.get(k, 0.0) - b.get(k, 0.0)) for k in keys), default=0.0)


def _row(group, benchmark, size, time_ms, *, target=None, met=None, baseline=None, ratio=None, note=""):
    return {"group": group, "benchmark": benchmark, "size": size, "time_ms": time_ms, "target": target,
            "met": met, "baseline": baseline, "ratio": ratio, "note": note}


def _log(msg: str) -> None:
    print(f"[bench_core] {msg}", file=sys.stderr, flush=True)


# -- PyDS in its own virtual environment -------------------------------------------------------------

def pyds_python() -> tuple[Path | None, str]:
    """The venv's python with PyDS importable (creating the venv if needed), or None and why not."""
    py = VENV / "bin" / "python"

    def importable() -> subprocess.CompletedProcess:
        return subprocess.run([str(py), "-c", "import pyds, numpy"], capture_output=True, text=True, timeout=120)

    try:
        if py.exists() and importable().returncode == 0:
            return py, ""
        _log(f"installing PyDS into {VENV} (python -m venv; pip install py-dempster-shafer numpy scipy)")
        steps = [[sys.executable, "-m", "venv", str(VENV)],
                 [str(py), "-m", "pip", "install", "--quiet", "--disable-pip-version-check",
                  "py-dempster-shafer", "numpy", "scipy"]]
        for cmd in steps:
            proc = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
            if proc.returncode != 0:
                return None, f"`{' '.join(cmd[-3:])}` failed: {_last_line(proc.stderr or proc.stdout)}"
        proc = importable()
        if proc.returncode != 0:
            return None, f"`import pyds` fails in the venv: {_last_line(proc.stderr)}"
        return py, ""
    except (OSError, subprocess.SubprocessError) as exc:
        return None, f"could not set up the PyDS venv: {exc}"


def _last_line(text: str) -> str:
    lines = [ln.strip() for ln in (text or "").strip().splitlines() if ln.strip()]
    return lines[-1] if lines else "(no output)"


def run_pyds(cases: list[dict], tmp: Path) -> tuple[dict | None, str]:
    """Time PyDS on ``cases`` in the venv; ``(results, "")`` or ``(None, reason)``."""
    py, why = pyds_python()
    if py is None:
        return None, why
    cases_file, out_file = tmp / "pyds_cases.json", tmp / "pyds_out.json"
    cases_file.write_text(json.dumps(cases))
    proc = subprocess.run([str(py), str(WORKER), str(cases_file), str(out_file)], stdout=subprocess.PIPE,
                          stderr=None, text=True, timeout=3600)  # progress lines pass through to our stderr
    if proc.returncode != 0 or not out_file.exists():
        return None, f"the PyDS worker crashed (exit status {proc.returncode}); see the traceback above"
    return json.loads(out_file.read_text()), ""


# -- memory probe (run as a subprocess) --------------------------------------------------------------

def peak_probe(npz: str) -> dict:
    """Peak memory of one ebf.dempster call on the inputs in ``npz``, in this (fresh) process."""
    import ebf

    data = np.load(npz)
    n = int(data["n"])
    m1, m2 = _mass_functions(n, data["masks1"], data["masses1"], data["masks2"], data["masses2"])
    ebf.dempster(m1, m2)  # warm-up: lazy imports and caches do not count
    tracemalloc.start()
    t0 = time.perf_counter()
    result = ebf.dempster(m1, m2)
    elapsed = time.perf_counter() - t0
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    inputs = sum(a.nbytes for a in (m1.masks, m1.masses, m2.masks, m2.masses))
    output = result.masks.nbytes + result.masses.nbytes
    return {"peak_mb": peak / 2**20, "time_ms": elapsed * 1e3, "inputs_mb": inputs / 2**20, "output_mb": output / 2**20,
            "hwm_mb": _vm_hwm_mb()}


def _vm_hwm_mb() -> float | None:
    """This process's peak resident set (VmHWM). Not ru_maxrss: on Linux that can carry over the
    parent's peak through fork + exec."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024
    except OSError:
        pass
    return None


def _peak_in_subprocess(npz: Path) -> dict:
    proc = subprocess.run([sys.executable, str(Path(__file__).resolve()), "--peak", str(npz)],
                          capture_output=True, text=True, timeout=600)
    if proc.returncode != 0:
        raise RuntimeError(f"memory probe failed: {proc.stderr.strip()}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


# -- the benchmark ------------------------------------------------------------------------------------

def run(quick: bool = False) -> list[dict]:
    """All rows of this module (see tests/benchmarks/README.md for the row format)."""
    import ebf
    from ebf import rules

    with tempfile.TemporaryDirectory(prefix="ebf-bench-") as tmpdir:
        tmp = Path(tmpdir)
        pyds_cases, ebf_time, ebf_result = [], {}, {}

        # ---- dense: ebf.dempster and its definitional form ----
        dense_rows = []
        for n in DENSE_SIZES:
            arrays = dense_inputs(n)
            np.savez(tmp / f"dense{n}.npz", n=n, masks1=arrays[0], masses1=arrays[1], masks2=arrays[2], masses2=arrays[3])
            m1, m2 = _mass_functions(n, *arrays)
            _log(f"dense n={n}: ebf.dempster")
            t = time_call(lambda: ebf.dempster(m1, m2), quick)
            result = ebf.dempster(m1, m2)
            ebf_time[f"dense{n}"], ebf_result[f"dense{n}"] = t["best_ms"], result.to_dict()
            form = "dense commonality form" if rules._dense_is_cheaper((m1, m2)) else "pairwise mass form"
            target = {14: "≤ 1 ms", 20: "≤ 150 ms"}.get(n)
            met = None if target is None else t["best_ms"] <= (1.0 if n == 14 else 150.0)
            note = f"{form} chosen; {len(result)} focal sets out; {_timing_note(t)}"
            row = _row(GROUP_DENSE, "ebf.dempster", f"n = {n}", t["best_ms"], target=target, met=met, note=note)
            dense_rows.append(row)

            if n <= BY_MASSES_MAX_N and not (quick and n > 10):
                _log(f"dense n={n}: ebf.dempster_by_masses")
                tb = time_call(lambda: ebf.dempster_by_masses(m1, m2), quick)
                diff = _max_diff(ebf.dempster_by_masses(m1, m2).to_dict(), ebf_result[f"dense{n}"])
                dense_rows.append(_row(GROUP_DENSE, "ebf.dempster_by_masses", f"n = {n}", tb["best_ms"],
                                       baseline="ebf.dempster", ratio=tb["best_ms"] / t["best_ms"],
                                       note=f"{(len(m1) * len(m2)):.3g} pairs; max |Δm| vs ebf.dempster {diff:.1e}; "
                                            + _timing_note(tb)))
            if n <= PYDS_MAX_N and not (quick and n > 10):
                pyds_cases.append({"name": f"dense{n}", "npz": str(tmp / f"dense{n}.npz"), "n": n,
                                   "min_reps": 1 if quick else 3, "budget_s": 0.0 if n > 10 else (1.0 if quick else 5.0)})
            del m1, m2, result

        # ---- dense n = 20: peak memory in a fresh process ----
        _log("dense n=20: peak memory probe (subprocess)")
        probe = _peak_in_subprocess(tmp / "dense20.npz")
        peak_row = _row(GROUP_DENSE, "ebf.dempster, peak memory", "n = 20", None, target="≤ 100 MB peak",
                        met=probe["peak_mb"] <= 100.0,
                        note=(f"**{probe['peak_mb']:.1f} MB** peak of the memory allocated during one call (tracemalloc, "
                              f"in a fresh process, after a warm-up call), the {probe['output_mb']:.0f} MB result "
                              f"included; the {probe['inputs_mb']:.0f} MB of inputs existed before and are not "
                              f"counted; peak resident set of the whole probe process (Python, numpy, inputs, "
                              f"warm-up) {probe['hwm_mb']:.0f} MB; that traced call took {_fmt_ms(probe['time_ms'])}"))

        # ---- sparse ----
        arrays = sparse_inputs()
        np.savez(tmp / "sparse.npz", n=SPARSE_N, masks1=arrays[0], masses1=arrays[1], masks2=arrays[2], masses2=arrays[3])
        pyds_cases.append({"name": "sparse", "npz": str(tmp / "sparse.npz"), "n": SPARSE_N, "min_reps": 5,
                           "budget_s": 0.5 if quick else 2.0})
        s1, s2 = _mass_functions(SPARSE_N, *arrays)
        _log("sparse: ebf.dempster, ebf.dempster_by_masses, ebf.dempster_by_commonalities")
        ts = time_call(lambda: ebf.dempster(s1, s2), quick)
        sparse_result = ebf.dempster(s1, s2)
        ebf_time["sparse"], ebf_result["sparse"] = ts["best_ms"], sparse_result.to_dict()
        dense_chosen = rules._dense_is_cheaper((s1, s2))
        by_masses = ebf.dempster_by_masses(s1, s2)
        same = by_masses == sparse_result
        sparse_rows = [_row(GROUP_SPARSE, "ebf.dempster", f"n = {SPARSE_N}, 2 × {SPARSE_FOCAL} focal sets", ts["best_ms"],
                            note=(f"{'dense commonality' if dense_chosen else 'pairwise mass'} form chosen "
                                  f"(result {'identical to' if same else 'DIFFERS from'} dempster_by_masses); "
                                  f"{len(sparse_result)} focal sets out; {_timing_note(ts)}"))]
        tb = time_call(lambda: ebf.dempster_by_masses(s1, s2), quick)
        sparse_rows.append(_row(GROUP_SPARSE, "ebf.dempster_by_masses", f"n = {SPARSE_N}, 2 × {SPARSE_FOCAL} focal sets",
                                tb["best_ms"], baseline="ebf.dempster", ratio=tb["best_ms"] / ts["best_ms"],
                                note=_timing_note(tb)))
        tc = time_call(lambda: ebf.dempster_by_commonalities(s1, s2), quick)
        diff = _max_diff(ebf.dempster_by_commonalities(s1, s2).to_dict(), ebf_result["sparse"])
        sparse_rows.append(_row(GROUP_SPARSE, "ebf.dempster_by_commonalities", f"n = {SPARSE_N}, 2 × {SPARSE_FOCAL} focal sets",
                                tc["best_ms"], baseline="ebf.dempster", ratio=tc["best_ms"] / ts["best_ms"],
                                note=f"the dense form on 2^{SPARSE_N} entries, for contrast; max |Δm| vs ebf.dempster "
                                     f"{diff:.1e}; " + _timing_note(tc)))
        del s1, s2, by_masses

        # ---- dense building blocks at n = 20 ----
        block_rows = []
        m1, _ = _mass_functions(20, *dense_inputs(20))
        q = m1.to_dense("q")
        from ebf import transforms as T
        for name, fn, what in [
            ("MassFunction.to_dense('q')", lambda: m1.to_dense("q"), "m → q: block copy + superset zeta (Eq. 2.17), n passes"),
            ("transforms.superset_mobius", lambda: T.superset_mobius(q), "q → m (Eq. 2.18), public copying form"),
            ("MassFunction.from_dense(q, 'q')", lambda: ebf.MassFunction.from_dense(m1.frame, q, "q"),
             "copy + superset Möbius + zero-noise filter + validation"),
        ]:
            _log(f"building block: {name}")
            tt = time_call(fn, quick)
            block_rows.append(_row(GROUP_BLOCKS, name, "n = 20", tt["best_ms"], note=f"{what}; {_timing_note(tt)}"))
        del m1, q

        # ---- PyDS, in its own venv, on the same inputs ----
        _log("PyDS: " + ", ".join(c["name"] for c in pyds_cases))
        pyds, why = run_pyds(pyds_cases, tmp)

    pyds_rows_dense, pyds_rows_sparse = [], []
    for case in pyds_cases:
        name = case["name"]
        group = GROUP_SPARSE if name == "sparse" else GROUP_DENSE
        size = f"n = {SPARSE_N}, 2 × {SPARSE_FOCAL} focal sets" if name == "sparse" else f"n = {case['n']}"
        goal = {"sparse": 10.0, f"dense{PYDS_MAX_N}": 1e4}.get(name)
        target = None if goal is None else f"ebf.dempster ≥ {goal:,.0f}× faster"
        if pyds is None:
            row = _row(group, "PyDS combine_conjunctive", size, None, target=target, met=None,
                       note=f"not run: {why}")
        else:
            res = pyds["cases"][name]
            ratio = res["best_ms"] / ebf_time[name]
            diff = _max_diff({int(k): v for k, v in res["result"]}, ebf_result[name])
            row = _row(group, "PyDS combine_conjunctive", size, res["best_ms"], target=target,
                       met=None if goal is None else ratio >= goal, baseline="ebf.dempster", ratio=ratio,
                       note=(f"PyDS {pyds['pyds_version']} on Python {pyds['python']} (own venv, subprocess); "
                             f"max |Δm| vs ebf.dempster {diff:.1e}; best of {res['reps']} after a warm-up "
                             f"(median {_fmt_ms(res['median_ms'])})"))
        (pyds_rows_sparse if name == "sparse" else pyds_rows_dense).append(row)
    skipped = "n ≥ 12" if quick else "n ≥ 14"
    pyds_rows_dense.append(_row(GROUP_DENSE, "PyDS combine_conjunctive", skipped, None,
                                note="not run: PyDS loops over all |F1|·|F2| pairs in Python (≈ 2.7·10^8 at n = 14, "
                                     "minutes per call)" + ("; n = 12 skipped with --quick" if quick else "")))
    pyds_rows_dense.append(_row(GROUP_DENSE, "ebf.dempster_by_masses", "n ≥ 14" if not quick else "n ≥ 12", None,
                                note="not run: at n = 14 its 2.7·10^8 pairs need about 11 GB of int64/float64 "
                                     "pair arrays (mask, mass, sort key, order, sorted masses)"
                                     + (" (n = 12 skipped with --quick)" if quick else "")))

    # order: per size, ebf first, then its baselines; then the notes on what was not run
    def size_key(r):
        s = r["size"]
        return int(s.split("=")[1].split(",")[0]) if s.startswith("n = ") else 99

    dense_all = sorted(dense_rows + [r for r in pyds_rows_dense if r["time_ms"] is not None], key=size_key)
    dense_all.append(peak_row)
    dense_all += [r for r in pyds_rows_dense if r["time_ms"] is None]
    rows = dense_all + sparse_rows + pyds_rows_sparse + block_rows
    return rows


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--peak":
        print(json.dumps(peak_probe(sys.argv[2])))
    else:
        sys.exit("usage: python tests/benchmarks/run.py [--only core] [--quick]   "
                 "(bench_core.py --peak FILE.npz is the runner's memory probe)")
