name: bulk_strip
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
  transition: 10.0
  cache_dir: meshes
material:
  shear_modulus: 0.2
  bulk_modulus: 200.0
  fracture_energy_density: 1.0
  intrinsic_length: 1.0
  mobility: 1.0
  viscosity: 0.0001
  initial_phase: 0.999
  scatter:
    relative_std: 0.01
    correlation_length: 1.0
    seed: 1
    modes: 256
loading:
  hold_stretches:
  - 1.7
  - 1.75
  - 1.8
  ramp_time: 1.0
  max_time: 400.0
  stop_before_end: 5.0
  arrest_time: 40.0
  arrest_distance: 1.0
  steady_window:
  - 0.3
  - 0.85
  tip_threshold: 0.5
solver:
  elements: P1P1
  dt_initial: 0.01
  dt_min: 1.0e-07
  dt_max: 2.0
  damage_increment: 0.1
  error_tolerance: null
  time_scheme: euler
  target_iterations: 5
  max_iterations: 12
  rtol: 1.0e-09
  atol: 1.0e-09
  active_set: reduced
  linear_solver: lu
  lagged_lu_iterations: 8
  lagged_lu_rtol: 1.0e-10
  petsc_options: {}
output:
  directory: results/{name}
  field_interval: 10.0
  fields: false
