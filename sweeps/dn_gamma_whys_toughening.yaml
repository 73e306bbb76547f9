# The toughening factor Gamma_0 / Gamma_2nd of the default DN fracture case: the case as it
# is, and the same scene without a 1st network (first_network_modulus 1e-9, so nothing is
# left to damage; its dmg onset is then given, not calibrated, and plays no part).
# Gamma_2nd is near the 2nd network's bulk value 1.808 r Wc (times the mesh's excess at
# size_band 1 r); its hold levels are set around that.
# Then: python -m softfoam_app.dn_model results/sweeps/dn_gamma_whys_toughening
base: ../cases/dn_gel_fracture.yaml
set: {output.fields: false}
points:
- material.first_network_modulus: 1.0
- material.first_network_modulus: 1.0e-9
  material.damage_onset: 1.0
  loading.hold_G: [2.4, 2.8, 3.2]
x: material.first_network_modulus
