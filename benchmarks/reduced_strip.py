"""The reduced strip against the fully resolved one: Gamma_0, crack speeds, dofs, wall time.

    .venv/bin/python benchmarks/reduced_strip.py RUN_FOLDER [RUN_FOLDER ...]
        [--reference docs/results/reduced_strip/2026-12-22_d04df7e/resolved_reference.json]
        [--out benchmarks/out/reduced_strip.json]

Each RUN_FOLDER is a finished `softfoam run` of a lattice strip (summary.json). A fully
resolved run (no geometry.resolved_rows) is a reference; so is every strip of the
--reference file (the resolved strips' numbers with their provenance). Each reduced run
is set against the reference of the same cells_x, cells_y and precrack_cells: per level
(matched by G) its crack speed and wall time, over the run its dofs and two-level
Gamma_0, with the relative differences and the ratios. Runs of the same strip and band
whose levels ran separately (one a core) are pooled into one, their Gamma_0 fitted over
all their levels. Prints a table and writes the JSON.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from softfoam_app.measure.crack import fracture_energy_fit

OUT = Path(__file__).parent / "out" / "reduced_strip.json"


def strip_key(geometry: dict) -> tuple[str, int, int, int]:
    kind = geometry.get("kind", "honeycomb_zigzag")
    return kind, geometry["cells_x"], geometry["cells_y"], geometry["precrack_cells"]


def from_folder(folder: Path) -> dict:
    summary = json.loads((folder / "summary.json").read_text())
    geo = summary["case"]["geometry"]
    return {
        "folder": str(folder),
        "key": strip_key(geo),
        "resolved_rows": geo.get("resolved_rows"),
        "resolved_behind": geo.get("resolved_behind"),
        "cell_block": summary["case"]["mesh"].get("cell_block", 1),
        "elements": summary["case"]["solver"]["elements"],
        "ranks": summary.get("ranks", 1),
        "dofs": summary["mesh"]["dofs"],
        "gamma_0": summary.get("gamma_0"),
        "summary_levels": summary["levels"],
        "levels": [
            {
                "G": level["G"],
                "stretch": level.get("stretch"),
                "v": level.get("v"),
                "G_released": level.get("G_released"),
                "wall_seconds": level.get("wall_seconds"),
                "status": level.get("status"),
            }
            for level in summary["levels"]
        ],
    }


def pooled(runs: list[dict]) -> list[dict]:
    """Runs of one strip and band (levels run as separate runs, one a core) as one: their
    levels together, in G order, and Gamma_0 fitted over them as a single run's would be
    (measure.crack.fracture_energy_fit)."""
    groups: dict[tuple, list[dict]] = {}
    for run in runs:
        band = (run["key"], run["resolved_rows"], run["resolved_behind"], run["cell_block"])
        groups.setdefault(band, []).append(run)
    out = []
    for group in groups.values():
        if len(group) == 1:
            out.append({k: v for k, v in group[0].items() if k != "summary_levels"})
            continue
        first = group[0]
        summary_levels = sorted(
            (lv for run in group for lv in run["summary_levels"]), key=lambda lv: lv["G"]
        )
        fit = fracture_energy_fit(summary_levels)
        out.append(
            {
                **{k: v for k, v in first.items() if k != "summary_levels"},
                "folder": [run["folder"] for run in group],
                "levels": sorted(
                    (lv for run in group for lv in run["levels"]), key=lambda x: x["G"]
                ),
                "gamma_0": fit.get("gamma_0"),
                "gamma_0_speed_error": fit.get("gamma_0_speed_error"),
            }
        )
    return out


def compare(run: dict, ref: dict) -> dict:
    levels = []
    for level in run["levels"]:
        # the same hold stretch where both have one (a run's G follows its own W_eff:
        # mesh.cell_block), else the same G
        match = [
            r
            for r in ref["levels"]
            if (
                abs(r["stretch"] - level["stretch"]) < 1e-5 * r["stretch"]
                if r.get("stretch") and level.get("stretch")
                else abs(r["G"] - level["G"]) < 1e-3 * r["G"]
            )
        ]
        if not match:
            continue
        r = match[0]
        levels.append(
            {
                **level,
                "v_resolved": r["v"],
                "v_error": level["v"] / r["v"] - 1 if level["v"] is not None else None,
                "wall_ratio": (
                    level["wall_seconds"] / r["wall_seconds"]
                    if level["wall_seconds"] and r.get("wall_seconds")
                    else None
                ),
            }
        )
    g0, g0_ref = run["gamma_0"], ref.get("gamma_0")
    return {
        **run,
        "dofs_resolved": ref["dofs"],
        "dofs_ratio": run["dofs"] / ref["dofs"],
        "gamma_0_resolved": g0_ref,
        "gamma_0_error": g0 / g0_ref - 1 if g0 is not None and g0_ref else None,
        "levels": levels,
    }


def percent(x) -> str:
    return "-" if x is None else f"{100 * x:+.2f} %"


def speed(level: dict) -> str:
    """v, and the level's status where it is not steady (a failed level's v is of the
    part that ran)."""
    status = level.get("status")
    if level["v"] is None:
        return status or "-"
    return f"{level['v']:.3f}" + (f", {status}" if status and status != "steady" else "")


def table(rows: list[dict]) -> str:
    lines = [
        "| strip | resolved rows | dofs (ratio) | G | v (resolved) | v error | level wall s "
        "(ratio) | Gamma_0 (resolved) | error |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for row in rows:
        kind, cx, cy, pre = row["key"]
        rows_text = (
            str(row["resolved_rows"])
            + (f", from {row['resolved_behind']} behind the tip" if row["resolved_behind"] else "")
            + (f", cell_block {row['cell_block']}" if row.get("cell_block", 1) != 1 else "")
        )
        for k, level in enumerate(row["levels"]):
            first = k == 0
            wall = level["wall_seconds"]
            ratio = level["wall_ratio"]
            lines.append(
                "| "
                + " | ".join(
                    [
                        f"{kind.removeprefix('honeycomb_')} {cx} x {cy} (pre-crack {pre})"
                        if first
                        else "",
                        rows_text if first else "",
                        f"{row['dofs']} ({row['dofs_ratio']:.2f})" if first else "",
                        f"{level['G']:.3f}",
                        speed(level) + f" ({level['v_resolved']:.3f})",
                        percent(level["v_error"]),
                        f"{wall:.0f}" + (f" ({ratio:.2f})" if ratio else "") if wall else "-",
                        (
                            f"{row['gamma_0']:.4f} ({row['gamma_0_resolved']:.4f})"
                            if first and None not in (row["gamma_0"], row["gamma_0_resolved"])
                            else ""
                        ),
                        percent(row["gamma_0_error"]) if first else "",
                    ]
                )
                + " |"
            )
    return "\n".join(lines)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folders", nargs="+", type=Path)
    parser.add_argument("--reference", type=Path, action="append", default=[])
    parser.add_argument("--out", type=Path, default=OUT)
    args = parser.parse_args(argv)
    references = {}
    for path in args.reference:
        for strip in json.loads(path.read_text())["strips"]:
            references[strip_key(strip)] = {**strip, "source": str(path)}
    runs = pooled([from_folder(f) for f in args.folders])
    for run in runs:
        if run["resolved_rows"] is None:
            references[run["key"]] = run
    rows = []
    for run in runs:
        if run["resolved_rows"] is None:
            continue
        ref = references.get(run["key"])
        if ref is None:
            raise SystemExit(f"{run['folder']}: no resolved strip of {run['key']} to compare with")
        rows.append(compare(run, ref))
    print(table(rows))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps({"runs": rows}, indent=1) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
