# A tiny double-network gel strip for the DN fracture tests: seconds, not minutes.
# The uniaxial calibration (mu1 = 1, mu2 = 0.05, yield 0.75); a short, low strip at hold
# stretches high enough that the crack runs (the far field is damaged there: not a
# measurement, it exercises the DN path of the runner end to end).
name: tiny_dn_strip
geometry:
  kind: bulk_strip
  height: 6.0
  length: 12.0
  precrack_length: 3.0
mesh:
  size_band: 1.0
  band_half_height: 1.5
  size_far: 2.0
  transition: 2.0
material:
  kind: dn_gel
  second_network_modulus: 0.05
loading:
  hold_stretches: [1.22, 1.25]
  ramp_time: 0.5
  max_time: 20.0
  stop_before_end: 2.0
  arrest_time: 10.0
solver: {}
output:
  field_interval: 2.0
