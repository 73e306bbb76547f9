"""Check that every internal link of the built site resolves.

    python docs/tools/check_links.py [docs/_build/html]

Reads every HTML page of the built site and checks each `href` and `src` that points
inside it: the file must exist, and a `#fragment` must be an `id` (or a legacy
`name`) on the target page. External links (http:, https:, mailto:) are not followed.
Exit 0 when all resolve, 1 otherwise (one line per broken link), 2 when the site has
not been built. Run by `make docs` after Sphinx.
"""

from __future__ import annotations

import sys
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit


class _Page(HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.links: list[str] = []
        self.ids: set[str] = set()

    def handle_starttag(self, tag, attrs):
        for key, value in attrs:
            if value is None:
                continue
            if key in ("id", "name"):
                self.ids.add(value)
            elif key in ("href", "src") and not (
                tag == "link" and key == "href" and value.startswith("http")
            ):
                self.links.append(value)


def _parse(path: Path) -> _Page:
    page = _Page()
    page.feed(path.read_text(encoding="utf-8", errors="replace"))
    return page


def broken_links(site: Path) -> list[str]:
    """Every internal link of the HTML pages under `site` that does not resolve."""
    site = site.resolve()
    pages = {path: _parse(path) for path in sorted(site.rglob("*.html"))}
    problems = []
    for path, page in pages.items():
        for link in page.links:
            parts = urlsplit(link)
            if parts.scheme or parts.netloc or link.startswith(("mailto:", "javascript:", "data:")):
                continue
            target = path if not parts.path else (path.parent / unquote(parts.path)).resolve()
            if target.is_dir():
                target = target / "index.html"
            where = path.relative_to(site)
            if site not in target.parents and target != site:
                problems.append(f"{where}: {link} leaves the site")
                continue
            if not target.exists():
                problems.append(f"{where}: {link} (no file {target.relative_to(site)})")
                continue
            fragment = unquote(parts.fragment)
            if fragment and target.suffix == ".html":
                ids = pages[target].ids if target in pages else _parse(target).ids
                if fragment not in ids:
                    problems.append(f"{where}: {link} (no #{fragment} on that page)")
    return problems


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    site = Path(args[0] if args else Path(__file__).parents[1] / "_build" / "html")
    if not (site / "index.html").is_file():
        print(f"check_links: no built site at {site} (run `make docs`)", file=sys.stderr)
        return 2
    problems = broken_links(site)
    for line in problems:
        print(f"check_links: broken link in {line}", file=sys.stderr)
    pages = sum(1 for _ in site.rglob("*.html"))
    if problems:
        print(
            f"check_links: {len(problems)} broken internal link(s) in {pages} pages",
            file=sys.stderr,
        )
        return 1
    print(f"check_links: every internal link of {pages} pages resolves")
    return 0


if __name__ == "__main__":
    sys.exit(main())
