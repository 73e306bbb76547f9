"""benchmarks/strip_size.py --profile: the crack speed along the path, from ruptures or
the tip history, and its table."""

import json

import numpy as np
import pytest

from benchmarks import strip_size as profile
from softfoam_app.io import results


def test_lattice_speeds_are_between_the_ruptures_that_advance_the_crack():
    # pre-crack ruptures at t = 0, then one every 2 time units 7 r apart (v = 3.5), then
    # twice as fast; a rupture behind the front (x = 5 at t = 9) is not a step forward.
    events = (
        [{"t": 0.0, "x": x} for x in (3.0, 10.0)]
        + [{"t": 2.0 * k, "x": 10.0 + 7.0 * k} for k in range(1, 4)]
        + [{"t": 9.0, "x": 5.0}, {"t": 7.0, "x": 38.0}]
    )
    rows = profile.segments({"ruptures": events}, None, 12.0, 60.0, 8)
    assert [r["x0"] for r in rows] == [17.0, 24.0, 31.0]
    assert [r["v"] for r in rows] == pytest.approx([3.5, 3.5, 7.0])


def test_solid_speeds_are_fitted_over_equal_parts_of_the_path(tmp_path):
    # a tip at v = 0.5 up to x = 30, then 0.25: the bins beyond 30 give 0.25
    t = np.linspace(0.0, 200.0, 2001)
    tip = np.where(t <= 40.0, 10.0 + 0.5 * t, 30.0 + 0.25 * (t - 40.0))
    tip = np.minimum(tip, 50.0)
    rows = profile.segments({}, {"t": t, "tip": tip}, 10.0, 50.0, 4)
    assert [r["x0"] for r in rows] == [10.0, 20.0, 30.0, 40.0]
    assert [r["v"] for r in rows] == pytest.approx([0.5, 0.5, 0.25, 0.25], rel=1e-6)

    level = {
        "stretch": 1.8,
        "G": 3.2,
        "v": 0.3,
        "folder": "level_00",
        "velocity_fit": {"window": [20.0, 40.0], "speed_change": 0.6},
    }
    summary = {
        "case": {"geometry": {"length": 50.0, "height": 20.0, "precrack_length": 10.0}},
        "levels": [level, {"stretch": 1.7, "G": 2.5, "v": None}],
    }
    (tmp_path / "summary.json").write_text(json.dumps(summary))
    (tmp_path / "level_00").mkdir()
    results.write_history(tmp_path / "level_00" / "history.csv", {"t": t, "tip": tip})
    run = profile.profile(tmp_path, 4)
    assert run["size"] == "50 x 20 r" and len(run["levels"]) == 1
    line = profile.profile_table([run]).splitlines()[2]
    assert "| 3.200 | 0.300 | 0.600 | 15: 0.50, 25: 0.50*, 35: 0.25*, 45: 0.25 |" in line
