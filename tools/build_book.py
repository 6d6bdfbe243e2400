"""Execute every chapter in book/ and write it as HTML that reads without a kernel.

    python tools/build_book.py              # all chapters
    python tools/build_book.py --only 02    # one chapter (file name or unique prefix)

Each book/*.md (MyST, read with jupytext) is executed with the python3 kernel in book/,
then written to _build/html/<chapter>.html (figures inline as PNG, equations by MathJax)
beside an index.html that links all chapters in order. EBF_FULL=1 in the environment
reaches the kernel, so `EBF_FULL=1 python tools/build_book.py` builds at thesis scale.
Exits non-zero, naming the chapters, if any chapter fails; the failed chapter's HTML is
still written, showing the error.
"""

from __future__ import annotations

import argparse
import html
import sys
import time
from pathlib import Path

import jupytext
import nbformat
from nbclient.exceptions import CellExecutionError
from nbconvert import HTMLExporter
from nbconvert.preprocessors import ExecutePreprocessor

ROOT = Path(__file__).resolve().parent.parent
BOOK = ROOT / "book"
OUT = ROOT / "_build" / "html"
CELL_TIMEOUT = 1200  # seconds per cell; EBF_FULL=1 runs are long


def chapter_title(nb: nbformat.NotebookNode, fallback: str) -> str:
    """The first level-1 heading of the chapter, else its file name."""
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            for line in cell.source.splitlines():
                if line.startswith("# "):
                    return line[2:].strip()
    return fallback


def build_chapter(path: Path, exporter: HTMLExporter) -> tuple[str, str | None]:
    """Execute one chapter and write its HTML; return (title, error or None)."""
    nb = jupytext.read(path)
    error = None
    executor = ExecutePreprocessor(timeout=CELL_TIMEOUT, kernel_name="python3")
    try:
        executor.preprocess(nb, {"metadata": {"path": str(BOOK)}})
    except CellExecutionError as exc:  # the notebook keeps the outputs up to the error
        error = str(exc)
    except Exception as exc:  # kernel died, timeout, ...
        error = f"{type(exc).__name__}: {exc}"
    body, _ = exporter.from_notebook_node(nb, resources={"metadata": {"name": path.stem, "path": str(BOOK)}})
    (OUT / f"{path.stem}.html").write_text(body, encoding="utf-8")
    return chapter_title(nb, path.stem), error


def write_index(chapters: list[Path], titles: dict[str, str], failed: set[str]) -> None:
    """index.html linking every chapter whose HTML exists, in file-name order."""
    items = []
    for path in chapters:
        if not (OUT / f"{path.stem}.html").exists():
            continue
        title = html.escape(titles.get(path.stem) or chapter_title(jupytext.read(path), path.stem))
        mark = " <strong>(failed to build)</strong>" if path.stem in failed else ""
        items.append(f'    <li><a href="{path.stem}.html">{title}</a>{mark}</li>')
    page = "\n".join(
        [
            "<!DOCTYPE html>",
            '<html lang="en">',
            '<head><meta charset="utf-8"><title>Belief Functions: an executable textbook</title></head>',
            '<body style="font-family: sans-serif; max-width: 45em; margin: 2em auto;">',
            "  <h1>Belief Functions: an executable textbook</h1>",
            "  <ol>",
            *items,
            "  </ol>",
            "</body>",
            "</html>",
            "",
        ]
    )
    (OUT / "index.html").write_text(page, encoding="utf-8")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", metavar="NAME", help="build only this chapter (file name or unique prefix)")
    args = parser.parse_args(argv)

    chapters = sorted(BOOK.glob("*.md"))
    selected = chapters
    if args.only:
        name = args.only.removeprefix("book/").removesuffix(".md").removesuffix(".ipynb")
        selected = [p for p in chapters if p.stem == name] or [p for p in chapters if p.stem.startswith(name)]
        if len(selected) != 1:
            found = ", ".join(p.stem for p in selected) or "none"
            parser.error(f"--only {args.only!r} must name one chapter of book/ (matches: {found})")
    if not chapters:
        print("no chapters found in book/", file=sys.stderr)
        return 1

    OUT.mkdir(parents=True, exist_ok=True)
    exporter = HTMLExporter(template_name="lab", embed_images=True)
    titles: dict[str, str] = {}
    failed: set[str] = set()
    for path in selected:
        start = time.perf_counter()
        print(f"building {path.relative_to(ROOT)} ...", flush=True)
        titles[path.stem], error = build_chapter(path, exporter)
        seconds = time.perf_counter() - start
        if error:
            failed.add(path.stem)
            print(f"FAILED {path.name} after {seconds:.0f} s:\n{error}", file=sys.stderr, flush=True)
        else:
            print(f"  ok in {seconds:.0f} s -> {(OUT / (path.stem + '.html')).relative_to(ROOT)}", flush=True)
    write_index(chapters, titles, failed)

    print(f"HTML written to {OUT / 'index.html'}")
    if failed:
        print(f"chapters that failed: {', '.join(sorted(failed))}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
