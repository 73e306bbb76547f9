"""solver.time_scheme and solver.error_tolerance: the order of the time discretisation and
the step control by the local error estimate.

Backward Euler is first order and BDF2 second order in the step: on the tiny strip, with
fixed steps through the ramp and into the hold (the tip damaging), halving the step must
halve the error of phi at a fixed time with euler and quarter it with bdf2, also with steps
whose ratio alternates between 2 and 1/2 (variable-step BDF2). Each scheme's error is
measured against its own run at a sixteenth of the coarsest step, and the two fine runs
must agree to within Euler's own error there. The local error estimate (converged phi
against the linear extrapolation) must shrink like dt^2, and with error_tolerance set the
adaptive steps must keep it near the tolerance where without it they do not.
"""

import numpy as np
import pytest
from conftest import STRETCH, tiny_strip

import softfoam_app  # noqa: F401  (imports dolfinx_solver, where present, before dolfinx)
from softfoam_app.geometry.cache import build_domain
from softfoam_app.models.foam import FoamModel
from softfoam_app.solve.integrator import TimeIntegrator

T = 0.3  # the ramp (0.1) and two of its lengths of hold
TIGHT = {"rtol": 1e-12, "atol": 1e-12}


def phi_at_T(tmp_path, scheme, sizes, prefix, tolerance=None):
    """Steps of the given sizes (summing to T) with integrator.step and accept, no step
    control: (phi at T, the local error estimate of every step)."""
    solver = {"time_scheme": scheme, **TIGHT}
    if tolerance is not None:
        solver["error_tolerance"] = tolerance
    case = tiny_strip(tmp_path, solver)
    model = FoamModel(build_domain(case), case)
    integrator = TimeIntegrator(model, prefix=prefix)
    model.initial_state()
    t, errors = 0.0, []
    for dt in sizes:
        model.w_old.x.array[:] = model.w.x.array
        integrator._predict(dt)
        converged, _ = integrator.step(t, dt, STRETCH)
        assert converged, t
        integrator.accept(dt)
        errors.append(integrator.error)
        t += dt
    assert t == pytest.approx(T)
    return model.w.x.array[model.phi_dofs].copy(), errors


def uniform(n):
    return [T / n] * n


def alternating(n):
    """n steps h, 2h, h, 2h, ... (step ratio 2 and 1/2) summing to T."""
    h = T / (1.5 * n)
    return [h if k % 2 == 0 else 2 * h for k in range(n)]


def test_euler_is_first_and_bdf2_second_order(tmp_path):
    fine, errors = {}, {}
    for scheme in ("euler", "bdf2"):
        fine[scheme], _ = phi_at_T(tmp_path, scheme, uniform(96), f"ts_{scheme}_ref_")
        errors[scheme] = [
            np.abs(
                phi_at_T(tmp_path, scheme, uniform(n), f"ts_{scheme}_{n}_")[0] - fine[scheme]
            ).max()
            for n in (6, 12, 24)
        ]
    # The damage moved by far more than the errors compared: the test is not vacuous.
    start = tiny_strip(tmp_path, {})
    model = FoamModel(build_domain(start), start)
    model.initial_state()
    moved = np.abs(fine["bdf2"] - model.w.x.array[model.phi_dofs]).max()
    assert moved > 0.1
    euler, bdf2 = errors["euler"], errors["bdf2"]
    for coarse, finer in zip(euler, euler[1:]):
        assert 1.7 < coarse / finer < 2.7
    for coarse, finer in zip(bdf2, bdf2[1:]):
        assert 3.3 < coarse / finer < 5.5
    assert bdf2[0] < 0.2 * euler[0]
    # Both converge to one solution: the fine runs differ by about Euler's error there.
    assert np.abs(fine["euler"] - fine["bdf2"]).max() < 0.5 * euler[-1]


def test_bdf2_keeps_its_order_with_varying_steps(tmp_path):
    fine, _ = phi_at_T(tmp_path, "bdf2", uniform(96), "ts_var_ref_")
    errors = [
        np.abs(phi_at_T(tmp_path, "bdf2", alternating(n), f"ts_var_{n}_")[0] - fine).max()
        for n in (6, 12, 24)
    ]
    for coarse, finer in zip(errors, errors[1:]):
        assert 3.0 < coarse / finer < 5.5


def test_local_error_estimate_scales_with_the_step_squared(tmp_path):
    _, coarse = phi_at_T(tmp_path, "euler", uniform(6), "ts_est6_", tolerance=1.0)
    _, finer = phi_at_T(tmp_path, "euler", uniform(12), "ts_est12_", tolerance=1.0)
    assert coarse[0] is None and finer[0] is None  # no rate before the first step
    # The last step ends at T in both: the estimate is (dt^2) phi'' there.
    assert 3.0 < coarse[-1] / finer[-1] < 5.5
    # Without error_tolerance nothing is estimated.
    _, none = phi_at_T(tmp_path, "euler", uniform(6), "ts_est_off_")
    assert none == [None] * 6


def test_error_tolerance_sizes_the_steps(tmp_path):
    """Adaptive steps over the same window, the Newton and damage targets loose: with the
    tolerance, the estimates stay within a small factor of it (the next step is sized by
    a prediction, so one may exceed it); with a tolerance too large to act, which only
    measures, they grow far beyond it."""
    tolerance = 1e-3
    worst = {}
    for name, value in (("on", tolerance), ("measuring", 1e6)):
        case = tiny_strip(
            tmp_path, {"target_iterations": 10, "damage_increment": 0.5, "error_tolerance": value}
        )
        model = FoamModel(build_domain(case), case)
        integrator = TimeIntegrator(model, prefix=f"ts_adapt_{name}_")
        model.initial_state()
        t, estimates = 0.0, []
        while t < T - 1e-12:
            t, _ = integrator.advance(t, STRETCH, T)
            if integrator.error is not None:
                estimates.append(integrator.error)
        worst[name] = max(estimates[1:])  # the first follows dt_initial, not the control
    assert worst["on"] < 1.5 * tolerance
    assert worst["measuring"] > 10 * tolerance
