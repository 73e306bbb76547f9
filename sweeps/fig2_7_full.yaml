# Fig. 2.7, full version for a cluster: the five cell geometries at 9 % solid, l = 4.2 r,
# fillets 1 r (the triangle strip needs about 4.7 million cells; mesh.max_cells raised).
# Hold levels as G: 1.0, 1.3 and 1.7 times a scaling-law estimate per kind. Not run here.
# Page: docs/verification/chapter2.md.
base: ../cases/honeycomb_zigzag.yaml
set: {geometry.volume_fraction: 0.09, geometry.fillet_radius: 1.0, loading.hold_stretches: null,
  output.fields: true, mesh.max_cells: 8000000}
points:
- geometry.kind: honeycomb_zigzag
  geometry.cells_x: 30
  geometry.cells_y: 8
  geometry.precrack_cells: 4
  geometry.half_model: true
  loading.hold_G: [0.522, 0.679, 0.887]
- geometry.kind: honeycomb_armchair
  geometry.cells_x: 35
  geometry.cells_y: 16
  geometry.precrack_cells: 4
  geometry.half_model: false
  loading.hold_G: [0.603, 0.784, 1.025]
- geometry.kind: square
  geometry.cells_x: 50
  geometry.cells_y: 12
  geometry.precrack_cells: 4
  geometry.half_model: true
  loading.hold_G: [0.783, 1.018, 1.331]
- geometry.kind: square45
  geometry.cells_x: 35
  geometry.cells_y: 20
  geometry.precrack_cells: 4
  geometry.half_model: false
  loading.hold_G: [0.522, 0.679, 0.887]
- geometry.kind: triangle
  geometry.cells_x: 50
  geometry.cells_y: 16
  geometry.precrack_cells: 4
  geometry.half_model: false
  loading.hold_G: [0.522, 0.679, 0.887]
x: geometry.kind
