"""mesh.periodic: a lattice strip meshed as translates of one cell column. Every node of a
full column (of the lattice, or of a reduced strip's continuum) whose image a cell width
further lies in a full column of the same kind has a node there, to round-off. gmsh's
mesh of the whole strip has no such correspondence (these strips fail the test without
mesh.periodic; on the 8-row reduced strip at 0.5 elements across, 30 of its 2 765
interior nodes miss by up to 0.39 r, 2026-12-25). Fully resolved and reduced strips, and a
reduced strip whose band ends ahead of the pre-crack's tip (geometry.resolved_ahead)."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import tiny_honeycomb
from scipy.spatial import cKDTree

from softfoam_app.geometry.cache import build_domain
from softfoam_app.geometry.lattice_layout import (
    CONTINUUM_TAG,
    band_end,
    band_height,
    band_start,
    cell_size,
    column_offset,
)
from softfoam_app.solve.treadmill import last_column_end

STRIPS = {
    "resolved": ["geometry.cells_x=7", "geometry.cells_y=2", "geometry.volume_fraction=0.09"],
    "reduced": [
        "geometry.cells_x=8",
        "geometry.cells_y=4",
        "geometry.precrack_cells=3",
        "geometry.volume_fraction=0.09",
        "geometry.resolved_rows=2",
        "geometry.resolved_behind=2",
        "mesh.band_half_height=1.0",
        "loading.hold_stretches=[2.0]",
    ],
}


@pytest.mark.parametrize("strip", STRIPS)
def test_every_full_column_is_a_translate_of_its_neighbour(tmp_path, strip):
    case = tiny_honeycomb(tmp_path, [*STRIPS[strip], "mesh.periodic=true"])
    geo = case.geometry
    x = build_domain(case).mesh.geometry.x[:, :2]
    P = cell_size(geo.kind, geo.ligament_length)[0]
    # full columns [c + k P, c + (k + 1) P] whose image column is full too; on a reduced
    # strip from the band's start, which is a cut
    c = column_offset(geo)
    first = band_start(geo) if geo.reduced else c
    last = last_column_end(geo.length, P, c)
    inner = (x[:, 0] >= first - 1e-9) & (x[:, 0] + P <= last + 1e-9)
    if geo.reduced:  # the continuum's columns start elsewhere: one more period off the ends
        edge = band_height(geo.kind, geo.ligament_length, geo.resolved_rows)
        beyond = x[:, 1] > edge + 1e-9
        inner &= ~beyond | ((x[:, 0] >= first + P) & (x[:, 0] + 2 * P <= last))
    assert inner.sum() > 100
    miss, _ = cKDTree(x).query(x[inner] + [P, 0.0])
    assert miss.max() < 1e-9 * geo.length


def test_a_band_that_ends_ahead_has_whole_columns_on_both_sides_of_its_end(tmp_path):
    """geometry.resolved_ahead: the band's columns are translates up to its end, which is a
    column cut; the continuum beyond it, down to the crack line, is cut into translates
    too; and the band's end is where the lattice's cells stop."""
    settings = [*STRIPS["reduced"], "geometry.cells_x=12", "mesh.periodic=true"]
    settings += ["geometry.resolved_ahead=4", "loading.treadmill_path=30"]
    case = tiny_honeycomb(tmp_path, settings)
    geo = case.geometry
    domain = build_domain(case)
    msh = domain.mesh
    x = msh.geometry.x[:, :2]
    P = cell_size(geo.kind, geo.ligament_length)[0]
    start, end = band_start(geo), band_end(geo)
    assert geo.precrack_length + 4 * P <= end < geo.precrack_length + 5 * P
    assert abs((end - column_offset(geo)) / P - round((end - column_offset(geo)) / P)) < 1e-9
    # every lattice cell lies in the band, x <= end; continuum cells lie beyond it too
    cells = msh.geometry.dofmaps[0]
    continuum = domain.cell_tags.find(CONTINUUM_TAG)
    lattice = np.setdiff1d(np.arange(cells.shape[0]), continuum)
    assert x[cells[lattice], 0].max() <= end + 1e-9
    edge = band_height(geo.kind, geo.ligament_length, geo.resolved_rows)
    ahead = x[cells[continuum]].mean(axis=1)
    assert ((ahead[:, 0] > end) & (ahead[:, 1] < edge)).sum() > 0
    tree = cKDTree(x)
    band = (x[:, 1] < edge - 1e-9) & (x[:, 0] >= start - 1e-9) & (x[:, 0] + P <= end + 1e-9)
    assert band.sum() > 100
    miss, _ = tree.query(x[band] + [P, 0.0])
    assert miss.max() < 1e-9 * geo.length
    # the continuum's columns, away from the band's start and end and the strip's end
    last = last_column_end(geo.length, P, column_offset(geo)) - P
    far = (x[:, 1] > edge + 1e-9) | (x[:, 0] > end + 1e-9)
    far &= (x[:, 0] >= start + P) & (x[:, 0] + P <= last)
    far &= (x[:, 0] + P < end - P) | (x[:, 0] > end + P)
    assert far.sum() > 20
    miss, _ = tree.query(x[far] + [P, 0.0])
    assert miss.max() < 1e-9 * geo.length
