"""The chapter-2 foam on a mesh: neo-Hookean solid, pressure term, phase field (phi = 1 intact)."""

from __future__ import annotations

import basix.ufl
import numpy as np
import ufl
from dolfinx import fem

from softfoam_app.case.schema import Case
from softfoam_app.geometry.cache import Domain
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
        """continuum: a reduced strip's law (materials.continuum.PathLaw) for the cells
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
        self.mu = self._scatter(name="mu")
        self.mu.x.array[:] *= mat.shear_modulus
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
        if reduced:
            chi = self.resolved
            import os
            lw = self.lateral_weight
            gmod = float(os.environ.get("FAN_G", continuum.shear_modulus))
            kmod = float(os.environ.get("FAN_K", 10.0)) * gmod
            # The continuum's energy is weighted by 1 - chi, which is 0 in the lattice, but
            # 0 * NaN is NaN: its law is not finite past its fitted range (l(s), extrapolated,
            # reaches 0 at s = 9.76 on the 9 % zigzag, a stretch the walls at a crack tip
            # reach). So it sees the identity in the lattice's cells (chi is DG0, 0 or 1).
            F2c = (1 - chi) * F2 + chi * ufl.Identity(2)
            Jf = ufl.det(F2c)
            fan_w = gmod / 2 * (ufl.inner(F2c, F2c) + 1 - 3) - gmod * ufl.ln(Jf) + kmod / 2 * ufl.ln(Jf) ** 2
            cont_w = lw * continuum.density(F2c) + (1 - lw) * fan_w if os.environ.get("FAN_NH") else continuum.density(F2c, lw)
            self.strain_density = chi * self.strain_density + (1 - chi) * cont_w
            self.crack_density = chi * self.crack_density
            stabilisation = chi * stabilisation
        self.energy_density = self.strain_density + self.crack_density + stabilisation

        degree = case.solver.quadrature_degree
        dx = ufl.dx(msh, metadata={"quadrature_degree": degree} if degree else None)
        residual = ufl.derivative(self.energy_density * dx, self.w, ufl.TestFunction(self.W))
        self._complete_residual(residual, dx, u, u_old, v, phi, phi_old, psi)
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
