"""Serpentine foam: a square lattice whose every ligament is a meander between node blocks.

The source (docs/theory/foam.md, Figs. 2.8-2.10) gives the unit cell, a x a with
a = 18.8 r, the wall thickness t = r, and says that the serpentine width sets the
volume fraction. Everything else is chosen here:

* Nodes of a square lattice of spacing a (``cell_size``) sit at ((i + 1/2) a, (j + 1/2) a).
  Each node carries a solid node block, a w x w square; the vertical and horizontal
  bands of width w through the nodes form a square grid whose pores are squares of side
  D = a - w.
* Each band segment between two blocks (a ligament) is made a serpentine by N slits
  (N = ``folds``, odd) cut alternately from its two sides, N slits of width g and N - 1
  runs of width t filling the span D:  D = N g + (N - 1) t,  pitch p = g + t = (D + t)/N.
  Each slit ends in a semicircle of radius g/2, and the fold around it is rounded on its
  outside too (radius g/2 + t, same centre), so the wall is t thick everywhere: in the
  runs and in the folds. A fold apex touches the band edge; the two end folds of a
  ligament merge into the blocks on their block side.
* The middle slit lies on the ligament's midline, so the midline is a mirror line of the
  ligament and crosses it through the apex wall of the middle fold, across the wall.
  Horizontal ligaments alternate their orientation from row to row, vertical ones from
  column to column: then every line through the ligaments' midpoints (x = i a, y = j a)
  is a mirror line. The translational period is 2a x 2a; the mirror cell [0, a] x [0, a]
  (one node block and four half ligaments) is a quarter of it. The crack line y = 0 and
  the strip's edges lie on such mirror lines, so the half model is exact.
* The block corner that both end folds touch is a re-entrant corner: it is rounded with
  radius g/2, tangent to the two fold apexes, so the solid's outline is smooth there. The
  opposite block corner lies between two open slits and is convex: it is rounded with
  ``fillet_radius``. The other two corners disappear (a slit edge continues a band edge).
* Why the blocks are large: with t = r in an 18.8 r cell, meander bands that do not
  overlap hold at most about half of the cell even with slits of no width, so at the
  source's 75 % most of the solid must sit in the nodes (w = 14.35 r for N = 3).
* The width w is solved by bisection from the target volume fraction with the closed form
  of ``volume_fraction`` (exact: fillets and rounded folds included; the CAD area matches
  it to round-off). It grows monotonically with w.

One vertical ligament, N = 3, between the blocks of nodes (i, j - 1) and (i, j), in a
column whose middle folds are on the right (s: up the ligament from its midpoint)::

         |<------------------ w ------------------>|
         ###########################################   block (i, j), face s = +D/2
         ###                                           slit 3 (open right), fold 3 left
          ##########################################   run 2
                                                 ###)  slit 2 (open left), fold 2 right:
                                                 ###)  its apex wall is on s = 0
          ##########################################   run 1
         ###                                           slit 1 (open right), fold 1 left
         ###########################################   block (i, j - 1), face s = -D/2

The neighbouring columns are mirror images. The mirror cell, a quarter of the period::

      y = a  +-------------------f------------------+   f: apex wall (t wide) of the middle
             |     pore         |S|       pore      |      fold of a vertical ligament
             |          +-------+-+-------+         |   S: a ligament's slits and runs
             |          |                 |         |   B: node block, w x w, centred at
             F===S======|        B        |=====S===F      (a/2, a/2)
             |          |                 |         |   F: the same as f, for a horizontal
             |          +-------+-+-------+         |      ligament
             |     pore         |S|       pore      |
      y = 0  +-------------------f------------------+
           x = 0                                  x = a

Element sizes follow the lattices (``lattice_layout.element_sizes``): the wall thickness t over
mesh.elements_across inside the band, over elements_across_far elsewhere.
"""

from __future__ import annotations

import math

from softfoam_app.case.geometry import MeshSpec, Serpentine
from softfoam_app.geometry.lattice import _classify, mesh_strip
from softfoam_app.geometry.lattice_layout import MARKERS, element_sizes
from softfoam_app.geometry.serpentine_layout import (
    SerpentineLayout,
    _folds,
    _middle_side,
    _reentrant,
    layout,
    mirror_cell,
)


# ---------------------------------------------------------------------------- CAD
class _Drawer:
    """Closed outlines of lines and arcs (each arc under a half turn) as OCC surfaces."""

    def __init__(self, occ):
        self.occ = occ

    def surface(self, path) -> int:
        """path: [(x, y, centre or None), ...]; the edge from an item to the next is an arc
        about centre when it is given, else a line."""
        occ = self.occ
        points = [occ.addPoint(x, y, 0) for x, y, _ in path]
        curves = []
        for k, (_, _, centre) in enumerate(path):
            a, b = points[k], points[(k + 1) % len(points)]
            if centre is None:
                curves.append(occ.addLine(a, b))
            else:
                c = occ.addPoint(centre[0], centre[1], 0)
                curves.append(occ.addCircleArc(a, c, b))
        return occ.addPlaneSurface([occ.addCurveLoop(curves)])


def _ligament_tools(
    draw: _Drawer, lay: SerpentineLayout, X: float, Y: float, vertical: bool, middle: int
) -> list[int]:
    """Slits and fold outsides of the ligament centred at (X, Y)."""

    def at(q, s):  # lateral q, axial s -> global
        return (X + q, Y + s) if vertical else (X + s, Y + q)

    def path(items):
        out = []
        for q, s, centre in items:
            x, y = at(q, s)
            out.append((x, y, None if centre is None else at(*centre)))
        return out

    w, g, t, off = lay.width, lay.gap, lay.thickness, lay.fold_offset
    rho = g / 2 + t
    margin = min(0.5 * t, lay.span / 4)  # tools reach this far into the pores
    edge = w / 2 + margin
    tools = []
    folds = _folds(lay, middle)
    for k, (s, side) in enumerate(folds):
        c = (side * off, s)
        # The slit: from the open band edge to the rounded end at the fold.
        tools.append(
            draw.surface(
                path(
                    [
                        (-side * edge, s - g / 2, None),
                        (side * off, s - g / 2, c),
                        (side * (off + g / 2), s, c),
                        (side * off, s + g / 2, None),
                        (-side * edge, s + g / 2, None),
                    ]
                )
            )
        )
        # The fold's outside, rounded about the same centre (end folds: run side only;
        # a single fold has none). Corners T (fold meets run edge), K (beyond the band
        # edge), A (apex on the band edge).
        lower, upper = k > 0, k < len(folds) - 1
        apex = (side * w / 2, s, c)
        if lower and upper:
            items = [
                (side * off, s - rho, None),
                (side * edge, s - rho, None),
                (side * edge, s + rho, None),
                (side * off, s + rho, c),
                apex,
            ]
        elif upper:
            items = [
                (side * w / 2, s, None),
                (side * edge, s, None),
                (side * edge, s + rho, None),
                (side * off, s + rho, c),
            ]
        elif lower:
            items = [
                (side * off, s - rho, None),
                (side * edge, s - rho, None),
                (side * edge, s, None),
                apex,
            ]
        else:
            continue
        tools.append(draw.surface(path(items)))
    return tools


def _pore(draw: _Drawer, lay: SerpentineLayout, px: float, py: float) -> int:
    """The square pore centred at (px, py), its re-entrant corners rounded."""
    a, w, r = lay.cell_size, lay.width, lay.corner_radius
    h = (a - w) / 2
    items = []
    # Corners counter-clockwise: (+,-), (+,+), (-,+), (-,-) seen from the pore centre.
    for dx, dy in ((1, -1), (1, 1), (-1, 1), (-1, -1)):
        cx, cy = px + dx * h, py + dy * h
        # The node block at this corner, and the direction of this corner seen from it.
        i = round((cx + dx * w / 2) / a - 0.5)
        j = round((cy + dy * w / 2) / a - 0.5)
        from_block = (-dx, -dy)
        rounded = from_block == _reentrant(lay, i, j) and r > 0
        if not rounded:
            items.append((cx, cy, None))
            continue
        centre = (cx - dx * r, cy - dy * r)
        # Enter along the edge that arrives here counter-clockwise, leave along the next.
        if dx * dy < 0:  # arriving along a horizontal edge ((+,-) and (-,+) corners)
            items += [(cx - dx * r, cy, centre), (cx, cy - dy * r, None)]
        else:
            items += [(cx, cy - dy * r, centre), (cx - dx * r, cy, None)]
    return draw.surface(items)


def _corner_rounding(draw: _Drawer, lay: SerpentineLayout, i: int, j: int) -> int | None:
    """The convex corner of block (i, j) (between two open slits), rounded off."""
    R = lay.fillet_radius
    if R <= 0:
        return None
    a, w = lay.cell_size, lay.width
    sx, sy = _reentrant(lay, i, j)
    sx, sy = -sx, -sy
    X, Y = (i + 0.5) * a, (j + 0.5) * a
    px, py = X + sx * w / 2, Y + sy * w / 2
    centre = (px - sx * R, py - sy * R)
    return draw.surface([(px, py, None), (px - sx * R, py, centre), (px, py - sy * R, None)])


def _solid(gmsh, lay: SerpentineLayout, x0: float, y0: float, x1: float, y1: float):
    """The rectangle minus pores, slits and fold outsides; returns the surface tags."""
    occ = gmsh.model.occ
    draw = _Drawer(occ)
    a = lay.cell_size
    reach = a  # anything within a of the window may reach into it
    rect = occ.addRectangle(x0, y0, 0, x1 - x0, y1 - y0)
    tools = []
    i_range = range(math.floor((x0 - reach) / a), math.ceil((x1 + reach) / a) + 1)
    j_range = range(math.floor((y0 - reach) / a), math.ceil((y1 + reach) / a) + 1)

    def near(x, y, r):
        return x0 - r < x < x1 + r and y0 - r < y < y1 + r

    half = a / 2
    for i in i_range:
        for j in j_range:
            if near(i * a, j * a, half):
                tools.append(_pore(draw, lay, i * a, j * a))
            X, Y = (i + 0.5) * a, (j + 0.5) * a
            if near(X, j * a, half):  # vertical ligament of column i, midpoint y = j a
                tools += _ligament_tools(draw, lay, X, j * a, True, _middle_side(i))
            if near(i * a, Y, half):  # horizontal ligament of row j, midpoint x = i a
                tools += _ligament_tools(draw, lay, i * a, Y, False, _middle_side(j))
            if near(X, Y, lay.width / 2):
                tag = _corner_rounding(draw, lay, i, j)
                if tag is not None:
                    tools.append(tag)
    result, _ = occ.cut([(2, rect)], [(2, tag) for tag in tools])
    occ.synchronize()
    return [tag for dim, tag in result if dim == 2]


def generate(gmsh, geometry: Serpentine, mesh: MeshSpec) -> None:
    """Draw and mesh the serpentine strip in the current gmsh model (rank 0 only)."""
    lay = layout(geometry)
    surfaces = _solid(gmsh, lay, 0.0, lay.bottom, geometry.length, lay.top)
    mesh_strip(gmsh, surfaces, lay, geometry, mesh, 1e-6 * geometry.cell_size)


def generate_cell(gmsh, geometry: Serpentine, mesh: MeshSpec) -> tuple[float, float]:
    """Mesh the mirror cell of the uncracked lattice (for W_eff), at the strip's far size.

    Markers: left, right, bottom, top. Returns the rectangle's (width, height).
    """
    x0, y0, width, height = mirror_cell(geometry)
    x1, y1 = x0 + width, y0 + height
    lay = layout(geometry, window=(x0, y0, x1, y1))
    tol = 1e-6 * geometry.cell_size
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
    return width, height
