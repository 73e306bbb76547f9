# Double-network gel in homogeneous incompressible uniaxial tension (MODEL.md section 2,
# Fig. 5.8): a material point, no mesh; runs in about a second.
# mu1 = 1 and the 2nd-network modulus mu2 from 0.5 down to 0.0005. The dmg onset of each
# curve is calibrated (material.damage_onset left out) so that every loading curve yields,
# i.e. peaks, at the nominal stress 0.75 mu1; the Yeoh constants C2 = 2, C3 = 0.05 then give
# transformation strains of 14 % (mu2 = 0.5) to 443 % (mu2 = 0.0005), the source's 15-400 %.
# Results: summary.json (per curve yield, theta_T, theta_T/theta_e, W_hys two ways),
# stress_stretch.png and damage.png. See docs/dn_gel/uniaxial.md.
scene: uniaxial
name: dn_gel_uniaxial
material:
  kind: dn_gel
  first_network_modulus: 1.0
  yeoh_c2: 2.0
  yeoh_c3: 0.05
  yield_stress: 0.75            # the peak the dmg onset is calibrated to
  damage_final_ratio: 2.0       # dmg reaches 0 at twice its onset (in max I1 - 3)
  damage_shape: cubic
second_network_moduli: [0.5, 0.05, 0.005, 0.0005]
loading:
  max_stress: 1.5               # each curve turns on its fully damaged branch at 1.5 mu1
  points: 4001
  unload: true
output:
  directory: results/{name}
