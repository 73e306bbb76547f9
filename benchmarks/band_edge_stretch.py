"""How far a reduced strip's continuum is stretched beside its resolved band.

    .venv/bin/python benchmarks/band_edge_stretch.py LEVEL [LEVEL ...] [--out JSON]

LEVEL: a level's folder of a reduced-strip run (`geometry.resolved_rows`) with fields
(`output.fields: true`, P1 displacements). At its last stored frame every continuum
triangle (centroid beyond the band's edge, |y| > the band's height) gets its principal
stretches from F = I + grad u (exact for P1); printed: the largest, where it lies, the
median over the cells that touch the band's edge, against the level's hold stretch and the
case's `geometry.continuum.max_stretch` (the end of the fitted law). A continuum stretched
far past its hold stretch all along the edge, and past the fit's end, is a coupling that
loads the continuum where the lattice attaches to it (docs/theory/reduced_strip.md).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from softfoam_app.geometry.lattice_layout import band_height
from softfoam_app.io.plots import FieldSeries


def principal_stretches(points: np.ndarray, cells: np.ndarray, u: np.ndarray) -> np.ndarray:
    """(n_cells, 2) principal stretches, largest first, of P1 triangles."""
    x = points[cells][:, :, :2]
    du = u[cells][:, :, :2]
    dx = np.stack([x[:, 1] - x[:, 0], x[:, 2] - x[:, 0]], axis=2)
    dd = np.stack([du[:, 1] - du[:, 0], du[:, 2] - du[:, 0]], axis=2)
    grad = dd @ np.linalg.inv(dx)
    return np.linalg.svd(np.eye(2) + grad, compute_uv=False)


def measure(level: Path) -> dict:
    summary = json.loads((level.parent / "summary.json").read_text())
    geometry = summary["case"]["geometry"]
    if not geometry.get("resolved_rows"):
        raise SystemExit(f"{level}: not a reduced strip (geometry.resolved_rows unset)")
    edge = band_height(geometry["kind"], geometry["ligament_length"], geometry["resolved_rows"])
    index = int(level.name.removeprefix("level_"))
    hold = summary["levels"][index]["stretch"] if index < len(summary["levels"]) else None
    fields = FieldSeries(level / "fields.xdmf")
    points, cells = fields.mesh()
    t = float(fields.times[-1])
    u = fields.at("u", t)
    fields.close()
    if u.shape[0] != points.shape[0]:
        raise SystemExit(f"{level}: u is not a P1 field on the mesh's nodes")
    stretch = principal_stretches(points, cells, u)
    centroid = points[cells][:, :, :2].mean(axis=1)
    continuum = np.abs(centroid[:, 1]) > edge
    on_edge = continuum & (np.abs(np.abs(points[cells][:, :, 1]) - edge) < 1e-6).any(axis=1)
    peak = int(np.argmax(np.where(continuum, stretch[:, 0], 0.0)))
    fit_end = geometry.get("continuum", {}).get("max_stretch")
    return {
        "level": str(level),
        "kind": geometry["kind"],
        "resolved_rows": geometry["resolved_rows"],
        "band_edge": edge,
        "time": t,
        "hold_stretch": hold,
        "fit_max_stretch": fit_end,
        "peak": float(stretch[peak, 0]),
        "peak_at": [float(c) for c in centroid[peak]],
        "edge_median": float(np.median(stretch[on_edge, 0])) if on_edge.any() else None,
        "edge_cells": int(on_edge.sum()),
        "continuum_cells": int(continuum.sum()),
        "cells_past_fit": int((continuum & (stretch[:, 0] > fit_end)).sum()) if fit_end else None,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("levels", nargs="+", type=Path)
    parser.add_argument("--out", type=Path)
    args = parser.parse_args(argv)
    rows = [measure(level) for level in args.levels]
    print(
        "| kind | rows | hold stretch | fit to | t | peak (x, y) | median on the edge "
        "| cells past the fit |"
    )
    print("|---|---:|---:|---:|---:|---|---:|---:|")
    for r in rows:
        hold = f"{r['hold_stretch']:.3f}" if r["hold_stretch"] else "-"
        med = f"{r['edge_median']:.3f}" if r["edge_median"] else "-"
        x, y = r["peak_at"]
        print(
            f"| {r['kind']} | {r['resolved_rows']} | {hold} | {r['fit_max_stretch']} | "
            f"{r['time']:.3g} | {r['peak']:.3f} ({x:.1f}, {y:.1f}) | {med} | "
            f"{r['cells_past_fit']} of {r['continuum_cells']} |"
        )
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(rows, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
