"""The book's website (issue 13): offline, navigable, math rendered, API reference complete.

The module builds the site once, in a temporary folder, with ``tools/build_book.py --only 02
--only A``: Chapter 2 (equations, figures, the explorer widget) and appendix A (sympy's
``Math`` outputs) are executed, a few seconds each, and the other chapters are shown from
their sources. It then checks the HTML statically (no
external URL in script/link/img, every internal link and anchor resolves, every public name
of ebf is in the API pages, no traceback) and, in headless Chromium, that MathJax typeset
every formula. Without Chromium the browser tests skip and say how to install it; .ci/run
installs it.
"""

from __future__ import annotations

import html.parser
import importlib
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path
from urllib.parse import unquote, urldefrag, urlparse

import jupytext
import pytest

ROOT = Path(__file__).resolve().parent.parent
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"
EXECUTED = ("02_belief_functions", "A_proofs")  # equations, figures, the explorer widget; sympy Math outputs
INSTALL_HINT = "headless Chromium is needed: apt-get update && apt-get install -y chromium chromium-driver"


# --------------------------------------------------------------------------------------------
# building and parsing
# --------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    """Build the site once for this module; return its html folder."""
    build = tmp_path_factory.mktemp("site")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")])))
    env.pop("EBF_FULL", None)
    only = [arg for stem in EXECUTED for arg in ("--only", stem)]
    run = subprocess.run([sys.executable, str(ROOT / "tools" / "build_book.py"), *only, "--build-dir", str(build)],
                         cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, f"tools/build_book.py failed:\n{run.stdout[-4000:]}\n{run.stderr[-4000:]}"
    html_dir = build / "html"
    assert (html_dir / "index.html").exists()
    return html_dir


class Page(html.parser.HTMLParser):
    """Collects the ids, the links and the resource URLs of one HTML page."""

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.ids: set[str] = set()
        self.links: list[str] = []  # <a href>
        self.resources: list[tuple[str, str]] = []  # (tag, url) of script/link/img/iframe/source
        self.title = ""
        self._in_title = False

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = dict(attrs)
        for key in ("id", "name"):
            if a.get(key) and (key == "id" or tag == "a"):
                self.ids.add(a[key])
        if tag == "a" and a.get("href"):
            self.links.append(a["href"])
        for key in ("src", "href", "data"):
            if tag in ("script", "link", "img", "iframe", "source", "embed", "object", "video", "audio") and a.get(key):
                self.resources.append((tag, a[key]))
        if tag == "title":
            self._in_title = True

    def handle_endtag(self, tag: str) -> None:
        if tag == "title":
            self._in_title = False

    def handle_data(self, data: str) -> None:
        if self._in_title:
            self.title += data


@pytest.fixture(scope="module")
def pages(site: Path) -> dict[Path, Page]:
    out = {}
    for path in sorted(site.rglob("*.html")):
        if any(part.startswith("_") for part in path.relative_to(site).parts[:-1]):
            continue  # _static/ holds theme templates, not pages
        page = Page()
        page.feed(path.read_text(encoding="utf-8"))
        out[path] = page
    return out


def chapters() -> list[Path]:
    return sorted((ROOT / "book").glob("*.md"))


# --------------------------------------------------------------------------------------------
# static checks
# --------------------------------------------------------------------------------------------


def test_every_chapter_and_the_api_reference_have_a_page(site: Path, pages: dict[Path, Page]):
    for ch in chapters():
        assert (site / f"{ch.stem}.html").exists(), f"no page for {ch.name}"
    assert (site / "api" / "index.html").exists()
    assert (site / "search.html").exists() and (site / "searchindex.js").exists()


def test_titles_are_the_chapter_titles_numbered_once(site: Path, pages: dict[Path, Page]):
    for ch in chapters():
        heading = next(line[2:].strip() for line in ch.read_text(encoding="utf-8").splitlines() if line.startswith("# "))
        title = pages[site / f"{ch.stem}.html"].title
        assert title.startswith(heading), f"<title> of {ch.stem} is {title!r}, not the chapter's title {heading!r}"
    text = (site / "index.html").read_text(encoding="utf-8")
    assert not re.search(r"\b\d\.\s*\d\.\s", re.sub(r"<[^>]+>", " ", text)), "double numbering on the front page"
    for ch in chapters():
        assert f'href="{ch.stem}.html"' in text, f"the front page's table of contents lacks {ch.stem}"


def test_chapter_pages_navigate_and_offer_downloads(site: Path):
    names = [ch.stem for ch in chapters()]
    for i, stem in enumerate(names):
        text = (site / f"{stem}.html").read_text(encoding="utf-8")
        assert 'class="bd-sidebar-primary' in text, f"{stem}: no sidebar"
        if i > 0:
            assert re.search(rf'class="left-prev"[^>]*href="{names[i - 1]}.html"|href="{names[i - 1]}.html"[^>]*class="left-prev"', text), \
                f"{stem}: no 'previous' link to {names[i - 1]}"
        if i + 1 < len(names):
            assert re.search(rf'class="right-next"[^>]*href="{names[i + 1]}.html"|href="{names[i + 1]}.html"[^>]*class="right-next"', text), \
                f"{stem}: no 'next' link to {names[i + 1]}"
        for ext in (".md", ".ipynb"):
            assert re.search(rf'href="_downloads/[0-9a-f]+/{re.escape(stem + ext)}"', text), f"{stem}: no download link to its {ext}"


def test_no_page_loads_anything_from_outside_the_site(site: Path, pages: dict[Path, Page]):
    bad = []
    for path, page in pages.items():
        for tag, url in page.resources:
            parsed = urlparse(url)
            if parsed.scheme in ("http", "https", "ftp") or url.startswith("//"):
                bad.append(f"{path.relative_to(site)}: <{tag}> {url}")
                continue
            if parsed.scheme == "data":
                continue
            target = (path.parent / unquote(parsed.path)).resolve()
            if parsed.path and not target.exists():
                bad.append(f"{path.relative_to(site)}: <{tag}> {url} (missing in the site)")
    assert not bad, "resources from outside the site or missing:\n" + "\n".join(bad[:30])


def test_every_internal_link_and_anchor_resolves(site: Path, pages: dict[Path, Page]):
    bad = []
    for path, page in pages.items():
        for href in page.links:
            parsed = urlparse(href)
            if parsed.scheme in ("http", "https", "mailto") or href.startswith("//") or href.startswith("javascript:"):
                continue
            url, frag = urldefrag(href)
            target = path if not url else (path.parent / unquote(url)).resolve()
            if not target.exists():
                bad.append(f"{path.relative_to(site)}: {href} (no such file)")
                continue
            if frag and target.suffix == ".html":
                ids = pages[target].ids if target in pages else set()
                if unquote(frag) not in ids:
                    bad.append(f"{path.relative_to(site)}: {href} (no anchor #{frag})")
    assert not bad, f"{len(bad)} broken links:\n" + "\n".join(bad[:40])


def test_equation_citations_link_to_the_chapter_equations(site: Path):
    api = "".join(p.read_text(encoding="utf-8") for p in (site / "api").glob("*.html"))
    links = re.findall(r'href="\.\./(\d\d_\w+)\.html#eq-(\d+)-(\d+)"', api)
    assert len(links) > 50, "the docstrings' equation numbers are not linked to the chapters"
    ch2 = (site / "02_belief_functions.html").read_text(encoding="utf-8")
    assert 'id="eq-2-30"' in ch2, "Dempster's rule (2.30) has no anchor in Chapter 2"
    assert ("02_belief_functions", "2", "30") in links


def _public_names() -> list[str]:
    import ebf

    names = []
    if hasattr(ebf, "__all__"):
        names += [f"ebf.{n}" for n in ebf.__all__]
        for sub in getattr(ebf, "SUBPACKAGES", ()):
            mod = importlib.import_module(f"ebf.{sub}")
            assert hasattr(mod, "__all__"), f"ebf.{sub} has no __all__"
            names += [f"ebf.{sub}.{n}" for n in mod.__all__]
    return names


def test_every_public_name_is_in_the_api_reference(site: Path, pages: dict[Path, Page]):
    ids = set().union(*(p.ids for path, p in pages.items() if path.parent.name == "api"))
    names = _public_names()
    if not names:  # the package has no __all__ yet: the generator's fallback must still cover the top level
        import ebf

        names = [f"ebf.{n}" for n in dir(ebf) if not n.startswith("_") and callable(getattr(ebf, n))
                 and not isinstance(getattr(ebf, n), type(ebf))]
    documented = set(ids)
    # an object exported twice is documented once, under its first public path
    sys.path.insert(0, str(ROOT / "docs" / "_ext"))
    from ebf_api_pages import public_entries

    first = {}
    for e in public_entries():
        first.setdefault(id(e.obj), e.path)
    import ebf

    missing = []
    for name in names:
        if name in documented:
            continue
        obj = ebf
        for part in name.split(".")[1:]:
            obj = getattr(obj, part)
        if first.get(id(obj)) not in documented:
            missing.append(name)
    assert len(names) > 100
    assert not missing, f"{len(missing)} public names not in the API pages: {missing[:20]}"


def test_api_pages_follow_the_chapter_order_of_the_readme(site: Path):
    text = (site / "api" / "index.html").read_text(encoding="utf-8")
    order = [m.group(1) for m in re.finditer(r'href="(ch-[^"#]+)\.html"', text)]
    order = list(dict.fromkeys(order))
    chapters = ["ch-2-belief-functions", "ch-3-evidential-particle-filtering", "ch-4-evidential-slam",
                "ch-5-active-evidential-recognition"]
    assert [o for o in order if o in chapters] == chapters, order
    assert order[0] == chapters[0], order


def test_no_traceback_is_shown(site: Path, pages: dict[Path, Page]):
    bad = []
    for path in pages:
        text = path.read_text(encoding="utf-8")
        if "Traceback (most recent call last)" in text or 'class="output traceback' in text:
            bad.append(str(path.relative_to(site)))
    assert not bad, f"pages showing a traceback: {bad}"


def test_widgets_fall_back_to_their_static_snapshots(site: Path):
    text = (site / f"{EXECUTED[0]}.html").read_text(encoding="utf-8")
    assert "widget-view+json" not in text and "widget-state+json" not in text
    assert "a static snapshot of the interactive explorer" in text
    assert text.count("<img") >= 5, "the executed chapter shows (almost) no figures"


def test_progress_bars_become_their_final_text():
    sys.path.insert(0, str(ROOT / "tools"))
    import nbformat
    from build_book import static_notebook

    state = {
        "box": {"model_name": "HBoxModel", "state": {"children": ["IPY_MODEL_l", "IPY_MODEL_p", "IPY_MODEL_r"]}},
        "l": {"model_name": "HTMLModel", "state": {"value": "Fig. 3.8: 100%"}},
        "p": {"model_name": "FloatProgressModel", "state": {"value": 5, "max": 5}},
        "r": {"model_name": "HTMLModel", "state": {"value": " 5/5 [00:03&lt;00:00,  1.52it/s]"}},
    }
    nb = nbformat.v4.new_notebook(metadata={"widgets": {"application/vnd.jupyter.widget-state+json": {"state": state}}})
    out = nbformat.v4.new_output("display_data", data={"text/plain": "Fig. 3.8:   0%|          | 0/5",
                                                       "application/vnd.jupyter.widget-view+json": {"model_id": "box"}})
    nb.cells.append(nbformat.v4.new_code_cell("for x in tqdm(...): ...", outputs=[out]))
    got = static_notebook(nb)
    data = got.cells[0].outputs[0]["data"]
    assert data == {"text/plain": "Fig. 3.8: 100%|██████████| 5/5 [00:03<00:00,  1.52it/s]"}
    state["l"]["state"]["value"] = "Fig.&#x2007;3.8:&#x2007;100%"  # tqdm writes figure spaces
    assert static_notebook(nb).cells[0].outputs[0]["data"]["text/plain"].startswith("Fig. 3.8: 100%|")
    assert "widgets" not in got.metadata and "widgets" in nb.metadata  # a copy; the input is unchanged


def test_interact_widgets_become_their_figure_and_a_line_naming_the_controls():
    sys.path.insert(0, str(ROOT / "tools"))
    import nbformat
    from build_book import static_notebook

    png = {"output_type": "display_data", "data": {"image/png": "iVBORw0KGgo=", "text/plain": "<Figure>"}, "metadata": {}}
    state = {
        "box": {"model_name": "VBoxModel", "state": {"children": ["IPY_MODEL_s", "IPY_MODEL_o"]}},
        "s": {"model_name": "IntSliderModel", "state": {"description": "t", "value": 1, "min": 1, "max": 99}},
        "o": {"model_name": "OutputModel", "state": {"outputs": [png]}},
    }
    nb = nbformat.v4.new_notebook(metadata={"widgets": {"application/vnd.jupyter.widget-state+json": {"state": state}}})
    out = nbformat.v4.new_output("display_data", data={"text/plain": "interactive(children=(IntSlider(...",
                                                       "application/vnd.jupyter.widget-view+json": {"model_id": "box"}})
    nb.cells.append(nbformat.v4.new_code_cell("widgets.interact(show, t=...)", outputs=[out]))
    got = static_notebook(nb).cells[0].outputs
    assert [o["data"].get("image/png") for o in got] == ["iVBORw0KGgo=", None]
    assert got[1]["data"]["text/plain"] == "(interactive in the notebook: t = 1 (from 1 to 99); shown at this setting)"


def test_thesis_notation_is_not_parsed_as_links():
    from markdown_it import MarkdownIt
    from mdit_py_plugins.amsmath import amsmath_plugin
    from mdit_py_plugins.dollarmath import dollarmath_plugin

    md = MarkdownIt("commonmark").use(dollarmath_plugin).use(amsmath_plugin)
    bad = []
    for path in chapters():
        for cell in jupytext.read(path).cells:
            if cell.cell_type != "markdown":
                continue
            for tok in md.parse(cell.source):
                for child in tok.children or []:
                    href = str(child.attrs.get("href", "")) if child.type == "link_open" else ""
                    if href and not re.match(r"(https?:|#|mailto:)|[\w./-]+\.(md|ipynb|html|py|json)(#|$)", href):
                        bad.append(f"{path.name}: a link to {href!r} in {tok.content[:80]!r}")
    assert not bad, "write thesis notation such as pl[x](z) as math ($...$):\n" + "\n".join(bad)


# --------------------------------------------------------------------------------------------
# in the browser
# --------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    """Headless Chromium through Selenium and Debian's chromedriver (never a downloaded driver)."""
    if not (Path(CHROMIUM).exists() and Path(CHROMEDRIVER).exists()):
        pytest.skip(INSTALL_HINT)
    webdriver = pytest.importorskip("selenium.webdriver", reason="pip install -r environment.txt (selenium)")
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for arg in ("--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                "--disable-component-update", "--no-first-run", "--disable-sync", "--disable-dev-shm-usage",
                "--window-size=1280,1000", f"--user-data-dir={tmp_path_factory.mktemp('chromium-profile')}"):
        options.add_argument(arg)
    driver = webdriver.Chrome(service=Service(executable_path=CHROMEDRIVER), options=options)
    driver.set_page_load_timeout(60)
    driver.set_script_timeout(60)
    yield driver
    driver.quit()


WAIT_FOR_MATHJAX = """
const done = arguments[arguments.length - 1];
if (!document.querySelector('script[src*="mathjax"]')) { done('no math'); return; }
const start = Date.now();
(function poll() {
  if (window.MathJax && MathJax.startup && MathJax.startup.promise) {
    MathJax.startup.promise.then(() => done('ok'), e => done('error: ' + e));
  } else if (Date.now() - start > 30000) {
    done('MathJax did not load');
  } else { setTimeout(poll, 50); }
})();
"""


def _visible_raw_tex(driver) -> str:
    text = driver.execute_script("return document.querySelector('main') ? document.querySelector('main').innerText : document.body.innerText")
    hits = [m.start() for m in re.finditer(r"\$\$|\\tag\{|\\begin\{|\\frac\{|\$\\displaystyle", text)]
    return "; ".join(repr(text[max(0, i - 40):i + 40]) for i in hits[:5])


def test_math_is_typeset_in_chromium_on_every_page(site: Path, pages: dict[Path, Page], browser):
    failures = []
    n_math = 0
    for path in sorted(pages):
        if path.name in ("search.html", "genindex.html"):
            continue
        browser.get(path.as_uri())
        status = browser.execute_async_script(WAIT_FOR_MATHJAX)
        if status not in ("ok", "no math"):
            failures.append(f"{path.relative_to(site)}: {status}")
            continue
        found, typeset = browser.execute_script(
            "const m = document.querySelectorAll('div.math, span.math');"
            "return [m.length, Array.from(m).filter(e => e.querySelector('mjx-container')).length]")
        n_math += typeset
        if typeset != found:
            failures.append(f"{path.relative_to(site)}: {found - typeset} of {found} formulas not typeset")
        errors = browser.execute_script("return document.querySelectorAll('mjx-merror, [data-mjx-error]').length")
        raw = _visible_raw_tex(browser)
        if errors or raw:
            failures.append(f"{path.relative_to(site)}: {errors} MathJax errors; raw TeX visible: {raw}")
    assert not failures, "\n".join(failures)
    assert n_math > 100, f"only {n_math} typeset formulas in the whole site"


def test_thesis_equation_numbers_show_in_chromium(site: Path, browser):
    browser.get((site / "02_belief_functions.html").as_uri())
    assert browser.execute_async_script(WAIT_FOR_MATHJAX) == "ok"
    label = browser.execute_script(
        "const e = document.getElementById('eq-2-30'); return e ? e.innerText : null")
    assert label is not None and re.search(r"\(2\.30[–)]", label), f"equation (2.30) shows {label!r}"


def test_search_works_offline_in_chromium(site: Path, browser):
    browser.get((site / "search.html").as_uri() + "?q=pignistic")
    found = browser.execute_async_script("""
const done = arguments[arguments.length - 1]; const start = Date.now();
(function poll() {
  const items = document.querySelectorAll('#search-results li, ul.search li');
  if (items.length) done(Array.from(items).map(li => li.innerText.split('\\n')[0]));
  else if (Date.now() - start > 20000) done([]);
  else setTimeout(poll, 200);
})();""")
    assert any("Belief function theory" in f or "pignistic" in f.lower() for f in found), found
