"""Nested refinement of a strip's band: every cell of the band split into four, the same
cells each time, so that a family of meshes differs by h alone.

A mesh study on meshes generated afresh at each size compares meshes whose cells differ
in shape as well as size (the unstructured band's G(h) scatters about a smooth curve);
refining one mesh keeps the shape of every cell, and G(h) follows its asymptotic law.
The facet markers are carried over geometrically: a child facet takes the marker of the
parent facet whose segment holds its midpoint.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from dolfinx import mesh as dmesh

from softfoam_app.geometry.cache import Domain

CHUNK = 4096  # child facets tested against every marked segment at a time


def _marked_segments(msh, tags):
    """Every rank's marked facets as segments (n, 2, 2) and their markers."""
    msh.topology.create_connectivity(1, 2)
    nodes = dmesh.entities_to_geometry(msh, 1, tags.indices)
    segments = msh.geometry.x[nodes][:, :, :2]
    comm = msh.comm
    return np.concatenate(comm.allgather(segments)), np.concatenate(comm.allgather(tags.values))


def _retag(parent, tags, child):
    segments, values = _marked_segments(parent, tags)
    child.topology.create_entities(1)
    child.topology.create_connectivity(1, 2)
    imap = child.topology.index_map(1)
    facets = np.arange(imap.size_local + imap.num_ghosts, dtype=np.int32)
    mid = dmesh.compute_midpoints(child, 1, facets)[:, :2]
    a, ab = segments[:, 0], segments[:, 1] - segments[:, 0]
    length = np.linalg.norm(ab, axis=1)
    tol = 1e-9 * max(float(length.max(initial=1.0)), 1.0)
    found, marker = [], []
    for start in range(0, len(mid), CHUNK):
        p = mid[start : start + CHUNK, None, :] - a[None]  # (chunk, n, 2)
        along = (p * ab[None]).sum(-1) / length**2
        off = np.abs(p[..., 0] * ab[None, :, 1] - p[..., 1] * ab[None, :, 0]) / length
        hit = (off < tol) & (along > -1e-9) & (along < 1 + 1e-9)
        rows, cols = np.nonzero(hit)
        rows, first = np.unique(rows, return_index=True)
        found.append(facets[start + rows])
        marker.append(values[cols[first]])
    found = np.concatenate(found) if found else np.zeros(0, np.int32)
    marker = np.concatenate(marker) if marker else np.zeros(0, np.int32)
    order = np.argsort(found)
    return dmesh.meshtags(child, 1, found[order], marker[order].astype(np.int32))


def refine_band(domain: Domain, half_height: float, times: int) -> Domain:
    """The domain with every cell within |y| <= half_height split into four, `times`
    times (cells at the band's edge are split into two or three to stay conforming)."""
    msh, tags = domain.mesh, domain.facet_tags
    for _ in range(times):
        msh.topology.create_entities(1)
        msh.topology.create_connectivity(1, 2)
        edges = dmesh.locate_entities(msh, 1, lambda x: np.abs(x[1]) <= half_height * (1 + 1e-12))
        child, _, _ = dmesh.refine(msh, edges)
        tags = _retag(msh, tags, child)
        msh = child
    return replace(domain, mesh=msh, facet_tags=tags, cell_tags=None, generated=False)
