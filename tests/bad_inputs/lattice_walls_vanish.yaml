# expect: give about 1e\+18 cells .*mesh\.max_cells = 2000000
geometry:
  kind: honeycomb_zigzag
  ligament_length: 4.2
  volume_fraction: 1.0e-320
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
