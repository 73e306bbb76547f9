"""The bordered Newton solve of the steady crack, and the continuation in v (or G).

Unknowns: the state w (u, p, phi) and one parameter mu, either the stretch of the top
edge (speed given) or the speed v (G given). The extra equation pins the tip:
phi(tip node) = tip_level. Each Newton iteration factorises the Jacobian J once and
solves twice,

    J a = -R,   J z = -dR/dmu,   then  dmu = (level - phi_tip - a_tip) / z_tip,
    dw = a + dmu z,

the Schur complement of the bordered system [[J, dR/dmu], [e_tip^T, 0]]. dR/dstretch is
the lifting of a unit rise of the top edge; dR/dv the streamwise form (exact for
Galerkin, whose residual is linear in v; SUPG's tau(v) is left out of the border, so G
given with SUPG converges linearly).

Starting a speed without a converged neighbour (the first one, or one whose direct solve
failed): a moving-frame transient, Newton on each pseudo-time step of (1/m) dphi/dtau
with the tip held by the same border, the step growing until it is dropped.
"""

from __future__ import annotations

import os
import time

import numpy as np
from dolfinx.fem import petsc as fem_petsc
from petsc4py import PETSc

from softfoam_app.errors import SolverError
from softfoam_app.materials.closed_form import (
    bulk_fracture_energy,
    stretch_for_energy,
    uniaxial_state,
)

LINE_SEARCH_HALVINGS = 6
STEP_TOLERANCE = 1e-10
ACTIVE_TOLERANCE = 1e-10
RAMP_PSEUDO_TIME = 1e-4
# The start fails fast: a ramp step or pseudo-time step that converges does so in 2-5
# Newton iterations, and one that does not is cut (halved, quartered) after these many,
# not after max_iterations; 4 ramp steps, not 20 (the bulk strip at h = 0.25-0.125 r:
# 116 Newton iterations for the three starts at v = 0.3, against 185; the same states).
RAMP_STEPS = 4
RAMP_ITERATIONS = 8
PSEUDO_STEP_ITERATIONS = 10
MAX_PARAMETER_STEP = 0.1
GUESS_PHI_FLOOR = 0.02
DEBUG = bool(os.environ.get("SOFTFOAM_STEADY_DEBUG"))


class NoSteadyState(SolverError):
    """No steady crack at the asked speed or G (solver-level)."""


class BorderedNewton:
    def __init__(self, model):
        self.model = model
        comm = model.mesh.comm
        self.A = fem_petsc.create_matrix(model.jacobian)
        self.B = fem_petsc.create_matrix(model.jacobian)
        self.b = fem_petsc.create_vector(model.W)
        self.rhs = self.b.duplicate()
        self.a = self.b.duplicate()
        self.z = self.b.duplicate()
        self.ksp = PETSc.KSP().create(comm)
        self.ksp.setType("preonly")
        pc = self.ksp.getPC()
        pc.setType("lu")
        pc.setFactorSolverType("mumps")
        self.x = model.w.x.petsc_vec
        self.mode = model.case.steady.mode
        self.stats = {"newton_iterations": 0, "factorisations": 0, "residual_evaluations": 0}
        # 0 <= phi <= 1 (g(phi) < 0 below 0 would make broken material a negative spring):
        # an active-set Newton, the bound dofs held where the residual pushes them out.
        n_owned = self.b.getLocalSize()
        self.lower = np.full(n_owned, -np.inf)
        self.upper = np.full(n_owned, np.inf)
        self.lower[model.base.phi_owned] = 0.0
        self.upper[model.base.phi_owned] = 1.0
        self.free = np.ones(n_owned, dtype=bool)
        self.A.setOption(PETSc.Mat.Option.KEEP_NONZERO_PATTERN, True)
        # Fix A's pattern to the whole Jacobian's (the rate part's facet couplings too):
        # A holds the static part first, and its assembly would squeeze out the rest.
        fem_petsc.assemble_matrix(self.A, model.jacobian)
        self.A.assemble()
        self.start_row = self.A.getOwnershipRange()[0]
        self.phi_rows = model.base.phi_owned
        self.mask = self.b.duplicate()
        self.scratch = self.b.duplicate()
        self.bc_rows = np.unique(
            np.concatenate([bc.dof_indices()[0][: bc.dof_indices()[1]] for bc in model.bcs])
        )
        self.driven = np.ones(n_owned)
        self.smoothing = model.case.steady.irreversibility_smoothing
        # homotopy from the smooth equation (0) to the irreversible one (1)
        self.theta = 1.0

    # ------------------------------------------------------------------ parameter
    def get_parameter(self) -> float:
        return self.stretch if self.mode == "speed" else float(self.model.v.value)

    def set_parameter(self, value: float) -> None:
        if self.mode == "speed":
            self.stretch = value
            self.model.set_stretch(value)
        else:
            self.model.v.value = value
        self.model.apply_bcs()

    # ------------------------------------------------------------------ assembly
    def _assemble(self, vec, form, bcs, lifted: bool) -> None:
        m = self.model
        with vec.localForm() as local:
            local.set(0.0)
        fem_petsc.assemble_vector(vec, form)
        if lifted:
            fem_petsc.apply_lifting(vec, [m.static_jacobian], [bcs], x0=[self.x], alpha=-1.0)
        vec.ghostUpdate(PETSc.InsertMode.ADD, PETSc.ScatterMode.REVERSE)
        fem_petsc.set_bc(vec, bcs, self.x, -1.0 if lifted else 0.0)

    def residual_norm(self) -> float:
        """b = rate + static, with static's phase rows <.>_+ where irreversible (the mask
        self.driven: the phase rows where it is positive, and every other row)."""
        m = self.model
        self._assemble(self.b, m.static, m.bcs, lifted=True)
        self._assemble(self.scratch, m.rate, m.bcs, lifted=False)
        static = self.b.getArray()
        self.driven = np.ones(static.size)
        if m.irreversible:
            # <x>_+ smoothed, (x + sqrt(x^2 + e^2))/2, so that Newton sees a derivative
            # (between 0 and 1) instead of a switch that makes it cycle
            rows = self.phi_rows[~np.isin(self.phi_rows, self.bc_rows)]
            x = static[rows]
            root = np.sqrt(x * x + self.smoothing**2)
            theta = self.theta
            static[rows] = theta * 0.5 * (x + root) + (1 - theta) * x
            self.driven[rows] = theta * 0.5 * (1 + x / root) + (1 - theta)
        del static
        self.b.axpy(1.0, self.scratch)
        self.stats["residual_evaluations"] += 1
        xa, f = self.x.getArray(readonly=True), self.b.getArray(readonly=True)
        # vinewtonrsls's rule: a dof is active at a bound that its Newton step would cross
        self.free = ((xa > self.lower + ACTIVE_TOLERANCE) | (f < 0.0)) & (
            (xa < self.upper - ACTIVE_TOLERANCE) | (f > 0.0)
        )
        free_f = f[self.free]  # not np.dot: its BLAS threads spin on other ranks' cores
        local = float(np.sum(free_f * free_f))
        return float(np.sqrt(m.mesh.comm.allreduce(local)))

    def _project(self) -> None:
        xa = self.x.getArray()
        np.clip(xa, self.lower, self.upper, out=xa)
        del xa
        self.x.ghostUpdate(PETSc.InsertMode.INSERT, PETSc.ScatterMode.FORWARD)

    def _hold_active(self, vec) -> None:
        arr = vec.getArray()
        arr[~self.free] = 0.0
        del arr

    def _jacobian(self) -> None:
        m = self.model
        self.A.zeroEntries()
        if not m.irreversible:
            # one assembly of the whole Jacobian (the split below is for the mask)
            fem_petsc.assemble_matrix(self.A, m.jacobian, bcs=m.bcs, diag=1.0)
            self.A.assemble()
            self._finish_jacobian()
            return
        fem_petsc.assemble_matrix(self.A, m.static_jacobian, bcs=m.bcs, diag=1.0)
        self.A.assemble()
        self.mask.getArray()[:] = self.driven
        self.A.diagonalScale(L=self.mask)
        self.B.zeroEntries()
        fem_petsc.assemble_matrix(self.B, m.rate_jacobian, bcs=m.bcs, diag=0.0)
        self.B.assemble()
        self.A.axpy(1.0, self.B, structure=PETSc.Mat.Structure.SUBSET_NONZERO_PATTERN)
        self._finish_jacobian()

    def _finish_jacobian(self) -> None:
        """Hold the active bounds and hand A to the solver."""
        active = np.nonzero(~self.free)[0].astype(PETSc.IntType) + self.start_row
        self.A.zeroRowsColumns(active, diag=1.0)
        self.ksp.setOperators(self.A)
        self.stats["factorisations"] += 1

    def _border(self) -> None:
        """rhs = -dR/dmu (bc rows: the change of the boundary values per unit mu)."""
        m = self.model
        with self.rhs.localForm() as local:
            local.set(0.0)
        if self.mode == "speed":
            fem_petsc.apply_lifting(self.rhs, [m.static_jacobian], [m.unit_bcs], alpha=1.0)
            self.rhs.ghostUpdate(PETSc.InsertMode.ADD, PETSc.ScatterMode.REVERSE)
            arr = self.rhs.getArray()
            arr *= self.driven
            del arr
            lifted = self.rhs.duplicate()
            with lifted.localForm() as local:
                local.set(0.0)
            fem_petsc.apply_lifting(lifted, [m.rate_jacobian], [m.unit_bcs], alpha=1.0)
            lifted.ghostUpdate(PETSc.InsertMode.ADD, PETSc.ScatterMode.REVERSE)
            self.rhs.axpy(1.0, lifted)
            lifted.destroy()
            fem_petsc.set_bc(self.rhs, m.unit_bcs)
        else:
            fem_petsc.assemble_vector(self.rhs, m.streamwise_form)
            self.rhs.ghostUpdate(PETSc.InsertMode.ADD, PETSc.ScatterMode.REVERSE)
            self.rhs.scale(-1.0)
            fem_petsc.set_bc(self.rhs, m.bcs, self.x, 0.0)

    # ------------------------------------------------------------------ solve
    def _linear_solve(self, rhs, out) -> bool:
        """A failed factorisation (a singular matrix) is a failed Newton solve."""
        try:
            self.ksp.solve(rhs, out)
        except PETSc.Error:
            self.ksp.reset()
            self.ksp.setOperators(self.A)
            return False
        return self.ksp.getConvergedReason() > 0

    def solve(
        self, bordered: bool = True, max_iterations: int | None = None
    ) -> tuple[bool, int, float]:
        """Newton from the current state: (converged, iterations, final residual norm)."""
        m, cfg = self.model, self.model.case.steady
        max_iterations = max_iterations or cfg.max_iterations
        level = cfg.tip_level
        norm = self.residual_norm()
        tip_error = abs(m.tip_value(m.w.x.array) - level) if bordered else 0.0
        first = max(norm, 1e-300)
        its = 0
        while True:
            if not np.isfinite(norm):
                return False, its, norm
            if (norm <= cfg.atol or norm <= cfg.rtol * first) and tip_error < 1e-10:
                return True, its, norm
            if its >= max_iterations:
                return False, its, norm
            self._jacobian()
            self.b.scale(-1.0)
            self._hold_active(self.b)
            if not self._linear_solve(self.b, self.a):
                return False, its, norm
            dmu = 0.0
            if bordered:
                self._border()
                self._hold_active(self.rhs)
                if not self._linear_solve(self.rhs, self.z):
                    return False, its, norm
                self.z.ghostUpdate(PETSc.InsertMode.INSERT, PETSc.ScatterMode.FORWARD)
                self.a.ghostUpdate(PETSc.InsertMode.INSERT, PETSc.ScatterMode.FORWARD)
                phi_tip = m.tip_value(m.w.x.array)
                z_tip = m.tip_value(self.z.array_r)
                a_tip = m.tip_value(self.a.array_r)
                if abs(z_tip) < 1e-300:
                    return False, its, norm
                dmu = (level - phi_tip - a_tip) / z_tip
                if DEBUG:
                    print(f"      tip {phi_tip:.4f} a {a_tip:.3e} z {z_tip:.3e} dmu {dmu:.3e}")
                # a trust region on the parameter: a tip far off its level has a small
                # sensitivity z_tip, and the step it asks for is no guide
                limit = MAX_PARAMETER_STEP * abs(
                    self.get_parameter() - (1.0 if self.mode == "speed" else 0.0)
                )
                if abs(dmu) > limit:
                    dmu = float(np.sign(dmu)) * limit
                self.a.axpy(dmu, self.z)
            # An update at round-off of the state: converged (the residual is at its floor).
            if (
                self.a.norm(PETSc.NormType.NORM_INFINITY) < STEP_TOLERANCE
                and abs(dmu) < STEP_TOLERANCE
                and norm <= 1e-4 * first
            ):
                return True, its, norm
            its += 1
            self.stats["newton_iterations"] += 1
            # Backtracking on the residual norm (the tip equation is linear: kept exact).
            x0 = self.x.copy()
            mu0 = self.get_parameter() if bordered else None
            step = 1.0
            for _ in range(LINE_SEARCH_HALVINGS + 1):
                self.x.waxpy(step, self.a, x0)
                self._project()
                if bordered:
                    self.set_parameter(mu0 + step * dmu)
                trial = self.residual_norm()
                if (
                    np.isfinite(trial)
                    and trial < max(norm, cfg.atol) * (1 - 1e-4 * step)
                    or step < 0.5**LINE_SEARCH_HALVINGS
                ):
                    break
                step /= 2
            x0.destroy()
            norm = trial
            if DEBUG:
                print(
                    f"    newton {its}: |R| = {norm:.3e}, step {step:g}, mu = "
                    f"{self.get_parameter():.6g} phi in [{m.w.x.array[m.base.phi_dofs].min():.3g}, "
                    f"{m.w.x.array[m.base.phi_dofs].max():.4g}]",
                    flush=True,
                )
            tip_error = abs(m.tip_value(m.w.x.array) - level) if bordered else 0.0

    def pseudo_transient(self, bordered: bool = True, initial: float | None = None) -> dict:
        """Moving-frame transient to the steady state (pseudo-time steps, growing)."""
        m, cfg = self.model, self.model.case.steady
        dtau = initial or cfg.pseudo_time_initial
        steps = failed = its_total = 0
        while steps < cfg.pseudo_time_steps:
            m.w_prev.x.array[:] = m.w.x.array
            saved, mu = m.w.x.array.copy(), self.get_parameter()
            final = dtau > 1e4
            m.inv_dtau.value = 0.0 if final else 1.0 / dtau
            ok, its, _ = self.solve(
                bordered, max_iterations=None if final else PSEUDO_STEP_ITERATIONS
            )
            its_total += its
            steps += 1
            if ok and final:
                return {
                    "pseudo_time_steps": steps,
                    "pseudo_time_rejected": failed,
                    "newton_iterations": its_total,
                    "converged": True,
                }
            if ok:
                dtau *= cfg.pseudo_time_growth if its <= 6 else 1.0
            else:
                failed += 1
                m.w.x.array[:] = saved
                m.w.x.scatter_forward()
                self.set_parameter(mu)
                dtau /= 4
                if dtau < 1e-6:
                    break
        m.inv_dtau.value = 0.0
        return {
            "pseudo_time_steps": steps,
            "pseudo_time_rejected": failed,
            "newton_iterations": its_total,
            "converged": False,
        }


# ---------------------------------------------------------------------------- guesses
def wake_profile(y, kappa: float, Wc: float):
    """The 1D crack profile phi(|y|) (phi(0) = 0), from kappa/2 phi'^2 = (1 - g) Wc."""
    phi = np.linspace(0.0, 0.999999, 4001)
    g = 4 * phi**3 - 3 * phi**4
    slope = np.sqrt(2 * Wc * (1 - g) / kappa)
    ys = np.concatenate([[0.0], np.cumsum(np.diff(phi) * 2 / (slope[1:] + slope[:-1]))])
    return np.interp(np.abs(y), ys, phi, right=1.0)


def initial_state(model, stretch: float) -> None:
    """A broken wake behind the tip, intact ahead, the strip in uniaxial tension."""
    case = model.case
    mat, geo = case.material, case.geometry
    V_phi, phi_map = model.W.sub(model.fields["phi"]).collapse()
    xy = V_phi.tabulate_dof_coordinates()
    tip = model.tip_x
    blend = 0.5 * (1 - np.tanh((xy[:, 0] - tip) / 1.5))
    # the tanh blend puts tip_level at the tip node
    # The first row of band cells broken through (their nodes at the floor): the wake's
    # opening then has a soft row of cells to go into while the guess is relaxed.
    shifted = np.maximum(np.abs(xy[:, 1]) - case.mesh.size_band, 0.0)
    profile = np.maximum(
        wake_profile(shifted, mat.kappa, mat.fracture_energy_density), GUESS_PHI_FLOOR
    )
    phi = 1 - (1 - profile) * blend
    arr = model.w.x.array
    arr[:] = 0.0
    arr[np.asarray(phi_map)] = phi
    V_u, u_map = model.W.sub(model.fields["u"]).collapse()
    u_map = np.asarray(u_map).reshape(-1, 2)
    uxy = V_u.tabulate_dof_coordinates()[: u_map.shape[0]]
    lateral = uniaxial_state(stretch, mat.shear_modulus, mat.bulk_modulus)["lateral_stretch"]
    arr[u_map[:, 0]] = (lateral - 1) * (uxy[:, 0] - geo.length)
    arr[u_map[:, 1]] = (stretch - 1) * uxy[:, 1]
    model.set_stretch(stretch)
    model.apply_bcs()


def guess_stretch(case, v: float) -> float:
    mat, steady = case.material, case.steady
    gamma = bulk_fracture_energy(mat.fracture_energy_density, mat.kappa) * mat.intrinsic_length
    G = steady.initial_G or 1.25 * gamma * (1 + 0.2 * v)
    return stretch_for_energy(G / case.geometry.height, mat.shear_modulus, mat.bulk_modulus)


def start(
    newton: BorderedNewton,
    v: float,
    stretch: float,
    ramp_steps: int = RAMP_STEPS,
    ramp_iterations: int = RAMP_ITERATIONS,
) -> dict:
    """First state: the guess, its mechanics relaxed at fixed phi (the stretch ramped from
    the uniaxial guess), then the moving-frame transient with the tip held."""
    model = newton.model
    t0 = time.perf_counter()
    model.v.value = v
    newton.stretch = stretch
    initial_state(model, stretch)
    # The stretch ramped from 1 at (almost) frozen phi (a large pseudo-time weight, no
    # streamwise terms), the displacement scaled as the predictor; a failed step halved.
    u_dofs = np.setdiff1d(np.arange(model.w.x.array.size), model.base.phi_dofs)
    model.w.x.array[u_dofs] = 0.0
    model.inv_dtau.value = 1.0 / RAMP_PSEUDO_TIME
    model.v.value = 0.0
    ramp, done, step = 0, 1.0, (stretch - 1.0) / ramp_steps
    while done < stretch - 1e-12:
        target = min(done + step, stretch)
        saved = model.w.x.array.copy()
        model.w_prev.x.array[:] = saved
        if done > 1.0:
            model.w.x.array[u_dofs] *= (target - 1.0) / (done - 1.0)
        model.set_stretch(target)
        model.apply_bcs()
        ok, its, _ = newton.solve(bordered=False, max_iterations=ramp_iterations)
        ramp += its
        if ok:
            done = target
            step *= 1.5 if its <= 5 else 1.0
            continue
        model.w.x.array[:] = saved
        step /= 2
        if step < (stretch - 1.0) / (64 * ramp_steps):
            raise NoSteadyState(
                f"steady: the starting guess did not reach mechanical "
                f"equilibrium at stretch {target:.4g} ({ramp} Newton iterations)"
            )
    newton.stretch = stretch
    model.v.value = v
    model.w_prev.x.array[:] = model.w.x.array
    model.inv_dtau.value = 0.0
    info = newton.pseudo_transient(bordered=True)
    info["start_mechanics_iterations"] = ramp
    info["seconds"] = time.perf_counter() - t0
    return info
