"""Measurements on synthetic histories with known answers."""

import numpy as np
import pytest

from softfoam_app.measure import crack
from softfoam_app.measure.report import format_summary, with_speed_batches


def test_crack_tip_interpolates_between_nodes():
    x = np.array([0.0, 1.0, 2.0, 3.0])
    phi = np.array([0.0, 0.2, 0.8, 1.0])
    # phi crosses 0.5 halfway between x = 1 (0.2) and x = 2 (0.8).
    assert crack.crack_tip(x, phi, 0.5) == pytest.approx(1.5)
    assert crack.crack_tip(x, np.ones(4), 0.5) == 0.0


def test_velocity_from_steady_window_ignores_transients():
    t = np.linspace(0, 20, 201)
    tip = np.where(t < 5, 10 + 0.1 * t, 10.5 + 2.0 * (t - 5))  # slow start, then v = 2
    tip = np.minimum(tip, 50.0)  # stops at the far end
    vel = crack.crack_velocity(t, tip, crack.steady_window(10.0, 60.0, (0.3, 0.7)))
    assert vel["status"] == "ok"
    assert vel["v"] == pytest.approx(2.0, rel=1e-9)
    assert vel["rms_residual"] < 1e-9


def test_velocity_reports_too_few_points():
    vel = crack.crack_velocity([0, 1, 2], [10, 10, 10], (20, 40))
    assert vel["status"] != "ok" and "v" not in vel


def test_arrest_detection():
    t = np.linspace(0, 100, 101)
    assert crack.arrested(t, 10 + 0.001 * t, arrest_time=40, arrest_distance=1)
    assert not crack.arrested(t, 10 + 0.1 * t, arrest_time=40, arrest_distance=1)
    assert not crack.arrested(t[:10], 10 + 0 * t[:10], arrest_time=40, arrest_distance=1)


def test_fracture_energy_fit_recovers_line_and_skips_arrested_levels():
    levels = [
        {"stretch": s, "status": "steady", "v": v, "G": 2.0 + 0.5 * v, "band_energy": 2.0}
        for s, v in ((1.8, 1.0), (1.9, 2.0), (2.0, 4.0))
    ]
    levels.append({"stretch": 1.5, "status": "arrested", "G": 1.0})
    fit = crack.fracture_energy_fit(levels)
    assert fit["status"] == "ok"
    assert fit["levels_used"] == [1.8, 1.9, 2.0]
    assert fit["gamma_0"] == pytest.approx(2.0)
    assert fit["slope"] == pytest.approx(0.5)
    assert fit["gamma_0_stderr"] == pytest.approx(0.0, abs=1e-9)
    assert fit["band_energy_0"] == pytest.approx(2.0)
    assert "gamma_0_released" not in fit  # the levels carry no G_released
    assert crack.fracture_energy_fit(levels[:1])["status"].startswith("needs at least two")


def test_fracture_energy_fit_by_the_energy_released_and_its_report_line():
    # a strip whose far field stores 4 % less than its mirror cell: G_released = 0.96 G
    levels = [
        {
            "stretch": s,
            "status": "steady",
            "v": v,
            "G": 0.4 + 0.08 * v,
            "G_released": 0.96 * (0.4 + 0.08 * v),
            "wall_seconds": 1.0,
            "solver": SOLVER,
        }
        for s, v in ((1.68, 1.5), (1.71, 2.0), (1.75, 3.0))
    ]
    fit = crack.fracture_energy_fit(levels)
    assert fit["gamma_0"] == pytest.approx(0.4)
    assert fit["gamma_0_released"] == pytest.approx(0.384)
    assert fit["gamma_0_released_stderr"] == pytest.approx(0.0, abs=1e-9)
    line = "Gamma_0 by the energy the strip released (G_rel against v): 0.3840 r Wc (-4.0% against"
    # the fit as the run wrote it, and that of a folder written before the fit carried it
    summary = _fracture_summary(levels, fit["gamma_0"], 0.0, fit["slope"])
    summary["fit"] = fit
    assert line in format_summary(summary)
    assert line in format_summary(_fracture_summary(levels, 0.4, 0.0, 0.08))


def test_linear_fit_stderr_matches_textbook():
    rng = np.random.default_rng(3)
    x = np.linspace(0, 1, 50)
    y = 1.0 + 2.0 * x + rng.normal(0, 0.1, x.size)
    fit = crack.linear_fit(x, y)
    sxx = ((x - x.mean()) ** 2).sum()
    sigma = np.sqrt(((y - fit["intercept"] - fit["slope"] * x) ** 2).sum() / (x.size - 2))
    assert fit["slope_stderr"] == pytest.approx(sigma / np.sqrt(sxx))


def test_richardson_recovers_limit_and_order():
    h = [0.5, 0.25, 0.125]
    values = [2.0 + 0.7 * hh**1.33 for hh in h]
    ext = crack.richardson(h, values)
    assert ext["status"] == "ok"
    assert ext["value"] == pytest.approx(2.0, rel=1e-9)
    assert ext["order"] == pytest.approx(1.33, rel=1e-9)
    with pytest.raises(ValueError):
        crack.richardson([0.5, 0.3, 0.125], values)


def test_equal_speed_extrapolation_recovers_limit_when_speeds_differ():
    """G(v, h) = Gamma + C h^q + c v + d v^2 sampled at speeds that shift with h (as finer
    meshes run faster at the same G): each size's quadratic is exact, Richardson at each
    speed is exact, and the final straight line's intercept misses Gamma by exactly the
    least-squares intercept of d v^2 over the speeds."""
    gamma, C, q, c, d = 2.0268, 0.9, 1.8, 0.45, 0.03
    sizes = [0.25, 0.25 / np.sqrt(2), 0.125]
    curves = []
    for i, h in enumerate(sizes):
        speeds = np.array([0.4, 1.0, 1.6]) + 0.2 * i
        curves.append([(v, gamma + C * h**q + c * v + d * v * v) for v in speeds])
    ext = crack.equal_speed_extrapolation(sizes, curves, points=5)
    assert ext["status"] == "ok"
    assert ext["v_range"] == pytest.approx([0.8, 1.6])
    assert ext["orders"] == pytest.approx([q] * 5, rel=1e-6)
    v = np.linspace(0.8, 1.6, 5)
    bias = np.polyfit(v, d * v * v, 1)[1]
    assert ext["value"] == pytest.approx(gamma + bias, rel=1e-9)
    assert ext["error_estimate"] == pytest.approx(C * 0.125**q, rel=1e-6)
    linear = [[(v, gamma + C * h**q + c * v) for v, _ in curve] for h, curve in zip(sizes, curves)]
    assert crack.equal_speed_extrapolation(sizes, linear)["value"] == pytest.approx(gamma, rel=1e-9)


def test_equal_speed_extrapolation_says_why_it_cannot():
    sizes = [0.5, 0.25, 0.125]
    apart = [[(0.1, 2.0), (0.2, 2.1)], [(0.3, 2.0), (0.4, 2.1)], [(0.5, 2.0), (0.6, 2.1)]]
    assert "no crack speed common" in crack.equal_speed_extrapolation(sizes, apart)["status"]
    short = [[(0.1, 2.0)], [(0.3, 2.0), (0.4, 2.1)], [(0.5, 2.0), (0.6, 2.1)]]
    out = crack.equal_speed_extrapolation(sizes, short)
    assert out["value"] is None and "two steady levels" in out["status"]


def test_speed_change_compares_the_two_halves_of_the_window():
    window = (10.0, 30.0)
    t = np.linspace(0.0, 60.0, 601)
    steady = 5.0 + 0.5 * t
    assert crack.speed_change(t, steady, window) == pytest.approx(1.0)
    # 0.5 up to x = 20 (the window's middle), 0.3 after: the far half is 0.6 as fast
    slowing = np.where(t <= 30.0, 5.0 + 0.5 * t, 20.0 + 0.3 * (t - 30.0))
    assert crack.speed_change(t, slowing, window) == pytest.approx(0.6, rel=1e-9)
    assert crack.crack_velocity(t, slowing, window)["speed_change"] == pytest.approx(0.6)
    assert crack.speed_change(t[:4], steady[:4], window) is None  # too few points


def test_speed_batches_of_a_steady_crack_agree_and_its_batch_error_vanishes():
    t = np.linspace(0.0, 40.0, 401)
    batches = crack.speed_batches(t, 5.0 + 0.5 * t)
    assert batches["speed_batches"] == pytest.approx([0.5] * crack.SPEED_BATCHES)
    assert batches["speed_spread"] == pytest.approx(0.0, abs=1e-12)
    assert batches["v_batch_stderr"] == pytest.approx(0.0, abs=1e-12)
    assert crack.speed_batches(t[:5], 5.0 + 0.5 * t[:5]) == {}  # too few records


def test_speed_batches_see_a_crack_that_runs_in_bursts():
    # fast then slow over alternating stretches of 12 r (v = 1.5, then 0.5): the records
    # scatter about the fitted line in long runs, not independently
    t = np.linspace(0.0, 64.0, 6401)
    fast, slow = 12.0 / 1.5, 12.0 / 0.5
    phase = np.mod(t, fast + slow)
    tip = 24.0 * np.floor(t / (fast + slow)) + np.where(
        phase < fast, 1.5 * phase, 12.0 + 0.5 * (phase - fast)
    )
    fit = crack.crack_velocity(t, tip, (0.0, 48.0))
    assert fit["speed_batches"] == pytest.approx([1.5, 0.5, 1.5, 0.5], rel=1e-6)
    assert fit["speed_spread"] == pytest.approx(1.0 / np.mean([1.5, 0.5]), rel=1e-6)
    assert fit["v_batch_stderr"] > 5 * fit["v_stderr"]


def test_gamma_0_speed_error_is_the_intercepts_change_for_the_speeds_errors():
    levels = [
        {
            "stretch": s,
            "status": "steady",
            "v": v,
            "G": 4.0 + 2.0 * v,
            "velocity_fit": {"v_batch_stderr": e},
        }
        for s, v, e in ((1.2, 0.5, 0.002), (1.3, 1.0, 0.005))
    ]
    fit = crack.fracture_energy_fit(levels)
    # two levels: Gamma_0 = G1 - c v1, c = (G2 - G1)/(v2 - v1); dGamma_0/dv1 = c v2/(v2 - v1),
    # dGamma_0/dv2 = -c v1/(v2 - v1)
    c, v1, v2 = 2.0, 0.5, 1.0
    expected = np.hypot(c * v2 / (v2 - v1) * 0.002, c * v1 / (v2 - v1) * 0.005)
    assert fit["gamma_0_speed_error"] == pytest.approx(expected, rel=0.01)
    levels[0].pop("velocity_fit")
    assert "gamma_0_speed_error" not in crack.fracture_energy_fit(levels)


def test_unsteady_message_flags_a_crack_whose_speed_drifts_beyond_the_tolerance():
    assert crack.unsteady_message(None) is None
    assert crack.unsteady_message(1.0) is None
    assert crack.unsteady_message(1.0 + 0.99 * crack.UNSTEADY_TOLERANCE) is None
    assert crack.unsteady_message(1.0 - 0.99 * crack.UNSTEADY_TOLERANCE) is None
    faster = crack.unsteady_message(1.147)
    assert "15% faster" in faster and "1.147" in faster and "geometry.cells_x" in faster
    assert "29% slower" in crack.unsteady_message(0.709)


def test_release_message_flags_a_strip_that_released_far_more_or_less_than_G():
    assert crack.release_message(None, 1.0) is None
    assert crack.release_message(1.0, None) is None
    assert crack.release_message(0.0, 1.0) is None
    assert crack.release_message(9.25, 9.25 * (1 + 0.99 * crack.RELEASE_TOLERANCE)) is None
    assert crack.release_message(9.25, 9.25 * (1 - 0.99 * crack.RELEASE_TOLERANCE)) is None
    # the DN gel's shipped G = 9.25 level, whose far field yields: 24.7 per unit advance
    yielding = crack.release_message(9.25, 24.7)
    assert "2.67 G" in yielding and "24.7" in yielding and "taller strip" in yielding
    assert "0.50 G" in crack.release_message(2.0, 1.0)


SOLVER = {"accepted_steps": 10, "rejected_steps": 0, "newton_per_accepted_step": 2.0}


def _fracture_summary(levels, gamma_0, stderr, slope):
    """A fracture run's summary as format_summary reads it, around the given levels."""
    return {
        "levels": levels,
        "fit": {"status": "ok", "levels_used": [lv["stretch"] for lv in levels]},
        "gamma_0": gamma_0,
        "gamma_0_stderr": stderr,
        "slope": slope,
        "mesh": {"cells": 1, "dofs": 1},
        "ranks": 1,
        "wall_seconds": {"total": 3.0},
        "status": "done",
    }


def test_report_fills_in_the_batch_means_of_a_folder_written_before_them():
    t = np.linspace(0.0, 40.0, 401)
    levels = [
        {
            "stretch": s,
            "G": 4.0 + 2.0 * v,
            "status": "steady",
            "v": v,
            "wall_seconds": 1.0,
            "solver": SOLVER,
            # the fitted records, as summaries have held them: no batch means yet
            "velocity_fit": {"t_used": t.tolist(), "tip_used": (v * t).tolist()},
        }
        for s, v in ((1.2, 0.5), (1.3, 1.0))
    ]
    summary = _fracture_summary(levels, 4.0, None, 2.0)
    filled = with_speed_batches(summary)
    assert "speed_spread" not in levels[0]["velocity_fit"]  # the folder's copy untouched
    assert filled["levels"][1]["velocity_fit"]["speed_batches"] == pytest.approx([1.0] * 4)
    assert filled["fit"]["gamma_0_speed_error"] == pytest.approx(0.0, abs=1e-9)
    text = format_summary(summary)
    assert " 0.000 " in text.splitlines()[1]  # the spread column
    assert "from the levels' speeds" in text


def test_report_lists_the_unsteady_levels():
    levels = [
        {
            "stretch": s,
            "G": 1.0,
            "status": "steady",
            "v": 1.0,
            "wall_seconds": 1.0,
            "solver": SOLVER,
            "velocity_fit": {"speed_change": c},
        }
        for s, c in ((1.5, 0.709), (1.6, 0.98), (1.7, None))
    ]
    text = format_summary(_fracture_summary(levels, 2.0, 0.01, 0.5))
    assert "   0.709" in text and "   0.980" in text
    flagged = [line for line in text.splitlines() if "has not settled" in line]
    assert len(flagged) == 1 and flagged[0].startswith("stretch 1.500: the crack ran 29% slower")


def test_report_lists_the_levels_whose_strip_released_far_more_than_G():
    levels = [
        {
            "stretch": s,
            "G": g,
            "G_released": released,
            "status": "steady",
            "v": 1.0,
            "wall_seconds": 1.0,
            "solver": SOLVER,
        }
        for s, g, released in ((1.5, 8.5, 8.475), (1.6, 9.25, 24.7))
    ]
    text = format_summary(_fracture_summary(levels, 2.0, 0.01, 0.5))
    flagged = [line for line in text.splitlines() if "not the steady state" in line]
    assert len(flagged) == 1 and flagged[0].startswith("stretch 1.600: the strip released 2.67 G")


def test_report_of_a_steady_run_tables_G_of_v_and_the_strip_limit():
    points = [
        {"v": v, "G": g, "stretch": 1.7, "newton_iterations": 3, "start": "continuation"}
        for v, g in ((1.0, 3.16), (0.1, 2.66), (0.01, 2.6151))
    ]
    summary = {
        "scene": "steady",
        "status": "done",
        "points": points,
        "fit": {"gamma_0": 2.6102, "slope": 0.49, "speeds": [0.01, 0.1, 1.0]},
        "strip_limit": {"gamma_0": 1.99851},
        "gamma_bulk_analytic": 2.0268,
        "mesh": {"cells": 2555, "dofs": 5444},
        "continuation": {"newton_iterations": 9, "transient_starts": 1},
        "ranks": 1,
        "seconds": {"total": 6.0},
    }
    lines = format_summary(summary).splitlines()
    assert lines[3].split()[:2] == ["0.01", "2.6151"]  # fast to slow, as run
    assert any(line.startswith("Gamma_0 = 2.6102") for line in lines)
    assert any("wake column): 1.9985" in line for line in lines)
    failed = {"scene": "steady", "status": "no_steady_state", "message": "below the arrest"}
    assert "status no_steady_state: below the arrest" in format_summary(failed)


def test_report_of_a_scene_without_levels_lists_its_scalars():
    summary = {"scene": "magnet_chain", "status": "done", "loop_area": 171.1, "cells": 20}
    summary.update({"opening_stretches": [1.1, 1.2], "wall_seconds": {"total": 2.0}})
    text = format_summary(summary)
    assert text.splitlines()[0] == "scene magnet_chain: status done"
    assert "loop_area: 171.1" in text and "cells: 20" in text
    assert "opening_stretches" not in text  # lists stay in summary.json


def test_released_per_length_is_the_strain_energy_lost_per_unit_advance():
    # A crack at v = 0.8 through a strip that stores W H = 2.5 per unit length ahead of
    # the tip (half model: 1.25 in the modelled half), with a start-up transient outside
    # the steady window that the fit must ignore.
    t = np.linspace(0.0, 50.0, 201)
    tip = np.where(t < 10.0, 2.0 + 0.1 * t, 3.0 + 0.8 * (t - 10.0))
    energy = 100.0 - 1.25 * tip + 0.01 * np.sin(3.0 * t)
    vel = crack.crack_velocity(t, tip, (10.0, 30.0))
    released = crack.released_per_length(t, energy, vel, sides=2)
    assert released["value"] == pytest.approx(2.5, rel=1e-3)
    assert 0 < released["stderr"] < 0.01
    # Energy that does not fall with the advance (an arrested or unloaded strip) is not G.
    flat = crack.released_per_length(t, np.full_like(t, 100.0), vel, sides=2)
    assert flat["value"] == pytest.approx(0.0, abs=1e-12)
    assert crack.released_per_length(t, energy, {"status": "too few points"}) is None


def test_a_lattice_crack_of_nine_to_eleven_ruptures_gets_three_batches():
    # one record a rupture, cells 7.27 r apart, alternately 2.0 and 2.6 time units each
    for ruptures in (9, 11):
        tip = 7.27 * np.arange(ruptures)
        t = np.concatenate([[0.0], np.cumsum(np.resize([2.0, 2.6], ruptures - 1))])
        assert crack.speed_batches(t, tip) == {}  # four stretches of 3 records do not fill
        fit = crack.crack_velocity(t, tip, (0.0, tip[-1]))
        assert len(fit["speed_batches"]) == crack.FEWEST_BATCHES
        assert fit["v_batch_stderr"] > 0
    tip = 7.27 * np.arange(8)  # 8 records fill no three stretches of 3
    assert crack.batch_means(np.arange(8.0), tip) == {}


def test_far_field_window_from_a_height_ahead_to_the_right_end():
    from types import SimpleNamespace

    from softfoam_app.models.base import far_field_window

    # a continuum strip: one height ahead of the pre-crack, to the end
    bulk = SimpleNamespace(length=60.0, precrack_length=10.0, height=10.0)
    assert far_field_window(bulk) == (20.0, 60.0)
    assert far_field_window(bulk, tip=25.0) == (35.0, 60.0)  # from a tip that has moved
    assert far_field_window(bulk, tip=5.0) == (20.0, 60.0)  # never behind the pre-crack
    # a short ligament: its far half; a lattice: whole cells of 4.2
    short = SimpleNamespace(length=67.2, precrack_length=16.8, height=54.6, cells_x=16)
    assert far_field_window(short) == pytest.approx((42.0, 67.2))
    assert far_field_window(SimpleNamespace(kind="mesh_file")) is None


def test_far_field_message_beyond_two_per_cent():
    from softfoam_app.measure.crack import far_field_message

    assert far_field_message(0.55, 0.545) is None
    assert "-3.3%" in far_field_message(0.55, 0.5321)
    assert far_field_message(None, 0.5) is None and far_field_message(0.5, None) is None
