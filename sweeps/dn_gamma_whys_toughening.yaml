# The toughening factor Gamma_0 / Gamma_2nd of the default DN fracture case: the case as
# it is, and the same scene without a 1st network (first_network_modulus 1e-9). Cost here:
# about 30 min (not timed exactly). Then `python -m softfoam_app.studies.dn_whys results/sweeps/dn_gamma_whys_toughening`.
# Page: docs/dn_gel/fracture.md.
base: ../cases/dn_gel_fracture.yaml
set: {output.fields: false}
points:
- material.first_network_modulus: 1.0
- material.first_network_modulus: 1.0e-9
  material.damage_onset: 1.0
  loading.hold_G: [4.5, 5.5, 6.5]
x: material.first_network_modulus
