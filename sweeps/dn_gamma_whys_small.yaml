# Gamma_0 against the hysteresis W_hys of the DN gel (MODEL.md section 2, Fig. 5.13),
# small version: four 2nd-network moduli (transformation strain 14 % to 67 %, W_hys 0.058
# to 0.153 mu1; the dmg onset of each recalibrated to the 0.75 yield, as in
# cases/dn_gel_uniaxial.yaml), the default fracture case otherwise, no field output.
# Hold levels as G at 0.6, 0.7 and 0.8 of the G at which the uncracked strip's far field
# reaches the dmg onset (6.05, 8.31, 9.79 and 10.91 r Wc for H = 100 r), so that only the
# crack tip's zone damages. A level below Gamma_0 arrests and is reported, not fitted.
# Then: python -m softfoam_app.dn_model results/sweeps/dn_gamma_whys_small
# (W_hys, theta_T, Gamma_0, toughening, process zone and the power of Gamma_0 ~ W_hys^n
# with its standard error, next to the source's 0.52; written to gamma_whys.json).
base: ../cases/dn_gel_fracture.yaml
set: {output.fields: false}
points:
- material.second_network_modulus: 0.5
  loading.hold_G: [3.63, 4.23, 4.84]
- material.second_network_modulus: 0.2
  loading.hold_G: [4.98, 5.81, 6.64]
- material.second_network_modulus: 0.1
  loading.hold_G: [5.87, 6.85, 7.83]
- material.second_network_modulus: 0.05
  loading.hold_G: [6.5, 7.5, 8.5]
x: material.second_network_modulus
