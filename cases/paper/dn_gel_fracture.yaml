# Full-size DN gel fracture strip for a cluster (mpirun -n 64 softfoam run
# cases/paper/dn_gel_fracture.yaml). Not run on the 2-core development machine.
# Why: on the default strip (cases/dn_gel_fracture.yaml, H = 100 r, 30 r of crack path)
# the crack mostly runs 10-14 r and arrests as its process zone grows: a rising R-curve
# that does not reach steady state (docs/dn_gel/fracture.md). The hold levels must also
# keep the far field below the dmg onset, G < H W_onset: 10.9 r Wc at H = 100 r for
# mu2 = 0.05, 43.6 r Wc here. This strip has four times the height and a 300 r crack path
# (about 30 process-zone heights) with the fitting window in its second half.
# The hold levels are a guess spread below the onset; arrested levels are reported and not
# fitted.
name: dn_gel_fracture_paper
geometry:
  kind: bulk_strip
  height: 400.0
  length: 800.0
  precrack_length: 200.0
  half_model: true
mesh:
  size_band: 1.0
  band_half_height: 20.0   # the process zone was 8-15 r high on the small strip
  size_far: 16.0
  transition: 60.0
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
  viscosity: 0.1
  pressure_law: degrading
loading:
  hold_G: [12.0, 18.0, 24.0, 30.0]
  ramp_time: 1.0
  max_time: 3000.0
  stop_before_end: 300.0
  arrest_time: 200.0
  arrest_distance: 2.0
  steady_window: [0.25, 0.5]   # of the path from 200 r to 800 r: 350-500 r (the tip stops at 500)
solver:
  target_iterations: 8
  max_iterations: 25
  predictor: constant
output:
  field_interval: 100.0
