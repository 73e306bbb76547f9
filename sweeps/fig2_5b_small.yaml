# Fig. 2.5b: zigzag honeycomb, l = 4.2 r, solid volume fraction varied (small version).
# Hold levels as G: 1.1, 1.2 and 1.35 times 0.522 r Wc x (volume fraction / 0.09).
base: ../cases/honeycomb_zigzag.yaml
# Solver: this sweep keeps the Newton tolerance, step target and time stepping its
# documented results were made with (solver.rtol 1e-9, target_iterations 5, backward
# Euler without the local-error control: cases/honeycomb_zigzag.yaml's before it took
# 1e-4 and 3, then BDF2 with error_tolerance 5e-3), so that rerunning it reuses and
# reproduces them.
set: {geometry.cells_y: 2, output.fields: false, loading.hold_stretches: null, geometry.cells_x: 8, solver.rtol: 1.0e-9, solver.target_iterations: 5, solver.time_scheme: euler, solver.error_tolerance: null}
points:
- geometry.volume_fraction: 0.06
  loading.hold_G: [0.382, 0.417, 0.469]
- geometry.volume_fraction: 0.09
  loading.hold_G: [0.574, 0.626, 0.705]
- geometry.volume_fraction: 0.13
  loading.hold_G: [0.83, 0.905, 1.018]
- geometry.volume_fraction: 0.17
  loading.hold_G: [1.084, 1.183, 1.331]
x: geometry.volume_fraction
