"""The chapter-5 double-network gel on a mesh (MODEL.md section 2, Eqs. 5.6-5.10).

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

from .config import Case
from .geometry import Domain
from .materials import dn_gel as law
from .materials.dn_gel import DNGel
from .materials.foam import pressure_stabilisation
from .model import DEGREES, PressureOscillation, StripModel, displacement_element

# Quadrature degree of the cell integrals: the Yeoh energy is a high polynomial of Grad u,
# and the estimated degree would make P2 assembly needlessly slow.
QUADRATURE_DEGREE = 4
# A cell belongs to the process zone where its 1st network has lost more than this.
PROCESS_ZONE_DAMAGE = 0.01


def plane_strain_F(F2):
    """The 3x3 deformation gradient diag(F2, 1)."""
    return ufl.as_matrix([[F2[0, 0], F2[0, 1], 0], [F2[1, 0], F2[1, 1], 0], [0, 0, 1]])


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
    def __init__(self, domain: Domain, case: Case):
        self.case = case
        self.domain = domain
        msh = domain.mesh
        self.mesh = msh
        mat: DNGel = case.material
        cell = msh.basix_cell()
        deg_p = DEGREES[case.solver.elements][1]
        self._state([displacement_element(cell, case.solver.elements),
                     basix.ufl.element("Lagrange", cell, deg_p),
                     basix.ufl.element("Lagrange", cell, 1)])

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
                p, fem.Constant(msh, alpha), ufl.CellDiameter(msh),
                mat.first_network_modulus + mat.second_network_modulus)
        d_now = mat.history_damage(I1, self.xi)  # dmg(max(xi_n, I1 - 3))
        self.first_network_stress = first_network_stress(F2, d_now, mu1, g)
        W1 = law.first_network_energy(I1, mu1) + reference_correction(J, mu1)
        self.strain_density = g * mat.damage(self.xi) * W1 + g * W2 + pressure
        self.crack_density = law.crack_energy(phi, grad_phi2, Wc, kappa)
        self._invariant_excess = fem.Expression(I1 - 3, V0.element.interpolation_points)
        self._damage_expr = fem.Expression(mat.damage(self.xi), V0.element.interpolation_points)

        md = {"quadrature_degree": QUADRATURE_DEGREE}
        dx = ufl.dx(msh, metadata=md)
        residual = ufl.derivative(self.variational_density * dx, self.w,
                                  ufl.TestFunction(self.W))
        residual += ufl.inner(self.first_network_stress, ufl.grad(v)) * dx
        self._complete_residual(residual, dx, u, u_old, v, phi, phi_old, psi)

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
        cells = np.unique(np.concatenate([v2c.links(v) for v in vertices])) if vertices.size \
            else np.zeros(0, dtype=np.int32)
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
        """xi = max(xi_n, I1 - 3) per cell: called after an accepted step only."""
        self._xi_trial.interpolate(self._invariant_excess)
        np.maximum(self.xi.x.array, self._xi_trial.x.array, out=self.xi.x.array)
        self.xi.x.scatter_forward()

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

    def process_zone(self, x_from: float, x_to: float,
                     threshold: float = PROCESS_ZONE_DAMAGE) -> dict:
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
        result = {"threshold": threshold, "x_range": [x_from, x_to], "height": None,
                  "height_max": None, "damaged_cells": int(xy.shape[0])}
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


# ------------------------------------------------------------ the uncracked strip (numpy)
def strip_loading(material: DNGel, stretches, points: int = 4001) -> dict:
    """Plane-strain uniaxial tension of the uncracked strip along its loading path.

    F = diag(lx, l, 1), s_xx = 0; the history xi = max of I1 - 3 follows the path (it grows
    monotonically on it), dmg(xi) degrades the 1st network. W_eff is the loading work
    int_1^l s dl (path dependent: stored energy plus what the damage dissipated), so
    G = W_eff H. Incompressible (lx = 1/l) for the degrading pressure law, lx from
    s_xx = 0 with p = -K (J - 1) for finite_bulk.
    """
    from scipy.optimize import brentq

    mu1 = material.first_network_modulus
    mu2, c2, c3 = material.yeoh
    stretches = sorted(float(s) for s in stretches)
    grid = np.unique(np.concatenate([np.linspace(1.0, max(stretches), points), stretches]))
    lateral, stress, stored, history = [], [], [], []
    xi_max = 0.0
    for lam in grid:
        def slope(lx):
            I1 = lx * lx + lam * lam + 1
            d = material.damage(max(xi_max, I1 - 3))
            return d * mu1 / 2 + law.second_network_slope(I1, mu2, c2, c3), d

        if material.pressure_law == "finite_bulk":
            K = material.bulk_modulus
            lx = brentq(lambda x: 2 * slope(x)[0] * x + K * (x * lam - 1) * lam, 1e-9, 1 / lam
                        + 1e-9 + 2 * slope(1 / lam)[0] / (K * lam * lam), xtol=1e-15)
            p = -K * (lx * lam - 1)
        else:
            lx = 1 / lam
            p = 2 * slope(lx)[0] * lx / lam  # the multiplier that makes s_xx = 0
        I1 = lx * lx + lam * lam + 1
        xi_max = max(xi_max, I1 - 3)
        a, d = slope(lx)
        lateral.append(lx)
        stress.append(2 * a * lam - p * lx)
        energy = float(law.elastic_energy(I1, d, mu1, mu2, c2, c3))
        if material.pressure_law == "finite_bulk":
            energy += material.bulk_modulus / 2 * (lx * lam - 1) ** 2
        stored.append(energy)
        history.append(xi_max)
    stress = np.asarray(stress)
    work = np.concatenate([[0.0], np.cumsum(np.diff(grid) * (stress[1:] + stress[:-1]) / 2)])
    at = [int(np.searchsorted(grid, s)) for s in stretches]
    xi_at = [history[i] for i in at]
    return {"method": "loading path of the material law (plane-strain uniaxial tension)",
            "stretch": stretches, "W_eff": [float(work[i]) for i in at],
            "nominal_stress": [float(stress[i]) for i in at],
            "lateral_stretch": [float(lateral[i]) for i in at],
            "stored_energy": [stored[i] for i in at],
            "far_field_xi": xi_at,
            "far_field_damage": [float(material.damage(x)) for x in xi_at]}


def bulk_fracture_energy(Wc: float = 1.0, kappa: float = 1.0, n: int = 20001) -> float:
    """Gamma of the 2nd network alone, 2 sqrt(2 kappa Wc) int_0^1 sqrt(1 - g) dphi (1.808)."""
    phi = np.linspace(0.0, 1.0, n)
    integrand = np.sqrt(np.clip(1 - law.degradation(phi), 0, None))
    return 2 * np.sqrt(2 * kappa * Wc) * float(np.trapezoid(integrand, phi))


def budiansky_hutchinson_height(material: DNGel, gamma: float, nu: float = 0.5) -> dict:
    """H = sqrt(3)(1+nu)^2/(12 pi) (K/sigma_c)^2 for a crack of toughness gamma.

    K^2 = E' gamma with the plane-strain modulus E' = 4 (mu1 + mu2) of the intact,
    incompressible gel; sigma_c = the uniaxial yield stress (the loading curve's peak)
    stands for the critical stress of the transformation (a documented choice).
    """
    mu1 = material.first_network_modulus
    peak = law.uniaxial_peak(mu1, *material.yeoh, material.damage_onset_value,
                             material.damage_final_value, material.damage_shape)
    if peak is None or gamma is None:
        return {"height": None, "sigma_c": None}
    modulus = 4 * (mu1 + material.second_network_modulus)
    sigma_c = peak[0]
    K2 = modulus * gamma
    height = np.sqrt(3) * (1 + nu) ** 2 / (12 * np.pi) * K2 / sigma_c**2
    return {"height": float(height / material.intrinsic_length), "sigma_c": sigma_c,
            "plane_strain_modulus": modulus, "nu": nu}


# ------------------------------------------------------------ what runner adds for a DN case
def level_extras(model: DNGelModel, level: dict) -> dict:
    """The process zone along the crack path that the level opened."""
    geo = model.case.geometry
    level["process_zone"] = model.process_zone(geo.precrack_length,
                                               min(level["final_tip"], geo.length))
    return level


def summary_extras(case: Case, summary: dict) -> dict:
    """Toughening against the 2nd network's bulk value, process zone, and the
    Budiansky-Hutchinson height for the fitted Gamma_0."""
    mat = case.material
    gamma = summary.get("gamma_0")
    bulk = summary["gamma_bulk_analytic"]
    heights = [lv["process_zone"]["height"] for lv in summary["levels"]
               if lv.get("status") == "steady" and lv.get("process_zone", {}).get("height")]
    far = summary["effective_energy"].get("far_field_damage", [])
    return {
        "first_network_modulus": mat.first_network_modulus,
        "second_network_modulus": mat.second_network_modulus,
        "damage_onset": mat.damage_onset_value, "damage_final": mat.damage_final_value,
        "gamma_second_network_bulk": bulk,
        "toughening_over_bulk_second_network": gamma / bulk if gamma else None,
        "process_zone_height": float(np.mean(heights)) if heights else None,
        "process_zone_height_levels": heights,
        "far_field_damaged": bool(any(d < 1 for d in far)),
        "budiansky_hutchinson": budiansky_hutchinson_height(mat, gamma),
        "scatter": case.material.scatter.model_dump(),
    }


# ------------------------------------------------- Gamma against W_hys over a sweep (numpy)
def hysteresis_energy(material: DNGel) -> float:
    """W_hys of a load to full 1st-network damage and back: int W1st(xi) (-d dmg), the
    uniaxial scene's W_hys_damage_integral (docs/dn_gel/uniaxial.md)."""
    from scipy.integrate import quad

    onset, final = material.damage_onset_value, material.damage_final_value
    value, _ = quad(lambda x: law.first_network_energy(x + 3, material.first_network_modulus)
                    * -float(material.damage_slope(x)), onset, final, epsabs=1e-14,
                    epsrel=1e-12, limit=200)
    return float(value)


def power_fit(w_hys, gamma, gamma_stderr=None) -> dict:
    """Gamma/(r Wc) = A (W_hys/Wc)^n by least squares in logs: n with its standard error.

    The error of n is that of the log-log regression (from the scatter about the line,
    n - 2 degrees of freedom); with gamma_stderr given, also the error that the fitted
    Gamma_0 uncertainties alone propagate into n (weighted in logs).
    """
    from .measure import linear_fit

    x, y = np.log(np.asarray(w_hys, float)), np.log(np.asarray(gamma, float))
    fit = linear_fit(x, y)
    out = {"power": fit["slope"], "power_stderr": fit["slope_stderr"],
           "prefactor": float(np.exp(fit["intercept"])), "points": fit["points"],
           "source_power": 0.52}
    if gamma_stderr is not None and all(s is not None for s in gamma_stderr):
        sigma = np.asarray(gamma_stderr, float) / np.asarray(gamma, float)  # of log Gamma
        if np.all(sigma > 0):
            weights = 1 / sigma**2
            xm = np.sum(weights * x) / np.sum(weights)
            out["power_stderr_from_gamma_0"] = float(np.sqrt(1 / np.sum(weights * (x - xm) ** 2)))
    return out


SPEED_TOLERANCE = 0.2


def steady_state_fit(summary: dict, folder, tolerance: float = SPEED_TOLERANCE) -> dict:
    """Gamma_0 refitted over the levels whose crack ran at a constant speed through the
    steady window: a level the run called steady whose speed over the window's far half
    differs from that over its near half by more than tolerance (measure.speed_change) is
    set aside as not_steady. On this model's rising R-curve a slowing crack has not
    reached steady state, and its v does not belong to the quasi-static G(v).

    Returns the fit (measure.fracture_energy_fit) with levels: G, v, speed_change, status."""
    from pathlib import Path

    from . import measure
    from .plots import read_history

    levels = []
    for level in summary["levels"]:
        level = dict(level)
        vel = level.get("velocity_fit") or {}
        change = vel.get("speed_change")
        history = Path(folder) / level.get("folder", "") / "history.csv"
        if change is None and level.get("status") == "steady" and history.is_file():
            columns = read_history(history)
            change = measure.speed_change(columns["t"], columns["tip"], vel["window"])
        if level.get("status") == "steady" and change is not None \
                and abs(change - 1.0) > tolerance:
            level["status"] = "not_steady"
        level["speed_change"] = change
        levels.append(level)
    fit = measure.fracture_energy_fit(levels)
    fit["levels"] = [{"G": lv["G"], "v": lv.get("v"), "speed_change": lv["speed_change"],
                      "status": lv["status"]} for lv in levels]
    return fit


def sweep_report(sweep_json, speed_tolerance: float = SPEED_TOLERANCE) -> dict:
    """From a dn_gamma_whys sweep.json: per point W_hys, theta_T, Gamma_0, process zone and
    the Budiansky-Hutchinson height; the toughening against the point without a 1st
    network (first_network_modulus below 1e-6), and the power fit of Gamma_0 on W_hys.

    Gamma_0 here is steady_state_fit's (levels at a constant speed only, within
    speed_tolerance); the run's own fit is kept as gamma_0_run."""
    import json
    from pathlib import Path

    from .scenes.dn_uniaxial import UniaxialLoading, curve

    sweep = json.loads(Path(sweep_json).read_text())
    base = Path(sweep_json).parent
    rows, second = [], None
    for row in sweep["points"]:
        folder = base / row["folder"] if row.get("folder") else None
        summary = (json.loads((folder / "summary.json").read_text())
                   if folder and (folder / "summary.json").is_file() else None)
        if summary is None:
            continue
        material = DNGel.model_validate({k: v for k, v in summary["case"]["material"].items()
                                         if k in DNGel.model_fields})
        dn = summary.get("dn_gel", {})
        steady = steady_state_fit(summary, folder, speed_tolerance)
        entry = {"point": row["point"], "values": row["values"],
                 "gamma_0": steady.get("gamma_0"), "gamma_0_stderr": steady.get("gamma_0_stderr"),
                 "gamma_0_run": summary.get("gamma_0"), "levels": steady["levels"],
                 "process_zone_height": dn.get("process_zone_height"),
                 "budiansky_hutchinson_height": dn.get("budiansky_hutchinson", {}).get("height")}
        if material.first_network_modulus < 1e-6:
            second = entry
            entry["role"] = "second network alone"
        else:
            uni = curve(material, UniaxialLoading())
            entry.update(W_hys=hysteresis_energy(material), theta_T=uni["theta_T"],
                         theta_T_over_theta_e=uni["theta_T_over_theta_e"])
        rows.append(entry)
    fitted = [r for r in rows if r.get("W_hys") and r["gamma_0"]]
    report = {"speed_tolerance": speed_tolerance, "points": rows,
              "gamma_second_network": second["gamma_0"] if second else None}
    if report["gamma_second_network"]:
        for r in rows:
            if r.get("W_hys") and r["gamma_0"]:
                r["toughening"] = r["gamma_0"] / report["gamma_second_network"]
    report["fit"] = (power_fit([r["W_hys"] for r in fitted], [r["gamma_0"] for r in fitted],
                               [r["gamma_0_stderr"] for r in fitted])
                     if len({r["W_hys"] for r in fitted}) >= 2 else
                     {"status": "fewer than two points with a Gamma_0"})
    return report


def main(argv=None) -> int:
    """python -m softfoam_app.dn_model SWEEP_FOLDER: the Gamma-W_hys report of a sweep."""
    import argparse
    import json
    from pathlib import Path

    parser = argparse.ArgumentParser(prog="python -m softfoam_app.dn_model")
    parser.add_argument("sweep", help="results folder of a dn_gamma_whys sweep (or its sweep.json)")
    parser.add_argument("--speed-tolerance", type=float, default=SPEED_TOLERANCE,
                        help="a steady level's crack speed may change by this fraction from "
                             "the near to the far half of the steady window (default "
                             f"{SPEED_TOLERANCE}; inf keeps every level the run fitted)")
    args = parser.parse_args(argv)
    path = Path(args.sweep)
    path = path / "sweep.json" if path.is_dir() else path
    report = sweep_report(path, args.speed_tolerance)
    text = json.dumps(report, indent=2)
    (path.parent / "gamma_whys.json").write_text(text + "\n")
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
