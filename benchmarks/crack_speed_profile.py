"""Has the crack settled? Its speed along the path, level by level.

    .venv/bin/python benchmarks/crack_speed_profile.py RESULTS_FOLDER [RESULTS_FOLDER ...]
        [--bins 8] [--out benchmarks/out/crack_speed_profile.json]

For each level of each finished run (a folder `softfoam run` wrote) that has a crack
speed: the speed between consecutive ruptures that advanced the crack (a lattice), or
over equal parts of the path from the pre-crack to the far end (a solid, `--bins` parts,
from the tip in history.csv), with the level's fitted v, its steady window and its
speed_change (v over the window's far half / over its near half). A crack that has
settled runs at one speed through the window; one that still speeds up or slows down
there has not, and a longer strip is needed before its v belongs to G(v). Prints a table
(the speeds inside the window marked *) and writes the JSON.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from softfoam_app import io
from softfoam_app.measure import front_events

OUT = Path(__file__).parent / "out" / "crack_speed_profile.json"


def segments(level: dict, history: dict | None, start: float, end: float,
             bins: int) -> list[dict]:
    """[{x0, x1, v}] along the path: between consecutive front ruptures, or over bins."""
    if "ruptures" in level:
        front = [e for e in front_events(level["ruptures"]) if e["x"] > start]
        return [{"x0": a["x"], "x1": b["x"], "v": (b["x"] - a["x"]) / (b["t"] - a["t"])}
                for a, b in zip(front, front[1:]) if b["t"] > a["t"]]
    if not history:
        return []
    t, tip = np.asarray(history["t"], float), np.asarray(history["tip"], float)
    edges = np.linspace(start, end, bins + 1)
    rows = []
    for x0, x1 in zip(edges, edges[1:]):
        # up to the first time the tip reaches x1 (not while it stands there, arrested)
        reached = np.nonzero(tip >= x1)[0]
        until = t[reached[0]] if reached.size else np.inf
        inside = (tip >= x0) & (tip <= x1) & (t <= until)
        if inside.sum() >= 3 and np.ptp(tip[inside]) > 0:
            rows.append({"x0": float(x0), "x1": float(x1),
                         "v": float(np.polyfit(t[inside], tip[inside], 1)[0])})
    return rows


def profile(folder: Path, bins: int) -> dict:
    summary = json.loads((folder / "summary.json").read_text())
    geometry = summary["case"]["geometry"]
    extent = summary.get("lattice") or geometry  # a lattice's as meshed
    start, end = extent["precrack_length"], extent["length"]
    levels = []
    for level in summary["levels"]:
        if level.get("v") is None:
            continue
        fit = level["velocity_fit"]
        history = io.read_columns(folder / level["folder"] / "history.csv", {})
        levels.append({"stretch": level["stretch"], "G": level["G"], "v": level["v"],
                       "window": fit["window"], "speed_change": fit.get("speed_change"),
                       "segments": segments(level, history, start, end, bins)})
    size = (f"{geometry['cells_x']} x {geometry['cells_y']} cells" if "cells_x" in geometry
            else f"{geometry['length']:g} x {geometry['height']:g} r")
    return {"folder": str(folder), "size": size, "levels": levels}


def table(runs: list[dict]) -> str:
    lines = ["| run | strip | G | v (fit) | far/near | speed along the path: x (r): v (* in the steady window) |",
             "|---|---|---|---|---|---|"]
    for run in runs:
        for row, lv in enumerate(run["levels"]):
            lo, hi = lv["window"]
            path = ", ".join(
                f"{0.5 * (s['x0'] + s['x1']):.0f}: {s['v']:.2f}"
                + ("*" if s["x0"] >= lo - 1e-9 and s["x1"] <= hi + 1e-9 else "")
                for s in lv["segments"])
            change = "-" if lv["speed_change"] is None else f"{lv['speed_change']:.3f}"
            head = f"{run['folder']} | {run['size']}" if row == 0 else " |"
            lines.append(f"| {head} | {lv['G']:.3f} | {lv['v']:.3f} | {change} | {path} |")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folders", nargs="+", type=Path)
    parser.add_argument("--bins", type=int, default=8)
    parser.add_argument("--out", type=Path, default=OUT)
    args = parser.parse_args(argv)
    runs = [profile(folder, args.bins) for folder in args.folders]
    print(table(runs))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps({"runs": runs}, indent=1) + "\n")
    print(f"written {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
