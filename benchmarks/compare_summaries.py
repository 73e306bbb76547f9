"""Compare two results folders' summary.json key by key: the check that a refactor kept the
behaviour.

    python benchmarks/compare_summaries.py BEFORE_DIR AFTER_DIR [--rtol 1e-9]

Numbers must agree to rtol (relative, with an absolute floor of rtol for values near 0),
strings, booleans and list lengths exactly. Left out: timings (any key ending in
"seconds", "wall_seconds"), the package versions, and paths (which name the folders).
Prints every difference and the number of values compared; exit 1 if any differs.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

IGNORED = {"versions", "file", "mesh_file", "folder", "resume_command", "directory"}


def ignored(key: str) -> bool:
    return key in IGNORED or key.endswith("seconds")


def compare(a, b, path: str, rtol: float, out: list[str]) -> int:
    """Append the differences below path to out; return the number of leaves compared."""
    if isinstance(a, dict) and isinstance(b, dict):
        count = 0
        for key in sorted(set(a) | set(b)):
            if ignored(key):
                continue
            where = f"{path}.{key}" if path else key
            if key not in a or key not in b:
                out.append(f"{where}: only in {'after' if key not in a else 'before'}")
                continue
            count += compare(a[key], b[key], where, rtol, out)
        return count
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out.append(f"{path}: {len(a)} items before, {len(b)} after")
            return 1
        return sum(compare(x, y, f"{path}[{i}]", rtol, out) for i, (x, y) in enumerate(zip(a, b)))
    numbers = (int, float)
    if isinstance(a, numbers) and isinstance(b, numbers) and not isinstance(a, bool):
        if not (math.isclose(a, b, rel_tol=rtol, abs_tol=rtol) or (a != a and b != b)):
            out.append(f"{path}: {a!r} before, {b!r} after")
        return 1
    if a != b:
        out.append(f"{path}: {a!r} before, {b!r} after")
    return 1


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("before")
    parser.add_argument("after")
    parser.add_argument("--rtol", type=float, default=1e-9)
    args = parser.parse_args(argv)
    summaries = [
        json.loads((Path(d) / "summary.json").read_text()) for d in (args.before, args.after)
    ]
    out: list[str] = []
    count = compare(*summaries, "", args.rtol, out)
    for line in out:
        print(line)
    print(f"{count} values compared, {len(out)} differ (rtol {args.rtol:g})")
    return 1 if out else 0


if __name__ == "__main__":
    sys.exit(main())
