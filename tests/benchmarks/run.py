"""Run the benchmark modules, print their tables and write tests/benchmarks/RESULTS.md.

    python tests/benchmarks/run.py              # every tests/benchmarks/bench_*.py
    python tests/benchmarks/run.py --only core  # just bench_core.py ("bench_core" works too)
    python tests/benchmarks/run.py --quick      # fewer repetitions, slowest baselines skipped

Each module's rows are measured in one run and written, with the machine they ran on, to
its own section of RESULTS.md; sections of modules not run this time are kept as they were.
The module contract is in tests/benchmarks/README.md. Timing lives only here, never in the
unit tests.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import importlib.util
import os
import platform
import re
import subprocess
import sys
import time
import traceback
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
RESULTS = HERE / "RESULTS.md"
KEYS = ("group", "benchmark", "size", "time_ms", "target", "met", "baseline", "ratio", "note")
HEADER = """# Benchmark results

Written by `python tests/benchmarks/run.py` — do not edit by hand. Each section comes from one
run of one benchmark module (`tests/benchmarks/bench_*.py`) on the machine named in it (the
machine is shared with other jobs; its load average at the start is given). Each row's note says
how its time was taken (best or median of repetitions after a warm-up). A "ratio" compares the
row with its "baseline"; by convention it is the other implementation's time over ebf's, so a
ratio above 1 means ebf is that many times faster.
"""


# -- discovery and running ------------------------------------------------------------------------

def discover(only: str | None) -> list[Path]:
    paths = sorted(HERE.glob("bench_*.py"))
    if only is not None:
        wanted = only if only.startswith("bench_") else f"bench_{only}"
        wanted = wanted.removesuffix(".py")
        paths = [p for p in paths if p.stem == wanted]
        if not paths:
            names = ", ".join(p.stem.removeprefix("bench_") for p in sorted(HERE.glob("bench_*.py")))
            raise SystemExit(f"no benchmark module {wanted}.py in {HERE} (available: {names})")
    return paths


def load(path: Path):
    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    if not callable(getattr(module, "run", None)):
        raise TypeError(f"{path.name} defines no run(quick: bool = False) -> list[dict]")
    return module


def check_rows(rows, name: str) -> list[dict]:
    """Enforce the row contract, so a broken module fails loudly instead of printing nonsense."""
    if not isinstance(rows, list):
        raise TypeError(f"{name}.run() returned {type(rows).__name__}, expected a list of dicts")
    for i, row in enumerate(rows):
        if not isinstance(row, dict) or set(row) != set(KEYS):
            got = sorted(row) if isinstance(row, dict) else type(row).__name__
            raise TypeError(f"{name}.run() row {i} must have exactly the keys {KEYS}; got {got}")
        if row["met"] is not None and row["target"] is None:
            raise TypeError(f"{name}.run() row {i} says met={row['met']} without a target")
    return rows


# -- machine ---------------------------------------------------------------------------------------------

def machine_info() -> dict:
    cpu = "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem = None
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemTotal:"):
                mem = int(line.split()[1]) / 2**20  # kB -> GiB
    except OSError:
        pass
    try:
        usable = len(os.sched_getaffinity(0))
    except AttributeError:
        usable = os.cpu_count()
    import numpy

    return {
        "cpu": cpu,
        "cores": os.cpu_count(),
        "usable_cores": usable,
        "memory_gib": mem,
        "python": platform.python_version(),
        "numpy": numpy.__version__,
        "platform": platform.platform(),
        "ebf": _ebf_version(),
        "load": os.getloadavg() if hasattr(os, "getloadavg") else None,
        "date": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
    }


def _ebf_version() -> str:
    try:
        rev = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True,
                             text=True, timeout=10).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain", "--untracked-files=no", "--", "ebf"],
                               capture_output=True, text=True, timeout=10).stdout.strip()
        return f"commit {rev}" + (" with uncommitted changes in ebf/" if dirty else "") if rev else "unknown commit"
    except (OSError, subprocess.SubprocessError):
        return "unknown commit"


def machine_line(info: dict) -> str:
    cores = f"{info['cores']} logical cores" + (f" ({info['usable_cores']} usable)" if info["usable_cores"] != info["cores"] else "")
    mem = f", {info['memory_gib']:.0f} GiB RAM" if info["memory_gib"] else ""
    load = f"; load average {info['load'][0]:.2f} at the start" if info["load"] else ""
    return (f"{info['date']} on {info['cpu']}, {cores}{mem} ({info['platform']}); Python {info['python']}, "
            f"numpy {info['numpy']}; ebf at {info['ebf']}{load}")


# -- formatting ----------------------------------------------------------------------------------------------

def fmt_time(ms) -> str:
    if ms is None:
        return "—"
    if ms < 0.01:
        return f"{ms * 1000:.2f} µs"
    if ms < 1:
        return f"{ms:.3f} ms"
    if ms < 1000:
        return f"{ms:.3g} ms"
    return f"{ms / 1000:.3g} s"


def fmt_ratio(r) -> str:
    if r is None:
        return "—"
    if r < 10:
        return f"{r:.2f}×"
    return f"{r:,.0f}×"


def fmt_met(row) -> str:
    if row["met"] is None:
        return "—"
    return "met" if row["met"] else "**not met**"


def _cell(text) -> str:
    return "—" if text in (None, "") else str(text).replace("|", "\\|").replace("\n", " ")


def markdown_tables(rows: list[dict]) -> str:
    groups: dict[str, list[dict]] = {}
    for row in rows:
        groups.setdefault(row["group"], []).append(row)
    out = []
    for group, grows in groups.items():
        out.append(f"### {group}\n")
        out.append("| benchmark | size | time | target | met | baseline | ratio | note |")
        out.append("|---|---|---:|---|---|---|---:|---|")
        for r in grows:
            out.append("| " + " | ".join([_cell(r["benchmark"]), _cell(r["size"]), fmt_time(r["time_ms"]),
                                         _cell(r["target"]), fmt_met(r), _cell(r["baseline"]), fmt_ratio(r["ratio"]),
                                         _cell(r["note"])]) + " |")
        out.append("")
    return "\n".join(out)


def target_summary(rows: list[dict]) -> str:
    judged = [r for r in rows if r["met"] is not None]
    if not judged:
        return "No targets in this module."
    lines = [f"Targets: {sum(r['met'] for r in judged)} of {len(judged)} met."]
    for r in judged:
        if r["time_ms"] is not None:
            measured = fmt_time(r["time_ms"]) + (f", ratio {fmt_ratio(r['ratio'])}" if r["ratio"] is not None else "")
        else:  # a measurement other than time (e.g. memory) leads the note
            measured = r["note"].split(";")[0].replace("**", "")
        lines.append(f"- {'met' if r['met'] else 'NOT MET'}: {r['benchmark']}, {r['size']}: {r['target']} "
                     f"(measured {measured})")
    return "\n".join(lines)


def section(name: str, rows: list[dict], info: dict, quick: bool, elapsed: float, error: str | None,
            load_after: float | None = None) -> str:
    title = f"## {name}" + (" (quick run: fewer repetitions, slow baselines skipped)" if quick else "")
    parts = [f"<!-- begin {name} -->", title, "", f"Measured {machine_line(info)}. The module took {elapsed:.0f} s.", ""]
    loads = [x for x in ((info["load"] or [None])[0], load_after) if x is not None]
    cores = info["usable_cores"] or 1
    if loads and max(loads) > cores:
        parts += [f"**Busy machine:** the load average reached {max(loads):.1f} on {cores} cores during this run, so "
                  "other jobs competed for the CPUs and memory bandwidth and the times are inflated; rerun on a "
                  "quiet machine for representative numbers.", ""]
    if error:
        parts += ["**The module failed:**", "", "```", error.rstrip(), "```", ""]
    if rows:
        parts += [markdown_tables(rows), target_summary(rows), ""]
    parts.append(f"<!-- end {name} -->")
    return "\n".join(parts)


def write_results(sections: dict[str, str]) -> None:
    """Replace the sections of the modules just run; keep the others; sections sorted by name."""
    old = RESULTS.read_text() if RESULTS.exists() else ""
    kept = {m.group(1): m.group(0) for m in re.finditer(r"<!-- begin (\S+) -->.*?<!-- end \1 -->", old, re.S)}
    kept.update(sections)
    RESULTS.write_text(HEADER + "\n" + "\n\n".join(kept[k] for k in sorted(kept)) + "\n")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--only", metavar="NAME", help="run only bench_NAME.py (e.g. core)")
    parser.add_argument("--quick", action="store_true", help="fewer repetitions; skip the slowest baselines")
    args = parser.parse_args(argv)

    sys.path.insert(0, str(ROOT))  # import the checkout's ebf even without an installed package
    paths = discover(args.only)
    info = machine_info()
    print(f"Machine: {machine_line(info)}\n", flush=True)
    sections, failed = {}, False
    for path in paths:
        print(f"== {path.stem} ==", flush=True)
        start, rows, error = time.perf_counter(), [], None
        try:
            rows = check_rows(load(path).run(quick=args.quick), path.stem)
        except Exception:  # one broken module must not hide the others' results
            error = traceback.format_exc()
            failed = True
            print(error, file=sys.stderr)
        elapsed = time.perf_counter() - start
        load_after = os.getloadavg()[0] if hasattr(os, "getloadavg") else None
        text = section(path.stem, rows, info, args.quick, elapsed, error, load_after)
        sections[path.stem] = text
        print("\n" + text.split("\n", 1)[1].rsplit("\n", 1)[0] + "\n", flush=True)
    write_results(sections)
    print(f"wrote {RESULTS.relative_to(ROOT)}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
