# The toughening factor Gamma_0 / Gamma_2nd of the default DN fracture case: the case as it
# is, and the same scene without a 1st network (first_network_modulus 1e-9, so nothing is
# left to damage; its dmg onset is then given, not calibrated, and plays no part).
# Gamma_2nd is the 2nd network's bulk value 1.808 r Wc times the mesh's excess at
# size_band 1 r, about 2x here: at G = 2.4, 2.8, 3.2 and 4.0 the crack did not run, at 5.0
# and 6.5 it ran steadily (v = 0.29, 0.63); its hold levels are set in that range.
# Then: python -m softfoam_app.dn_model results/sweeps/dn_gamma_whys_toughening
base: ../cases/dn_gel_fracture.yaml
set: {output.fields: false}
points:
- material.first_network_modulus: 1.0
- material.first_network_modulus: 1.0e-9
  material.damage_onset: 1.0
  loading.hold_G: [4.5, 5.5, 6.5]
x: material.first_network_modulus
