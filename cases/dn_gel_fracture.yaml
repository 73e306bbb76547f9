# Double-network gel (MODEL.md section 2, Eqs. 5.6-5.10): the pure-shear fracture test of
# chapter 2 on a pre-cracked strip of DN gel; Gamma_0, the process zone where the 1st
# network is damaged, and the Budiansky-Hutchinson height for comparison.
# The material is the uniaxial calibration of cases/dn_gel_uniaxial.yaml: mu1 = 1,
# mu2 = 0.05, Yeoh C2 = 2, C3 = 0.05, dmg onset calibrated to the 0.75 yield, final at
# twice the onset, cubic step (Wc/mu1 = 1). G = H int s dl, the loading work of the
# uncracked strip (plane strain, with damage); the hold levels keep its far field below
# the dmg onset (stretch 1.25, G = 10.9 here), so that only the crack tip's zone damages
# (at H = 80 r and G = 6.5-8, far field at 77-93 % of the onset, every level arrested).
# A small, coarse default (size_band 1 r, a 100 r x 150 r strip): not a converged answer.
# Gamma_2nd (the same scene without a 1st network) and the toughening factor:
#   softfoam sweep sweeps/dn_gamma_whys_toughening.yaml
# See docs/dn_gel/fracture.md for the model, the choices and the measured numbers.
name: dn_gel_fracture
geometry:
  kind: bulk_strip
  height: 100.0
  length: 150.0
  precrack_length: 50.0
  half_model: true
mesh:
  size_band: 1.0
  band_half_height: 5.0
  size_far: 8.0
  transition: 20.0
material:
  kind: dn_gel
  first_network_modulus: 1.0
  second_network_modulus: 0.05
  yeoh_c2: 2.0
  yeoh_c3: 0.05
  yield_stress: 0.75
  damage_final_ratio: 2.0
  damage_shape: cubic
  fracture_energy_density: 1.0
  viscosity: 0.1           # eta m = 0.1: damps the snap of each cell through dmg's softening
  pressure_law: degrading  # (5.10) as MODEL.md reads it: incompressible where intact
loading:
  hold_G: [7.0, 7.5, 8.0]  # r Wc; stretches solved from the loading work (summary.json)
  hold_stretches: null
  ramp_time: 1.0
  max_time: 200.0
  stop_before_end: 70.0    # the tip stays far from the right end (about H/2): 30 r of path
  arrest_time: 40.0
  arrest_distance: 1.0
  steady_window: [0.05, 0.28]  # of the path from the pre-crack tip to x = L: 55-78 r (the tip stops at 80)
solver:
  target_iterations: 8
  max_iterations: 25
  predictor: constant      # the DN runs of docs/dn_gel were measured with it; near its
                           # arrest threshold this crack's path depends on the step sequence
output:
  field_interval: 20.0
