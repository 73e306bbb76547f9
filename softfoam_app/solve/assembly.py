"""Faster assembly of the Newton systems: the Jacobian inserted through dolfinx's own CSR
matrix.

Measured with benchmarks/assembly.py on the default honeycomb (24k dofs, 8.9k cells, one
rank; docs/bench/README.md, "Assembly through dolfinx's CSR matrix"):
- dolfinx's PETSc assembler places each cell's 12 x 12 block with MatSetValuesLocal;
  dolfinx's MatrixCSR places it directly, and one MatSetValuesCOO call then copies the
  owned rows into the PETSc matrix through a map PETSc builds once: a Jacobian in 31 ms
  instead of 45 ms, the same matrix (difference 0 serial, 2e-18 on 2 ranks).
- The form kernels are compiled with models.kernels.JIT_OPTIONS (see there).
"""

from __future__ import annotations

import numpy as np
from dolfinx import fem
from dolfinx.fem import petsc as fem_petsc
from petsc4py import PETSc


class CsrJacobian:
    """SNES Jacobian callback that assembles `form` (with `bcs` and 1 on their diagonal, as
    dolfinx's assemble_jacobian) into a dolfinx CSR matrix and copies it into `A`, a
    matrix created by dolfinx for the same form, whose pattern this makes COO."""

    def __init__(self, form: fem.Form, bcs, u: fem.Function, A: PETSc.Mat):
        self.form, self.bcs, self.u = form, list(bcs), u
        self.csr = fem.create_matrix(form)
        rows_map, cols_map = self.csr.index_map(0), self.csr.index_map(1)
        if self.csr.block_size != [1, 1]:
            raise ValueError(f"CsrJacobian needs a block size of 1, got {self.csr.block_size}")
        owned = rows_map.size_local
        indptr = self.csr.indptr
        self.entries = int(indptr[owned])
        local_rows = np.repeat(np.arange(owned, dtype=np.int32), np.diff(indptr[: owned + 1]))
        global_rows = rows_map.local_to_global(local_rows).astype(PETSc.IntType)
        global_cols = cols_map.local_to_global(self.csr.indices[: self.entries]).astype(
            PETSc.IntType
        )
        A.setPreallocationCOO(global_rows, global_cols)

    def __call__(self, snes, x: PETSc.Vec, A: PETSc.Mat, P: PETSc.Mat) -> None:
        x.ghostUpdate(PETSc.InsertMode.INSERT, PETSc.ScatterMode.FORWARD)
        fem_petsc.assign(x, self.u)
        self.csr.set_value(0.0)
        fem.assemble_matrix(self.csr, self.form, self.bcs, diag=1.0)
        self.csr.scatter_reverse()
        A.setValuesCOO(self.csr.data[: self.entries], addv=PETSc.InsertMode.INSERT_VALUES)


def use_csr_jacobian(problem: fem_petsc.NonlinearProblem, bcs) -> CsrJacobian:
    """Replace a NonlinearProblem's Jacobian assembly (one form, no preconditioner form)
    by CsrJacobian; returns it."""
    callback = CsrJacobian(problem.J, bcs, problem.u, problem.A)
    problem.solver.setJacobian(callback, problem.A, problem.A)
    return callback
