# Gamma_0 against the hysteresis W_hys of the DN gel (Fig. 5.13), small version: seven
# 2nd-network moduli and the 2nd network alone (the last point, mu1 = 1e-9: Gamma_2nd) on
# the default fracture strip, no field output, at Wc = 0.5 mu1 (at Wc = mu1 most levels
# arrest on this strip). Cost here: 63 min for the eight points. Then
# `python -m softfoam_app.studies.dn_whys results/sweeps/dn_gamma_whys_small`. Page: docs/dn_gel/fracture.md.
base: ../cases/dn_gel_fracture.yaml
set: {output.fields: false, material.fracture_energy_density: 0.5}
points:
- material.second_network_modulus: 0.5
  loading.hold_G: [3.0, 3.5, 4.0]
- material.second_network_modulus: 0.3
  loading.hold_G: [3.0, 3.5, 4.0]
- material.second_network_modulus: 0.2
  loading.hold_G: [3.0, 3.5, 4.0]
- material.second_network_modulus: 0.15
  loading.hold_G: [3.0, 3.5, 4.0]
- material.second_network_modulus: 0.1
  loading.hold_G: [3.0, 3.5, 4.0]
- material.second_network_modulus: 0.05
  loading.hold_G: [3.0, 3.5, 4.0, 4.5, 5.0]
- material.second_network_modulus: 0.02   # G = 3.0, 3.5, 4.0 arrested after 2-8 r (probe)
  loading.hold_G: [4.5, 5.0, 5.5]
- material.first_network_modulus: 1.0e-9
  material.damage_onset: 1.0
  loading.hold_G: [2.25, 2.75, 3.25]
x: material.second_network_modulus
