"""The integrator's PETSc defaults reach the MUMPS factorisation, and a case's
solver.petsc_options override them: AMF ordering (ICNTL(7) = 2) and no scaling
(ICNTL(8) = 0, docs/results/mumps_scaling/), read back from the factor MUMPS used."""

import pytest
from conftest import fixed_steps, tiny_strip
from petsc4py import PETSc

import softfoam_app  # noqa: F401  (imports dolfinx_solver, where present, before dolfinx)


def factor_controls(case, prefix: str) -> tuple[int, int]:
    _, integrator, _ = fixed_steps(case, prefix, steps=1)
    factor = integrator.snes.getKSP().getPC().getFactorMatrix()
    return factor.getMumpsIcntl(7), factor.getMumpsIcntl(8)


@pytest.mark.parametrize("active_set", ["reduced", "fixed_pattern"])
def test_mumps_defaults_reach_the_factorisation(tmp_path, active_set):
    case = tiny_strip(tmp_path, {"active_set": active_set})
    assert factor_controls(case, f"opts_{active_set}_") == (2, 0)


def test_case_petsc_options_override_the_defaults(tmp_path):
    case = tiny_strip(tmp_path, {"petsc_options": {"mat_mumps_icntl_8": 77}})
    assert factor_controls(case, "opts_override_") == (2, 77)


@pytest.mark.parametrize("active_set", ["reduced", "fixed_pattern"])
def test_sub_solver_options_reach_the_block_preconditioner(tmp_path, active_set):
    """A block preconditioner's sub_ options in solver.petsc_options reach its
    sub-solvers, also after the reduced system of a later step was set up afresh."""
    options = {
        "ksp_type": "gmres",
        "ksp_rtol": 1e-10,
        "pc_type": "bjacobi",
        "sub_ksp_type": "preonly",
        "sub_pc_type": "lu",
        "sub_pc_factor_mat_solver_type": "petsc",
    }
    case = tiny_strip(tmp_path, {"active_set": active_set, "petsc_options": options})
    # the second step's reduced system is set up afresh
    _, integrator, _ = fixed_steps(case, f"opts_sub_{active_set}_", steps=2)
    ksp = integrator.ksp if integrator.fixed_pattern else integrator.snes.getKSP()
    sub = ksp.getPC().getBJacobiSubKSP()[0]
    assert sub.getPC().getType() == "lu"
    assert sub.getPC().getFactorSolverType() == "petsc"
    # The integrator's MUMPS defaults stay unread here: drop them, so that PETSc does not
    # list them as unused options at exit.
    database = PETSc.Options()
    for key in [k for k in database.getAll() if k.startswith(f"opts_sub_{active_set}_")]:
        database.delValue(key)
