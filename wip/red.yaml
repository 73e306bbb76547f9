name: red
geometry:
  kind: honeycomb_zigzag
  ligament_length: 4.2
  volume_fraction: 0.09
  fillet_radius: 1.0
  cells_x: 8
  cells_y: 4
  resolved_rows: 2
  precrack_cells: 2
  half_model: true
mesh:
  band_half_height: 2.0
  elements_across: 3.0
  elements_across_far: 1.5
  cache_dir: /tmp/sf/red/meshes
material:
  shear_modulus: 0.2
  bulk_modulus: 200.0
  viscosity: 1.0e-4
loading:
  hold_stretches: [2.85]
  max_time: 150.0
  arrest_time: 60.0
solver:
  time_scheme: bdf2
  error_tolerance: 5.0e-3
  rtol: 1.0e-4
  target_iterations: 3
output:
  field_interval: 5.0
  directory: /tmp/sf/red/out
