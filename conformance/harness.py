"""Run one adapter over the vectors and print one JSON line per case (standard library only).

    python conformance/harness.py ADAPTER.py VECTOR_DIR [--skip FILE] [--only OP,...]

This script runs inside the virtual environment of the library under test (started by
:mod:`conformance.run`), so it imports nothing of the project: the adapter module is loaded
from its file and the adapters' helpers (``adapters/common.py``) from beside it.

Output, one JSON object per line on stdout:

* ``{"meta": {...}}`` first: library, version, interpreter and numeric-stack versions, the
  adapter's operations, whether it is exact, its tolerance;
* ``{"start": id}`` before each case (the runner's watchdog uses it to time the case);
* ``{"id", "operation", "variant", "status", ...}`` after it, status one of ``passed``,
  ``failed`` (with ``expected``/``got`` of the first differing entry), ``error`` (an
  exception where a result was expected: ``exception`` is its type) or ``na`` (the adapter
  declared the case outside the library's documented domain: ``reason``).

Comparison: a library declared exact (``EXACT = True``) must return the rational value
exactly; otherwise ``|got - expected| <= TOLERANCE * max(1, |expected|)`` with the
adapter's ``TOLERANCE`` (default :data:`DEFAULT_TOLERANCE`). Float-valued vectors (the
entropies, the weight of conflict) are compared within the tolerance in both cases. A
subset missing from a set-function result counts as 0. A case whose expected value is
``{"error": Name}`` passes when the library raises any exception, and fails when it
returns a value.
"""

from __future__ import annotations

import importlib.util
import json
import math
import platform
import sys
import traceback
from fractions import Fraction
from pathlib import Path

DEFAULT_TOLERANCE = 1e-9
HERE = Path(__file__).resolve().parent
if str(HERE / "adapters") not in sys.path:  # the adapters' helpers (common.py): value parsing, NotApplicable
    sys.path.insert(0, str(HERE / "adapters"))


def load_adapter(path: Path):
    """Import an adapter module from its file (its directory and adapters/ go on sys.path).

    Parameters
    ----------
    path : Path
        The adapter's ``.py`` file.

    Returns
    -------
    module
        The adapter, with ``OPERATIONS`` and optionally ``EXACT``, ``TOLERANCE``, ``NOTES``.
    """
    for d in (HERE / "adapters", path.parent):
        if str(d) not in sys.path:
            sys.path.insert(0, str(d))
    spec = importlib.util.spec_from_file_location(f"adapter_{path.stem}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _versions(adapter) -> dict:
    from importlib import metadata

    out = {"python": platform.python_version()}
    for dist in ("numpy", "scipy", "torch", "scikit-learn"):
        try:
            out[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            pass
    dist = getattr(adapter, "DISTRIBUTION", None)
    if dist:
        try:
            out["library"] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            out["library"] = getattr(adapter, "VERSION", "unknown")
    else:
        out["library"] = getattr(adapter, "VERSION", "unknown")
    return out


def _number(x):
    """A result entry as Fraction (exact types) or float; anything else raises TypeError."""
    if isinstance(x, (bool, str, bytes)):
        raise TypeError(f"a {type(x).__name__} is not a number")
    if isinstance(x, (int, Fraction)):
        return Fraction(x)
    if hasattr(x, "item") and not isinstance(x, float):  # numpy / torch scalars
        x = x.item()
    return float(x)


def _show(x) -> str:
    if isinstance(x, Fraction):
        return str(x)
    if isinstance(x, float):
        return repr(x)
    return str(x)


def compare_value(got, expected, exact: bool, tol: float) -> tuple[str, str] | None:
    """Compare one entry of a result with the vectors' value.

    Parameters
    ----------
    got : number
        The library's value (int, Fraction, float, numpy or torch scalar).
    expected : str or float
        A rational ``"p/q"`` or a float of the vectors.
    exact : bool
        The library is declared exact: a rational must come back as that rational.
    tol : float
        Tolerance for floats, ``|got - expected| <= tol * max(1, |expected|)``.

    Returns
    -------
    None or (str, str)
        None on agreement, else (expected, got) as text.
    """
    try:
        g = _number(got)
    except (TypeError, ValueError):
        return (_show(expected), f"{got!r:.60}")
    if isinstance(expected, float):
        g = float(g)
        if math.isnan(g) or abs(g - expected) > tol * max(1.0, abs(expected)):
            return (repr(expected), repr(g))
        return None
    from common import rational

    e = rational(expected)
    if exact:  # an exact library must return the rational itself
        if not isinstance(g, Fraction):
            return (str(e), f"{g!r} (a float from a library declared exact)")
        return None if g == e else (str(e), str(g))
    g = float(g)
    if math.isnan(g) or abs(g - float(e)) > tol * max(1.0, abs(float(e))):
        return (str(e), repr(g))
    return None


def deviation(got, expected) -> float:
    """|got - expected| as a float (0 when the result is exact and equal; inf for a non-number)."""
    try:
        g = _number(got)
    except (TypeError, ValueError):
        return math.inf
    if isinstance(expected, float):
        return abs(float(g) - expected)
    from common import rational

    e = rational(expected)
    return float(abs(g - e)) if isinstance(g, Fraction) else abs(float(g) - float(e))


def check(result, expected, exact: bool, tol: float) -> dict:
    """Compare an adapter's result with a case's expected value.

    Returns
    -------
    dict
        ``{"status": "passed", "max_dev": d}`` or ``{"status": "failed", "expected": ..., "got": ...,
        "subset": ...}`` (``subset`` for set-function results: the first differing entry).
    """
    if isinstance(expected, dict) and set(expected) == {"error"}:
        return {"status": "failed", "expected": expected["error"], "got": f"a result: {_short(result)}",
                "undefined": True}
    if isinstance(expected, dict):
        if not isinstance(result, dict):
            return {"status": "failed", "expected": "a set function / mass function", "got": f"{_short(result)}"}
        result = {str(k): v for k, v in result.items()}
        worst = 0.0
        for k in sorted(set(expected) | set(result), key=lambda s: (len(s), s)):
            e = expected.get(k, "0")
            g = result.get(k, 0)
            bad = compare_value(g, e, exact, tol)
            if bad:
                return {"status": "failed", "subset": k, "expected": bad[0], "got": bad[1]}
            worst = max(worst, deviation(g, e))
        return {"status": "passed", "max_dev": worst}
    bad = compare_value(result, expected, exact, tol)
    if bad:
        return {"status": "failed", "expected": bad[0], "got": bad[1]}
    return {"status": "passed", "max_dev": deviation(result, expected)}


def check_sampled(result, n: int, expected) -> dict:
    """A Monte-Carlo estimate: each entry within 6 binomial standard errors (+ 2/n) of the exact value."""
    if isinstance(expected, dict) and set(expected) == {"error"}:
        return {"status": "failed", "expected": expected["error"], "got": f"a result: {_short(result)}",
                "undefined": True}
    from common import rational

    result = {str(k): v for k, v in result.items()}
    worst = 0.0
    for k in sorted(set(expected) | set(result), key=lambda s: (len(s), s)):
        p = float(rational(expected.get(k, "0")))
        g = float(_number(result.get(k, 0)))
        bound = 6 * math.sqrt(max(p * (1 - p), 0.0) / n) + 2 / n
        if math.isnan(g) or abs(g - p) > bound:
            return {"status": "failed", "subset": k, "expected": f"{expected.get(k, '0')} ± {bound:.2g} (n = {n})",
                    "got": repr(g)}
        worst = max(worst, abs(g - p) / bound)
    return {"status": "passed", "max_dev": 0.0, "worst_in_bounds": worst}


def _short(x, limit: int = 120) -> str:
    if isinstance(x, dict):
        text = "{" + ", ".join(f"{k!r}: {_show(_maybe(v))}" for k, v in list(x.items())[:8]) + (", ..." if len(x) > 8 else "") + "}"
    else:
        text = _show(_maybe(x))
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _maybe(v):
    try:
        return _number(v)
    except (TypeError, ValueError):
        return v


def run_case(adapter, fn, case: dict, exact: bool, tol: float) -> dict:
    """Evaluate one case with one of the adapter's functions; never raises.

    Parameters
    ----------
    adapter : module
        The adapter (unused but for future per-adapter options).
    fn : callable
        The adapter's function for the case's operation (or variant).
    case : dict
        A vector case.
    exact, tol
        As in :func:`compare_value`.

    Returns
    -------
    dict
        ``{"status": "passed" | "failed" | "error" | "na", ...}`` with the details of the outcome.
    """
    from common import NotApplicable

    expected = case["expected"]
    wants_error = isinstance(expected, dict) and set(expected) == {"error"}
    try:
        result = fn(case)
    except NotApplicable as exc:
        return {"status": "na", "reason": str(exc)}
    except Exception as exc:  # noqa: BLE001 - any library exception is an outcome
        if wants_error:
            return {"status": "passed", "raised": type(exc).__name__}
        tb = traceback.extract_tb(exc.__traceback__)
        where = f"{Path(tb[-1].filename).name}:{tb[-1].lineno}" if tb else ""
        return {"status": "error", "exception": type(exc).__name__, "message": str(exc)[:200], "where": where}
    try:
        if hasattr(result, "value") and hasattr(result, "n") and type(result).__name__ == "Sampled":
            return check_sampled(result.value, result.n, expected)
        return check(result, expected, exact, tol)
    except Exception as exc:  # noqa: BLE001 - a malformed result is the adapter's failure
        return {"status": "error", "exception": type(exc).__name__, "message": f"comparing the result: {exc}"[:200]}


def iter_cases(vector_dir: Path):
    for path in sorted(vector_dir.glob("*.json")):
        doc = json.loads(path.read_text(encoding="utf-8"))
        yield from doc["cases"]


def main(argv: list[str] | None = None) -> int:
    import argparse

    parser = argparse.ArgumentParser(description="run an adapter over the vectors (JSON lines on stdout)")
    parser.add_argument("adapter", type=Path)
    parser.add_argument("vectors", type=Path)
    parser.add_argument("--skip", type=Path, help="file with case ids to skip, one per line")
    parser.add_argument("--only", default="", help="comma-separated operations to run")
    args = parser.parse_args(argv)
    skip = set(args.skip.read_text().split()) if args.skip else set()
    only = set(filter(None, args.only.split(",")))

    def emit(obj):
        sys.stdout.write(json.dumps(obj) + "\n")
        sys.stdout.flush()

    adapter = load_adapter(args.adapter)
    cases = list(iter_cases(args.vectors))  # parsed before the first case: the watchdog times computations only
    ops = adapter.OPERATIONS
    exact = bool(getattr(adapter, "EXACT", False))
    tol = float(getattr(adapter, "TOLERANCE", DEFAULT_TOLERANCE))
    emit({"meta": {"library": getattr(adapter, "LIBRARY", args.adapter.stem), "versions": _versions(adapter),
                   "exact": exact, "tolerance": tol, "operations": sorted(ops),
                   "notes": getattr(adapter, "NOTES", {})}})
    by_op: dict[str, list[tuple[str, object]]] = {}
    for name, fn in ops.items():
        op, _, variant = name.partition("@")
        by_op.setdefault(op, []).append((variant, fn))
    for case in cases:
        op = case["operation"]
        if op not in by_op or (only and op not in only):
            continue
        for variant, fn in by_op[op]:
            tag = f"{case['id']}@{variant}" if variant else case["id"]
            if tag in skip:
                continue
            emit({"start": tag})
            out = run_case(adapter, fn, case, exact, tol)
            emit({"id": case["id"], "operation": op, "variant": variant, **out})
    emit({"done": True})
    return 0


if __name__ == "__main__":
    sys.exit(main())
