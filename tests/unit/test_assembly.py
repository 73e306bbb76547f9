"""The Jacobian assembled through dolfinx's CSR matrix (softfoam_app.solve.assembly) equals
dolfinx's own PETSc assembly, the residual without lifting equals dolfinx's at a state that
satisfies the Dirichlet conditions (and not at one that does not), and the kernels' compiler
flags keep NaN visible.

tests/mpi/test_assembly_parallel.py runs the same checks on 2 ranks."""

import numpy as np
from conftest import (
    TINY_STRIP,
    check_csr_jacobian_equals_petsc_assembly,
    check_lifting_free_residual,
    check_nan_state_gives_nan_residual,
    deformed_model,
)
from mpi4py import MPI


def test_csr_jacobian_equals_petsc_assembly(tmp_path):
    check_csr_jacobian_equals_petsc_assembly(MPI.COMM_SELF, tmp_path)


def test_lifting_free_residual(tmp_path):
    check_lifting_free_residual(MPI.COMM_SELF, tmp_path)


def test_nan_state_gives_nan_residual(tmp_path):
    check_nan_state_gives_nan_residual(MPI.COMM_SELF, tmp_path)


def test_assembly_benchmark_runs_and_compares(tmp_path):
    """benchmarks/assembly.py on the tiny strip: every variant timed, the routes' matrices
    equal to round-off."""
    import json

    from benchmarks import assembly as bench

    out = tmp_path / "assembly.json"
    assert (
        bench.main(
            [
                str(TINY_STRIP),
                "--set",
                f"mesh.cache_dir={tmp_path / 'meshes'}",
                "--repeat",
                "2",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    result = json.loads(out.read_text())
    assert len(result["rows"]) == 12
    assert result["jacobian_by_cell_tag"]
    assert all(r["median_ms"] > 0 for r in result["rows"])
    assert max(result["relative_difference"].values()) < 1e-12


def test_block_jacobian_free_block_equals_full(tmp_path):
    """model.block_jacobian(free): the free block's entries are the full Jacobian's, the
    coupling is dropped and the held block is regular (a mass matrix), so that a staggered
    half may assemble it instead of the full Jacobian."""
    from dolfinx import fem
    from dolfinx.fem import petsc as fem_petsc
    from petsc4py import PETSc

    model = deformed_model(MPI.COMM_SELF, tmp_path)
    full = fem_petsc.assemble_matrix(fem.form(model.jacobian), bcs=model.bcs)
    full.assemble()
    phi = np.asarray(model.phi_dofs, dtype=PETSc.IntType)
    mechanics = np.setdiff1d(np.arange(full.getSize()[0]), phi).astype(PETSc.IntType)

    def block(A, rows, cols):
        return A.createSubMatrix(PETSc.IS().createGeneral(rows), PETSc.IS().createGeneral(cols))

    for free, solved, held in (("mechanics", mechanics, phi), ("phi", phi, mechanics)):
        B = fem_petsc.assemble_matrix(fem.form(model.block_jacobian(free)), bcs=model.bcs)
        B.assemble()
        reference = block(full, solved, solved)
        difference = block(B, solved, solved)
        difference.axpy(-1.0, reference)
        assert difference.norm() <= 1e-13 * reference.norm()
        assert block(full, solved, held).norm() > 0  # there was a coupling to drop
        assert block(B, solved, held).norm() == 0
        diagonal = block(B, held, held).getDiagonal().getArray()
        assert diagonal.min() > 0
