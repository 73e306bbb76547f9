# Double-network gel (MODEL.md section 2): a strip in plane-strain tension nucleates and
# propagates a neck. The law's homogeneous loading curve falls after its peak (the 1st
# network breaking) and rises again on the 2nd network; the strip follows the homogeneous
# curve up to the peak, the 1 % scatter of the moduli picks the section where it
# localises, and the neck then grows at a plateau stress while its fronts travel along the
# strip. Compared with the equal-area (work-balance) stress of the same plane-strain
# loading curve. Material: the fracture case's (mu1 = 1, mu2 = 0.05, Yeoh C2 = 2,
# C3 = 0.05, dmg onset calibrated to the 0.75 uniaxial yield).
# Results: summary.json, curve.csv, stress_stretch.png, transformed.png, neck.png (dmg maps).
# See docs/dn_gel/neck.md.
scene: neck
name: dn_gel_neck
material:
  kind: dn_gel
  first_network_modulus: 1.0
  second_network_modulus: 0.05
  yeoh_c2: 2.0
  yeoh_c3: 0.05
  yield_stress: 0.75
  damage_final_ratio: 2.0
  damage_shape: cubic
  viscosity: 0.01          # viscous stress about 0.005 mu1 at the stretch rate 1
  scatter: {relative_std: 0.01, correlation_length: 1.0, seed: 1}
geometry:
  width: 1.0
  length: 6.0
  cell_size: 0.1
loading:
  max_stretch: 2.2
  stretch_rate: 1.0
  step: 0.005
  snapshots: [1.3, 1.5, 1.7, 1.9]
output:
  directory: results/{name}
