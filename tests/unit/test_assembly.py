"""The Jacobian assembled through dolfinx's CSR matrix (softfoam_app.assembly) equals
dolfinx's own PETSc assembly, and the kernels' compiler flags keep NaN visible.

tests/mpi/test_assembly_parallel.py runs the same checks on 2 ranks."""

from pathlib import Path

import numpy as np
from mpi4py import MPI

CASE = Path(__file__).parents[1] / "cases" / "tiny_strip.yaml"


def deformed_model(comm, tmp_path):
    """The tiny strip's model at a smooth, non-homogeneous state: u and phi vary from cell
    to cell, so every block of the Jacobian is non-trivial."""
    from dolfinx import fem

    from softfoam_app.config import load_case
    from softfoam_app.geometry import build_domain
    from softfoam_app.model import FoamModel

    case = load_case(CASE, [f"mesh.cache_dir={tmp_path / 'meshes'}"])
    model = FoamModel(build_domain(case, comm), case)
    model.initial_state()
    model.set_time(0.0, 1.3)
    for name, values in (("u", lambda x: np.stack([0.02 * x[0] * x[1], 0.05 * x[1] ** 2])),
                         ("phi", lambda x: 1.0 - 0.3 * np.exp(-(x[0] ** 2 + x[1] ** 2) / 4))):
        sub = model.W.sub(model.fields[name])
        space, dofs = sub.collapse()
        f = fem.Function(space)
        f.interpolate(values)
        model.w.x.array[dofs] = f.x.array
    model.w.x.scatter_forward()
    assert model.bcs
    return model


def check_csr_jacobian_equals_petsc_assembly(comm, tmp_path):
    from dolfinx import fem
    from dolfinx.fem import petsc as fem_petsc

    from softfoam_app.assembly import CsrJacobian

    model = deformed_model(comm, tmp_path)
    form = fem.form(model.jacobian)
    reference = fem_petsc.assemble_matrix(form, bcs=model.bcs, diag=1.0)
    reference.assemble()
    A = fem_petsc.create_matrix(form)
    x = fem_petsc.create_vector(model.W)
    fem_petsc.assign(model.w, x)
    callback = CsrJacobian(form, model.bcs, model.w, A)
    for _ in range(2):  # a second call overwrites, it does not add
        callback(None, x, A, A)
    assert A.getSize() == reference.getSize()
    assert A.getInfo()["nz_used"] == reference.getInfo()["nz_used"]
    difference = A.copy()
    difference.axpy(-1.0, reference)
    assert reference.norm() > 1.0
    assert difference.norm() <= 1e-12 * reference.norm()


def check_nan_state_gives_nan_residual(comm, tmp_path):
    from dolfinx import fem
    from dolfinx.fem import petsc as fem_petsc
    from petsc4py import PETSc

    from softfoam_app.assembly import JIT_OPTIONS

    model = deformed_model(comm, tmp_path)
    residual = fem.form(model.residual, jit_options=JIT_OPTIONS)
    b = fem_petsc.assemble_vector(residual)
    assert np.isfinite(b.norm())
    u_dofs = np.asarray(model.W.sub(model.fields["u"]).collapse()[1])
    owned = u_dofs[u_dofs < model.W.dofmap.index_map.size_local]
    if comm.rank == 0:
        model.w.x.array[owned[0]] = np.nan
    model.w.x.scatter_forward()
    b = fem_petsc.assemble_vector(residual)
    b.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
    assert not np.isfinite(b.norm())


def test_csr_jacobian_equals_petsc_assembly(tmp_path):
    check_csr_jacobian_equals_petsc_assembly(MPI.COMM_SELF, tmp_path)


def test_nan_state_gives_nan_residual(tmp_path):
    check_nan_state_gives_nan_residual(MPI.COMM_SELF, tmp_path)


def test_assembly_benchmark_runs_and_compares(tmp_path):
    """benchmarks/assembly.py on the tiny strip: every variant timed, the routes' matrices
    equal to round-off."""
    import importlib.util
    import json

    path = Path(__file__).parents[2] / "benchmarks" / "assembly.py"
    spec = importlib.util.spec_from_file_location("assembly_benchmark", path)
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    out = tmp_path / "assembly.json"
    assert bench.main([str(CASE), "--set", f"mesh.cache_dir={tmp_path / 'meshes'}",
                       "--repeat", "2", "--out", str(out)]) == 0
    result = json.loads(out.read_text())
    assert len(result["rows"]) == 8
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
        return A.createSubMatrix(PETSc.IS().createGeneral(rows),
                                 PETSc.IS().createGeneral(cols))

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
