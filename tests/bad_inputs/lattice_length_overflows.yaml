# expect: \(top level\): the case's numbers are too large or too small to compute with \(OverflowError
geometry:
  kind: honeycomb_zigzag
  ligament_length: 1.0e+300
  volume_fraction: 0.09
  cells_x: 4
  cells_y: 1
  precrack_cells: 1
mesh:
  band_half_height: 2.0
material: {}
loading:
  hold_stretches: [1.8, 2.3]
  ramp_time: 0.5
  max_time: 60.0
solver: {}
output:
  field_interval: 2.0
