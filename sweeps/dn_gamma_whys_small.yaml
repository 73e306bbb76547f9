# Gamma_0 against the hysteresis W_hys of the DN gel (MODEL.md section 2, Fig. 5.13),
# small version: five 2nd-network moduli, the default fracture case otherwise (H = 100 r),
# no field output. The dmg onset of each is recalibrated to the 0.75 yield, as in
# cases/dn_gel_uniaxial.yaml; W_hys = 0.058, 0.099, 0.129, 0.153 and 0.172 mu1.
# The hold levels must keep the far field below the dmg onset, G < G_onset = 6.06, 8.31,
# 9.80, 10.91 and 11.82 r Wc for these moduli (H times the loading work at the onset).
# Measured here: below about 0.8 G_onset, and always at mu2 = 0.5, the crack ran 10-14 r
# from the pre-crack and arrested as its process zone grew (a rising R-curve that the
# 30 r path of this strip cannot take to steady state); such levels are reported as
# arrested, not fitted. mu2 = 0.5 finds no running level below its onset: it is listed
# with its arrested levels and has no Gamma_0. The other levels are set where the crack
# ran steadily in probes.
# Then: python -m softfoam_app.dn_model results/sweeps/dn_gamma_whys_small
# (W_hys, theta_T, Gamma_0, toughening, process zone and the power of Gamma_0 ~ W_hys^n
# with its standard error, next to the source's 0.52; written to gamma_whys.json).
base: ../cases/dn_gel_fracture.yaml
set: {output.fields: false}
points:
- material.second_network_modulus: 0.5
  loading.hold_G: [4.9, 5.2, 5.5, 5.8]
- material.second_network_modulus: 0.2
  loading.hold_G: [6.8, 7.2, 7.6, 8.0]
- material.second_network_modulus: 0.1
  loading.hold_G: [5.87, 6.85, 7.83]
- material.second_network_modulus: 0.05
  loading.hold_G: [7.0, 7.5, 8.0]
- material.second_network_modulus: 0.02
  loading.hold_G: [7.0, 7.5, 8.0]
x: material.second_network_modulus
