# Full-size version of cases/square.yaml for a cluster (mpirun -n 64 softfoam run
# cases/paper/square.yaml): the same lattice and solver on a strip 60 cells long and 15 rows high, pre-crack 6 cells;
# hold levels as G (loading.hold_G), so that the stretches follow the height. Not run on
# the development machine. Page: docs/examples/honeycomb.md.
name: square_paper
geometry:
  kind: square
  ligament_length: 4.2
  volume_fraction: 0.09
  fillet_radius: 1.0
  cells_x: 60
  cells_y: 15
  precrack_cells: 6
  half_model: true
mesh:
  band_half_height: 2.0
material: {}
loading:
  hold_G: [1.053, 1.148, 1.315]          # the G levels of cases/square.yaml
  max_time: 1000.0
  arrest_time: 60.0
solver: {}
output:
  field_interval: 20.0
