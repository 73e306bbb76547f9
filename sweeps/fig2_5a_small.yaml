# Fig. 2.5a: honeycomb at 9 % solid, ligament length l/r varied, zigzag and armchair
# (small version, for a 2-core machine: 8 cells by 2 rows like the default case;
# armchair 9 by 4).
# Hold levels as G: 1.1, 1.2 and 1.35 times a first estimate of Gamma_0 from the scaling
# law, 0.522 r Wc x (l / 4.2 r) (x 2/sqrt(3) for armchair), 0.522 being the default
# zigzag run. A level below the true Gamma_0 arrests and is reported, not fitted.
# The armchair strip's cell counts are chosen so that its length and height match the
# zigzag's within 2 % (its cells are 1.5 l long and sqrt(3)/2 l high).
# Armchair points refine (and watch for ruptures) a band of 4 r, one cell row: the
# armchair crack meanders off the crack line. The band grows with the cell, 4 r x l / 4.2:
# 5.1 r at l = 5.4 r and 6.3 r at 6.6 r. With 4 r the ligaments the crack broke between
# x = 36 and 61 (l = 5.4 r) and between 25 and 84 (6.6 r) lay outside it, and no steady
# window could be fitted.
# Armchair at l = 5.4 r: the mirror cell behind W_eff stops converging beyond stretch 3.32,
# below the stretch of G = 1.047, so its levels are 0.853, 0.93 and 1.0 (0.80 arrested).
base: ../cases/honeycomb_zigzag.yaml
# Solver: this sweep keeps the Newton tolerance, step target and time stepping its
# documented results were made with (solver.rtol 1e-9, target_iterations 5, backward
# Euler without the local-error control: cases/honeycomb_zigzag.yaml's before it took
# 1e-4 and 3, then BDF2 with error_tolerance 5e-3), so that rerunning it reuses and
# reproduces them.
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
