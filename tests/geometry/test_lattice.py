"""Lattice generators: wall thickness, meshed areas against closed forms, edge markers."""

from __future__ import annotations

import math

import pytest
from conftest import gmsh_session, mesh_area

from softfoam_app.case.geometry import LATTICE_KINDS
from softfoam_app.case.loading import case_from_dict
from softfoam_app.geometry import lattice, lattice_layout


def lattice_case(kind, **geometry):
    geometry = {
        "kind": kind,
        "half_model": kind in ("honeycomb_zigzag", "square"),
        "cells_x": 3,
        "cells_y": 1,
        "precrack_cells": 1,
        **geometry,
    }
    return case_from_dict(
        {
            "geometry": geometry,
            "mesh": {"band_half_height": 1.0},
            "material": {},
            "loading": {},
            "solver": {},
            "output": {},
        }
    )


@pytest.mark.parametrize("kind", ["honeycomb_zigzag", "honeycomb_armchair"])
def test_honeycomb_thickness_without_fillets_is_closed_form(kind):
    # A hexagonal pore inset by t/2: 1 - vf = (1 - t / (2 a))^2 with a the edge apothem.
    l, vf = 4.2, 0.09
    t, fillet, achieved = lattice_layout.solve_thickness(kind, l, vf, 0.0)
    apothem = l * math.sqrt(3) / 2
    assert t == pytest.approx(2 * apothem * (1 - math.sqrt(1 - vf)), rel=1e-10)
    assert fillet == 0.0 and achieved == pytest.approx(vf, rel=1e-12)


def test_square_thickness_without_fillets_is_closed_form():
    l, vf = 4.0, 0.19
    t, _, _ = lattice_layout.solve_thickness("square", l, vf, 0.0)
    assert (l - t) ** 2 / l**2 == pytest.approx(1 - vf, rel=1e-10)


def test_rounded_pore_area_limits():
    # No rounding: the polygon; full rounding (radius = apothem): the inscribed disk.
    assert lattice_layout.pore_area(4, 1.0, 0.0) == pytest.approx(4.0)
    assert lattice_layout.pore_area(6, 1.0, 1.0) == pytest.approx(math.pi)
    assert lattice_layout.pore_area(3, 2.0, 0.0) == pytest.approx(3 * math.sqrt(3) * 4)


def test_fillets_grow_the_walls_thinner():
    t0, _, _ = lattice_layout.solve_thickness("honeycomb_zigzag", 4.2, 0.09, 0.0)
    t1, r1, _ = lattice_layout.solve_thickness("honeycomb_zigzag", 4.2, 0.09, 1.0)
    assert r1 == 1.0 and t1 < t0


def test_fillet_too_large_is_reduced_with_a_warning(capsys):
    case = lattice_case("triangle", half_model=False)
    lay = lattice_layout.layout(case.geometry)
    assert lay.fillet_radius < 1.0
    assert lay.volume_fraction == pytest.approx(0.09, rel=1e-9)
    assert "does not fit the pores of triangle" in capsys.readouterr().err


@pytest.mark.parametrize("kind", LATTICE_KINDS)
def test_mirror_cell_area_matches_volume_fraction(kind):
    """CAD area (exact, fillets included) and meshed area against the closed form."""
    case = lattice_case(kind, volume_fraction=0.15)
    gmsh = gmsh_session()
    try:
        width, height = lattice.generate_cell(gmsh, case.geometry, case.mesh)
        cad = sum(gmsh.model.occ.getMass(2, s) for _, s in gmsh.model.getEntities(2))
        meshed = mesh_area(gmsh)
        names = {gmsh.model.getPhysicalName(d, t) for d, t in gmsh.model.getPhysicalGroups(1)}
    finally:
        gmsh.finalize()
    lay = lattice_layout.layout(case.geometry, warn_fillet=False)
    exact = lay.volume_fraction * width * height
    assert lay.volume_fraction == pytest.approx(0.15, rel=1e-9)
    assert cad == pytest.approx(exact, rel=1e-6)
    assert meshed == pytest.approx(exact, rel=0.01)
    assert names == {"left", "right", "bottom", "top"}


@pytest.mark.parametrize("kind", LATTICE_KINDS)
def test_strip_area_and_markers(kind):
    case = lattice_case(kind, volume_fraction=0.15)
    geo = case.geometry
    gmsh = gmsh_session()
    try:
        lattice.generate(gmsh, geo, case.mesh)
        meshed = mesh_area(gmsh)
        groups = {
            gmsh.model.getPhysicalName(d, t): len(gmsh.model.getEntitiesForPhysicalGroup(d, t))
            for d, t in gmsh.model.getPhysicalGroups(1)
        }
    finally:
        gmsh.finalize()
    lay = lattice_layout.layout(geo, warn_fillet=False)
    # The edges lie on mirror lines, so the strip holds whole mirror cells.
    strip = geo.length * (lay.top - lay.bottom)
    assert meshed == pytest.approx(lay.volume_fraction * strip, rel=0.01)
    assert groups.get("precrack", 0) >= 1 and groups["top"] >= 1 and groups["right"] >= 1
    assert ("symmetry" in groups) == geo.half_model
    assert ("bottom" in groups) == (not geo.half_model)


def test_ligaments_crossing_the_crack_line_per_length():
    """Armchair cuts 2/sqrt(3) times more ligaments per crack length than zigzag."""
    counts = {}
    for kind in ("honeycomb_zigzag", "honeycomb_armchair"):
        case = lattice_case(kind, cells_x=20, half_model=False)
        lay = lattice_layout.layout(case.geometry, warn_fillet=False)
        crossing = [
            g
            for g in lay.ligaments
            if (g.start[1] < 0 < g.end[1] or g.end[1] < 0 < g.start[1])
            and 0 <= g.midpoint[0] < case.geometry.length
        ]
        counts[kind] = len(crossing) / case.geometry.length
    ratio = counts["honeycomb_armchair"] / counts["honeycomb_zigzag"]
    assert ratio == pytest.approx(2 / math.sqrt(3), rel=0.03)


def test_half_model_refused_where_crack_line_is_not_a_mirror():
    from softfoam_app.errors import CaseError

    with pytest.raises(CaseError, match="geometry.half_model.*not a mirror line"):
        lattice_case("honeycomb_armchair", half_model=True)
