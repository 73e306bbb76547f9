"""The band of the reduced strip (geometry.lattice_layout.band_height, resolved_rows_problem).

- The band's top edge crosses walls and never runs along one, where they carry no moment:
  a horizontal mirror line (the pores of a window around it, reflected about it, are the
  same pores) or, for the armchair and the triangle, whose mirror lines run along walls,
  the line through the midpoints of the walls it crosses.
- A band of 0 rows, or of more rows than the strip has, is refused with the key and what
  to change; 1 to cells_y rows are accepted.
- A band that starts behind the pre-crack's tip (geometry.resolved_behind) starts within
  half a cell before the asked-for point, on a vertical line clear of every node of the
  lattice (so it never runs along a wall); it is refused without a reduced strip, when it
  would resolve the whole pre-crack, and on a full model.
"""

from __future__ import annotations

import math

import pytest

from softfoam_app.case.loading import case_from_dict
from softfoam_app.errors import CaseError
from softfoam_app.geometry import lattice_layout
from softfoam_app.geometry.lattice_layout import (
    _ligaments,
    _pore_centres,
    band_height,
    band_start,
    resolved_rows_problem,
)

L = 4.2


def pore_set(pores, y0, y1, flip_about=None):
    out = set()
    for p in pores:
        if not y0 <= p.y <= y1:
            continue
        y, angle = p.y, p.angle
        if flip_about is not None:
            y, angle = 2 * flip_about - y, -angle
        period = 2 * math.pi / p.sides
        out.add((round(p.x, 6), round(y, 6), round(angle % period, 6) % round(period, 6)))
    return out


def is_mirror_line(kind, y):
    half = 1.93 * L  # no pore centre on the window edges
    pores = _pore_centres(kind, L, 0.0, 6 * L, y - 2 * half, y + 2 * half)
    original = pore_set(pores, y - half, y + half)
    assert original
    return pore_set(pores, y - half, y + half, flip_about=y) == original


def walls_at(kind, y):
    """(ligaments with an end on the line y, ligaments crossing it) in a window of 6 l."""
    pores = _pore_centres(kind, L, 0.0, 6 * L, y - 2 * L, y + 2 * L)
    ends, crossing = [], []
    for g in _ligaments(pores, L):
        if not 0.5 * L < g.midpoint[0] < 5.5 * L:
            continue
        side = [round((p[1] - y) / L, 9) for p in (g.start, g.end)]
        if 0 in side:
            ends.append(g)
        elif side[0] * side[1] < 0:
            crossing.append(g)
    return ends, crossing


@pytest.mark.parametrize(
    "kind", ["honeycomb_zigzag", "honeycomb_armchair", "square", "square45", "triangle"]
)
@pytest.mark.parametrize("rows", [1, 2, 3])
def test_band_edge_meets_walls_where_they_carry_no_moment(kind, rows):
    # The edge crosses walls and never runs along one; it is a mirror line, or it passes
    # through the midpoint of every wall it meets (a centre of the lattice's two-fold
    # rotation), where no wall of the periodic lattice carries a moment.
    y = band_height(kind, L, rows)
    assert 0 < y < band_height(kind, L, rows + 1)
    ends, crossing = walls_at(kind, y)
    assert crossing or ends
    assert not [g for g in ends if abs(g.start[1] - g.end[1]) < 1e-9 * L], "a wall along it"
    if is_mirror_line(kind, y):
        return
    assert not ends
    assert all(abs(g.midpoint[1] - y) < 1e-9 * L for g in crossing)


@pytest.mark.parametrize("kind", ["honeycomb_armchair", "triangle"])
def test_their_mirror_lines_run_along_walls(kind):
    # Why those two kinds' bands stop off their mirror lines: the line a row of cells
    # below the edge is a mirror line, and walls lie along it.
    y = band_height(kind, L, 2) - lattice_layout.cell_size(kind, L)[1] / 2
    assert is_mirror_line(kind, y)
    ends, _ = walls_at(kind, y)
    assert [g for g in ends if abs(g.start[1] - g.end[1]) < 1e-9 * L]


@pytest.mark.parametrize("kind", ["honeycomb_armchair", "triangle"])
def test_a_line_off_the_mirror_lines_is_not_one(kind):
    # The check above can fail: a quarter row off the band edge is no mirror line.
    y = band_height(kind, L, 2) + lattice_layout.cell_size(kind, L)[1] / 4
    half = 1.93 * L  # no pore centre on the window edges
    pores = _pore_centres(kind, L, 0.0, 6 * L, y - 2 * half, y + 2 * half)
    assert pore_set(pores, y - half, y + half, flip_about=y) != pore_set(pores, y - half, y + half)


def test_band_rows_refused_with_the_key():
    assert "geometry.resolved_rows: 0 rows" in resolved_rows_problem(0, 4)
    message = resolved_rows_problem(5, 4)
    assert "geometry.resolved_rows (5)" in message and "at most 4" in message
    assert all(resolved_rows_problem(k, 4) is None for k in range(1, 5))


def lattice_case(kind="honeycomb_zigzag", **geometry):
    geometry = {"kind": kind, "cells_x": 12, "cells_y": 4, "precrack_cells": 6, **geometry}
    return case_from_dict(
        {
            "geometry": geometry,
            "mesh": {},
            "material": {},
            "loading": {"hold_stretches": [2.5]},
            "solver": {},
            "output": {},
        },
        "c.yaml",
    )


@pytest.mark.parametrize(
    "kind, half", [("honeycomb_zigzag", True), ("honeycomb_armchair", False), ("triangle", False)]
)
@pytest.mark.parametrize("behind", [1, 2, 5])
def test_band_start_cuts_walls_between_their_ends(kind, half, behind):
    geo = lattice_case(kind, half_model=half).geometry.model_copy(
        update={"resolved_rows": 2, "resolved_behind": behind}
    )
    width = lattice_layout.cell_size(kind, L)[0]
    target = geo.precrack_length - behind * width
    x = band_start(geo)
    assert target - width / 2 - 1e-9 <= x <= target + 1e-9
    pores = _pore_centres(kind, L, x - width, x + width, -2 * L, 4 * L)
    nodes = [p for g in _ligaments(pores, L) for p in (g.start, g.end)]
    assert min(abs(px - x) for px, _ in nodes) > 0.1 * L


def test_band_start_is_0_without_resolved_behind():
    assert band_start(lattice_case(resolved_rows=2).geometry) == 0.0


@pytest.mark.parametrize(
    "geometry, words",
    [
        ({"resolved_behind": 2}, "only a reduced strip"),
        ({"resolved_rows": 2, "resolved_behind": 6}, "give at most 5"),
        (
            {
                "kind": "honeycomb_armchair",
                "half_model": False,
                "resolved_rows": 2,
                "resolved_behind": 2,
            },
            "for a half model only",
        ),
    ],
)
def test_resolved_behind_refused_with_the_key(geometry, words):
    with pytest.raises(CaseError) as info:
        lattice_case(**geometry)
    message = str(info.value)
    assert message.startswith("c.yaml: geometry") and "resolved_behind" in message
    assert words in message
