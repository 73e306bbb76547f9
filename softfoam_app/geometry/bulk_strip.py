"""A strip of bulk solid with an edge pre-crack on its mid-line (docs/theory/foam.md, Fig. 2.2).

Undeformed frame: the crack line is y = 0, the pre-crack runs from x = 0 to
x = precrack_length, the strip spans 0 <= x <= length. A half model spans
0 <= y <= H/2; a full model -H/2 <= y <= H/2 with the crack line embedded in the mesh.
"""

from __future__ import annotations

from softfoam_app.case.geometry import BulkStrip, MeshSpec

# Facet markers shared with the model's boundary conditions.
MARKERS = {"bottom": 1, "right": 2, "top": 3, "left": 4, "symmetry": 5, "precrack": 6}


def generate(gmsh, geometry: BulkStrip, mesh: MeshSpec) -> None:
    """Draw and mesh the strip in the current gmsh model (called on rank 0 only)."""
    if mesh.band_pattern == "structured":
        _generate_structured(gmsh, geometry, mesh)
        return
    occ = gmsh.model.geo
    L, a = geometry.length, geometry.precrack_length
    top = geometry.height / 2
    bottom = 0.0 if geometry.half_model else -top
    h = mesh.size_far
    p_bl = occ.addPoint(0, bottom, 0, h)
    p_br = occ.addPoint(L, bottom, 0, h)
    p_tr = occ.addPoint(L, top, 0, h)
    p_tl = occ.addPoint(0, top, 0, h)
    lines = {}
    if geometry.half_model:
        p_tip = occ.addPoint(a, 0, 0, h)
        lines["precrack"] = [occ.addLine(p_bl, p_tip)]
        lines["symmetry"] = [occ.addLine(p_tip, p_br)]
        lines["right"] = [occ.addLine(p_br, p_tr)]
        lines["top"] = [occ.addLine(p_tr, p_tl)]
        lines["left"] = [occ.addLine(p_tl, p_bl)]
        loop = lines["precrack"] + lines["symmetry"] + lines["right"] + lines["top"] + lines["left"]
        surface = occ.addPlaneSurface([occ.addCurveLoop(loop)])
        embedded = []
    else:
        p_ml = occ.addPoint(0, 0, 0, h)
        p_tip = occ.addPoint(a, 0, 0, h)
        p_mr = occ.addPoint(L, 0, 0, h)
        lines["bottom"] = [occ.addLine(p_bl, p_br)]
        lines["right"] = [occ.addLine(p_br, p_mr), occ.addLine(p_mr, p_tr)]
        lines["top"] = [occ.addLine(p_tr, p_tl)]
        lines["left"] = [occ.addLine(p_tl, p_ml), occ.addLine(p_ml, p_bl)]
        loop = lines["bottom"] + lines["right"] + lines["top"] + lines["left"]
        surface = occ.addPlaneSurface([occ.addCurveLoop(loop)])
        lines["precrack"] = [occ.addLine(p_ml, p_tip)]
        embedded = lines["precrack"] + [occ.addLine(p_tip, p_mr)]
    occ.synchronize()
    if embedded:
        gmsh.model.mesh.embed(1, embedded, 2, surface)
    gmsh.model.addPhysicalGroup(2, [surface], 1, name="solid")
    for name, tags in lines.items():
        gmsh.model.addPhysicalGroup(1, tags, MARKERS[name], name=name)

    _mesh_with_band_field(gmsh, geometry, mesh)


def _mesh_with_band_field(gmsh, geometry: BulkStrip, mesh: MeshSpec) -> None:
    """Size the unstructured triangles by a box field about the band and mesh."""
    L, band = geometry.length, mesh.band_half_height
    field = gmsh.model.mesh.field
    box = field.add("Box")
    field.setNumber(box, "VIn", mesh.size_band)
    field.setNumber(box, "VOut", mesh.size_far)
    field.setNumber(box, "XMin", -1.0)
    field.setNumber(box, "XMax", L + 1.0)
    field.setNumber(box, "YMin", -band)
    field.setNumber(box, "YMax", band)
    field.setNumber(box, "Thickness", mesh.transition)
    field.setAsBackgroundMesh(box)
    gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
    gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
    gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 0)
    gmsh.option.setNumber("Mesh.Algorithm", 6)
    gmsh.model.mesh.generate(2)


def _generate_structured(gmsh, geometry: BulkStrip, mesh: MeshSpec) -> None:
    """The strip with its band |y| <= band_half_height a grid of size_band squares.

    Each band rectangle (one in a half model, two in a full one, on either side of the
    crack line) is a transfinite surface whose bottom or top side is the crack line in two
    curves (the pre-crack and the path ahead of it), each square cut into two triangles
    with alternating diagonals; the rest of the strip is meshed as the unstructured strip
    is, from the band's edge outwards. The schema has checked that the lengths are whole
    multiples of size_band, so the grid's squares are exact.
    """
    geo = gmsh.model.geo
    L, a, h = geometry.length, geometry.precrack_length, mesh.size_band
    top, band = geometry.height / 2, mesh.band_half_height
    n_pre, n_path, n_band = (round(v / h) for v in (a, L - a, band))
    far = mesh.size_far

    p_line = [geo.addPoint(0, 0, 0, h), geo.addPoint(a, 0, 0, h), geo.addPoint(L, 0, 0, h)]
    precrack = geo.addLine(p_line[0], p_line[1])
    path = geo.addLine(p_line[1], p_line[2])
    for curve, n in ((precrack, n_pre), (path, n_path)):
        geo.mesh.setTransfiniteCurve(curve, n + 1)
    lines = {"precrack": [precrack], "right": [], "left": []}
    if geometry.half_model:  # in a full model the path is the two rectangles' shared side
        lines["symmetry"] = [path]
    surfaces = []
    sides = (1,) if geometry.half_model else (1, -1)
    for side in sides:
        # the band's rectangle on this side, from the crack line to its edge at y = side band
        e_left = geo.addPoint(0, side * band, 0, h)
        e_right = geo.addPoint(L, side * band, 0, h)
        edge = geo.addLine(e_right, e_left)
        right = geo.addLine(p_line[2], e_right)
        left = geo.addLine(e_left, p_line[0])
        geo.mesh.setTransfiniteCurve(edge, n_pre + n_path + 1)
        for curve in (right, left):
            geo.mesh.setTransfiniteCurve(curve, n_band + 1)
        # every loop counter-clockwise, so that all triangles keep one orientation
        loop = [precrack, path, right, edge, left]
        corners = [p_line[0], p_line[2], e_right, e_left]
        if side < 0:
            loop, corners = [-c for c in reversed(loop)], corners[:1] + corners[:0:-1]
        rectangle = geo.addPlaneSurface([geo.addCurveLoop(loop)])
        geo.mesh.setTransfiniteSurface(rectangle, "AlternateLeft", corners)
        # the unstructured rest of the strip on this side, from the band's edge outwards
        o_left = geo.addPoint(0, side * top, 0, far)
        o_right = geo.addPoint(L, side * top, 0, far)
        o_right_side = geo.addLine(e_right, o_right)
        o_edge = geo.addLine(o_right, o_left)
        o_left_side = geo.addLine(o_left, e_left)
        loop = [-edge, o_right_side, o_edge, o_left_side]
        if side < 0:
            loop = [-c for c in reversed(loop)]
        outer = geo.addPlaneSurface([geo.addCurveLoop(loop)])
        surfaces += [rectangle, outer]
        lines["right"] += [right, o_right_side]
        lines["left"] += [left, o_left_side]
        lines["top" if side > 0 else "bottom"] = [o_edge]
    geo.synchronize()
    gmsh.model.addPhysicalGroup(2, surfaces, 1, name="solid")
    for name, tags in lines.items():
        gmsh.model.addPhysicalGroup(1, tags, MARKERS[name], name=name)
    _mesh_with_band_field(gmsh, geometry, mesh)
