"""A lattice strip's Gamma_0 against its height, from runs made one level at a time.

    .venv/bin/python benchmarks/lattice_heights.py RUN_FOLDER [RUN_FOLDER ...]
        [--reference docs/results/strip_size/2026-12-17_57ae428/strip_size.json
         --reference-runs results/hc_default results/hc_24x4 results/hc_24x8]
        [--steady-only] [--earlier EARLIER.json] [--out benchmarks/out/lattice_heights.json]

`softfoam converge --heights` runs every height itself, its levels one after the other.
A tall reduced strip's level takes most of an hour, so its levels are better run side by
side, each its own `softfoam run` (one per core). This gathers them: every RUN_FOLDER
(a finished `softfoam run` of a lattice strip, summary.json) is grouped with the others
of the same cell rows, their levels merged, and each height's Gamma_0 fitted over its
steady levels (`measure.crack.fracture_energy_fit`, the runner's own fit). --reference
adds heights from a `benchmarks/strip_size.py` JSON (runs of an earlier commit whose
folders are gone: their Gamma_0 and levels as measured), those of --reference-runs,
where no RUN_FOLDER has the same height; --earlier, an earlier JSON of this benchmark,
adds its levels (a height the folders ran too is fitted again over both). The answer is the height
study's (`studies.heights.analyse`): the change a doubling of H, the limit where the last
three heights level off, G at a speed every height reached, the power and logarithm
laws, and where each level's G goes (band left behind, dissipated, left in the wake; the
band energy from each level's history.csv, as `strip_size.py` takes it).
Prints the table, writes the JSON and a PNG beside it.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from softfoam_app.measure import crack
from softfoam_app.measure.report import with_speed_batches
from softfoam_app.studies import heights

try:  # python -m benchmarks.lattice_heights, or imported as benchmarks.lattice_heights
    from benchmarks import strip_size
except ImportError:  # python benchmarks/lattice_heights.py: its folder is first on sys.path
    import strip_size

OUT = Path(__file__).parent / "out" / "lattice_heights.json"


def from_folders(folders: list[Path], steady_only: bool = False) -> dict[int, dict]:
    """Rows of the height study, one per cell-row count, from run folders; steady_only:
    levels the runner flagged unsteady (far/near speed more than 10 % from 1) are left
    out of the fits (their status becomes "unsteady")."""
    by_rows: dict[int, dict] = {}
    for folder in folders:
        # batch means of v by the current rule (report's), also for folders run before it
        summary = with_speed_batches(json.loads((folder / "summary.json").read_text()))
        geo = summary["case"]["geometry"]
        rows = geo["cells_y"]
        row = by_rows.setdefault(
            rows,
            {
                "height": rows,
                "height_r": summary["lattice"]["height"],
                "model": f"reduced, {geo['resolved_rows']} resolved rows"
                if geo.get("resolved_rows")
                else "resolved",
                "strip": f"{geo['cells_x']} x {rows} cells, pre-crack {geo['precrack_cells']}",
                "dofs": summary["mesh"]["dofs"],
                "raw_levels": [],
                "folders": [],
                "wall_seconds": 0.0,
            },
        )
        sides = 2 if geo.get("half_model", True) else 1
        for level in summary["levels"]:
            if level.get("band_energy") is None and level.get("velocity_fit"):
                # a lattice run made before summaries had its band energy: from history.csv
                _, band = strip_size.per_length(folder, level, sides)
                level = {**level, "band_energy": band}
            if steady_only and level.get("unsteady") and level.get("status") == "steady":
                level = {**level, "status": "unsteady"}
            row["raw_levels"].append(level)
        row["folders"].append(str(folder))
        row["wall_seconds"] += sum(lv.get("wall_seconds", 0.0) for lv in summary["levels"])
    return by_rows


def add_earlier(by_rows: dict[int, dict], path: Path) -> None:
    """Merge an earlier lattice_heights JSON (its folders gone): a height the folders ran
    too takes the earlier levels at the G the folders did not hold (their v, status and
    energy split as measured; no batch errors) and is fitted again with them; a height
    they did not run is taken with its levels as they were."""
    for old in json.loads(path.read_text())["rows"]:
        levels = [
            {
                "G": lv["G"],
                "v": lv["v"],
                "stretch": None,
                "status": lv["status"],
                "band_energy": lv.get("band_energy"),
                "G_released": lv.get("G_released"),
                # the dissipations, where the earlier study's runs measured them
                **{name: lv.get(name) for name in crack.DISSIPATIONS},
                "velocity_fit": {"speed_change": lv.get("speed_change")},
                **({} if lv.get("steady") or lv["status"] != "steady" else {"unsteady": True}),
            }
            for lv in old["levels"]
        ]
        row = by_rows.get(old["height"])
        if row is None:
            by_rows[old["height"]] = {
                **{k: old[k] for k in ("height", "height_r", "model", "strip", "dofs")},
                "raw_levels": levels,
                "folders": [f"{f} ({path})" for f in old.get("folders", [])],
                "wall_seconds": old.get("wall_seconds", 0.0),
            }
            continue
        held = [lv["G"] for lv in row["raw_levels"]]
        for level in levels:
            if all(abs(level["G"] - G) > 1e-6 * abs(G) for G in held):
                row["raw_levels"].append(level)
        row["folders"] += [f"{f} ({path})" for f in old.get("folders", [])]
        row["wall_seconds"] += old.get("wall_seconds", 0.0)


def fit_rows(by_rows: dict[int, dict]) -> dict[int, dict]:
    """Each row's Gamma_0 over its steady levels, and their energy split."""
    for row in by_rows.values():
        fit = crack.fracture_energy_fit(row["raw_levels"])
        row["fit"] = fit
        row["gamma_0"] = fit.get("gamma_0")
        row["gamma_0_stderr"] = fit.get("gamma_0_stderr")
        row["gamma_0_speed_error"] = fit.get("gamma_0_speed_error")
        row["levels"] = [heights.energy_split(lv) for lv in row.pop("raw_levels")]
        row["gamma_0_split"] = heights.gamma_0_split(row["levels"])
    return by_rows


def from_reference(path: Path, names: list[str]) -> dict[float, dict]:
    """Rows from a strip_size.py JSON: the measured Gamma_0 and fitted levels of each run
    whose folder is one of names."""
    runs = {run["folder"]: run for run in json.loads(path.read_text())["runs"]}
    missing = [name for name in names if name not in runs]
    if missing:
        raise SystemExit(f"{path}: no run of folder {missing} (it has {sorted(runs)})")
    out = {}
    for run in (runs[name] for name in names):
        levels = [
            heights.energy_split({**lv, "status": "steady", "band_energy": lv["crack_energy"]})
            for lv in run["levels"]
        ]
        out[run["height"]] = {
            "height_r": run["height"],
            "model": "resolved",
            "strip": f"{run['folder']} ({path})",
            "dofs": 0,
            "gamma_0": run["gamma_0"],
            "gamma_0_stderr": run.get("gamma_0_stderr"),
            "gamma_0_speed_error": None,
            "levels": levels,
            "folders": [],
            "wall_seconds": 0.0,
        }
    return out


def study(
    folders: list[Path],
    reference: Path | None = None,
    names: list[str] = (),
    steady_only: bool = False,
    earlier: Path | None = None,
) -> dict:
    by_rows = from_folders(folders, steady_only)
    if earlier is not None:
        add_earlier(by_rows, earlier)
    rows = list(fit_rows(by_rows).values())
    if reference is not None:
        measured = {round(r["height_r"], 6) for r in rows}
        for height_r, row in from_reference(reference, names).items():
            if round(height_r, 6) not in measured:
                rows.append(row)
    cell_height = rows[0]["height_r"] / rows[0]["height"]  # the folders' rows come first
    for row in rows:
        row.setdefault("height", round(row["height_r"] / cell_height))
        row["unsteady_levels"] = sum(
            1 for lv in row["levels"] if lv["status"] == "steady" and not lv["steady"]
        )
        row["curve"] = [[lv["v"], lv["G"]] for lv in row["levels"] if lv["status"] == "steady"]
    rows.sort(key=lambda r: r["height_r"])
    return {
        "case": "lattice strips",
        "height_unit": "rows",
        "rows": rows,
        **heights.analyse(
            [r["height_r"] for r in rows],
            [r["gamma_0"] for r in rows],
            [r["curve"] for r in rows],
        ),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folders", nargs="+", type=Path)
    parser.add_argument("--reference", type=Path)
    parser.add_argument(
        "--reference-runs",
        nargs="+",
        default=[],
        metavar="FOLDER",
        help="the --reference runs to take, by the folder name recorded there",
    )
    parser.add_argument(
        "--steady-only",
        action="store_true",
        help="leave the levels flagged unsteady (far/near beyond 10 %%) out of the fits",
    )
    parser.add_argument(
        "--earlier",
        type=Path,
        help="an earlier JSON of this benchmark whose levels join the folders' (by height)",
    )
    parser.add_argument("--out", type=Path, default=OUT)
    args = parser.parse_args()
    result = study(
        args.folders, args.reference, args.reference_runs, args.steady_only, args.earlier
    )
    for row in result["rows"]:
        print(f"{row['height']:>3} rows: {row['model']}, {row['strip']}")
    print(heights.format_table(result))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=1) + "\n")
    heights.figure(result, args.out.with_suffix(".png"))
    print(f"wrote {args.out} and {args.out.with_suffix('.png')}")


if __name__ == "__main__":
    main()
