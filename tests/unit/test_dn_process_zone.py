"""benchmarks/dn_process_zone.py's measures on synthetic cell fields with known answers."""

import numpy as np
import pytest

from benchmarks.dn_process_zone import LINES, ahead_of_tip, wake


def _band(x_max=40.0):
    """Cell midpoints on the benchmark's lines, 1 r apart in x."""
    xs = np.arange(0.5, x_max, 1.0)
    return np.array([(x, y) for y in LINES for x in xs])


def test_a_strain_falling_evenly_ahead_of_the_tip_has_no_islands():
    mid = _band()
    tip = 10.0
    excess = np.exp(-(mid[:, 0] - tip) / 5.0)  # falls monotonically away from the tip
    out = ahead_of_tip(excess, mid, tip)
    assert out["islands"] == 0
    assert out["variation_over_drop"] == pytest.approx(1.0)


def test_cells_that_yield_one_by_one_show_as_islands():
    mid = _band()
    tip = 10.0
    ahead = mid[:, 0] - tip
    # on top of an even fall, the cells at x = 11.5, 13.5, ..., 19.5 past their yield (+1),
    # their neighbours unloaded: those at 12.5, 14.5, 16.5 and 18.5 lie between two
    # yielded ones
    smooth = np.exp(-(ahead) / 5.0)
    yielded = (ahead > 0) & (ahead < 11) & (np.floor(mid[:, 0]) % 2 == 1)
    out = ahead_of_tip(smooth + yielded, mid, tip)
    assert out["islands"] == 4 * len(LINES)
    assert out["variation_over_drop"] > 5
    assert ahead_of_tip(smooth, mid, tip)["islands"] == 0


def test_wake_counts_intact_cells_below_the_damaged_zones_height():
    xs, ys = np.arange(0.5, 20.0, 1.0), np.arange(0.5, 10.0, 1.0)
    mid = np.array([(x, y) for x in xs for y in ys])
    damage = np.where(mid[:, 1] < 6.0, 0.0, 1.0)  # broken up to 6 r, intact above
    assert wake(damage, mid, 0.0, 20.0)["intact_share"] == pytest.approx(0.0)
    holes = damage.copy()
    holes[(mid[:, 1] == 2.5) & (mid[:, 0] < 10)] = 1.0  # ten intact cells inside the zone
    out = wake(holes, mid, 0.0, 20.0)
    assert out["cells"] == 20 * 5  # below the highest damaged cell (y = 5.5) of each bin
    assert out["intact_share"] == pytest.approx(10 / 100)
