"""Sphinx configuration of the book's website (built by tools/build_book.py).

tools/build_book.py assembles the sources in _build/site_src (the executed chapters as
notebooks, this folder's front page, the generated API pages) and runs sphinx-build with
``-c docs``, so this file is the configuration. MyST-NB reads the notebooks without executing
them (the build tool executed them already); MathJax comes from a pinned PyPI package and is
served from the site (see _ext/ebf_site.py); nothing is loaded from the network.
"""

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))
sys.path.insert(0, str(HERE.parent))  # this repository's ebf and data_generators

project = "Belief Functions: an executable textbook"
author = "the ebf authors, after T. Reineking's thesis (2014)"
copyright = "the ebf authors"
html_title = project

extensions = [
    "myst_nb",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "ebf_site",
]
exclude_patterns = ["downloads/**", "**.ipynb_checkpoints", "jupyter_execute"]
root_doc = "index"

# --- MyST and MyST-NB --------------------------------------------------------------------
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence"]
myst_heading_anchors = 3
nb_execution_mode = "off"  # tools/build_book.py executed the chapters
nb_ipywidgets_js = {}  # widget views would need JavaScript from a CDN: never load it
nb_mime_priority_overrides = [
    ("html", "application/vnd.jupyter.widget-view+json", None),  # the static snapshot instead
    ("html", "application/vnd.jupyter.widget-state+json", None),
]
nb_merge_streams = True
suppress_warnings = [
    "mystnb.unknown_mime_type",
    "myst.header",
    "ref.python",  # short type names in docstrings ("n", "shape") that several classes define
]

# --- math: MathJax 3 from _static/mathjax (copied there by ebf_site) ---------------------
mathjax_path = "mathjax/tex-mml-chtml.js"
mathjax3_config = {
    "tex": {"tags": "none"},  # the thesis numbers come from \tag{...}
    "options": {"processHtmlClass": "tex2jax_process|mathjax_process|math|output_area"},
}

# --- API reference -----------------------------------------------------------------------
autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_default_options = {"undoc-members": False}
napoleon_google_docstring = False
napoleon_numpy_docstring = True
napoleon_use_rtype = False
napoleon_use_ivar = True  # "Attributes" sections as fields: no second description of a dataclass field

# --- HTML: sphinx-book-theme --------------------------------------------------------------
html_theme = "sphinx_book_theme"
html_static_path = ["_static"]
html_css_files = ["ebf.css"]
html_last_updated_fmt = None
html_copy_source = True  # the theme's download button offers the source notebook
html_theme_options = {
    "use_download_button": True,
    "use_fullscreen_button": False,
    "use_repository_button": False,
    "show_toc_level": 2,
    "show_navbar_depth": 1,
    "home_page_in_toc": True,
    "navigation_with_keys": True,
}
