# Double-network gel (Eqs. 5.6-5.10) in the pure-shear fracture test: half strip
# H = 100 r, 150 r long, mu2 = 0.05, Wc = mu1; hold levels as G, below the far-field dmg
# onset (G = 10.9 here). Cost here: about 7 min on one core (6.5k dofs). A small, coarse
# default (size_band 1 r): its crack speeds move by 2-4 % with the step sequence and its
# levels sit at the arrest threshold (both run on one rank, both arrest on two), so it
# gives no reproducible Gamma_0. Not size-independent: on a 200 r strip (`softfoam
# converge --heights 50 100 200`) both levels run, but their speeds scatter over 6 % with
# the time step's control, and a crack at G = 13 needs over 100 r of path to settle and
# then runs 9.5 % slower under a tighter step control with the same band energy (0.14 %);
# tightening the control to 0.00025 does not converge the speed (docs/examples/dn_gel.md).
# Why: the crack runs in bursts, its 1st network yielding cell by cell ahead of the tip
# (a band meshed as a regular grid, mesh.band_pattern: structured, makes the bursts
# regular but not the speeds: 0.918-0.969 at G = 13 under three step controls);
# `softfoam report` gives Gamma_0 = 7.354 +- 1.05 (14 %) from the batch means of its
# speeds (docs/dn_gel/fracture.md); full size: cases/paper/dn_gel_fracture.yaml.
# Page: docs/examples/dn_gel.md (details: docs/dn_gel/fracture.md).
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
  pressure_law: degrading  # (5.10): incompressible where intact (docs/theory/dn_gel.md)
loading:
  hold_G: [8.5, 9.25]      # r Wc; stretches solved from the loading work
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
  predictor: constant      # the documented runs used it; this crack's path depends on the steps
output:
  field_interval: 20.0
