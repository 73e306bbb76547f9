"""W_eff of a lattice: the mirror cell against a larger, independently meshed block."""

from __future__ import annotations

import numpy as np
import pytest
from mpi4py import MPI

from softfoam_app.case.loading import case_from_dict
from softfoam_app.geometry import lattice_layout
from softfoam_app.measure.effective import effective_energy_curve, mesh_block


def block_curve(case, rows, columns, stretches, elements="P1P1"):
    data, size = mesh_block(case, rows, columns)
    return effective_energy_curve(
        data.mesh, data.facet_tags, lattice_layout.MARKERS, case.material, stretches, size, elements
    )


@pytest.mark.parametrize("kind", ["honeycomb_zigzag", "square45"])
def test_mirror_cell_equals_a_block_of_cells(kind):
    """Four by two cells, meshed on their own, store the same energy per area (1 %)."""
    case = case_from_dict(
        {
            "geometry": {"kind": kind, "half_model": False, "volume_fraction": 0.2},
            "mesh": {"band_half_height": 1.0, "elements_across_far": 3.0},
            "material": {"scatter": {"relative_std": 0.0}},
            "loading": {},
            "solver": {},
            "output": {},
        }
    )
    stretches = [1.3, 2.0]
    cell = block_curve(case, 1, 1, stretches)
    block = block_curve(case, 2, 4, stretches)
    for w_cell, w_block in zip(cell["W_eff"], block["W_eff"]):
        assert w_block == pytest.approx(w_cell, rel=0.01)
    # A foam is softer than its solid, which is softer than nothing.
    from softfoam_app.materials.closed_form import uniaxial_state

    bulk = uniaxial_state(2.0, 0.2, 200.0)["energy_density"]
    assert 0 < cell["W_eff"][1] < 0.2 * bulk


def test_quadratic_walls_give_the_modulus_at_the_shipped_elements_across():
    """The 9 % zigzag honeycomb's small-strain modulus (the slope of the nominal stress over
    stretches 1.01-1.04): with P2 walls at the shipped 1.5 elements across it is within
    5 % of P2 walls at 3 across (1.5 % here, 2 % from the converged value), and with P1
    walls at 1.5 across it is more than 1.2 times too stiff (1.39 here;
    benchmarks/wall_discretisation.py, docs/theory/reduced_strip.md)."""

    def modulus(elements, across):
        case = case_from_dict(
            {
                "geometry": {"kind": "honeycomb_zigzag", "half_model": False},
                "mesh": {"elements_across": across, "elements_across_far": across},
                "material": {"scatter": {"relative_std": 0.0}},
                "loading": {},
                "solver": {},
                "output": {},
            }
        )
        stretches = [1.01, 1.02, 1.03, 1.04]
        curve = block_curve(case, 1, 1, stretches, elements)
        return np.polyfit(curve["stretch"], curve["nominal_stress"], 1)[0]

    reference = modulus("P2P1", 3.0)
    assert modulus("P2P1", 1.5) == pytest.approx(reference, rel=0.05)
    assert modulus("P1P1", 1.5) > 1.2 * reference


def test_cell_block_measures_w_eff_on_a_block_meshed_as_one(tmp_path):
    """mesh.cell_block: W_eff on n x n mirror cells meshed as one. Where elements are wider
    than the walls (0.5 across) the single cell's half walls on its edges mesh differently
    from whole ones: the 9 % armchair's block of 2 stores 2.3 % less than its cell at
    stretch 2.08 (measured 2026-12-23; its strip 4.2 % less). The key's value is exactly the
    block's own curve, per unit of the block's area."""
    from softfoam_app.measure.effective import effective_energies

    def armchair(block):
        return case_from_dict(
            {
                "geometry": {"kind": "honeycomb_armchair", "half_model": False},
                "mesh": {
                    "band_half_height": 1.0,
                    "elements_across": 0.5,
                    "elements_across_far": 0.5,
                    "cell_block": block,
                    "cache_dir": str(tmp_path),
                },
                "material": {"scatter": {"relative_std": 0.0}},
                "loading": {"hold_stretches": [2.08]},
                "solver": {},
                "output": {},
            }
        )

    single = effective_energies(armchair(1), MPI.COMM_SELF)["W_eff"][0]
    blocked = effective_energies(armchair(2), MPI.COMM_SELF)["W_eff"][0]
    by_hand = block_curve(armchair(1), 2, 2, [2.08])["W_eff"][0]
    assert blocked == pytest.approx(by_hand, rel=1e-6)
    assert 0.015 < 1 - blocked / single < 0.035


def _triangle(cache_dir):
    return case_from_dict(
        {
            "geometry": {
                "kind": "triangle",
                "half_model": False,
                "volume_fraction": 0.2,
                "fillet_radius": 0.5,
            },
            "mesh": {
                "band_half_height": 1.0,
                "elements_across": 0.5,
                "elements_across_far": 0.5,
                "cache_dir": str(cache_dir),
            },
            "material": {"scatter": {"relative_std": 0.0}},
            "loading": {"hold_stretches": [1.3]},
            "solver": {},
            "output": {},
        }
    )


def test_a_column_lets_the_triangles_horizontal_walls_buckle(tmp_path):
    """The mirror cell holds the triangle's horizontal walls straight on its mirror lines. A
    column of two cells with a load imperfection, released, bows its inner row: it stores
    less than the cell (about 1 % at stretch 1.3, measured 2026-12-24) and narrows more. On
    one cell (every wall on a mirror line) the released state is the cell's own."""
    from softfoam_app.measure.effective import buckled_column_curve, mirror_cell_curve

    case = _triangle(tmp_path)
    cell = mirror_cell_curve(case, [1.3], MPI.COMM_SELF)
    (one,) = buckled_column_curve(case, 1, 0.1, [1.3])
    (two,) = buckled_column_curve(case, 2, 0.1, [1.3])
    assert one["balanced"] and two["balanced"]
    assert one["W_eff"] == pytest.approx(cell["W_eff"][0], rel=1e-6)
    assert one["lateral_stretch"] == pytest.approx(cell["lateral_stretch"][0], rel=1e-6)
    assert 0.005 < 1 - two["W_eff"] / cell["W_eff"][0] < 0.02
    assert two["lateral_stretch"] < cell["lateral_stretch"][0] - 0.01


def test_the_triangle_warns_that_its_mirror_cell_overstates_g():
    from softfoam_app.measure.effective import mirror_cell_caveat

    assert "gamma_0_released" in mirror_cell_caveat("triangle")
    assert mirror_cell_caveat("honeycomb_zigzag") is None
