"""The product's text speaks of the product: no file dates or explains anything by rounds
of development work (results are dated by date and commit), and no page points outside
the repository."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
WORDS = re.compile(
    r"session [0-9]|session-[0-9]|_session[0-9]|issue [0-9]|this session|"
    r"earlier session|_s1[0-9]|\bround [0-9]|\brounds? of (development )?work",
    re.IGNORECASE,
)
SUFFIXES = {".md", ".yaml", ".yml", ".json", ".txt", ".csv", ".py", ".toml", ".cff"}


def _files():
    yield ROOT / "README.md"
    yield ROOT / "CHANGELOG.md"
    for folder in ("docs", "cases", "sweeps", "benchmarks", "softfoam_app"):
        for path in sorted((ROOT / folder).rglob("*")):
            if path.is_file() and "_build" not in path.parts and "_autosummary" not in path.parts:
                yield path


def test_no_round_of_work_in_text_or_paths():
    hits = []
    for path in _files():
        rel = path.relative_to(ROOT)
        if WORDS.search(str(rel)):
            hits.append(f"{rel}: in the path")
        if path.suffix in SUFFIXES:
            for number, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
                if WORDS.search(line):
                    hits.append(f"{rel}:{number}: {line.strip()[:100]}")
    assert not hits, "\n".join(hits)


def test_no_page_or_source_depends_on_a_file_outside_the_repository():
    """Pages and code cite the theory pages (docs/theory), never a file a clone lacks."""
    tests = sorted((ROOT / "tests").rglob("*.py"))
    hits = [
        f"{path.relative_to(ROOT)}:{n}"
        for path in [*_files(), *tests]
        if path.suffix in {".md", ".py", ".yaml"} and path != Path(__file__)
        for n, line in enumerate(path.read_text().splitlines(), 1)
        if "../shared" in line or "MODEL.md" in line
    ]
    assert not hits, hits
