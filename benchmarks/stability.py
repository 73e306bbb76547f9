"""Stability study: where each method fails on the tiny strip, and how.

    .venv/bin/python benchmarks/stability.py                     # every scenario, ~20 min
    .venv/bin/python benchmarks/stability.py --only eta0 coarse  # some of them
    .venv/bin/python benchmarks/stability.py --out DIR           # default results/stability

Every scenario is `softfoam run tests/cases/tiny_strip.yaml --set ...` in its own process
(the --set options are printed and stored, so each line of docs/stability.md can be rerun
by hand). From each summary.json it keeps Gamma_0 and its error against the analytic
2.0268 r Wc, the run status, each level's status, run_status and message, the solver
statistics (steps, rejections, Newton iterations, linear solves, alternations) and the
failures the integrator detected (phi rising, pressure checkerboard, staggered iterations
exhausted, steps below dt_min), and writes them all to stability.json in the output folder.
A scenario whose folder already holds a finished summary.json is reused (delete it to rerun).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CASE = "tests/cases/tiny_strip.yaml"

# name -> (what it tests, --set options)
SCENARIOS: dict[str, tuple[str, list[str]]] = {
    "baseline": ("P1P1, monolithic, the case as shipped", []),
    "eta0": ("no viscosity (eta = 0)", ["material.viscosity=0"]),
    "large_steps": (
        "very large time steps: dt_max 50, damage increment 0.99 (no control)",
        ["solver.dt_max=50", "solver.dt_initial=0.5", "solver.damage_increment=0.99"],
    ),
    "large_steps_10": (
        "large time steps: dt_max 10, damage increment 0.5",
        ["solver.dt_max=10", "solver.damage_increment=0.5"],
    ),
    "fixed_dt_0.5": (
        "fixed step 0.5 (dt_min = dt_max), damage increment 0.99",
        [
            "solver.dt_min=0.5",
            "solver.dt_initial=0.5",
            "solver.dt_max=0.5",
            "solver.damage_increment=0.99",
        ],
    ),
    "fixed_dt_2": (
        "fixed step 2 (dt_min = dt_max), damage increment 0.99",
        [
            "solver.dt_min=2",
            "solver.dt_initial=2",
            "solver.dt_max=2",
            "solver.damage_increment=0.99",
        ],
    ),
    "staggered": ("staggered, tolerance 1e-6", ["solver.strategy=staggered"]),
    "staggered_3": (
        "staggered, at most 3 alternations a step, failures only warned",
        [
            "solver.strategy=staggered",
            "solver.staggered_max_iterations=3",
            "solver.on_failure=warn",
        ],
    ),
    "staggered_1": (
        "staggered, 1 alternation a step (one pass), failures only warned",
        [
            "solver.strategy=staggered",
            "solver.staggered_max_iterations=1",
            "solver.on_failure=warn",
        ],
    ),
    "staggered_10": (
        "staggered, at most 10 alternations a step, failures only warned",
        [
            "solver.strategy=staggered",
            "solver.staggered_max_iterations=10",
            "solver.on_failure=warn",
        ],
    ),
    "staggered_3_stop": (
        "staggered, at most 3 alternations, default on_failure (stop)",
        ["solver.strategy=staggered", "solver.staggered_max_iterations=3"],
    ),
    "no_irreversibility": (
        "bound phi <= phi_n dropped, failures only warned",
        ["solver.irreversibility=false", "solver.on_failure=warn"],
    ),
    "no_irreversibility_stop": (
        "bound phi <= phi_n dropped, default on_failure (stop)",
        ["solver.irreversibility=false"],
    ),
    "coarse_1": ("coarse mesh: h = 1 r in the band", ["mesh.size_band=1.0"]),
    "coarse_2": (
        "very coarse mesh: h = 2 r in the band, 4 r outside",
        ["mesh.size_band=2.0", "mesh.size_far=4.0"],
    ),
}
for K in (2, 20, 200, 2000):
    SCENARIOS[f"p1p1_K{K}"] = (f"P1P1, K/mu = {K / 0.2:g}", [f"material.bulk_modulus={K}"])
    SCENARIOS[f"p1p1_stab_K{K}"] = (
        f"P1P1 + stabilisation 0.1, K/mu = {K / 0.2:g}",
        [f"material.bulk_modulus={K}", "solver.pressure_stabilisation=0.1"],
    )
    SCENARIOS[f"mini_K{K}"] = (
        f"MINI, K/mu = {K / 0.2:g}",
        [f"material.bulk_modulus={K}", "solver.elements=MINI"],
    )
SCENARIOS["p1p1_K200"] = ("P1P1, K/mu = 1000 (the baseline)", ["material.bulk_modulus=200"])

LEVEL_KEYS = (
    "accepted_steps",
    "rejected_steps",
    "newton_iterations",
    "linear_solves",
    "alternate_iterations",
    "staggered_unconverged_steps",
    "max_healing",
    "max_pressure_oscillation",
)


def run(name: str, sets: list[str], out: Path) -> dict:
    folder = out / name
    summary_path = folder / "summary.json"
    command = [
        sys.executable,
        "-m",
        "softfoam_app.cli",
        "run",
        CASE,
        "--out",
        str(folder),
        "--quiet",
        "--set",
        "output.fields=false",
    ]
    for s in sets:
        command += ["--set", s]
    wall, returncode, stderr = None, None, ""
    cached = summary_path.is_file() and (folder / "stability_run.json").is_file()
    if cached:
        meta = json.loads((folder / "stability_run.json").read_text())
        wall, returncode, stderr = meta["wall"], meta["returncode"], meta["stderr"]
    else:
        start = time.perf_counter()
        proc = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=3600)
        wall, returncode, stderr = time.perf_counter() - start, proc.returncode, proc.stderr
        folder.mkdir(parents=True, exist_ok=True)
        (folder / "stability_run.json").write_text(
            json.dumps({"wall": wall, "returncode": returncode, "stderr": stderr})
        )
    result = {
        "sets": sets,
        "command": "softfoam run " + CASE + "".join(f" --set '{s}'" for s in sets),
        "returncode": returncode,
        "wall_seconds": wall,
        "warnings": [line for line in stderr.splitlines() if "warning" in line or "error" in line],
    }
    if not summary_path.is_file():
        result["status"] = "no summary"
        return result
    summary = json.loads(summary_path.read_text())
    result.update(
        {
            "status": summary.get("status"),
            "gamma_0": summary.get("gamma_0"),
            "gamma_0_error": summary.get("gamma_0_error"),
            "band_energy_mean": summary.get("band_energy_mean"),
            "dofs": summary.get("mesh", {}).get("dofs"),
        }
    )
    result["levels"] = []
    for level in summary.get("levels", []):
        solver = level.get("solver", {})
        result["levels"].append(
            {
                "stretch": level["stretch"],
                "status": level.get("status"),
                "run_status": level.get("run_status"),
                "message": level.get("message"),
                "v": level.get("v"),
                "band_energy": level.get("band_energy"),
                **{k: solver.get(k) for k in LEVEL_KEYS},
                "failures": {
                    k: {"count": f["count"], "worst": f["worst"]}
                    for k, f in solver.get("failures", {}).items()
                },
            }
        )
    return result


def line(name: str, r: dict) -> str:
    g = r.get("gamma_0")
    gamma = f"{g:.3f} ({r['gamma_0_error']:+.1%})" if g else "-"
    statuses = ",".join((lv["status"] or "?")[:7] for lv in r.get("levels", []))
    failures = sorted({k for lv in r.get("levels", []) for k in lv["failures"]})
    steps = sum(lv["accepted_steps"] or 0 for lv in r.get("levels", []))
    solves = sum(lv["linear_solves"] or 0 for lv in r.get("levels", []))
    osc = max((lv["max_pressure_oscillation"] or 0 for lv in r.get("levels", [])), default=0)
    return (
        f"{name:24s} {gamma:>17s} {statuses:26s} {steps:5d} {solves:6d} {osc:5.2f} "
        f"{r['wall_seconds']:6.1f}  {' '.join(failures)}"
    )


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(ROOT / "results" / "stability"))
    parser.add_argument("--only", nargs="*", help="scenario names (default: all)")
    args = parser.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    names = args.only or list(SCENARIOS)
    unknown = [n for n in names if n not in SCENARIOS]
    if unknown:
        parser.error(f"unknown scenarios {unknown}; known: {', '.join(SCENARIOS)}")
    results_path = out / "stability.json"
    results = json.loads(results_path.read_text()) if results_path.is_file() else {}
    print(
        f"{'scenario':24s} {'Gamma_0 (error)':>17s} {'levels':26s} {'steps':>5s} "
        f"{'solves':>6s} {'osc':>5s} {'wall s':>6s}  failures"
    )
    for name in names:
        what, sets = SCENARIOS[name]
        r = run(name, sets, out)
        r["what"] = what
        results[name] = r
        results_path.write_text(json.dumps(results, indent=2) + "\n")
        print(line(name, r), flush=True)
    print(f"wrote {results_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
