"""The built documentation site's internal links all resolve (docs/tools/check_links.py).

`make docs` runs the checker after Sphinx; here it is tested on a small made-up site, and
run over the real one when it has been built (skipped, with the reason, when not).
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SITE = ROOT / "docs" / "_build" / "html"
_spec = importlib.util.spec_from_file_location(
    "check_links", ROOT / "docs" / "tools" / "check_links.py"
)
check_links = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(check_links)


def test_the_checker_finds_broken_files_and_fragments(tmp_path):
    (tmp_path / "sub").mkdir()
    (tmp_path / "index.html").write_text(
        '<a href="sub/page.html#here">ok</a><a href="sub/page.html#gone">bad anchor</a>'
        '<a href="missing.html">bad file</a><a href="https://example.org/x">external</a>'
        '<img src="sub/pic.png"><a href="#top" id="top">self</a>'
    )
    (tmp_path / "sub" / "page.html").write_text(
        '<h1 id="here">x</h1><a href="../index.html">up</a>'
    )
    (tmp_path / "sub" / "pic.png").write_bytes(b"")
    problems = check_links.broken_links(tmp_path)
    assert len(problems) == 2, problems
    assert any("#gone" in p for p in problems) and any("missing.html" in p for p in problems)
    assert check_links.main([str(tmp_path)]) == 1
    assert check_links.main([str(tmp_path / "nowhere")]) == 2


@pytest.mark.skipif(
    not (SITE / "index.html").is_file(),
    reason="the documentation site has not been built (run `make docs`)",
)
def test_every_internal_link_of_the_built_site_resolves():
    assert check_links.broken_links(SITE) == []


def test_relative_links_of_the_markdown_sources_exist():
    # What GitHub renders from the repository (the README points into docs/) must resolve too.
    import re

    pages = [ROOT / "README.md", ROOT / "CHANGELOG.md"] + [
        p
        for p in (ROOT / "docs").rglob("*.md")
        if "_build" not in p.parts and "results" not in p.parts and "_autosummary" not in p.parts
    ]
    broken = []
    for page in pages:
        for target in re.findall(r"\]\(([^)\s]+)\)", page.read_text()):
            path = target.split("#")[0]
            if (
                path
                and not path.startswith(("http:", "https:", "mailto:"))
                and not (page.parent / path).exists()
            ):
                broken.append(f"{page.relative_to(ROOT)}: {target}")
    assert not broken, broken
