# The bulk strip of cases/bulk_strip.yaml (same geometry, mesh and solver sections) with
# its crack solved in its own frame (softfoam_app/steady, docs/steady_state.md): G(v) at
# each speed directly, from fast to slow, no time stepping, no window fitting. Scatter is
# off (scattered properties travel with the material, so nothing would be steady); the
# loading section is not used by a steady case.
# summary.json's strip_limit is what G tends to as h -> 0 and v -> 0 on this strip (the
# wake column): 1.9985 r Wc at H = 20 r, -1.4 % against the 1D profile's 2.0268.
name: bulk_steady
geometry:
  kind: bulk_strip
  height: 20.0
  length: 60.0
  precrack_length: 10.0
  half_model: true
mesh:
  size_band: 0.5
  band_half_height: 3.0
  size_far: 4.0
material:
  shear_modulus: 0.2
  bulk_modulus: 200.0
  viscosity: 1.0e-4
  scatter: {relative_std: 0.0}
loading: {}
solver:
  pressure_stabilisation: 0.1
output:
  fields: false
steady:
  speeds: [3.0, 2.0, 1.0, 0.5, 0.2, 0.1, 0.05, 0.02, 0.01]
