"""The chapter-2 model in a frame moving at speed v with the crack tip.

In the tip's frame a material point moves at -v e_x, so the material rate of any field is
d/dt = d/dt|_frame - v d/dx, and a steady state has d/dt = -v d/dx. The model's two rate
terms become streamwise derivatives:

  phase kinetics   (1/m) dphi/dt psi          ->  -(v/m) dphi/dx psi
  viscous stress   (eta/2) Grad(du/dt):Grad w ->  -(eta v/2) Grad(du/dx):Grad w

The elastic and crack parts are the time-stepping model's (FoamModel.energy_density, the
same ufl.derivative of one energy). With P1 displacements du/dx is constant in each cell,
so Grad(du/dx) lives on the facets: viscous_pairing keeps that part (without it the
steady model loses the viscous dissipation that time stepping has, 1 % of G at
h = 0.125 r; docs/steady_state.md).

Irreversibility (phi never grows in time) reads dphi/dx >= 0 in this frame (material
streams from intact x = L to broken x = 0). By default it is not imposed but measured
(healing_fraction, negative_phi_slope); steady.irreversibility puts each node's
<dPi/dphi>_+ into the phase rows (newton.BorderedNewton.residual_norm), and
steady.broken_line_behind holds the broken crack line at phi = 0.

A pseudo-time term (1/m)(phi - phi_prev)/dtau psi (vertex rule, as the time-stepping
kinetics) makes the same equations a moving-frame transient; 1/dtau = 0 is the steady
problem.

Boundary conditions: u_y = 0 on the whole crack line (the half model's symmetry line, pre-
crack included: in the wake it is the grown crack's line), u_x = 0 on x = L, u_y of the
top edge = (stretch - 1) x span, phi = 1 on x = L (the inflow); x = 0 (the outflow) free.
"""

from __future__ import annotations

import numpy as np
import ufl
from dolfinx import fem, la
from mpi4py import MPI
from ufl.domain import extract_unique_domain

from softfoam_app.materials import foam
from softfoam_app.materials.foam import degradation
from softfoam_app.models.foam import FoamModel
from softfoam_app.models.kernels import JIT_OPTIONS

# The smoothing of <dW/dphi>_+ in SUPG's strong residual (an energy density, Wc).
SUPG_SMOOTHING = 1e-4


def facet_gradient_jump(f):
    """The facet part of the distributional gradient of a field f that jumps across
    facets (du/dx of P1 u): Grad f = (cellwise gradient) - jump(f) n delta_F with
    jump(f) n = f+ (x) n+ + f- (x) n-, n+/- each cell's outward normal."""
    n = ufl.FacetNormal(extract_unique_domain(f))
    return ufl.outer(f("+"), n("+")) + ufl.outer(f("-"), n("-"))


def viscous_pairing(u, w, dx):
    """<Grad(du/dx), Grad w> with Grad(du/dx) taken in the distributional sense: its
    cellwise part (zero for P1 u) and its facet part paired with the average of Grad w.
    On a 1D uniform mesh this is time stepping's P1 viscous term with the nodal rates
    -v du/dx averaged from the two cells; without the facet part P1 loses the viscous
    dissipation altogether (docs/steady_state.md)."""
    f = u.dx(0)
    cells = ufl.inner(ufl.grad(f), ufl.grad(w)) * dx
    return cells - ufl.inner(facet_gradient_jump(f), ufl.avg(ufl.grad(w))) * ufl.dS


class SteadyModel:
    def __init__(self, domain, case):
        self.case = case
        self.base = FoamModel(domain, case)
        base = self.base
        self.mesh, self.W, self.w = base.mesh, base.W, base.w
        msh, mat, geo = self.mesh, case.material, case.geometry
        self.fields = base.fields
        self.span = geo.height / 2 if geo.half_model else geo.height
        self.v = fem.Constant(msh, 1.0)
        self.inv_dtau = fem.Constant(msh, 0.0)
        self.w_prev = fem.Function(self.W, name="pseudo_time_previous")

        parts = ufl.split(self.w)
        prev = ufl.split(self.w_prev)
        tests = ufl.TestFunctions(self.W)
        ui, fi = self.fields["u"], self.fields["phi"]
        u, phi, vt, psi = parts[ui], parts[fi], tests[ui], tests[fi]
        self.phi_expr = phi
        m = fem.Constant(msh, mat.mobility)
        eta = fem.Constant(msh, mat.viscosity)
        kappa = fem.Constant(msh, mat.kappa)
        degree = case.solver.quadrature_degree
        dx = ufl.dx(msh, metadata={"quadrature_degree": degree} if degree else None)
        dx_vertex = ufl.dx(msh, metadata={"quadrature_rule": "vertex", "quadrature_degree": 1})

        energy = base.energy_density * dx
        static = ufl.derivative(energy, self.w, ufl.TestFunction(self.W))
        # The terms linear in v, per unit v (their sum is d residual / d v for Galerkin).
        streamwise = -(1 / m) * phi.dx(0) * psi * dx - eta / 2 * viscous_pairing(u, vt, dx)
        eps = fem.Constant(msh, case.steady.broken_stiffness)
        static = static + (
            eps * base.mu * (1 - degradation(phi)) * ufl.inner(ufl.grad(u), ufl.grad(vt)) * dx
        )
        # The rate part: (1/m) dphi/dt psi with dphi/dt = dphi/dtau - v dphi/dx.
        rate = self.v * streamwise + self.inv_dtau / m * (phi - prev[fi]) * psi * dx_vertex
        if case.steady.streamwise == "supg":
            rate += self._supg(phi, psi, m, kappa, dx)
        # Irreversibility: the phase rows are  rate + <static>_+  (nodal), as the time
        # stepping's phi <= phi_n makes them; see newton.BorderedNewton.
        self.irreversible = case.steady.irreversibility
        trial = ufl.TrialFunction(self.W)
        self.static = fem.form(static, jit_options=JIT_OPTIONS)
        self.rate = fem.form(rate, jit_options=JIT_OPTIONS)
        self.static_jacobian = fem.form(
            ufl.derivative(static, self.w, trial), jit_options=JIT_OPTIONS
        )
        self.rate_jacobian = fem.form(ufl.derivative(rate, self.w, trial), jit_options=JIT_OPTIONS)
        self.jacobian = fem.form(
            ufl.derivative(static + rate, self.w, trial), jit_options=JIT_OPTIONS
        )
        self.streamwise_form = fem.form(streamwise, jit_options=JIT_OPTIONS)

        self._tip_dof()
        self._boundary_conditions()
        self._measurement_forms(phi, m, eta, u, dx)

    # ------------------------------------------------------------------ discretisation
    def _supg(self, phi, psi, m, kappa, dx):
        """Streamline-upwind Petrov-Galerkin for the phase equation: the strong residual
        (1/m) c.Grad phi + dW/dphi (Lap phi = 0 in a P1 cell) tested with tau c.Grad psi,
        c = -v e_x the material velocity, tau = h/(2|c|) (coth Pe - 1/Pe) with the cell
        Peclet number Pe = |c| h / (2 m kappa)."""
        h = ufl.CellDiameter(self.mesh)
        speed = abs(self.v) + 1e-30
        pe = speed * h / (2 * m * kappa)
        tau = h / (2 * speed) * (1 / ufl.tanh(pe) - 1 / pe)
        # dW/dphi at a point (the gradient term's part, -kappa Lap phi, is 0 in a P1 cell)
        base, mat = self.base, self.case.material
        parts = ufl.split(self.w)
        u = parts[self.fields["u"]]
        phi_v = ufl.variable(phi)
        F2 = ufl.Identity(2) + ufl.grad(u)
        K = fem.Constant(self.mesh, mat.bulk_modulus)
        if self.fields["p"] is None:
            strain = foam.compressible_strain_energy(F2, phi_v, base.mu, K)
        else:
            strain = foam.strain_energy(F2, parts[self.fields["p"]], phi_v, base.mu, K)
        local = ufl.diff(
            strain + (1 - foam.degradation(phi_v)) * mat.fracture_energy_density, phi_v
        )
        if self.case.steady.irreversibility:
            e = SUPG_SMOOTHING
            local = (local + ufl.sqrt(local**2 + e**2)) / 2
        strong = -(self.v / m) * phi.dx(0) + local
        return tau * (-self.v * psi.dx(0)) * strong * dx

    def _boundary_conditions(self) -> None:
        msh, tags, markers = self.mesh, self.base.domain.facet_tags, self.base.domain.markers
        fdim = msh.topology.dim - 1
        V_u = self.W.sub(self.fields["u"])
        ux, uy = V_u.sub(0), V_u.sub(1)
        V_phi = self.W.sub(self.fields["phi"])
        self.top = fem.Constant(msh, 0.0)
        zero = fem.Constant(msh, 0.0)
        one = fem.Constant(msh, 1.0)
        self.unit_top = fem.Constant(msh, self.span)
        line = (
            np.concatenate([tags.find(markers["symmetry"]), tags.find(markers["precrack"])])
            if self.case.geometry.half_model
            else tags.find(markers["bottom"])
        )
        right, top = tags.find(markers["right"]), tags.find(markers["top"])
        spec = [(zero, uy, line), (zero, ux, right), (self.top, uy, top), (one, V_phi, right)]
        unit = [zero, zero, self.unit_top, zero]
        gap = self.case.steady.broken_line_behind
        if gap is not None:
            end = self.tip_x - gap
            behind = fem.locate_dofs_geometrical(
                (V_phi, V_phi.collapse()[0]),
                lambda x: np.isclose(x[1], 0.0, atol=1e-8) & (x[0] <= end + 1e-8),
            )
            spec.append((zero, V_phi, None))
            unit.append(zero)
        self.bcs, self.unit_bcs = [], []
        for (value, space, facets), dvalue in zip(spec, unit):
            if facets is None:
                self.bcs.append(fem.dirichletbc(value, behind[0], space))
                self.unit_bcs.append(fem.dirichletbc(dvalue, behind[0], space))
                continue
            dofs = fem.locate_dofs_topological(space, fdim, facets)
            self.bcs.append(fem.dirichletbc(value, dofs, space))
            self.unit_bcs.append(fem.dirichletbc(dvalue, dofs, space))

    def _tip_dof(self) -> None:
        """The crack-line phi dof nearest tip_position: (owning rank, local index, x)."""
        comm = self.mesh.comm
        geo = self.case.geometry
        target = self.case.steady.tip_position or geo.length / 2
        x, dofs = self.base.line_x, self.base.line_dofs
        local = (float(np.min(np.abs(x - target))), comm.rank) if x.size else (np.inf, comm.rank)
        best = comm.allreduce(local, op=MPI.MIN)
        self.tip_rank = best[1]
        self.tip_local = None
        if comm.rank == self.tip_rank:
            i = int(np.argmin(np.abs(x - target)))
            self.tip_local, tip_x = int(dofs[i]), float(x[i])
        else:
            tip_x = None
        self.tip_x = comm.bcast(tip_x, root=self.tip_rank)

    def tip_value(self, array) -> float:
        """array[tip dof] on every rank (array: a local array of the mixed space)."""
        value = float(array[self.tip_local]) if self.mesh.comm.rank == self.tip_rank else 0.0
        return self.mesh.comm.allreduce(value, op=MPI.SUM)

    def set_stretch(self, stretch: float) -> None:
        self.top.value = (stretch - 1.0) * self.span

    def apply_bcs(self) -> None:
        for bc in self.bcs:
            bc.set(self.w.x.array)
        self.w.x.scatter_forward()

    # ------------------------------------------------------------------ measurements
    def _measurement_forms(self, phi, m, eta, u, dx) -> None:
        geo, steady = self.case.geometry, self.case.steady
        x = ufl.SpatialCoordinate(self.mesh)[0]

        def window(lo, hi):
            # A smooth (C1) weight of unit integral in x: a column average that does not
            # depend on where cell edges cut the window.
            a, b = lo * geo.length, hi * geo.length
            bump = (1 - ufl.cos(2 * np.pi * (x - a) / (b - a))) / (b - a)
            return ufl.conditional(ufl.And(ufl.gt(x, a), ufl.lt(x, b)), bump, 0.0)

        base = self.base
        V1 = fem.functionspace(self.mesh, ("Lagrange", 1, (2,)))
        self.rate_nodal = fem.Function(V1)
        zeta = ufl.TestFunction(V1)
        self._rate_load = fem.form(ufl.inner(u.dx(0), zeta) * dx, jit_options=JIT_OPTIONS)
        lumped = fem.assemble_vector(
            fem.form(ufl.inner(ufl.as_vector((1.0, 1.0)), zeta) * dx, jit_options=JIT_OPTIONS)
        )
        lumped.scatter_reverse(la.InsertMode.add)
        lumped.scatter_forward()
        self._lumped_mass = lumped.array.copy()
        total = base.strain_density + base.crack_density
        forms = {
            "wake_crack": base.crack_density * window(*steady.wake_window) * dx,
            "wake_strain": base.strain_density * window(*steady.wake_window) * dx,
            "ahead_total": total * window(*steady.ahead_window) * dx,
            # dissipation rates per unit v^2: kinetics (1/m) (dphi/dx)^2, viscous
            "kinetic_dissipation": (1 / m) * phi.dx(0) ** 2 * dx,
            # <Grad(du/dx), Grad P(du/dx)>, P the lumped projection onto P1 (the nodal rates)
            "viscous_dissipation": eta / 2 * viscous_pairing(u, self.rate_nodal, dx),
            # irreversibility: where phi grows downstream (healing in time)
            "healing": ufl.conditional(ufl.lt(phi.dx(0), 0.0), -phi.dx(0), 0.0) * dx,
            "damage_slope": ufl.conditional(ufl.gt(phi.dx(0), 0.0), phi.dx(0), 0.0) * dx,
        }
        self.forms = {k: fem.form(f, jit_options=JIT_OPTIONS) for k, f in forms.items()}
        # the crack line's nodes in the wake window: how far the wake's mid-line is broken
        lo, hi = (f * geo.length for f in steady.wake_window)
        in_wake = (base.line_x > lo) & (base.line_x < hi)
        self._wake_line_dofs = base.line_dofs[in_wake]
        V0 = fem.functionspace(self.mesh, ("DG", 0))
        self.slope = fem.Function(V0)
        self.slope_expr = fem.Expression(phi.dx(0), V0.element.interpolation_points)

    def measure(self) -> dict:
        comm = self.mesh.comm
        load = fem.assemble_vector(self._rate_load)
        load.scatter_reverse(la.InsertMode.add)
        load.scatter_forward()
        self.rate_nodal.x.array[:] = load.array / self._lumped_mass
        vals = {
            k: comm.allreduce(fem.assemble_scalar(f), op=MPI.SUM) for k, f in self.forms.items()
        }
        sides = 1 if not self.case.geometry.half_model else 2
        v = float(self.v.value)
        self.slope.interpolate(self.slope_expr)
        n_owned = self.slope.function_space.dofmap.index_map.size_local
        local_min = float(self.slope.x.array[:n_owned].min()) if n_owned else np.inf
        phi = self.w.x.array[self.base.phi_owned]
        line = self.w.x.array[self._wake_line_dofs]
        line_sum = comm.allreduce(float(line.sum()), op=MPI.SUM)
        line_count = comm.allreduce(line.size, op=MPI.SUM)
        wake = sides * (vals["wake_crack"] + vals["wake_strain"])
        dissipation = sides * v * (vals["kinetic_dissipation"] + vals["viscous_dissipation"])
        return {
            "wake_crack_energy": sides * vals["wake_crack"],
            "wake_strain_energy": sides * vals["wake_strain"],
            "ahead_column_energy": sides * vals["ahead_total"],
            "kinetic_dissipation_per_v": sides * v * vals["kinetic_dissipation"],
            "viscous_dissipation_per_v": sides * v * vals["viscous_dissipation"],
            # energy balance per unit crack advance: what the wake keeps plus what was
            # dissipated on the way
            "G_balance": wake + dissipation,
            "negative_phi_slope": comm.allreduce(local_min, op=MPI.MIN),
            "healing_fraction": vals["healing"] / max(vals["damage_slope"], 1e-300),
            # phi on the crack line, averaged over the wake window's nodes (0: fully
            # broken; docs/steady_state.md, what the steady states converge to)
            "wake_line_phi": line_sum / line_count if line_count else float("nan"),
            "phi_min": comm.allreduce(float(phi.min()) if phi.size else np.inf, op=MPI.MIN),
            "phi_max": comm.allreduce(float(phi.max()) if phi.size else -np.inf, op=MPI.MAX),
            "cell_peclet": v
            * self.case.mesh.size_band
            / (2 * self.case.material.mobility * self.case.material.kappa),
        }
