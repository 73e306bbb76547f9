"""The chapter-2 model on a mesh: mixed space (u, p, phi), energy, residual, Jacobian, BCs.

The residual is ufl.derivative of the one total energy Pi = int W dX, plus the two
non-variational terms written once here:
  viscous stress   (eta/2) Grad(du/dt) : Grad(v)                     (Eq. 2.9)
  phase kinetics   (phi - phi_n) / (m dt) psi  (vertex quadrature)    (Eq. 2.8)
Together with the bound phi <= phi_n (set on the SNES by the integrator) the second makes
each nodal phi follow dphi/dt = -m <dPi/dphi>_+ implicitly: it never increases.
"""

from __future__ import annotations

import basix.ufl
import numpy as np
import ufl
from dolfinx import fem
from mpi4py import MPI

from .config import Case
from .geometry import Domain
from .materials import foam
from .materials.scatter import scatter_factor

DEGREES = {"P1P1": (1, 1), "P2P1": (2, 1)}


class FoamModel:
    def __init__(self, domain: Domain, case: Case):
        self.case = case
        self.domain = domain
        msh = domain.mesh
        self.mesh = msh
        mat = case.material
        cell = msh.basix_cell()
        deg_u, deg_p = DEGREES[case.solver.elements]
        element = basix.ufl.mixed_element([
            basix.ufl.element("Lagrange", cell, deg_u, shape=(2,)),
            basix.ufl.element("Lagrange", cell, deg_p),
            basix.ufl.element("Lagrange", cell, 1),
        ])
        self.W = fem.functionspace(msh, element)
        self.w = fem.Function(self.W, name="state")
        self.w_old = fem.Function(self.W, name="state_old")
        self.dt = fem.Constant(msh, 1.0)
        self.top_displacement = fem.Constant(msh, 0.0)

        # Material fields: 1 % scatter of mu and of the intrinsic fracture energy
        # sqrt(kappa Wc) (kappa and Wc scaled together, so r stays fixed).
        V1 = fem.functionspace(msh, ("Lagrange", 1))
        sc = mat.scatter
        self.mu = fem.Function(V1, name="mu")
        mu_factor = scatter_factor(sc.seed, sc.correlation_length, sc.modes, sc.relative_std, 0)
        self.mu.interpolate(lambda x: mat.shear_modulus * mu_factor(x))
        self.toughness = fem.Function(V1, name="toughness_factor")
        self.toughness.interpolate(
            scatter_factor(sc.seed, sc.correlation_length, sc.modes, sc.relative_std, 1))
        Wc = mat.fracture_energy_density * self.toughness
        kappa = mat.kappa * self.toughness
        K = fem.Constant(msh, mat.bulk_modulus)

        u, p, phi = ufl.split(self.w)
        u_old, _, phi_old = ufl.split(self.w_old)
        v, _, psi = ufl.TestFunctions(self.W)
        F2 = ufl.Identity(2) + ufl.grad(u)
        self.energy_density = foam.free_energy(F2, p, phi, self.mu, K, Wc, kappa)
        self.strain_density = foam.strain_energy(F2, p, phi, self.mu, K)
        self.crack_density = foam.crack_energy(phi, Wc, kappa)

        dx = ufl.dx(msh)
        dx_vertex = ufl.dx(msh, metadata={"quadrature_rule": "vertex", "quadrature_degree": 1})
        eta = fem.Constant(msh, mat.viscosity)
        mobility = fem.Constant(msh, mat.mobility)
        test = ufl.TestFunction(self.W)
        residual = ufl.derivative(self.energy_density * dx, self.w, test)
        residual += eta / 2 * ufl.inner(ufl.grad(u - u_old) / self.dt, ufl.grad(v)) * dx
        residual += (phi - phi_old) / (mobility * self.dt) * psi * dx_vertex
        self.residual = residual
        self.jacobian = ufl.derivative(residual, self.w, ufl.TrialFunction(self.W))

        self.strain_energy_form = fem.form(self.strain_density * dx)
        self.crack_energy_form = fem.form(self.crack_density * dx)

        self._index_fields()
        self.bcs = self._boundary_conditions()

    # ------------------------------------------------------------------ dof bookkeeping
    def _index_fields(self) -> None:
        V_phi, phi_map = self.W.sub(2).collapse()
        self.phi_dofs = np.asarray(phi_map, dtype=np.int32).reshape(-1)
        n_owned = self.W.dofmap.index_map.size_local * self.W.dofmap.index_map_bs
        self.phi_owned = self.phi_dofs[self.phi_dofs < n_owned]
        coords = V_phi.tabulate_dof_coordinates()
        owned_mask = self.phi_dofs < n_owned
        on_line = np.isclose(coords[:, 1], 0.0, atol=1e-8) & owned_mask
        order = np.argsort(coords[on_line, 0])
        self.line_dofs = self.phi_dofs[on_line][order]
        self.line_x = coords[on_line, 0][order]

    def _boundary_conditions(self) -> list[fem.DirichletBC]:
        msh, tags, markers = self.mesh, self.domain.facet_tags, self.domain.markers
        fdim = msh.topology.dim - 1
        ux, uy = self.W.sub(0).sub(0), self.W.sub(0).sub(1)

        def facets(name):
            return tags.find(markers[name])

        bottom = "symmetry" if self.case.geometry.half_model else "bottom"
        zero = fem.Constant(msh, 0.0)
        return [
            fem.dirichletbc(zero, fem.locate_dofs_topological(uy, fdim, facets(bottom)), uy),
            fem.dirichletbc(zero, fem.locate_dofs_topological(ux, fdim, facets("right")), ux),
            fem.dirichletbc(self.top_displacement,
                            fem.locate_dofs_topological(uy, fdim, facets("top")), uy),
        ]

    # ------------------------------------------------------------------ state
    def initial_state(self) -> None:
        """Undeformed, phi = initial_phase, phi = 0 on the pre-crack (a pre-broken line)."""
        self.w.x.array[:] = 0.0
        self.w.x.array[self.phi_dofs] = self.case.material.initial_phase
        msh = self.mesh
        fdim = msh.topology.dim - 1
        pre = self.domain.facet_tags.find(self.domain.markers["precrack"])
        V_phi = self.W.sub(2)
        broken = fem.locate_dofs_topological(V_phi, fdim, pre)
        self.w.x.array[broken] = 0.0
        self.w.x.scatter_forward()
        self.w_old.x.array[:] = self.w.x.array
        self.top_displacement.value = 0.0

    def set_time(self, t: float, stretch: float) -> None:
        """Top edge: ramp linearly to the hold stretch over ramp_time, then hold."""
        load = self.case.loading
        height = self.case.geometry.height
        span = height / 2 if self.case.geometry.half_model else height
        ramp = min(t / load.ramp_time, 1.0)
        self.top_displacement.value = (stretch - 1.0) * span * ramp

    # ------------------------------------------------------------------ measurements
    def assemble_scalar(self, form) -> float:
        return self.mesh.comm.allreduce(fem.assemble_scalar(form), op=MPI.SUM)

    def crack_line(self) -> tuple[np.ndarray, np.ndarray]:
        """(x, phi) at the nodes of the crack line y = 0, gathered and sorted on every rank."""
        comm = self.mesh.comm
        x = np.concatenate(comm.allgather(self.line_x))
        phi = np.concatenate(comm.allgather(self.w.x.array[self.line_dofs]))
        order = np.argsort(x, kind="stable")
        return x[order], phi[order]

    def max_damage_increment(self) -> float:
        drop = self.w_old.x.array[self.phi_owned] - self.w.x.array[self.phi_owned]
        local = float(drop.max()) if drop.size else 0.0
        return self.mesh.comm.allreduce(local, op=MPI.MAX)

    def num_dofs(self) -> int:
        im = self.W.dofmap.index_map
        return im.size_global * self.W.dofmap.index_map_bs

    def num_cells(self) -> int:
        return self.mesh.topology.index_map(self.mesh.topology.dim).size_global

