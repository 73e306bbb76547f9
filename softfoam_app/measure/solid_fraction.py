"""Wall thickness, fillet and solid fraction of a lattice strip: target, exact and meshed."""

from __future__ import annotations

from softfoam_app.case.schema import Case
from softfoam_app.geometry import lattice_layout, serpentine_layout
from softfoam_app.models.foam import FoamModel


def lattice_report(case: Case, model: FoamModel) -> dict:
    """Wall thickness, fillet and solid fraction: the target, the exact and the meshed one."""
    import ufl
    from dolfinx import fem

    geo = case.geometry
    if geo.kind == "serpentine":
        area = model.assemble_scalar(fem.form(fem.Constant(model.mesh, 1.0) * ufl.dx(model.mesh)))
        return serpentine_layout.report(geo, case.mesh, area)
    lay = lattice_layout.layout(geo, warn_fillet=False)
    resolved = model.resolved if model.resolved is not None else fem.Constant(model.mesh, 1.0)
    area = model.assemble_scalar(fem.form(resolved * ufl.dx(model.mesh)))
    strip = geo.length * (lay.top - lay.bottom)
    if model.resolved is not None:  # a reduced strip: the fraction of its resolved band
        edge = lattice_layout.band_height(geo.kind, geo.ligament_length, geo.resolved_rows)
        # the band's own extent along x (geometry.resolved_behind, resolved_ahead)
        extent = lattice_layout.band_end(geo) - lattice_layout.band_start(geo)
        strip = extent * (edge - (lay.bottom if geo.half_model else -edge))
    h_in, h_out = lattice_layout.element_sizes(lay, case.mesh)
    return {
        "wall_thickness": lay.thickness,
        "fillet_radius": lay.fillet_radius,
        "volume_fraction_target": geo.volume_fraction,
        "volume_fraction_lattice": lay.volume_fraction,
        "volume_fraction_meshed": area / strip,
        "meshed_area": area,
        "length": geo.length,
        "height": geo.height,
        "precrack_length": geo.precrack_length,
        "element_size_band": h_in,
        "element_size_far": h_out,
    }
