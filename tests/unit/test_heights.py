"""The height study's arithmetic (studies.heights): the scaled case, the level shift, the
change per doubling, the extrapolation to H -> infinity and the fitted laws, each against
a closed form."""

import math

import numpy as np
import pytest
from conftest import TINY_HONEYCOMB, TINY_STRIP, TREADMILL_AHEAD

from softfoam_app.case.loading import load_case
from softfoam_app.studies.heights import (
    analyse,
    common_speed,
    energy_split,
    format_table,
    height_overrides,
    level_shift,
    per_doubling,
    predicted_shift,
    strain_laws,
)


def _overrides_as_dict(sets):
    return dict(s.split("=", 1) for s in sets)


def test_a_continuum_strip_scales_its_precrack_path_and_times():
    base = load_case(TINY_STRIP)  # H 8, L 20, pre-crack 4, max_time 60, stop 2
    sets = _overrides_as_dict(height_overrides(base, 16.0, keep_path=False))
    assert float(sets["geometry.height"]) == 16.0
    assert float(sets["geometry.precrack_length"]) == 8.0
    assert float(sets["geometry.length"]) == 8.0 + 2 * 16.0
    assert float(sets["loading.max_time"]) == 120.0
    assert float(sets["loading.stop_before_end"]) == 4.0
    kept = _overrides_as_dict(height_overrides(base, 16.0, keep_path=True))
    assert float(kept["geometry.length"]) == 8.0 + 16.0
    assert "loading.max_time" not in kept


def test_a_lattice_scales_in_whole_cells():
    base = load_case(TINY_HONEYCOMB)
    geo = base.geometry
    sets = _overrides_as_dict(height_overrides(base, 2 * geo.cells_y, keep_path=False))
    assert int(sets["geometry.cells_y"]) == 2 * geo.cells_y
    assert int(sets["geometry.precrack_cells"]) == 2 * geo.precrack_cells
    assert int(sets["geometry.cells_x"]) == 2 * geo.cells_x


def test_a_treadmill_strip_scales_its_band_start_and_path():
    """A reduced treadmill strip: the band's start behind the tip and the treadmill's path
    scale with the height (the path as the strip ahead would), the band's end ahead stays."""
    settings = TREADMILL_AHEAD  # 4 rows, pre-crack 4, band from 2 behind to 4 ahead, path 40
    base = load_case(TINY_HONEYCOMB, settings)
    sets = _overrides_as_dict(height_overrides(base, 8, keep_path=False))
    assert int(sets["geometry.precrack_cells"]) == 8 and int(sets["geometry.cells_x"]) == 28
    assert int(sets["geometry.resolved_behind"]) == 4
    assert float(sets["loading.treadmill_path"]) == 80.0
    assert "geometry.resolved_ahead" not in sets
    kept = _overrides_as_dict(height_overrides(base, 8, keep_path=True))
    assert float(kept["loading.treadmill_path"]) == 40.0
    # every scaled case is valid (load_case checks the band's start against the pre-crack)
    for rows in (3, 8):
        load_case(TINY_HONEYCOMB, [*settings, *height_overrides(base, rows, keep_path=False)])
    # where rounding would put the band's start at the pre-crack's tip (3 of 4 cells
    # behind, halved: 2 of 2), it stays inside
    late = load_case(TINY_HONEYCOMB, [*settings, "geometry.resolved_behind=3"])
    halved = _overrides_as_dict(height_overrides(late, 2, keep_path=False))
    assert int(halved["geometry.precrack_cells"]) == 2
    assert int(halved["geometry.resolved_behind"]) == 1


def test_level_shift_follows_the_log_linear_prediction():
    assert predicted_shift([], 8.0) == 0.0
    assert predicted_shift([(4.0, 1.0)], 8.0) == 0.0
    # Gamma_0 = 1 + 0.1 log2(H / 4): at H = 32 it is 1.3, 0.3 above the first height's
    assert predicted_shift([(4.0, 1.0), (8.0, 1.1), (16.0, 1.2)], 32.0) == pytest.approx(0.3)
    # heights given tallest first: the two tallest still make the line, the first the base
    assert predicted_shift([(16.0, 1.2), (4.0, 1.0), (8.0, 1.1)], 2.0) == pytest.approx(-0.3)


def test_change_per_doubling():
    assert per_doubling(4.0, 1.0, 8.0, 1.12) == pytest.approx(0.12)
    # over two doublings, 1.21 = 1.1^2: 10 % a doubling
    assert per_doubling(4.0, 1.0, 16.0, 1.21) == pytest.approx(0.10)


def test_a_levelling_curve_extrapolates_to_its_limit():
    heights = [8.0, 16.0, 32.0, 64.0]
    gammas = [2.0 - 3.0 / h for h in heights]  # order 1 in 1/H, limit 2
    result = analyse(heights, gammas)
    ext = result["extrapolated"]
    assert ext["value"] == pytest.approx(2.0, rel=1e-12)
    assert ext["order"] == pytest.approx(1.0, rel=1e-9)
    assert ext["error_estimate"] == pytest.approx(3.0 / 64.0, rel=1e-9)
    # 3 / H = 0.01 * 2 at H = 150
    assert ext["height_within_1_percent"] == pytest.approx(150.0, rel=1e-9)
    assert result["last_doubling_change"] == pytest.approx(
        per_doubling(32, gammas[2], 64, gammas[3])
    )


def test_a_growing_curve_is_not_extrapolated_and_its_power_law_is_fitted():
    heights = [2.0, 4.0, 8.0, 16.0]
    gammas = [0.4 * h**0.16 for h in heights]  # 11.7 % a doubling, no limit
    result = analyse(heights, gammas)
    assert result["extrapolated"] is None
    assert "do not level off" in result["not_extrapolated"]
    power = result["laws"]["power"]
    assert power["exponent"] == pytest.approx(0.16, rel=1e-9)
    assert power["A"] == pytest.approx(0.4, rel=1e-9)
    assert power["rms_relative"] < 1e-12
    assert result["laws"]["logarithm"]["rms_relative"] > 1e-3
    assert result["last_doubling_change"] == pytest.approx(2**0.16 - 1)


def test_heights_without_gamma_are_left_out_and_uneven_ratios_not_extrapolated():
    result = analyse([4.0, 8.0, 12.0, 20.0], [1.0, None, 1.1, 1.12])
    assert [d["to"] for d in result["doublings"]] == [12.0, 20.0]
    assert result["not_extrapolated"] == "the last three heights need a constant ratio"
    assert math.isfinite(result["laws"]["logarithm"]["b"])


def test_common_speed_is_the_middle_of_the_overlap_and_G_is_interpolated():
    curves = [[(0.5, 3.0), (1.5, 4.0)], [(1.0, 3.6), (2.0, 4.6)], None, [(0.8, 3.1)]]
    v, values = common_speed(curves)
    assert v == pytest.approx(1.25)  # the overlap of [0.5, 1.5] and [1.0, 2.0]
    assert values[2:] == [None, None]
    assert values[:2] == pytest.approx([3.75, 3.85])
    assert common_speed([[(0.1, 1.0), (0.2, 1.1)], [(0.5, 2.0), (0.9, 2.5)]]) == (
        None,
        [None, None],
    )


def test_levels_shift_by_the_change_at_equal_speed_not_of_the_intercept():
    # the taller strip needs 0.2 more G at every speed, but its levels ran faster, so its
    # own intercept is only 0.1 higher: the shift follows the 0.2
    finished = [
        (10.0, 2.5, [(0.5, 3.0), (1.5, 4.0)]),
        (20.0, 2.6, [(1.0, 3.7), (2.0, 4.7)]),
    ]
    assert level_shift(finished, 40.0) == pytest.approx(0.4)
    # no common speed: the intercepts
    finished[1] = (20.0, 2.6, [(3.0, 5.0), (4.0, 6.0)])
    assert level_shift(finished, 40.0) == pytest.approx(0.2)


def test_one_usable_curve_has_no_common_speed():
    assert common_speed([[(0.5, 3.0), (1.5, 4.0)], [(1.0, 3.6)]]) == (None, [None, None])
    result = analyse([10.0, 20.0], [2.5, None], [[(0.5, 3.0), (1.5, 4.0)], [(1.0, 3.6)]])
    assert result["at_common_speed"]["v"] is None
    assert "fewer than two heights" in result["at_common_speed"]["status"]


def test_energy_split_adds_up_to_G():
    level = {
        "G": 3.2,
        "v": 1.0,
        "status": "steady",
        "velocity_fit": {"speed_change": 1.02},
        "band_energy": 2.5,
        "G_released": 3.05,
    }
    split = energy_split(level)
    assert split["band_energy"] + split["dissipated"] + split["left_in_wake"] == pytest.approx(3.2)
    assert split["dissipated"] == pytest.approx(0.55) and split["steady"]
    # a lattice level has no band energy (its ruptures are not a band): no split
    assert energy_split({"G": 1.0, "status": "arrested"})["dissipated"] is None


def test_gamma_0_split_takes_each_part_at_v_0_and_adds_up_to_the_intercept(tmp_path):
    from softfoam_app.measure.crack import fracture_energy_fit
    from softfoam_app.studies.heights import figure, gamma_0_split

    # G = 0.6 + 0.04 v: band 0.12 + 0.002 v, kinetics 0.40 + 0.02 v, viscous 0.015 v,
    # rest 0.01 - 0.001 v and the wake's share the remainder
    levels = []
    for v in (2.0, 5.0, 8.0):
        G, band, kinetic, viscous, rest = (
            0.6 + 0.04 * v,
            0.12 + 0.002 * v,
            0.40 + 0.02 * v,
            0.015 * v,
            0.01 - 0.001 * v,
        )
        released = band + kinetic + viscous + rest
        levels.append(
            energy_split(
                {
                    "G": G,
                    "v": v,
                    "status": "steady",
                    "G_released": released,
                    "band_energy": band,
                    "kinetic_dissipation": kinetic,
                    "viscous_dissipation": viscous,
                }
            )
        )
    split = gamma_0_split(levels)
    assert split["levels"] == 3
    assert split["band_energy"] == pytest.approx(0.12)
    assert split["kinetic_dissipation"] == pytest.approx(0.40)
    assert split["viscous_dissipation"] == pytest.approx(0.0, abs=1e-12)
    assert split["balance_rest"] == pytest.approx(0.01)
    assert split["left_in_wake"] == pytest.approx(0.6 - 0.53)
    fitted = [{**lv, "stretch": lv["G"]} for lv in levels]  # the fit names levels by stretch
    assert split["sum"] == pytest.approx(fracture_energy_fit(fitted)["gamma_0"])
    # one level, or levels without the dissipations (runs made before they were measured)
    assert gamma_0_split(levels[:1]) is None
    assert gamma_0_split([{**lv, "kinetic_dissipation": None} for lv in levels]) is None
    rows = [
        {"height": h, "height_r": 10.0 * h, "gamma_0": split["sum"], "gamma_0_split": split}
        for h in (1, 2)
    ]
    figure({"case": "x.yaml", "rows": rows}, tmp_path / "heights.png")
    assert (tmp_path / "heights.png").stat().st_size > 0


def fake_study(tmp_path, monkeypatch, flagged_rows=None):
    """A height study of 2, 4 and 8 rows with faked runs: every doubling of the rows needs
    0.05 more G at every speed; the levels of flagged_rows are flagged unsteady and read
    twice the speed. (result, the hold_G each height ran)."""
    from softfoam_app.studies import heights

    held = []

    def fake_run(case, folder, comm, label):
        held.append(case.loading.hold_G)
        rise = 0.05 * math.log2(case.geometry.cells_y / 2)
        flagged = case.geometry.cells_y == flagged_rows
        levels = [
            {
                "G": G,
                "v": (20.0 if flagged else 10.0) * (G - rise - 0.5),
                "status": "steady",
                "stretch": G,
                **({"unsteady": {"far_over_near": 1.3}} if flagged else {}),
            }
            for G in case.loading.hold_G
        ]
        return {"mesh": {"dofs": 1}, "gamma_0": 0.5 + rise, "levels": levels}

    monkeypatch.setattr(heights, "run_or_resume", fake_run)
    # the far field's strain from a stand-in for the mirror cell: falls as 1/sqrt(H)
    monkeypatch.setattr(
        heights,
        "far_field_strain",
        lambda case, gamma, comm: math.sqrt(gamma / case.geometry.height),
    )
    monkeypatch.setattr(heights, "figure", lambda result, path: None)
    sets = ["loading.hold_stretches=null", "loading.hold_G=[0.6,0.7]", "output.fields=false"]
    result = heights.height_study(
        str(TINY_HONEYCOMB), [2, 4, 8], str(tmp_path), sets, keep_path=True
    )
    return result, held


def test_a_lattice_study_shifts_its_levels_by_the_prediction_at_the_heights_in_r(
    tmp_path, monkeypatch
):
    # the third height's levels are the first's + 0.10, predicted from the heights in r
    # (rows times the cell's height), not from the row counts against heights in r
    result, held = fake_study(tmp_path, monkeypatch)
    assert held[0] == held[1] == [0.6, 0.7]
    assert held[2] == pytest.approx([0.7, 0.8])
    strains = [r["far_field_strain"] for r in result["rows"]]
    assert strains == pytest.approx(
        [math.sqrt(r["gamma_0"] / r["height_r"]) for r in result["rows"]]
    )
    assert result["laws"]["far_field_strain"]["status"] == "ok"  # three heights: a line
    # Gamma_0 grows by the same amount a doubling: no limit to extrapolate to
    assert result["extrapolated"] is None
    assert "do not level off" in result["not_extrapolated"]


def test_flagged_levels_do_not_set_the_next_heights_levels(tmp_path, monkeypatch):
    # the 4-row levels are flagged unsteady (their v still carries the start) and read
    # twice the speed: G at a common speed would be off, so the 8-row levels follow the
    # intercepts (0.05 a doubling), as the steady levels would have
    result, held = fake_study(tmp_path, monkeypatch, flagged_rows=4)
    assert held[2] == pytest.approx([0.7, 0.8])
    assert result["rows"][1]["unsteady_levels"] == 2


def test_neighbours_compare_at_their_own_common_speed():
    # no speed common to all three: 10 and 40 do not overlap; each neighbouring pair does
    curves = [[(0.5, 3.0), (1.5, 4.0)], [(1.0, 3.6), (3.0, 5.6)], [(2.5, 5.9), (3.5, 6.9)]]
    result = analyse([10.0, 20.0, 40.0], [2.5, 2.6, 3.4], curves)
    assert result["at_common_speed"]["v"] is None
    first, second = result["neighbours_at_common_speed"]
    assert first["v"] == pytest.approx(1.25) and first["G"] == pytest.approx([3.75, 3.85])
    assert first["change_per_doubling"] == pytest.approx(3.85 / 3.75 - 1)
    assert second["v"] == pytest.approx(2.75) and second["G"] == pytest.approx([5.35, 6.15])
    text = format_table({"rows": [], "doublings": [], **result})
    assert "H 20 -> 40 r at their common v = 2.75: G 5.3500 -> 6.1500" in text
    # a pair that does not overlap says so
    curves[2] = [(5.0, 7.0), (6.0, 8.0)]
    pair = analyse([10.0, 20.0, 40.0], [2.5, 2.6, 3.4], curves)["neighbours_at_common_speed"][1]
    assert pair["v"] is None and "do not overlap" in pair["status"]


def test_strain_laws_recover_a_quadratic_in_the_far_field_strain():
    heights = [25.0, 50.0, 100.0, 200.0, 400.0]
    e = np.array([1.2, 0.9, 0.7, 0.55, 0.45])
    gamma = 0.9 - 0.4 * e + 0.1 * e**2
    law = strain_laws(heights, list(e), list(gamma))
    assert law["status"] == "ok"
    quadratic = [fit for fit in law["fits"] if fit["degree"] == 2]
    assert {fit["points"] for fit in quadratic} == {4, 5}
    for fit in quadratic:
        assert fit["at_zero"] == pytest.approx(0.9, abs=1e-9)
        assert fit["predicts_tallest"] == pytest.approx(gamma[-1], abs=1e-9)
    # a straight line cannot hold the curvature: it misses the held-out height
    line = next(fit for fit in law["fits"] if fit["degree"] == 1 and fit["points"] == 5)
    assert abs(line["predicts_tallest"] - gamma[-1]) > 1e-3
    # in the study's answer, with the strains of each height
    result = analyse(heights, list(gamma), strains=list(e))
    assert result["laws"]["far_field_strain"]["fits"] == law["fits"]


def test_strain_laws_refuse_a_far_field_that_does_not_relax_with_height():
    assert "fewer than three" in strain_laws([1.0, 2.0], [0.5, 0.4], [1.0, 1.1])["status"]
    grows = strain_laws([1.0, 2.0, 4.0], [0.5, 0.6, 0.4], [1.0, 1.1, 1.2])
    assert grows["status"] == "the far-field strain does not fall with H"
    # a height without a Gamma_0 (or without a strain) drops out
    law = strain_laws([1.0, 2.0, 4.0, 8.0], [0.5, None, 0.4, 0.3], [1.0, 1.1, 1.2, 1.3])
    assert law["status"] == "ok" and law["strains"] == [0.5, 0.4, 0.3]
