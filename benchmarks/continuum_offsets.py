"""Can a reduced strip's continuum stand for a structure off its free uniaxial path?

    .venv/bin/python benchmarks/continuum_offsets.py CASE --max-stretch S [--set KEY=VALUE ...]
        [--limits 0.1 0.3] [--degrees 2 4 6] [--out JSON]

Measures the case's mirror cell (its mesh and material) from stretch 1 to S in steps of
0.025, on its free path and held at the lateral offsets r = ln(t / l(s)) of
measure.homogenise.LATERAL_OFFSETS, and fits the continuum's lateral term (a polynomial
of degree m in r, least squares at each stretch) over every offset measured and over
|r| <= each limit. Printed per fit: the worst relative error of the energy change off the
path, P(r) = W(r) - W(0), over the offsets measured (floored at 1 % of that stretch's
largest |P|), the law's lateral stiffness on the path over the cell's
(measure.homogenise.lateral_stiffness_ratio), and whether the fit is refused. Works for
every structure with a mirror cell (the lattices and the serpentine), whether or not the
reduced strip takes it (docs/theory/reduced_strip.md).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import time
from pathlib import Path

import numpy as np


def offset_errors(law, data) -> float:
    """Worst relative error of P(r) = W(r) - W(0) over every measured offset and stretch."""
    worst = 0.0
    for s, l_cell, rows in zip(data["stretch"], data["lateral_stretch"], data["lateral_states"]):
        r, W = rows[:, 0], rows[:, 1]
        base = W[np.argmin(np.abs(r))]
        P = W - base
        off = np.abs(r) > 1e-12
        model = law.energy_at(l_cell * np.exp(r[off]), np.full(off.sum(), s))
        model = model - law.energy_at(np.array([l_cell]), np.array([s]))
        floor = 0.01 * np.abs(P).max()
        worst = max(
            worst, float(np.max(np.abs(model - P[off]) / np.maximum(np.abs(P[off]), floor)))
        )
    return worst


def convex_off_path(law, data) -> bool:
    """Whether W is convex in r (second differences positive) over the offsets measured,
    at every measured stretch."""
    for s, l_cell in zip(data["stretch"], data["lateral_stretch"]):
        r = np.linspace(-0.8, 1.5, 231)
        W = law.energy_at(l_cell * np.exp(r), np.full(r.shape, s))
        if np.any(np.diff(W, 2) <= 0):
            return False
    return True


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("case")
    parser.add_argument("--set", action="append", default=[], dest="overrides")
    parser.add_argument("--max-stretch", type=float, required=True)
    parser.add_argument("--limits", type=float, nargs="*", default=[0.1, 0.3])
    parser.add_argument("--degrees", type=int, nargs="*", default=[2, 4, 6])
    parser.add_argument("--out", type=Path)
    args = parser.parse_args(argv)

    with contextlib.suppress(ImportError):  # the PyPI wheel's; absent in the Docker image
        import dolfinx_solver  # noqa: F401
    from mpi4py import MPI

    from softfoam_app.case.loading import load_case
    from softfoam_app.measure.effective import mirror_cell_curve
    from softfoam_app.measure.homogenise import (
        LATERAL_OFFSETS,
        FitError,
        curve_arrays,
        fit_continuum,
    )

    case = load_case(args.case, args.overrides)
    count = int(np.ceil((args.max_stretch - 1.0) / 0.025))
    grid = 1.0 + (args.max_stretch - 1.0) * np.arange(count + 1) / count
    start = time.perf_counter()
    curve = mirror_cell_curve(
        case, grid, MPI.COMM_WORLD, lateral_offsets=LATERAL_OFFSETS, with_shear=True
    )
    seconds = time.perf_counter() - start
    data = curve_arrays(curve)
    measured = (
        max(rows[:, 0].min() for rows in data["lateral_states"]),
        min(rows[:, 0].max() for rows in data["lateral_states"]),
    )
    print(
        f"{case.geometry.kind}: mirror cell to stretch {args.max_stretch:g} ({len(grid)} "
        f"stretches, {seconds:.0f} s), offsets measured at every stretch "
        f"{measured[0]:+g} to {measured[1]:+g}"
    )
    rows = []
    for limit in [None, *args.limits]:
        for degree in args.degrees:
            row = {"offset_limit": limit, "degree": degree}
            try:
                fit = fit_continuum(curve, offset_limit=limit, offset_degree=degree)
            except FitError as exc:
                row["refused"] = str(exc)
            else:
                row["offset_error"] = offset_errors(fit.law, data)
                row["stiffness_ratio"] = fit.errors["lateral"]["stiffness_ratio"]
                row["offset_range"] = list(fit.law.offset_range)
                row["convex"] = convex_off_path(fit.law, data)
            rows.append(row)
            where = "all" if limit is None else f"|r| <= {limit:g}"
            if "refused" in row:
                print(f"  {where:>10}, degree {degree}: refused: {row['refused']}")
            else:
                lo, hi = row["stiffness_ratio"]
                print(
                    f"  {where:>10}, degree {degree}: P(r) error {100 * row['offset_error']:.3g} %"
                    f" over every offset, stiffness on the path {lo:.3g}-{hi:.3g} x the cell's"
                    + ("" if row["convex"] else ", not convex in r")
                )
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        record = {
            "case": str(args.case),
            "overrides": args.overrides,
            "max_stretch": args.max_stretch,
            "offsets_measured": list(measured),
            "seconds": seconds,
            "fits": rows,
        }
        args.out.write_text(json.dumps(record, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
