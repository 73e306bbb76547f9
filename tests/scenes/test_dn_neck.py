"""The DN-gel neck scene: the strip follows the law until its peak, then localises and the
neck's fronts travel at a plateau stress whose two branch stretches set how fast the
transformed part grows (a consequence of the law alone, not of the 2D solver).

A coarse strip keeps this fast; the committed case (cases/dn_gel_neck.yaml) is the fine
one (docs/scenes/neck.md).
"""

import json

import numpy as np
import pytest

from softfoam_app.cli import main
from softfoam_app.scenes.neck import CASE, equal_area_stress

COARSE = [
    "geometry.cell_size=0.25",
    "loading.max_stretch=1.85",
    "loading.step=0.01",
    "loading.snapshots=[1.5]",
]


def test_equal_area_stress_of_a_cubic():
    """s = x^3 - x + 1/2 about x = stretch - 2 is odd about its middle root, so the areas
    above and below s_p = 1/2 balance between x = -1 and 1 (stretches 1 and 3)."""
    stretch = np.linspace(0.5, 3.6, 20001)
    x = stretch - 2
    rule = equal_area_stress(stretch, x**3 - x + 0.5)
    assert rule["stress"] == pytest.approx(0.5, abs=1e-6)
    assert rule["stretch_intact"] == pytest.approx(1.0, abs=1e-4)
    assert rule["stretch_transformed"] == pytest.approx(3.0, abs=1e-4)
    assert rule["peak_stretch"] == pytest.approx(2 - 1 / np.sqrt(3), abs=1e-3)


def test_equal_area_needs_a_descending_branch():
    stretch = np.linspace(1, 3, 101)
    assert equal_area_stress(stretch, stretch - 1) is None


@pytest.fixture(scope="module")
def necked(tmp_path_factory):
    out = tmp_path_factory.mktemp("neck")
    args = ["run", "cases/dn_gel_neck.yaml", "--out", str(out), "--quiet"]
    for item in COARSE:
        args += ["--set", item]
    assert main(args) == 0
    summary = json.loads((out / "summary.json").read_text())
    curve = np.loadtxt(out / "curve.csv", delimiter=",", skiprows=1)
    return out, summary, curve


def test_strip_follows_the_law_until_its_peak(necked):
    _, summary, _ = necked
    assert summary["status"] == "done"
    assert summary["homogeneous_deviation_before_peak"] < 0.01
    rule = summary["equal_area"]
    assert summary["peak_stress"] == pytest.approx(rule["peak_stress"], rel=0.02)
    assert summary["peak_stretch"] == pytest.approx(rule["peak_stretch"], rel=0.01)


def test_the_neck_nucleates_and_propagates(necked):
    out, summary, curve = necked
    length = curve[:, 2]
    assert summary["localised"]
    # The transformed part never shrinks, and it grows through the whole strip.
    assert np.all(np.diff(length) >= -1e-12)
    assert summary["transformed_fraction_final"] == 1.0
    # On the plateau the stress stays between the law's trough and peak, flat, while the
    # front crosses the strip at the rate its two branch stretches give.
    rule = summary["equal_area"]
    assert rule["trough_stress"] < summary["plateau_stress"] < rule["peak_stress"]
    # flat: it varies by less than a quarter of the law's swing from peak to trough (on
    # this coarse mesh each cell that transforms is a small jump)
    assert summary["plateau_stress_spread"] < 0.25 * (rule["peak_stress"] - rule["trough_stress"])
    assert summary["front_length_per_stretch"] == pytest.approx(
        summary["front_length_per_stretch_expected"], rel=0.1
    )
    for name in ("stress_stretch.png", "transformed.png", "neck.png"):
        assert (out / name).stat().st_size > 1000


def test_bad_neck_input_is_refused(tmp_path):
    with pytest.raises(ValueError, match="snapshots"):
        CASE.model_validate({"scene": "neck", "loading": {"max_stretch": 1.5, "snapshots": [1.7]}})
    with pytest.raises(ValueError, match="fewer than 2 cells"):
        CASE.model_validate({"scene": "neck", "geometry": {"width": 1.0, "cell_size": 0.8}})
