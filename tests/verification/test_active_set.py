"""solver.active_set = fixed_pattern and reduced_kept against PETSc's reduced-space VI
(vinewtonrsls).

fixed_pattern is the same active-set Newton with the bound dofs eliminated in place
(rows and columns zeroed, 1 on the diagonal) instead of cut out: the same active set, step,
projection and convergence tests, so it must take the same iterations to the same state
(to the round-off of a different but equivalent linear system), monolithic and staggered
(whose held block is a set of dofs with equal bounds; there a solve that starts near
convergence may stop one iteration apart, at the same state). What it is for: the matrix keeps one
sparsity pattern, so the direct solver analyses it once, where vinewtonrsls analyses the
reduced matrix at every iteration; PETSc's own event counts check both. With the fixed
pattern, solver.linear_solver lagged_lu keeps a factorisation inside GMRES: the same
iterates again, with fewer numeric factorisations (PETSc's count). reduced_kept solves
vinewtonrsls's own reduced matrix, kept while the active set does not change: the same
iterations again, with an analysis only where the set changed (PETSc's count).

The tests marked mpi pass under `mpiexec -n 2 python -m mpi4py -m pytest -m mpi FILE`.
"""

import numpy as np
import pytest
from conftest import fixed_steps, tiny_strip
from petsc4py import PETSc

import softfoam_app  # noqa: F401  (imports dolfinx_solver, where present, before dolfinx)


def symbolic_factorisations() -> int:
    return PETSc.Log.Event("MatLUFactorSym").getPerfInfo()["count"]


@pytest.mark.mpi
@pytest.mark.parametrize("own", ["fixed_pattern", "reduced_kept"])
@pytest.mark.parametrize("strategy", ["monolithic", "staggered"])
def test_own_newton_takes_the_same_iterations(tmp_path, strategy, own):
    runs = {}
    for active_set in ("reduced", own):
        case = tiny_strip(
            tmp_path, {"strategy": strategy, "active_set": active_set, "staggered_tolerance": 1e-9}
        )
        _, integrator, history = fixed_steps(case, f"as_{strategy}_{active_set}_")
        runs[active_set] = (integrator.stats, history)
    (reduced, phi_reduced), (fixed, phi_fixed) = runs["reduced"], runs[own]
    assert float((phi_reduced[0] - phi_reduced[-1]).max()) > 1e-3  # the damage moved
    for k, (a, b) in enumerate(zip(phi_reduced, phi_fixed)):
        assert np.abs(a - b).max() < 1e-10, k
    assert fixed.alternate_iterations == reduced.alternate_iterations
    if strategy == "monolithic":
        assert fixed.newton_iterations == reduced.newton_iterations
    else:
        # A held half often starts within a few times atol of convergence: the two
        # linear systems' round-off then decides whether one more iteration is needed
        # (108 against 103 here), not the step.
        assert (
            abs(fixed.newton_iterations - reduced.newton_iterations)
            <= 0.1 * reduced.newton_iterations
        )


def test_fixed_pattern_analyses_the_matrix_once(tmp_path):
    PETSc.Log.begin()
    counts = {}
    for active_set in ("reduced", "fixed_pattern"):
        before = symbolic_factorisations()
        case = tiny_strip(tmp_path, {"active_set": active_set})
        model, integrator, _ = fixed_steps(case, f"as_count_{active_set}_")
        counts[active_set] = (
            symbolic_factorisations() - before,
            integrator.stats.newton_iterations,
        )
        # bound dofs were eliminated: the pre-crack's phi has equal bounds throughout
        assert np.count_nonzero(integrator.lower.array == integrator.upper.array) > 0
    symbolic, newton = counts["reduced"]
    assert newton > 6 and symbolic == newton  # one analysis per iteration
    symbolic, newton = counts["fixed_pattern"]
    assert newton > 6 and symbolic == 1  # one analysis for all of them


def test_reduced_kept_analyses_only_a_changed_active_set(tmp_path):
    """reduced_kept: one analysis per submatrix extracted afresh (its own count equals
    PETSc's), fewer than the iterations, and more than one (the set changes as the
    damage grows)."""
    PETSc.Log.begin()
    before = symbolic_factorisations()
    case = tiny_strip(tmp_path, {"active_set": "reduced_kept"})
    _, integrator, _ = fixed_steps(case, "as_kept_")
    stats = integrator.stats.as_dict()
    symbolic = symbolic_factorisations() - before
    assert symbolic == stats["reduced_kept_analyses"]
    assert 1 < symbolic < stats["newton_iterations"]


def numeric_factorisations() -> int:
    return PETSc.Log.Event("MatLUFactorNum").getPerfInfo()["count"]


@pytest.mark.mpi
def test_lagged_lu_takes_the_same_iterations_with_fewer_factorisations(tmp_path):
    """solver.linear_solver lagged_lu: GMRES on the current Jacobian preconditioned by a
    kept factorisation solves each Newton system to lagged_lu_rtol, so Newton takes the
    same iterations to the same state as with a fresh LU every iteration, and the
    factorisations it reports are PETSc's own count, far fewer than the iterations."""
    PETSc.Log.begin()
    runs = {}
    for linear in ("lu", "lagged_lu"):
        before = numeric_factorisations()
        case = tiny_strip(tmp_path, {"active_set": "fixed_pattern", "linear_solver": linear})
        _, integrator, history = fixed_steps(case, f"lag_{linear}_")
        stats = integrator.stats.as_dict()
        assert stats["lu_factorisations"] == numeric_factorisations() - before
        runs[linear] = (stats, history)
    (lu, phi_lu), (lagged, phi_lagged) = runs["lu"], runs["lagged_lu"]
    assert float((phi_lu[0] - phi_lu[-1]).max()) > 1e-3  # the damage moved
    for k, (a, b) in enumerate(zip(phi_lu, phi_lagged)):
        assert np.abs(a - b).max() < 1e-9, k
    assert lagged["newton_iterations"] == lu["newton_iterations"] > 6
    assert lu["lu_factorisations"] == lu["newton_iterations"]
    assert 1 <= lagged["lu_factorisations"] <= lu["newton_iterations"] / 3
    # GMRES iterated on the stale factorisations: more than one Krylov step per solve
    assert lagged["linear_iterations"] > lagged["newton_iterations"]


def test_lagged_lu_refactorises_when_gmres_slows_down(tmp_path):
    """lagged_lu_iterations 1: every solve that needed a second GMRES iteration is
    followed by a fresh factorisation, so there are more of them than at the default."""
    counts = {}
    for limit in (1, 8):
        case = tiny_strip(
            tmp_path,
            {
                "active_set": "fixed_pattern",
                "linear_solver": "lagged_lu",
                "lagged_lu_iterations": limit,
            },
        )
        _, integrator, _ = fixed_steps(case, f"lag_limit{limit}_")
        counts[limit] = integrator.stats.as_dict()["lu_factorisations"]
    assert counts[1] > counts[8] >= 1
