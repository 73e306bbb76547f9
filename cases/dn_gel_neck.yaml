# Double-network gel strip in plane-strain tension: it follows the law to its peak, then
# nucleates and propagates a neck at a plateau stress. Cost here: about 4 min on one core
# (11k dofs). Page: docs/examples/dn_gel.md (details: docs/scenes/neck.md).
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
