# Gamma_0 against W_hys of the DN gel (Fig. 5.13), full version for a cluster: the small
# sweep's moduli and the 2nd network alone at Wc = mu1 on the H = 400 r strip of
# cases/paper/dn_gel_fracture.yaml. Not run here. Then
# `python -m softfoam_app.studies.dn_whys results/sweeps/dn_gamma_whys_full`. Page: docs/dn_gel/fracture.md.
base: ../cases/paper/dn_gel_fracture.yaml
set: {output.fields: false}
points:
- material.second_network_modulus: 0.5
  loading.hold_G: [8.0, 12.0, 16.0, 20.0]
- material.second_network_modulus: 0.2
  loading.hold_G: [8.0, 12.0, 16.0, 20.0, 24.0]
- material.second_network_modulus: 0.1
  loading.hold_G: [8.0, 12.0, 16.0, 20.0, 24.0]
- material.second_network_modulus: 0.05
  loading.hold_G: [12.0, 18.0, 24.0, 30.0]
- material.second_network_modulus: 0.02
  loading.hold_G: [12.0, 18.0, 24.0, 30.0]
- material.first_network_modulus: 1.0e-9
  material.damage_onset: 1.0
  loading.hold_G: [4.5, 5.5, 6.5, 8.0]
x: material.second_network_modulus
