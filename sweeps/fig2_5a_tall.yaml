# Fig. 2.5a at 8 rows: zigzag honeycombs at 9 % solid, l/r varied, on the reduced strip
# (28 x 8 cells, 4 resolved rows, 8-cell pre-crack) at the source's discretisation (0.5
# elements across every wall). Hold levels as G: 0.80 and 0.90 r Wc (where the l = 4.2 r
# strip's cracks run at v = 5.0 and 7.6) times the small strip's Gamma_0 ratio to l = 4.2 r.
# Cost here (2026-12-23): 9-11 min a point on one core, 55 min at l = 3.0 r (5 times the
# steps). Page: docs/verification/chapter2.md.
base: ../cases/honeycomb_zigzag.yaml
set:
  output.fields: false
  loading.hold_stretches: null
  mesh.elements_across: 0.5
  mesh.elements_across_far: 0.5
  geometry.cells_x: 28
  geometry.cells_y: 8
  geometry.precrack_cells: 8
  geometry.resolved_rows: 4
  geometry.resolved_behind: 4
  geometry.continuum.max_stretch: 2.45
points:
- geometry.ligament_length: 3.0
  loading.hold_G: [0.540, 0.608]
- geometry.ligament_length: 4.2
  loading.hold_G: [0.80, 0.90]
- geometry.ligament_length: 5.4
  loading.hold_G: [1.064, 1.197]
- geometry.ligament_length: 6.6
  loading.hold_G: [1.360, 1.530]
x: geometry.ligament_length
