"""The chapter-2 model on a mesh: mixed space (u, p, phi), energy, residual, Jacobian, BCs.

The residual is ufl.derivative of the one total energy Pi = int W dX, plus the two
non-variational terms written once here:
  viscous stress   (eta/2) Grad(du/dt) : Grad(v)                     (Eq. 2.9)
  phase kinetics   (phi - phi_n) / (m dt) psi  (vertex quadrature)    (Eq. 2.8)
Together with the bound phi <= phi_n (set on the SNES by the integrator) the second makes
each nodal phi follow dphi/dt = -m <dPi/dphi>_+ implicitly: it never increases.

Discretisations (solver.elements): P1P1, P2P1 (Taylor-Hood) and MINI (P1 + cubic bubble
for u, P1 p) on the mixed space (u, p, phi); P1_compressible on (u, phi), the pressure
eliminated (p = -g K (det F - 1), W = g Ws0 + g^2 K/2 (det F - 1)^2). Which sub-space holds
which field is model.fields ({"u": 0, "p": 1 or None, "phi": 2 or 1}); model.pressure is p
as a UFL expression in either case. solver.pressure_stabilisation adds a Brezzi-Pitkaranta
term -alpha h^2/(2 mu) |Grad p|^2 to the energy that is differentiated (P1P1 only); it is
left out of the reported strain energy.
"""

from __future__ import annotations

from abc import ABC, abstractmethod

import basix.ufl
import numpy as np
import ufl
from dolfinx import fem
from mpi4py import MPI

from softfoam_app.geometry import lattice_layout
from softfoam_app.geometry.lattice_layout import CONTINUUM_TAG, SOLID_TAG
from softfoam_app.materials.scatter import scatter_factor
from softfoam_app.models.kernels import JIT_OPTIONS

DEGREES = {"P1P1": (1, 1), "P2P1": (2, 1), "MINI": (1, 1), "P1_compressible": (1, None)}
MIXED_FIELDS = {"u": 0, "p": 1, "phi": 2}
DISPLACEMENT_FIELDS = {"u": 0, "p": None, "phi": 1}


def displacement_element(cell, elements: str):
    """The vector element of u: Lagrange of the pair's degree, or P1 + cubic bubble (MINI)."""
    if elements == "MINI":
        enriched = basix.ufl.enriched_element(
            [basix.ufl.element("Lagrange", cell, 1), basix.ufl.element("Bubble", cell, 3)]
        )
        return basix.ufl.blocked_element(enriched, shape=(2,))
    return basix.ufl.element("Lagrange", cell, DEGREES[elements][0], shape=(2,))


# Gradients below this fraction of the rms Grad p count as "no gradient": a uniform far
# field's rounding noise must not read as an oscillation.
OSCILLATION_FLOOR = 1.0e-2


def far_field_window(geometry, tip: float | None = None) -> tuple[float, float] | None:
    """The x-range whose strain energy per unit length is the strip's far-field G: from
    one strip height ahead of the crack's tip (the pre-crack's, or tip; half the uncracked
    ligament where that is shorter) to the right end, which u_x = 0 makes a mirror line of
    the uniform state; whole cells of a periodic structure. None for a strip without
    those lengths."""
    try:
        L, a0, H = geometry.length, geometry.precrack_length, geometry.height
    except AttributeError:
        return None
    a0 = a0 if tip is None else min(max(a0, tip), L)
    x0 = a0 + min(H, (L - a0) / 2)
    cells = getattr(geometry, "cells_x", None)
    if cells:
        period = L / cells
        x0 = L - max(1, int(np.floor((L - x0) / period + 1e-9))) * period
    return float(x0), float(L)


class PressureOscillation:
    """Checkerboard indicator of a P1 pressure, a number in [0, 4]:

        I = sum_F h_F int_F |[[Grad p]]|^2 / ({|Grad p|^2} + e) ds  /  sum_F h_F |F|

    {.} the mean of the two sides, e = OSCILLATION_FLOOR x the mean of |Grad p|^2 over the
    domain. A pressure smooth on a length L gives I ~ (h/L)^2; one whose gradient flips
    from element to element gives up to 4. Each facet counts by its area share, not by
    its energy, so a few facets at a crack tip (a genuine singularity) weigh little.
    """

    def __init__(self, msh, p):
        h = ufl.CellDiameter(msh)
        h_facet = (h("+") + h("-")) / 2
        grad2 = ufl.inner(ufl.grad(p), ufl.grad(p))
        self.floor = fem.Constant(msh, 1.0)
        jump = ufl.jump(ufl.grad(p))
        local = ufl.inner(jump, jump) / ((grad2("+") + grad2("-")) / 2 + self.floor)
        self.comm = msh.comm
        self.jump = fem.form(h_facet * local * ufl.dS(msh), jit_options=JIT_OPTIONS)
        self.weight = fem.form(h_facet * ufl.dS(msh), jit_options=JIT_OPTIONS)
        self.grad2 = fem.form(grad2 * ufl.dx(msh), jit_options=JIT_OPTIONS)
        self.area = fem.form(fem.Constant(msh, 1.0) * ufl.dx(msh))

    def __call__(self) -> float:
        def total(form):
            return self.comm.allreduce(fem.assemble_scalar(form), op=MPI.SUM)

        mean = total(self.grad2) / total(self.area)
        if not mean > 0:
            return 0.0 if mean == 0 else float("nan")
        self.floor.value = OSCILLATION_FLOOR * mean
        return total(self.jump) / total(self.weight)


class StripModel(ABC):
    """What every phase-field model of the pre-cracked strip shares: the phase-field dof
    bookkeeping, the boundary conditions of the pure-shear test, the loading, and the
    measurements that do not depend on the material. A subclass sets case, domain, mesh,
    W, w, w_old, fields, oscillation and top_displacement, then calls _index_fields() and
    _boundary_conditions().

    What the runner asks of a model, besides its forms and state, is this small interface
    (so that no caller branches on the material's name): bulk_fracture_energy,
    analytic_is_bulk, loading_path, level_extras and add_summary_extras.
    """

    resolved = None
    """A reduced strip's indicator (DG0: 1 in the resolved lattice, 0 in the continuum);
    None on every other strip."""
    resolved_viscosity = 1.0
    """The continuum's viscosity as a fraction of the solid's (set with resolved)."""
    analytic_is_bulk = True
    """bulk_fracture_energy is this model's own Gamma_0 on a bulk strip: the runner reports
    the fitted Gamma_0's error against it."""
    loading_path = None
    """None: W_eff of the uncracked strip is its stored energy (closed form or mirror cell).
    A damaging material sets a function (material, stretches) -> W_eff table instead: the
    loading work along its path."""

    @staticmethod
    @abstractmethod
    def bulk_fracture_energy() -> float:
        """Gamma of the bulk solid in r Wc at r = Wc = 1 (the 1D profile's closed form)."""

    def level_extras(self, level: dict) -> None:
        """Add this model's own measurements to a finished level's record (none here)."""

    @classmethod
    def add_summary_extras(cls, case, summary: dict) -> None:
        """Add this model's own results to summary.json (none here)."""

    def _state(self, subs: list) -> None:
        """The mixed space of the sub-elements subs, the state w and w_old, dt, the load."""
        msh = self.mesh
        self.W = fem.functionspace(msh, basix.ufl.mixed_element(subs))
        self.w = fem.Function(self.W, name="state")
        self.w_old = fem.Function(self.W, name="state_old")
        # (w_n - w_n-1) / dt_n of the last accepted step: the linear predictor's rate and
        # BDF2's second point.
        self.rate = fem.Function(self.W, name="rate")
        self.dt = fem.Constant(msh, 1.0)
        # The rate of a step is (bdf_a (w - w_n) - bdf_c dt rate) / dt: backward Euler with
        # (1, 0), BDF2 on the last two accepted states with a, c of the step ratio.
        self.bdf_a = fem.Constant(msh, 1.0)
        self.bdf_c = fem.Constant(msh, 0.0)
        self.top_displacement = fem.Constant(msh, 0.0)

    def _scatter(self, name: str = "modulus_factor", scale: float = 1.0):
        """The material's scatter fields (P1): a factor of the moduli (times scale), and
        one of the intrinsic fracture energy sqrt(kappa Wc) (kappa and Wc scaled together,
        so r stays fixed); the second is kept as self.toughness."""
        V1 = fem.functionspace(self.mesh, ("Lagrange", 1))
        sc = self.case.material.scatter
        modulus = fem.Function(V1, name=name)
        self.toughness = fem.Function(V1, name="toughness_factor")
        args = (sc.seed, sc.correlation_length, sc.modes, sc.relative_std)
        self._scattered = [
            (modulus, scatter_factor(*args, 0), scale),
            (self.toughness, scatter_factor(*args, 1), 1.0),
        ]
        self.shift_material(0.0)
        return modulus

    def shift_material(self, offset: float) -> None:
        """Sample the scatter fields at X + offset along x: the material a treadmill
        (solve/treadmill.py) has moved back by offset."""
        for function, values, scale in self._scattered:
            function.interpolate(
                lambda x, values=values, scale=scale: (
                    scale * values(x + np.array([[offset], [0.0], [0.0]]))
                )
            )
            function.x.scatter_forward()

    # ------------------------------------------------------------------ dof bookkeeping
    def _index_fields(self) -> None:
        V_phi, phi_map = self.W.sub(self.fields["phi"]).collapse()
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
        V_u = self.W.sub(self.fields["u"])
        ux, uy = V_u.sub(0), V_u.sub(1)

        def facets(name):
            return tags.find(markers[name])

        bottom = "symmetry" if self.case.geometry.half_model else "bottom"
        zero = fem.Constant(msh, 0.0)
        return [
            fem.dirichletbc(zero, fem.locate_dofs_topological(uy, fdim, facets(bottom)), uy),
            fem.dirichletbc(zero, fem.locate_dofs_topological(ux, fdim, facets("right")), ux),
            fem.dirichletbc(
                self.top_displacement, fem.locate_dofs_topological(uy, fdim, facets("top")), uy
            ),
        ]

    def _complete_residual(
        self,
        residual,
        dx,
        u,
        u_old,
        v,
        phi,
        phi_old,
        psi,
        strain_form=None,
        crack_form=None,
        viscous_measures=None,
    ) -> None:
        """Add the rate terms every strip model has, the viscous stress (eta/2) Grad(du/dt)
        and the phase kinetics (phi - phi_n)/(m dt) psi on the vertex rule, to the residual;
        set residual, its Jacobian, the forms of the measured energies (strain_density
        and crack_density over dx, or the integrals strain_form and crack_form given) and
        of the two terms' dissipation rates (dissipation_forms).
        viscous_measures: (factor, measure) pairs the viscous term is integrated over, each
        with eta times its factor (a reduced strip: the lattice's cells and the
        continuum's); None: eta over dx."""
        msh, mat = self.mesh, self.case.material
        vertex_rule = {"quadrature_rule": "vertex", "quadrature_degree": 1}
        if self.resolved is None:
            dx_vertex = ufl.dx(msh, metadata=vertex_rule)
        else:  # a reduced strip: the kinetics are zero on the continuum's cells, skip them
            tags = self.domain.cell_tags
            dx_vertex = ufl.Measure("dx", domain=msh, subdomain_data=tags)(
                SOLID_TAG, metadata=vertex_rule
            )
        eta = fem.Constant(msh, mat.viscosity)
        mobility = fem.Constant(msh, mat.mobility)
        rates = ufl.split(self.rate)
        a, c, dt = self.bdf_a, self.bdf_c, self.dt
        u_rate = (a * (u - u_old) - c * dt * rates[self.fields["u"]]) / dt
        phi_rate = (a * (phi - phi_old) - c * dt * rates[self.fields["phi"]]) / dt
        # A reduced strip's continuum (resolved = 0 there) has no phase field.
        resolved = self.resolved
        if viscous_measures is None:
            viscous_measures = [(1, dx)]
        kinetics = 1 / mobility if resolved is None else resolved / mobility
        for factor, measure in viscous_measures:
            viscous = eta if factor == 1 else eta * factor
            residual += viscous / 2 * ufl.inner(ufl.grad(u_rate), ufl.grad(v)) * measure
        residual += phi_rate * kinetics * psi * dx_vertex
        self.residual = residual
        self.jacobian = ufl.derivative(residual, self.w, ufl.TrialFunction(self.W))
        # Assembled after every accepted step: with the Newton system's kernel flags the
        # strain energy takes 0.8 ms instead of 3.1 ms on the default honeycomb.
        if strain_form is None:
            strain_form = self.strain_density * dx
        if crack_form is None:
            crack_form = self.crack_density * dx
        self.strain_energy_form = fem.form(strain_form, jit_options=JIT_OPTIONS)
        # The same energy in the far-field window only (far_field_G). Not for a model whose
        # W_eff is its loading work (loading_path: the DN gel), which its strip need not store.
        self.far_field_window = far_field_window(self.case.geometry)
        self.far_field_form = None
        if self.far_field_window is not None and self.loading_path is None:
            x0, x1 = self.far_field_window
            self._far_field_start = fem.Constant(msh, x0)
            X = ufl.SpatialCoordinate(msh)
            inside = ufl.conditional(
                ufl.And(ufl.gt(X[0], self._far_field_start), ufl.lt(X[0], x1)), 1.0, 0.0
            )
            far = ufl.Form(
                [i.reconstruct(integrand=i.integrand() * inside) for i in strain_form.integrals()]
            )
            self.far_field_form = fem.form(far, jit_options=JIT_OPTIONS)
        self.crack_energy_form = fem.form(crack_form, jit_options=JIT_OPTIONS)
        # The power of the two rate terms at a step's mean rate, (w - w_n) / dt, which
        # accept() leaves in self.rate: the residual's rate terms tested with that rate,
        # so that the runner's time integral of them is the energy they dissipated.
        u_dot, phi_dot = rates[self.fields["u"]], rates[self.fields["phi"]]
        viscous_power = sum(
            (eta if factor == 1 else eta * factor)
            / 2
            * ufl.inner(ufl.grad(u_dot), ufl.grad(u_dot))
            * measure
            for factor, measure in viscous_measures
        )
        self.dissipation_forms = {
            "viscous_dissipation": fem.form(viscous_power, jit_options=JIT_OPTIONS),
            "kinetic_dissipation": fem.form(
                kinetics * phi_dot**2 * dx_vertex, jit_options=JIT_OPTIONS
            ),
        }

    def block_jacobian(self, free: str):
        """The Jacobian of one block only, `free` "mechanics" (u and p) or "phi": the
        derivative of that block's rows in that block's directions, the other block's test
        and trial components set to 0 but for a mass matrix on the held block. A staggered
        half holds the other block, which the reduced-space solve drops, so its free block
        has the entries of self.jacobian, while the kernel skips the coupling."""
        if free not in ("mechanics", "phi"):
            raise ValueError(f"block_jacobian: free must be 'mechanics' or 'phi', not {free!r}")
        sizes = [int(np.prod(e.reference_value_shape)) for e in self.W.ufl_element().sub_elements]
        start = sum(sizes[: self.fields["phi"]])
        phi = range(start, start + sizes[self.fields["phi"]])

        def masked(argument, solved=True):
            return ufl.as_vector(
                [
                    argument[i] if ((i in phi) == (free == "phi")) == solved else 0
                    for i in range(argument.ufl_shape[0])
                ]
            )

        test, trial = self.residual.arguments()[0], ufl.TrialFunction(self.W)
        residual = ufl.replace(self.residual, {test: masked(test)})
        # PETSc's reduced-space VI keeps a held dof whose residual is exactly 0 (intact
        # phi, for one) in the linear system: a mass term on the held block keeps those
        # rows regular, and their step is 0 since their residual is.
        held = ufl.inner(masked(trial, False), masked(test, False)) * ufl.dx(
            self.mesh, metadata={"quadrature_degree": 2}
        )
        return ufl.derivative(residual, self.w, masked(trial)) + held

    def _continuum(self) -> None:
        """Set resolved: 1 on the domain's SOLID_TAG cells, 0 on its CONTINUUM_TAG ones."""
        tags = self.domain.cell_tags
        if tags is None:
            raise ValueError("a reduced strip's mesh needs its cell tags")
        V0 = fem.functionspace(self.mesh, ("DG", 0))
        self.resolved = fem.Function(V0, name="resolved")
        self.resolved.x.array[:] = 1.0
        self.resolved.x.array[V0.dofmap.list[tags.find(CONTINUUM_TAG), 0]] = 0.0
        self.resolved.x.scatter_forward()
        self.resolved_viscosity = self.case.geometry.volume_fraction
        # The continuum cells that touch a wall's end (the fans between a wall end's nodes
        # and the continuum) do not see their own lateral stretch: theirs is the wall's.
        V1 = fem.functionspace(self.mesh, ("Lagrange", 1))
        lattice, touched = self._lattice_touched(V1)
        fan = (~lattice) & (touched[V1.dofmap.list].max(axis=1) > 0)
        # Not those beyond the band's end (geometry.resolved_ahead): there the walls' ends
        # lie on a vertical line, and the continuum's lateral stretch is its own, the one
        # that ties it to the band along the crack line.
        end = lattice_layout.band_end(self.case.geometry)
        midpoints = self.mesh.geometry.x[self.mesh.geometry.dofmaps[0], 0].mean(axis=1)
        fan &= midpoints < end - 1e-9 * end
        self.lateral_weight = fem.Function(V0, name="lateral_weight")
        self.lateral_weight.x.array[:] = 1.0
        self.lateral_weight.x.array[V0.dofmap.list[fan, 0]] = 0.0
        self.lateral_weight.x.scatter_forward()

    def _lattice_touched(self, V) -> tuple[np.ndarray, np.ndarray]:
        """(the local cells that are lattice, a value > 0 at each dof of V that a lattice cell
        on any rank touches, 0 elsewhere); V: a space with one dof block per node."""
        from dolfinx import la

        V0 = self.resolved.function_space
        lattice = self.resolved.x.array[V0.dofmap.list[:, 0]] > 0.5
        touched = fem.Function(V)
        touched.x.array[np.unique(V.dofmap.list[lattice])] = 1.0
        touched.x.scatter_reverse(la.InsertMode.add)
        touched.x.scatter_forward()
        return lattice, touched.x.array

    def hold_continuum_dofs(self) -> list:
        """Dirichlet conditions on the phi (and p) dofs at the continuum's own nodes (those
        no lattice cell on any rank touches): phi held at the initial phase, p at 0; neither
        enters the continuum's energy."""
        held = [("phi", self.case.material.initial_phase)]
        if self.fields.get("p") is not None:
            held.append(("p", 0.0))
        bcs = []
        for name, value in held:
            sub = self.W.sub(self.fields[name])
            V, parent = sub.collapse()
            lattice, touched = self._lattice_touched(V)
            candidates = np.unique(V.dofmap.list[~lattice])
            own = candidates[touched[candidates] == 0.0]
            dofs = np.asarray(parent, dtype=np.int32).reshape(-1)[own]
            bcs.append(fem.dirichletbc(fem.Constant(self.mesh, value), dofs, sub))
        return bcs

    # ------------------------------------------------------------------ state
    def set_time(self, t: float, stretch: float) -> None:
        """Top edge: ramp linearly to the hold stretch over ramp_time, then hold."""
        load = self.case.loading
        height = self.case.geometry.height
        span = height / 2 if self.case.geometry.half_model else height
        ramp = min(t / load.ramp_time, 1.0)
        self.top_displacement.value = (stretch - 1.0) * span * ramp

    # ------------------------------------------------------------------ measurements
    def far_field_G(self, tip: float | None = None) -> float | None:
        """The strain energy per unit length of the strip (both halves) in the far-field
        window ahead of tip (far_field_window, kept in self.far_field_window): what G =
        W_eff H stands for, measured on the strip itself."""
        if self.far_field_form is None:
            return None
        self.far_field_window = far_field_window(self.case.geometry, tip)
        x0, x1 = self.far_field_window
        self._far_field_start.value = x0
        sides = 2 if self.case.geometry.half_model else 1
        return sides * self.assemble_scalar(self.far_field_form) / (x1 - x0)

    def assemble_scalar(self, form) -> float:
        return self.mesh.comm.allreduce(fem.assemble_scalar(form), op=MPI.SUM)

    def phi_on_crack_line(self) -> tuple[np.ndarray, np.ndarray]:
        """(x, phi) at the nodes of the crack line y = 0, gathered and sorted on every rank."""
        comm = self.mesh.comm
        x = np.concatenate(comm.allgather(self.line_x))
        phi = np.concatenate(comm.allgather(self.w.x.array[self.line_dofs]))
        order = np.argsort(x, kind="stable")
        return x[order], phi[order]

    def phi_change(self, sign: float) -> float:
        """The largest sign x (phi - phi_n) at a node over the last step, on every rank."""
        owned = self.phi_owned
        change = sign * (self.w.x.array[owned] - self.w_old.x.array[owned])
        local = float(change.max()) if change.size else 0.0
        return self.mesh.comm.allreduce(local, op=MPI.MAX)

    def pressure_oscillation(self) -> float | None:
        """The checkerboard indicator of PressureOscillation (None without a P1 p field)."""
        return self.oscillation() if self.oscillation is not None else None

    def num_dofs(self) -> int:
        im = self.W.dofmap.index_map
        return im.size_global * self.W.dofmap.index_map_bs

    def num_cells(self) -> int:
        return self.mesh.topology.index_map(self.mesh.topology.dim).size_global
