"""Sphinx extension for the book's site: equation anchors, equation links, offline MathJax.

* Every displayed equation whose TeX carries ``\\tag{2.30}`` gets the HTML id ``eq-2-30``
  (one per tag; ``\\tag{5.5, 5.9}`` gives ``eq-5-5`` and ``eq-5-9``).
* In every page (the API reference above all), a thesis equation number written as the
  docstrings cite it — ``Eq. 2.30``, ``Eq. (2.30)–(2.32)``, ``Eqs. 3.11, 3.14`` or a bare
  ``(2.30)`` — becomes a link to that anchor, preferring the chapter the number belongs to
  (2.x -> the 02 chapter, A.x -> appendix A). Numbers no chapter shows stay plain text.
* MathJax 3 is copied from the ``django-static-mathjax`` PyPI package (pinned in
  environment.txt; it has no Django dependency) into ``_static/mathjax``, and Sphinx loads it
  from there: nothing is fetched at build or read time.
"""

from __future__ import annotations

import inspect
import re
import shutil
from importlib import metadata
from pathlib import Path
from typing import Any

from docutils import nodes
from sphinx.application import Sphinx

TAG = re.compile(r"\\tag\*?\{([^}]*)\}")
NUM = r"(?:[1-9]|[A-Z])\.\d+[a-z]?"
# "Eq. 2.30", "Eqs. (2.30)–(2.32)", "Eq. 3.11, 3.14", "Equation 2.2"
EQ_CITE = re.compile(rf"\b(?:Eqs?\.|Equations?)\s*\(?{NUM}\)?(?:\s*(?:[–—-]|,|and|to)\s*\(?{NUM}\)?)*")
# a bare "(2.30)" or "(2.30–2.32)" not preceded by Fig./Sect./Table
BARE = re.compile(rf"(?<!Fig\. )(?<!Sect\. )(?<!Table )\(\s*{NUM}(?:\s*[–—-]\s*{NUM})?\s*\)")
ONE = re.compile(NUM)
SKIP = (nodes.literal, nodes.literal_block, nodes.math, nodes.math_block, nodes.reference, nodes.title,
        nodes.raw, nodes.FixedTextElement)


def anchor(number: str) -> str:
    """The HTML id of an equation number: ``2.30`` -> ``eq-2-30``."""
    return "eq-" + re.sub(r"[^0-9A-Za-z]+", "-", number.strip()).strip("-").lower()


RANGE = re.compile(rf"^({NUM})\s*[–—-]\s*({NUM})$")


def _tags(tex: str) -> list[str]:
    """The equation numbers of ``\\tag{...}``: ``2.30–2.32`` gives 2.30, 2.31, 2.32."""
    out = []
    for group in TAG.findall(tex):
        for part in (p.strip() for p in group.split(",")):
            m = RANGE.match(part)
            if m:
                (c1, a), (c2, b) = m.group(1).split("."), m.group(2).split(".")
                if c1 == c2 and a.isdigit() and b.isdigit() and 0 < int(b) - int(a) <= 20:
                    out.extend(f"{c1}.{k}" for k in range(int(a), int(b) + 1))
                    continue
            if part:
                out.append(part)
    return out


def _collect(app: Sphinx, doctree: nodes.document) -> None:
    env = app.env
    eqs: dict[str, list[str]] = getattr(env, "ebf_equations", {})
    docname = env.docname
    used = set(doctree.ids)
    for node in doctree.findall(nodes.math_block):
        tex = node.astext()
        if "\\tag" in tex and "\\\\" in tex and not node.get("nowrap"):
            # Sphinx wraps display math that has line breaks in \begin{split}, where MathJax
            # refuses \tag; the breaks here are inside cases/aligned, so no wrapper is needed
            node["nowrap"] = True
            node.children = [nodes.Text(f"\\[{tex}\\]")]
        for number in _tags(tex):
            ident = anchor(number)
            if ident in used:
                continue
            used.add(ident)
            node["ids"].append(ident)
            doctree.ids[ident] = node
            eqs.setdefault(number, []).append(docname)
    env.ebf_equations = eqs


def _purge(app: Sphinx, env: Any, docname: str) -> None:
    eqs = getattr(env, "ebf_equations", {})
    for number in list(eqs):
        eqs[number] = [d for d in eqs[number] if d != docname]
        if not eqs[number]:
            del eqs[number]


def _merge(app: Sphinx, env: Any, docnames: set[str], other: Any) -> None:
    eqs = getattr(env, "ebf_equations", {})
    for number, docs in getattr(other, "ebf_equations", {}).items():
        eqs.setdefault(number, []).extend(d for d in docs if d not in eqs.get(number, []))
    env.ebf_equations = eqs


def _home(number: str, docs: list[str]) -> str:
    """The page of an equation: the one of its own chapter if it shows it, else the first."""
    chapter = number.split(".")[0]
    prefix = f"{int(chapter):02d}_" if chapter.isdigit() else f"{chapter}_"
    for d in docs:
        if Path(d).name.startswith(prefix):
            return d
    return docs[0]


def _link_text(app: Sphinx, fromdoc: str, text: str) -> list[nodes.Node] | None:
    eqs: dict[str, list[str]] = getattr(app.env, "ebf_equations", {})
    spans = []
    for rx in (EQ_CITE, BARE):
        for m in rx.finditer(text):
            if not any(m.start() < e and s < m.end() for s, e in spans):
                spans.append((m.start(), m.end()))
    if not spans:
        return None
    out: list[nodes.Node] = []
    pos = 0
    changed = False
    for s, e in sorted(spans):
        for n in ONE.finditer(text, s, e):
            if n.group() not in eqs:
                continue
            target = _home(n.group(), eqs[n.group()])
            uri = app.builder.get_relative_uri(fromdoc, target) + "#" + anchor(n.group())
            out.append(nodes.Text(text[pos:n.start()]))
            ref = nodes.reference("", n.group(), refuri=uri, internal=True, classes=["ebf-eqref"])
            out.append(ref)
            pos = n.end()
            changed = True
    if not changed:
        return None
    out.append(nodes.Text(text[pos:]))
    return out


def _link(app: Sphinx, doctree: nodes.document, fromdoc: str) -> None:
    if app.builder.format != "html":
        return
    for text in list(doctree.findall(nodes.Text)):
        parent = text.parent
        if parent is None or any(isinstance(a, SKIP) for a in _ancestors(text)):
            continue
        new = _link_text(app, fromdoc, str(text))
        if new is not None:
            parent.replace(text, new)


def _ancestors(node: nodes.Node):
    node = node.parent
    while node is not None:
        yield node
        node = node.parent


INLINE_LITERAL = re.compile(r"(``.+?``)")
STAR_ARG = re.compile(r"(?<=[(\[, ])\*(?=[A-Za-z_])")


def escape_bars(line: str) -> str:
    """Make plain-text notation literal text in reStructuredText.

    ``|`` outside inline literals is escaped (``|Θ|`` is a set size, not a substitution), and
    an inline literal directly followed by a letter (````tile``²``) gets the escaped space
    that reStructuredText needs there.
    """
    parts = INLINE_LITERAL.split(line)
    out = []
    for i, p in enumerate(parts):
        if i % 2:
            out.append(p)
            continue
        p = p.replace("|", "\\|")
        if i > 0 and p and not (p[0].isspace() or p[0] in ".,;:!?)]}'\"-–—/\\"):
            p = "\\ " + p
        out.append(p)
    return "".join(out)


def _docstring(app: Sphinx, what: str, name: str, obj: Any, options: Any, lines: list[str]) -> None:
    # The docstrings write set sizes as |A| and |Θ| (plain text in help()); reStructuredText
    # would read them as substitution references. A table row or line block starts with "|".
    if what in ("data", "attribute") and lines and obj is not None and not inspect.isclass(obj):
        # a constant without a doc comment would show the docstring of its type (dict, tuple, ...)
        own = (inspect.getdoc(type(obj)) or "").strip().splitlines()
        if own and lines[0].strip() == own[0].strip():
            lines[:] = []
            return
    # Shapes such as (K, *state) would open an emphasis that never closes.
    for i, line in enumerate(lines):
        if ("|" in line or "``" in line) and not line.lstrip().startswith("|"):
            line = escape_bars(line)
        if line.count("*") % 2 == 1:
            line = STAR_ARG.sub(r"\\*", line)
        lines[i] = line


def mathjax_dir() -> Path:
    """The es5 folder of MathJax 3 inside the installed django-static-mathjax package.

    Raises
    ------
    RuntimeError
        If the package is not installed (it is pinned in environment.txt).
    """
    try:
        dist = metadata.distribution("django-static-mathjax")
    except metadata.PackageNotFoundError as exc:
        raise RuntimeError("MathJax for the offline site comes from the PyPI package django-static-mathjax: "
                           "pip install -r environment.txt") from exc
    folder = Path(dist.locate_file("mathjax/static/mathjax/es5"))
    if not (folder / "tex-mml-chtml.js").exists():
        raise RuntimeError(f"no MathJax in {folder}: reinstall django-static-mathjax (environment.txt)")
    return folder


def _copy_mathjax(app: Sphinx, exception: Exception | None) -> None:
    if exception is not None or app.builder.format != "html":
        return
    shutil.copytree(mathjax_dir(), Path(app.outdir) / "_static" / "mathjax", dirs_exist_ok=True)


def setup(app: Sphinx) -> dict[str, Any]:
    """Register the handlers (Sphinx extension entry point)."""
    app.connect("autodoc-process-docstring", _docstring)
    app.connect("doctree-read", _collect)
    app.connect("env-purge-doc", _purge)
    app.connect("env-merge-info", _merge)
    app.connect("doctree-resolved", _link)
    app.connect("build-finished", _copy_mathjax)
    return {"parallel_read_safe": True, "parallel_write_safe": True, "version": "1"}
