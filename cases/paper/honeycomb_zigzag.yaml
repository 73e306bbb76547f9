# Full-size version of cases/honeycomb_zigzag.yaml for a cluster (mpirun -n 64 softfoam run
# cases/paper/honeycomb_zigzag.yaml): the same lattice and solver on a strip 40 cells long and 10 rows high, pre-crack 5 cells;
# hold levels as G (loading.hold_G), so that the stretches follow the height. Not run on
# the development machine. Page: docs/examples/honeycomb.md.
name: honeycomb_zigzag_paper
geometry:
  kind: honeycomb_zigzag
  ligament_length: 4.2
  volume_fraction: 0.09
  fillet_radius: 1.0
  cells_x: 40
  cells_y: 10
  precrack_cells: 5
  half_model: true
mesh:
  band_half_height: 2.0      # 3 elements across the walls within 2 r of the crack line
  elements_across: 3.0
  elements_across_far: 1.5
material:
  shear_modulus: 0.2
  bulk_modulus: 200.0
  viscosity: 1.0e-4
loading:
  hold_G: [0.535, 0.597, 0.694]          # the G levels of cases/honeycomb_zigzag.yaml
  max_time: 1000.0
  arrest_time: 60.0          # a slow crack here takes 10-20 time units per cell
solver:
  time_scheme: bdf2
  error_tolerance: 5.0e-3
  rtol: 1.0e-4
  target_iterations: 3
output:
  field_interval: 20.0
