"""The cell count a geometry and mesh section will give, estimated before any meshing."""

from __future__ import annotations

from softfoam_app.case.geometry import MeshSpec, is_lattice
from softfoam_app.geometry.lattice_layout import solve_thickness

ESTIMATE_CAP = 10**18


def _triangles(
    length: float, extent: float, band: float, transition: float, h_band: float, h_far: float
) -> float:
    """Triangles of a strip side of this extent from the crack line: band, ramp, far field.

    A triangle of size h covers about sqrt(3)/4 h^2 (equilateral); in the ramp h grows
    linearly from h_band to h_far over transition, as gmsh's Box field does.
    """
    area = 3**0.5 / 4
    band = min(band, extent)
    ramp = min(transition, extent - band)
    far = extent - band - ramp
    slope = (h_far - h_band) / transition
    if slope > 0:
        ramp_cells = (1 / h_band - 1 / (h_band + slope * ramp)) / slope
    else:
        ramp_cells = ramp / h_band**2
    return length / area * (band / h_band**2 + ramp_cells + far / h_far**2)


def estimate_cells(geometry, mesh: MeshSpec) -> int | None:
    """About the number of cells of the strip's mesh; None for a mesh file.

    Lattices: the band and far sizes are those of geometry.lattice.element_sizes (finer for
    thin walls), over the solid fraction of the strip's area. For the seven cases in
    cases/ it is 5 to 11 % below gmsh's count. Absurd sizes give at most ESTIMATE_CAP.
    """
    if geometry.kind == "mesh_file":
        return None
    h_band, h_far, solid = mesh.size_band, mesh.size_far, 1.0
    if geometry.kind == "serpentine":
        thickness, solid = geometry.ligament_thickness, geometry.volume_fraction
    elif is_lattice(geometry.kind):
        thickness, _, solid = solve_thickness(
            geometry.kind,
            geometry.ligament_length,
            geometry.volume_fraction,
            geometry.fillet_radius,
        )
    if is_lattice(geometry.kind):
        h_band = min(h_band, thickness / mesh.elements_across)
        h_far = max(h_band, min(h_far, thickness / mesh.elements_across_far))
    sides = 1 if geometry.half_model else 2
    try:
        total = (
            solid
            * sides
            * _triangles(
                geometry.length,
                geometry.height / 2,
                mesh.band_half_height,
                mesh.transition,
                h_band,
                h_far,
            )
        )
    except (ZeroDivisionError, OverflowError):  # sizes too small for floating point
        return ESTIMATE_CAP
    return round(total) if total < ESTIMATE_CAP else ESTIMATE_CAP
