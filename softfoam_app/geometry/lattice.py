"""Foams of straight ligaments: honeycomb (zigzag, armchair), triangle, square, square45.

Every lattice here is a regular tiling whose edges are the ligament centre-lines, of
length l. A pore is a tile's regular polygon inset by half the wall thickness t, every
corner rounded with the fillet radius R; the solid is the strip minus the pores. In the
undeformed frame the crack line is y = 0: it crosses ligaments at their middle, and the
strip's edges (x = 0, x = L, y = +-H/2) and a pore centre at the pre-crack tip lie on
mirror lines of the lattice, so the right edge's rollers and the top's uniform
displacement are the conditions of an infinite lattice.

Per kind (``CELLS``): the cell width along the crack line (length = cells_x widths), the
half-height for cells_y rows, and the mirror-symmetric rectangle that is the smallest
model of the uncracked lattice (used for W_eff).
"""

from __future__ import annotations

import math

import numpy as np

from softfoam_app.case.geometry import Lattice, MeshSpec
from softfoam_app.geometry.lattice_layout import (
    CONTINUUM_TAG,
    MARKERS,
    SOLID_TAG,
    Layout,
    Pore,
    band_end,
    band_height,
    band_start,
    cell_size,
    column_offset,
    element_sizes,
    layout,
    mirror_cell,
)


# ---------------------------------------------------------------------------- CAD
def _add_pore(occ, pore: Pore, lay: Layout) -> int:
    """A rounded regular polygon as an OCC surface; returns its tag."""
    n, R = pore.sides, lay.fillet_radius
    apothem = lay.ligament_length / (2 * math.tan(math.pi / n)) - lay.thickness / 2
    if apothem - R < 1e-9 * lay.ligament_length:  # fully rounded: a disk
        return occ.addDisk(pore.x, pore.y, 0, apothem, apothem)
    inner = (apothem - R) / math.cos(math.pi / n)  # distance of the arc centres
    half = math.pi / n
    points, arcs = [], []
    for k in range(n):
        phi = pore.angle + 2 * math.pi * k / n
        cx, cy = pore.x + inner * math.cos(phi), pore.y + inner * math.sin(phi)
        if R <= 0:
            points.append([occ.addPoint(cx, cy, 0)])
            continue
        centre = occ.addPoint(cx, cy, 0)
        a = occ.addPoint(cx + R * math.cos(phi - half), cy + R * math.sin(phi - half), 0)
        b = occ.addPoint(cx + R * math.cos(phi + half), cy + R * math.sin(phi + half), 0)
        points.append([a, b])
        arcs.append(occ.addCircleArc(a, centre, b))
    curves = []
    for k in range(n):
        if R > 0:
            curves.append(arcs[k])
            curves.append(occ.addLine(points[k][1], points[(k + 1) % n][0]))
        else:
            curves.append(occ.addLine(points[k][0], points[(k + 1) % n][0]))
    return occ.addPlaneSurface([occ.addCurveLoop(curves)])


def _solid(gmsh, lay: Layout, x0: float, y0: float, x1: float, y1: float) -> list[int]:
    """The rectangle minus the pores; returns the surface tags."""
    occ = gmsh.model.occ
    rect = occ.addRectangle(x0, y0, 0, x1 - x0, y1 - y0)
    tools = [(2, _add_pore(occ, p, lay)) for p in lay.pores]
    result, _ = occ.cut([(2, rect)], tools)
    occ.synchronize()
    return [tag for dim, tag in result if dim == 2]


def _classify(gmsh, surfaces, x0, y0, x1, y1, precrack: float, half: bool, tol: float):
    """Physical groups of the strip's edges by position."""
    groups = {name: [] for name in MARKERS}
    curves = set()
    for s in surfaces:
        curves.update(abs(tag) for _, tag in gmsh.model.getBoundary([(2, s)], oriented=False))
    for c in sorted(curves):
        bx0, by0, _, bx1, by1, _ = gmsh.model.getBoundingBox(1, c)
        if abs(by1 - by0) < tol and abs(by0 - y0) < tol:
            if half:
                groups["precrack" if bx1 <= precrack + tol else "symmetry"].append(c)
            else:
                groups["bottom"].append(c)
        elif abs(by1 - by0) < tol and abs(by0 - y1) < tol:
            groups["top"].append(c)
        elif abs(bx1 - bx0) < tol and abs(bx0 - x0) < tol:
            groups["left"].append(c)
        elif abs(bx1 - bx0) < tol and abs(bx0 - x1) < tol:
            groups["right"].append(c)
    return groups


def _size_field(gmsh, h_in: float, h_out: float, band: float, transition: float, x0, x1):
    field = gmsh.model.mesh.field
    box = field.add("Box")
    field.setNumber(box, "VIn", h_in)
    field.setNumber(box, "VOut", h_out)
    field.setNumber(box, "XMin", x0 - 1.0)
    field.setNumber(box, "XMax", x1 + 1.0)
    field.setNumber(box, "YMin", -band)
    field.setNumber(box, "YMax", band)
    field.setNumber(box, "Thickness", transition)
    field.setAsBackgroundMesh(box)
    gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
    gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
    gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 0)
    gmsh.option.setNumber("Mesh.Algorithm", 6)
    return box


def generate(gmsh, geometry: Lattice, mesh: MeshSpec) -> None:
    """Draw and mesh the lattice strip in the current gmsh model (rank 0 only).

    A reduced strip (geometry.resolved_rows below cells_y) resolves the lattice only for
    |y| <= band_height(resolved_rows), a line that crosses walls where they carry no
    moment (a mirror line, or the walls' midpoints), and is a solid rectangle beyond it
    (cell tag CONTINUUM_TAG), fragmented with the band so that they share nodes over the
    walls' full width where they meet the rectangle.
    With geometry.resolved_behind the band starts at band_start, a few cells behind the
    pre-crack's tip, with a free end: before it the pre-cracked band would only hang,
    unloaded, from the continuum, which moves there as a rigid body.
    """
    lay = layout(geometry)
    tol = 1e-6 * geometry.ligament_length
    period = cell_size(geometry.kind, geometry.ligament_length)[0] if mesh.periodic else None
    if not geometry.reduced:
        surfaces = _solid(gmsh, lay, 0.0, lay.bottom, geometry.length, lay.top)
        if period:
            cuts = [(column_offset(geometry), lay.bottom - 1.0, lay.top + 1.0)]
            surfaces = _cut_columns(gmsh, surfaces, period, geometry.length, cuts)
        mesh_strip(gmsh, surfaces, lay, geometry, mesh, tol, period=period)
        return
    edge = band_height(geometry.kind, geometry.ligament_length, geometry.resolved_rows)
    low = lay.bottom if geometry.half_model else -edge
    start, end = band_start(geometry), band_end(geometry)
    band = _solid(gmsh, layout(geometry, window=(start, low, end, edge)), start, low, end, edge)
    occ = gmsh.model.occ
    L = geometry.length
    blocks = [occ.addRectangle(0.0, edge, 0, L, lay.top - edge)]
    if not geometry.half_model:
        blocks.append(occ.addRectangle(0.0, lay.bottom, 0, L, low - lay.bottom))
    if end < L:  # the continuum beyond the band's end, on the crack line
        blocks.append(occ.addRectangle(end, low, 0, L - end, edge - low))
    out, _ = occ.fragment([(2, s) for s in band], [(2, b) for b in blocks])
    occ.synchronize()
    surfaces = [tag for dim, tag in out if dim == 2]
    if period:
        offset = column_offset(geometry)
        cuts = _band_cuts(
            gmsh, surfaces, period, offset, lay, low, edge, geometry.half_model, end, L
        )
        surfaces = _cut_columns(gmsh, surfaces, period, L, cuts)
    mesh_strip(gmsh, surfaces, lay, geometry, mesh, tol, continuum_edge=edge, period=period)


def _cut_columns(gmsh, surfaces, period: float, length: float, cuts) -> list[int]:
    """Cut the strip's surfaces into columns a cell wide: for each (offset, y0, y1) of cuts,
    vertical lines at x = offset + k period from y0 to y1 (for (offset, y0, y1, x0, x1),
    only those with x0 < x < x1); returns the surfaces."""
    occ = gmsh.model.occ
    lines = []
    tol = 1e-9 * period
    for offset, y0, y1, *span in cuts:
        x0, x1 = span if span else (0.0, length)
        for x in np.arange(offset % period, length - tol, period):
            if max(x0, 0.0) + tol < x < x1 - tol:
                line = occ.addLine(occ.addPoint(x, y0, 0), occ.addPoint(x, y1, 0))
                lines.append((1, line))
    out, _ = occ.fragment([(2, s) for s in surfaces], lines)
    occ.synchronize()
    surfaces = [tag for dim, tag in out if dim == 2]
    # the lines' pieces in the pores and beyond the strip bound nothing: drop them
    bounding = {abs(t) for _, t in gmsh.model.getBoundary([(2, s) for s in surfaces])}
    loose = [(1, t) for _, t in gmsh.model.getEntities(1) if t not in bounding]
    occ.remove(loose, recursive=True)
    occ.synchronize()
    return surfaces


def _band_cuts(
    gmsh,
    surfaces,
    period: float,
    offset: float,
    lay,
    low: float,
    edge: float,
    half: bool,
    end: float,
    length: float,
):
    """Where a reduced strip is cut into columns: the band at x = offset + k period (its
    start, a quarter cell from the mirror lines, where only slanted or horizontal walls
    cross), its lines stopping short of the band's edges, in the pores; the continuum from
    the left corner of a wall's end on the band's edge, so that no cut puts a node on the
    continuum's edge between two walls' ends (one straight element edge spans each gap: a
    free node there would let the continuum fold). Beyond the band's end (end < length)
    the continuum's cuts run down to the crack line."""
    band = [
        s
        for s in surfaces
        if gmsh.model.getBoundingBox(2, s)[4] <= edge + 1e-6 * period
        and gmsh.model.getBoundingBox(2, s)[3] <= end + 1e-6 * period
    ]
    corners = []
    for _, c in gmsh.model.getBoundary([(2, s) for s in band], oriented=False):
        x0, y0, _, x1, y1, _ = gmsh.model.getBoundingBox(1, abs(c))
        if abs(y0 - edge) < 1e-6 * period and abs(y1 - edge) < 1e-6 * period:
            corners.append(x0)
    if not corners:
        raise ValueError("mesh.periodic: no wall ends on the resolved band's edge")
    short = 0.05 * lay.ligament_length
    cuts = [(offset, lay.bottom - 1.0 if half else low + short, edge - short, 0.0, end)]
    cuts.append((min(corners), edge, lay.top + 1.0))
    if not half:
        cuts.append((min(corners), lay.bottom - 1.0, -edge))
    if end < length:
        cuts.append((min(corners), lay.bottom - 1.0, edge, end, length))
    return cuts


def _set_periodic(gmsh, surfaces, period: float, tol: float) -> None:
    """Mesh every surface as a translate of the leftmost surface of the same shape
    (width, height, area, number of vertices) a whole number of periods to its left."""
    masters = []  # (shape, x0, surface)
    for s in sorted(surfaces, key=lambda s: gmsh.model.getBoundingBox(2, s)[0]):
        x0, y0, _, x1, y1, _ = gmsh.model.getBoundingBox(2, s)
        points = gmsh.model.getBoundary([(2, s)], combined=False, recursive=True)
        shape = np.array(
            [x1 - x0, y0, y1, gmsh.model.occ.getMass(2, s), len({t for _, t in points})]
        )
        for master_shape, master_x0, master in masters:
            periods = (x0 - master_x0) / period
            if (
                abs(periods - round(periods)) < 1e-6
                and np.abs(shape - master_shape).max() < 100 * tol
            ):
                shift = round(periods) * period
                affine = [1, 0, 0, shift, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]
                gmsh.model.mesh.setPeriodic(2, [s], [master], affine)
                break
        else:
            masters.append((shape, x0, s))


def _is_continuum(gmsh, surface: int, edge: float, end: float, tol: float) -> bool:
    """A surface beyond the band's edge |y| = edge, or beyond its end x = end."""
    x0, y0, _, _, y1, _ = gmsh.model.getBoundingBox(2, surface)
    return y0 >= edge - tol or y1 <= -edge + tol or x0 >= end - tol


def continuum_size(geometry, mesh: MeshSpec) -> float:
    """Element size of a reduced strip's continuum: the cell width along the crack line (the
    walls' tips on the band edge are that far apart, and one element edge spans each gap,
    straight as the mirror line it stands for)."""
    return cell_size(geometry.kind, geometry.ligament_length)[0]


def _continuum_sizes(
    gmsh,
    band_field: int,
    band,
    h_continuum: float,
    edge: float,
    growth: float,
    growth_from: float = 0.0,
) -> None:
    """Sizes of a reduced strip: the band's field inside the band, h_continuum (about a
    cell) at the band's edge |y| = edge and for growth_from beyond it, then growing by
    `growth` per unit distance: a homogenised solid carries nothing finer than its cell,
    and a finer mesh would resolve the point loads of the walls' tips."""
    field = gmsh.model.mesh.field
    curves = sorted(
        {abs(t) for _, t in gmsh.model.getBoundary([(2, s) for s in band], oriented=False)}
    )
    inside = field.add("Restrict")
    field.setNumber(inside, "InField", band_field)
    field.setNumbers(inside, "SurfacesList", band)
    field.setNumbers(inside, "CurvesList", curves)
    # Not on the continuum's own edges between the walls' tips (their ends are band points).
    field.setNumber(inside, "IncludeBoundary", 0)
    coarse = field.add("MathEval")
    size = repr(float(h_continuum))
    if growth > 0:
        # max(0, z) = (z + |z|) / 2 of the distance past growth_from
        z = f"(Fabs(Fabs(y) - {float(edge)!r}) - {float(growth_from)!r})"
        size = f"{size} + {float(growth) / 2!r} * ({z} + Fabs({z}))"
    field.setString(coarse, "F", size)
    smallest = field.add("Min")
    field.setNumbers(smallest, "FieldsList", [inside, coarse])
    field.setAsBackgroundMesh(smallest)


def mesh_strip(
    gmsh,
    surfaces,
    lay,
    geometry,
    mesh: MeshSpec,
    tol: float,
    continuum_edge: float | None = None,
    period: float | None = None,
) -> None:
    """Mark and mesh a drawn strip of solid (lattice or serpentine): pre-crack, edges, sizes.

    lay needs bottom, top and thickness; geometry length, precrack_length and half_model.
    continuum_edge: a reduced strip's band edge |y|; the surfaces beyond it are the continuum
    (cell tag CONTINUUM_TAG, meshed at about a cell's size). period: the surfaces are cut
    into columns this wide (_cut_columns), each meshed as a translate of its first.
    """
    L, a = geometry.length, geometry.precrack_length
    occ = gmsh.model.occ
    embedded = []
    if not geometry.half_model:
        # Embed the pre-crack line y = 0, 0 <= x <= a in the solid, to pre-break it.
        line = occ.addLine(occ.addPoint(0, 0, 0), occ.addPoint(a, 0, 0))
        out, _ = occ.fragment([(2, s) for s in surfaces], [(1, line)])
        occ.synchronize()
        surfaces = [tag for dim, tag in out if dim == 2]
        for _, tag in gmsh.model.getEntities(1):
            bx0, by0, _, bx1, by1, _ = gmsh.model.getBoundingBox(1, tag)
            if abs(by0) < tol and abs(by1) < tol and bx1 <= a + tol:
                xm = (bx0 + bx1) / 2
                if any(gmsh.model.isInside(2, s, [xm, 0.0, 0.0]) for s in surfaces):
                    embedded.append(tag)
    groups = _classify(gmsh, surfaces, 0.0, lay.bottom, L, lay.top, a, geometry.half_model, tol)
    groups["precrack"] += embedded
    continuum = []
    if continuum_edge is not None:
        end = band_end(geometry)
        continuum = [s for s in surfaces if _is_continuum(gmsh, s, continuum_edge, end, tol)]
        gmsh.model.addPhysicalGroup(2, continuum, CONTINUUM_TAG, name="continuum")
    band = [s for s in surfaces if s not in continuum]
    gmsh.model.addPhysicalGroup(2, band, SOLID_TAG, name="solid")
    for name, tags in groups.items():
        if tags:
            gmsh.model.addPhysicalGroup(1, tags, MARKERS[name], name=name)
    h_in, h_out = element_sizes(lay, mesh)
    band_field = _size_field(gmsh, h_in, h_out, mesh.band_half_height, mesh.transition, 0.0, L)
    if continuum_edge is not None:
        _continuum_sizes(
            gmsh,
            band_field,
            band,
            continuum_size(geometry, mesh),
            continuum_edge,
            mesh.continuum_growth,
            mesh.continuum_growth_from,
        )
    if period:
        _set_periodic(gmsh, surfaces, period, tol)
    gmsh.model.mesh.generate(2)


def generate_cell(
    gmsh, geometry: Lattice, mesh: MeshSpec, rows: int | None = None, columns: int | None = None
) -> tuple[float, float]:
    """Mesh rows x columns mirror cells of the uncracked lattice (for W_eff), as one block;
    both mesh.cell_block where not given.

    Markers: left, right, bottom, top. Returns the rectangle's (width, height).
    """
    rows = mesh.cell_block if rows is None else rows
    columns = mesh.cell_block if columns is None else columns
    x0, y0, a, b = mirror_cell(geometry.kind, geometry.ligament_length)
    x1, y1 = x0 + columns * a, y0 + rows * b
    lay = layout(geometry, window=(x0, y0, x1, y1), warn_fillet=False)
    tol = 1e-6 * geometry.ligament_length
    surfaces = _solid(gmsh, lay, x0, y0, x1, y1)
    groups = _classify(gmsh, surfaces, x0, y0, x1, y1, 0.0, False, tol)
    gmsh.model.addPhysicalGroup(2, surfaces, 1, name="solid")
    for name, tags in groups.items():
        if tags:
            gmsh.model.addPhysicalGroup(1, tags, MARKERS[name], name=name)
    # The strip's far-field size: G = W_eff H balances the energy of the discrete strip
    # ahead of the crack, which is meshed at this size.
    _, h_out = element_sizes(lay, mesh)
    gmsh.option.setNumber("Mesh.MeshSizeMax", h_out)
    gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 0)
    gmsh.option.setNumber("Mesh.Algorithm", 6)
    gmsh.model.mesh.generate(2)
    return columns * a, rows * b
