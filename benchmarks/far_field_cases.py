"""What each case's strip stores ahead of its crack, against G = W_eff H.

    .venv/bin/python benchmarks/far_field_cases.py CASE [CASE ...] [--set KEY=VALUE ...] \
        --out FOLDER [--json JSON]

Runs each case's loading ramps only (`loading.max_time` just past `loading.ramp_time`, no
field output), one results folder a case under FOLDER, and prints each hold level's
G_far_field (the strip's strain energy per unit length in the window ahead of the crack at
the end of the ramp, summary.json) against its G, with the window. A strip whose far field
is its mirror cell's gives a ratio near 1 (within what the pre-crack's field leaves in the
window, a few tenths of a per cent).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("cases", nargs="+")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    parser.add_argument("--out", required=True, type=Path)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args(argv)
    import softfoam_app  # noqa: F401  (dolfinx_solver before dolfinx, where present)
    from softfoam_app.case.loading import load_case
    from softfoam_app.cli import main as softfoam

    rows = []
    for path in args.cases:
        case = load_case(path, args.set)
        ramp = case.loading.ramp_time
        folder = args.out / Path(path).stem
        overrides = [item for pair in (("--set", s) for s in args.set) for item in pair]
        softfoam(
            [
                "run",
                path,
                *overrides,
                "--set",
                f"loading.max_time={1.05 * ramp}",
                "--set",
                "output.fields=false",
                "--out",
                str(folder),
            ]
        )
        summary = json.loads((folder / "summary.json").read_text())
        for level in summary["levels"]:
            far = level.get("G_far_field")
            row = {
                "case": path,
                "stretch": level["stretch"],
                "G": level["G"],
                "G_far_field": far,
                "far_field_window": level.get("far_field_window"),
                "ratio": None if far is None else far / level["G"],
                "dofs": summary["mesh"]["dofs"],
            }
            rows.append(row)
            ratio = "-" if far is None else f"{row['ratio'] - 1:+.2%}"
            print(
                f"{path}: stretch {level['stretch']:.4g}, G {level['G']:.5g}, "
                f"G_far_field {far if far is None else format(far, '.5g')} ({ratio})",
                flush=True,
            )
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps({"set": args.set, "levels": rows}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
