"""Sphinx extension: the case-key reference, generated from the schema at build time.

A page holds the marker line ``<!-- case-reference -->``; when Sphinx reads it, the marker
is replaced by `softfoam_app.reference.markdown()` (every key of every case schema, from
the pydantic models), with its headings moved one level up to sit under the page title.
Nothing generated is committed, so the page cannot go stale.

The same hook makes the plain-text docstrings of the package safe for autodoc: they are
prose with indented examples, not reStructuredText, so each is shown as it is written.
"""

from __future__ import annotations

import re

MARKER = "<!-- case-reference -->"


def _reference() -> str:
    from softfoam_app import reference

    text = reference.markdown()
    # The generator writes ### for each schema; under a page title that is one level too deep.
    text = re.sub(r"^#(#+) ", r"\1 ", text, flags=re.MULTILINE)
    text = text.replace(f"`{reference.COMMAND}`", "`softfoam_app.reference.markdown()`")
    return text


def _source_read(app, docname, source):
    if MARKER in source[0]:
        source[0] = source[0].replace(MARKER, _reference())


def _docstring(app, what, name, obj, options, lines):
    if not lines:
        return
    # The package's docstrings are plain text: first line a summary, then prose and
    # indented examples. Keep the summary as text and the rest verbatim.
    summary, rest = lines[0], lines[1:]
    while rest and not rest[0].strip():
        rest = rest[1:]
    escaped = re.sub(r"([\\`*_|])", r"\\\1", summary)
    new = [escaped]
    if rest:
        new += ["", "::", ""] + ["   " + line for line in rest]
    lines[:] = new + [""]


def setup(app):
    app.connect("source-read", _source_read)
    app.connect("autodoc-process-docstring", _docstring)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
