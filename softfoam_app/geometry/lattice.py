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
from dataclasses import dataclass

from ..config import Lattice, MeshSpec
from ..log import warn

MARKERS = {"bottom": 1, "right": 2, "top": 3, "left": 4, "symmetry": 5, "precrack": 6}
SQ3 = math.sqrt(3.0)


@dataclass(frozen=True)
class Pore:
    x: float
    y: float
    sides: int
    angle: float  # direction of the first vertex, radians


@dataclass(frozen=True)
class Ligament:
    start: tuple[float, float]
    end: tuple[float, float]

    @property
    def midpoint(self) -> tuple[float, float]:
        return ((self.start[0] + self.end[0]) / 2, (self.start[1] + self.end[1]) / 2)


@dataclass(frozen=True)
class Layout:
    """Everything about a lattice strip that does not need the CAD kernel."""

    kind: str
    ligament_length: float
    thickness: float
    fillet_radius: float
    sides: int
    pore_area: float
    volume_fraction: float  # of the infinite lattice, closed form, fillets included
    length: float
    bottom: float
    top: float
    precrack_length: float
    pores: tuple[Pore, ...]
    ligaments: tuple[Ligament, ...]


# kind: (sides, pores per unit area * l^2, first-vertex angles of the pore orientations)
TILES = {
    "honeycomb_zigzag": (6, 2 / (3 * SQ3)),
    "honeycomb_armchair": (6, 2 / (3 * SQ3)),
    "square": (4, 1.0),
    "square45": (4, 1.0),
    "triangle": (3, 4 / SQ3),
}


def cell_size(kind: str, l: float) -> tuple[float, float]:
    """(cell width along the crack line, height of one row) for the strip's cell counts."""
    return {
        "honeycomb_zigzag": (SQ3 * l, 1.5 * l),
        "honeycomb_armchair": (1.5 * l, SQ3 / 2 * l),
        "square": (l, l),
        "square45": (math.sqrt(2) * l, l / math.sqrt(2)),
        "triangle": (l, SQ3 / 2 * l),
    }[kind]


def strip_height(kind: str, l: float, rows: int) -> float:
    """Height H of the whole strip with `rows` rows above the crack line."""
    row = cell_size(kind, l)[1]
    # Zigzag and square have a mirror line on the crack line itself; the others have
    # their first mirror line half a row away from it.
    offset = 0.0 if kind in ("honeycomb_zigzag", "square") else 0.5
    return 2 * row * (rows - offset)


def mirror_cell(kind: str, l: float) -> tuple[float, float, float, float]:
    """(x0, y0, width, height) of the smallest mirror-symmetric rectangle of the lattice."""
    d = l / math.sqrt(2)
    return {
        "honeycomb_zigzag": (0.0, 0.0, SQ3 / 2 * l, 1.5 * l),
        "honeycomb_armchair": (0.0, SQ3 / 4 * l, 1.5 * l, SQ3 / 2 * l),
        "square": (0.0, 0.0, l / 2, l / 2),
        "square45": (0.0, d / 2, d, d),
        "triangle": (0.0, SQ3 / 4 * l, l / 2, SQ3 / 2 * l),
    }[kind]


def _pore_centres(kind: str, l: float, x0: float, x1: float, y0: float, y1: float):
    """Pores (centre, orientation) of the tiling whose circumcircle meets the window."""
    sides = TILES[kind][0]
    reach = l / (2 * math.sin(math.pi / sides))
    lo_x, hi_x, lo_y, hi_y = x0 - reach, x1 + reach, y0 - reach, y1 + reach
    pores = []

    def add(x, y, angle):
        if lo_x <= x <= hi_x and lo_y <= y <= hi_y:
            pores.append(Pore(x, y, sides, angle))

    if kind == "honeycomb_zigzag":
        dx, dy = SQ3 * l, 1.5 * l
        for j in range(math.floor(lo_y / dy) - 1, math.ceil(hi_y / dy) + 2):
            shift = (j % 2) * dx / 2
            for i in range(math.floor(lo_x / dx) - 1, math.ceil(hi_x / dx) + 2):
                add(i * dx + shift, j * dy, math.pi / 6)
    elif kind == "honeycomb_armchair":
        dx, dy = 1.5 * l, SQ3 * l
        for i in range(math.floor(lo_x / dx) - 1, math.ceil(hi_x / dx) + 2):
            shift = (i % 2) * dy / 2 - SQ3 / 4 * l
            for j in range(math.floor(lo_y / dy) - 1, math.ceil(hi_y / dy) + 2):
                add(i * dx, j * dy + shift, 0.0)
    elif kind == "square":
        for j in range(math.floor(lo_y / l) - 1, math.ceil(hi_y / l) + 2):
            for i in range(math.floor(lo_x / l) - 1, math.ceil(hi_x / l) + 2):
                add(i * l, j * l, math.pi / 4)
    elif kind == "square45":
        d = l / math.sqrt(2)
        for q in range(math.floor(lo_y / d) - 1, math.ceil(hi_y / d) + 3):
            for p in range(math.floor(lo_x / d) - 1, math.ceil(hi_x / d) + 2):
                if (p + q) % 2 == 0:
                    add(p * d, q * d - d / 2, 0.0)
    elif kind == "triangle":
        h = SQ3 / 2 * l
        for j in range(math.floor(lo_y / h) - 1, math.ceil(hi_y / h) + 2):
            for i in range(math.floor(lo_x / l) - j // 2 - 2, math.ceil(hi_x / l) - j // 2 + 3):
                base = l * (i + j / 2)
                add(base + l / 2, h * (j + 1 / 3) - h / 2, math.pi / 2)
                add(base + l, h * (j + 2 / 3) - h / 2, -math.pi / 2)
    else:  # pragma: no cover - the schema admits only the kinds above
        raise ValueError(kind)
    return pores


def pore_area(sides: int, apothem: float, radius: float) -> float:
    """Area of a regular polygon of this apothem with every corner rounded to radius."""
    return sides * math.tan(math.pi / sides) * (apothem**2 - radius**2) + math.pi * radius**2


def _fraction_with(sides: int, density: float, edge_apothem: float, fillet: float):
    def fraction(t):
        apothem = edge_apothem - t / 2
        return 1 - density * pore_area(sides, apothem, min(fillet, apothem))

    return fraction


def solve_thickness(kind: str, l: float, volume_fraction: float, fillet: float):
    """Wall thickness (and the fillet radius it allows) for a target solid fraction."""
    sides, density = TILES[kind]
    density /= l * l
    edge_apothem = l / (2 * math.tan(math.pi / sides))

    fraction = _fraction_with(sides, density, edge_apothem, fillet)

    if fraction(0.0) >= volume_fraction / 2:
        # The fillets alone would hold most of the solid: shrink them until they hold
        # half of it, so that walls remain.
        lo, hi = 0.0, fillet
        for _ in range(100):
            mid = (lo + hi) / 2
            r_try = mid
            frac = 1 - density * pore_area(sides, edge_apothem, min(r_try, edge_apothem))
            lo, hi = (mid, hi) if frac < volume_fraction / 2 else (lo, mid)
        fillet = lo
        fraction = _fraction_with(sides, density, edge_apothem, fillet)
    lo, hi = 0.0, 2 * edge_apothem
    for _ in range(200):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if fraction(mid) < volume_fraction else (lo, mid)
    t = (lo + hi) / 2
    apothem = edge_apothem - t / 2
    return t, min(fillet, apothem), fraction(t)


def _ligaments(pores, l: float) -> list[Ligament]:
    """Edges of the tiles (centre-lines), each once."""
    seen = {}
    for pore in pores:
        n = pore.sides
        reach = l / (2 * math.sin(math.pi / n))
        corners = [(pore.x + reach * math.cos(pore.angle + 2 * math.pi * k / n),
                    pore.y + reach * math.sin(pore.angle + 2 * math.pi * k / n))
                   for k in range(n)]
        for k in range(n):
            a, b = corners[k], corners[(k + 1) % n]
            key = (round((a[0] + b[0]) / 2 / l * 1e6), round((a[1] + b[1]) / 2 / l * 1e6))
            if key not in seen:
                seen[key] = Ligament(a, b)
    return list(seen.values())


def layout(geometry: Lattice, window=None, warn_fillet: bool = True) -> Layout:
    """Pores and ligaments of the strip (or of window = (x0, y0, x1, y1))."""
    l = geometry.ligament_length
    t, fillet, fraction = solve_thickness(geometry.kind, l, geometry.volume_fraction,
                                          geometry.fillet_radius)
    if fillet < geometry.fillet_radius and warn_fillet:
        warn(f"geometry.fillet_radius {geometry.fillet_radius} does not fit the pores of "
             f"{geometry.kind} at l = {l}, volume fraction {geometry.volume_fraction}: "
             f"using {fillet:.4g}")
    top = geometry.height / 2
    bottom = 0.0 if geometry.half_model else -top
    if window is None:
        window = (0.0, bottom, geometry.length, top)
    x0, y0, x1, y1 = window
    pores = _pore_centres(geometry.kind, l, x0, x1, y0, y1)
    sides = TILES[geometry.kind][0]
    apothem = l / (2 * math.tan(math.pi / sides)) - t / 2
    return Layout(
        kind=geometry.kind, ligament_length=l, thickness=t, fillet_radius=fillet,
        sides=sides, pore_area=pore_area(sides, apothem, fillet), volume_fraction=fraction,
        length=x1 - x0, bottom=y0, top=y1, precrack_length=geometry.precrack_length,
        pores=tuple(pores), ligaments=tuple(_ligaments(pores, l)))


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


def element_sizes(lay: Layout, mesh: MeshSpec) -> tuple[float, float]:
    """(size in the band, size elsewhere): the case's sizes, or finer for thin walls."""
    h_in = min(mesh.size_band, lay.thickness / mesh.elements_across)
    h_out = max(h_in, min(mesh.size_far, lay.thickness / mesh.elements_across_far))
    return h_in, h_out


def generate(gmsh, geometry: Lattice, mesh: MeshSpec) -> None:
    """Draw and mesh the lattice strip in the current gmsh model (rank 0 only)."""
    lay = layout(geometry)
    surfaces = _solid(gmsh, lay, 0.0, lay.bottom, geometry.length, lay.top)
    mesh_strip(gmsh, surfaces, lay, geometry, mesh, 1e-6 * geometry.ligament_length)


def mesh_strip(gmsh, surfaces, lay, geometry, mesh: MeshSpec, tol: float) -> None:
    """Mark and mesh a drawn strip of solid (lattice or serpentine): pre-crack, edges, sizes.

    lay needs bottom, top and thickness; geometry length, precrack_length and half_model.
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
    groups = _classify(gmsh, surfaces, 0.0, lay.bottom, L, lay.top, a,
                       geometry.half_model, tol)
    groups["precrack"] += embedded
    gmsh.model.addPhysicalGroup(2, surfaces, 1, name="solid")
    for name, tags in groups.items():
        if tags:
            gmsh.model.addPhysicalGroup(1, tags, MARKERS[name], name=name)
    h_in, h_out = element_sizes(lay, mesh)
    _size_field(gmsh, h_in, h_out, mesh.band_half_height, mesh.transition, 0.0, L)
    gmsh.model.mesh.generate(2)


def generate_cell(gmsh, geometry: Lattice, mesh: MeshSpec, rows: int = 1,
                  columns: int = 1) -> tuple[float, float]:
    """Mesh rows x columns mirror cells of the uncracked lattice (for W_eff).

    Markers: left, right, bottom, top. Returns the rectangle's (width, height).
    """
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


def rupture_segments(geometry: Lattice, mesh: MeshSpec):
    """The ligaments watched for ruptures (their straight parts) and the section width."""
    from ..ruptures import Segment

    lay = layout(geometry, warn_fillet=False)
    h_in, _ = element_sizes(lay, mesh)
    # Along a wall, the fillet of a corner ends (t/2 + R) tan(pi/n) from the node.
    trim = (lay.thickness / 2 + lay.fillet_radius) * math.tan(math.pi / lay.sides)
    segments = [Segment(g.start, g.end, lay.thickness, trim, g.midpoint) for g in lay.ligaments]
    return segments, h_in
