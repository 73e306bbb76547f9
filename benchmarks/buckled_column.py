"""W_eff of a column of mirror cells, its inner walls free to buckle, against the one cell.

    .venv/bin/python benchmarks/buckled_column.py CASE [--set KEY=VALUE ...] \
        --rows N [N ...] [--columns M ...] --imperfection E [E ...] --stretches S [S ...] \
        [--json JSON]

The mirror cell holds every wall that lies on one of its mirror lines straight: for the
triangle lattice, its horizontal walls, which a lateral contraction compresses. A column
of N mirror cells (one wide, N high; the same boundary conditions: u_x = 0 on the left,
u_y = 0 at the bottom, the top pulled to the stretch, the right edge free of net force)
has N - 1 rows of such walls inside, free to bow. A uniform load E mu / H per unit area
in -y (H the column's height) is the imperfection that lets them: the column is driven to
each stretch with it, then balanced again without it (the state stays buckled where that
is stable), and its W_eff compared with the single cell's. E = 0 follows the straight
path. Prints a line a (rows, imperfection, stretch) and writes the JSON.
"""

from __future__ import annotations

import argparse
import itertools
import json
import sys
from pathlib import Path


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("case")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    parser.add_argument("--rows", nargs="+", type=int, required=True)
    parser.add_argument("--columns", nargs="+", type=int, default=[1])
    parser.add_argument("--imperfection", nargs="+", type=float, default=[0.1])
    parser.add_argument("--stretches", nargs="+", type=float, required=True)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args(argv)
    import softfoam_app  # noqa: F401  (dolfinx_solver before dolfinx, where present)
    from softfoam_app.case.loading import load_case
    from softfoam_app.measure.effective import buckled_column_curve as column_curve

    case = load_case(args.case, args.set)
    reference = {row["stretch"]: row for row in column_curve(case, 1, 0.0, args.stretches)}
    result = {"case": args.case, "set": args.set, "columns": []}
    for rows, columns, imperfection in itertools.product(
        args.rows, args.columns, args.imperfection
    ):
        curve = column_curve(case, rows, imperfection, args.stretches, columns)
        for row in curve:
            cell = reference[row["stretch"]]
            row["against_cell"] = row["W_eff"] / cell["W_eff"] - 1
            print(
                f"{rows} x {columns} cells, imperfection {imperfection:g}, stretch "
                f"{row['stretch']:.4g}: W_eff {row['W_eff']:.6g} ({row['against_cell']:+.2%} "
                f"against the cell's {cell['W_eff']:.6g}), lateral stretch "
                f"{row['lateral_stretch']:.4f} (cell {cell['lateral_stretch']:.4f})",
                flush=True,
            )
        result["columns"].append(
            {"rows": rows, "columns": columns, "imperfection": imperfection, "curve": curve}
        )
    result["cell"] = list(reference.values())
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(result, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
