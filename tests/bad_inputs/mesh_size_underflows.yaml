# expect: mesh\.size_band: mesh\.size_band and mesh\.size_far give about 1e\+18 cells
geometry:
  kind: bulk_strip
  height: 8.0
  length: 20.0
  precrack_length: 4.0
mesh:
  size_band: 1.0e-300
  band_half_height: 2.0
  size_far: 2.0
  transition: 3.0
material: {}
loading:
  hold_stretches: [1.8, 2.3]
  ramp_time: 0.5
  max_time: 60.0
solver: {}
output:
  field_interval: 2.0
