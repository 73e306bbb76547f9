"""The mesh/tape shear-lag scene against the source's closed forms (Eqs. 3.1-3.4).

The references are recomputed here from k, f*, mu and H; the plateau is integrated from the
computed curve (the mean over the stick-slip teeth), not read from the summary; the stage-III
stretch is checked against a quadrature of the tape's reference length, independent of the
scene's closed-form integral.
"""

import json
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

from softfoam_app.scenes.dn_composite import CASE, composition_curve, sliding_stress

K, F_STAR, MU, LAYER = 1170.0, 420.0, 38.0e3, 1.0e-3
RATIOS = {"2:3": 1.5e-3, "1:2": 2e-3, "1:3": 3e-3, "1:4": 4e-3, "1:5": 5e-3}


def default_case(**sections):
    return CASE.model_validate({"scene": "dn_composite", **sections})


def eq_3_2(h):
    return F_STAR / h * (1 + 3 * MU * h / K)


def eq_3_4(h, fit=0.01):
    increment = 2 * fit * F_STAR / (MU * h)  # 2 lambda_s L_s / D, lambda_s = alpha f*/(mu H)
    return eq_3_2(h) - increment / 2 * (K / h + 3 * MU), increment


def tooth_mean(curve, h, fit=0.01):
    """Mean stress over the complete stick-slip teeth of a computed curve."""
    x, y = np.asarray(curve["stretch"]), np.asarray(curve["stress"])
    onset = 1 + F_STAR / K
    increment = eq_3_4(h, fit)[1]
    peaks = [i for i in range(1, len(x)) if y[i] == pytest.approx(eq_3_2(h), rel=1e-12)]
    last = peaks[-1]
    assert x[last] == pytest.approx(onset + (len(peaks) - 1) * increment, rel=1e-12)
    xs, ys = x[peaks[0] : last + 1], y[peaks[0] : last + 1]
    return float(np.sum(0.5 * (ys[1:] + ys[:-1]) * np.diff(xs)) / (xs[-1] - xs[0])), len(peaks)


@pytest.mark.parametrize("ratio", list(RATIOS))
def test_stage_i_and_peak_follow_eq_3_1_and_3_2(ratio):
    h = RATIOS[ratio]
    curve = composition_curve(default_case(), ratio)
    x, y = curve["stretch"], curve["stress"]
    assert x[1] == pytest.approx(1 + F_STAR / K, rel=1e-12)
    assert y[1] / (x[1] - 1) == pytest.approx(K / h + 3 * MU, rel=1e-12)  # rule of mixtures
    assert y[1] == pytest.approx(eq_3_2(h), rel=1e-12)
    stage_ii = (
        [s for s, stretch in zip(y, x) if stretch <= curve["stage_ii_end_stretch"]]
        if ratio != "2:3"
        else y
    )
    assert max(stage_ii) == pytest.approx(eq_3_2(h), rel=1e-12)  # never above the peak
    assert curve["peak_stress_kpa"] == pytest.approx(eq_3_2(h) * 1e-3, rel=1e-12)


@pytest.mark.parametrize("ratio", ["1:2", "1:3", "1:4", "1:5"])
def test_plateau_is_eq_3_4(ratio):
    h = RATIOS[ratio]
    curve = composition_curve(default_case(), ratio)
    mean, peaks = tooth_mean(curve, h)
    assert peaks >= 5
    assert mean == pytest.approx(eq_3_4(h)[0], rel=1e-10)
    assert curve["plateau_stress_kpa"] == pytest.approx(eq_3_4(h)[0] * 1e-3, rel=1e-10)


def test_thin_tape_breaks_at_the_first_crack_unless_stronger():
    h = RATIOS["2:3"]
    assert eq_3_2(h) > 0.26e6  # the bare tape over a crack carries the whole s_peak
    curve = composition_curve(default_case(), "2:3")
    assert curve["status"] == "tape ruptures at the first mesh crack"
    assert curve["plateau_stress_kpa"] is None and curve["stress"][-1] == 0.0
    strong = composition_curve(default_case(tape={"strength": 0.5e6}), "2:3")
    mean, _ = tooth_mean(strong, h)
    assert mean == pytest.approx(eq_3_4(h)[0], rel=1e-10)


def test_sliding_stress_follows_from_the_fit():
    # L_s = (alpha L_s/D) / alpha * D = 0.01 * 6 * 50 mm = 3 mm; tau = f*/L_s (Eq. 3.3)
    assert sliding_stress(default_case()) == pytest.approx(F_STAR / 3e-3, rel=1e-12)
    assert sliding_stress(default_case(sliding={"stress": 2e5})) == 2e5


def _tape_stretch(s):
    return brentq(lambda x: MU * (x - x**-2) - s, 1.0, s / MU + 2.0, xtol=1e-15)


def test_stage_iii_against_a_quadrature_of_the_full_slip_cell():
    h, tau = RATIOS["1:2"], F_STAR / 3e-3
    curve = composition_curve(default_case(), "1:2")
    # the islands: equal, the longest whose full-slip mesh force stays below f*
    longest = 2 * K / tau * np.log(1 + F_STAR / K)
    islands = int(np.ceil(0.05 / longest))
    assert curve["islands"] == islands
    island = 0.05 / islands
    # full slip: mesh force f(X) grows from the island end, d f / d x = tau, x deformed
    f_max = brentq(
        lambda f: quad(lambda x: 1 / (1 + tau * x / K), 0, f / tau)[0] - island / 2, 1.0, F_STAR
    )
    assert curve["island_peak_force"] == pytest.approx(f_max, rel=1e-9)
    x, y = np.asarray(curve["stretch"]), np.asarray(curve["stress"])
    checked = 0
    assert y[-40] > curve["full_slip_from_stress_kpa"] * 1e3  # whole islands slide here
    for s, stretch in zip(y[-40:], x[-40:]):
        force = s * h
        a = f_max / tau
        under = quad(
            lambda xx: 1 / _tape_stretch((force - tau * (a - xx)) / h),
            0,
            a,
            epsabs=1e-14,
            epsrel=1e-12,
        )[0]
        gap = _tape_stretch(s)
        expected = (a + gap * (island / 2 - under)) / (island / 2)
        assert stretch == pytest.approx(expected, rel=1e-8)
        checked += 1
    assert checked == 40
    assert y[-1] == pytest.approx(0.26e6) and curve["gap_stretch_at_failure"] == pytest.approx(
        _tape_stretch(0.26e6), rel=1e-10
    )
    assert np.all(np.diff(x[-40:]) > 0)


def test_softfoam_run_and_validate(tmp_path):
    from softfoam_app.cli import main

    case_file = Path(__file__).parents[2] / "cases" / "dn_composite.yaml"
    assert main(["validate", str(case_file)]) == 0
    assert main(["run", str(case_file), "--out", str(tmp_path / "dc")]) == 0
    summary = json.loads((tmp_path / "dc" / "summary.json").read_text())
    assert summary["status"] == "done" and summary["scene"] == "dn_composite"
    assert [c["ratio"] for c in summary["compositions"]] == list(RATIOS)
    for figure in summary["figures"]:
        assert (tmp_path / "dc" / figure["file"]).stat().st_size > 1000


def test_bad_values_name_the_key(tmp_path):
    from softfoam_app.case.loading import load_case
    from softfoam_app.errors import CaseError

    bad = tmp_path / "bad.yaml"
    bad.write_text("scene: dn_composite\nmesh: {stiffness: -1}\ncomposite: {ratios: ['1-2']}\n")
    with pytest.raises(CaseError) as info:
        load_case(bad)
    text = str(info.value)
    assert "mesh.stiffness" in text and "composite.ratios" in text and "'1-2'" in text
