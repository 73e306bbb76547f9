# Fig. 2.5b: zigzag honeycomb, l = 4.2 r, solid volume fraction 0.06-0.17, on the default
# small strip. Hold levels as G: 1.1, 1.2 and 1.35 times 0.522 r Wc x (fraction / 0.09).
# Cost here: about 5-10 min a point on one core. Page: docs/verification/chapter2.md.
base: ../cases/honeycomb_zigzag.yaml
# solver as the documented results were made (rtol 1e-9, target 5, backward Euler), so reruns reuse them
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
