# expect: geometry\.path: garbage\.vtu does not look like a \.vtu file
geometry:
  kind: mesh_file
  path: data/garbage.vtu
  markers: {top: 3, right: 2, precrack: 6, symmetry: 5, left: 4}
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
solver: {}
output:
  field_interval: 2.0
