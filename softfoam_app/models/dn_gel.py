"""The chapter-5 double-network gel on a mesh (docs/theory/dn_gel.md, Eqs. 5.6-5.10).

Convention: phi = 0 intact, phi = 1 broken; irreversibility is phi_n <= phi <= 1.

Mixed space (u, p, phi) as FoamModel. The residual has three parts:
  variational   ufl.derivative of Pi_var = int g(phi) W2nd + (1 - g) Wc + kappa/2 |Grad phi|^2
                + pressure term (5.10, or the finite-K variant)
  1st network   g(phi) dmg(xi) dW1st/dF : Grad v, with xi = max(xi_n, I1 - 3)    (5.8)
  rates         (eta/2) Grad(du/dt) : Grad v  and  (phi - phi_n)/(m dt) psi (vertex rule)
The 1st network's damage multiplies its stress and is never differentiated through an
energy: otherwise loading and unloading follow one potential and the hysteresis is zero.
The Jacobian is ufl.derivative of that residual, so on loading it holds d dmg/d xi (the
consistent tangent of the descending branch).

The history xi_n lives on a DG0 field (one value per cell, I1 at the cell's midpoint,
exact for P1 displacements); accept_step raises it after each accepted step only, and it
is checkpointed with the fields.
"""

from __future__ import annotations

import basix.ufl
import numpy as np
import ufl
from dolfinx import fem

from softfoam_app.case.material import DNGel
from softfoam_app.case.schema import Case
from softfoam_app.geometry.cache import Domain
from softfoam_app.materials import closed_form
from softfoam_app.materials import dn_gel as law
from softfoam_app.materials.foam import pressure_stabilisation
from softfoam_app.models.base import DEGREES, PressureOscillation, StripModel, displacement_element
from softfoam_app.models.kernels import JIT_OPTIONS

# Quadrature degree of the cell integrals: the Yeoh energy is a high polynomial of Grad u,
# and the estimated degree would make P2 assembly needlessly slow.
QUADRATURE_DEGREE = 4
# A cell belongs to the process zone where its 1st network has lost more than this.
PROCESS_ZONE_DAMAGE = 0.01


def first_network_stress(F2, d, mu1, g=1.0):
    """g(phi) dmg dW1st/dF, in-plane block: g d mu1 (F - F^-T), of W1st = mu1/2 (I1 - 3)
    - mu1 ln J: (5.6) wherever J = 1, stress free at F = I without the pressure (see
    reference_correction).

    g(phi) (not in Eq. 5.9) breaks the 1st network where the 2nd is broken, together with
    the pressure -p g (J - 1) that holds it: W1st alone falls as F -> 0, so a 1st network
    left where g = 0 collapses. It only scales the stress: W1st does not drive phi.
    """
    return g * d * mu1 * (F2 - ufl.inv(F2).T)


def reference_correction(J, mu):
    """-mu ln J: makes mu/2 (I1 - 3) stress free at F = I (its stress mu F is then balanced
    without p). Zero wherever J = 1, so the incompressible uniaxial calibration is
    unchanged; without it the reference carries the prestress mu I that only p holds,
    and where p fades (the phase-field band) the intact cells beside it contracted
    (J = 0.4 measured in the tiny strip) and the strain energy went negative."""
    return -mu * ufl.ln(J)


class DNGelModel(StripModel):
    analytic_is_bulk = False  # bulk_fracture_energy is the 2nd network's alone
    loading_path = staticmethod(law.strip_loading)

    @staticmethod
    def bulk_fracture_energy() -> float:
        """Gamma of the 2nd network alone (1.808)."""
        return closed_form.bulk_fracture_energy(1.0, 1.0, law.degradation)

    def __init__(self, domain: Domain, case: Case):
        self.case = case
        self.domain = domain
        msh = domain.mesh
        self.mesh = msh
        mat: DNGel = case.material
        cell = msh.basix_cell()
        deg_p = DEGREES[case.solver.elements][1]
        self._state(
            [
                displacement_element(cell, case.solver.elements),
                basix.ufl.element("Lagrange", cell, deg_p),
                basix.ufl.element("Lagrange", cell, 1),
            ]
        )

        # Scatter as in FoamModel: both moduli by one field, sqrt(kappa Wc) by another.
        self.modulus_factor = self._scatter()
        mu1 = mat.first_network_modulus * self.modulus_factor
        mu2 = mat.second_network_modulus * self.modulus_factor
        Wc = mat.fracture_energy_density * self.toughness
        kappa = mat.kappa * self.toughness

        # History of I1 - 3 per cell (accepted steps only) and what the output shows.
        V0 = fem.functionspace(msh, ("DG", 0))
        self.xi = fem.Function(V0, name="xi")
        self.damage_field = fem.Function(V0, name="dmg")
        self._xi_trial = fem.Function(V0)

        u, p, phi = ufl.split(self.w)
        u_old, _, phi_old = ufl.split(self.w_old)
        self.fields = {"u": 0, "p": 1, "phi": 2}  # sub-spaces of w, as FoamModel.fields
        self.pressure = p
        v, _, psi = ufl.TestFunctions(self.W)
        F2 = ufl.Identity(2) + ufl.grad(u)
        I1 = ufl.inner(F2, F2) + 1
        J = ufl.det(F2)
        g = law.degradation(phi)
        W2 = law.second_network_energy(I1, mu2, mat.yeoh_c2, mat.yeoh_c3)
        grad_phi2 = ufl.inner(ufl.grad(phi), ufl.grad(phi))
        pressure = mat.pressure(J, p, phi)
        W2 = W2 + reference_correction(J, mu2)
        self.variational_density = g * W2 + law.crack_energy(phi, grad_phi2, Wc, kappa) + pressure
        alpha = case.solver.pressure_stabilisation
        if alpha > 0:  # Brezzi-Pitkaranta on P1P1, scaled by the intact modulus mu1 + mu2
            self.variational_density += pressure_stabilisation(
                p,
                fem.Constant(msh, alpha),
                ufl.CellDiameter(msh),
                mat.first_network_modulus + mat.second_network_modulus,
            )
        d_now = mat.history_damage(I1, self.xi)  # dmg(max(xi_n, I1 - 3))
        self.first_network_stress = first_network_stress(F2, d_now, mu1, g)

        def first_network_energy(disp):  # W1 of the deformation disp, as the stress has it
            F = ufl.Identity(2) + ufl.grad(disp)
            I1_disp = ufl.inner(F, F) + 1
            return law.first_network_energy(I1_disp, mu1) + reference_correction(ufl.det(F), mu1)

        W1 = first_network_energy(u)
        self.strain_density = g * mat.damage(self.xi) * W1 + g * W2 + pressure
        self.crack_density = law.crack_energy(phi, grad_phi2, Wc, kappa)
        self._invariant_excess = fem.Expression(I1 - 3, V0.element.interpolation_points)
        self._damage_expr = fem.Expression(mat.damage(self.xi), V0.element.interpolation_points)

        md = {"quadrature_degree": QUADRATURE_DEGREE}
        dx = ufl.dx(msh, metadata=md)
        residual = ufl.derivative(self.variational_density * dx, self.w, ufl.TestFunction(self.W))
        residual += ufl.inner(self.first_network_stress, ufl.grad(v)) * dx
        self._complete_residual(residual, dx, u, u_old, v, phi, phi_old, psi)
        # The 1st network is not variational (its stress is dmg at the step's end times
        # dW1/dF, and phi's kinetics does not see it), so what it dissipates is what its
        # stress works less what it stores: a step's work at the step's end, as the
        # residual has it, less the change of its stored energy g dmg(xi) W1 at the
        # recorded history (accept_step).
        stored = g * mat.damage(self.xi) * W1
        stored_old = law.degradation(phi_old) * mat.damage(self.xi) * first_network_energy(u_old)
        self._first_network_stored = [
            fem.form(form * dx, jit_options=JIT_OPTIONS) for form in (stored_old, stored)
        ]
        self._first_network_work = fem.form(
            ufl.inner(self.first_network_stress, ufl.grad(u - u_old)) * dx,
            jit_options=JIT_OPTIONS,
        )
        self.step_dissipation = {"first_network_dissipation": 0.0}

        self.oscillation = PressureOscillation(msh, p) if deg_p == 1 else None
        self._index_fields()
        self.bcs = self._boundary_conditions()

    # ------------------------------------------------------------------ dof bookkeeping
    def _index_fields(self) -> None:
        super()._index_fields()
        V0 = self.xi.function_space
        n_cells = V0.dofmap.index_map.size_local
        self.cell_midpoints = V0.tabulate_dof_coordinates()[:n_cells, :2]
        msh, fdim = self.mesh, self.mesh.topology.dim - 1
        pre = self.domain.facet_tags.find(self.domain.markers["precrack"])
        msh.topology.create_connectivity(fdim, 0)
        msh.topology.create_connectivity(0, fdim + 1)
        vertices = np.unique(msh.topology.connectivity(fdim, 0).array.reshape(-1, 2)[pre])
        v2c = msh.topology.connectivity(0, fdim + 1)
        cells = (
            np.unique(np.concatenate([v2c.links(v) for v in vertices]))
            if vertices.size
            else np.zeros(0, dtype=np.int32)
        )
        self._precrack_cells = V0.dofmap.list[cells].reshape(-1)

    # ------------------------------------------------------------------ state
    def initial_state(self) -> None:
        """Undeformed, intact (phi = 0, xi = 0) but for phi = 1 on the pre-crack line."""
        self.w.x.array[:] = 0.0
        fdim = self.mesh.topology.dim - 1
        pre = self.domain.facet_tags.find(self.domain.markers["precrack"])
        broken = fem.locate_dofs_topological(self.W.sub(2), fdim, pre)
        self.w.x.array[broken] = 1.0
        self.w.x.scatter_forward()
        self.w_old.x.array[:] = self.w.x.array
        # The pre-crack cuts both networks: a 1st network left intact where g(phi) = 0 has
        # no pressure to hold it and collapses (W1st = mu1/2 (I1 - 3) falls as F -> 0).
        self.xi.x.array[:] = 0.0
        self.xi.x.array[self._precrack_cells] = self.case.material.damage_final_value
        self.top_displacement.value = 0.0

    def set_bounds(self, lower: np.ndarray, upper: np.ndarray) -> None:
        """phi_n <= phi <= 1 on the owned phase-field dofs (the rest stays unbounded)."""
        owned = self.phi_owned
        lower[owned] = self.w_old.x.array[owned]
        if not self.case.solver.irreversibility:  # debug only: phi may heal
            lower[owned] = np.minimum(0.0, lower[owned])
        upper[owned] = 1.0

    def accept_step(self) -> None:
        """xi = max(xi_n, I1 - 3) per cell: called after an accepted step (w_old to w)
        only. What the 1st network dissipated in the step (its stress's work less the
        change of its stored energy) goes to step_dissipation for the runner's history."""
        # the work with xi_n, as solved; stored at the step's start with xi_n, at its end
        # with the updated xi
        work = self.assemble_scalar(self._first_network_work)
        before = self.assemble_scalar(self._first_network_stored[0])
        self._xi_trial.interpolate(self._invariant_excess)
        np.maximum(self.xi.x.array, self._xi_trial.x.array, out=self.xi.x.array)
        self.xi.x.scatter_forward()
        after = self.assemble_scalar(self._first_network_stored[1])
        self.step_dissipation = {"first_network_dissipation": work - (after - before)}

    def checkpoint_functions(self) -> dict:
        return {"xi": self.xi}

    def output_functions(self) -> list:
        """Cell fields for io.FieldWriter: the history xi and the 1st network's dmg(xi)."""
        self.damage_field.interpolate(self._damage_expr)
        return [self.xi, self.damage_field]

    # ------------------------------------------------------------------ measurements
    def crack_line(self) -> tuple[np.ndarray, np.ndarray]:
        """(x, 1 - phi) on the crack line y = 0: intactness, so the foam's tip measure
        (the farthest point below a threshold) applies unchanged."""
        x, phi = self.phi_on_crack_line()
        return x, 1.0 - phi

    def max_damage_increment(self) -> float:
        """The largest rise of phi at a node over the step."""
        return self.phi_change(+1.0)

    def process_zone(
        self, x_from: float, x_to: float, threshold: float = PROCESS_ZONE_DAMAGE
    ) -> dict:
        """Height of the zone where the 1st network is damaged (dmg < 1 - threshold), in
        the reference configuration, from the crack line, over x_from <= x <= x_to.

        median over 1-r-wide bins of x of the largest |y| of a damaged cell in the bin, and
        the largest over all of them; both in units of r.
        """
        mat = self.case.material
        comm = self.mesh.comm
        n = self.cell_midpoints.shape[0]
        damaged = mat.damage(self.xi.x.array[:n]) < 1 - threshold
        xy = self.cell_midpoints[damaged]
        xy = np.concatenate(comm.allgather(xy)) if comm.size > 1 else xy
        r = mat.intrinsic_length
        result = {
            "threshold": threshold,
            "x_range": [x_from, x_to],
            "height": None,
            "height_max": None,
            "damaged_cells": int(xy.shape[0]),
        }
        inside = xy[(xy[:, 0] >= x_from) & (xy[:, 0] <= x_to)] if xy.size else xy
        if x_to <= x_from or inside.shape[0] == 0:
            return result
        bins = np.floor((inside[:, 0] - x_from) / r).astype(int)
        heights = [np.abs(inside[bins == b, 1]).max() for b in np.unique(bins)]
        result.update(height=float(np.median(heights)) / r, height_max=float(max(heights)) / r)
        return result

    def max_healing(self) -> float:
        """The largest drop of phi at a node over the step (0: irreversibility held)."""
        return max(self.phi_change(-1.0), 0.0)

    # ------------------------------------------------------ what the runner adds for a DN case
    def level_extras(self, level: dict) -> None:
        """The process zone along the crack path that the level opened."""
        geo = self.case.geometry
        level["process_zone"] = self.process_zone(
            geo.precrack_length, min(level["final_tip"], geo.length)
        )

    @classmethod
    def add_summary_extras(cls, case, summary: dict) -> None:
        """Toughening against the 2nd network's bulk value, process zone, and the
        Budiansky-Hutchinson height for the fitted Gamma_0."""
        mat = case.material
        gamma = summary.get("gamma_0")
        bulk = summary["gamma_bulk_analytic"]
        heights = [
            lv["process_zone"]["height"]
            for lv in summary["levels"]
            if lv.get("status") == "steady" and lv.get("process_zone", {}).get("height")
        ]
        far = summary["effective_energy"].get("far_field_damage", [])
        summary["dn_gel"] = {
            "first_network_modulus": mat.first_network_modulus,
            "second_network_modulus": mat.second_network_modulus,
            "damage_onset": mat.damage_onset_value,
            "damage_final": mat.damage_final_value,
            "gamma_second_network_bulk": bulk,
            "toughening_over_bulk_second_network": gamma / bulk if gamma else None,
            "process_zone_height": float(np.mean(heights)) if heights else None,
            "process_zone_height_levels": heights,
            "far_field_damaged": bool(any(d < 1 for d in far)),
            "budiansky_hutchinson": law.budiansky_hutchinson_height(mat, gamma),
            "scatter": case.material.scatter.model_dump(),
        }
