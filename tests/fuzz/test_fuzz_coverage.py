"""The fuzz suite exercises every public function and class of ebf and data_generators."""

import importlib
import inspect
import pathlib

import data_generators
import ebf

HERE = pathlib.Path(__file__).parent


def public_callables() -> set[str]:
    names = set()
    spaces = [("ebf", ebf)] + [(f"ebf.{s}", importlib.import_module(f"ebf.{s}")) for s in ebf.SUBPACKAGES]
    seen = set()
    for prefix, mod in spaces:
        for name in mod.__all__:
            obj = getattr(mod, name)
            if (inspect.isfunction(obj) or inspect.isclass(obj)) and not (inspect.isclass(obj) and issubclass(obj, BaseException)):
                if id(obj) not in seen:
                    seen.add(id(obj))
                    names.add(f"{prefix}.{name}")
    for path in sorted(pathlib.Path(data_generators.__file__).parent.glob("*.py")):
        if path.stem.startswith("_"):
            continue
        mod = importlib.import_module(f"data_generators.{path.stem}")
        for name in getattr(mod, "__all__", []):
            obj = getattr(mod, name)
            if inspect.isfunction(obj) or inspect.isclass(obj):
                names.add(f"data_generators.{path.stem}.{name}")
    return names


def covered() -> set[str]:
    out = set()
    for path in sorted(HERE.glob("test_fuzz_*.py")):
        if path.stem == "test_fuzz_coverage":
            continue
        mod = importlib.import_module(path.stem)
        out |= set(mod.COVERS)
    return out


def test_every_public_callable_is_fuzzed():
    missing = sorted(public_callables() - covered())
    assert not missing, f"{len(missing)} public names have no fuzz test: {missing}"


def test_covers_name_real_things():
    unknown = sorted(covered() - public_callables())
    assert not unknown, f"COVERS lists names that are not public callables: {unknown}"
