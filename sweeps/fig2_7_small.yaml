# Fig. 2.7: the cell geometries at one volume fraction and ligament length (l = 4.2 r),
# small version: volume fraction 0.2, fillets 0.5 r (thicker walls than the source, so
# that the thin-walled triangle and square lattices mesh at a cost a 2-core machine can
# take). Hold levels as G: 1.0, 1.3 and 1.7 times a first estimate of Gamma_0, 0.522 r Wc
# x (volume fraction / 0.09) x a guessed factor per kind (armchair 2/sqrt(3), square 1.5);
# a level below the true Gamma_0 arrests and is reported, not fitted.
# Strip lengths: 10 cells for the zigzag, armchair and square45 lattices (at 6-7 cells
# their faster cracks crossed the steady window in too few ruptures: "no_steady_window").
base: ../cases/honeycomb_zigzag.yaml
# Solver: this sweep keeps the Newton tolerance, step target and time stepping its
# documented results were made with (solver.rtol 1e-9, target_iterations 5, backward
# Euler without the local-error control: cases/honeycomb_zigzag.yaml's before it took
# 1e-4 and 3, then BDF2 with error_tolerance 5e-3), so that rerunning it reuses and
# reproduces them.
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
