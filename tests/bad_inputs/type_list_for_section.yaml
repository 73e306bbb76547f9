# expect: mesh: Input should be a valid dictionary.*\(got \[1, 2\]\)
geometry:
  kind: bulk_strip
  height: 8.0
  length: 20.0
  precrack_length: 4.0
mesh: [1, 2]
material: {}
loading:
  hold_stretches: [1.8, 2.3]
  ramp_time: 0.5
  max_time: 60.0
solver: {}
output:
  field_interval: 2.0
