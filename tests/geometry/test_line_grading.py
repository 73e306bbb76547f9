"""mesh.line_grading (geometry/grading.py): the band's nodes moved towards a bulk strip's
crack line, and what it is for: G of a slow steady crack closer to the 1D closed form on
the same dofs, because the strain energy the first row keeps in the wake falls."""

from pathlib import Path

import numpy as np
import pytest
from mpi4py import MPI

import softfoam_app  # noqa: F401  (dolfinx_solver before dolfinx)
from softfoam_app.case.loading import load_case
from softfoam_app.geometry.grading import line_grading

CASE = Path(__file__).parents[1] / "cases" / "steady_strip.yaml"
GAMMA_BULK = 2.0268


@pytest.mark.parametrize("a", [0.0625, 0.25, 0.6])
def test_the_map_keeps_line_and_edge_and_sets_the_first_row(a):
    t = np.linspace(0, 1, 100001)
    s = line_grading(t, a)
    slope = np.gradient(s, t)
    assert s[0] == 0 and s[-1] == pytest.approx(1, abs=1e-15)
    assert slope[0] == pytest.approx(a, rel=1e-3)
    assert slope[-1] == pytest.approx(1, abs=1e-3)
    assert slope.min() > 0  # one-to-one: no cell turns over
    assert slope.max() == pytest.approx(1 + (1 - a) / 3, rel=1e-4)


def _domain(tmp_path, a):
    from softfoam_app.geometry.cache import build_domain

    case = load_case(CASE, [f"mesh.cache_dir={tmp_path / 'meshes'}", f"mesh.line_grading={a}"])
    return case, build_domain(case, MPI.COMM_WORLD)


def test_graded_mesh_moves_only_band_nodes_off_the_line(tmp_path):
    case, plain = _domain(tmp_path, 1.0)
    _, graded = _domain(tmp_path, 0.25)
    assert graded.mesh_file == plain.mesh_file  # the cached file is shared
    x0, x1 = plain.mesh.geometry.x, graded.mesh.geometry.x
    assert x0.shape == x1.shape
    np.testing.assert_array_equal(x0[:, 0], x1[:, 0])
    Y = case.mesh.band_half_height
    fixed = (np.abs(x0[:, 1]) >= Y) | (x0[:, 1] == 0)
    np.testing.assert_array_equal(x0[fixed, 1], x1[fixed, 1])
    moved = ~fixed
    assert moved.sum() > 100
    assert np.all(np.abs(x1[moved, 1]) < np.abs(x0[moved, 1]))
    # the lowest nodes above the line come a quarter of the way down, or nearly
    low = moved & (np.abs(x0[:, 1]) < 0.1 * Y)
    np.testing.assert_allclose(x1[low, 1] / x0[low, 1], 0.25, rtol=0.35)


@pytest.mark.slow
def test_grading_brings_slow_steady_G_towards_the_closed_form(tmp_path):
    from softfoam_app.steady import solve_points

    def slow_point(a):
        case = load_case(
            CASE,
            [
                f"mesh.cache_dir={tmp_path / 'meshes'}",
                f"mesh.line_grading={a}",
                "steady.speeds=[0.3, 0.01]",
            ],
        )
        return min(solve_points(case)["points"], key=lambda p: p["v"])

    plain, graded = slow_point(1.0), slow_point(0.25)
    assert graded["wake_strain_energy"] < 0.85 * plain["wake_strain_energy"]
    assert abs(graded["G"] - GAMMA_BULK) < 0.5 * abs(plain["G"] - GAMMA_BULK)
    assert graded["G"] > GAMMA_BULK  # still above it at this size (h = 0.5 r)
    # the wake's mid-line is not quite broken, and more so where its first row is thin
    assert 0 < plain["wake_line_phi"] < graded["wake_line_phi"] < 0.1
