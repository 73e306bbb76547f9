# Full-size version of cases/honeycomb_armchair.yaml for a cluster (mpirun -n 64 softfoam run
# cases/paper/honeycomb_armchair.yaml): the same lattice and solver on a strip 46 cells long and 17 rows high, pre-crack 6 cells;
# hold levels as G (loading.hold_G), so that the stretches follow the height. Not run on
# the development machine. Page: docs/examples/honeycomb.md.
name: honeycomb_armchair_paper
geometry:
  kind: honeycomb_armchair
  ligament_length: 4.2
  volume_fraction: 0.09
  fillet_radius: 1.0
  cells_x: 46
  cells_y: 17
  precrack_cells: 6
  half_model: false
mesh:
  band_half_height: 4.0      # one cell row: the armchair crack meanders off y = 0
material: {}
loading:
  hold_G: [0.635, 0.688, 0.771]          # the G levels of cases/honeycomb_armchair.yaml
  max_time: 1000.0
  arrest_time: 60.0
solver: {}
output:
  field_interval: 20.0
