"""Sphinx extension: the case-key reference, generated from the schema at build time.

A page holds the marker line ``<!-- case-reference -->``; when Sphinx reads it, the marker
is replaced by `softfoam_app.reference.markdown()` (every key of every case schema, from
the pydantic models), with its headings moved one level up to sit under the page title.
Nothing generated is committed, so the page cannot go stale. The marker
``<!-- cli-parser -->`` becomes a sphinx-argparse directive for the parser behind the
`softfoam` console script. Both look the code up (the reference module by name, the CLI
through the entry point), so moving modules inside the package does not break the site.

The same hook makes the plain-text docstrings of the package safe for autodoc: they are
prose with indented examples, not reStructuredText, so each is shown as it is written.
"""

from __future__ import annotations

import re
from pathlib import Path

MARKER = "<!-- case-reference -->"
CLI_MARKER = "<!-- cli-parser -->"


def _find_module(name: str):
    """The package's module called `name`, wherever the package layout puts it."""
    import importlib
    import pkgutil

    import softfoam_app

    for info in pkgutil.walk_packages(softfoam_app.__path__, "softfoam_app."):
        if info.name.rsplit(".", 1)[-1] == name:
            return importlib.import_module(info.name)
    raise RuntimeError(f"case_reference: no module named {name!r} in softfoam_app")


def _cli_directive() -> str:
    """An argparse directive for the parser behind the `softfoam` console script."""
    import importlib
    from importlib.metadata import entry_points

    (script,) = [e for e in entry_points(group="console_scripts") if e.name == "softfoam"]
    module_name = script.value.split(":")[0]
    module = importlib.import_module(module_name)
    factories = [
        f for f in ("build_parser", "_parser", "parser", "make_parser") if hasattr(module, f)
    ]
    if not factories:
        raise RuntimeError(f"case_reference: {module_name} has no parser factory")
    return f"```{{argparse}}\n:module: {module_name}\n:func: {factories[0]}\n:prog: softfoam\n```"


def _reference() -> str:
    from softfoam_app.case import reference

    text = reference.markdown()
    # The generator writes ### for each schema; under a page title that is one level too deep.
    text = re.sub(r"^#(#+) ", r"\1 ", text, flags=re.MULTILINE)
    text = text.replace(f"`{reference.COMMAND}`", "`softfoam_app.reference.markdown()`")
    # The docstrings name documentation files by path; make those links of this site.
    return _DOC_PATH.sub(_page_link, text)


# A documentation page named by its path from the repository root (docs/....md).
_DOC_PATH = re.compile(r"docs/([A-Za-z0-9_/.-]+?\.md)")
DOCS = Path(__file__).resolve().parents[1]


def _page_link(match: re.Match) -> str:
    """A link to the page a path names, titled by the page's first heading (the path is
    left as written where no such page exists)."""
    page = DOCS / match.group(1)
    if not page.is_file():
        return match.group(0)
    titles = [line[2:].strip() for line in page.read_text().splitlines() if line.startswith("# ")]
    title = titles[0] if titles else match.group(1)
    # The reference page sits one folder below docs/.
    return f"[{title}](../{match.group(1)})"


def _optional_entries(app, docname, text):
    """Toctree lines written `?name` are kept (as `name`) only where that page exists.

    Pages that other people add (a cluster guide, a steady-state scene) then join the
    site when they land, and the site builds warning-free before they do.
    """
    folder = (Path(app.srcdir) / docname).parent

    def keep(match):
        target = match.group(2)
        exists = any((folder / (target + suffix)).is_file() for suffix in (".md", ".rst"))
        return f"{match.group(1)}{target}" if exists else ""

    return re.sub(r"^(\s*)\?(\S+)[ \t]*$", keep, text, flags=re.MULTILINE)


def _source_read(app, docname, source):
    text = source[0]
    if MARKER in text:
        text = text.replace(MARKER, _reference())
    if CLI_MARKER in text:
        text = text.replace(CLI_MARKER, _cli_directive())
    if "\n?" in text:
        text = _optional_entries(app, docname, text)
    source[0] = text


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
