"""Sphinx configuration of the softfoam documentation (MyST Markdown).

Build with `make docs` (warnings are errors). The case-key reference, the CLI page and
the API pages are generated from the package at build time, so they cannot drift.
"""

from __future__ import annotations

import sys
from datetime import date
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

import softfoam_app  # noqa: E402  (the installed package; `make docs` uses .venv)

project = "softfoam"
author = "the softfoam developers"
copyright = f"2026-{date.today().year}, {author}"
release = softfoam_app.__version__
version = release

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinxarg.ext",
    "case_reference",
]

source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
root_doc = "index"
exclude_patterns = [
    "_build",
    "results/**/*.md",
    "**/README.md",
    "honeycomb_zigzag/**",
    "chapter2/**",
    "bench/**",
]
# Markdown under docs/results describes raw outputs; the pages that use them cite them.
# benchmarks/honeycomb_checks.py and chapter2_claims.py still write their tables into
# docs/honeycomb_zigzag/ and docs/chapter2/: move what they write into
# docs/results/<study>/<date>_<commit>/ and the pages by hand.

myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 4
myst_dmath_double_inline = True
suppress_warnings = ["myst.xref_ambiguous"]

autosummary_generate = True
autodoc_default_options = {"members": True, "undoc-members": False}
autodoc_typehints = "none"
autodoc_member_order = "bysource"
autodoc_inherit_docstrings = False

html_theme = "furo"
html_title = f"softfoam {release}"
html_static_path = []
