"""The checks that the default honeycomb's Gamma_0 is a real answer, as one table.

Runs (or reuses) each variant of cases/honeycomb_zigzag.yaml below into results/, then
prints a markdown table of Gamma_0 and its change against the default, and writes it with
the level data to docs/honeycomb_zigzag/checks.json. A variant whose folder already holds a
finished run of the same resolved case is not rerun.

    .venv/bin/python benchmarks/honeycomb_checks.py  # everything (about 1.5 h here, euler)
    .venv/bin/python benchmarks/honeycomb_checks.py --only default eta_half
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CASE = "cases/honeycomb_zigzag.yaml"
DEFAULT_G = [0.5353, 0.5969, 0.6944]  # the default levels' G values
G_LEVELS = f"loading.hold_G={DEFAULT_G}"
G_LEVELS_PLUS = f"loading.hold_G={[*DEFAULT_G, 0.77]}"  # and one more
VARIANTS = {
    # name: (what it checks, extra arguments of `softfoam run`, ranks)
    "default": ("the default case", [], 1),
    "np2": ("the same on 2 MPI ranks", [], 2),
    "eta_half": ("viscosity halved", ["--set", "material.viscosity=5e-5"], 1),
    "finer": (
        "1.5x finer mesh (4.5 and 2.25 elements across a wall)",
        ["--set", "mesh.elements_across=4.5", "--set", "mesh.elements_across_far=2.25"],
        1,
    ),
    "far_fine": (
        "the far field as fine as the band (3 elements across everywhere)",
        ["--set", "mesh.elements_across_far=3.0"],
        1,
    ),
    "double": (
        "strip twice as long and high (16 x 4 cells), same G levels",
        [
            "--set",
            "geometry.cells_x=16",
            "--set",
            "geometry.cells_y=4",
            "--set",
            "geometry.precrack_cells=4",
            "--set",
            "loading.hold_stretches=null",
            "--set",
            G_LEVELS,
        ],
        1,
    ),
    "double_high": (
        "the doubled strip at higher G (its cracks did not start at the default G)",
        [
            "--set",
            "geometry.cells_x=16",
            "--set",
            "geometry.cells_y=4",
            "--set",
            "geometry.precrack_cells=4",
            "--set",
            "loading.hold_stretches=null",
            "--set",
            "loading.hold_G=[0.77, 0.85]",
        ],
        1,
    ),
    # Which of the two dimensions makes the doubled strip tougher: each doubled alone, at
    # the default's G levels and one more (the doubled strip's lowest two did not start).
    "long": (
        "strip twice as long only (16 x 2 cells, pre-crack 4 cells)",
        [
            "--set",
            "geometry.cells_x=16",
            "--set",
            "geometry.precrack_cells=4",
            "--set",
            "loading.hold_stretches=null",
            "--set",
            G_LEVELS_PLUS,
        ],
        1,
    ),
    "high": (
        "strip twice as high only (8 x 4 cells)",
        [
            "--set",
            "geometry.cells_y=4",
            "--set",
            "loading.hold_stretches=null",
            "--set",
            G_LEVELS_PLUS,
        ],
        1,
    ),
    "source_mesh": (
        "the source's discretisation: P1, elements of 0.5 r (under 1 across a wall)",
        ["--set", "mesh.elements_across=0.5", "--set", "mesh.elements_across_far=0.5"],
        1,
    ),
}


def command(name: str) -> list[str]:
    _, extra, ranks = VARIANTS[name]
    base = [
        str(ROOT / ".venv/bin/softfoam"),
        "run",
        CASE,
        "--out",
        f"results/honeycomb_zigzag_{name}" if name != "default" else "results/honeycomb_zigzag",
        *extra,
    ]
    return ([str(ROOT / ".venv/bin/mpiexec"), "-n", str(ranks)] if ranks > 1 else []) + base


def folder(name: str) -> Path:
    return ROOT / command(name)[command(name).index("--out") + 1]


def finished(name: str) -> bool:
    """The variant's folder holds a finished run of the case it would run now."""
    import softfoam_app  # noqa: F401
    from softfoam_app.case.loading import load_case
    from softfoam_app.studies.convergence import finished_run

    _, extra, _ = VARIANTS[name]
    sets = [extra[k + 1] for k, arg in enumerate(extra) if arg == "--set"]
    return finished_run(folder(name), load_case(ROOT / CASE, sets)) is not None


def merged_fit(names) -> dict | None:
    """Gamma_0 from the steady levels of several runs of one strip (same mesh)."""
    import softfoam_app  # noqa: F401
    from softfoam_app.measure.crack import fracture_energy_fit

    levels, dofs = [], None
    for name in names:
        path = folder(name) / "summary.json"
        if not path.exists():
            return None
        s = json.loads(path.read_text())
        levels += s["levels"]
        dofs = s["mesh"]["dofs"]
    fit = fracture_energy_fit(levels)
    if fit.get("gamma_0") is None:
        return None
    return {
        "gamma_0": fit["gamma_0"],
        "gamma_0_stderr": fit.get("gamma_0_stderr"),
        "slope": fit.get("slope"),
        "levels_used": fit.get("levels_used"),
        "dofs": dofs,
        "v": [lv["v"] for lv in levels if lv.get("status") == "steady"],
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", nargs="+", choices=list(VARIANTS))
    parser.add_argument("--table-only", action="store_true", help="run nothing, tabulate")
    args = parser.parse_args()
    names = args.only or list(VARIANTS)
    for name in names:
        if not args.table_only and not finished(name):
            print("running:", " ".join(command(name)), flush=True)
            subprocess.run(command(name), cwd=ROOT, check=False)
    rows, data = [], {}
    base = json.loads((folder("default") / "summary.json").read_text())["gamma_0"]
    for name in VARIANTS:
        path = folder(name) / "summary.json"
        if not path.exists():
            continue
        s = json.loads(path.read_text())
        g0, err = s.get("gamma_0"), s.get("gamma_0_stderr")
        levels = [(lv["stretch"], lv["G"], lv.get("v"), lv["status"]) for lv in s["levels"]]
        data[name] = {
            "what": VARIANTS[name][0],
            "command": " ".join(command(name)),
            "gamma_0": g0,
            "gamma_0_stderr": err,
            "dofs": s["mesh"]["dofs"],
            "ranks": s["ranks"],
            "wall_seconds": s["wall_seconds"]["total"],
            "levels": levels,
            "status": s["status"],
        }
        change = f"{g0 / base - 1:+.2%}" if g0 and name != "default" else ""
        vs = ", ".join(f"{v:.2f}" for _, _, v, _ in levels if v is not None)
        rows.append(
            f"| {name} | {VARIANTS[name][0]} | {s['mesh']['dofs']} | {s['ranks']} | "
            f"{g0:.4f} +- {err or 0:.4f} | {change} | {vs} | "
            f"{s['wall_seconds']['total']:.0f} |"
            if g0
            else f"| {name} | {VARIANTS[name][0]} | {s['mesh']['dofs']} | {s['ranks']} | "
            f"- | | {vs} | {s['wall_seconds']['total']:.0f} |"
        )
    merged = merged_fit(("double", "double_high"))
    if merged:
        data["double_all_levels"] = merged
        g0, err = merged["gamma_0"], merged["gamma_0_stderr"]
        rows.append(
            f"| double + double_high | the doubled strip, fit over all its steady levels "
            f"| {merged['dofs']} | 1 | {g0:.4f} +- {err or 0:.4f} | {g0 / base - 1:+.2%} "
            f"| {', '.join(f'{v:.2f}' for v in merged['v'])} | |"
        )
    table = [
        "| run | what | dofs | ranks | Gamma_0 (r Wc) | change | v at the levels | wall s |",
        "|---|---|---|---|---|---|---|---|",
        *rows,
    ]
    print("\n".join(table))
    out = ROOT / "docs" / "honeycomb_zigzag"
    out.mkdir(parents=True, exist_ok=True)
    (out / "checks.json").write_text(json.dumps(data, indent=1))
    (out / "checks.md").write_text("\n".join(table) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
