"""Time one assembly of a case's Newton system (and of its strain energy, assembled after
every step): dolfinx's PETSc assembler against the CSR route of softfoam_app.solve.assembly,
dolfinx's Newton residual (with its lifting of the Dirichlet conditions) against the
integrator's lifting-free one, and the kernels compiled with dolfinx's default flags against
softfoam_app.models.kernels.JIT_OPTIONS; and the Jacobian's integrals one by one (by cell
tag: a reduced strip's lattice and its continuum).

    .venv/bin/python benchmarks/assembly.py cases/honeycomb_zigzag.yaml [--set KEY=VALUE]
    .venv/bin/mpiexec -n 2 .venv/bin/python benchmarks/assembly.py cases/honeycomb_zigzag.yaml
    ... --repeat 20 --out results/assembly.json

The state is the case's initial one with the top at its first hold stretch (the matrix
values do not change the cost); a reduced strip's continuum is fitted first. Each variant
is timed --repeat times after one warm-up; the table gives the median and the smallest, in
ms, the largest over ranks, and each median's ratio to the first row of its quantity
(dolfinx's default: PETSc assembler, default flags). It also prints the largest difference
between the Jacobians of the two routes, relative to the matrix norm, which must be
round-off. The machine is shared: compare the ratios of one invocation.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import softfoam_app  # noqa: F401, I001  (dolfinx_solver, where present, before dolfinx)

# isort: split
import numpy as np
import ufl
from dolfinx import fem
from dolfinx.fem import petsc as fem_petsc
from dolfinx.jit import get_options as get_jit_options
from mpi4py import MPI
from petsc4py import PETSc

from softfoam_app.case.loading import load_case
from softfoam_app.geometry.cache import build_domain
from softfoam_app.measure.effective import hold_levels
from softfoam_app.measure.homogenise import fit_for_case
from softfoam_app.models import make_model
from softfoam_app.models.kernels import JIT_OPTIONS
from softfoam_app.solve.assembly import CsrJacobian, LiftingFreeResidual

DEFAULT_FLAGS = {"cffi_extra_compile_args": get_jit_options()["cffi_extra_compile_args"]}


def timed(call, repeat: int, comm) -> tuple[float, float]:
    call()
    seconds = []
    for _ in range(repeat):
        comm.Barrier()
        start = time.perf_counter()
        call()
        seconds.append(comm.allreduce(time.perf_counter() - start, op=MPI.MAX))
    return float(np.median(seconds)), float(min(seconds))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("case")
    parser.add_argument("--set", dest="overrides", action="append", default=[])
    parser.add_argument("--repeat", type=int, default=20)
    parser.add_argument("--out", help="write the table as JSON here")
    args = parser.parse_args(argv)
    comm = MPI.COMM_WORLD
    case = load_case(args.case, args.overrides)
    stretches, _ = hold_levels(case, comm)
    reduced = getattr(case.geometry, "reduced", False)  # (a lattice's key only)
    law = fit_for_case(case, stretches, comm).law if reduced else None
    model = make_model(build_domain(case, comm), case, law)
    model.initial_state()
    model.set_time(case.loading.ramp_time, stretches[0])
    for bc in model.bcs:  # the state holds its conditions, as Newton's does in a hold
        bc.set(model.w.x.array)
    x = fem_petsc.create_vector(model.W)
    fem_petsc.assign(model.w, x)

    rows, matrices = [], {}
    for flags_name, flags in (("default flags", DEFAULT_FLAGS), ("JIT_OPTIONS", JIT_OPTIONS)):
        jacobian = fem.form(model.jacobian, jit_options=flags)
        residual = fem.form(model.residual, jit_options=flags)
        energy = fem.form(model.strain_density * ufl.dx(model.mesh), jit_options=flags)
        b = fem_petsc.create_vector(model.W)

        def assemble_residual():
            with b.localForm() as local:
                local.set(0.0)
            fem_petsc.assemble_vector(b, residual)
            b.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)

        newton_b = fem_petsc.create_vector(model.W)
        lifting_free = LiftingFreeResidual(residual, model.bcs, model.w, jacobian)

        def dolfinx_newton_residual():
            fem_petsc.assemble_residual(None, x, newton_b, model.w, residual, jacobian, model.bcs)

        A_petsc = fem_petsc.create_matrix(jacobian)

        def assemble_petsc():
            A_petsc.zeroEntries()
            fem_petsc.assemble_matrix(A_petsc, jacobian, bcs=model.bcs, diag=1.0)
            A_petsc.assemble()

        A_csr = fem_petsc.create_matrix(jacobian)
        csr = CsrJacobian(jacobian, model.bcs, model.w, A_csr)
        # (what is assembled, how, the call); each quantity's first row is its baseline
        variants = (
            (
                "strain energy",
                "strain energy (a scalar, every step)",
                lambda: model.assemble_scalar(energy),
            ),
            ("residual", "residual", assemble_residual),
            (
                "Newton residual",
                "residual, lifting and conditions (dolfinx's)",
                dolfinx_newton_residual,
            ),
            (
                "Newton residual",
                "residual and conditions, no lifting",
                lambda: lifting_free(None, x, newton_b),
            ),
            ("Jacobian", "Jacobian, PETSc assembler", assemble_petsc),
            ("Jacobian", "Jacobian, CSR route", lambda: csr(None, x, A_csr, A_csr)),
        )
        for quantity, name, call in variants:
            median, best = timed(call, args.repeat, comm)
            rows.append(
                {
                    "quantity": quantity,
                    "assembly": name,
                    "flags": flags_name,
                    "median_ms": 1e3 * median,
                    "min_ms": 1e3 * best,
                }
            )
        matrices[flags_name] = (A_petsc, A_csr)

    by_integral = []  # the Jacobian's integrals one by one, through the CSR route
    for tag in sorted({i.subdomain_id() for i in model.jacobian.integrals()}, key=str):
        part = ufl.Form([i for i in model.jacobian.integrals() if i.subdomain_id() == tag])
        compiled = fem.form(part, jit_options=JIT_OPTIONS)
        csr = fem.create_matrix(compiled)

        def assemble_part(compiled=compiled, csr=csr):
            csr.set_value(0.0)
            fem.assemble_matrix(csr, compiled)  # (its pattern lacks other tags' rows)

        median, best = timed(assemble_part, args.repeat, comm)
        by_integral.append(
            {
                "cell_tag": str(tag),
                "metadata": [dict(i.metadata()) for i in part.integrals()],
                "median_ms": 1e3 * median,
                "min_ms": 1e3 * best,
            }
        )

    reference = matrices["default flags"][0]
    norm = reference.norm()
    differences = {}
    for flags_name, (A_petsc, A_csr) in matrices.items():
        for route, A in (("PETSc assembler", A_petsc), ("CSR route", A_csr)):
            d = A.copy()
            d.axpy(-1.0, reference)
            differences[f"{route}, {flags_name}"] = d.norm() / norm
    base = {}
    for r in rows:
        base.setdefault(r["quantity"], r["median_ms"])
        r["ratio_to_default"] = base[r["quantity"]] / r["median_ms"]
    if comm.rank == 0:
        print(
            f"{args.case}: {model.num_dofs()} dofs, {model.num_cells()} cells, "
            f"{comm.size} rank(s), {args.repeat} repeats"
        )
        print("| assembly | flags | median ms | min ms | speed-up on dolfinx's default |")
        print("|---|---|---|---|---|")
        for r in rows:
            print(
                f"| {r['assembly']} | {r['flags']} | {r['median_ms']:.2f} | "
                f"{r['min_ms']:.2f} | {r['ratio_to_default']:.2f}x |"
            )
        print(
            "Jacobian by cell tag (CSR route, JIT_OPTIONS): "
            + ", ".join(f"{r['cell_tag']} {r['median_ms']:.2f} ms" for r in by_integral)
        )
        print(
            "Jacobian against the PETSc assembler with default flags, relative to its norm: "
            + ", ".join(f"{k} {v:.1e}" for k, v in differences.items())
        )
        if args.out:
            Path(args.out).parent.mkdir(parents=True, exist_ok=True)
            Path(args.out).write_text(
                json.dumps(
                    {
                        "case": args.case,
                        "overrides": args.overrides,
                        "ranks": comm.size,
                        "dofs": model.num_dofs(),
                        "cells": model.num_cells(),
                        "repeat": args.repeat,
                        "jit_options": JIT_OPTIONS,
                        "rows": rows,
                        "jacobian_by_cell_tag": by_integral,
                        "relative_difference": differences,
                    },
                    indent=1,
                )
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
