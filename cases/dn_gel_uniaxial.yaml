# Double-network gel in homogeneous incompressible uniaxial tension (Fig. 5.8), mu1 = 1
# and mu2 from 0.5 to 0.0005, each dmg onset calibrated to the 0.75 yield. A material
# point: about a second. Page: docs/examples/dn_gel.md (details: docs/scenes/uniaxial.md).
scene: uniaxial
name: dn_gel_uniaxial
material:
  kind: dn_gel
  first_network_modulus: 1.0
  yeoh_c2: 2.0
  yeoh_c3: 0.05
  yield_stress: 0.75            # the peak the dmg onset is calibrated to
  damage_final_ratio: 2.0       # dmg reaches 0 at twice its onset (in max I1 - 3)
  damage_shape: cubic
second_network_moduli: [0.5, 0.05, 0.005, 0.0005]
loading:
  max_stress: 1.5               # each curve turns on its fully damaged branch at 1.5 mu1
  points: 4001
  unload: true
output:
  directory: results/{name}
