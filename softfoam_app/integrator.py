"""Implicit time stepping of the foam model: SNES VI, bounds, adaptive steps, failures.

Each step solves the fully coupled (u, p, phi) system with backward Euler in the rates
and 0 <= phi <= phi_n as SNES variable bounds (vinewtonrsls). Step control:
- a step whose SNES fails is rejected and retried at a quarter of its size;
- a converged step whose largest nodal drop of phi exceeds twice damage_increment is
  rejected and retried at the size that would have met the target;
- otherwise it is accepted and the next size is chosen from the two targets (Newton
  iterations and phi drop), at most doubling and not below half;
- a failed size caps the following steps at 0.7 of it, the cap growing 5 % a step;
- below dt_min the level stops cleanly and reports why.

A model other than FoamModel plugs in with the same attributes (w, w_old, dt, bcs,
residual, jacobian, set_time, max_damage_increment) and, optionally, set_bounds(lower,
upper) for its own phase-field bounds and accept_step() to update history variables.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
from dolfinx.fem import petsc as fem_petsc
from petsc4py import PETSc

from .model import FoamModel

UNBOUNDED = 1.0e20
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
}
# Options of the MUMPS factor, created after SNES set-up: they must stay in the options
# database (NonlinearProblem removes the options it is given once the SNES has read them).
PERSISTENT_PREFIXES = ("mat_mumps_",)


@dataclass
class Statistics:
    accepted: int = 0
    rejected_failed: int = 0
    rejected_damage: int = 0
    newton_iterations: int = 0
    linear_iterations: int = 0
    seconds: dict[str, float] = field(default_factory=lambda: {"solve": 0.0})

    def add_time(self, phase: str, seconds: float) -> None:
        self.seconds[phase] = self.seconds.get(phase, 0.0) + seconds

    def as_dict(self) -> dict:
        return {
            "accepted_steps": self.accepted,
            "rejected_steps": self.rejected_failed + self.rejected_damage,
            "rejected_not_converged": self.rejected_failed,
            "rejected_damage_increment": self.rejected_damage,
            "newton_iterations": self.newton_iterations,
            "linear_iterations": self.linear_iterations,
            "newton_per_accepted_step": self.newton_iterations / max(self.accepted, 1),
            "seconds": dict(self.seconds),
        }


class TimeIntegrator:
    def __init__(self, model: FoamModel, prefix: str = "softfoam_"):
        self.model = model
        solver = model.case.solver
        options = dict(DEFAULT_PETSC)
        options.update({
            "snes_rtol": solver.rtol,
            "snes_atol": solver.atol,
            "snes_max_it": solver.max_iterations,
            "snes_error_if_not_converged": False,
        })
        options.update(solver.petsc_options)
        database = PETSc.Options()
        for key in [k for k in options if k.startswith(PERSISTENT_PREFIXES)]:
            database[f"{prefix}{key}"] = options.pop(key)
        self.problem = fem_petsc.NonlinearProblem(
            model.residual, model.w, bcs=model.bcs, J=model.jacobian,
            petsc_options_prefix=prefix, petsc_options=options,
        )
        self.snes = self.problem.solver
        self.lower = self.problem.x.duplicate()
        self.upper = self.problem.x.duplicate()
        self.reset()

    def reset(self) -> None:
        """Start a new simulation: initial step size, no cap, fresh statistics."""
        self.dt = self.model.case.solver.dt_initial
        self.dt_cap = np.inf
        self.stats = Statistics()

    def _set_bounds(self) -> None:
        """Unbounded but for the phase field: model.set_bounds(lower, upper) where the
        model has one (arrays of the owned dofs), else 0 <= phi <= phi_n."""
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
            up_arr[owned] = model.w_old.x.array[owned]
        self.snes.setVariableBounds(self.lower, self.upper)

    def step(self, t: float, dt: float, stretch: float) -> tuple[bool, int]:
        """Try one step from t to t + dt. Returns (converged, Newton iterations)."""
        model = self.model
        model.dt.value = dt
        model.set_time(t + dt, stretch)
        self._set_bounds()
        start = time.perf_counter()
        self.problem.solve()
        self.stats.add_time("solve", time.perf_counter() - start)
        reason = self.snes.getConvergedReason()
        its = self.snes.getIterationNumber()
        self.stats.newton_iterations += its
        self.stats.linear_iterations += self.snes.getLinearSolveIterations()
        ok = reason > 0 and np.isfinite(model.w.x.array).all()
        return bool(model.mesh.comm.allreduce(ok, op=_land())), its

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
                raise StepTooSmall(t, self.dt)
            converged, its = self.step(t, dt, stretch)
            if not converged:
                self.stats.rejected_failed += 1
                model.w.x.array[:] = model.w_old.x.array
                self.dt = dt / 4
                self.dt_cap = CAP_AFTER_FAILURE * dt
                continue
            drop = model.max_damage_increment()
            target = cfg.damage_increment
            if drop > 2 * target:
                self.stats.rejected_damage += 1
                model.w.x.array[:] = model.w_old.x.array
                self.dt = dt * 0.9 * target / drop
                continue
            self.stats.accepted += 1
            if hasattr(model, "accept_step"):  # history variables follow accepted steps only
                model.accept_step()
            self.dt_cap *= CAP_RECOVERY
            by_damage = 0.9 * target / drop if drop > 0 else 2.0
            by_newton = (cfg.target_iterations / max(its, 1)) ** 0.5
            growth = min(2.0, max(0.5, min(by_damage, by_newton)))
            clipped = dt < self.dt  # by dt_max or t_stop: keep the controller's size
            if not clipped:
                self.dt = dt * growth
            elif growth < 1:
                self.dt = min(self.dt, dt * growth)
            self.dt = min(self.dt, cfg.dt_max)
            return t + dt, dt


class StepTooSmall(Exception):
    def __init__(self, t: float, dt: float):
        super().__init__(f"time step fell below dt_min at t = {t:.6g} (last dt {dt:.3g})")
        self.t = t
        self.dt = dt


def _land():
    from mpi4py import MPI

    return MPI.LAND
