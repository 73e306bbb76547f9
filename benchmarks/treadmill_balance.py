"""Where a treadmill's shift puts a strip out of balance: one shift of a checkpointed state.

    .venv/bin/python benchmarks/treadmill_balance.py RUN [--level 0] [--stretch S] \
        [--region NAME X0 X1 ...] [--out JSON]

RUN: a results folder of a treadmill run (loading.treadmill_path) whose level folder still
holds its checkpoint.h5 (a run in progress, or one stopped). The state is read back, the
rates are switched off (backward Euler with w_n = w), and the quasi-static residual is
assembled before and after one shift: a shift that maps an equilibrium state onto an
equilibrium state leaves R_after = S R_before, so D = R_after - S R_before is the
imbalance the shift adds. Printed: |D| a cell column (the lattice band's rows and the
continuum above them apart), the largest entries and where they are, and for each region
(--region NAME X0 X1; by default the band's start and the far end's last two columns) the
energy its imbalance releases to first order, D_r . K^-1 D_r / 2 with K the tangent at the
shifted state, against G P (the energy one period of crack advance draws).
Serial only (it builds the whole strip on one rank).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

try:
    import dolfinx_solver  # noqa: F401  (the PyPI wheel's PETSc before dolfinx)
except ImportError:
    pass
import numpy as np
from dolfinx import fem
from dolfinx.fem import petsc as fem_petsc
from mpi4py import MPI
from petsc4py import PETSc

from softfoam_app.case.loading import load_case
from softfoam_app.geometry.cache import build_domain
from softfoam_app.geometry.lattice_layout import band_height, band_start
from softfoam_app.io import restart
from softfoam_app.measure.homogenise import fit_for_case
from softfoam_app.measure.ruptures import RuptureTracker
from softfoam_app.models import make_model
from softfoam_app.solve.integrator import TimeIntegrator
from softfoam_app.solve.treadmill import Treadmill


def dof_coordinates(W, fields: dict) -> np.ndarray:
    """(n, 2) coordinates of every dof of the mixed space W (all its leaves are P1)."""
    coords = np.zeros((W.dofmap.index_map.size_local * W.dofmap.index_map_bs, 2))
    for index in fields.values():
        if index is None:
            continue
        sub = W.sub(index)
        leaves = [sub.sub(c) for c in range(sub.num_sub_spaces)] if sub.num_sub_spaces else [sub]
        for leaf in leaves:
            V, parent = leaf.collapse()
            coords[np.asarray(parent).ravel()] = V.tabulate_dof_coordinates()[:, :2]
    return coords


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", type=Path)
    parser.add_argument("--level", type=int, default=0)
    parser.add_argument("--stretch", type=float, help="the level's stretch (default: the log's)")
    parser.add_argument("--region", nargs=3, action="append", metavar=("NAME", "X0", "X1"))
    parser.add_argument("--out", type=Path)
    args = parser.parse_args(argv)
    comm = MPI.COMM_WORLD
    if comm.size > 1:
        parser.error("serial only")
    folder = args.run / f"level_{args.level:02d}"
    case = load_case(args.run / "case.resolved.yaml")
    if case.loading.treadmill_path is None:
        parser.error(f"{args.run}: not a treadmill run (loading.treadmill_path is null)")
    stretch = args.stretch
    if stretch is None:
        summary = args.run / "summary.json"
        if not summary.exists():
            parser.error("give --stretch: the run has no summary.json yet")
        stretch = json.loads(summary.read_text())["levels"][args.level]["stretch"]
    reduced = getattr(case.geometry, "reduced", False)
    continuum = fit_for_case(case, [stretch], comm) if reduced else None
    model = make_model(build_domain(case, comm), case, continuum.law if continuum else None)
    tracker = RuptureTracker(model, case.loading.tip_threshold, case.mesh.band_half_height)
    integrator = TimeIntegrator(model)
    treadmill = Treadmill(model, tracker)
    state = restart.load_level(folder, model, integrator, tracker)
    treadmill.restore(state["treadmill"], model, tracker)
    model.set_time(state["t"], stretch)
    model.dt.value = integrator.dt
    model.bdf_a.value, model.bdf_c.value = 1.0, 0.0  # backward Euler from w_n = w: no rates
    residual_form = fem.form(model.residual)
    fixed = np.concatenate([bc.dof_indices()[0] for bc in model.bcs])

    def residual() -> np.ndarray:
        r = fem.assemble_vector(residual_form).array.copy()
        r[fixed] = 0.0
        return r

    before = residual()
    tip = tracker.tip()
    treadmill.shift(model, integrator, tracker)
    imbalance = residual() - treadmill.matrix @ before
    imbalance[fixed] = 0.0
    X = dof_coordinates(model.W, model.fields)
    P, geo = treadmill.period, case.geometry
    edge = (
        band_height(geo.kind, geo.ligament_length, geo.resolved_rows)
        if getattr(geo, "reduced", False)
        else 0.0
    )
    columns = np.floor(X[:, 0] / P).astype(int)
    table = []
    for k in range(columns.max() + 1):
        inside = columns == k
        band = inside & (np.abs(X[:, 1]) <= edge + 1e-9)
        table.append(
            {
                "column": k,
                "x": k * P,
                "band": float(np.linalg.norm(imbalance[band])),
                "continuum": float(np.linalg.norm(imbalance[inside & ~band])),
                "before": float(np.linalg.norm(before[inside])),
            }
        )
    regions = args.region or []
    if not regions:
        start = band_start(geo) if getattr(geo, "reduced", False) else 0.0
        regions = [
            ("band start", start - 2 * P, start + P),
            ("far end", treadmill.limit - 2 * P, geo.length + 1.0),
        ]
    A = fem_petsc.assemble_matrix(fem.form(model.jacobian), bcs=model.bcs)
    A.assemble()
    ksp = PETSc.KSP().create(MPI.COMM_SELF)
    ksp.setOperators(A)
    ksp.setType("preonly")
    ksp.getPC().setType("lu")
    ksp.getPC().setFactorSolverType("mumps")
    G = model.case.loading.hold_G
    released = {}
    rest = np.ones(imbalance.size, dtype=bool)
    for name, x0, x1 in [*regions, ("rest", None, None)]:
        mask = rest.copy() if x0 is None else (X[:, 0] >= float(x0)) & (X[:, 0] <= float(x1))
        rest &= ~mask
        b, x = A.createVecRight(), A.createVecRight()
        b.array[:] = np.where(mask, imbalance, 0.0)
        ksp.solve(b, x)
        released[name] = 0.5 * b.dot(x)
    result = {
        "run": str(args.run),
        "t": state["t"],
        "tip": tip,
        "shifts_before": treadmill.shifts - 1,
        "period": P,
        "residual_before": float(np.linalg.norm(before)),
        "imbalance": float(np.linalg.norm(imbalance)),
        "columns": table,
        "released": released,
        "G_P": None if not G else G[args.level] * P,
    }
    print(
        f"{args.run}: t = {state['t']:.4g}, tip x = {tip:.1f}, after {result['shifts_before']} "
        f"shifts; |R| before {result['residual_before']:.3e}, |D| {result['imbalance']:.3e}"
    )
    print(" col       x    |D| band  |D| continuum  |R| before")
    for row in table:
        if max(row["band"], row["continuum"]) > 1e-9 * max(result["imbalance"], 1e-300):
            print(
                f"{row['column']:4d} {row['x']:7.1f}  {row['band']:10.3e}  "
                f"{row['continuum']:12.3e}  {row['before']:10.3e}"
            )
    for name, energy in released.items():
        share = f", {energy / result['G_P']:.2%} of G P" if result["G_P"] else ""
        print(f"released to first order, {name}: {energy:.4g}{share}")
    if args.out:
        args.out.write_text(json.dumps(result, indent=1) + "\n")
    return result


if __name__ == "__main__":
    main()
