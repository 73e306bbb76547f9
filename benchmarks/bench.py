"""Speed against accuracy: the bulk strip and a small honeycomb over resolutions and elements.

    .venv/bin/python benchmarks/bench.py --quick                # 18 min on 2 shared cores
    .venv/bin/python benchmarks/bench.py                        # the full set (hours)
    .venv/bin/python benchmarks/bench.py --quick --out DIR      # default results/bench[_quick]
    .venv/bin/python benchmarks/bench.py --ranks 2              # every run under mpiexec -n 2

Every configuration is its own `softfoam run` subprocess (with --set overrides), so its wall
time and peak resident memory (ru_maxrss from os.wait4 of that child: the largest rank's under
mpiexec) are its own. PETSc's -log_view is switched on through the PETSC_OPTIONS environment
variable and written to log_view.txt in the run's folder; from it come the seconds in
assembly (SNESFunctionEval + SNESJacobianEval), factorisation (MatLUFactorSym + MatLUFactorNum,
or MatLUFactor for SuperLU_DIST)
and triangular solves (MatSolve), and the number of LU factorisations. Steps, rejected steps,
Newton and linear iterations come from summary.json (solver statistics of each level).

Gamma_0 error: against the analytic 2.0268 r Wc for the bulk strip, against the finest
honeycomb run for the honeycomb (whose own error is then 0 and is left off the chart).

The steady scene is the same bulk solid solved as steady states in the crack's frame
(cases/bulk_steady.yaml: G(v) at nine speeds from 3 down to 0.01, Gamma_0 its own v -> 0
intercept), at the time-stepping rows' band sizes, so the two methods sit on one chart.
equal_error (in bench.json and printed) sets each steady row against the cheapest P1P1
time-stepping row whose |Gamma_0 error| is at most the steady row's: its wall time and
factorisations, and the ratios. three_size gives each
method's own extrapolation over its three coarsest sizes, with their summed cost:
time stepping compares its levels at equal crack speed (measure.crack.
equal_speed_extrapolation, as `softfoam converge` does), the steady states extrapolate
each size's v -> 0 intercept (measure.crack.richardson).
Ratios are to each scene's baseline, P1P1 at its coarsest resolution, all measured in one
invocation (reused runs keep the times they were measured with: delete a folder to remeasure).

A run whose folder holds run.json and a finished summary.json is reused, so an interrupted
benchmark goes on where it stopped. Writes bench.json, bench.png (|error| against wall time,
log-log, Pareto front per scene) and table.md to the output folder and prints the table.
docs/results/bench_quick/ holds --quick runs' output (table.md: what each column means).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BULK_CASE = "cases/bulk_strip.yaml"
HONEYCOMB_CASE = "tests/cases/tiny_honeycomb.yaml"
DEFAULT_CASE = "cases/honeycomb_zigzag.yaml"  # `--only honeycomb_default` (full set only)
GAMMA_BULK = 2.0268  # r Wc, the 1D profile of docs/theory/foam.md (summary.json's wins if given)

# --quick: the strip shortened to L = 30 r (15 r of crack path) and the three lowest hold
# levels of cases/bulk_strip.yaml that run steadily at 0.5 r (1.7 arrests there), v of about
# 0.16-1.4. The three fastest (1.85, 1.9, 2.0; v 1.4-3.8) cost the same but put the v -> 0
# intercept far outside the data: Gamma_0 came out +21.8 % at 0.5 r and -6.8 % at 0.25 r
# against +32 % and +8 % from these levels (the band energy agreed: +24 % and +8 %). The tiny
# honeycomb at three hold levels (its file has two; 3.6 runs at v of about 40, far from
# v -> 0) and 2, 3 and 4 elements across a wall (at 4.5 the mirror cell behind W_eff
# stops converging beyond stretch 3.19: "W_eff: no converged solution", exit 2).
QUICK_BULK_SET = ["geometry.length=30", "loading.hold_stretches=[1.75,1.8,1.85]"]
QUICK_HONEYCOMB_SET = ["loading.hold_stretches=[3.2,3.3,3.4]"]
QUICK = {
    "bulk": [
        ("P1P1", 0.5),
        ("P1P1", 0.3535534),
        ("P1P1", 0.25),
        ("P2P1", 0.5),
        ("P2P1", 0.3535534),
    ],
    "honeycomb": [("P1P1", 2.0), ("P1P1", 3.0), ("P1P1", 4.0)],
    "steady": [("P1P1", 0.5), ("P1P1", 0.3535534), ("P1P1", 0.25)],
}
STEADY_CASE = "cases/bulk_steady.yaml"
# --finer: the bulk strip's P1P1 time stepping and the steady states at two finer sizes too,
# so that each method's three-size extrapolation can also use 0.25, 0.177 and 0.125.
FINER = (0.1767767, 0.125)
# Full: the case files' geometry and hold levels (the honeycomb's with one more level).
FULL_BULK_SET: list[str] = []
FULL_HONEYCOMB_SET = ["loading.hold_stretches=[3.1,3.2,3.3,3.4]"]
FULL = {  # MINI and staggered came into the application after the --quick set was fixed
    "bulk": [
        ("P1P1", 0.5),
        ("P1P1", 0.3535534),
        ("P1P1", 0.25),
        ("P1P1", 0.1767767),
        ("P1P1", 0.125),
        ("P2P1", 0.5),
        ("P2P1", 0.3535534),
        ("P2P1", 0.25),
        ("MINI", 0.5),
        ("MINI", 0.3535534),
        ("MINI", 0.25),
        ("P1P1", 0.5, "staggered"),
    ],
    "honeycomb": [("P1P1", 2.0), ("P1P1", 3.0), ("P1P1", 4.0)],
    "steady": [
        ("P1P1", 0.5),
        ("P1P1", 0.3535534),
        ("P1P1", 0.25),
        ("P1P1", 0.1767767),
        ("P1P1", 0.125),
    ],
}

# Every run: no field output and no restart checkpoints (I/O is not what is measured).
COMMON_SET = ["output.fields=false", "output.checkpoint_interval=1e9"]

# PETSc events of -log_view, grouped into the phases reported.
PHASES = {
    "assembly": ("SNESFunctionEval", "SNESJacobianEval"),
    # SuperLU_DIST's factorisations are logged as MatLUFactor, MUMPS's and PETSc's own as
    # MatLUFactorSym + MatLUFactorNum (one package per run, so none is counted twice).
    "factorisation": ("MatLUFactor", "MatLUFactorSym", "MatLUFactorNum"),
    "solve": ("MatSolve",),
}


# ------------------------------------------------------------------ configurations and runs


def configurations(quick: bool, finer: bool = False) -> list[dict]:
    """Every run: name, scene, case file, elements, strategy, resolution, --set overrides.

    A plan entry is (elements, resolution) or (elements, resolution, solver.strategy).
    """
    plan = QUICK if quick else FULL
    if finer:  # both methods two halvings of h^2 further (time stepping P1P1 only)
        extra = [s for s in FINER if s not in {h for e, h, *_ in plan["bulk"] if e == "P1P1"}]
        plan = {
            **plan,
            "bulk": [*plan["bulk"], *(("P1P1", h) for h in extra)],
            "steady": [
                *plan["steady"],
                *(("P1P1", h) for h in FINER if (("P1P1", h) not in plan["steady"])),
            ],
        }
    bulk_set = QUICK_BULK_SET if quick else FULL_BULK_SET
    honeycomb_set = QUICK_HONEYCOMB_SET if quick else FULL_HONEYCOMB_SET
    configs = []
    for elements, size, *rest in plan["bulk"]:
        strategy = rest[0] if rest else "monolithic"
        configs.append(
            {
                "name": f"bulk_{elements}{_tag(strategy)}_h{size:g}",
                "scene": "bulk",
                "case": BULK_CASE,
                "elements": elements,
                "strategy": strategy,
                "resolution": size,
                "resolution_key": "mesh.size_band",
                "overrides": [
                    *bulk_set,
                    f"mesh.size_band={size}",
                    f"solver.elements={elements}",
                    *_elements_set(elements),
                    *_strategy_set(strategy),
                    *COMMON_SET,
                ],
            }
        )
    for elements, across, *rest in plan["honeycomb"]:
        strategy = rest[0] if rest else "monolithic"
        # Finer resolution: more elements across a wall, the far field kept at half of it.
        configs.append(
            {
                "name": f"honeycomb_{elements}{_tag(strategy)}_n{across:g}",
                "scene": "honeycomb",
                "case": HONEYCOMB_CASE,
                "elements": elements,
                "strategy": strategy,
                "resolution": 1.0 / across,
                "resolution_key": "1 / mesh.elements_across",
                "overrides": [
                    *honeycomb_set,
                    f"mesh.elements_across={across}",
                    f"mesh.elements_across_far={across / 2:g}",
                    f"solver.elements={elements}",
                    *_elements_set(elements),
                    *_strategy_set(strategy),
                    *COMMON_SET,
                ],
            }
        )
    for elements, size in plan["steady"]:
        configs.append(
            {
                "name": f"steady_h{size:g}",
                "scene": "steady",
                "case": STEADY_CASE,
                "elements": elements,
                "strategy": "steady",
                "resolution": size,
                "resolution_key": "mesh.size_band",
                "overrides": [f"mesh.size_band={size}", *COMMON_SET],
            }
        )
    if not quick:  # the shipped default honeycomb, as it is: the 2-rank speed-up target
        configs.append(
            {
                "name": "honeycomb_default",
                "scene": "honeycomb_default",
                "case": DEFAULT_CASE,
                "elements": "P1P1",
                "strategy": "monolithic",
                "resolution": 1.0 / 3,
                "resolution_key": "1 / mesh.elements_across",
                "overrides": [*COMMON_SET],
            }
        )
    return configs


def _tag(strategy: str) -> str:
    return "" if strategy == "monolithic" else f"_{strategy}"


def _elements_set(elements: str) -> list[str]:
    # A P1P1 row runs the case's own pressure stabilisation; the other pairs are stable and
    # take none (the schema allows it for P1P1 only).
    return [] if elements == "P1P1" else ["solver.pressure_stabilisation=0"]


def _strategy_set(strategy: str) -> list[str]:
    # The default strategy is left to the case file (its key predates the other strategies).
    return [] if strategy == "monolithic" else [f"solver.strategy={strategy}"]


def command(config: dict, folder: Path, ranks: int) -> list[str]:
    softfoam = [
        sys.executable,
        "-m",
        "softfoam_app.cli",
        "run",
        config["case"],
        "--out",
        str(folder),
        "--quiet",
    ]
    for item in config["overrides"]:
        softfoam += ["--set", item]
    if ranks > 1:
        mpiexec = str(Path(sys.executable).with_name("mpiexec"))
        return [mpiexec, "-n", str(ranks), *softfoam]
    return softfoam


def finished(folder: Path) -> bool:
    run, summary = folder / "run.json", folder / "summary.json"
    if not (run.exists() and summary.exists()):
        return False
    return json.loads(summary.read_text()).get("status") in ("done", "incomplete")


def run_one(config: dict, folder: Path, ranks: int) -> dict:
    """Run one configuration as a child process; wall time and peak memory of that child."""
    folder.mkdir(parents=True, exist_ok=True)
    cmd = command(config, folder, ranks)
    env = dict(os.environ)
    env["PETSC_OPTIONS"] = (
        env.get("PETSC_OPTIONS", "") + f" -log_view :{folder.resolve() / 'log_view.txt'}"
    ).strip()
    start = time.perf_counter()
    with open(folder / "stdout.txt", "w") as out:
        child = subprocess.Popen(cmd, cwd=ROOT, env=env, stdout=out, stderr=subprocess.STDOUT)
        _, status, usage = os.wait4(child.pid, 0)
    wall = time.perf_counter() - start
    child.returncode = os.waitstatus_to_exitcode(status)
    info = {
        "command": cmd,
        "returncode": child.returncode,
        "wall_seconds": wall,
        "peak_memory_mb": usage.ru_maxrss / 1024.0,  # Linux: kilobytes
        "ranks": ranks,
        "date": time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime()),
        "source": source_state(),
    }  # others may commit between runs of one benchmark
    (folder / "run.json").write_text(json.dumps(info, indent=1))
    return info


# ------------------------------------------------------------------ reading a run back


def parse_log_view(text: str) -> dict:
    """Seconds and counts of the PETSc events in a -log_view text (max over ranks)."""
    events = {}
    for line in text.splitlines():
        match = re.match(r"^(\w+)\s+(\d+)\s+[\d.]+\s+([\d.eE+-]+)\s", line)
        if match:
            name, count, seconds = match.groups()
            events[name] = {"count": int(count), "seconds": float(seconds)}
    return events


def phase_times(events: dict) -> dict:
    if not events:
        return {}
    out = {
        phase: sum(events.get(e, {}).get("seconds", 0.0) for e in names)
        for phase, names in PHASES.items()
    }
    out["snes_total"] = events.get("SNESSolve", {}).get("seconds")
    counts = [events[e]["count"] for e in ("MatLUFactorNum", "MatLUFactor") if e in events]
    out["lu_factorisations"] = sum(counts) if counts else None
    out["lu_symbolic"] = events.get("MatLUFactorSym", {}).get("count")
    return out


def lu_cost(timing: dict) -> float | None:
    """The direct solver's whole time, factorisations and triangular solves, in units of
    one factorisation's mean time: what a kept (lagged) factorisation must beat, where the
    count of factorisations alone would flatter it."""
    lu, factor_s, solve_s = (timing.get(k) for k in ("lu_factorisations", "factorisation", "solve"))
    if not lu or not factor_s or solve_s is None:
        return None
    return (factor_s + solve_s) * lu / factor_s


def record(config: dict, folder: Path) -> dict:
    """One row of bench.json from the run's summary.json, run.json and log_view.txt."""
    summary = json.loads((folder / "summary.json").read_text())
    run = json.loads((folder / "run.json").read_text())
    log = folder / "log_view.txt"
    timing = phase_times(parse_log_view(log.read_text())) if log.exists() else {}
    if config["scene"] == "steady":
        return steady_record(config, folder, summary, run, timing)
    levels = summary["levels"]
    solver = [lv["solver"] for lv in levels]
    total = {
        key: sum(s[key] for s in solver)
        for key in ("accepted_steps", "rejected_steps", "newton_iterations", "linear_iterations")
    }
    case = summary["case"]
    precrack = case["geometry"].get("precrack_length")
    if precrack is None:  # a lattice: its pre-crack length is derived, not a case key
        precrack = summary.get("lattice", {}).get("precrack_length")
    advance = (
        sum(max(lv["final_tip"] - precrack, 0.0) for lv in levels) if precrack is not None else None
    )
    element = (
        case["mesh"]["size_band"]
        if config["scene"] == "bulk"
        else summary.get("lattice", {}).get("element_size_band")
    )
    lu = timing.get("lu_factorisations")
    fit = summary.get("fit", {})
    lu_equivalents = lu_cost(timing)
    return {
        **run_fields(config, folder, summary, run),
        "levels": len(levels),
        "levels_fitted": len(fit.get("levels_used", [])),
        "fit_status": fit.get("status"),
        **total,
        "newton_per_step": total["newton_iterations"] / max(total["accepted_steps"], 1),
        "rejected_fraction": total["rejected_steps"]
        / max(total["accepted_steps"] + total["rejected_steps"], 1),
        "wall_seconds": run["wall_seconds"],
        "app_seconds": summary["wall_seconds"],
        "app_total_seconds": summary["wall_seconds"].get("total"),
        "peak_memory_mb": run["peak_memory_mb"],
        "assembly_seconds": timing.get("assembly"),
        "factorisation_seconds": timing.get("factorisation"),
        "solve_seconds": timing.get("solve"),
        "snes_seconds": timing.get("snes_total"),
        "lu_factorisations": lu,
        "lu_symbolic": timing.get("lu_symbolic"),
        "crack_advance": advance,
        "element_size": element,
        "lu_per_element_advance": (lu * element / advance if lu and element and advance else None),
        "lu_cost_per_element_advance": (
            lu_equivalents * element / advance if lu_equivalents and element and advance else None
        ),
        "steps_per_element_advance": (
            total["accepted_steps"] * element / advance if element and advance else None
        ),
        "gamma_0": summary.get("gamma_0"),
        "gamma_0_stderr": summary.get("gamma_0_stderr"),
        "band_energy_0": fit.get("band_energy_0"),
        "band_energy_0_stderr": fit.get("band_energy_0_stderr"),
        "gamma_bulk_analytic": summary.get("gamma_bulk_analytic", GAMMA_BULK),
        "curve": [[lv["v"], lv["G"]] for lv in levels if lv.get("status") == "steady"],
    }


def run_fields(config: dict, folder: Path, summary: dict, run: dict) -> dict:
    """The fields of a bench.json row that every scene has: what was run, where, its mesh."""
    return {
        "name": config["name"],
        "scene": config["scene"],
        "case": config["case"],
        "elements": config["elements"],
        "strategy": config.get("strategy", "monolithic"),
        "resolution": config["resolution"],
        "resolution_key": config["resolution_key"],
        "overrides": config["overrides"],
        "folder": str(folder),
        "status": summary["status"],
        "returncode": run["returncode"],
        "ranks": summary["ranks"],
        "dofs": summary["mesh"]["dofs"],
        "cells": summary["mesh"]["cells"],
    }


def steady_record(config: dict, folder: Path, summary: dict, run: dict, timing: dict) -> dict:
    """One row of bench.json from a steady-state run: its continuation's Newton
    iterations and factorisations, Gamma_0 the v -> 0 intercept of its slowest speeds."""
    cont, fit = summary["continuation"], summary.get("fit") or {}
    row = {key: None for _, key, _ in COLUMNS}
    row.update(
        {
            **run_fields(config, folder, summary, run),
            "levels": len(summary["points"]),
            "levels_fitted": len(fit.get("speeds", [])),
            "newton_iterations": cont["newton_iterations"],
            "wall_seconds": run["wall_seconds"],
            "app_seconds": summary["seconds"],
            "app_total_seconds": summary["seconds"].get("total"),
            "peak_memory_mb": run["peak_memory_mb"],
            "assembly_seconds": None,  # its own Newton, not SNES: no SNES events to sum
            "factorisation_seconds": timing.get("factorisation"),
            "solve_seconds": timing.get("solve"),
            "snes_seconds": timing.get("snes_total"),
            "lu_factorisations": timing.get("lu_factorisations") or cont["factorisations"],
            "lu_symbolic": timing.get("lu_symbolic"),
            "gamma_0": fit.get("gamma_0"),
            "gamma_bulk_analytic": summary.get("gamma_bulk_analytic", GAMMA_BULK),
        }
    )
    return row


# ------------------------------------------------------------------ errors, ratios, front


def add_errors(rows: list[dict]) -> None:
    """Gamma_0 error: bulk against the analytic value, honeycomb against its finest run."""
    finest = {}
    for row in rows:
        if row["scene"] not in ("bulk", "steady") and row["gamma_0"] is not None:
            best = finest.get(row["scene"])
            if best is None or row["resolution"] < best["resolution"]:
                finest[row["scene"]] = row
    for row in rows:
        if row["gamma_0"] is None:
            row["reference"], row["gamma_0_error"] = None, None
        elif row["scene"] in ("bulk", "steady"):
            row["reference"] = "analytic"
            row["gamma_0_error"] = row["gamma_0"] / row["gamma_bulk_analytic"] - 1
        else:
            ref = finest[row["scene"]]
            row["reference"] = ref["name"]
            row["gamma_0_error"] = row["gamma_0"] / ref["gamma_0"] - 1
        # The band energy's v -> 0 intercept (bulk only): the same limit without G's scatter.
        band = row.get("band_energy_0")
        row["band_energy_0_error"] = (
            band / row["gamma_bulk_analytic"] - 1
            if band is not None and row["scene"] == "bulk"
            else None
        )


def baseline(rows: list[dict], scene: str) -> dict | None:
    """P1P1 (monolithic) at the coarsest resolution of a scene."""
    candidates = [
        r
        for r in rows
        if r["scene"] == scene
        and r["elements"] == "P1P1"
        and r.get("strategy", "monolithic") == "monolithic"
    ]
    return max(candidates, key=lambda r: r["resolution"]) if candidates else None


def add_ratios(rows: list[dict]) -> None:
    for row in rows:
        base = baseline(rows, row["scene"])
        row["baseline"] = base["name"] if base else None
        for key in ("wall_seconds", "dofs", "peak_memory_mb"):
            row[f"{key}_ratio"] = _ratio(row[key], base[key] if base else None)
        err, base_err = row["gamma_0_error"], base["gamma_0_error"] if base else None
        row["error_ratio"] = _ratio(
            abs(err) if err is not None else None, abs(base_err) if base_err is not None else None
        )


def _ratio(value, base):
    return value / base if value is not None and base else None


def pareto_front(points: list[tuple[float, float]]) -> list[int]:
    """Indices of the points no other point dominates (both cost and error minimised).

    A point is dominated by one that is no worse in both and better in at least one;
    points with a non-finite coordinate are never on the front. Sorted by cost.
    """
    ok = [i for i, (c, e) in enumerate(points) if math.isfinite(c) and math.isfinite(e)]
    front = []
    for i in ok:
        ci, ei = points[i]
        dominated = any(
            points[j][0] <= ci and points[j][1] <= ei and (points[j][0] < ci or points[j][1] < ei)
            for j in ok
            if j != i
        )
        if not dominated:
            front.append(i)
    return sorted(front, key=lambda i: points[i])


def mark_pareto(rows: list[dict]) -> None:
    """pareto = True for the rows on their scene's front of |error| against wall time."""
    for row in rows:
        row["pareto"] = False
    for scene in {r["scene"] for r in rows}:
        members = [r for r in rows if r["scene"] == scene and r["gamma_0_error"]]
        points = [(r["wall_seconds"], abs(r["gamma_0_error"])) for r in members]
        for i in pareto_front(points):
            members[i]["pareto"] = True


def analyse(rows: list[dict]) -> list[dict]:
    add_errors(rows)
    add_ratios(rows)
    mark_pareto(rows)
    return rows


def time_stepping_rows(rows: list[dict]) -> list[dict]:
    """The bulk strip's P1P1 monolithic time-stepping rows with a Gamma_0, coarsest first."""
    return sorted(
        (
            r
            for r in rows
            if r["scene"] == "bulk"
            and r["elements"] == "P1P1"
            and r.get("strategy") == "monolithic"
            and r["gamma_0_error"] is not None
        ),
        key=lambda r: -r["resolution"],
    )


def cheapest_as_accurate(rows: list[dict], error: float) -> dict | None:
    """The cheapest (wall time) of rows whose |Gamma_0 error| is at most error, or None.
    Not an interpolation: G's error need not fall monotonically with h (on the quick
    strip time stepping's finest sizes land below 2.0268 and farther from it)."""
    good = [r for r in rows if abs(r["gamma_0_error"]) <= error]
    return min(good, key=lambda r: r["wall_seconds"]) if good else None


def equal_error(rows: list[dict]) -> list[dict]:
    """Each steady row against the cheapest time-stepping (P1P1) row at least as accurate."""
    stepping = time_stepping_rows(rows)
    out = []
    for row in (r for r in rows if r["scene"] == "steady" and r["gamma_0_error"] is not None):
        error = abs(row["gamma_0_error"])
        match = cheapest_as_accurate(stepping, error)
        wall = match["wall_seconds"] if match else None
        lus = match["lu_factorisations"] if match else None
        out.append(
            {
                "steady": row["name"],
                "error": error,
                "steady_wall_seconds": row["wall_seconds"],
                "steady_factorisations": row["lu_factorisations"],
                "time_stepping": match["name"] if match else None,
                "time_stepping_error": abs(match["gamma_0_error"]) if match else None,
                "time_stepping_wall_seconds": wall,
                "time_stepping_factorisations": lus,
                "wall_ratio": wall / row["wall_seconds"] if wall else None,
                "factorisation_ratio": (
                    lus / row["lu_factorisations"] if lus and row["lu_factorisations"] else None
                ),
            }
        )
    return out


def three_size(rows: list[dict]) -> list[dict]:
    """Each method's own extrapolation over every three consecutive sizes it ran, with
    their summed cost."""
    from softfoam_app.measure.crack import equal_speed_extrapolation, richardson

    out = []
    steady = sorted(
        (r for r in rows if r["scene"] == "steady" and r["gamma_0"]),
        key=lambda r: -r["resolution"],
    )
    for name, runs in (("time_stepping", time_stepping_rows(rows)), ("steady", steady)):
        for k in range(len(runs) - 2):
            group = runs[k : k + 3]
            sizes = [r["resolution"] for r in group]
            if name == "steady":
                ext = richardson(sizes, [r["gamma_0"] for r in group])
            else:
                ext = equal_speed_extrapolation(sizes, [r["curve"] for r in group])
            value = ext.get("value")
            out.append(
                {
                    "method": name,
                    "sizes": sizes,
                    "status": ext["status"],
                    "gamma_0": value,
                    "error": value / GAMMA_BULK - 1 if value is not None else None,
                    "order": ext.get("order"),
                    "error_estimate": ext.get("error_estimate"),
                    "wall_seconds": sum(r["wall_seconds"] for r in group),
                    "factorisations": (
                        sum(r["lu_factorisations"] for r in group)
                        if all(r["lu_factorisations"] for r in group)
                        else None
                    ),
                }
            )
    return out


# ------------------------------------------------------------------ table and chart

COLUMNS = [  # header, key, format
    ("run", "name", "s"),
    ("dofs", "dofs", "d"),
    ("cells", "cells", "d"),
    ("steps", "accepted_steps", "d"),
    ("rej", "rejected_steps", "d"),
    ("newton", "newton_iterations", "d"),
    ("N/step", "newton_per_step", ".2f"),
    ("linear", "linear_iterations", "d"),
    ("wall s", "wall_seconds", ".1f"),
    ("x wall", "wall_seconds_ratio", ".2f"),
    ("app s", "app_total_seconds", ".1f"),
    ("asm s", "assembly_seconds", ".1f"),
    ("LU s", "factorisation_seconds", ".1f"),
    ("solve s", "solve_seconds", ".1f"),
    ("LUs", "lu_factorisations", "d"),
    ("LU/h adv", "lu_per_element_advance", ".1f"),
    ("LU cost/h adv", "lu_cost_per_element_advance", ".1f"),
    ("steps/h adv", "steps_per_element_advance", ".2f"),
    ("MB", "peak_memory_mb", ".0f"),
    ("fit", "levels_fitted", "d"),
    ("Gamma_0", "gamma_0", ".4f"),
    ("+-", "gamma_0_stderr", ".4f"),
    ("error", "gamma_0_error", "+.1%"),
    ("x |err|", "error_ratio", ".2f"),
    ("band_0", "band_energy_0", ".4f"),
    ("band err", "band_energy_0_error", "+.1%"),
]


def format_table(rows: list[dict]) -> str:
    """A markdown table, one row per run; * marks the Pareto front of its scene."""
    lines = [
        "| " + " | ".join(h for h, _, _ in COLUMNS) + " | front |",
        "|" + "---|" * (len(COLUMNS) + 1),
    ]
    for row in rows:
        cells = []
        for _, key, fmt in COLUMNS:
            value = row.get(key)
            cells.append("-" if value is None else format(value, fmt))
        lines.append("| " + " | ".join(cells) + f" | {'*' if row.get('pareto') else ''} |")
    return "\n".join(lines)


def chart(rows: list[dict], path: Path, extrapolated: list[dict] = ()) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 5.0))
    groups = sorted(
        {
            (r["scene"], r["elements"], r.get("strategy", "monolithic"))
            for r in rows
            if r["gamma_0_error"]
        }
    )
    markers = "os^vDP*X"
    for index, (scene, elements, strategy) in enumerate(groups):
        group = [
            r
            for r in rows
            if (r["scene"], r["elements"], r.get("strategy", "monolithic"))
            == (scene, elements, strategy)
            and r["gamma_0_error"]
        ]
        ax.loglog(
            [r["wall_seconds"] for r in group],
            [abs(r["gamma_0_error"]) for r in group],
            markers[index % len(markers)],
            color=f"C{index % 10}",
            ms=7,
            label=(
                f"steady states {elements}"
                if scene == "steady"
                else f"{scene} {elements}" + _tag(strategy).replace("_", " ")
            ),
        )
        for r in group:
            ax.annotate(
                f"{r['resolution']:.3g}",
                (r["wall_seconds"], abs(r["gamma_0_error"])),
                textcoords="offset points",
                xytext=(5, 4),
                fontsize=7,
            )
    for scene, colour in (("bulk", "k"), ("honeycomb", "0.45"), ("steady", "C3")):
        front = sorted(
            (r for r in rows if r["scene"] == scene and r["pareto"]),
            key=lambda r: r["wall_seconds"],
        )
        if front:
            ax.loglog(
                [r["wall_seconds"] for r in front],
                [abs(r["gamma_0_error"]) for r in front],
                "o",
                mfc="none",
                mec=colour,
                ms=13,
                label=f"on the front ({scene})",
            )
            ax.step(
                [r["wall_seconds"] for r in front],
                [abs(r["gamma_0_error"]) for r in front],
                where="post",
                color=colour,
                ls="--",
                lw=1,
                label=f"Pareto front ({scene})",
            )
    for method, colour in (("time_stepping", "C0"), ("steady", "C1")):
        # Three-size extrapolations within 100 % of the answer (others are off the chart).
        ext = [e for e in extrapolated if e["method"] == method and e["error"] is not None]
        ext = [e for e in ext if abs(e["error"]) < 1]
        if ext:
            ax.loglog(
                [e["wall_seconds"] for e in ext],
                [abs(e["error"]) for e in ext],
                "*",
                color=colour,
                mec="k",
                ms=13,
                label=f"{method.replace('_', ' ')}, three sizes extrapolated (summed time)",
            )
            for e in ext:
                ax.annotate(
                    "-".join(f"{h:.3g}" for h in (e["sizes"][0], e["sizes"][-1])),
                    (e["wall_seconds"], abs(e["error"])),
                    textcoords="offset points",
                    xytext=(6, -9),
                    fontsize=7,
                )
    ax.set_xlabel("wall time of the run [s]")
    ax.set_ylabel("|Gamma_0 error| (bulk: vs 2.0268 r Wc; honeycomb: vs finest run)")
    ax.set_title("Speed against accuracy (labels: size_band, or 1/elements_across)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


# ------------------------------------------------------------------ main


def source_state() -> dict:
    """The commit the runs used and whether softfoam_app/ had uncommitted changes."""

    def git(*args):
        try:
            return subprocess.run(
                ["git", *args], cwd=ROOT, capture_output=True, text=True, timeout=30
            ).stdout.strip()
        except (OSError, subprocess.SubprocessError):
            return None

    changed = git("status", "--porcelain", "--", "softfoam_app")
    return {
        "commit": git("rev-parse", "HEAD"),
        "softfoam_app_changed": changed.splitlines() if changed else [],
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="the small set (about 10 min)")
    parser.add_argument(
        "--finer",
        action="store_true",
        help="also P1P1 time stepping and steady states at h = 0.177 and 0.125 r",
    )
    parser.add_argument("--out", help="output folder (default results/bench[_quick])")
    parser.add_argument("--ranks", type=int, default=1, help="MPI ranks of every run")
    parser.add_argument("--only", nargs="+", help="run only these configuration names")
    parser.add_argument(
        "--bulk-set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="one more --set for every bulk strip run (after the set's own)",
    )
    parser.add_argument(
        "--set",
        dest="all_set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="one more --set for every run, of every scene (after the rest)",
    )
    args = parser.parse_args(argv)
    out = (
        Path(args.out)
        if args.out
        else ROOT / "results" / ("bench_quick" if args.quick else "bench")
    )
    out.mkdir(parents=True, exist_ok=True)
    configs = configurations(args.quick, args.finer)
    for config in configs:
        if config["scene"] == "bulk":
            config["overrides"] += args.bulk_set
        config["overrides"] += args.all_set
    if args.only:
        configs = [c for c in configs if c["name"] in args.only]
    rows, started = [], time.perf_counter()
    for config in configs:
        folder = out / config["name"]
        if finished(folder):
            print(f"{config['name']}: reusing {folder}", flush=True)
        else:
            print(f"{config['name']}: running", flush=True)
            info = run_one(config, folder, args.ranks)
            print(
                f"  {info['wall_seconds']:.1f} s, {info['peak_memory_mb']:.0f} MB, "
                f"exit {info['returncode']}",
                flush=True,
            )
            if not (folder / "summary.json").exists():
                print(f"  no summary.json: see {folder / 'stdout.txt'}", flush=True)
                continue
        rows.append(record(config, folder))
    analyse(rows)
    table = format_table(rows)
    elapsed = time.perf_counter() - started
    compared, extrapolated = equal_error(rows), three_size(rows)
    result = {
        "quick": args.quick,
        "ranks": args.ranks,
        "bulk_set": args.bulk_set,
        "set": args.all_set,
        "seconds_this_invocation": elapsed,
        "sum_of_run_wall_seconds": sum(r["wall_seconds"] for r in rows),
        "gamma_bulk_analytic": GAMMA_BULK,
        "host": {"cpus": os.cpu_count(), "platform": sys.platform},
        "source": source_state(),
        "rows": rows,
        "equal_error": compared,
        "three_size": extrapolated,
    }
    (out / "bench.json").write_text(json.dumps(result, indent=1))
    (out / "table.md").write_text(table + "\n")
    chart(rows, out / "bench.png", extrapolated)
    print(table)
    for c in compared:
        if c["time_stepping"] is None:
            print(f"{c['steady']}: |error| {c['error']:.2%}; no time-stepping run is as accurate")
            continue
        print(
            f"{c['steady']}: |error| {c['error']:.2%} in {c['steady_wall_seconds']:.1f} s, "
            f"{c['steady_factorisations']} factorisations; the cheapest time stepping as "
            f"accurate, {c['time_stepping']} ({c['time_stepping_error']:.2%}): "
            f"{c['time_stepping_wall_seconds']:.1f} s ({c['wall_ratio']:.2f}x), "
            f"{c['time_stepping_factorisations']} factorisations"
        )
    for e in extrapolated:
        if e["gamma_0"] is not None:
            print(
                f"{e['method']}, three sizes {e['sizes']}: Gamma_0 {e['gamma_0']:.4f} "
                f"({e['error']:+.2%}, {e['status']}) in {e['wall_seconds']:.0f} s"
            )
    print(
        f"{elapsed:.0f} s in this invocation (reused runs cost nothing); bench.json, "
        f"table.md and bench.png in {out}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
