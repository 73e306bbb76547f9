# Fig. 2.5b at 8 rows: zigzag honeycomb, l = 4.2 r, solid volume fraction 0.06-0.17, on the
# reduced strip of sweeps/fig2_5a_tall.yaml (28 x 8 cells, 4 resolved rows) at the source's
# discretisation. Hold levels as G: 0.80 and 0.90 r Wc times the small strip's Gamma_0 ratio
# to 9 %. Cost here (2026-12-23): 5-9 min a point on one core, 59 min at 6 % (5 times the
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
- geometry.volume_fraction: 0.06
  loading.hold_G: [0.501, 0.564]
- geometry.volume_fraction: 0.09
  loading.hold_G: [0.80, 0.90]
- geometry.volume_fraction: 0.13
  loading.hold_G: [1.210, 1.361]
- geometry.volume_fraction: 0.17
  loading.hold_G: [1.632, 1.836]
x: geometry.volume_fraction
