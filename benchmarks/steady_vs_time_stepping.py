"""Steady states against time stepping on the same mesh: G(v) at the speeds time stepping
measured, for both discretisations of the streamwise term, at several band sizes.

    .venv/bin/python benchmarks/steady_vs_time_stepping.py tests/cases/steady_strip.yaml \
        --sizes 0.5 0.25 0.125 --stretches 2.3 2.6 3.0 \
        --out docs/results/steady_state/DATE_COMMIT/vs_time_stepping.json

For each band size: one time-stepping run with the case's steady section removed and the
hold stretches given (each level's v from its steady window), then the steady state at
each of those speeds with `steady.streamwise` supg and galerkin. The time-stepping runs
are kept in --work (default results/steady_vs_time_stepping, not committed) and reused
when complete, so an interrupted study resumes at the size it stopped in. G of a level
is W_eff H at its hold stretch; the steady G at the same v is compared with it.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from mpi4py import MPI

import softfoam_app  # noqa: F401  (dolfinx_solver before dolfinx)
from softfoam_app import log
from softfoam_app.case.loading import load_case
from softfoam_app.runner import run_case
from softfoam_app.steady import solve_points

# Time stepping converged in time for this comparison: BDF2 with small damage steps
# (halving damage_increment and dt_max moves v by under 0.1 %, docs/steady_state.md).
TIME_STEPPING = [
    "solver.time_scheme=bdf2",
    "solver.damage_increment=0.03",
    "solver.dt_max=0.1",
    "solver.target_iterations=4",
    "loading.ramp_time=0.5",
    "loading.max_time=200",
    "loading.stop_before_end=4",
    "loading.arrest_time=20",
]
SCHEMES = ("supg", "galerkin")


def time_stepped(args, h: float, folder: Path) -> dict:
    summary_path = folder / "summary.json"
    if summary_path.exists():
        summary = json.loads(summary_path.read_text())
        if summary.get("status") in ("done", "incomplete") and len(summary["levels"]) == len(
            args.stretches
        ):
            return summary
    case = load_case(
        args.case,
        [
            *args.overrides,
            f"mesh.size_band={h}",
            "steady=null",
            "output.fields=false",
            f"loading.hold_stretches={json.dumps(args.stretches)}",
            *TIME_STEPPING,
        ],
    )
    return run_case(case, str(folder), progress=False)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("case")
    p.add_argument("--sizes", type=float, nargs="+", default=[0.5, 0.25])
    p.add_argument("--stretches", type=float, nargs="+", default=[2.3, 2.6, 3.0])
    p.add_argument("--out", required=True)
    p.add_argument("--work", default=None, help="folder of the time-stepping runs")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    args = p.parse_args()
    comm = MPI.COMM_WORLD
    out = Path(args.out)
    work = Path(args.work or "results/steady_vs_time_stepping")
    rows = []
    for h in args.sizes:
        summary = time_stepped(args, h, work / f"ts_h{h:g}")
        ts_seconds = sum(lv.get("wall_seconds", 0.0) for lv in summary["levels"])
        levels = [lv for lv in summary["levels"] if lv.get("status") == "steady"]
        speeds = sorted((lv["v"] for lv in levels), reverse=True)
        steady = {}
        for scheme in SCHEMES:
            case = load_case(
                args.case,
                [
                    *args.overrides,
                    f"mesh.size_band={h}",
                    f"steady.speeds={json.dumps(speeds)}",
                    f"steady.streamwise={scheme}",
                ],
            )
            t = time.perf_counter()
            result = solve_points(case, comm)
            steady[scheme] = {
                "points": {round(q["v"], 9): q["G"] for q in result["points"]},
                "seconds": time.perf_counter() - t,
                "dofs": result["model"].base.num_dofs(),
            }
        for lv in levels:
            row = {
                "size_band": h,
                "stretch": lv["stretch"],
                "v": lv["v"],
                "G_time_stepping": lv["G"],
                "time_stepping_seconds": lv.get("wall_seconds"),
                "dofs": steady["supg"]["dofs"],
            }
            for scheme in SCHEMES:
                G = steady[scheme]["points"][round(lv["v"], 9)]
                row[f"G_{scheme}"] = G
                row[f"difference_{scheme}"] = G / lv["G"] - 1
            rows.append(row)
        log.info(
            f"h = {h:g}: time stepping {ts_seconds:.0f} s, steady "
            + ", ".join(f"{s} {steady[s]['seconds']:.1f} s" for s in SCHEMES)
        )
    log.info(" h_band  stretch   v (TS)   G (TS)   G supg  (diff)    G galerkin (diff)")
    for r in rows:
        log.info(
            f"{r['size_band']:7.4g} {r['stretch']:8.3f} {r['v']:8.4f} {r['G_time_stepping']:8.4f}"
            f" {r['G_supg']:8.4f} ({r['difference_supg']:+.2%})"
            f" {r['G_galerkin']:8.4f} ({r['difference_galerkin']:+.2%})"
        )
    if comm.rank == 0:
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(
            json.dumps({"case": args.case, "overrides": args.overrides, "rows": rows}, indent=2)
            + "\n"
        )


if __name__ == "__main__":
    main()
