"""List the public functions and classes of ebf whose docstrings or annotations are incomplete.

Every name in ``ebf.__all__`` and in each chapter subpackage's ``__all__`` that is a function or a
class must have a numpydoc docstring with a ``Parameters`` section (when it takes parameters) and a
``Returns`` (or ``Yields``) section (functions that return something), and type annotations on every
parameter and on the return value. ``python tools/check_api_docs.py [module-prefix ...]`` prints
the offenders (optionally only those defined in modules starting with a prefix, e.g. ``ebf.slam``)
and exits 1 if there are any; ``tests/test_api_docs.py`` runs the same check.
"""

from __future__ import annotations

import importlib
import inspect
import sys


def public_objects():
    """(qualified name, object) of every public function and class, each once, in namespace order."""
    import ebf
    seen, out = set(), []
    spaces = [("ebf", ebf)] + [(f"ebf.{s}", importlib.import_module(f"ebf.{s}")) for s in ebf.SUBPACKAGES]
    for prefix, mod in spaces:
        for name in mod.__all__:
            obj = getattr(mod, name)
            if not (inspect.isfunction(obj) or inspect.isclass(obj)) or id(obj) in seen:
                continue
            if inspect.isclass(obj) and issubclass(obj, BaseException):
                continue  # the error classes: their docstring is what they mean
            seen.add(id(obj))
            out.append((f"{prefix}.{name}", obj))
    return out


def problems(obj) -> list[str]:
    """What is missing in the docstring or annotations of one public function or class."""
    out = []
    doc = inspect.getdoc(obj) or ""
    if inspect.isclass(obj):
        if hasattr(obj, "_fields") or getattr(obj, "__dataclass_fields__", None) is not None:
            target = None  # NamedTuple / dataclass: fields are documented in the class docstring
            if "Parameters\n---" not in doc and "Attributes\n---" not in doc:
                out.append("no Parameters/Attributes section")
            return out
        target = obj.__init__ if "__init__" in vars(obj) else None
        if target is None:
            return out if doc else ["no docstring"]
        func, needs_returns = target, False
    else:
        func, needs_returns = obj, True
    try:
        sig = inspect.signature(func)
    except (TypeError, ValueError):
        return out
    params = [p for p in sig.parameters.values() if p.name not in ("self", "cls")]
    if not doc:
        return ["no docstring"]
    if params and "Parameters\n---" not in doc:
        out.append("no Parameters section")
    if needs_returns and sig.return_annotation is not None and sig.return_annotation != "None" \
            and "Returns\n---" not in doc and "Yields\n---" not in doc:
        out.append("no Returns section")
    missing = [p.name for p in params if p.annotation is inspect.Parameter.empty]
    if missing:
        out.append("unannotated: " + ", ".join(missing))
    if needs_returns and sig.return_annotation is inspect.Signature.empty:
        out.append("no return annotation")
    return out


def main(argv: list[str]) -> int:
    prefixes = tuple(argv) or ("ebf",)
    bad = 0
    for qual, obj in public_objects():
        if not obj.__module__.startswith(prefixes):
            continue
        p = problems(obj)
        if p:
            bad += 1
            print(f"{qual} ({obj.__module__}): {'; '.join(p)}")
    print(f"{bad} public functions/classes with incomplete docs or annotations", file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
