# The small bulk strip of the steady-state checks (tests/verification/test_steady.py):
# the same geometry and mesh sections as the time-stepping runs it is checked against,
# so both use the same cached mesh. Scatter off (a steady state needs uniform material).
name: steady_strip
geometry:
  kind: bulk_strip
  height: 8.0
  length: 40.0
  precrack_length: 4.0
mesh:
  size_band: 0.5
  band_half_height: 2.0
  size_far: 2.0
  transition: 3.0
material:
  scatter: {relative_std: 0.0}
loading: {}
solver: {pressure_stabilisation: 0.1}
output:
  fields: false
steady:
  speeds: [2.44, 0.5891, 0.01]
