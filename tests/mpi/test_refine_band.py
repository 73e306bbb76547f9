"""Nested refinement of the band (softfoam_app.geometry.refine): the band's cells split
into four, the rest left alone, the boundary markers carried over to the child facets.

Runs serially in the default suite and on 2 ranks in the MPI suite (the markers cross
the ranks' boundaries).
"""

import numpy as np
import pytest
import ufl
from dolfinx import fem, mesh
from mpi4py import MPI

from softfoam_app.geometry.cache import build_domain
from softfoam_app.geometry.refine import refine_band

pytestmark = pytest.mark.mpi

HALF = 1.0  # the tiny strip's band_half_height


@pytest.fixture
def domain(tmp_path):
    from tests.conftest import tiny_strip

    folder = MPI.COMM_WORLD.bcast(str(tmp_path), root=0)
    return build_domain(tiny_strip(f"{folder}/meshes"), MPI.COMM_WORLD)


def _total(msh, form) -> float:
    return msh.comm.allreduce(fem.assemble_scalar(fem.form(form)), op=MPI.SUM)


def _marked_lengths(domain) -> dict[int, float]:
    ds = ufl.Measure("ds", domain=domain.mesh, subdomain_data=domain.facet_tags)
    one = fem.Constant(domain.mesh, 1.0)
    return {m: _total(domain.mesh, one * ds(m)) for m in domain.markers.values()}


def _points(comm, xy) -> set:
    return set(map(tuple, np.round(np.concatenate(comm.allgather(xy)), 10)))


def test_nested_and_the_band_split(domain):
    """Every node of the parent is a node of the child, and every edge of the band is
    split at its midpoint (so each band cell is split into four); the area is kept."""
    refined = refine_band(domain, HALF, 1)
    comm, parent = domain.mesh.comm, domain.mesh
    parent.topology.create_entities(1)
    n = parent.topology.index_map(1).size_local
    nodes = mesh.entities_to_geometry(parent, 1, np.arange(n, dtype=np.int32))
    edges = parent.geometry.x[nodes][:, :, :2]
    band = (np.abs(edges[:, :, 1]) <= HALF + 1e-12).all(axis=1)
    child = _points(comm, refined.mesh.geometry.x[:, :2])
    assert _points(comm, parent.geometry.x[:, :2]) <= child
    midpoints = _points(comm, edges[band].mean(axis=1))
    assert len(midpoints) > 10 and midpoints <= child
    area = [_total(d.mesh, fem.Constant(d.mesh, 1.0) * ufl.dx) for d in (domain, refined)]
    assert area[1] == pytest.approx(area[0], rel=1e-12)


def test_markers_cover_the_same_boundary(domain):
    before = _marked_lengths(domain)
    refined = refine_band(domain, HALF, 2)
    after = _marked_lengths(refined)
    assert sum(length > 0 for length in before.values()) >= 5, before
    for marker, length in before.items():
        assert after[marker] == pytest.approx(length, rel=1e-12, abs=1e-12), marker
    # and every child of a marked facet is marked: the count of marked facets on the
    # crack line (fully inside the band) grows fourfold
    precrack = domain.markers["precrack"]
    count = lambda d: d.mesh.comm.allreduce(  # noqa: E731
        int(np.sum(d.facet_tags.values == precrack)), op=MPI.SUM
    )
    assert count(refined) >= 4 * count(domain) > 0
