# Full-size version of cases/dn_gel_fracture.yaml for a cluster (mpirun -n 64): four times
# the height (H = 400 r) and a 300 r crack path, so that the process zone can reach a
# steady state (on the small strip it keeps growing). Hold levels: a guess below the
# far-field dmg onset (43.6 r Wc here). Not run on the development machine.
# Page: docs/examples/dn_gel.md (details: docs/dn_gel/fracture.md).
name: dn_gel_fracture_paper
geometry:
  kind: bulk_strip
  height: 400.0
  length: 800.0
  precrack_length: 200.0
  half_model: true
mesh:
  size_band: 1.0
  band_half_height: 20.0   # the process zone was 8-15 r high on the small strip
  size_far: 16.0
  transition: 60.0
material:
  kind: dn_gel
  first_network_modulus: 1.0
  second_network_modulus: 0.05
  yeoh_c2: 2.0
  yeoh_c3: 0.05
  yield_stress: 0.75
  damage_final_ratio: 2.0
  damage_shape: cubic
  fracture_energy_density: 1.0
  viscosity: 0.1
  pressure_law: degrading
loading:
  hold_G: [12.0, 18.0, 24.0, 30.0]
  ramp_time: 1.0
  max_time: 3000.0
  stop_before_end: 300.0
  arrest_time: 200.0
  arrest_distance: 2.0
  steady_window: [0.25, 0.5]   # of the path from 200 r to 800 r: 350-500 r (the tip stops at 500)
solver:
  target_iterations: 8
  max_iterations: 25
  predictor: constant
output:
  field_interval: 100.0
