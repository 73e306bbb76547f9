"""Time discretisation and step control against accuracy: solver.time_scheme (euler, bdf2)
and solver.error_tolerance on the two quick bench scenes.

    .venv/bin/python benchmarks/time_steps.py --out DIR        # about 10 min on one core
    .venv/bin/python benchmarks/time_steps.py --only honeycomb_P1P1_n3 --out DIR

Every run is the bench's --quick scene (benchmarks/bench.py: the bulk strip at 0.5 r on
the short strip, the tiny honeycomb with 3 elements across a wall) with the shipped cases'
Newton settings (rtol 1e-4, target_iterations 3) and one step control. The error of
Gamma_0 and of each level's crack speed v is measured against the same scene's run with
the finest step control (bdf2, error_tolerance 3e-4): the time-converged answer on that
mesh, so what is left is the error of the time stepping alone. Wall times are those of
this invocation's runs, one after another (reused runs keep theirs: use a new --out).
Writes time_steps.json and time_steps.md to the output folder and prints the table.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

try:  # python -m benchmarks.time_steps, or imported as benchmarks.time_steps
    from benchmarks import bench
except ImportError:  # python benchmarks/time_steps.py: its folder is first on sys.path
    import bench

SCENES = ["bulk_P1P1_h0.5", "honeycomb_P1P1_n3"]
NEWTON = ["solver.rtol=1e-4", "solver.target_iterations=3"]
VARIANTS = [  # name, extra --set; the last is each scene's reference
    ("euler", []),
    ("euler, 1e-2", ["solver.error_tolerance=1e-2"]),
    ("euler, 3e-3", ["solver.error_tolerance=3e-3"]),
    ("euler, 1e-3", ["solver.error_tolerance=1e-3"]),
    ("bdf2", ["solver.time_scheme=bdf2"]),
    ("bdf2, 3e-2", ["solver.time_scheme=bdf2", "solver.error_tolerance=3e-2"]),
    ("bdf2, 1e-2", ["solver.time_scheme=bdf2", "solver.error_tolerance=1e-2"]),
    ("bdf2, 3e-3", ["solver.time_scheme=bdf2", "solver.error_tolerance=3e-3"]),
    ("bdf2, 1e-3", ["solver.time_scheme=bdf2", "solver.error_tolerance=1e-3"]),
    ("bdf2, 3e-4 (reference)", ["solver.time_scheme=bdf2", "solver.error_tolerance=3e-4"]),
]


def folder_name(variant: str) -> str:
    return variant.split(" (")[0].replace(", ", "_")


def speeds(folder: Path) -> list[float | None]:
    summary = json.loads((folder / "summary.json").read_text())
    return [level.get("v") for level in summary["levels"]]


def add_errors(rows: list[dict]) -> None:
    """Gamma_0 and v errors against the scene's reference (its last row), wall time
    against its first (the shipped euler)."""
    reference, first = rows[-1], rows[0]
    for row in rows:
        row["gamma_0_error"] = (
            row["gamma_0"] / reference["gamma_0"] - 1
            if row["gamma_0"] and reference["gamma_0"]
            else None
        )
        errors = [abs(v / v_ref - 1) for v, v_ref in zip(row["v"], reference["v"]) if v and v_ref]
        row["v_error_max"] = max(errors) if errors else None
        row["wall_ratio"] = row["wall_seconds"] / first["wall_seconds"]


def _percent(x):
    return "-" if x is None else f"{100 * x:+.2f} %"


def format_table(rows: list[dict]) -> str:
    lines = [
        "| scene | step control | steps | rejected | Newton | N/step | steps/h adv | "
        "LU/h adv | wall s | wall / euler | Gamma_0 | its error | largest v error |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        attempts = r["accepted_steps"] + r["rejected_steps"]
        lines.append(
            f"| {r['scene_name']} | {r['variant']} | {r['accepted_steps']} | "
            f"{r['rejected_steps']} ({100 * r['rejected_steps'] / attempts:.1f} %) | "
            f"{r['newton_iterations']} | {r['newton_per_step']:.2f} | "
            f"{r['steps_per_element_advance']:.2f} | "
            f"{r['lu_per_element_advance'] or float('nan'):.1f} | "
            f"{r['wall_seconds']:.1f} | {r['wall_ratio']:.2f} | {r['gamma_0']:.4f} | "
            f"{_percent(r['gamma_0_error'])} | "
            f"{'-' if r['v_error_max'] is None else f'{100 * r["v_error_max"]:.1f} %'} |"
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", required=True, help="output folder (one per measurement)")
    parser.add_argument("--only", nargs="+", choices=SCENES, default=SCENES)
    args = parser.parse_args(argv)
    out = Path(args.out)
    configs = {c["name"]: c for c in bench.configurations(quick=True)}
    started = time.perf_counter()
    rows = []
    for scene in args.only:
        scene_rows = []
        for variant, extra in VARIANTS:
            config = dict(configs[scene])
            config["overrides"] = [*config["overrides"], *NEWTON, *extra]
            folder = out / scene / folder_name(variant)
            if bench.finished(folder):
                print(f"{scene}, {variant}: reusing {folder}", flush=True)
            else:
                info = bench.run_one(config, folder, ranks=1)
                print(
                    f"{scene}, {variant}: {info['wall_seconds']:.1f} s, exit {info['returncode']}",
                    flush=True,
                )
            row = bench.record(config, folder)
            row.update(scene_name=scene, variant=variant, v=speeds(folder))
            scene_rows.append(row)
        add_errors(scene_rows)
        rows += scene_rows
    table = format_table(rows)
    result = {
        "seconds_this_invocation": time.perf_counter() - started,
        "newton": NEWTON,
        "source": bench.source_state(),
        "rows": rows,
    }
    out.mkdir(parents=True, exist_ok=True)
    (out / "time_steps.json").write_text(json.dumps(result, indent=1))
    (out / "time_steps.md").write_text(table + "\n")
    print(table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
