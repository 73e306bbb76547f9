"""Implicit time stepping of the foam model: SNES VI, bounds, adaptive steps, failures.

Each step solves the fully coupled (u, p, phi) system with backward Euler in the rates
(or variable-step BDF2 through the last two accepted states, solver.time_scheme bdf2) and
0 <= phi <= phi_n as SNES variable bounds (vinewtonrsls; or the same active-set Newton
on a matrix of fixed sparsity, solver.active_set fixed_pattern, whose systems
solver.linear_solver lagged_lu solves by GMRES on a kept factorisation; or on
vinewtonrsls's reduced matrix kept while the active set holds, reduced_kept), starting from the
last accepted state carried on at its rate (solver.predictor linear) or from that state
itself (constant). Step control:
- a step whose SNES fails is rejected and retried at a quarter of its size;
- a converged step whose largest nodal drop of phi exceeds twice damage_increment is
  rejected and retried at the size that would have met the target;
- otherwise it is accepted and the next size is chosen from the two targets (Newton
  iterations and phi drop), at most doubling and not below half, and, with
  solver.error_tolerance, from phi's local error estimate (converged phi against the
  linear extrapolation of the last two states), down to a tenth;
- every step tried is logged (attempts, written to the level's steps.csv);
- a failed size caps the following steps at 0.7 of it, the cap growing 5 % a step;
- below dt_min the level stops cleanly and reports why.

Strategies (solver.strategy): monolithic, one bound-constrained Newton solve of the whole
state a step; staggered alternate minimisation, which solves the same residual twice per
alternation, once with phi held (lower = upper bound = its current value) and once with u
and p held, until phi moves by less than staggered_tolerance. Holding a block through its
bounds keeps one SNES, one matrix layout and the same LU: the reduced-space VI drops held
dofs from the linear system, so each half solves only the free block, and assembles only
that block's Jacobian (model.block_jacobian, where the model has one).

Failure detection after each accepted step (listed in the level's solver.failures, logged,
and, as solver.on_failure says, ending the level as solver_failed with the reason):
phi rising anywhere (model.max_healing), a pressure checkerboard
(model.pressure_oscillation above solver.checkerboard_bound), staggered alternations
exhausted. Non-finite states count as failed steps; steps below dt_min end the level.

A model other than StripModel plugs in with the same attributes (w, w_old, dt, bcs,
residual, jacobian, set_time, max_damage_increment) and, optionally, set_bounds(lower,
upper) for its own phase-field bounds, accept_step() to update history variables, and
max_healing() / pressure_oscillation() for the failure checks it supports.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
from dolfinx import fem
from dolfinx.fem import petsc as fem_petsc
from mpi4py import MPI
from petsc4py import PETSc

from softfoam_app import log
from softfoam_app.models.base import StripModel
from softfoam_app.models.kernels import JIT_OPTIONS
from softfoam_app.solve.assembly import (
    holds_bcs,
    use_csr_jacobian,
    use_lifting_free_residual,
)

UNBOUNDED = 1.0e20
# vinewtonrsls's distance from a bound within which a dof counts as on it, and PETSc's
# default step tolerance (snes_stol): solver.active_set fixed_pattern uses the same.
ACTIVE_TOLERANCE = 1.0e-8
STEP_TOLERANCE = 1.0e-8
# A step size that failed is likely to fail again soon (the next ligament or node snaps
# through the same way): cap later steps below it and lift the cap slowly.
CAP_AFTER_FAILURE = 0.7
CAP_RECOVERY = 1.05

DEFAULT_PETSC = {
    "snes_type": "vinewtonrsls",
    "snes_linesearch_type": "basic",
    "ksp_type": "preonly",
    "pc_type": "lu",
    "pc_factor_mat_solver_type": "mumps",
    # AMF fill-reducing ordering: about 20 % less time per Newton iteration than MUMPS's
    # automatic choice on the bulk strip at 0.25 r (17.7k dofs), where the reduced VI
    # system is analysed afresh every iteration.
    "mat_mumps_icntl_7": 2,
    # No MUMPS scaling (its automatic choice scales rows and columns at every numeric
    # factorisation): 0.86x the LU time on the default honeycomb, 2.3-2.5 % fewer Newton
    # iterations on the bulk strip, the same steps and Gamma_0 (docs/results/mumps_scaling/).
    "mat_mumps_icntl_8": 0,
}
# Options of the MUMPS factor, created after SNES set-up: they must stay in the options
# database (NonlinearProblem removes the options it is given once the SNES has read them).
PERSISTENT_PREFIXES = ("mat_mumps_",)
# MUMPS's working space, ICNTL(14): its percentage over the analysis's estimate (MUMPS's
# default 20). A step whose first factorisation runs out of it (error -9, more delayed
# pivots than estimated: seen on the DN gel's u-p system at steps of 1e-4 and below, which
# a smaller step makes worse) is redone at double the percentage, up to this many percent.
MUMPS_WORKSPACE_DEFAULT = 20
MUMPS_WORKSPACE_MAX = 1280
# steps.csv: every step tried, from t with size dt; accepted and converged 1 or 0 (a
# converged step whose phi drop exceeded twice damage_increment is converged, not
# accepted); Newton iterations; the largest drop of phi at a node and the local error
# estimate (NaN where not measured: the drop of a failed solve, the estimate without
# solver.error_tolerance or before a rate exists).
ATTEMPT_COLUMNS = ("t", "dt", "accepted", "converged", "newton", "phi_drop", "error_estimate")
# A rise of phi larger than this over a step breaks irreversibility (the VI bounds keep it
# exactly 0; rounding of the projection stays far below).
HEALING_TOLERANCE = 1.0e-10


@dataclass
class Statistics:
    accepted: int = 0
    rejected_failed: int = 0
    rejected_damage: int = 0
    newton_iterations: int = 0
    linear_iterations: int = 0
    seconds: dict[str, float] = field(default_factory=lambda: {"solve": 0.0})
    linear_solves: int = 0  # one per Newton iteration, every sub-solve included
    alternate_iterations: int = 0  # staggered alternations (0 for monolithic)
    staggered_unconverged: int = 0  # steps accepted with alternations exhausted
    rejected_nonfinite: int = 0  # failed steps whose state held NaN or inf
    direct_solver: bool = True  # a (possibly lagged) LU factorisation is counted
    factorisations: int = 0  # numeric LU factorisations (one per solve unless lagged_lu)
    analyses: int = 0  # reduced_kept: submatrices extracted afresh (the solver's analyses)
    max_healing: float = 0.0  # largest rise of phi over an accepted step
    max_pressure_oscillation: float = 0.0  # largest checkerboard indicator seen
    mumps_workspace_percent: int | None = None  # ICNTL(14) once raised, else None
    failures: dict[str, dict] = field(default_factory=dict)

    def add_time(self, phase: str, seconds: float) -> None:
        self.seconds[phase] = self.seconds.get(phase, 0.0) + seconds

    def add_failure(self, kind: str, t: float, value: float, message: str) -> bool:
        """Count a detected failure; True the first time this kind is seen."""
        entry = self.failures.get(kind)
        if entry is None:
            self.failures[kind] = {"count": 1, "first_t": t, "worst": value, "message": message}
            return True
        entry["count"] += 1
        entry["worst"] = max(entry["worst"], value)
        return False

    def as_dict(self) -> dict:
        steps = max(self.accepted, 1)
        return {
            "accepted_steps": self.accepted,
            "rejected_steps": self.rejected_failed + self.rejected_damage,
            "rejected_not_converged": self.rejected_failed,
            "rejected_nonfinite": self.rejected_nonfinite,
            "rejected_damage_increment": self.rejected_damage,
            "newton_iterations": self.newton_iterations,
            "linear_iterations": self.linear_iterations,
            "newton_per_accepted_step": self.newton_iterations / steps,
            "linear_solves": self.linear_solves,
            "lu_factorisations": self.factorisations if self.direct_solver else None,
            "reduced_kept_analyses": self.analyses,
            "linear_solves_per_accepted_step": self.linear_solves / steps,
            "alternate_iterations": self.alternate_iterations,
            "alternate_iterations_per_accepted_step": self.alternate_iterations / steps,
            "staggered_unconverged_steps": self.staggered_unconverged,
            "max_healing": self.max_healing,
            "max_pressure_oscillation": self.max_pressure_oscillation,
            "mumps_workspace_percent": self.mumps_workspace_percent,
            "failures": {k: dict(v) for k, v in self.failures.items()},
            "seconds": dict(self.seconds),
        }


SHIFT_STEP = 1 / 8  # the step after a treadmill's shift, as a fraction of the one before


class TimeIntegrator:
    def __init__(self, model: StripModel, prefix: str = "softfoam_"):
        self.model = model
        solver = model.case.solver
        options = dict(DEFAULT_PETSC)
        options.update(
            {
                "snes_rtol": solver.rtol,
                "snes_atol": solver.atol,
                "snes_max_it": solver.max_iterations,
                "snes_error_if_not_converged": False,
            }
        )
        options.update(solver.petsc_options)
        database = PETSc.Options()
        for key in [k for k in options if k.startswith(PERSISTENT_PREFIXES)]:
            database[f"{prefix}{key}"] = options.pop(key)
        self.prefix = prefix
        if "mat_mumps_icntl_14" not in solver.petsc_options:  # not raised by an earlier run
            database.delValue(f"{prefix}mat_mumps_icntl_14")
        self.problem = fem_petsc.NonlinearProblem(
            model.residual,
            model.w,
            bcs=model.bcs,
            J=model.jacobian,
            petsc_options_prefix=prefix,
            petsc_options=options,
            jit_options=JIT_OPTIONS,
        )
        self.snes = self.problem.solver
        self.jacobian = use_csr_jacobian(self.problem, model.bcs)
        self.residual = use_lifting_free_residual(self.problem, model.bcs)
        # Staggered halves assemble only the block they solve (same pattern, fewer terms).
        self.block_jacobians = None
        if solver.strategy == "staggered" and hasattr(model, "block_jacobian"):
            self.block_jacobians = {
                free: fem.form(model.block_jacobian(free), jit_options=JIT_OPTIONS)
                for free in ("mechanics", "phi")
            }
        self.lower = self.problem.x.duplicate()
        self.upper = self.problem.x.duplicate()
        self.fixed_pattern = solver.active_set == "fixed_pattern"
        self.own_newton = solver.active_set in ("fixed_pattern", "reduced_kept")
        self.lagged = solver.linear_solver == "lagged_lu"
        self.direct = self.lagged or (
            options.get("ksp_type") == "preonly" and options.get("pc_type") in ("lu", "cholesky")
        )
        if self.fixed_pattern:
            # Zeroed rows and columns keep their entries: the pattern never changes.
            self.problem.A.setOption(PETSc.Mat.Option.KEEP_NONZERO_PATTERN, True)
        if self.own_newton:
            self._dx = self.problem.x.duplicate()
            self._rhs = self.problem.x.duplicate()
            self.ksp = (
                self._lagged_ksp(model.mesh.comm, prefix, options, solver)
                if self.lagged
                else self.snes.getKSP()
            )  # from the same options
            self._kept = None  # lagged_lu: the matrix whose factorisation is kept
            # reduced_kept: the free dofs' submatrix, its index set and vectors, kept
            # while the free set does not change (so MUMPS keeps its analysis).
            self._free_set = None
        n_owned = self.lower.getLocalSize()
        mechanics = np.ones(n_owned, dtype=bool)
        mechanics[model.phi_owned] = False
        self.mechanics_owned = np.nonzero(mechanics)[0]  # u (and p): held in phi's half
        # (w_n - w_n-1) / dt_n of the last accepted step: the linear predictor's rate (and
        # BDF2's, where the model's residual reads it).
        self.rate = model.rate if hasattr(model, "rate") else fem.Function(model.W, name="rate")
        self.bdf2 = solver.time_scheme == "bdf2"
        if self.bdf2 and not hasattr(model, "bdf_a"):
            raise ValueError(f"{type(model).__name__} has no BDF2 rate terms")
        self.reset()

    def reset(self) -> None:
        """Start a new simulation: initial step size, no cap, fresh statistics."""
        self.dt = self.model.case.solver.dt_initial
        self.dt_cap = np.inf
        self.dt_last = None  # the last accepted step (BDF2's second point), none yet
        self.error = None  # its local error estimate (solver.error_tolerance)
        self.attempts = {name: [] for name in ATTEMPT_COLUMNS}  # every step tried
        self.stats = Statistics(direct_solver=self.direct)
        self._unconverged_change = None
        self._refactorise = True  # lagged_lu: the next solve starts from a fresh LU
        self._after_shift = None  # the step size before a treadmill's shift
        self.rate.x.array[:] = 0.0

    def _predict(self, dt: float) -> None:
        """Newton's starting guess for a step of size dt from w_old (solver.predictor)."""
        model = self.model
        model.w.x.array[:] = model.w_old.x.array
        if model.case.solver.predictor == "linear":
            model.w.x.array[:] += dt * self.rate.x.array

    def _attempt(
        self,
        t: float,
        dt: float,
        accepted: int,
        converged: int,
        its: int,
        drop: float = np.nan,
        error: float | None = None,
    ) -> None:
        """Log one step tried (steps.csv): from t, of size dt, its outcome and measures."""
        for name, value in zip(
            ATTEMPT_COLUMNS,
            (t, dt, accepted, converged, its, drop, np.nan if error is None else error),
        ):
            self.attempts[name].append(value)

    def accept(self, dt: float) -> None:
        """Book a converged step of size dt from w_old to w as accepted: its local error
        estimate (where solver.error_tolerance is set and a rate exists), then the rate
        and step that the next step's predictor and BDF2 use."""
        model = self.model
        self.error = None
        if model.case.solver.error_tolerance is not None and self.dt_last is not None:
            self.error = self._local_error(dt)  # before the rate is replaced
        self.rate.x.array[:] = (model.w.x.array - model.w_old.x.array) / dt
        self.dt_last = dt

    def _local_error(self, dt: float) -> float:
        """The step's local error estimate: the largest nodal difference between the
        converged phi and phi_n + dt rate_n (the linear extrapolation, before the bounds),
        on every rank. It is (dt (dt + dt_n) / 2) phi'' to leading order."""
        model = self.model
        owned = model.phi_owned
        w, old = model.w.x.array, model.w_old.x.array
        local = (
            float(np.abs(w[owned] - old[owned] - dt * self.rate.x.array[owned]).max())
            if owned.size
            else 0.0
        )
        return model.mesh.comm.allreduce(local, op=_max())

    def _set_bounds(self, held=None) -> None:
        """Unbounded but for the phase field: model.set_bounds(lower, upper) where the
        model has one (arrays of the owned dofs), else 0 <= phi <= phi_n (phi <= 1 with
        solver.irreversibility off). held: owned dofs fixed at their current values."""
        model = self.model
        with self.lower.localForm() as lo, self.upper.localForm() as up:
            lo.set(-UNBOUNDED)
            up.set(UNBOUNDED)
        lo_arr, up_arr = self.lower.getArray(), self.upper.getArray()
        if hasattr(model, "set_bounds"):
            model.set_bounds(lo_arr, up_arr)
        else:
            owned = model.phi_owned
            lo_arr[owned] = 0.0
            if model.case.solver.irreversibility:
                up_arr[owned] = model.w_old.x.array[owned]
            else:
                up_arr[owned] = np.maximum(1.0, model.w_old.x.array[owned])
        if held is not None:
            lo_arr[held] = up_arr[held] = model.w.x.array[held]
        self.snes.setVariableBounds(self.lower, self.upper)

    def _solve(self) -> tuple[bool, int]:
        """One bound-constrained Newton solve from the current state and bounds:
        (converged, iterations)."""
        start = time.perf_counter()
        # Lift the residual only where the conditions' values have moved (assembly).
        self.residual.lift = not holds_bcs(self.model.w, self.model.bcs)
        if self.own_newton:
            ok, its, linear = self._own_newton()
        else:
            self.problem.solve()
            its = self.snes.getIterationNumber()
            ok = self.snes.getConvergedReason() > 0
            linear = self.snes.getLinearSolveIterations()
        self.stats.add_time("solve", time.perf_counter() - start)
        self.stats.newton_iterations += its
        self.stats.linear_solves += its
        self.stats.linear_iterations += linear
        if not self.lagged:
            self.stats.factorisations += its
        return ok, its

    @staticmethod
    def _lagged_ksp(comm, prefix: str, options: dict, cfg) -> PETSc.KSP:
        """solver.linear_solver lagged_lu: GMRES, right-preconditioned (so that its
        tolerance is on the true residual) by an LU factorisation that _linear_solve keeps,
        unrestarted up to 5 x lagged_lu_iterations iterations. The prefix lets the factor
        read the kept mat_mumps_ options."""
        most = 5 * cfg.lagged_lu_iterations
        ksp = PETSc.KSP().create(comm)
        ksp.setOptionsPrefix(prefix)
        ksp.setType("gmres")
        ksp.setPCSide(PETSc.PC.Side.RIGHT)
        ksp.setTolerances(rtol=cfg.lagged_lu_rtol, atol=0.0, max_it=most)
        ksp.setGMRESRestart(most)
        pc = ksp.getPC()
        pc.setType("lu")
        pc.setFactorSolverType(options.get("pc_factor_mat_solver_type", "mumps"))
        return ksp

    def _linear_solve(self, A: PETSc.Mat, rhs: PETSc.Vec, dx: PETSc.Vec) -> tuple[bool, int]:
        """Solve A dx = rhs for _own_newton (fixed_pattern): (converged, linear iterations).

        lu: the KSP of the SNES (preonly LU), a numeric factorisation of A every call.
        lagged_lu: GMRES on A preconditioned by the factorisation of a kept copy of an
        earlier A (same sparsity, so MUMPS reuses its analysis). The copy is refreshed
        before a solve when the previous one needed more than lagged_lu_iterations, and a
        solve that fails on a stale factorisation is redone on a fresh one."""
        ksp = self.ksp
        if not self.lagged:
            ksp.setOperators(A, A)
            ksp.solve(rhs, dx)
            return ksp.getConvergedReason() > 0, ksp.getIterationNumber()
        cfg = self.model.case.solver
        fresh, total = self._refactorise or self._kept is None, 0
        while True:
            if fresh:
                if self._kept is None:
                    self._kept = A.duplicate(copy=True)
                else:
                    A.copy(self._kept, structure=PETSc.Mat.Structure.SAME_NONZERO_PATTERN)
                self.stats.factorisations += 1
            ksp.getPC().setReusePreconditioner(not fresh)
            ksp.setOperators(A, self._kept)
            ksp.solve(rhs, dx)
            n = ksp.getIterationNumber()
            total += n
            if ksp.getConvergedReason() > 0:
                self._refactorise = n > cfg.lagged_lu_iterations
                return True, total
            if fresh:
                self._refactorise = True
                return False, total
            fresh = True

    def _own_newton(self) -> tuple[bool, int, int]:
        """solver.active_set fixed_pattern or reduced_kept: the reduced-space active-set
        Newton of vinewtonrsls (same active set, same step, same projection, same
        convergence tests) with its linear systems solved so that the direct solver's
        symbolic factorisation (ordering and analysis) is reused. fixed_pattern eliminates
        the active dofs in place, by zeroing their rows and columns and putting 1 on the
        diagonal: the matrix keeps its size and sparsity, so the analysis is done once.
        reduced_kept extracts the free dofs' submatrix as vinewtonrsls does, but keeps it
        (and so MUMPS's analysis) for as long as the free set stays the same, refilling its
        values each iteration (_reduced_solve).

        Returns (converged, Newton iterations, linear iterations)."""
        problem, snes, cfg = self.problem, self.snes, self.model.case.solver
        x, b, A, dx, rhs = problem.x, problem.b, problem.A, self._dx, self._rhs
        comm = self.model.mesh.comm
        fem_petsc.assign(self.model.w, x)
        x.pointwiseMax(x, self.lower)  # project the starting guess onto the bounds
        x.pointwiseMin(x, self.upper)
        lower, upper = self.lower.getArray(readonly=True), self.upper.getArray(readonly=True)
        start_row = A.getOwnershipRange()[0]
        its = linear = 0
        fnorm0 = snorm = 0.0
        ok = False
        while True:
            snes.computeFunction(x, b)
            xa, f = x.getArray(readonly=True), b.getArray(readonly=True)
            # vinewtonrsls's rule (SNESVIGetActiveSetIS): a dof is active at a bound that
            # the Newton step would cross; a dof with equal bounds always is.
            free = ((xa > lower + ACTIVE_TOLERANCE) | (f < 0.0)) & (
                (xa < upper - ACTIVE_TOLERANCE) | (f > 0.0)
            )
            # Not np.dot: numpy's BLAS threads would keep spinning on the cores that the
            # other ranks assemble on (a 2-rank Jacobian took twice as long).
            free_f = f[free]
            fnorm = np.sqrt(comm.allreduce(float(np.sum(free_f * free_f))))
            if not np.isfinite(fnorm):
                break
            if its == 0:
                fnorm0 = fnorm
            if fnorm <= cfg.atol or (
                its > 0 and (fnorm <= cfg.rtol * fnorm0 or snorm <= STEP_TOLERANCE * x.norm())
            ):
                ok = True
                break
            if its >= cfg.max_iterations:
                break
            snes.computeJacobian(x, A, A)
            if self.fixed_pattern:
                active = np.nonzero(~free)[0].astype(PETSc.IntType) + start_row
                A.zeroRowsColumns(active, diag=1.0)
                r = rhs.getArray()
                r[:] = -f
                r[~free] = 0.0
                del r
                solved, n = self._linear_solve(A, rhs, dx)
            else:
                solved, n = self._reduced_solve(A, free, f, dx, start_row)
            linear += n
            if not solved:  # as vinewtonrsls: a failed linear solve is no iteration
                break
            its += 1
            x.axpy(1.0, dx)
            x.pointwiseMax(x, self.lower)
            x.pointwiseMin(x, self.upper)
            snorm = dx.norm()
        x.ghostUpdate(PETSc.InsertMode.INSERT, PETSc.ScatterMode.FORWARD)
        fem_petsc.assign(x, self.model.w)
        return ok, its, linear

    def _reduced_solve(
        self, A: PETSc.Mat, free: np.ndarray, f: np.ndarray, dx: PETSc.Vec, start_row: int
    ) -> tuple[bool, int]:
        """reduced_kept: solve the free dofs' block of A dx = -f (dx = 0 on the active
        dofs), in a submatrix kept from the last solve where the free set is the same on
        every rank (its values refilled, so the LU factorisation reuses its analysis) and
        extracted afresh, with the solver reset, where it changed. Returns (converged,
        linear iterations)."""
        comm = self.model.mesh.comm
        kept = self._free_set
        same = kept is not None and np.array_equal(kept[0], free)
        same = comm.allreduce(same, op=_land())
        ksp = self.ksp
        if same:
            _, rows, sub, sub_x, sub_b = kept
            A.createSubMatrix(rows, rows, submat=sub)
        else:
            self._forget_factorisation()
            index = (np.nonzero(free)[0] + start_row).astype(PETSc.IntType)
            rows = PETSc.IS().createGeneral(index, comm=comm)
            sub = A.createSubMatrix(rows, rows)
            sub_x, sub_b = sub.createVecs()
            self._free_set = (free.copy(), rows, sub, sub_x, sub_b)
            self.stats.analyses += 1
        sub_b.getArray()[:] = -f[free]
        ksp.setOperators(sub, sub)
        ksp.solve(sub_b, sub_x)
        step = dx.getArray()
        step[:] = 0.0
        step[free] = sub_x.getArray(readonly=True)
        del step
        solved, its = ksp.getConvergedReason() > 0, ksp.getIterationNumber()
        if not solved:  # a failed factorisation is not reused: the next solve starts afresh
            self._forget_factorisation()
        return solved, its

    def _staggered(self) -> tuple[bool, int]:
        """Alternate (u, p) and phi solves until phi changes by < staggered_tolerance.

        Returns (converged, the most Newton iterations one half needed)."""
        model, cfg = self.model, self.model.case.solver
        comm = model.mesh.comm
        phi = model.phi_owned
        worst, change = 0, np.inf
        self._unconverged_change = None
        for _ in range(cfg.staggered_max_iterations):
            previous = model.w.x.array[phi].copy()
            for held, free in ((phi, "mechanics"), (self.mechanics_owned, "phi")):
                self._set_bounds(held)
                if self.block_jacobians:
                    self.jacobian.form = self.block_jacobians[free]
                ok, its = self._solve()
                worst = max(worst, its)
                if not ok:
                    return False, worst
            self.stats.alternate_iterations += 1
            local = float(np.abs(model.w.x.array[phi] - previous).max()) if phi.size else 0.0
            change = comm.allreduce(local, op=_max())
            if not np.isfinite(change):
                return False, worst
            if change < cfg.staggered_tolerance:
                return True, worst
        self._unconverged_change = change
        return True, worst

    def step(self, t: float, dt: float, stretch: float) -> tuple[bool, int]:
        """Try one step from t to t + dt. Returns (converged, Newton iterations)."""
        model = self.model
        model.dt.value = dt
        if self.bdf2:
            # Variable-step BDF2 through w_n-1, w_n (omega = dt / dt_n); backward Euler
            # for the first step of a level.
            omega = dt / self.dt_last if self.dt_last else 0.0
            model.bdf_a.value = (1 + 2 * omega) / (1 + omega)
            model.bdf_c.value = omega / (1 + omega)
        model.set_time(t + dt, stretch)
        if model.case.solver.strategy == "staggered":
            ok, its = self._staggered()
        else:
            self._set_bounds()
            ok, its = self._solve()
        comm = model.mesh.comm
        finite = bool(comm.allreduce(bool(np.isfinite(model.w.x.array).all()), op=_land()))
        if not finite:
            self.stats.rejected_nonfinite += 1
        return bool(comm.allreduce(ok, op=_land())) and finite, its

    def _check(self, t: float) -> None:
        """Failure detection on an accepted step (see the module docstring)."""
        model, cfg, stats = self.model, self.model.case.solver, self.stats
        found = []
        if hasattr(model, "max_healing"):
            rise = model.max_healing()
            stats.max_healing = max(stats.max_healing, rise)
            if rise > HEALING_TOLERANCE:
                found.append(
                    (
                        "phi_rising",
                        rise,
                        f"phi rose by {rise:.3g} at a node in the "
                        f"step to t = {t:.6g} (irreversibility broken)",
                    )
                )
        if hasattr(model, "pressure_oscillation"):
            indicator = model.pressure_oscillation()
            if indicator is not None:
                stats.max_pressure_oscillation = max(stats.max_pressure_oscillation, indicator)
                if indicator > cfg.checkerboard_bound:
                    found.append(
                        (
                            "pressure_checkerboard",
                            indicator,
                            f"pressure oscillation indicator {indicator:.3g} above "
                            f"solver.checkerboard_bound = {cfg.checkerboard_bound:g} "
                            f"at t = {t:.6g}",
                        )
                    )
        if self._unconverged_change is not None:
            stats.staggered_unconverged += 1
            change = self._unconverged_change
            found.append(
                (
                    "staggered_unconverged",
                    change,
                    f"staggered alternation stopped after {cfg.staggered_max_iterations} "
                    f"iterations with phi still changing by {change:.3g} (tolerance "
                    f"{cfg.staggered_tolerance:g}) at t = {t:.6g}",
                )
            )
            self._unconverged_change = None
        for kind, value, message in found:
            if stats.add_failure(kind, t, value, message):
                log.warn(message)
        stopping = [
            f
            for f in found
            if cfg.on_failure == "strict"
            or (cfg.on_failure == "stop" and f[0] != "pressure_checkerboard")
        ]
        if stopping:
            raise FailureDetected(t, self.dt, stopping[0][2])

    def advance(self, t: float, stretch: float, t_stop: float) -> tuple[float, float]:
        """Take one accepted step from t, not past t_stop. Returns (new t, dt taken).

        Raises StepTooSmall when the step would have to shrink below dt_min.
        """
        model = self.model
        cfg = model.case.solver
        model.w_old.x.array[:] = model.w.x.array
        while True:
            dt = min(self.dt, self.dt_cap, cfg.dt_max, t_stop - t)
            if dt < cfg.dt_min * (1 - 1e-12) and t_stop - t > cfg.dt_min:
                self.stats.add_failure(
                    "not_converged", t, self.dt, f"time step fell below dt_min at t = {t:.6g}"
                )
                raise StepTooSmall(t, self.dt)
            self._predict(dt)
            converged, its = self.step(t, dt, stretch)
            if not converged:
                self._attempt(t, dt, 0, 0, its)
                self.stats.rejected_failed += 1
                model.w.x.array[:] = model.w_old.x.array
                if its == 0 and self._raise_mumps_workspace(t):
                    # Short of space on the step's first factorisation, from the accepted
                    # state: the same step again with more. (Later in a Newton solve it
                    # comes with divergence, and the step is cut as for any other failure.)
                    continue
                self.dt = dt / 4
                self.dt_cap = CAP_AFTER_FAILURE * dt
                continue
            drop = model.max_damage_increment()
            target = cfg.damage_increment
            if drop > 2 * target:
                self._attempt(t, dt, 0, 1, its, drop)
                self.stats.rejected_damage += 1
                model.w.x.array[:] = model.w_old.x.array
                self.dt = dt * 0.9 * target / drop
                continue
            self.stats.accepted += 1
            self.accept(dt)
            self._attempt(t, dt, 1, 1, its, drop, self.error)
            if hasattr(model, "accept_step"):  # history variables follow accepted steps only
                model.accept_step()
            self._check(t + dt)
            self.dt_cap *= CAP_RECOVERY
            growth, _ = step_growth(cfg, its, drop, self.error)
            clipped = dt < self.dt  # by dt_max or t_stop: keep the controller's size
            if not clipped:
                self.dt = dt * growth
            elif growth < 1:
                self.dt = min(self.dt, dt * growth)
            self.dt = min(self.dt, cfg.dt_max)
            if self._after_shift is not None:
                self.dt = min(max(self.dt, self._after_shift), cfg.dt_max)
                self._after_shift = None
            return t + dt, dt

    def shifted(self) -> None:
        """The state was moved (a treadmill's shift): no kept factorisation or analysis
        stands for the new matrix, and the interpolated state is not quite in equilibrium:
        the next step is an eighth of the present one, the one after it the present one
        again (SHIFT_STEP)."""
        self._refactorise = True
        self._after_shift = self.dt
        self.dt = self.dt * SHIFT_STEP
        if self.own_newton:
            self._forget_factorisation()

    def _forget_factorisation(self) -> None:
        """fixed_pattern and reduced_kept: drop the kept factorisation (and reduced_kept's
        submatrix), so that the next solve analyses its matrix afresh."""
        if self._free_set is not None:
            for obj in self._free_set[1:]:
                obj.destroy()
            self._free_set = None
        self.ksp.reset()

    def _raise_mumps_workspace(self, t: float) -> bool:
        """After a solve that failed at its first factorisation: when MUMPS ran out of
        working space there on any rank, double ICNTL(14) for every later factorisation
        and say so (True); False otherwise, or once it is at MUMPS_WORKSPACE_MAX."""
        if not self.direct:
            return False
        ksp = self.ksp if self.own_newton else self.snes.getKSP()
        short = ksp.getPC().getFailedReason() == PETSc.PC.FailedReason.FACTOR_OUTMEMORY
        comm = self.model.mesh.comm
        if not comm.allreduce(bool(short), op=MPI.LOR):
            return False
        key = f"{self.prefix}mat_mumps_icntl_14"
        database = PETSc.Options()
        now = int(database.getInt(key, MUMPS_WORKSPACE_DEFAULT))
        if now >= MUMPS_WORKSPACE_MAX:
            return False
        database[key] = min(max(2 * now, 2 * MUMPS_WORKSPACE_DEFAULT), MUMPS_WORKSPACE_MAX)
        self.stats.mumps_workspace_percent = int(database.getInt(key))
        if self.own_newton:
            self._forget_factorisation()  # its analysis sized the space: analyse again
        log.info(
            f"t = {t:.6g}: MUMPS ran out of working space; its ICNTL(14) goes from "
            f"{now} to {self.stats.mumps_workspace_percent} % for the rest of the run"
        )
        return True


def step_growth(solver, its: int, drop: float, error: float | None) -> tuple[float, str]:
    """The factor by which an accepted step's size grows for the next step, and what set
    it: "newton" (Newton's iterations against solver.target_iterations) or "damage" (the
    step's largest phi drop against solver.damage_increment), both within a halving and a
    "doubling" (the most a step grows), or "error" (the local error estimate against
    solver.error_tolerance, down to a tenth). steps.csv logs its, drop and error of every
    step, so a finished level's step sizes can be traced to their limits
    (benchmarks/step_log.py)."""
    by_damage = 0.9 * solver.damage_increment / drop if drop > 0 else 2.0
    by_newton = (solver.target_iterations / max(its, 1)) ** 0.5
    growth = min(2.0, max(0.5, min(by_damage, by_newton)))
    limit = "doubling" if growth == 2.0 else "newton" if by_newton <= by_damage else "damage"
    if error and solver.error_tolerance is not None:
        by_error = max(0.1, 0.9 * (solver.error_tolerance / error) ** 0.5)
        if by_error < growth:
            return by_error, "error"
    return growth, limit


class StepTooSmall(Exception):
    def __init__(self, t: float, dt: float):
        super().__init__(f"time step fell below dt_min at t = {t:.6g} (last dt {dt:.3g})")
        self.t = t
        self.dt = dt


class FailureDetected(StepTooSmall):
    """A detected failure that ends the level (solver.on_failure); a StepTooSmall,
    so that the runner records it as solver_failed with this message."""

    def __init__(self, t: float, dt: float, message: str):
        Exception.__init__(self, message)
        self.t = t
        self.dt = dt


def _land():

    return MPI.LAND


def _max():

    return MPI.MAX
