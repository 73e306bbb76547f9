"""Plane-strain uniaxial tension of the intact model (phi = 1): FE against closed_form.

A rectangle with rollers on the left (u_x = 0) and bottom (u_y = 0), the top given
u_y = (stretch - 1) H with u_x free, the right edge free. The exact solution is homogeneous,
F = diag(lx, ly), so the mixed (u, p) FE solution must reproduce it to solver precision.
The energy is foam.strain_energy with phi = 1 (the (1 - g) Wc and gradient terms vanish).
"""

import math

import basix.ufl
import numpy as np
import pytest
import ufl
from dolfinx import fem
from dolfinx import mesh as dmesh
from dolfinx.fem import petsc as fem_petsc
from mpi4py import MPI

import softfoam_app  # noqa: F401  (imports dolfinx_solver, where present, before dolfinx)
from softfoam_app.materials import closed_form, foam

MU, K = 0.2, 200.0
WIDTH, HEIGHT = 2.0, 3.0


class Uniaxial:
    def __init__(self, degrees, top_loaded=True):
        comm = MPI.COMM_WORLD
        msh = dmesh.create_rectangle(
            comm,
            [[0.0, 0.0], [WIDTH, HEIGHT]],
            [4, 5],
            dmesh.CellType.triangle,
            diagonal=dmesh.DiagonalType.crossed,
        )
        self.mesh = msh
        cell = msh.basix_cell()
        element = basix.ufl.mixed_element(
            [
                basix.ufl.element("Lagrange", cell, degrees[0], shape=(2,)),
                basix.ufl.element("Lagrange", cell, degrees[1]),
            ]
        )
        W = fem.functionspace(msh, element)
        self.W = W
        self.w = fem.Function(W)
        u, p = ufl.split(self.w)
        F2 = ufl.Identity(2) + ufl.grad(u)
        one = fem.Constant(msh, 1.0)
        self.mu, self.K = fem.Constant(msh, MU), fem.Constant(msh, K)
        density = foam.strain_energy(F2, p, one, self.mu, self.K)
        dx = ufl.dx(msh)
        residual = ufl.derivative(density * dx, self.w, ufl.TestFunction(W))
        self.residual = residual
        self.energy_form = fem.form(density * dx)
        self.p_form = fem.form(p * dx)
        self.P_form = fem.form((self.mu * F2 - p * ufl.det(F2) * ufl.inv(F2).T)[1, 1] * dx)

        fdim = msh.topology.dim - 1
        ux, uy = W.sub(0).sub(0), W.sub(0).sub(1)
        left = dmesh.locate_entities_boundary(msh, fdim, lambda x: np.isclose(x[0], 0.0))
        bottom = dmesh.locate_entities_boundary(msh, fdim, lambda x: np.isclose(x[1], 0.0))
        top = dmesh.locate_entities_boundary(msh, fdim, lambda x: np.isclose(x[1], HEIGHT))
        zero = fem.Constant(msh, 0.0)
        self.top_uy = fem.Constant(msh, 0.0)
        bcs = [
            fem.dirichletbc(zero, fem.locate_dofs_topological(ux, fdim, left), ux),
            fem.dirichletbc(zero, fem.locate_dofs_topological(uy, fdim, bottom), uy),
        ]
        if top_loaded:
            bcs.append(fem.dirichletbc(self.top_uy, fem.locate_dofs_topological(uy, fdim, top), uy))
        self.problem = fem_petsc.NonlinearProblem(
            residual,
            self.w,
            bcs=bcs,
            petsc_options_prefix=f"uniaxial{id(self)}_",
            petsc_options={
                "snes_type": "newtonls",
                "snes_linesearch_type": "bt",
                "snes_rtol": 1e-14,
                "snes_atol": 1e-13,
                "snes_stol": 0,
                "snes_max_it": 30,
                "ksp_type": "preonly",
                "pc_type": "lu",
                "pc_factor_mat_solver_type": "mumps",
            },
        )

        # Reaction at the top: the residual in the direction v = (0, y/H) (zero on the
        # bottom, e_y on the top) is the total vertical force on the top edge.
        self.lift = fem.Function(W)
        self.lift.sub(0).interpolate(lambda x: np.vstack([0 * x[0], x[1] / HEIGHT]))
        self.reaction_form = fem.form(ufl.action(residual, self.lift))

        V_u, self.u_map = W.sub(0).collapse()
        self.u_map = np.asarray(self.u_map)
        self.u_coords = V_u.tabulate_dof_coordinates()

    def total(self, form):
        return self.mesh.comm.allreduce(fem.assemble_scalar(form), op=MPI.SUM)

    def solve_to(self, top_uy):
        self.top_uy.value = top_uy
        self.problem.solve()
        snes = self.problem.solver
        assert snes.getConvergedReason() > 0, snes.getConvergedReason()

    def displacement(self):
        """(coords, u) at the vector dofs of u (local, owned and ghost)."""
        u = self.w.x.array[self.u_map].reshape(-1, 2)
        return self.u_coords, u


@pytest.fixture(scope="module", params=[(1, 1), (2, 1)], ids=["P1P1", "P2P1"])
def solved(request):
    """Solve once per element pair, stepping the stretch up, recording each target."""
    prob = Uniaxial(request.param)
    targets = (1.0, 1.5, 2.5)
    results = {}
    for s in np.linspace(1.0, 2.5, 13):
        prob.solve_to((s - 1.0) * HEIGHT)
        match = [t for t in targets if math.isclose(s, t, rel_tol=1e-12)]
        if match:
            area = WIDTH * HEIGHT
            coords, u = prob.displacement()
            results[match[0]] = {
                "coords": coords,
                "u": u,
                "p_mean": prob.total(prob.p_form) / area,
                "P_yy_mean": prob.total(prob.P_form) / area,
                "reaction": prob.total(prob.reaction_form),
                "energy": prob.total(prob.energy_form) / area,
            }
    assert set(results) == set(targets)
    return results


@pytest.mark.parametrize("stretch", [1.0, 1.5, 2.5])
def test_uniaxial_against_closed_form(solved, stretch):
    r = solved[stretch]
    exact = closed_form.uniaxial_state(stretch, MU, K)
    lx, ly = exact["lateral_stretch"], stretch
    coords, u = r["coords"], r["u"]
    # Homogeneous: u = ((lx - 1) x, (ly - 1) y) at every node.
    np.testing.assert_allclose(u[:, 0], (lx - 1) * coords[:, 0], atol=1e-9)
    np.testing.assert_allclose(u[:, 1], (ly - 1) * coords[:, 1], atol=1e-9)
    right = np.isclose(coords[:, 0], WIDTH)
    lateral = 1 + u[right, 0] / WIDTH
    np.testing.assert_allclose(lateral, lx, rtol=1e-6)
    assert r["p_mean"] == pytest.approx(exact["pressure"], rel=1e-6)
    assert r["P_yy_mean"] == pytest.approx(exact["nominal_stress"], rel=1e-6)
    assert r["reaction"] / WIDTH == pytest.approx(exact["nominal_stress"], rel=1e-6)
    assert r["energy"] == pytest.approx(exact["energy_density"], rel=1e-6)
    assert lx * ly == pytest.approx(exact["jacobian"], rel=1e-12)


def test_closed_form_is_consistent():
    """uniaxial_state is stationary in lx (s_xx = 0) and s_yy = dW/dly (numpy, independent)."""

    def W(lx, ly):
        return MU / 2 * (lx**2 + ly**2 - 2) + K / 2 * (lx * ly - 1) ** 2

    for s in (1.0, 1.5, 2.5):
        st = closed_form.uniaxial_state(s, MU, K)
        lx, h = st["lateral_stretch"], 1e-6
        assert abs(W(lx + h, s) - W(lx - h, s)) / (2 * h) < 1e-6
        assert (W(lx, s + h) - W(lx, s - h)) / (2 * h) == pytest.approx(
            st["nominal_stress"], rel=1e-7
        )
        assert st["energy_density"] == pytest.approx(W(lx, s), rel=1e-14)
        assert st["pressure"] == pytest.approx(-K * (lx * s - 1), rel=1e-14)
    # Energy at stretch 1 is not zero (the source's prestressed reference).
    assert closed_form.uniaxial_state(1.0, MU, K)["energy_density"] < 0


def test_reference_jacobian():
    """Stress-free plane-strain state: in-plane P = mu F - p J F^-T = 0 forces F = l Q and
    p = mu; p = -K (J - 1) then gives J = l^2 = 1 - mu/K."""
    for mu, k in ((MU, K), (1.0, 7.0), (0.3, 2.0)):
        assert closed_form.reference_jacobian(mu, k) == pytest.approx(1 - mu / k, rel=1e-14)
    # The uniaxial branch passes through it with zero stress and lx = ly.
    l_ref = math.sqrt(1 - MU / K)
    st = closed_form.uniaxial_state(l_ref, MU, K)
    assert st["lateral_stretch"] == pytest.approx(l_ref, rel=1e-14)
    assert abs(st["nominal_stress"]) < 1e-12  # K (J - 1) cancels to ~1e-14


def test_reference_jacobian_fe():
    """FE with only rollers (no top load): the solid relaxes to J = 1 - mu/K, uniformly."""
    prob = Uniaxial((2, 1), top_loaded=False)
    prob.solve_to(0.0)
    coords, u = prob.displacement()
    l_ref = math.sqrt(closed_form.reference_jacobian(MU, K))
    np.testing.assert_allclose(u, (l_ref - 1) * coords[:, :2], atol=1e-10)
    assert prob.total(prob.p_form) / (WIDTH * HEIGHT) == pytest.approx(MU, rel=1e-8)
