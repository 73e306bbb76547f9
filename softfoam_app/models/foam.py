"""The chapter-2 foam on a mesh: neo-Hookean solid, pressure term, phase field (phi = 1 intact)."""

from __future__ import annotations

import basix.ufl
import numpy as np
import ufl
from dolfinx import fem

from softfoam_app.case.schema import Case
from softfoam_app.geometry.cache import Domain
from softfoam_app.geometry.lattice_layout import CONTINUUM_TAG, SOLID_TAG
from softfoam_app.materials import closed_form, foam
from softfoam_app.models.base import (
    DEGREES,
    DISPLACEMENT_FIELDS,
    MIXED_FIELDS,
    PressureOscillation,
    StripModel,
    displacement_element,
)


class FoamModel(StripModel):
    @staticmethod
    def bulk_fracture_energy() -> float:
        return closed_form.bulk_fracture_energy(1.0, 1.0)

    def __init__(self, domain: Domain, case: Case, continuum=None):
        """continuum: a reduced strip's law (materials.continuum.CellLaw) for the cells
        beyond its resolved band; required exactly when case.geometry is reduced."""
        reduced = bool(getattr(case.geometry, "reduced", False))
        if reduced != (continuum is not None):
            raise ValueError(
                "FoamModel: a reduced strip needs its continuum law, and only it takes one"
            )
        self.case = case
        self.domain = domain
        msh = domain.mesh
        self.mesh = msh
        mat = case.material
        cell = msh.basix_cell()
        elements = case.solver.elements
        deg_p = DEGREES[elements][1]
        self.fields = dict(MIXED_FIELDS if deg_p else DISPLACEMENT_FIELDS)
        subs = [displacement_element(cell, elements), basix.ufl.element("Lagrange", cell, 1)]
        if deg_p:
            subs.insert(1, basix.ufl.element("Lagrange", cell, deg_p))
        self._state(subs)
        if reduced:
            self._continuum()

        # Material fields: 1 % scatter of mu and of the intrinsic fracture energy.
        self.mu = self._scatter(name="mu", scale=mat.shear_modulus)
        Wc = mat.fracture_energy_density * self.toughness
        kappa = mat.kappa * self.toughness
        K = fem.Constant(msh, mat.bulk_modulus)

        ui, phii = self.fields["u"], self.fields["phi"]
        parts, old_parts = ufl.split(self.w), ufl.split(self.w_old)
        tests = ufl.TestFunctions(self.W)
        u, phi, u_old, phi_old = parts[ui], parts[phii], old_parts[ui], old_parts[phii]
        v, psi = tests[ui], tests[phii]
        F2 = ufl.Identity(2) + ufl.grad(u)
        self.crack_density = foam.crack_energy(phi, Wc, kappa)
        stabilisation = 0
        if self.fields["p"] is None:
            self.pressure = foam.eliminated_pressure(F2, phi, K)
            self.strain_density = foam.compressible_strain_energy(F2, phi, self.mu, K)
        else:
            self.pressure = parts[self.fields["p"]]
            self.strain_density = foam.strain_energy(F2, self.pressure, phi, self.mu, K)
            alpha = case.solver.pressure_stabilisation
            if alpha > 0:
                stabilisation = foam.pressure_stabilisation(
                    self.pressure, fem.Constant(msh, alpha), ufl.CellDiameter(msh), self.mu
                )
        degree = case.solver.quadrature_degree
        metadata = {"quadrature_degree": degree} if degree else None
        if reduced:
            # Each energy over its own cells (cell tags): the lattice's neo-Hookean solid,
            # phase field and stabilisation over SOLID_TAG, the continuum's law over
            # CONTINUUM_TAG, with the fewest points that integrate it exactly for P1
            # displacements (F2 is constant in a cell).
            dx_tags = ufl.Measure("dx", domain=msh, subdomain_data=domain.cell_tags)
            dx_solid = dx_tags(SOLID_TAG, metadata=metadata)
            deg_u = DEGREES[elements][0]
            continuum_degree = degree or max(1, 2 * (deg_u - 1))
            dx_continuum = dx_tags(CONTINUUM_TAG, metadata={"quadrature_degree": continuum_degree})
            continuum_density = continuum.density(F2, self.lateral_weight)
            strain = self.strain_density * dx_solid + continuum_density * dx_continuum
            crack = self.crack_density * dx_solid
            energy = strain + crack
            if stabilisation != 0:
                energy = energy + stabilisation * dx_solid
            dx = ufl.dx(msh, metadata=metadata)
            # The continuum's viscosity: the cell's measured path dissipation as a fraction
            # of the solid's, f(s) at the last accepted state (the volume fraction where the
            # law has none).
            f = continuum.viscosity_fraction(ufl.Identity(2) + ufl.grad(u_old))
            if f is None:
                f = self.resolved_viscosity
            viscous_measures = [(1.0, dx_solid), (f, dx_continuum)]
        else:
            dx = ufl.dx(msh, metadata=metadata)
            strain, crack = self.strain_density * dx, self.crack_density * dx
            energy = (self.strain_density + self.crack_density + stabilisation) * dx
            viscous_measures = None
        self.energy_density = (
            None if reduced else self.strain_density + self.crack_density + stabilisation
        )
        residual = ufl.derivative(energy, self.w, ufl.TestFunction(self.W))
        self._complete_residual(
            residual,
            dx,
            u,
            u_old,
            v,
            phi,
            phi_old,
            psi,
            strain_form=strain,
            crack_form=crack,
            viscous_measures=viscous_measures,
        )
        self.oscillation = (
            PressureOscillation(msh, self.pressure) if self.fields["p"] is not None else None
        )

        self._index_fields()
        self.bcs = self._boundary_conditions()
        if reduced:
            self.bcs += self.hold_continuum_dofs()

    # ------------------------------------------------------------------ state
    def initial_state(self) -> None:
        """Undeformed, phi = initial_phase, phi = 0 on the pre-crack (a pre-broken line)."""
        self.w.x.array[:] = 0.0
        self.w.x.array[self.phi_dofs] = self.case.material.initial_phase
        msh = self.mesh
        fdim = msh.topology.dim - 1
        pre = self.domain.facet_tags.find(self.domain.markers["precrack"])
        V_phi = self.W.sub(self.fields["phi"])
        broken = fem.locate_dofs_topological(V_phi, fdim, pre)
        self.w.x.array[broken] = 0.0
        self.w.x.scatter_forward()
        self.w_old.x.array[:] = self.w.x.array
        self.top_displacement.value = 0.0

    # ------------------------------------------------------------------ measurements
    def crack_line(self) -> tuple[np.ndarray, np.ndarray]:
        """(x, phi) on the crack line y = 0 (phi = 1 intact: the tip is where it drops)."""
        return self.phi_on_crack_line()

    def max_damage_increment(self) -> float:
        """The largest drop of phi at a node over the step."""
        return self.phi_change(-1.0)

    def max_healing(self) -> float:
        """Largest rise of phi at a node over the last step (irreversibility: never > 0)."""
        return self.phi_change(+1.0)
