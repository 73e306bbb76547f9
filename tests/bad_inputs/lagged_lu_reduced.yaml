# expect: solver: .*linear_solver lagged_lu needs active_set fixed_pattern
geometry:
  kind: bulk_strip
  height: 8.0
  length: 20.0
  precrack_length: 4.0
mesh:
  size_band: 0.5
  band_half_height: 2.0
  size_far: 2.0
  transition: 3.0
material: {}
loading:
  hold_stretches: [1.8, 2.3]
  ramp_time: 0.5
  max_time: 60.0
solver:
  linear_solver: lagged_lu
output:
  field_interval: 2.0
