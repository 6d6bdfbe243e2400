"""Opening and saving a chapter in JupyterLab changes no committed byte (issue 13, point 5).

JupyterLab opens book/*.md through jupytext's contents manager with book/jupytext.toml;
when the kernel starts, the notebook's metadata gets the kernelspec of the installed python3
kernel and the kernel's language_info, and saving writes the .md again. The test does the
same through jupytext's own contents manager on a copy of book/ and compares the bytes.
"""

from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path

import jupytext
import pytest
from jupyter_client.kernelspec import KernelSpecManager
from jupytext.config import load_jupytext_configuration_file
from jupytext.sync_contentsmanager import TextFileContentsManager

ROOT = Path(__file__).resolve().parent.parent
BOOK = ROOT / "book"
CHAPTERS = sorted(BOOK.glob("*.md"))


def _lab_metadata() -> tuple[dict, dict]:
    """kernelspec and language_info as JupyterLab stores them after starting the python3 kernel."""
    spec = KernelSpecManager().get_kernel_spec("python3")
    kernelspec = {"display_name": spec.display_name, "language": spec.language, "name": "python3"}
    language_info = {
        "codemirror_mode": {"name": "ipython", "version": 3},
        "file_extension": ".py",
        "mimetype": "text/x-python",
        "name": "python",
        "nbconvert_exporter": "python",
        "pygments_lexer": "ipython3",
        "version": ".".join(map(str, sys.version_info[:3])),
    }
    return kernelspec, language_info


@pytest.fixture(scope="module")
def lab_copy(tmp_path_factory):
    """A copy of book/ (chapters and jupytext.toml) for the contents manager to write in."""
    folder = tmp_path_factory.mktemp("book")
    for path in [*CHAPTERS, BOOK / "jupytext.toml"]:
        shutil.copy2(path, folder / path.name)
    return folder


def test_there_are_chapters():
    assert len(CHAPTERS) >= 7


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_open_and_save_in_lab_changes_nothing(chapter: Path, lab_copy: Path):
    manager = TextFileContentsManager(root_dir=str(lab_copy))
    model = manager.get(chapter.name)
    assert model["type"] == "notebook", "jupytext did not open the chapter as a notebook"
    kernelspec, language_info = _lab_metadata()
    model["content"].metadata["kernelspec"] = kernelspec
    model["content"].metadata["language_info"] = language_info
    manager.save(model, chapter.name)
    saved = (lab_copy / chapter.name).read_bytes()
    original = chapter.read_bytes()
    if saved != original:
        import difflib

        diff = "".join(difflib.unified_diff(original.decode().splitlines(True), saved.decode().splitlines(True),
                                            "committed", "saved by JupyterLab", n=1))
        pytest.fail(f"saving {chapter.name} unedited would change it; store the header as JupyterLab "
                    f"writes it (book/jupytext.toml filters the rest):\n{diff[:3000]}")


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_jupytext_roundtrip_with_the_book_settings(chapter: Path):
    config = load_jupytext_configuration_file(str(BOOK / "jupytext.toml"))
    text = chapter.read_text(encoding="utf-8")
    nb = jupytext.reads(text, fmt="md:myst")
    assert nb.metadata["kernelspec"]["name"] == "python3"
    assert jupytext.writes(nb, fmt="md:myst", config=config) == text


def test_shipped_lab_settings_turn_off_the_news_popup():
    settings = json.loads((ROOT / "jupyter-config" / "ebf.json").read_text(encoding="utf-8"))
    notification = settings["@jupyterlab/apputils-extension:notification"]
    assert notification["fetchNews"] == "false"
    assert notification["checkForUpdates"] is False
    assert settings["@jupyterlab/docmanager-extension:plugin"]["defaultViewers"]["markdown"] == "Jupytext Notebook"
    installed = Path(sys.prefix) / "share" / "jupyter" / "lab" / "settings" / "overrides.d" / "ebf.json"
    if installed.exists():  # the environment.txt set-up installs it; it must be the shipped file
        assert json.loads(installed.read_text(encoding="utf-8")) == settings, (
            f"{installed} is stale: pip install -r environment.txt")
