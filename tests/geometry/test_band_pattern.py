"""mesh.band_pattern: structured (geometry/bulk_strip.py): the bulk strip's band a grid of
size_band squares cut into right triangles, the rest of the strip meshed as before."""

from pathlib import Path

import numpy as np
import pytest
from mpi4py import MPI

import softfoam_app  # noqa: F401  (dolfinx_solver before dolfinx)
from softfoam_app.case.loading import load_case

CASE = Path(__file__).parents[1] / "cases" / "steady_strip.yaml"


def _domain(tmp_path, *sets):
    from softfoam_app.geometry.cache import build_domain

    case = load_case(CASE, [f"mesh.cache_dir={tmp_path / 'meshes'}", *sets])
    return case, build_domain(case, MPI.COMM_WORLD)


def _triangles(domain):
    x = domain.mesh.geometry.x[:, :2]
    p = x[domain.mesh.geometry.dofmaps[0]]
    e1, e2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    return p, 0.5 * (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])


@pytest.mark.parametrize("half", [True, False])
def test_the_band_is_a_grid_of_right_triangles(tmp_path, half):
    case, domain = _domain(tmp_path, "mesh.band_pattern=structured", f"geometry.half_model={half}")
    g, h, b = case.geometry, case.mesh.size_band, case.mesh.band_half_height
    p, area = _triangles(domain)
    assert np.all(area > 0)  # one orientation, both sides of the crack line
    bottom = 0.0 if half else -g.height / 2
    assert area.sum() == pytest.approx(g.length * (g.height / 2 - bottom), rel=1e-12)
    band = np.abs(p[:, :, 1]).max(axis=1) <= b + 1e-9
    sides = 1 if half else 2
    assert band.sum() == sides * 2 * round(g.length / h) * round(b / h)
    np.testing.assert_allclose(area[band], h * h / 2, rtol=1e-9)
    corners = p[band].reshape(-1, 2) / h
    np.testing.assert_allclose(corners, np.round(corners), atol=1e-9)  # nodes on the grid
    # each triangle has one diagonal; the diagonals alternate, both directions equally
    slopes = []
    for tri in p[band]:
        for i, j in ((0, 1), (1, 2), (0, 2)):
            d = tri[j] - tri[i]
            if abs(abs(d[0]) - h) < 1e-9 and abs(abs(d[1]) - h) < 1e-9:
                slopes.append(np.sign(d[0] * d[1]))
    assert len(slopes) == band.sum()
    assert abs(np.sum(slopes)) <= 0.1 * len(slopes)


@pytest.mark.parametrize("half", [True, False])
def test_the_boundaries_are_marked_as_the_unstructured_strip_s(tmp_path, half):
    sets = (f"geometry.half_model={half}",)
    case, plain = _domain(tmp_path, *sets)
    _, grid = _domain(tmp_path, *sets, "mesh.band_pattern=structured")
    assert grid.mesh_file != plain.mesh_file
    g, h = case.geometry, case.mesh.size_band
    for name, tag in plain.markers.items():
        n_plain = int((plain.facet_tags.values == tag).sum())
        n_grid = int((grid.facet_tags.values == tag).sum())
        assert (n_grid > 0) == (n_plain > 0), name
    precrack = grid.markers["precrack"]
    assert (grid.facet_tags.values == precrack).sum() == round(g.precrack_length / h)
    if half:
        line = grid.markers["symmetry"]
        assert (grid.facet_tags.values == line).sum() == round((g.length - g.precrack_length) / h)


def test_the_default_keeps_the_cache_key():
    plain = load_case(CASE, [])
    named = load_case(CASE, ["mesh.band_pattern=unstructured"])
    grid = load_case(CASE, ["mesh.band_pattern=structured"])
    assert plain.mesh_key() == named.mesh_key() != grid.mesh_key()
