"""Execute every chapter in book/ and build the book's website (Sphinx, MyST-NB, offline).

    python tools/build_book.py                    # execute all chapters, build the site
    python tools/build_book.py --only 02          # execute one chapter (file name or unique prefix)
    python tools/build_book.py --only 02 --only A # ... or a few
    python tools/build_book.py --no-execute       # the site from the chapters as they are, no kernel
    EBF_FULL=1 python tools/build_book.py         # thesis scale (hours; see README)

Two stages:

1. *Execute.* Each selected book/*.md (MyST, read with jupytext) runs in the python3 kernel
   with book/ as its working folder, through nbclient. Every code cell prints one progress
   line with its time and the chapter's elapsed time, a cell still running after a minute
   prints a line every minute, and each chapter ends with a summary. The executed notebook
   is written to _build/executed/<chapter>.ipynb, stamped with a hash of its .md.
2. *Site.* A Sphinx source folder _build/site_src is assembled from docs/ (configuration,
   front page, extension), one notebook per chapter (the executed one where its hash
   matches the .md, otherwise the unexecuted chapter with a note saying so), the chapters'
   downloads (.md and executed .ipynb) and the generated API reference pages; then
   sphinx-build writes _build/html (entry point _build/html/index.html) with MyST-NB's own
   execution off. Widget views are replaced by their static snapshots, tqdm bars by their
   final text, and MathJax is copied from a pinned PyPI package, so the site needs no
   network.

`--only NAME` executes that chapter alone; the other chapters come from earlier executed
notebooks when those are still current. Exits non-zero, naming the chapters, if any chapter
fails (the site is still built and shows the error) or if Sphinx fails.
"""

from __future__ import annotations

import argparse
import copy
import hashlib
import html
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

import jupytext
import nbformat
from nbclient import NotebookClient
from traitlets.config import Config
from nbclient.exceptions import CellExecutionError

ROOT = Path(__file__).resolve().parent.parent
BOOK = ROOT / "book"
DOCS = ROOT / "docs"
BUILD = ROOT / "_build"
QUICK_CELL_TIMEOUT = 900  # seconds per cell in the quick run (every quick chapter takes < 1 min)
FULL_CELL_TIMEOUT = 4 * 3600  # EBF_FULL=1: the longest thesis-scale cell runs about an hour
HEARTBEAT = 60.0  # seconds between "still running" lines

WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
WIDGET_STATE = "application/vnd.jupyter.widget-state+json"


# --------------------------------------------------------------------------------------------
# chapters
# --------------------------------------------------------------------------------------------


def chapters() -> list[Path]:
    """The chapter sources, book/*.md, in file-name order (01 … 05, then A, B)."""
    return sorted(BOOK.glob("*.md"))


def source_hash(path: Path) -> str:
    """SHA-256 of a chapter's .md, stored in its executed notebook to tell if it is current."""
    return hashlib.sha256(path.read_bytes()).hexdigest()


def select(all_chapters: list[Path], only: list[str] | None) -> list[Path]:
    """The chapters to execute: all of them, or those that ``only`` names, in book order.

    Raises
    ------
    ValueError
        If a name in ``only`` matches no chapter or more than one.
    """
    if not only:
        return all_chapters
    chosen = set()
    for item in only:
        name = item.removeprefix("book/").removesuffix(".md").removesuffix(".ipynb")
        found = [p for p in all_chapters if p.stem == name] or [p for p in all_chapters if p.stem.startswith(name)]
        if len(found) != 1:
            names = ", ".join(p.stem for p in found) or "none"
            raise ValueError(f"--only {item!r} must name one chapter of book/ (matches: {names})")
        chosen.add(found[0])
    return [p for p in all_chapters if p in chosen]


def _first_line(source: str, width: int = 60) -> str:
    """The first non-empty, non-comment line of a cell, shortened, for progress lines."""
    for line in source.splitlines():
        s = line.strip()
        if s and not s.startswith("#"):
            return s if len(s) <= width else s[: width - 1] + "…"
    return "(comments only)"


class ProgressClient(NotebookClient):
    """An nbclient client that prints a line per executed code cell and a minute heartbeat."""

    def __init__(self, nb: nbformat.NotebookNode, label: str, **kwargs: Any) -> None:
        super().__init__(nb, **kwargs)
        self.label = label
        self.n_code = sum(1 for c in nb.cells if c.cell_type == "code")
        self.done = 0
        self.chapter_start = time.perf_counter()
        self._cell_start: float | None = None
        self._last_beat = 0.0
        self._current = ""
        self._stop = threading.Event()
        self.on_cell_execute = self._started
        self.on_cell_executed = self._finished

    def _started(self, cell: nbformat.NotebookNode, cell_index: int, **_: Any) -> None:
        self._cell_start = time.perf_counter()
        self._current = _first_line(cell.source)

    def _finished(self, cell: nbformat.NotebookNode, cell_index: int, **_: Any) -> None:
        self.done += 1
        now = time.perf_counter()
        took = now - (self._cell_start or now)
        self._cell_start = None
        print(f"  {self.label} cell {self.done:3d}/{self.n_code} {took:7.1f} s  (chapter {now - self.chapter_start:6.0f} s)  "
              f"{self._current}", flush=True)

    def _heartbeat(self) -> None:
        while not self._stop.wait(HEARTBEAT / 4):
            start, last = self._cell_start, self._last_beat
            now = time.perf_counter()
            if start is not None and now - start >= HEARTBEAT and now - max(start, last) >= HEARTBEAT:
                self._last_beat = now
                print(f"  {self.label} cell {self.done + 1:3d}/{self.n_code} still running after "
                      f"{(time.perf_counter() - start) / 60:.0f} min  {self._current}", flush=True)

    def execute(self, **kwargs: Any) -> nbformat.NotebookNode:  # noqa: D102 - see NotebookClient
        beat = threading.Thread(target=self._heartbeat, daemon=True)
        beat.start()
        try:
            return super().execute(**kwargs)
        finally:
            self._stop.set()


def execute_chapter(path: Path, out_dir: Path, cell_timeout: int) -> tuple[nbformat.NotebookNode, str | None, float]:
    """Execute one chapter; write ``out_dir/<stem>.ipynb``; return (notebook, error or None, seconds)."""
    nb = jupytext.read(path)
    # The kernel talks over Unix sockets in a private folder, not TCP ports on localhost: a TCP
    # kernel picks free ports by binding and releasing them, and a kernel started at the same time
    # elsewhere (nbval's, in CI) can take one in between — twice a build then waited forever on a
    # reply that went to the other kernel.
    # (Set through the config, so that the client still owns, and shuts down, its kernel.)
    sockets = Path(tempfile.mkdtemp(prefix="ebf-kernel-"))
    config = Config()
    config.KernelManager.transport = "ipc"
    config.KernelManager.ip = str(sockets / "kernel")
    client = ProgressClient(nb, path.stem, config=config, timeout=cell_timeout, kernel_name="python3",
                            resources={"metadata": {"path": str(BOOK)}})
    start = time.perf_counter()
    error = None
    try:
        client.execute()
    except CellExecutionError as exc:  # the notebook keeps the outputs up to the error
        error = str(exc)
    except Exception as exc:  # kernel died, timeout, ...
        error = f"{type(exc).__name__}: {exc}"
    finally:
        shutil.rmtree(sockets, ignore_errors=True)
    seconds = time.perf_counter() - start
    nb.metadata["ebf_build"] = {
        "source_sha256": source_hash(path),
        "full": os.environ.get("EBF_FULL") == "1",
        "seconds": round(seconds, 1),
        "error": error is not None,
    }
    out_dir.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, out_dir / f"{path.stem}.ipynb")
    return nb, error, seconds


# --------------------------------------------------------------------------------------------
# notebooks for the site: static fallbacks for widgets
# --------------------------------------------------------------------------------------------


def _strip_tags(text: str) -> str:
    return re.sub("[\xa0\u2007]", " ", html.unescape(re.sub(r"<[^>]*>", "", text)))


def _progress_text(model_id: str, state: dict[str, Any]) -> str | None:
    """The final text of a tqdm notebook bar (HBox of HTML, FloatProgress, HTML), or None."""
    box = state.get(model_id, {})
    if box.get("model_name") != "HBoxModel":
        return None
    kids = [state.get(str(ref).removeprefix("IPY_MODEL_"), {}) for ref in box.get("state", {}).get("children", [])]
    if [k.get("model_name") for k in kids] != ["HTMLModel", "FloatProgressModel", "HTMLModel"]:
        return None
    left, bar, right = (k.get("state", {}) for k in kids)
    value, top = float(bar.get("value", 0.0)), float(bar.get("max", 1.0) or 1.0)
    filled = max(0, min(10, round(10 * value / top)))
    return f"{_strip_tags(left.get('value', ''))}|{'█' * filled}{' ' * (10 - filled)}|{_strip_tags(right.get('value', ''))}"


def _widget_snapshot(model_id: str, state: dict[str, Any]) -> tuple[list[dict[str, Any]], list[str]]:
    """Outputs held by the widget's Output children, and a description of its controls."""
    outputs: list[dict[str, Any]] = []
    controls: list[str] = []
    seen: set[str] = set()

    def walk(mid: str) -> None:
        if mid in seen or mid not in state:
            return
        seen.add(mid)
        model = state[mid]
        st = model.get("state", {})
        name = model.get("model_name", "")
        if name == "OutputModel":
            outputs.extend(st.get("outputs", []))
        elif name.endswith("SliderModel") and "value" in st:
            controls.append(f"{st.get('description') or 'slider'} = {st['value']} (from {st.get('min')} to {st.get('max')})")
        for ref in st.get("children", []):
            walk(str(ref).removeprefix("IPY_MODEL_"))

    walk(model_id)
    return outputs, controls


def static_notebook(nb: nbformat.NotebookNode) -> nbformat.NotebookNode:
    """A copy of an executed notebook for the site: no live widgets, nothing from a CDN.

    A widget output keeps its static representations (``text/html``, ``text/plain``) and
    loses the widget view, which would need the ipywidgets JavaScript; a tqdm progress bar,
    whose plain text is the bar as it was at 0 %, becomes the bar's final text taken from
    the saved widget state, and a widget without an HTML snapshot whose Output children hold
    outputs (``ipywidgets.interact`` with a figure) is replaced by those outputs and a line
    naming its controls. The notebook-level widget state is dropped.

    Parameters
    ----------
    nb : nbformat.NotebookNode
        An executed notebook (not modified).

    Returns
    -------
    nbformat.NotebookNode
    """
    nb = copy.deepcopy(nb)
    state = nb.metadata.get("widgets", {}).get(WIDGET_STATE, {}).get("state", {})
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        new_outputs = []
        for out in cell.get("outputs", []):
            data = out.get("data")
            if not data or WIDGET_VIEW not in data:
                new_outputs.append(out)
                continue
            view = data.pop(WIDGET_VIEW)
            model_id = str(view.get("model_id", ""))
            text = _progress_text(model_id, state)
            if text is not None:
                data.pop("text/html", None)
                data["text/plain"] = text
            elif "text/html" not in data:
                held, controls = _widget_snapshot(model_id, state)
                if held:
                    new_outputs.extend(nbformat.from_dict(o) for o in held)
                    note = "(interactive in the notebook"
                    note += f": {'; '.join(controls)}; shown at this setting)" if controls else ")"
                    new_outputs.append(nbformat.v4.new_output("display_data", data={"text/plain": note}))
                    continue
            if not data:
                data["text/plain"] = "(an interactive widget: run the notebook to use it)"
            new_outputs.append(out)
        cell.outputs = new_outputs
    nb.metadata.pop("widgets", None)
    return nb


def with_download_line(nb: nbformat.NotebookNode, stem: str, executed: bool) -> nbformat.NotebookNode:
    """Put download links (and, if not executed, a note) right under the chapter's title."""
    line = (f"*Download this chapter:* {{download}}`MyST source (.md) <downloads/{stem}.md>` · "
            f"{{download}}`{'executed ' if executed else ''}notebook (.ipynb) <downloads/{stem}.ipynb>`")
    if not executed:
        line += ("\n\n```{note}\nThis page was built without running the chapter, so it shows no outputs: "
                 "build the book with `tools/build_book.py` to see them.\n```")
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            lines = cell.source.split("\n")
            for i, text in enumerate(lines):
                if text.startswith("# "):
                    lines[i + 1:i + 1] = ["", line]
                    cell.source = "\n".join(lines)
                    return nb
    nb.cells.insert(0, nbformat.v4.new_markdown_cell(line))
    return nb


# --------------------------------------------------------------------------------------------
# the site
# --------------------------------------------------------------------------------------------


def assemble_sources(src: Path, executed_dir: Path) -> list[str]:
    """Fill the Sphinx source folder ``src``; return the chapters shown without outputs."""
    if src.exists():
        shutil.rmtree(src)
    shutil.copytree(DOCS, src, ignore=shutil.ignore_patterns("conf.py", "__pycache__", "_ext"))
    downloads = src / "downloads"
    downloads.mkdir()
    unexecuted = []
    for path in chapters():
        cached = executed_dir / f"{path.stem}.ipynb"
        nb = None
        if cached.exists():
            nb = nbformat.read(cached, as_version=4)
            if nb.metadata.get("ebf_build", {}).get("source_sha256") != source_hash(path):
                nb = None
        executed = nb is not None
        if nb is None:
            unexecuted.append(path.stem)
            nb = jupytext.read(path)
        shutil.copy2(path, downloads / path.name)
        nbformat.write(nb, downloads / f"{path.stem}.ipynb")
        nbformat.write(with_download_line(static_notebook(nb), path.stem, executed), src / f"{path.stem}.ipynb")
    sys.path.insert(0, str(DOCS / "_ext"))
    from ebf_api_pages import write_api_pages  # docs/_ext: the API reference generator

    write_api_pages(src / "api", ROOT / "README.md")
    return unexecuted


def build_site(build: Path, executed_dir: Path) -> int:
    """Assemble the sources and run sphinx-build into ``build/html``; return its exit status."""
    src = build / "site_src"
    out = build / "html"
    unexecuted = assemble_sources(src, executed_dir)
    if unexecuted:
        print(f"site: shown without outputs (not executed, or changed since): {', '.join(unexecuted)}", flush=True)
    for folder in (out, build / "doctrees"):
        if folder.exists():
            shutil.rmtree(folder)
    warnings = build / "sphinx-warnings.txt"
    cmd = [sys.executable, "-m", "sphinx", "-b", "html", "-q", "-w", str(warnings), "-c", str(DOCS),
           "-d", str(build / "doctrees"), str(src), str(out)]
    print("site: " + " ".join(cmd[2:]), flush=True)
    start = time.perf_counter()
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")])))
    # warnings go to the file (and are counted below); an error that stops Sphinx is shown
    run = subprocess.run(cmd, cwd=ROOT, env=env, stderr=subprocess.PIPE, text=True)
    status = run.returncode
    if status:  # the warnings are in the file; show what stopped Sphinx
        print(run.stderr[-5000:], file=sys.stderr, flush=True)
    n_warn = sum(1 for line in warnings.read_text(encoding="utf-8").splitlines() if "WARNING" in line or "ERROR" in line) \
        if warnings.exists() else 0
    print(f"site: sphinx-build {'ok' if status == 0 else f'FAILED (exit {status})'} in {time.perf_counter() - start:.0f} s "
          f"({n_warn} warnings, in {warnings})", flush=True)
    return status


def main(argv: list[str] | None = None) -> int:
    """Command line entry point; see the module docstring."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", metavar="NAME", action="append",
                        help="execute only this chapter (file name or unique prefix); may be repeated")
    parser.add_argument("--no-execute", action="store_true", help="build the site without executing any chapter")
    parser.add_argument("--build-dir", type=Path, default=BUILD, help="output folder (default: _build)")
    parser.add_argument("--cell-timeout", type=int, default=None,
                        help=f"seconds per cell (default {QUICK_CELL_TIMEOUT}, {FULL_CELL_TIMEOUT} with EBF_FULL=1)")
    args = parser.parse_args(argv)

    all_chapters = chapters()
    if not all_chapters:
        print("no chapters found in book/", file=sys.stderr)
        return 1
    try:
        selected = [] if args.no_execute else select(all_chapters, args.only)
    except ValueError as exc:
        parser.error(str(exc))
    full = os.environ.get("EBF_FULL") == "1"
    timeout = args.cell_timeout or (FULL_CELL_TIMEOUT if full else QUICK_CELL_TIMEOUT)
    build = args.build_dir.resolve()
    executed_dir = build / "executed"

    failed: dict[str, float] = {}
    summary = []
    total = time.perf_counter()
    for path in selected:
        print(f"executing {path.relative_to(ROOT)} ({'EBF_FULL=1' if full else 'quick run'}, cell timeout {timeout} s) ...", flush=True)
        _, error, seconds = execute_chapter(path, executed_dir, timeout)
        summary.append((path.stem, seconds, error is None))
        if error:
            failed[path.stem] = seconds
            print(f"FAILED {path.name} after {seconds:.0f} s:\n{error}", file=sys.stderr, flush=True)
        else:
            print(f"  {path.stem}: ok in {seconds:.0f} s -> {(executed_dir / (path.stem + '.ipynb')).relative_to(build.parent)}", flush=True)
    if summary:
        print("chapter times:", flush=True)
        for stem, seconds, ok in summary:
            print(f"  {stem:40s} {seconds:8.0f} s  {'ok' if ok else 'FAILED'}", flush=True)
        print(f"  {'all executed chapters':40s} {time.perf_counter() - total:8.0f} s", flush=True)

    status = build_site(build, executed_dir)
    print(f"HTML written to {build / 'html' / 'index.html'}")
    if failed:
        print(f"chapters that failed: {', '.join(sorted(failed))}", file=sys.stderr)
    return 1 if failed or status else 0


if __name__ == "__main__":
    sys.exit(main())
