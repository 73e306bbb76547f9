"""How far ahead of a running crack a lattice strip is stretched beyond its hold stretch.

    .venv/bin/python benchmarks/tip_zone.py LEVEL [LEVEL ...] [--excess 0.05 0.1 0.5]
        [--out benchmarks/out/tip_zone.json]

LEVEL: a level's folder of a finished half-model lattice run (`level_NN` with
fields.xdmf, `output.fields: true`; every stored frame whose tip lies in the level's
steady window is measured), or a checkpoint.h5 of a running level (its one state, read
by dof coordinates, measured where its tip lies in the case's steady window; copy it
aside first, into a folder below a copy of the run's case.resolved.yaml: the run
replaces it).

Ahead of the tip the crack line is held (u_y = 0 on the half model's bottom edge), so at
a node at height y, s = 1 + u_y / y is the mean vertical stretch of the strip between the
crack line and that node. Along two lines, one cell row above the crack line (the rows
the crack breaks) and a quarter of the strip's height up (the strip as a whole), s is
averaged over bins one cell wide from the tip on, and the zone ahead of the tip is where
it exceeds the hold stretch lambda by a fraction e: L_e = the distance from the tip to
where s first falls to (1 + e) lambda (linear between bin centres). Far ahead s is
lambda (the uncracked strip's uniform stretch); towards the clamped far end it falls
below. Prints, per level and line, L_e (mean and spread over frames), the same over H
and in cells, and the peak s; writes the JSON.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

from softfoam_app.geometry.lattice_layout import cell_size
from softfoam_app.io.plots import FieldSeries
from softfoam_app.measure import crack

OUT = Path(__file__).parent / "out" / "tip_zone.json"
# Checkpoint field ids (io.checkpoint): the mixed space's sub-fields u (1) -> u_x 110,
# u_y 120; phi (3) -> 30.
UY, PHI = 120.0, 30.0
ON_LINE = 1e-6  # a dof on the crack line (y = 0)


def tip_position(x: np.ndarray, y: np.ndarray, phi: np.ndarray, threshold: float) -> float:
    """The farthest x on the crack line where phi is below threshold (the runner's tip)."""
    broken = (np.abs(y) < ON_LINE) & (phi < threshold)
    if not broken.any():
        raise ValueError("no broken point on the crack line")
    return float(x[broken].max())


def stretch_profile(x, y, uy, y_line: float, slab: float, tip: float, width: float, end: float):
    """Bin centres ahead of the tip (one cell wide, up to end) and the mean of
    1 + u_y / y over the dofs within slab of y_line in each (NaN where none)."""
    near = (np.abs(y - y_line) < slab) & (x > tip) & (y > 0)
    edges = np.arange(tip, end + 1e-9, width)
    centres, values = [], []
    for lo, hi in zip(edges[:-1], edges[1:]):
        inside = near & (x >= lo) & (x < hi)
        centres.append(0.5 * (lo + hi))
        values.append(float(np.mean(1.0 + uy[inside] / y[inside])) if inside.any() else math.nan)
    return np.array(centres), np.array(values)


def zone_length(centres, values, tip: float, threshold: float) -> float | None:
    """Distance from the tip to where the profile first falls to threshold (linear
    between bin centres); None where it never rises above it or never falls."""
    ok = ~np.isnan(values)
    c, v = centres[ok], values[ok]
    if c.size < 2 or v[0] <= threshold:
        return None
    below = np.nonzero(v <= threshold)[0]
    if below.size == 0:
        return None
    i = below[0]
    x = c[i - 1] + (threshold - v[i - 1]) * (c[i] - c[i - 1]) / (v[i] - v[i - 1])
    return float(x - tip)


def states_from_fields(level: Path, summary: dict, index: int):
    """(time, tip, x, y, u_y) of every frame of fields.xdmf whose tip is in the steady
    window of the level's fit."""
    fields = FieldSeries(level / "fields.xdmf")
    points, _ = fields.mesh()
    lv = summary["levels"][index]
    window = lv.get("velocity_fit", {}).get("window")
    if not window:
        raise SystemExit(f"{level}: the level has no steady window (velocity_fit.window)")
    threshold = summary["case"]["loading"]["tip_threshold"]
    for t in fields.times:
        uy = fields.at("u", t)[:, 1]
        phi = fields.at("phi", t).reshape(-1)
        tip = tip_position(points[:, 0], points[:, 1], phi, threshold)
        if window[0] <= tip <= window[1]:
            yield float(t), tip, points[:, 0], points[:, 1], uy
    fields.close()


def state_from_checkpoint(path: Path):
    import h5py

    with h5py.File(path, "r") as f:
        state = json.loads(f.attrs["state"])
        keys, values = f["functions/w/keys"][:], f["functions/w/values"][:]
    uy, phi = keys[:, 0] == UY, keys[:, 0] == PHI
    # u_y and phi sit on the same P1 nodes: match them by coordinates.
    order_u = np.lexsort((keys[uy, 2], keys[uy, 1]))
    order_p = np.lexsort((keys[phi, 2], keys[phi, 1]))
    xu, yu = keys[uy, 1][order_u], keys[uy, 2][order_u]
    if not (
        np.array_equal(xu, keys[phi, 1][order_p]) and np.array_equal(yu, keys[phi, 2][order_p])
    ):
        raise SystemExit(f"{path}: u and phi are not on the same nodes (P1P1 runs only)")
    return state, (state["t"], xu, yu, values[uy][order_u], values[phi][order_p])


def measure_level(targets: list[Path], excess: list[float]) -> dict:
    """The tip zone of one level: its folder (fields), or checkpoints of its run."""
    target = targets[0]
    if target.suffix == ".h5":
        run = next((p for p in target.parents if (p / "case.resolved.yaml").exists()), None)
        if run is None:
            raise SystemExit(f"{target}: no case.resolved.yaml in a folder above it")
        from softfoam_app.case.loading import load_case

        case = load_case(run / "case.resolved.yaml")
        geo, threshold = case.geometry, case.loading.tip_threshold
        kind, l_lig, rows, half = geo.kind, geo.ligament_length, geo.cells_y, geo.half_model
        length, height = geo.length, geo.height
        # the steady window as the runner takes it
        window = crack.steady_window(geo.precrack_length, length, case.loading.steady_window)
        states = []
        for path in targets:
            state, (t, x, y, uy, phi) = state_from_checkpoint(path)
            tip = tip_position(x, y, phi, threshold)
            if window[0] <= tip <= window[1]:
                states.append((t, tip, x, y, uy))
        stretch = state["stretch"]
    else:
        summary = json.loads((target.parent / "summary.json").read_text())
        geo, threshold = summary["case"]["geometry"], summary["case"]["loading"]["tip_threshold"]
        kind, l_lig, rows, half = (
            geo["kind"],
            geo["ligament_length"],
            geo["cells_y"],
            geo["half_model"],
        )
        length, height = summary["lattice"]["length"], summary["lattice"]["height"]
        index = next(i for i, lv in enumerate(summary["levels"]) if lv.get("folder") == target.name)
        stretch = summary["levels"][index]["stretch"]
        states = list(states_from_fields(target, summary, index))
    if not half:
        raise SystemExit(f"{target}: a half model is needed (u_y = 0 ahead of the tip)")
    width, row = cell_size(kind, l_lig)
    lines = {"one row": row, "quarter height": 0.25 * height}
    frames = []
    for t, tip, x, y, uy in states:
        frame = {"t": t, "tip": tip, "lines": {}}
        for name, y_line in lines.items():
            slab = 0.25 * row if name == "one row" else 0.5 * row
            c, v = stretch_profile(x, y, uy, y_line, slab, tip, width, length)
            frame["lines"][name] = {
                "y": y_line,
                "peak": float(np.nanmax(v)) if np.isfinite(v).any() else None,
                "zones": {str(e): zone_length(c, v, tip, (1 + e) * stretch) for e in excess},
                "profile": [[float(a), float(b)] for a, b in zip(c, v)],
            }
        frames.append(frame)
    result = {
        "targets": [str(t) for t in targets],
        "rows": rows,
        "height_r": height,
        "cell": [width, row],
        "stretch": stretch,
        "frames": len(frames),
        "lines": {},
    }
    for name, y_line in lines.items():
        out = {"y": y_line, "zones": {}}
        peaks = [f["lines"][name]["peak"] for f in frames if f["lines"][name]["peak"]]
        out["peak"] = float(np.mean(peaks)) if peaks else None
        for e in excess:
            values = [f["lines"][name]["zones"][str(e)] for f in frames]
            got = [v for v in values if v is not None]
            out["zones"][str(e)] = {
                "mean": float(np.mean(got)) if got else None,
                "spread": float(np.ptp(got)) if got else None,
                "frames": len(got),
                "over_H": float(np.mean(got)) / height if got else None,
                "cells": float(np.mean(got)) / width if got else None,
            }
        result["lines"][name] = out
    result["frames_detail"] = frames
    return result


def format_table(results: list[dict], excess: list[float]) -> str:
    head = "| rows | H (r) | lambda | line | frames | peak s |"
    head += "".join(f" L_{e:g} (r) | L_{e:g} / H |" for e in excess)
    lines = [head, "|" + "---|" * (6 + 2 * len(excess))]
    for r in results:
        for name, line in r["lines"].items():
            cells = [
                str(r["rows"]),
                f"{r['height_r']:.1f}",
                f"{r['stretch']:.3f}",
                name,
                str(r["frames"]),
                f"{line['peak']:.3f}" if line["peak"] else "-",
            ]
            for e in excess:
                z = line["zones"][str(e)]
                cells.append(f"{z['mean']:.1f} +- {z['spread'] / 2:.1f}" if z["mean"] else "-")
                cells.append(f"{z['over_H']:.3f}" if z["over_H"] else "-")
            lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("levels", nargs="+", type=Path)
    parser.add_argument("--excess", nargs="+", type=float, default=[0.05, 0.1, 0.5])
    parser.add_argument("--out", type=Path, default=OUT)
    args = parser.parse_args(argv)
    # checkpoints of one run are frames of one level
    groups: dict[str, list[Path]] = {}
    for path in args.levels:
        key = str(path.parent) if path.suffix == ".h5" else str(path)
        groups.setdefault(key, []).append(path)
    results = [measure_level(sorted(paths), args.excess) for paths in groups.values()]
    print(format_table(results, args.excess))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps({"excess": args.excess, "levels": results}, indent=1) + "\n")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
