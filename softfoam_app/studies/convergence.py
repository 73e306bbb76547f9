"""Studies built from whole runs: the crack-band resolution study.

`softfoam converge CASE --sizes 0.5 0.25 0.125` reruns a case with mesh.size_band set to
each size (everything else as in the case), one results folder per size, and compares
Gamma_0 and the band energy (both at v -> 0) against the bulk analytic value, then
extrapolates them to h -> 0 (Richardson) with the observed order: G(v) compared at equal
crack speed (crack.equal_speed_extrapolation, the study's answer), and each size's own
Gamma_0 and band energy. Finished sizes are reused and a size stopped part-way goes on
from its finished levels and its checkpoint, so an interrupted study resumes where it
stopped; hold levels appended to the list run at each size, the finished ones kept.
"""

from __future__ import annotations

import json
from pathlib import Path

from mpi4py import MPI

from softfoam_app import log
from softfoam_app.case.loading import load_case
from softfoam_app.case.schema import Case
from softfoam_app.errors import CaseError, DamagedResults
from softfoam_app.io import restart, results
from softfoam_app.io.results import results_dir
from softfoam_app.measure import crack


def finished_run(folder: Path, case: Case) -> dict | None:
    """The summary of folder's run when it is a finished (done) run of exactly case."""
    path = folder / "summary.json"
    if not path.exists():
        return None
    summary = json.loads(path.read_text())
    if summary.get("status") != "done" or summary.get("case") != case.model_dump(mode="json"):
        return None
    return summary


def run_or_resume(case: Case, folder: Path, comm: MPI.Comm, label: str) -> dict:
    """case's summary from folder: reused when it holds a finished run of case, gone on with
    when it holds one that stopped part-way or has fewer hold levels (its finished levels
    kept, the stopped one from its checkpoint), run afresh otherwise (where the folder holds
    another case's run, the run refuses it with its own message)."""
    from softfoam_app.runner import run_case

    how = None
    if comm.rank == 0:
        summary = finished_run(folder, case)
        how = "reuse" if summary is not None else "run"
        if summary is None and (folder / "case.resolved.yaml").is_file():
            try:
                restart.previous_run(folder, case)
                how = "add" if restart.only_levels_added(folder, case) else "resume"
            except (CaseError, DamagedResults):
                how = "run"  # another case's or a damaged run: the fresh run says which
    how = comm.bcast(how, root=0)
    if how == "reuse":
        log.info(f"{label}: reusing {folder}")
        return comm.bcast(summary if comm.rank == 0 else None, root=0)
    doing = {"add": "adding hold levels to", "resume": "going on with"}
    log.info(f"{label}: " + (f"{doing[how]} {folder}" if how in doing else "running"))
    return run_case(case, str(folder), comm, resume=str(folder) if how in doing else None)


def convergence(
    case_file: str,
    sizes: list[float],
    out: str | None,
    overrides: list[str],
    comm: MPI.Comm = MPI.COMM_WORLD,
) -> dict:
    base = load_case(case_file, overrides)
    if base.steady is not None:  # before any run: its summaries have no levels to fit
        raise CaseError(
            f"{case_file}: a steady case has no time-stepped levels; its mesh study is "
            "studies.steady_convergence.steady_study (what `softfoam converge` runs for it)"
        )
    folder = Path(out) if out else results_dir(base, None).with_name(base.name + "_convergence")
    rows = []
    exact = None
    for size in sizes:
        case = load_case(case_file, [*overrides, f"mesh.size_band={size}"])
        sub = folder / f"h_{size:g}"
        summary = run_or_resume(case, sub, comm, f"size_band {size:g}")
        exact = summary["gamma_bulk_analytic"]
        rows.append(
            {
                "size_band": size,
                "dofs": summary["mesh"]["dofs"],
                "gamma_0": summary["gamma_0"],
                "gamma_0_stderr": summary["gamma_0_stderr"],
                "gamma_0_error": _rel(summary["gamma_0"], exact),
                "band_energy_0": summary["fit"].get("band_energy_0"),
                "band_energy_error": _rel(summary["fit"].get("band_energy_0"), exact),
                "wall_seconds": _wall(summary),
                "folder": str(sub),
                "curve": [
                    [lv["v"], lv["G"]] for lv in summary["levels"] if lv.get("status") == "steady"
                ],
            }
        )
    result = {"case": str(case_file), "gamma_bulk_analytic": exact, "rows": rows}
    for key in ("gamma_0", "band_energy_0"):
        values = [r[key] for r in rows]
        if len(rows) == 3 and all(v is not None for v in values):
            ext = crack.richardson(sizes, values)
            ext["error"] = _rel(ext["value"], exact)
            result[f"{key}_extrapolated"] = ext
    if len(rows) == 3:
        ext = crack.equal_speed_extrapolation(sizes, [r["curve"] for r in rows])
        ext["error"] = _rel(ext["value"], exact)
        result["gamma_0_equal_speed"] = ext
    if comm.rank == 0:
        folder.mkdir(parents=True, exist_ok=True)
    results.write_json_atomic(folder / "convergence.json", result, comm)
    if comm.rank == 0:
        print(format_table(result))
    return result


def _wall(summary: dict) -> float:
    """A size's wall time: its levels' (however many sessions ran them) plus set-up."""
    seconds = summary["wall_seconds"]
    return (
        sum(level["wall_seconds"] for level in summary["levels"])
        + seconds.get("meshing", 0.0)
        + seconds.get("setup", 0.0)
    )


def _rel(value, exact):
    return None if value is None else value / exact - 1


def num(value, fmt: str) -> str:
    """value formatted by fmt, or "-" where there is none."""
    return format(value, fmt) if value is not None else "-"


def format_table(result: dict) -> str:
    lines = [
        f"{'h_band':>7} {'dofs':>7} {'Gamma_0':>9} {'err':>7} {'band_0':>8} {'err':>7} "
        f"{'wall_s':>8}"
    ]
    for r in result["rows"]:
        lines.append(
            f"{r['size_band']:7g} {r['dofs']:7d} {num(r['gamma_0'], '9.4f')} "
            f"{num(r['gamma_0_error'], '+7.1%')} {num(r['band_energy_0'], '8.4f')} "
            f"{num(r['band_energy_error'], '+7.1%')} {r['wall_seconds']:8.0f}"
        )
    ext = result.get("gamma_0_equal_speed")
    if ext and ext["value"] is not None:
        orders = (
            f"{ext['order']:.2f} ({min(ext['orders']):.2f}-{max(ext['orders']):.2f})"
            if ext["order"] is not None
            else "-"
        )
        lines.append(
            f"extrapolated at equal crack speed (v {ext['v_range'][0]:.2f}-"
            f"{ext['v_range'][1]:.2f}): Gamma_0 {ext['value']:.4f} "
            f"(error {num(ext['error'], '+.2%')}, estimate "
            f"+-{ext['error_estimate']:.4f}, observed order {orders}; {ext['status']})"
        )
    elif ext:
        lines.append(f"extrapolated at equal crack speed: not possible ({ext['status']})")
    for key, label in (("gamma_0", "Gamma_0"), ("band_energy_0", "band energy")):
        ext = result.get(f"{key}_extrapolated")
        if ext:
            order = f"{ext['order']:.2f}" if ext["order"] is not None else "-"
            lines.append(
                f"extrapolated {label}: {ext['value']:.4f} "
                f"(error {num(ext['error'], '+.2%')}, estimate +-{ext['error_estimate']:.4f}, "
                f"observed order {order}; {ext['status']})"
            )
    lines.append(f"analytic bulk value: {result['gamma_bulk_analytic']:.4f} r Wc")
    return "\n".join(lines)
