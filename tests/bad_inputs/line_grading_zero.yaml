# expect: mesh\.line_grading: Input should be greater than 0 \(got 0\)
geometry:
  kind: bulk_strip
  height: 8.0
  length: 20.0
  precrack_length: 4.0
mesh:
  size_band: 0.5
  band_half_height: 2.0
  line_grading: 0
material: {}
loading:
  hold_stretches: [1.8, 2.3]
solver: {}
output: {}
