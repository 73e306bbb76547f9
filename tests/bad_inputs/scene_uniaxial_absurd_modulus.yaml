# expect: (too large or too small to compute with|scene: uniaxial is not available|material\.yeoh_c2: )
# A Yeoh coefficient far outside the model's units: the dn_gel onset calibration cannot
# converge; the case must still be refused with one message, not a traceback.
scene: uniaxial
material:
  kind: dn_gel
  yeoh_c2: 1.0e+300
output: {}
