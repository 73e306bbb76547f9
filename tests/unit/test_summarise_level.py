"""A level's summary from its history: which levels are fitted."""

from pathlib import Path

import numpy as np
import pytest

from softfoam_app.config import load_case
from softfoam_app.runner import summarise_level

CASE = Path(__file__).parents[1] / "cases" / "tiny_strip.yaml"


def _history(v: float = 0.5):
    t = np.linspace(0.0, 30.0, 61)
    tip = 4.0 + v * t
    return {"t": list(t), "tip": list(tip), "crack_energy": list(2.1 * (tip - 4.0)),
            "strain_energy": list(np.ones_like(t))}


def test_a_steady_crack_is_fitted():
    case = load_case(CASE)
    level = summarise_level(case, 2.3, 0.35, _history(), "reached_end", None)
    assert level["status"] == "steady" and level["v"] == pytest.approx(0.5)
    assert level["band_energy"] == pytest.approx(2 * 2.1)  # half model: both sides


def test_a_level_the_solver_could_not_finish_is_reported_not_fitted():
    case = load_case(CASE)
    level = summarise_level(case, 2.3, 0.35, _history(), "solver_failed", "phi rose")
    assert level["status"] == "solver_failed" and level["message"] == "phi rose"
    assert level["v"] == pytest.approx(0.5)  # what it measured, for the record


def test_resume_hint_of_a_run_and_of_a_sweep_point():
    from softfoam_app.runner import resume_hint

    assert resume_hint("softfoam run cases/a.yaml", "results/a") == \
        "softfoam run cases/a.yaml --resume results/a"
    # softfoam sweep has no --resume: run again, it resumes the stopped point itself
    assert resume_hint("softfoam sweep sweeps/s.yaml", "results/sweeps/s/points/p") == \
        "softfoam sweep sweeps/s.yaml"
