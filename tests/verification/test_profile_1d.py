"""The 1D phase-field profile: P1 energy against the mesh-dependence numbers of the theory.

Minimise  E = int_0^Lx ((1 - g(phi)) Wc + kappa/2 phi'^2) dx,  phi(0) = 0, phi free at Lx,
with Wc = kappa = 1 (so r = 1), Lx = 15 r. Twice the half-profile energy is the bulk
fracture energy 2.0268 r Wc in the continuum limit; docs/theory/foam.md lists 1.0739 (h = 1 r),
1.0165 (0.5 r), 1.0044 (0.25 r), 1.0011 (0.125 r) times that value for uniform P1 meshes.

Which discretisation gives those numbers (checked when this test was written):
- The quadrature of (1 - g(phi)) must be exact. For P1 phi the integrand is a degree-4
  polynomial, and UFL's estimated default degree is 4, so dolfinx's default quadrature *is*
  exact here (identical to degree 8 to rounding). Degree 2 or 3 gives 1.0607 at h = 1 and a
  lumped (vertex) rule 0.948: neither reproduces the numbers.
- The bounds 0 <= phi <= 1 matter at h = 1: the unbounded discrete minimiser overshoots to
  phi = 1.0055 at the first node past the transition and gives 1.0737; with the bounds
  (vinewtonrsls, as the app's integrator uses) it gives 1.07386, i.e. the quoted 1.0739.
  At h <= 0.5 both agree to 1e-8 (1.016547, 1.004412, 1.001110).
So the tested discretisation is: P1, default (= exact) quadrature, 0 <= phi <= 1 enforced.
"""

import math

import numpy as np
import pytest
import ufl
from dolfinx import fem
from dolfinx import mesh as dmesh
from dolfinx.fem import petsc as fem_petsc
from mpi4py import MPI

import softfoam_app  # noqa: F401  (imports dolfinx_solver, where present, before dolfinx)
from softfoam_app.materials import closed_form, foam

LX = 15.0
GAMMA_BULK = 2.0268
QUOTED = {1.0: 1.0739, 0.5: 1.0165, 0.25: 1.0044}


def profile_energy(h, quadrature=None, bounded=True):
    """Twice the minimised half-profile energy on a uniform P1 mesh of size h."""
    n = int(round(LX / h))
    msh = dmesh.create_interval(MPI.COMM_WORLD, n, [0.0, LX])
    V = fem.functionspace(msh, ("Lagrange", 1))
    phi = fem.Function(V)
    phi.interpolate(lambda x: 1.0 - np.exp(-x[0]))
    dx_bulk = ufl.dx(msh, metadata=quadrature) if quadrature else ufl.dx(msh)
    Wc = kappa = 1.0
    energy = (1 - foam.degradation(phi)) * Wc * dx_bulk + kappa / 2 * ufl.inner(
        ufl.grad(phi), ufl.grad(phi)
    ) * ufl.dx(msh)
    residual = ufl.derivative(energy, phi)
    left = dmesh.locate_entities_boundary(msh, 0, lambda x: np.isclose(x[0], 0.0))
    bc = fem.dirichletbc(0.0, fem.locate_dofs_topological(V, 0, left), V)
    options = {
        "snes_type": "vinewtonrsls" if bounded else "newtonls",
        "snes_linesearch_type": "basic" if bounded else "bt",
        "snes_rtol": 1e-14,
        "snes_atol": 1e-12,
        "snes_stol": 0,
        "snes_max_it": 60,
        "ksp_type": "preonly",
        "pc_type": "lu",
    }
    prefix = f"profile_{n}_{int(bounded)}_{abs(hash(str(quadrature)))}_"
    problem = fem_petsc.NonlinearProblem(
        residual, phi, bcs=[bc], petsc_options_prefix=prefix, petsc_options=options
    )
    if bounded:
        lower, upper = problem.x.duplicate(), problem.x.duplicate()
        lower.set(0.0)
        upper.set(1.0)
        problem.solver.setVariableBounds(lower, upper)
    problem.solve()
    assert problem.solver.getConvergedReason() > 0
    half = msh.comm.allreduce(fem.assemble_scalar(fem.form(energy)), op=MPI.SUM)
    return 2 * half, phi.x.array.copy()


@pytest.fixture(scope="module")
def bounded_exact():
    return {h: profile_energy(h) for h in QUOTED}


def test_bulk_value():
    assert closed_form.bulk_fracture_energy(1.0, 1.0) == pytest.approx(GAMMA_BULK, abs=5e-5)
    # It scales as sqrt(kappa Wc).
    assert closed_form.bulk_fracture_energy(4.0, 9.0) == pytest.approx(
        6 * closed_form.bulk_fracture_energy(1.0, 1.0), rel=1e-12
    )


@pytest.mark.parametrize("h", sorted(QUOTED, reverse=True))
def test_profile_energy_against_quoted(bounded_exact, h):
    energy, phi = bounded_exact[h]
    assert phi[0] == 0.0 and phi.min() >= 0.0 and phi.max() <= 1.0
    ratio = energy / GAMMA_BULK
    assert ratio == pytest.approx(QUOTED[h], rel=2e-3)
    # And the quoted 4 digits themselves (against the exact bulk value).
    assert round(energy / closed_form.bulk_fracture_energy(1.0, 1.0), 4) == QUOTED[h]


def test_profile_energy_converges_at_second_order(bounded_exact):
    exact = closed_form.bulk_fracture_energy(1.0, 1.0)
    hs = sorted(QUOTED, reverse=True)
    excess = [bounded_exact[h][0] / exact - 1 for h in hs]
    assert all(e > 0 for e in excess)  # P1 (conforming) can only overestimate
    orders = [math.log2(excess[i] / excess[i + 1]) for i in range(len(hs) - 1)]
    for order in orders:
        assert 1.8 < order < 2.3, orders


def test_default_quadrature_is_exact_and_low_degree_is_not():
    exact = closed_form.bulk_fracture_energy(1.0, 1.0)
    e_default, _ = profile_energy(1.0)
    e_high, _ = profile_energy(1.0, {"quadrature_degree": 8})
    assert e_default == pytest.approx(e_high, rel=1e-12)
    e_low, _ = profile_energy(1.0, {"quadrature_degree": 2})
    assert abs(e_low / exact - QUOTED[1.0]) > 0.01  # 1.0607: does not reproduce the number


def test_bounds_matter_only_at_coarse_h():
    exact = closed_form.bulk_fracture_energy(1.0, 1.0)
    e_free, phi_free = profile_energy(1.0, bounded=False)
    assert phi_free.max() > 1.001  # the unbounded minimiser overshoots phi = 1
    assert round(e_free / exact, 4) == 1.0737 != QUOTED[1.0]
    e_free_half, _ = profile_energy(0.5, bounded=False)
    assert round(e_free_half / exact, 4) == QUOTED[0.5]
