# Gamma_0 against the hysteresis W_hys of the DN gel (MODEL.md section 2, Fig. 5.13),
# small version: five 2nd-network moduli and the 2nd network alone, on the default
# fracture case (H = 100 r, 30 r of crack path), no field output.
#
# Wc = 0.5 mu1 here, against 1 in cases/dn_gel_fracture.yaml. Wc / mu1 is not in the
# source (a documented choice, docs/dn_gel/fracture.md). With Wc = 1 mu1 the crack on this
# strip ran 10-14 r from the pre-crack and arrested at most levels, up to 0.96 of the
# far-field onset G_onset (where the 1st network would damage everywhere): the process zone
# keeps growing as the crack runs, a rising R-curve whose plateau the 30 r path does not
# reach below G_onset. Halving Wc halves the toughness and the process zone, while G_onset
# (H times the loading work at the dmg onset: 6.06, 8.31, 9.80, 10.91 and 11.82 r mu1 for
# these moduli) does not change: every probed level then runs steadily (mu2 = 0.5,
# G = 3.0, 3.5, 4.0: v = 0.278, 0.418, 0.548). The full version
# (sweeps/dn_gamma_whys_full.yaml) keeps Wc = 1 mu1 on the H = 400 r strip.
#
# The dmg onset of each modulus is calibrated to the 0.75 yield, as in
# cases/dn_gel_uniaxial.yaml; W_hys = 0.058, 0.099, 0.129, 0.153 and 0.172 mu1.
# The last point drops the 1st network (mu1 = 1e-9, no damage): its Gamma_0 is
# Gamma_2nd, the toughening factor's denominator.
# Then: python -m softfoam_app.dn_model results/sweeps/dn_gamma_whys_small
# (W_hys, theta_T, Gamma_0, toughening, process zone and the power of Gamma_0 ~ W_hys^n
# with its standard error, next to the source's 0.52; written to gamma_whys.json).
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
