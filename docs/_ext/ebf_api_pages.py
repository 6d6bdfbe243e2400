"""Generate the API reference pages of the book's site from the packages' public names.

The names come from ``ebf.__all__`` and, for each subpackage named in ``ebf.SUBPACKAGES``,
its ``__all__`` (the package layout of issue 9); each name is documented once, under the
path a reader types (``ebf.dempster``, ``ebf.slam.run_slam``). ``data_generators`` is
documented module by module. Names are grouped by the module that defines them
(``obj.__module__``) and the groups by chapter, in the order of the README's map
(chapter -> modules). Where ``__all__`` or ``SUBPACKAGES`` is missing (an older layout), the
public names of every submodule stand in, so the reference follows whatever the names are.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType
from typing import Any

PACKAGES = ("ebf", "data_generators")


@dataclass
class Entry:
    """One documented public name."""

    path: str  # the dotted name a reader imports, e.g. "ebf.dempster"
    obj: Any
    home: str  # the module whose __all__ (or namespace) listed it
    module: str  # the defining module (obj.__module__, else home)


@dataclass
class Chapter:
    """One chapter of the README's map and the modules it lists, in order."""

    title: str
    modules: list[str] = field(default_factory=list)


def _norm(name: str) -> str:
    """``ebf.plotting_slam`` and ``ebf.plotting.slam`` compare equal."""
    return name.replace(".", "_")


def readme_chapters(readme: Path) -> list[Chapter]:
    """Chapters and their modules from the README's map table (first column, third column)."""
    out: list[Chapter] = []
    in_table = False
    for line in readme.read_text(encoding="utf-8").splitlines():
        if line.startswith("| Chapter |"):
            in_table = True
            continue
        if in_table and not line.startswith("|"):
            break
        if not in_table or set(line) <= set("|- "):
            continue
        cols = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cols) < 3:
            continue
        if cols[0]:
            out.append(Chapter(cols[0]))
        if not out:
            continue
        # modules are dotted names in backticks; names in parentheses ("(uses `ebf.dempster`)")
        # and whole packages ("all of `ebf`") say what a chapter uses, not what it documents
        listed = re.sub(r"\([^)]*\)", "", cols[2])
        for mod in re.findall(r"`((?:ebf|data_generators)(?:\.\w+)+)`", listed):
            if mod not in out[-1].modules:
                out[-1].modules.append(mod)
    return out


def _defined_in(module: ModuleType) -> list[str]:
    """Public names that a module defines itself (no __all__: the fallback)."""
    names = []
    for name, obj in vars(module).items():
        if name.startswith("_") or inspect.ismodule(obj):
            continue
        if getattr(obj, "__module__", None) == module.__name__:
            names.append(name)
    return names


def _public_names(module: ModuleType) -> list[str]:
    names = getattr(module, "__all__", None)
    return list(names) if names is not None else _defined_in(module)


def _submodules(package: ModuleType) -> list[ModuleType]:
    mods = []
    for info in pkgutil.walk_packages(package.__path__, package.__name__ + "."):
        if any(part.startswith("_") for part in info.name.split(".")):
            continue
        mods.append(importlib.import_module(info.name))
    return mods


def _assigns(module: ModuleType, name: str) -> bool:
    """Whether the module's source assigns ``name`` at the top level (``NAME = ...``)."""
    try:
        source = inspect.getsource(module)
    except (OSError, TypeError):
        return False
    n = re.escape(name)
    return re.search(rf"^[\w, ()]*\b{n}\b[\w, ()]*(:[^=\n]+)?=(?!=)", source, re.M) is not None


def _data_module(name: str, obj: Any, home: str) -> str | None:
    """The module below ``home`` that defines the constant ``name`` (bound to ``obj``)."""
    found = [mod for key, mod in sorted(sys.modules.items())
             if key.startswith(home + ".") and mod is not None and vars(mod).get(name) is obj]
    for mod in found:  # the one that assigns it; the others import it
        if _assigns(mod, name):
            return mod.__name__
    return None


def _entry(path: str, obj: Any, home: str) -> Entry:
    if inspect.isclass(obj) or inspect.isroutine(obj):
        module = getattr(obj, "__module__", None)
    else:
        module = _data_module(path.rsplit(".", 1)[1], obj, home)
    return Entry(path, obj, home, module or home)


def public_entries() -> list[Entry]:
    """Every public name of ebf and data_generators, each once, under its public path."""
    import ebf

    entries: list[Entry] = []
    seen: set[int] = set()

    def add(path: str, obj: Any, home: str) -> None:
        key = id(obj) if (inspect.isclass(obj) or inspect.isroutine(obj)) else hash(path)
        if key in seen:
            return
        seen.add(key)
        entries.append(_entry(path, obj, home))

    if hasattr(ebf, "__all__"):
        for name in ebf.__all__:
            add(f"ebf.{name}", getattr(ebf, name), "ebf")
        subpackages = list(getattr(ebf, "SUBPACKAGES", ()))
        for sub in subpackages:
            mod = importlib.import_module(f"ebf.{sub}")
            for name in _public_names(mod):
                add(f"ebf.{sub}.{name}", getattr(mod, name), mod.__name__)
    else:  # older layout: everything public in the submodules, under ebf.<name> where it is there
        for mod in _submodules(ebf):
            for name in _public_names(mod):
                obj = getattr(mod, name)
                path = f"ebf.{name}" if getattr(ebf, name, None) is obj else f"{mod.__name__}.{name}"
                add(path, obj, mod.__name__)
    import data_generators

    for mod in _submodules(data_generators):
        for name in _public_names(mod):
            add(f"{mod.__name__}.{name}", getattr(mod, name), mod.__name__)
    return entries


def chapter_of(entry: Entry, chapters: list[Chapter]) -> tuple[int, int]:
    """(chapter index, module index) of an entry in the README's map, by the longest match."""
    best = (-1, -1, len(chapters), 0)  # (match length, ..., chapter, module)
    for key in (entry.module, entry.home):
        target = _norm(key)
        for ci, ch in enumerate(chapters):
            for mi, listed in enumerate(ch.modules):
                n = _norm(listed)
                if target == n or target.startswith(n + "_"):
                    if len(n) > best[0]:
                        best = (len(n), 0, ci, mi)
        if best[0] >= 0:
            return best[2], best[3]
    for key in (entry.module, entry.home):  # a package whose modules the map lists (ebf.slam)
        target = _norm(key)
        for ci, ch in enumerate(chapters):
            for mi, listed in enumerate(ch.modules):
                if _norm(listed).startswith(target + "_"):
                    return ci, mi
    if entry.home == "ebf" or entry.path.count(".") == 1 and entry.path.startswith("ebf."):
        # the top level is the Chapter 2 core
        for ci, ch in enumerate(chapters):
            if ch.title.startswith("2"):
                return ci, len(ch.modules)
    return len(chapters), 0


def _directive(entry: Entry) -> str:
    obj = entry.obj
    if inspect.isclass(obj) and issubclass(obj, BaseException):
        return f".. autoexception:: {entry.path}\n   :members:\n"
    if inspect.isclass(obj):
        return f".. autoclass:: {entry.path}\n   :members:\n   :show-inheritance:\n"
    if inspect.isroutine(obj):
        return f".. autofunction:: {entry.path}\n"
    return f".. autodata:: {entry.path}\n   :no-value:\n"


def _slug(text: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-")


def _underline(text: str, char: str) -> str:
    return f"{text}\n{char * max(len(text), 4)}\n"


def write_api_pages(out: Path, readme: Path) -> list[str]:
    """Write ``out/index.rst`` and one page per chapter; return every documented path.

    Parameters
    ----------
    out : Path
        Folder for the pages (created).
    readme : Path
        The README whose map table orders the chapters and modules.

    Returns
    -------
    list of str
        The documented dotted names, in page order.
    """
    chapters = readme_chapters(readme)
    entries = public_entries()
    groups: dict[tuple[int, int, str], list[Entry]] = {}
    for e in entries:
        ci, mi = chapter_of(e, chapters)
        groups.setdefault((ci, mi, e.module), []).append(e)
    out.mkdir(parents=True, exist_ok=True)
    pages: list[tuple[str, str]] = []
    documented: list[str] = []
    described: set[str] = set()  # modules given a target (``:mod:`` links land there)
    for ci in sorted({k[0] for k in groups}):
        title = chapters[ci].title if ci < len(chapters) else "Other"
        slug = f"ch-{_slug(title)}"
        text = [f".. _api-{slug}:\n", _underline(f"{title}", "=")]
        listed = ", ".join(f"``{m}``" for m in chapters[ci].modules) if ci < len(chapters) else ""
        if listed:
            text.append(f"Modules of this chapter in the README's map: {listed}.\n")
        homes = sorted({e.home for k, es in groups.items() if k[0] == ci for e in es
                        if e.home.count(".") == 1 and e.home.startswith("ebf.") and e.home not in described})
        for home in homes:  # a chapter subpackage: its own docstring first
            mod = importlib.import_module(home)
            if inspect.getdoc(mod) and hasattr(mod, "__path__"):
                text.append(f".. automodule:: {home}\n   :no-members:\n")
                described.add(home)
        for key in sorted(k for k in groups if k[0] == ci):
            module = key[2]
            text.append(_underline(f"``{module}``", "-"))
            mod = importlib.import_module(module)
            doc = inspect.getdoc(mod)
            if doc:
                extra = "   :no-index:\n" if module in described else ""
                text.append(f".. automodule:: {module}\n   :no-members:\n{extra}")
                described.add(module)
            for e in groups[key]:
                text.append(_directive(e))
                documented.append(e.path)
        (out / f"{slug}.rst").write_text("\n".join(text), encoding="utf-8")
        pages.append((slug, title))
    index = [
        _underline("API reference", "="),
        "Every public name of ``ebf`` (``ebf.__all__`` and the ``__all__`` of each subpackage) and of "
        "``data_generators``, generated from the docstrings and grouped by chapter in the order of the "
        "README's map, then by the module that defines it. Equation numbers in the docstrings link to "
        "the equation in the chapter where the chapter shows it.\n",
        ".. toctree::\n   :maxdepth: 2\n",
        *[f"   {slug}" for slug, _ in pages],
        "",
        _underline("The package", "-"),
        ".. automodule:: ebf\n   :no-members:\n" + ("   :no-index:\n" if "ebf" in described else ""),
        "",
    ]
    (out / "index.rst").write_text("\n".join(index), encoding="utf-8")
    return documented
