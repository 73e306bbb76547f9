"""A strip read from an external mesh file (anything meshio reads), converted into the cache.

The file is converted once, on rank 0, into a gmsh 2.2 ascii .msh that carries the
project's own facet markers (those of bulk_strip), so that the model and the cache read
it exactly like a generated mesh: gmsh.open on rank 0, then dolfinx.io.gmsh.model_to_mesh
distributes it. Everything the model relies on is checked here, with the case key that
would fix it: triangles only, the tags named in markers present, the extent that the
geometry section states, the pre-crack and the crack line on y = 0.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np

from softfoam_app.case.geometry import MeshFile
from softfoam_app.case.schema import Case
from softfoam_app.errors import MeshError
from softfoam_app.geometry.bulk_strip import MARKERS

# Bump when the conversion changes, to retire converted meshes in the cache.
CONVERTER_VERSION = 2
# Cell types a triangle mesh may carry besides its triangles; vertices (gmsh's physical
# points) are dropped.
FACET_TYPE, IGNORED_TYPES = "line", ("vertex",)


def mesh_key(case: Case) -> str:
    """Cache key: the file's bytes and the geometry section (its path aside: a moved or
    copied file keeps its converted mesh)."""
    geometry = case.geometry
    digest = hashlib.sha256(Path(geometry.path).read_bytes())
    payload = {
        "geometry": geometry.model_dump(mode="json", exclude={"path"}),
        "converter_version": CONVERTER_VERSION,
    }
    digest.update(json.dumps(payload, sort_keys=True).encode())
    return digest.hexdigest()[:16]


def generate_file(case: Case, path: Path, part: str) -> None:
    """Write the case's mesh as gmsh 2.2 ascii to path (called on rank 0 only)."""
    if part != "strip":
        raise MeshError(f"{case.geometry.path}: an external mesh has no {part} mesh")
    points, triangles, lines, tags = read(case.geometry)
    import meshio

    xyz = np.column_stack([points, np.zeros(len(points))])
    mesh = meshio.Mesh(
        xyz,
        [("triangle", triangles), ("line", lines)],
        cell_data={
            "gmsh:physical": [np.ones(len(triangles), dtype=np.int32), tags],
            "gmsh:geometrical": [np.ones(len(triangles), dtype=np.int32), tags],
        },
    )
    meshio.write(path, mesh, file_format="gmsh22", binary=False)


def read(geometry: MeshFile) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(points (n, 2), triangles, marked lines, their tags as in MARKERS), checked."""
    import meshio

    source = geometry.path
    try:
        mesh = meshio.read(source)
    except Exception as exc:  # meshio raises many types; any of them means unreadable
        raise MeshError(f"geometry.path: meshio cannot read {source} ({exc})") from None
    found = sorted({block.type for block in mesh.cells} - set(IGNORED_TYPES))
    if "triangle" not in found or set(found) - {"triangle", FACET_TYPE}:
        raise MeshError(
            f"{source}: only 2D linear triangles (with line facets) are supported; "
            f"the file has cell types {', '.join(found) or 'none'}"
        )
    if geometry.cell_data not in mesh.cell_data:
        raise MeshError(
            f"geometry.cell_data: {source} has no cell data {geometry.cell_data!r} "
            f"(it has: {', '.join(mesh.cell_data) or 'none'})"
        )
    points = np.asarray(mesh.points, dtype=float)
    if points.shape[1] == 3:
        if np.any(points[:, 2] != 0):
            raise MeshError(
                f"{source}: points with z != 0; a plane mesh in the x-y plane is expected"
            )
        points = points[:, :2]
    triangles = np.concatenate([b.data for b in mesh.cells if b.type == "triangle"])
    blocks = [
        (b.data, data)
        for b, data in zip(mesh.cells, mesh.cell_data[geometry.cell_data])
        if b.type == FACET_TYPE
    ]
    lines = np.concatenate([d for d, _ in blocks]) if blocks else np.zeros((0, 2), int)
    line_tags = (
        np.concatenate([np.asarray(t).reshape(-1) for _, t in blocks]).astype(int)
        if blocks
        else np.zeros(0, int)
    )

    present = sorted({int(t) for t in line_tags})
    keep = np.zeros(len(lines), dtype=bool)
    tags = np.zeros(len(lines), dtype=np.int32)
    for name, tag in geometry.markers.items():
        chosen = line_tags == tag
        if not chosen.any():
            raise MeshError(
                f"geometry.markers.{name}: no line cell of {source} has tag {tag} "
                f"in {geometry.cell_data!r} (tags present on lines: "
                f"{present or 'none'})"
            )
        keep |= chosen
        tags[chosen] = MARKERS[name]
    lines, tags = lines[keep], tags[keep]
    _check_triangles(geometry, points, triangles)
    _check_facets(geometry, triangles, lines, tags)

    # Keep only the triangles' nodes, numbered from 0 (gmsh and dolfinx need no orphans).
    used, triangles = np.unique(triangles, return_inverse=True)
    triangles = triangles.reshape(-1, 3)
    points = points[used]
    lines = np.searchsorted(used, lines)
    points = _check_extent(geometry, points, triangles, lines, tags)
    return points, triangles.astype(np.int64), lines.astype(np.int64), tags


def _check_triangles(geometry: MeshFile, points, triangles) -> None:
    """Every triangle must name three different, existing nodes and have an area: dolfinx
    builds its topology from them without checking, and a degenerate one crashes it."""
    source = geometry.path
    triangles = np.asarray(triangles)
    if triangles.size and (triangles.min() < 0 or triangles.max() >= len(points)):
        raise MeshError(
            f"{source}: a triangle names node {int(triangles.max()) + 1}, but the "
            f"file has {len(points)} nodes"
        )
    repeated = (
        (triangles[:, 0] == triangles[:, 1])
        | (triangles[:, 1] == triangles[:, 2])
        | (triangles[:, 0] == triangles[:, 2])
    )
    if repeated.any():
        k = int(np.flatnonzero(repeated)[0])
        raise MeshError(
            f"{source}: {int(repeated.sum())} degenerate triangle(s), a node "
            f"repeated (the first is triangle {k + 1}, nodes "
            f"{' '.join(str(int(n) + 1) for n in triangles[k])}); fix the mesh"
        )
    a, b, c = (points[triangles[:, i]] for i in range(3))
    area = 0.5 * np.abs(
        (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    )
    scale = max(float(np.ptp(points[:, 0])), float(np.ptp(points[:, 1])), 1e-300)
    flat = area <= 1e-12 * scale**2
    if flat.any():
        k = int(np.flatnonzero(flat)[0])
        raise MeshError(
            f"{source}: {int(flat.sum())} triangle(s) of zero area (the first is "
            f"triangle {k + 1}, nodes "
            f"{' '.join(str(int(n) + 1) for n in triangles[k])}); fix the mesh"
        )


def check(geometry: MeshFile) -> None:
    """Read and check the mesh file as the run will, without writing anything."""
    read(geometry)


def _check_facets(geometry: MeshFile, triangles, lines, tags) -> None:
    """Every marked line must be an edge of a triangle (dolfinx tags facets, not lines)."""
    on_edge = _are_edges(triangles, lines)
    if not on_edge.all():
        by_tag = {v: k for k, v in MARKERS.items()}
        name = by_tag[int(tags[~on_edge][0])]
        raise MeshError(
            f"geometry.markers.{name}: {int((~on_edge).sum())} marked line cell(s) "
            f"of {geometry.path} are not edges of its triangles"
        )


def _are_edges(triangles, pairs) -> np.ndarray:
    """For each node pair, whether it is an edge of a triangle."""
    n = int(max(triangles.max(), np.max(pairs, initial=0))) + 1
    edges = np.sort(
        np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]]), axis=1
    ).astype(np.int64)
    pairs = np.sort(np.asarray(pairs).reshape(-1, 2), axis=1).astype(np.int64)
    return np.isin(pairs[:, 0] * n + pairs[:, 1], edges[:, 0] * n + edges[:, 1])


def _check_extent(geometry: MeshFile, points, triangles, lines, tags) -> np.ndarray:
    """The mesh must span what the geometry section says: G = W_eff H and the tip use it."""
    source, L, a = geometry.path, geometry.length, geometry.precrack_length
    top = geometry.height / 2
    bottom = 0.0 if geometry.half_model else -top
    tol = 1e-6 * max(L, geometry.height)
    points = points.copy()
    # The model finds the crack line at |y| <= 1e-8: snap round-off (float32 formats).
    points[np.abs(points[:, 1]) <= tol, 1] = 0.0
    lo, hi = points.min(axis=0), points.max(axis=0)
    if not np.allclose([lo[0], hi[0], lo[1], hi[1]], [0.0, L, bottom, top], rtol=0, atol=tol):
        raise MeshError(
            f"{source}: the mesh spans x in [{lo[0]:g}, {hi[0]:g}], y in [{lo[1]:g}, {hi[1]:g}]; "
            f"geometry.length, geometry.height and geometry.half_model say x in [0, {L:g}], "
            f"y in [{bottom:g}, {top:g}]"
        )
    crack = points[np.unique(lines[tags == MARKERS["precrack"]])]
    if (
        np.any(crack[:, 1] != 0)
        or not np.isclose(crack[:, 0].max(), a, rtol=0, atol=tol)
        or crack[:, 0].min() > tol
    ):
        raise MeshError(
            f"geometry.markers.precrack: the pre-crack lines of {source} must run "
            f"along y = 0 from x = 0 to geometry.precrack_length ({a:g}); they span "
            f"x in [{crack[:, 0].min():g}, {crack[:, 0].max():g}], y in "
            f"[{crack[:, 1].min():g}, {crack[:, 1].max():g}]"
        )
    # The crack tip is measured at the nodes on y = 0: ahead of the pre-crack they must
    # form a chain of element edges up to x = L (a line embedded in a full model).
    ahead = np.flatnonzero((points[:, 1] == 0) & (points[:, 0] >= a - tol))
    ahead = ahead[np.argsort(points[ahead, 0])]
    chain = np.column_stack([ahead[:-1], ahead[1:]])
    if (
        len(ahead) < 2
        or points[ahead[-1], 0] < L - tol
        or points[ahead[0], 0] > a + tol
        or not _are_edges(triangles, chain).all()
    ):
        raise MeshError(
            f"{source}: the crack line y = 0 must be made of element edges from "
            f"the pre-crack tip (x = {a:g}) to x = {L:g}, since the crack tip is "
            f"measured at its nodes; embed the line in the mesh"
        )
    return points
