"""Serpentine generator: width against volume fraction, CAD and meshed areas, markers."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import gmsh_session, mesh_area

from softfoam_app.case.loading import case_from_dict
from softfoam_app.errors import CaseError
from softfoam_app.geometry import serpentine, serpentine_layout


def serpentine_case(**geometry):
    geometry = {"kind": "serpentine", "cells_x": 3, "cells_y": 1, "precrack_cells": 1, **geometry}
    return case_from_dict(
        {
            "geometry": geometry,
            "mesh": {"band_half_height": 2.0},
            "material": {},
            "loading": {},
            "solver": {},
            "output": {},
        }
    )


def curve_groups(gmsh) -> dict[str, list[int]]:
    return {
        gmsh.model.getPhysicalName(d, t): list(gmsh.model.getEntitiesForPhysicalGroup(d, t))
        for d, t in gmsh.model.getPhysicalGroups(1)
    }


def total_length(gmsh, curves) -> float:
    return sum(gmsh.model.occ.getMass(1, c) for c in curves)


@pytest.mark.parametrize("folds, volume_fraction", [(3, 0.3), (3, 0.5), (3, 0.75), (5, 0.6)])
def test_mirror_cell_area_matches_volume_fraction(folds, volume_fraction):
    case = serpentine_case(folds=folds, volume_fraction=volume_fraction)
    gmsh = gmsh_session()
    try:
        width, height = serpentine.generate_cell(gmsh, case.geometry, case.mesh)
        cad = sum(gmsh.model.occ.getMass(2, s) for _, s in gmsh.model.getEntities(2))
        meshed = mesh_area(gmsh)
        names = set(curve_groups(gmsh))
    finally:
        gmsh.finalize()
    assert (width, height) == (18.8, 18.8)
    assert serpentine_layout.layout(case.geometry).volume_fraction == pytest.approx(
        volume_fraction, rel=1e-9
    )
    exact = volume_fraction * width * height
    assert cad == pytest.approx(exact, rel=1e-6)
    assert meshed == pytest.approx(exact, rel=0.01)
    assert names == {"left", "right", "bottom", "top"}


@pytest.mark.parametrize("half_model", [True, False])
def test_strip_area_and_markers(half_model):
    case = serpentine_case(volume_fraction=0.75, half_model=half_model)
    geo = case.geometry
    lay = serpentine_layout.layout(geo)
    gmsh = gmsh_session()
    try:
        serpentine.generate(gmsh, geo, case.mesh)
        cad = sum(gmsh.model.occ.getMass(2, s) for _, s in gmsh.model.getEntities(2))
        meshed = mesh_area(gmsh)
        groups = curve_groups(gmsh)
        lengths = {name: total_length(gmsh, curves) for name, curves in groups.items()}
    finally:
        gmsh.finalize()
    strip = geo.length * (lay.top - lay.bottom)
    assert cad == pytest.approx(lay.volume_fraction * strip, rel=1e-6)
    assert meshed == pytest.approx(lay.volume_fraction * strip, rel=0.01)
    t = geo.ligament_thickness
    # Every edge crosses each ligament there at the apex wall of its middle fold, t wide.
    assert lengths["top"] == pytest.approx(geo.cells_x * t, rel=1e-9)
    assert lengths["left"] == pytest.approx(lengths["right"], rel=1e-9)
    assert lengths["left"] == pytest.approx((1 if half_model else 2) * geo.cells_y * t, rel=1e-9)
    assert lengths["precrack"] == pytest.approx(geo.precrack_cells * t, rel=1e-9)
    if half_model:
        assert "bottom" not in groups
        assert lengths["symmetry"] == pytest.approx(
            (geo.cells_x - geo.precrack_cells) * t, rel=1e-9
        )
    else:
        assert "symmetry" not in groups
        assert lengths["bottom"] == pytest.approx(geo.cells_x * t, rel=1e-9)


@pytest.mark.parametrize("folds", [3, 5, 7])
def test_volume_fraction_grows_with_the_width(folds):
    a, t = 18.8, 1.0
    w_min, w_max = serpentine_layout.width_range(a, t, folds)
    widths = np.linspace(w_min, w_max, 200)
    fractions = [serpentine_layout.volume_fraction(a, t, folds, w, 1.0) for w in widths]
    assert np.all(np.diff(fractions) > 0)
    # The limits: slits MIN_GAP t wide, slit ends MIN_FOLD_OFFSET t past the axis.
    span, gap, _ = serpentine_layout._dimensions(a, t, folds, w_max)
    assert gap == pytest.approx(serpentine_layout.MIN_GAP * t)
    _, _, offset = serpentine_layout._dimensions(a, t, folds, w_min)
    assert offset == pytest.approx(serpentine_layout.MIN_FOLD_OFFSET * t)
    target = 0.5 * (fractions[0] + fractions[-1])
    w = serpentine_layout.solve_width(a, t, folds, target, 1.0)
    assert serpentine_layout.volume_fraction(a, t, folds, w, 1.0) == pytest.approx(
        target, rel=1e-12
    )


def test_half_model_is_symmetric_about_the_crack_line():
    """The full strip is the half strip and its mirror image: twice the area, same walls."""
    half = serpentine_case(volume_fraction=0.5, half_model=True)
    full = serpentine_case(volume_fraction=0.5, half_model=False)
    areas = {}
    for name, case in (("half", half), ("full", full)):
        gmsh = gmsh_session()
        try:
            lay = serpentine_layout.layout(case.geometry)
            serpentine._solid(gmsh, lay, 0.0, lay.bottom, case.geometry.length, lay.top)
            areas[name] = sum(gmsh.model.occ.getMass(2, s) for _, s in gmsh.model.getEntities(2))
        finally:
            gmsh.finalize()
    assert areas["full"] == pytest.approx(2 * areas["half"], rel=1e-9)


def test_rupture_segments_lie_in_the_walls():
    case = serpentine_case(volume_fraction=0.75, cells_x=2)
    geo = case.geometry
    segments, section = serpentine_layout.rupture_segments(geo, case.mesh)
    assert section == pytest.approx(1 / 3)
    positions = sorted({s.position for s in segments})
    assert np.allclose(positions, [(9.4, 0.0), (28.2, 0.0)])
    gmsh = gmsh_session()
    try:
        lay = serpentine_layout.layout(
            geo, window=(0.0, -geo.height / 2, geo.length, geo.height / 2)
        )
        surfaces = serpentine._solid(gmsh, lay, 0.0, -geo.height / 2, geo.length, geo.height / 2)
        for seg in segments:
            for f in (0.0, 0.5, 1.0):
                x = seg.start[0] + f * (seg.end[0] - seg.start[0])
                y = seg.start[1] + f * (seg.end[1] - seg.start[1])
                assert any(gmsh.model.isInside(2, s, [x, y, 0.0]) for s in surfaces), (x, y)
    finally:
        gmsh.finalize()


@pytest.mark.parametrize(
    "geometry, key, words",
    [
        ({"volume_fraction": 0.97}, "geometry.volume_fraction", "out of reach"),
        ({"volume_fraction": 0.1}, "geometry.volume_fraction", "out of reach"),
        ({"volume_fraction": 0.75, "folds": 7}, "geometry.volume_fraction", "out of reach"),
        ({"folds": 4}, "geometry.folds", "must be odd"),
        ({"fillet_radius": 5.0, "volume_fraction": 0.3}, "geometry.fillet_radius", "does not fit"),
        ({"precrack_cells": 3}, "geometry.precrack_cells", "smaller than"),
    ],
)
def test_bad_geometry_names_the_key(geometry, key, words):
    with pytest.raises(CaseError, match=rf"{key}: .*{words}"):
        serpentine_case(**geometry)


def test_rupture_tracker_on_a_serpentine_strip(tmp_path):
    """A cut across one wall of a crack-line ligament is a rupture; half a wall is not."""
    from softfoam_app.geometry.cache import build_domain
    from softfoam_app.measure.ruptures import RuptureTracker
    from softfoam_app.models.foam import FoamModel

    case = case_from_dict(
        {
            "geometry": {
                "kind": "serpentine",
                "cells_x": 3,
                "cells_y": 1,
                "precrack_cells": 1,
                "volume_fraction": 0.75,
            },
            "mesh": {"band_half_height": 2.5, "transition": 3.0, "cache_dir": str(tmp_path)},
            "material": {},
            "loading": {},
            "solver": {},
            "output": {},
        }
    )
    model = FoamModel(build_domain(case), case)
    lay = serpentine_layout.layout(case.geometry)
    tracker = RuptureTracker(model, threshold=0.5, band=case.mesh.band_half_height)
    V, _ = model.W.sub(2).collapse()
    X = V.tabulate_dof_coordinates()[:, :2]

    def cut(region):
        model.w.x.array[model.phi_dofs] = np.where(region, 0.1, 1.0)
        model.w.x.scatter_forward()
        return tracker.update(1.0)

    column = 1.5 * lay.cell_size  # the second ligament on the crack line, beyond the pre-crack
    run = lay.pitch / 2  # centre-line of the run above the crack line
    assert cut(np.zeros(len(X), bool)) == []
    half = (np.abs(X[:, 0] - column) < 0.5) & (X[:, 1] > run) & (X[:, 1] < run + 0.7)
    assert cut(half) == []
    across = (np.abs(X[:, 0] - column) < 0.5) & (np.abs(X[:, 1] - run) < 0.7)
    # (RuptureTracker records one event per watched piece of the ligament, all alike.)
    events = cut(across)
    assert events and {e["x"] for e in events} == {column}
    assert tracker.tip() == pytest.approx(column)
    # The middle fold's apex wall, cut along the crack line (what a symmetric crack does).
    tracker.reset()
    apex_x = column + serpentine_layout._middle_side(1) * (lay.fold_offset + lay.gap / 2 + 0.5)
    apex = (np.abs(X[:, 0] - apex_x) < 0.8) & (X[:, 1] < 0.4)
    events = cut(apex)
    assert events and {e["x"] for e in events} == {column}
