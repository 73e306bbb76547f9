"""Faster assembly of the Newton systems: the Jacobian inserted through dolfinx's own CSR
matrix.

Measured with benchmarks/assembly.py on the default honeycomb (24k dofs, 8.9k cells, one
rank; docs/performance.md, "What was measured and not adopted", its last item, and
docs/results/assembly/):
- dolfinx's PETSc assembler places each cell's 12 x 12 block with MatSetValuesLocal;
  dolfinx's MatrixCSR places it directly, and one MatSetValuesCOO call then copies the
  owned rows into the PETSc matrix through a map PETSc builds once: a Jacobian in 31 ms
  instead of 45 ms, the same matrix (difference 0 serial, 2e-18 on 2 ranks).
- The form kernels are compiled with models.kernels.JIT_OPTIONS (see there).

The residual skips dolfinx's lifting (apply_lifting), which adds J (g - x) for the
Dirichlet dofs' values g, where Newton starts from a state that already holds g
(holds_bcs): Newton keeps it there (the Jacobian's rows there are the identity and the
residual's entries x - g are zero), so the lifting would add zeros. It cost as much as
the residual itself: on a reduced strip every continuum node's phi and p are Dirichlet
dofs, so the lifting computes the Jacobian of each continuum cell (26 ms against 9 ms for
the residual on a 32-row strip; docs/performance.md). Where the values have moved since
the last solve (the loading ramp) the residual lifts as dolfinx's does: the first Newton
step then carries the boundary's increment into the interior, where a state with the
increment on the boundary's nodes alone can fold the cells beside it.
"""

from __future__ import annotations

import numpy as np
from dolfinx import fem
from dolfinx.fem import petsc as fem_petsc
from mpi4py import MPI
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


def holds_bcs(function: fem.Function, bcs, rtol: float = 1e-12) -> bool:
    """Whether function's Dirichlet dofs hold their conditions' values within rtol (of
    the largest value) on every rank; where they do, they are set to them exactly."""
    values = function.x.array.copy()
    for bc in bcs:
        bc.set(values)
    scale = 1.0 + float(np.abs(values).max(initial=0.0))
    near = bool(np.abs(values - function.x.array).max(initial=0.0) <= rtol * scale)
    comm = function.function_space.mesh.comm
    if not comm.allreduce(near, op=MPI.LAND):
        return False
    function.x.array[:] = values
    return True


class LiftingFreeResidual:
    """SNES residual callback: the residual at x with x - g in the Dirichlet rows, as
    dolfinx's assemble_residual, with its lifting only while `lift` is set (needed where
    x does not hold the conditions; see the module docstring)."""

    def __init__(self, form: fem.Form, bcs, u: fem.Function, jacobian: fem.Form):
        self.form, self.bcs, self.u, self.jacobian = form, list(bcs), u, jacobian
        self.lift = False

    def __call__(self, snes, x: PETSc.Vec, b: PETSc.Vec) -> None:
        x.ghostUpdate(PETSc.InsertMode.INSERT, PETSc.ScatterMode.FORWARD)
        fem_petsc.assign(x, self.u)
        with b.localForm() as local:
            local.set(0.0)
        fem_petsc.assemble_vector(b, self.form)
        if self.lift:
            fem_petsc.apply_lifting(b, [self.jacobian], bcs=[self.bcs], x0=[x], alpha=-1.0)
        b.ghostUpdate(PETSc.InsertMode.ADD, PETSc.ScatterMode.REVERSE)
        fem_petsc.set_bc(b, self.bcs, x0=x, alpha=-1.0)
        b.ghostUpdate(PETSc.InsertMode.INSERT, PETSc.ScatterMode.FORWARD)


def use_lifting_free_residual(problem: fem_petsc.NonlinearProblem, bcs) -> LiftingFreeResidual:
    """Replace a NonlinearProblem's residual assembly (one form) by LiftingFreeResidual,
    returned: set its `lift` before each solve (not holds_bcs)."""
    callback = LiftingFreeResidual(problem.F, bcs, problem.u, problem.J)
    problem.solver.setFunction(callback, problem.b)
    return callback


def use_csr_jacobian(problem: fem_petsc.NonlinearProblem, bcs) -> CsrJacobian:
    """Replace a NonlinearProblem's Jacobian assembly (one form, no preconditioner form)
    by CsrJacobian; returns it."""
    callback = CsrJacobian(problem.J, bcs, problem.u, problem.A)
    problem.solver.setJacobian(callback, problem.A, problem.A)
    return callback
