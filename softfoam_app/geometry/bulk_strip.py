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

    band = mesh.band_half_height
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
