"""Lattice layout maths: cells, pores, ligaments, wall thickness. No meshing, no schema.

The functions take the geometry section as any object with its attributes
(kind, ligament_length, volume_fraction, fillet_radius, cells_x, cells_y, ...).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from softfoam_app.log import warn

SQ3 = math.sqrt(3.0)


@dataclass(frozen=True)
class Segment:
    """A straight piece of a ligament whose cross-sections are watched.

    Several segments may share a position (a curved ligament drawn as straight pieces):
    the ligament ruptures when any of them is broken through.
    """

    start: tuple[float, float]
    end: tuple[float, float]
    thickness: float
    end_trim: float  # length at each end left out (fillets and junctions)
    position: tuple[float, float]  # undeformed (x, y) reported for the ligament


MARKERS = {"bottom": 1, "right": 2, "top": 3, "left": 4, "symmetry": 5, "precrack": 6}
# Cell tags: the resolved structure, and a reduced strip's homogenised continuum.
SOLID_TAG, CONTINUUM_TAG = 1, 2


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


# Kinds whose horizontal mirror lines off the crack line run along walls.
ALONG_WALL_MIRRORS = ("honeycomb_armchair", "triangle")


def band_height(kind: str, l: float, rows: int) -> float:
    """y of the top edge of a band of `rows` resolved cell rows above the crack line.

    The reduced strip (docs/theory/reduced_strip.md) resolves the lattice up to this line
    and puts its homogenised continuum above it. The line crosses walls only, never runs
    along one, and meets them where they carry no bending moment, so that each wall loads
    the continuum with a force alone:

    - zigzag, square, square45: the top edge of a strip of that many rows, a horizontal
      mirror line of the lattice, which the walls cross at right angles (or, square45,
      at junctions split by the mirror);
    - armchair, triangle: their horizontal mirror lines run along walls, so the band
      stops half a row above the `rows`-row strip's top, on the line through the
      midpoints of the slanted walls (centres of the lattice's two-fold rotations).
    """
    if kind in ALONG_WALL_MIRRORS:
        return cell_size(kind, l)[1] * rows
    return strip_height(kind, l, rows) / 2


def column_offset(geometry) -> float:
    """x (modulo a cell width) of the lines that cut a periodic mesh's lattice into
    columns (mesh.periodic): the band's start where it starts behind the pre-crack's tip
    (a line a quarter cell from the mirror lines, between the walls' ends), so that its
    first column is whole; else a quarter cell."""
    width = cell_size(geometry.kind, geometry.ligament_length)[0]
    start = band_start(geometry) if getattr(geometry, "reduced", False) else 0.0
    return start % width if start > 0 else width / 4


def band_start(geometry) -> float:
    """x of the left edge of a reduced strip's band (0: the band runs the whole length).

    With geometry.resolved_behind the band starts that many cells behind the pre-crack's
    tip, at the vertical line within half a cell before that point that passes farthest
    from every node of the lattice: it cuts walls between their ends, never along a wall,
    and the continuum stands for the pre-cracked part before it.
    """
    behind = getattr(geometry, "resolved_behind", None)
    if behind is None:
        return 0.0
    width = cell_size(geometry.kind, geometry.ligament_length)[0]
    target = geometry.precrack_length - behind * width
    l = geometry.ligament_length
    pores = _pore_centres(geometry.kind, l, target - width, target + width, 0.0, 2 * l)
    nodes = np.array([x for g in _ligaments(pores, l) for x in (g.start[0], g.end[0])])
    candidates = target - np.linspace(0.0, width / 2, 33)
    clearance = [np.abs(nodes - x).min() for x in candidates]
    return float(candidates[int(np.argmax(clearance))])


def band_end(geometry) -> float:
    """x of the right edge of a reduced strip's band (the strip's length: the band runs to
    the end).

    With geometry.resolved_ahead the band ends at least that many cells ahead of the
    pre-crack's tip, a whole number of cells after the periodic mesh's column cuts
    (column_offset, the band's start), so that its last column is whole; beyond it the
    continuum stands for the strip, crack line included. The line is one of the band
    start's kind: it cuts walls between their ends (on the zigzag, the slanted walls at
    their midpoints)."""
    ahead = getattr(geometry, "resolved_ahead", None)
    if ahead is None:
        return float(geometry.length)
    width = cell_size(geometry.kind, geometry.ligament_length)[0]
    offset = column_offset(geometry)
    target = geometry.precrack_length + ahead * width
    return float(offset + np.ceil((target - offset) / width - 1e-9) * width)


def resolved_rows_problem(resolved_rows: int, cells_y: int) -> str | None:
    """Why a band of resolved_rows rows does not fit a strip of cells_y rows, or None."""
    if resolved_rows < 1:
        return (
            f"geometry.resolved_rows: {resolved_rows} rows resolve no lattice along the "
            f"crack line; give a whole number from 1 to geometry.cells_y ({cells_y})"
        )
    if resolved_rows > cells_y:
        return (
            f"geometry.resolved_rows ({resolved_rows}) is more than geometry.cells_y "
            f"({cells_y}): the resolved band would be taller than the strip; give at "
            f"most {cells_y} (which resolves the whole strip) or raise geometry.cells_y"
        )
    return None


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
        corners = [
            (
                pore.x + reach * math.cos(pore.angle + 2 * math.pi * k / n),
                pore.y + reach * math.sin(pore.angle + 2 * math.pi * k / n),
            )
            for k in range(n)
        ]
        for k in range(n):
            a, b = corners[k], corners[(k + 1) % n]
            key = (round((a[0] + b[0]) / 2 / l * 1e6), round((a[1] + b[1]) / 2 / l * 1e6))
            if key not in seen:
                seen[key] = Ligament(a, b)
    return list(seen.values())


def layout(geometry, window=None, warn_fillet: bool = True) -> Layout:
    """Pores and ligaments of the strip (or of window = (x0, y0, x1, y1))."""
    l = geometry.ligament_length
    t, fillet, fraction = solve_thickness(
        geometry.kind, l, geometry.volume_fraction, geometry.fillet_radius
    )
    if fillet < geometry.fillet_radius and warn_fillet:
        warn(
            f"geometry.fillet_radius {geometry.fillet_radius} does not fit the pores of "
            f"{geometry.kind} at l = {l}, volume fraction {geometry.volume_fraction}: "
            f"using {fillet:.4g}"
        )
    top = geometry.height / 2
    bottom = 0.0 if geometry.half_model else -top
    if window is None:
        window = (0.0, bottom, geometry.length, top)
    x0, y0, x1, y1 = window
    pores = _pore_centres(geometry.kind, l, x0, x1, y0, y1)
    sides = TILES[geometry.kind][0]
    apothem = l / (2 * math.tan(math.pi / sides)) - t / 2
    return Layout(
        kind=geometry.kind,
        ligament_length=l,
        thickness=t,
        fillet_radius=fillet,
        sides=sides,
        pore_area=pore_area(sides, apothem, fillet),
        volume_fraction=fraction,
        length=x1 - x0,
        bottom=y0,
        top=y1,
        precrack_length=geometry.precrack_length,
        pores=tuple(pores),
        ligaments=tuple(_ligaments(pores, l)),
    )


def element_sizes(lay: Layout, mesh) -> tuple[float, float]:
    """(size in the band, size elsewhere): the case's sizes, or finer for thin walls."""
    h_in = min(mesh.size_band, lay.thickness / mesh.elements_across)
    h_out = max(h_in, min(mesh.size_far, lay.thickness / mesh.elements_across_far))
    return h_in, h_out


def rupture_segments(geometry, mesh):
    """The ligaments watched for ruptures (their straight parts) and the section width."""

    lay = layout(geometry, warn_fillet=False)
    h_in, _ = element_sizes(lay, mesh)
    # Along a wall, the fillet of a corner ends (t/2 + R) tan(pi/n) from the node.
    trim = (lay.thickness / 2 + lay.fillet_radius) * math.tan(math.pi / lay.sides)
    segments = [Segment(g.start, g.end, lay.thickness, trim, g.midpoint) for g in lay.ligaments]
    return segments, h_in
