"""Gamma_0 of the bulk strip from steady states: G(v) at the same speeds on three band
sizes, extrapolated to h -> 0 at each speed, then to v -> 0 (studies/steady_convergence.py,
the same study as `softfoam converge` of a steady case, here with the JSON written where
the docs keep it).

    mpiexec -n 2 .venv/bin/python benchmarks/steady_gamma0.py cases/bulk_steady.yaml \
        --sizes 0.25 0.1767767 0.125 --speeds 1.0 0.3 0.1 0.03 0.01 \
        --out docs/results/steady_state/2026-12-22_a47b7f2/gamma0_default.json

The figure (next to the JSON) shows G(v) at each size, the limit, the 1D profile's
2.0268 and the strip's own v -> 0 value (its wake column).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from mpi4py import MPI

import softfoam_app  # noqa: F401  (dolfinx_solver before dolfinx)
from softfoam_app import log
from softfoam_app.studies.steady_convergence import steady_study, summary_line, write

GAMMA_BULK = 2.0268  # the closed form the committed results were measured against


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("case")
    p.add_argument("--sizes", type=float, nargs=3, default=[0.25, 0.1767767, 0.125])
    p.add_argument(
        "--nested",
        type=float,
        metavar="H0",
        help="instead of --sizes: one mesh at band size H0, its band refined once and twice "
        "(H0, H0/2, H0/4; geometry.refine.refine_band), so the sizes differ by h alone",
    )
    p.add_argument("--speeds", type=float, nargs="+", default=[1.0, 0.3, 0.1, 0.03, 0.01])
    p.add_argument(
        "--out", default="docs/results/steady_state/2026-12-22_a47b7f2/gamma0_default.json"
    )
    p.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a case key (as softfoam run --set)",
    )
    args = p.parse_args()
    result = steady_study(args.case, args.overrides, args.sizes, args.nested, args.speeds)
    log.info(summary_line(result))
    write(result, Path(args.out), MPI.COMM_WORLD)


if __name__ == "__main__":
    main()
