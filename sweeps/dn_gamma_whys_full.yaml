# Gamma_0 against the hysteresis W_hys of the DN gel (MODEL.md section 2, Fig. 5.13),
# full version for a cluster: the moduli of sweeps/dn_gamma_whys_small.yaml and the 2nd
# network alone, at Wc = 1 mu1 (the fracture scene's), on the H = 400 r strip of
# cases/paper/dn_gel_fracture.yaml (300 r of crack path; the far-field onset G is four
# times the small strip's: 24.2, 33.2, 39.2, 43.6 and 47.3 r mu1 for these moduli).
# Not run here. The hold levels are a guess spread below each onset; arrested levels are
# reported, not fitted. Then: python -m softfoam_app.dn_model results/sweeps/dn_gamma_whys_full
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
