"""A tiny honeycomb through the CLI: ruptures, W_eff on the mirror cell, G, Gamma_0."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from softfoam_app.cli import main

CASE = Path(__file__).parents[1] / "cases" / "tiny_honeycomb.yaml"


@pytest.fixture(scope="module")
def summary(tmp_path_factory):
    out = tmp_path_factory.mktemp("tiny_honeycomb")
    code = main(
        [
            "run",
            str(CASE),
            "--out",
            str(out / "run"),
            "--quiet",
            "--set",
            f"mesh.cache_dir={out / 'meshes'}",
        ]
    )
    assert code == 0
    return json.loads((out / "run" / "summary.json").read_text())


def test_ruptures_run_along_the_crack_line(summary):
    geo = summary["lattice"]
    for level in summary["levels"]:
        events = level["ruptures"]
        # The pre-cracked wall first, then each wall on the crack line in turn, in time.
        assert events[0]["precracked"] and events[0]["t"] == 0.0
        xs = [e["x"] for e in events]
        assert xs == sorted(xs) and len(xs) == 5
        assert all(abs(e["y"]) < 1e-9 for e in events)
        assert xs[-1] < geo["length"]
        assert level["run_status"] == "reached_end" and level["status"] == "steady"
        assert level["velocity_fit"]["points"] >= 3
    # One wall per cell, sqrt(3) l apart.
    spacing = [
        b["x"] - a["x"]
        for a, b in zip(summary["levels"][0]["ruptures"], summary["levels"][0]["ruptures"][1:])
    ]
    assert spacing == pytest.approx([3**0.5 * 4.2] * 4)


def test_G_is_W_eff_times_height_from_the_mirror_cell(summary):
    eff = summary["effective_energy"]
    assert eff["method"] == "mirror cell"
    H = summary["lattice"]["height"]
    for level in summary["levels"]:
        w = eff["W_eff"][eff["stretch"].index(level["stretch"])]
        assert level["W_eff"] == w and level["G"] == pytest.approx(w * H)


def test_strain_energy_falls_by_W_eff_H_per_unit_advance(summary):
    # The strain energy measured at the ruptures falls by G per unit advance: the mirror
    # cell's W_eff is the strip's own far field, and the tip draws W_eff H.
    for level in summary["levels"]:
        assert level["G_released"] == pytest.approx(level["G"], rel=0.03)


def test_the_strip_stores_W_eff_H_ahead_of_its_crack(summary):
    # At the end of the ramp the strip's strain energy per unit length in the window
    # ahead of the crack is the far field G = W_eff H stands for; this lattice has no wall
    # that its mirror cell holds straight, so the two agree and the run does not warn.
    for level in summary["levels"]:
        x0, x1 = level["far_field_window"]
        assert x0 < x1 == pytest.approx(summary["lattice"]["length"])
        assert level["G_far_field"] == pytest.approx(level["G"], rel=0.02)
        assert "far_field_mismatch" not in level


def test_gamma_0_and_geometry_report(summary):
    assert summary["gamma_0"] is not None and summary["gamma_0_error"] is None
    lat = summary["lattice"]
    assert lat["volume_fraction_lattice"] == pytest.approx(0.25, rel=1e-9)
    assert lat["volume_fraction_meshed"] == pytest.approx(0.25, rel=0.02)
    # A faster crack needs more G: the fit's slope is positive.
    assert summary["slope"] > 0


def test_curve_scene(tmp_path):
    """`softfoam curve`: a foam starts far softer than its solid; its stress only rises."""
    out = tmp_path / "curve"
    code = main(
        [
            "curve",
            str(CASE),
            "--stretches",
            "1.2",
            "2.0",
            "3.0",
            "--out",
            str(out),
            "--set",
            f"mesh.cache_dir={tmp_path / 'meshes'}",
        ]
    )
    assert code == 0
    curve = json.loads((out / "curve.json").read_text())
    assert (out / "curve.png").stat().st_size > 1000
    assert 0 < curve["modulus_ratio"] < 0.1
    stress = curve["nominal_stress"]
    assert all(b > a for a, b in zip(stress, stress[1:]))
    assert all(m > 0 for m in curve["tangent_modulus"])
    # Compared with the converged cell (P2P1 walls at 3 across): P1 walls at one element
    # across are too stiff in bending, the more so at small strains, where the walls bend.
    conv = curve["convergence"]
    assert conv["reference"] == {
        "elements": "P2P1",
        "elements_across": 3.0,
        "cells": conv["reference"]["cells"],
    }
    assert conv["reference"]["cells"] > curve["mesh"]["cells"]
    assert conv["initial_modulus_error"] > 0.05
    at = {s: e for s, e in zip(curve["stretch"], conv["W_eff_error"])}
    assert conv["initial_modulus_error"] > at[1.2] > at[3.0] > 0
    assert conv["W_eff_error"][0] is None and conv["nominal_stress_error"][0] is None


def test_curve_of_the_solid_is_the_closed_form(tmp_path):
    out = tmp_path / "solid"
    bulk = Path(__file__).parents[1] / "cases" / "tiny_strip.yaml"
    assert main(["curve", str(bulk), "--stretches", "1.5", "--out", str(out)]) == 0
    curve = json.loads((out / "curve.json").read_text())
    assert curve["method"] == "closed form"
    assert curve["convergence"] == {"method": "closed form", "exact": True}
    assert curve["modulus_ratio"] == pytest.approx(1.0, rel=1e-9)
    # Plane-strain incompressible neo-Hookean: initial modulus 4 mu (K/mu = 1000: 3.99).
    assert curve["solid_initial_modulus"] == pytest.approx(4 * 0.2, rel=0.01)


def test_the_triangle_strip_stores_less_than_its_mirror_cell(tmp_path):
    # The triangle's horizontal walls lie on its mirror cell's mirror lines, which hold
    # them straight; in the strip they buckle, and it stores less than W_eff H ahead of its
    # crack (an 8 x 4 strip at 20 %, 0.5 elements across, stretch 1.5: -2.4 %, measured
    # 2026-12-24). The run records it and warns; the ramp alone, 13 s.
    overrides = {
        "geometry.kind": "triangle",
        "geometry.volume_fraction": 0.2,
        "geometry.fillet_radius": 0.5,
        "geometry.half_model": "false",
        "geometry.cells_x": 8,
        "geometry.cells_y": 4,
        "geometry.precrack_cells": 1,
        "mesh.elements_across": 0.5,
        "mesh.elements_across_far": 0.5,
        "mesh.cache_dir": tmp_path / "meshes",
        "loading.hold_stretches": "[1.5]",
        "loading.max_time": 1.05,
        "output.fields": "false",
    }
    sets = [item for k, v in overrides.items() for item in ("--set", f"{k}={v}")]
    case = Path(__file__).parents[2] / "cases" / "honeycomb_zigzag.yaml"
    assert main(["run", str(case), "--out", str(tmp_path / "run"), "--quiet", *sets]) == 0
    (level,) = json.loads((tmp_path / "run" / "summary.json").read_text())["levels"]
    assert 0.01 < 1 - level["G_far_field"] / level["G"] < 0.05
    assert "W_eff H" in level["far_field_mismatch"]
