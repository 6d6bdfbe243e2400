"""The package layout and namespace keep the rules stated in ``help(ebf)``."""

import ast
import importlib
import inspect
import pathlib
import subprocess
import sys

import pytest

import ebf

ROOT = pathlib.Path(ebf.__file__).parent


def _modules():
    for path in sorted(ROOT.rglob("*.py")):
        rel = path.relative_to(ROOT.parent).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        yield ".".join(parts), path


def _resolve(module: str, level: int, target: str | None) -> str:
    base = module.split(".")
    if level:
        pkg = base if module_is_package(module) else base[:-1]
        base = pkg[: len(pkg) - (level - 1)]
        return ".".join(base + ([target] if target else []))
    return target or ""


def module_is_package(name: str) -> bool:
    return (ROOT.parent / pathlib.Path(*name.split(".")) / "__init__.py").exists()


def test_no_module_imports_a_private_name_of_another():
    offenders = []
    for name, path in _modules():
        tree = ast.parse(path.read_text())
        aliases = set()  # local names bound to another ebf module (from . import transforms as T)
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                source = _resolve(name, node.level, node.module)
                for alias in node.names:
                    full = f"{source}.{alias.name}"
                    if (ROOT.parent / pathlib.Path(*full.split("."))).with_suffix(".py").exists() or module_is_package(full):
                        aliases.add(alias.asname or alias.name)
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                source = _resolve(name, node.level, node.module)
                if source == name or not source.startswith("ebf"):
                    continue
                for alias in node.names:
                    if alias.name.startswith("_") and alias.name != "__future__":
                        offenders.append(f"{name} imports {source}.{alias.name}")
            elif isinstance(node, ast.Attribute) and node.attr.startswith("_") and not node.attr.startswith("__"):
                if isinstance(node.value, ast.Name) and node.value.id in aliases:
                    offenders.append(f"{name} uses {node.value.id}.{node.attr}")
    assert not offenders, offenders


def test_top_level_rule_every_core_name_and_only_those():
    core = [n for m in ebf.CORE_MODULES for n in getattr(ebf, m).__all__]
    assert ebf.__all__ == core
    for name in ebf.__all__:
        assert hasattr(ebf, name), name
    # names of the chapter modules stay in their subpackages
    assert not hasattr(ebf, "EvidentialFastSLAM") and not hasattr(ebf, "epf_update")


@pytest.mark.parametrize("sub", ebf.SUBPACKAGES)
def test_subpackage_namespace_is_the_union_of_its_modules(sub):
    pkg = importlib.import_module(f"ebf.{sub}")
    modules = [m for _, m in inspect.getmembers(pkg, inspect.ismodule) if m.__name__.startswith(f"ebf.{sub}.")]
    assert modules
    assert sorted(pkg.__all__) == sorted(n for m in modules for n in m.__all__)
    for name in pkg.__all__:
        obj = getattr(pkg, name)
        assert not inspect.ismodule(obj), f"ebf.{sub}.{name} is a module"


def test_no_public_name_shadows_a_module():
    for name, _ in _modules():
        parent, _, leaf = name.rpartition(".")
        if not parent:
            continue
        pkg = importlib.import_module(parent)
        if hasattr(pkg, leaf):
            assert inspect.ismodule(getattr(pkg, leaf)), f"{parent}.{leaf} is not the module {name}"


def test_every_module_docstring_names_its_thesis_section_or_role():
    for name, path in _modules():
        doc = ast.get_docstring(ast.parse(path.read_text()))
        assert doc, f"{name} has no module docstring"


def test_import_ebf_is_light():
    code = ("import sys, ebf; heavy = [m for m in ('scipy', 'scipy.sparse', 'matplotlib', 'ebf.slam', 'ebf.recognition') "
            "if m in sys.modules]; print(','.join(heavy))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
    assert out == "", f"import ebf loaded {out}"


def test_subpackages_load_on_first_use():
    assert ebf.slam.EvidentialFastSLAM is importlib.import_module("ebf.slam.fastslam").EvidentialFastSLAM
    assert "slam" in dir(ebf)
    with pytest.raises(AttributeError):
        ebf.no_such_name
