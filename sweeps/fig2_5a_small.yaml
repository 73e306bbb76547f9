# Fig. 2.5a: honeycombs at 9 % solid, ligament length l/r varied, zigzag and armchair, on
# the default small strip (armchair 9 x 4 cells, a band of one cell row, grown with l).
# Hold levels as G: 1.1, 1.2 and 1.35 times the scaling-law estimate 0.522 r Wc x (l / 4.2)
# (x 2/sqrt(3) for armchair). Cost here: 5-20 min a point on one core.
# Page: docs/verification/chapter2.md. Full version: sweeps/fig2_5a_full.yaml.
base: ../cases/honeycomb_zigzag.yaml
# solver as the documented results were made (rtol 1e-9, target 5, backward Euler), so reruns reuse them
set: {output.fields: false, loading.hold_stretches: null, solver.rtol: 1.0e-9, solver.target_iterations: 5, solver.time_scheme: euler, solver.error_tolerance: null}
points:
- geometry.kind: honeycomb_zigzag
  geometry.ligament_length: 3.0
  loading.hold_G: [0.411, 0.448, 0.504]
  geometry.cells_y: 2
  geometry.cells_x: 8
- geometry.kind: honeycomb_zigzag
  geometry.ligament_length: 4.2
  loading.hold_G: [0.574, 0.626, 0.705]
  geometry.cells_y: 2
  geometry.cells_x: 8
- geometry.kind: honeycomb_zigzag
  geometry.ligament_length: 5.4
  loading.hold_G: [0.739, 0.806, 0.906]
  geometry.cells_y: 2
  geometry.cells_x: 8
- geometry.kind: honeycomb_zigzag
  geometry.ligament_length: 6.6
  loading.hold_G: [0.902, 0.984, 1.107]
  geometry.cells_y: 2
  geometry.cells_x: 8
- geometry.kind: honeycomb_armchair
  geometry.ligament_length: 3.0
  loading.hold_G: [0.474, 0.517, 0.581]
  geometry.half_model: false
  geometry.cells_y: 4
  geometry.cells_x: 9
  mesh.band_half_height: 4.0
- geometry.kind: honeycomb_armchair
  geometry.ligament_length: 4.2
  loading.hold_G: [0.663, 0.723, 0.814]
  geometry.half_model: false
  geometry.cells_y: 4
  geometry.cells_x: 9
  mesh.band_half_height: 4.0
- geometry.kind: honeycomb_armchair
  geometry.ligament_length: 5.4
  loading.hold_G: [0.853, 0.93, 1.0]
  geometry.half_model: false
  geometry.cells_y: 4
  geometry.cells_x: 9
  mesh.band_half_height: 5.1
- geometry.kind: honeycomb_armchair
  geometry.ligament_length: 6.6
  loading.hold_G: [1.042, 1.137, 1.279]
  geometry.half_model: false
  geometry.cells_y: 4
  geometry.cells_x: 9
  mesh.band_half_height: 6.3
x: geometry.ligament_length
group: geometry.kind
