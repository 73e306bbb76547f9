"""A level's summary from its history: which levels are fitted."""

from pathlib import Path

import numpy as np
import pytest

from softfoam_app.case.loading import load_case
from softfoam_app.runner import summarise_level

CASE = Path(__file__).parents[1] / "cases" / "tiny_strip.yaml"


def _history(v: float = 0.5):
    t = np.linspace(0.0, 30.0, 61)
    tip = 4.0 + v * t
    return {
        "t": list(t),
        "tip": list(tip),
        "crack_energy": list(2.1 * (tip - 4.0)),
        "strain_energy": list(np.ones_like(t)),
    }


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

    assert (
        resume_hint("softfoam run cases/a.yaml", "results/a")
        == "softfoam run cases/a.yaml --resume results/a"
    )
    # softfoam sweep has no --resume: run again, it resumes the stopped point itself
    assert (
        resume_hint("softfoam sweep sweeps/s.yaml", "results/sweeps/s/points/p")
        == "softfoam sweep sweeps/s.yaml"
    )


def test_a_crack_that_stopped_beyond_the_steady_window_is_fitted():
    case = load_case(CASE)
    level = summarise_level(case, 2.3, 0.35, _history(), "arrested_past_window", None)
    assert level["status"] == "steady" and level["v"] == pytest.approx(0.5)
    assert level["run_status"] == "arrested_past_window"
    assert "beyond the steady window" in level["message"]
    arrested = summarise_level(case, 2.3, 0.35, _history(), "arrested", None)
    assert arrested["status"] == "arrested" and "v" not in arrested


def test_arrest_status_asks_whether_the_window_was_crossed():
    from softfoam_app.measure.crack import steady_window
    from softfoam_app.measure.ruptures import RuptureTracker
    from softfoam_app.runner import arrest_status

    case = load_case(CASE)
    geo = case.geometry
    end = steady_window(geo.precrack_length, geo.length, case.loading.steady_window)[1]
    assert arrest_status(case, None, end - 0.1) == "arrested"
    assert arrest_status(case, None, end) == "arrested_past_window"
    # a lattice: ligaments on the path at x = 1, 2, ...; the last inside the window decides
    tracker = RuptureTracker.__new__(RuptureTracker)
    tracker.precrack = geo.precrack_length
    tracker.ligaments = [(float(x), 0.0, 0, 1) for x in range(1, int(geo.length))]
    inside = [k for k, (x, *_) in enumerate(tracker.ligaments) if x <= end]
    tracker.ruptured = np.zeros(len(tracker.ligaments), dtype=bool)
    tracker.ruptured[: inside[-1]] = True  # the window's last ligament still whole
    assert arrest_status(case, tracker, tracker.tip()) == "arrested"
    tracker.ruptured[inside[-1]] = True  # every one broken, stopped beyond the window
    assert arrest_status(case, tracker, tracker.tip()) == "arrested_past_window"


@pytest.mark.parametrize("ratio", [1.0, 0.95, 2.7])
def test_a_strip_that_released_far_more_than_G_is_flagged_and_still_fitted(ratio):
    case = load_case(CASE)
    G = 0.35 * case.geometry.height
    history = _history()
    # the stored energy falls by ratio G per unit advance, both halves of the half model
    history["strain_energy"] = list(50.0 - 0.5 * ratio * G * (np.asarray(history["tip"]) - 4.0))
    level = summarise_level(case, 2.3, 0.35, history, "reached_end", None)
    assert level["G_released"] == pytest.approx(ratio * G)
    assert level["status"] == "steady" and level["v"] == pytest.approx(0.5)
    assert ("release_mismatch" in level) == (ratio > 1.1)
    if ratio > 1.1:
        assert level["release_mismatch"].startswith("the strip released 2.70 G")
