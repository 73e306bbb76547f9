# Fig. 2.7: the five cell geometries at one volume fraction (0.2, thicker walls than the
# source's 9 % so that they mesh here) and l = 4.2 r, fillets 0.5 r, strips of 10 cells.
# Hold levels as G: 1.0, 1.3 and 1.7 times a scaling-law estimate per kind. Cost here:
# 5 min to hours a point (the triangle did not finish). Page: docs/verification/chapter2.md.
base: ../cases/honeycomb_zigzag.yaml
# solver as the documented results were made (rtol 1e-9, target 5, backward Euler), so reruns reuse them
set: {geometry.volume_fraction: 0.2, geometry.fillet_radius: 0.5, loading.hold_stretches: null, output.fields: false, solver.rtol: 1.0e-9, solver.target_iterations: 5, solver.time_scheme: euler, solver.error_tolerance: null}
points:
- geometry.kind: honeycomb_zigzag
  geometry.cells_x: 10
  geometry.cells_y: 2
  geometry.precrack_cells: 2
  geometry.half_model: true
  loading.hold_G: [1.16, 1.508, 1.972]
- geometry.kind: honeycomb_armchair
  geometry.cells_x: 10
  geometry.cells_y: 4
  geometry.precrack_cells: 2
  geometry.half_model: false
  loading.hold_G: [1.339, 1.741, 2.277]
- geometry.kind: square
  geometry.cells_x: 10
  geometry.cells_y: 3
  geometry.precrack_cells: 2
  geometry.half_model: true
  loading.hold_G: [1.74, 2.262, 2.958]
- geometry.kind: square45
  geometry.cells_x: 10
  geometry.cells_y: 5
  geometry.precrack_cells: 2
  geometry.half_model: false
  loading.hold_G: [1.16, 1.508, 1.972]
- geometry.kind: triangle
  geometry.cells_x: 10
  geometry.cells_y: 4
  geometry.precrack_cells: 2
  geometry.half_model: false
  loading.hold_G: [1.16, 1.508, 1.972]
x: geometry.kind
