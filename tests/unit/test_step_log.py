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
