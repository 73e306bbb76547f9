"""benchmarks/step_log.py and benchmarks/time_steps.py on synthetic step logs and rows."""

import numpy as np
import pytest

from benchmarks import step_log, time_steps


def _steps(rows):
    names = ("t", "dt", "accepted", "converged", "newton", "phi_drop", "error_estimate")
    return {n: np.array([r[k] for r in rows], float) for k, n in enumerate(names)}


def test_before_failures_takes_the_accepted_run_before_each_newton_failure():
    nan = float("nan")
    rows = [
        (0.0, 0.1, 1, 1, 2, 0.01, 1e-3),
        (0.1, 0.1, 1, 1, 2, 0.02, 2e-3),
        (0.2, 0.1, 1, 1, 3, 0.04, 6e-3),
        (0.3, 0.1, 0, 0, 12, nan, nan),  # failure
        (0.3, 0.025, 1, 1, 2, 0.01, 1e-3),
        (0.325, 0.03, 0, 1, 4, 0.3, nan),  # drop
        (0.325, 0.01, 1, 1, 2, 0.01, 1e-3),
        (0.335, 0.01, 0, 0, 12, nan, nan),
    ]
    runs = step_log.before_failures(_steps(rows), before=3)
    assert len(runs) == 1  # the second failure follows only one accepted step
    np.testing.assert_array_equal(runs[0]["error_estimate"], [1e-3, 2e-3, 6e-3])
    np.testing.assert_array_equal(runs[0]["newton"], [2, 2, 3])
    assert len(step_log.before_failures(_steps(rows), before=1)) == 2


def test_summary_counts_and_growth(tmp_path):
    level = tmp_path / "level_00"
    level.mkdir()
    rows = [(k * 0.1, 0.1, 1, 1, 2, 0.05, 1e-3 * 2**k) for k in range(4)]
    rows.append((0.4, 0.1, 0, 0, 12, float("nan"), float("nan")))
    header = "t,dt,accepted,converged,newton,phi_drop,error_estimate"
    np.savetxt(level / "steps.csv", np.array(rows), delimiter=",", header=header, comments="")
    (line,) = step_log.summarise(tmp_path, before=3)
    assert "5 steps tried, 4 accepted, 1 Newton failures, 0 phi-drop" in line
    assert "growing 2.00x a step" in line and "(20.0 % rejected)" in line


def test_time_steps_errors_against_the_last_row():
    rows = [
        {"gamma_0": 1.0, "v": [1.2, 2.0], "wall_seconds": 10.0},
        {"gamma_0": 1.1, "v": [1.0, None], "wall_seconds": 20.0},
        {"gamma_0": 1.25, "v": [1.0, 2.5], "wall_seconds": 40.0},
    ]
    time_steps.add_errors(rows)
    assert rows[0]["gamma_0_error"] == pytest.approx(-0.2)
    assert rows[0]["v_error_max"] == pytest.approx(0.2)  # max(|1.2 - 1|, |2 / 2.5 - 1|)
    assert rows[1]["v_error_max"] == pytest.approx(0.0)  # a level without v is skipped
    assert rows[2]["gamma_0_error"] == 0.0 and rows[2]["wall_ratio"] == 4.0


def test_step_growth_names_the_limit_that_set_the_next_step():
    from softfoam_app.case.schema import Solver
    from softfoam_app.solve.integrator import step_growth

    solver = Solver(target_iterations=3, damage_increment=0.1, error_tolerance=5e-3)
    assert step_growth(solver, 2, 0.01, None) == (pytest.approx(1.5**0.5), "newton")
    assert step_growth(solver, 1, 0.09, None) == (pytest.approx(1.0), "damage")
    assert step_growth(solver, 1, 0.0, None) == (pytest.approx(3**0.5), "newton")
    assert step_growth(Solver(target_iterations=5), 1, 0.0, None) == (2.0, "doubling")
    assert step_growth(solver, 13, 0.0, None) == (0.5, "newton")  # halving at most
    # The error estimate caps the growth below the other two, down to a tenth.
    assert step_growth(solver, 2, 0.01, 2e-2) == (pytest.approx(0.45), "error")
    assert step_growth(solver, 2, 0.01, 1e-6) == (pytest.approx(1.5**0.5), "newton")
    assert step_growth(solver, 2, 0.01, 10.0) == (0.1, "error")
    # Without error_tolerance an estimate is not a limit.
    assert step_growth(Solver(target_iterations=3), 2, 0.01, 2e-2)[1] == "newton"


def test_step_limits_counts_each_limit_and_the_short_steps():
    from softfoam_app.case.schema import Solver

    nan = float("nan")
    rows = [
        (0.0, 1.0, 1, 1, 1, 0.0, nan),  # doubling (sqrt(5 / 1) and no drop: 2 at most)
        (1.0, 1.0, 1, 1, 1, 0.2, nan),  # damage: 0.9 * 0.1 / 0.2 = 0.45
        (2.0, 0.01, 1, 1, 3, 0.0, 0.5),  # error: 0.9 * sqrt(5e-3 / 0.5) = 0.09 -> 0.1
        (2.01, 0.02, 0, 0, 12, nan, nan),  # a failure: its iterations count as rejected
        (2.01, 0.01, 1, 1, 4, 0.0, 1e-9),  # newton: sqrt(5 / 4)
    ]
    found = step_log.step_limits(_steps(rows), Solver(error_tolerance=5e-3))
    assert found["accepted"] == 4 and found["newton_iterations"] == 21
    # After the failure at 0.02 the cap is 0.7 x 0.02 = 0.014: the step of 0.01 is below it.
    assert found["newton_failures"] == 1 and found["capped_steps"] == 0
    assert found["newton_in_rejected"] == 12
    assert found["newton"]["steps"] == 1 and found["newton"]["newton"] == 4
    assert found["doubling"]["steps"] == 1
    assert found["damage"]["steps"] == 1 and found["error"]["steps"] == 1
    # The two steps of 0.01 together cover under a tenth of the 2.02 time units.
    assert found["short_steps"] == 2 and found["short_newton"] == 7
    assert found["short_newton_histogram"] == [0, 0, 0, 1, 1]
    line = step_log.limits_line("x", found)
    assert "short steps 2 of 4" in line and "33 % of the 21 Newton" in line


def test_capped_replays_the_cap_after_each_failure():
    nan = float("nan")
    rows = [
        (0.0, 0.1, 1, 1, 2, 0.0, nan),
        (0.1, 0.1, 0, 0, 12, nan, nan),  # fails: the cap is 0.07
        (0.1, 0.025, 1, 1, 2, 0.0, nan),  # a quarter, under the cap
        (0.125, 0.07 * 1.05, 1, 1, 2, 0.0, nan),  # at the cap, grown once
        (0.2, 0.07 * 1.05**2, 1, 1, 2, 0.0, nan),  # at the cap again
        (0.3, 0.05, 1, 1, 2, 0.0, nan),
    ]
    np.testing.assert_array_equal(
        step_log.capped(_steps(rows)), [False, False, False, True, True, False]
    )


def test_step_cap_runs_softfoam_with_the_cap_replaced(monkeypatch):
    from benchmarks import step_cap
    from softfoam_app.solve import integrator

    # monkeypatch restores the shipped constants after the test
    monkeypatch.setattr(integrator, "CAP_RECOVERY", integrator.CAP_RECOVERY)
    monkeypatch.setattr(integrator, "CAP_AFTER_FAILURE", integrator.CAP_AFTER_FAILURE)
    assert step_cap.main(["1.25", "1e30", "validate", "cases/bulk_strip.yaml"]) == 0
    assert integrator.CAP_RECOVERY == 1.25 and integrator.CAP_AFTER_FAILURE == 1e30
    with pytest.raises(SystemExit):
        step_cap.main(["1.25"])
