"""Check other belief-function libraries against ebf's exact vectors and write the table.

    python -m conformance.run                     # every library of conformance/libraries.py
    python -m conformance.run --library pyds      # one (the others keep their committed rows)
    python -m conformance.run --no-install        # use the cached environments only

Each library is installed with pinned versions into its own cached virtual environment
(:mod:`conformance.venvs`); its adapter (``conformance/adapters/<name>_adapter.py``) runs in
that environment in a subprocess (:mod:`conformance.harness`), so the libraries never share
an interpreter with ebf or with each other. A watchdog gives every case ``--case-timeout``
seconds: a case that does not finish is recorded as a timeout, the subprocess is killed and
restarted after it. The address space of the subprocess is limited (``--memory-gb``), so a
library that tries to allocate a huge dense table fails with ``MemoryError`` instead of
taking the machine down.

The result is ``CONFORMANCE.json`` (every operation's counts, first failure, first error)
and ``CONFORMANCE.md`` (the same as tables) at the repository root.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import queue
import resource
import signal
import subprocess
import sys
import tempfile
import threading
import time
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
HARNESS = Path(__file__).resolve().parent / "harness.py"
ADAPTERS = Path(__file__).resolve().parent / "adapters"
VECTORS = ROOT / "tests" / "vectors"
CASE_TIMEOUT = 120.0  # generous: a loaded machine slows the LP-based cases (PyDS MCD) tenfold
STARTUP_TIMEOUT = 300.0
MEMORY_GB = 8.0


# -- running one adapter ---------------------------------------------------------------------------


def _limit_memory(gb: float):
    def apply():  # runs in the child before exec
        os.setsid()
        if gb > 0:
            limit = int(gb * 2**30)
            resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    return apply


def _reader(stream, out: queue.Queue) -> None:
    for line in stream:
        out.put(line)
    out.put(None)


def run_adapter(python: str, adapter: Path, vectors: Path = VECTORS, case_timeout: float = CASE_TIMEOUT,
                startup_timeout: float = STARTUP_TIMEOUT, memory_gb: float = MEMORY_GB, only: str = "",
                log=print) -> dict:
    """Run ``adapter`` over ``vectors`` with the interpreter ``python``; collect every case's outcome.

    Parameters
    ----------
    python : str
        Interpreter of the library's environment.
    adapter : Path
        The adapter module (a file; see conformance/README.md).
    vectors : Path
        Directory of the vector files.
    case_timeout, startup_timeout : float
        Seconds allowed for one case, and for starting up (importing the library).
    memory_gb : float
        Address-space limit of the subprocess (0: none).
    only : str
        Comma-separated operations to run (empty: all).

    Returns
    -------
    dict
        ``{"meta": {...} or None, "results": [case outcome, ...], "crash": message or None}``.
    """
    meta, results, crash = None, [], None
    skip: list[str] = []
    while True:
        with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as fh:
            fh.write("\n".join(skip))
            skip_file = fh.name
        cmd = [python, str(HARNESS), str(adapter), str(vectors), "--skip", skip_file]
        if only:
            cmd += ["--only", only]
        env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
        env.update({"PYTHONHASHSEED": "0", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "PYTHONWARNINGS": "ignore"})
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
                                preexec_fn=_limit_memory(memory_gb))
        lines: queue.Queue = queue.Queue()
        threading.Thread(target=_reader, args=(proc.stdout, lines), daemon=True).start()
        stderr_lines: list[str] = []
        threading.Thread(target=lambda: stderr_lines.extend(proc.stderr), daemon=True).start()
        current, deadline, finished = None, time.monotonic() + startup_timeout, False
        while True:
            try:
                line = lines.get(timeout=max(0.0, deadline - time.monotonic()))
            except queue.Empty:
                line = "TIMEOUT"
            if line == "TIMEOUT":
                _kill(proc)
                if current is None:
                    crash = f"no output within {startup_timeout:.0f} s of starting"
                    break
                case_id, _, variant = current.partition("@")
                results.append({"id": case_id, "operation": case_id.split("/")[1], "variant": variant,
                                "status": "error", "exception": "Timeout",
                                "message": f"no result within {case_timeout:.0f} s"})
                log(f"    timeout: {current}")
                skip.append(current)
                break
            if line is None:  # the subprocess ended
                proc.wait()
                if not finished:
                    err = "".join(stderr_lines)[-600:]
                    if current is not None:
                        case_id, _, variant = current.partition("@")
                        results.append({"id": case_id, "operation": case_id.split("/")[1], "variant": variant,
                                        "status": "error", "exception": f"Crash (exit {proc.returncode})",
                                        "message": err.strip().splitlines()[-1][:200] if err.strip() else ""})
                        log(f"    crash: {current} (exit {proc.returncode})")
                        skip.append(current)
                    else:
                        crash = f"exit {proc.returncode} before any case: {err.strip()}"
                        current = None
                break
            obj = json.loads(line)
            if "meta" in obj:
                meta = meta or obj["meta"]
                deadline = time.monotonic() + case_timeout
            elif "start" in obj:
                current = obj["start"]
                deadline = time.monotonic() + case_timeout
            elif "done" in obj:
                finished = True
            else:
                results.append(obj)
                skip.append(f"{obj['id']}@{obj['variant']}" if obj["variant"] else obj["id"])
                current = None
                deadline = time.monotonic() + case_timeout
        os.unlink(skip_file)
        if finished or crash or (line is None and current is None):
            break
    return {"meta": meta, "results": results, "crash": crash}


def _kill(proc: subprocess.Popen) -> None:
    try:
        os.killpg(proc.pid, signal.SIGKILL)  # the child is a session leader (setsid above)
    except ProcessLookupError:
        pass
    proc.wait()


# -- summarizing -----------------------------------------------------------------------------------


def vector_operations(vectors: Path = VECTORS) -> list[tuple[str, str, int]]:
    """Every operation in the vectors, in file order.

    Parameters
    ----------
    vectors : Path
        Directory of the vector files.

    Returns
    -------
    list of (str, str, int)
        (topic, operation, number of cases).
    """
    out, seen = [], {}
    for path in sorted(vectors.glob("*.json")):
        doc = json.loads(path.read_text(encoding="utf-8"))
        for case in doc["cases"]:
            key = (doc["topic"], case["operation"])
            if key not in seen:
                seen[key] = len(out)
                out.append([doc["topic"], case["operation"], 0])
            out[seen[key]][2] += 1
    return [tuple(x) for x in out]


def summarize(run: dict, operations: list[tuple[str, str, int]]) -> dict:
    """Per operation (and per variant of it): counts, status, first failure and first error.

    Parameters
    ----------
    run : dict
        The output of :func:`run_adapter`.
    operations : list of (str, str, int)
        :func:`vector_operations` of the vectors the adapter ran on.

    Returns
    -------
    dict
        ``{operation: {"status": "not provided"}}`` or ``{operation: {"status": worst, "variants":
        {variant or "-": {"cases", "passed", "failed", "errors", "na", "status", "first_failure",
        "failed_ids", "first_error", "error_types", "error_ids", "na_reasons", "max_deviation"}}}}``
        (the optional keys only when they apply). A variant's status is ``failed`` if any case
        failed, else ``error`` if any raised (or timed out, or crashed), else ``passed``, or ``n/a``
        if every case was outside the library's documented domain; the operation's is its worst.
    """
    provided = defaultdict(list)
    for name in (run["meta"] or {}).get("operations", []):
        op, _, variant = name.partition("@")
        provided[op].append(variant)
    by = defaultdict(list)
    for r in run["results"]:
        by[(r["operation"], r["variant"])].append(r)
    ops = {}
    for _topic, op, n_cases in operations:
        if op not in provided:
            ops[op] = {"status": "not provided"}
            continue
        variants = {}
        for variant in provided[op]:
            rs = sorted(by[(op, variant)], key=lambda r: r["id"])
            count = defaultdict(int)
            for r in rs:
                count[r["status"]] += 1
            entry = {"cases": n_cases, "passed": count["passed"], "failed": count["failed"],
                     "errors": count["error"], "na": count["na"]}
            devs = [r.get("max_dev", 0.0) for r in rs if r["status"] == "passed"]
            if devs:
                entry["max_deviation"] = max(devs)
            fails = [r for r in rs if r["status"] == "failed"]
            errs = [r for r in rs if r["status"] == "error"]
            nas = [r for r in rs if r["status"] == "na"]
            if fails:
                f = fails[0]
                entry["first_failure"] = {k: f[k] for k in ("id", "subset", "expected", "got") if k in f}
                entry["failed_ids"] = [r["id"] for r in fails]
                entry["failed_where_undefined"] = sum(1 for r in fails if r.get("undefined"))
            if errs:
                e = errs[0]
                entry["first_error"] = {k: e[k] for k in ("id", "exception", "message", "where") if k in e}
                entry["error_types"] = sorted({r["exception"] for r in errs})
                entry["error_ids"] = [r["id"] for r in errs]
            if nas:
                entry["na_reasons"] = sorted({r["reason"] for r in nas})
            if fails:
                entry["status"] = "failed"
            elif errs:
                entry["status"] = "error"
            elif count["passed"]:
                entry["status"] = "passed"
            else:
                entry["status"] = "n/a"
            variants[variant or "-"] = entry
        rank = ["failed", "error", "passed", "n/a"]
        worst = min((v["status"] for v in variants.values()), key=rank.index)
        ops[op] = {"status": worst, "variants": variants}
    return ops


# -- reports ---------------------------------------------------------------------------------------


def _cell(entry: dict) -> str:
    status = entry["status"]
    if status == "not provided":
        return "—"
    if status == "not run":
        return "not run"
    parts = []
    for v in entry["variants"].values():
        applicable = v["passed"] + v["failed"] + v["errors"]
        if v["status"] == "passed":
            parts.append(f"✓ {v['passed']}")
        elif v["status"] == "failed":
            parts.append(f"✗ {v['failed']}/{applicable}")
        elif v["status"] == "error":
            parts.append(f"error {v['errors']}/{applicable}")
        else:
            parts.append("n/a")
    return " · ".join(parts)


def render_markdown(report: dict) -> str:
    """CONFORMANCE.md from the report of :func:`build_report`: the summary matrix, the versions, and
    per library every operation it provides with its counts and first problem.

    Parameters
    ----------
    report : dict
        The JSON document.

    Returns
    -------
    str
        Markdown text.
    """
    libs = report["libraries"]
    names = list(libs)
    env = report["environment"]
    lines = [
        "# Conformance of belief-function libraries against ebf's exact vectors",
        "",
        f"Generated by `{report['generated_by']}` from `tests/vectors/` ({report['n_cases']} cases); do not edit by hand.",
        f"Each library ran in its own virtual environment on Python {env['python']} with the pinned versions below.",
        "",
        report["tolerance_rule"],
        "",
        "Cell legend: `✓ n` all n applicable cases passed; `✗ f/n` f of n cases gave a wrong result; "
        "`error e/n` e cases raised where a result exists (or timed out); `—` the library does not provide the "
        "operation; `n/a` every case is outside the library's documented domain. Several entries in a cell are "
        "several ways the library offers the operation (the variants, named in the per-library sections).",
        "",
        "| operation | " + " | ".join(names) + " |",
        "|---|" + "---|" * len(names),
    ]
    for topic, op, n in report["operations"]:
        row = [f"`{op}` ({n})"] + [(_cell(libs[x]["operations"].get(op, {"status": "not run"}))
                                   if libs[x].get("operations") else "not run") for x in names]
        lines.append("| " + " | ".join(row) + " |")
    lines += ["", "| library | version | numerics | exact | tolerance |", "|---|---|---|---|---|"]
    for x in names:
        lib = libs[x]
        v = lib.get("versions", {})
        numerics = ", ".join(f"{k} {v[k]}" for k in ("numpy", "scipy", "torch", "scikit-learn") if k in v)
        lines.append(f"| {x} | {lib.get('distribution', x)} {v.get('library', '?')} | {numerics or '—'} | "
                     f"{'yes' if lib.get('exact') else 'no'} | {lib.get('tolerance', '—')} |")
    for x in names:
        lib = libs[x]
        lines += ["", f"## {x}", ""]
        if lib.get("crash"):
            lines.append(f"Did not run: {lib['crash']}")
            continue
        lines += [f"Adapter `conformance/adapters/{lib['adapter']}.py`; requirements `{' '.join(lib['requirements'])}`.", ""]
        lines += ["| operation | variant | passed | failed | errors | n/a | first problem |", "|---|---|---|---|---|---|---|"]
        for topic, op, n in report["operations"]:
            entry = lib["operations"].get(op, {"status": "not run"})
            if entry["status"] in ("not provided", "not run"):
                continue
            for variant, v in entry["variants"].items():
                problem = ""
                if "first_failure" in v:
                    f = v["first_failure"]
                    where = f" at `{f['subset'] or '∅'}`" if "subset" in f else ""
                    problem = f"`{f['id']}`{where}: expected {f['expected']}, got {f['got']}"
                elif "first_error" in v:
                    e = v["first_error"]
                    problem = f"`{e['id']}`: {e['exception']}: {e.get('message', '')}"
                elif v.get("na_reasons"):
                    problem = "n/a: " + "; ".join(v["na_reasons"])
                problem = problem.replace("|", "\\|").replace("\n", " ")
                lines.append(f"| `{op}` | {variant} | {v['passed']} | {v['failed']} | {v['errors']} | {v['na']} | {problem} |")
        notes = lib.get("notes") or {}
        if notes:
            lines += [""] + [f"* `{k}`: {t}" for k, t in notes.items()]
    return "\n".join(lines) + "\n"


def build_report(runs: dict, operations: list[tuple[str, str, int]], libraries: dict) -> dict:
    """The JSON document: environment, comparison rule, and per library its meta and per-operation summary.

    Parameters
    ----------
    runs : dict
        ``{library name: run_adapter(...) output}``.
    operations : list of (str, str, int)
        :func:`vector_operations`.
    libraries : dict
        ``{library name: {"distribution", "requirements", "adapter"}}``.

    Returns
    -------
    dict
        The content of CONFORMANCE.json (format ``ebf-conformance/1``).
    """
    libs = {}
    for name, run in runs.items():
        lib = libraries[name]
        entry = {"distribution": lib["distribution"], "requirements": list(lib["requirements"]), "adapter": lib["adapter"]}
        if run.get("crash") and not run.get("meta"):
            entry["crash"] = run["crash"]
        if run.get("meta"):
            meta = run["meta"]
            entry.update({"versions": meta["versions"], "exact": meta["exact"], "tolerance": meta["tolerance"],
                          "notes": meta.get("notes", {})})
            entry["operations"] = summarize(run, operations)
            if run.get("crash"):
                entry["crash_after_start"] = run["crash"]
        libs[name] = entry
    return {
        "format": "ebf-conformance/1",
        "generated_by": "python -m conformance.run",
        "environment": {"python": platform.python_version(), "machine": platform.machine()},
        "tolerance_rule": ("Comparison: exact libraries must reproduce each rational exactly; float libraries must agree "
                           "within |got − expected| ≤ tol · max(1, |expected|) with the library's tol in the table below "
                           "(1e-9 for float64 libraries: well above rounding, far below any real defect; ebf's own float "
                           "path is held to 1e-12). Float-valued vectors (entropies, weight of conflict) use the tolerance "
                           "for every library. A subset missing from a result counts as mass 0. Where the vectors expect "
                           "an error (total conflict, a dogmatic input to w or the cautious rule, an unnormalized input "
                           "to a measure defined for normalized ones), any exception passes and a returned value fails."),
        "n_cases": sum(n for _, _, n in operations),
        "operations": [list(x) for x in operations],
        "libraries": libs,
    }


def write_reports(report: dict, out_dir: Path = ROOT) -> None:
    """Write CONFORMANCE.json and CONFORMANCE.md (rendered from it) into ``out_dir``."""
    (out_dir / "CONFORMANCE.json").write_text(json.dumps(report, indent=1, ensure_ascii=False, sort_keys=False) + "\n",
                                              encoding="utf-8")
    (out_dir / "CONFORMANCE.md").write_text(render_markdown(report), encoding="utf-8")


# -- command line ----------------------------------------------------------------------------------


def main(argv: list[str] | None = None) -> int:
    """Command line: install (or reuse) each library's environment, run its adapter, write the reports."""
    from conformance.libraries import LIBRARIES
    from conformance.venvs import ensure_venv, venv_python

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--library", action="append", help="run only this library (repeatable)")
    parser.add_argument("--no-install", action="store_true", help="use the cached environments, never pip")
    parser.add_argument("--vectors", type=Path, default=VECTORS)
    parser.add_argument("--out", type=Path, default=ROOT)
    parser.add_argument("--case-timeout", type=float, default=CASE_TIMEOUT)
    parser.add_argument("--memory-gb", type=float, default=MEMORY_GB)
    args = parser.parse_args(argv)
    names = args.library or list(LIBRARIES)
    unknown = [n for n in names if n not in LIBRARIES]
    if unknown:
        parser.error(f"unknown library {unknown}; known: {', '.join(LIBRARIES)}")
    operations = vector_operations(args.vectors)
    libraries = {n: {"distribution": lib.distribution, "requirements": lib.requirements, "adapter": lib.adapter}
                 for n, lib in LIBRARIES.items()}
    previous = {}
    old = args.out / "CONFORMANCE.json"
    if args.library and old.exists():  # keep the other libraries' committed rows
        previous = json.loads(old.read_text(encoding="utf-8"))["libraries"]
    runs = {}
    for name in names:
        lib = LIBRARIES[name]
        print(f"[{name}] {' '.join(lib.requirements)}", flush=True)
        try:
            py = venv_python(lib) if args.no_install else ensure_venv(lib)
            if not Path(py).exists():
                raise FileNotFoundError(f"no cached environment at {py}")
        except Exception as exc:  # noqa: BLE001 - an install failure is a row of the table
            runs[name] = {"meta": None, "results": [], "crash": f"install failed: {type(exc).__name__}: {exc}"}
            continue
        t0 = time.monotonic()
        runs[name] = run_adapter(str(py), ADAPTERS / f"{lib.adapter}.py", args.vectors, args.case_timeout,
                                 memory_gb=args.memory_gb, log=lambda s: print(s, flush=True))
        n = len(runs[name]["results"])
        print(f"[{name}] {n} case runs in {time.monotonic() - t0:.0f} s", flush=True)
    report = build_report(runs, operations, libraries)
    if previous:
        merged = {n: previous[n] for n in LIBRARIES if n in previous}
        merged.update(report["libraries"])
        report["libraries"] = {n: merged[n] for n in LIBRARIES if n in merged}
    write_reports(report, args.out)
    print(f"wrote {args.out / 'CONFORMANCE.md'} and CONFORMANCE.json")
    return 0


if __name__ == "__main__":
    sys.exit(main())
