"""Where the Newton solves of runs went, phase by phase, from PETSc's -log_view.

    PETSC_OPTIONS="-log_view :DIR.log_view.txt" softfoam run CASE ... --out DIR
    .venv/bin/python benchmarks/solver_phases.py NAME=DIR ... [--json FILE]

For each run (NAME=DIR: its results folder, whose -log_view output is DIR.log_view.txt
beside it or DIR/log_view.txt inside; or NAME=X.summary.json, a kept summary with
X.log_view.txt beside it): Newton iterations, accepted steps, the levels'
solve seconds and the seconds of each PETSc phase (the Jacobian and the residual
assembly, the LU factorisation's numeric and symbolic parts with the number of analyses,
the triangular solves, the extraction of the reduced matrix), each phase's milliseconds
a Newton iteration, and the solve time's ratio against the first run. The events are the
maxima over ranks; they include whatever else the run solved with PETSc (a reduced
strip's continuum fit, a few seconds of small systems), the same for runs of one case.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench import parse_log_view  # noqa: E402

PHASES = {
    "jacobian": "SNESJacobianEval",
    "residual": "SNESFunctionEval",
    "lu_numeric": "MatLUFactorNum",
    "lu_symbolic": "MatLUFactorSym",
    "triangular_solves": "MatSolve",
    "submatrix": ("MatCreateSubMats", "MatCreateSubMat"),
}


def read_run(name: str, folder: Path) -> dict:
    if folder.name.endswith(".summary.json"):  # a kept summary, its log beside it
        stem = folder.name.removesuffix(".summary.json")
        candidates, summary_file = (folder.with_name(stem + ".log_view.txt"),), folder
    else:
        candidates = (folder.with_name(folder.name + ".log_view.txt"), folder / "log_view.txt")
        summary_file = folder / "summary.json"
    log = next((p for p in candidates if p.exists()), None)
    if log is None:
        raise SystemExit(f"{name}: no -log_view output beside or in {folder}")
    events = parse_log_view(log.read_text())
    summary = json.loads(summary_file.read_text())
    levels = summary["levels"]
    iterations = sum(lv["solver"]["newton_iterations"] for lv in levels)
    row = {
        "name": name,
        "folder": str(folder),
        "ranks": summary.get("ranks"),
        "newton_iterations": iterations,
        "accepted_steps": sum(lv["solver"]["accepted_steps"] for lv in levels),
        "analyses": events.get("MatLUFactorSym", {}).get("count"),
        "final_tip": [lv.get("final_tip") for lv in levels],
        "solve_seconds": summary["wall_seconds"]["solve"],
        "phases_seconds": {},
    }
    for phase, names in PHASES.items():
        names = (names,) if isinstance(names, str) else names
        row["phases_seconds"][phase] = sum(events.get(e, {}).get("seconds", 0.0) for e in names)
    row["ms_per_iteration"] = {
        phase: 1000 * s / max(iterations, 1) for phase, s in row["phases_seconds"].items()
    }
    row["ms_per_iteration"]["solve"] = 1000 * row["solve_seconds"] / max(iterations, 1)
    return row


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", help="NAME=DIR, the first the reference")
    parser.add_argument("--json", type=Path, help="write the rows here")
    args = parser.parse_args(argv)
    rows = []
    for spec in args.runs:
        name, sep, folder = spec.partition("=")
        if not sep:
            parser.error(f"{spec!r}: expected NAME=DIR")
        rows.append(read_run(name, Path(folder)))
    first = rows[0]["solve_seconds"]
    for row in rows:
        row["speed_up"] = first / row["solve_seconds"]
    columns = ["solve", *PHASES]
    print(
        f"{'run':<16} {'ranks':>5} {'Newton':>7} {'analyses':>8} {'solve s':>8} {'x':>6}  "
        + " ".join(f"{c[:10]:>10}" for c in columns)
        + "  (ms an iteration)"
    )
    for row in rows:
        per = row["ms_per_iteration"]
        print(
            f"{row['name']:<16} {row['ranks']!s:>5} {row['newton_iterations']:>7} "
            f"{row['analyses']!s:>8} {row['solve_seconds']:>8.1f} {row['speed_up']:>6.2f}  "
            + " ".join(f"{per[c]:>10.1f}" for c in columns)
        )
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
