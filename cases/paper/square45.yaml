# Full-size version of cases/square45.yaml for a cluster (mpirun -n 64 softfoam run
# cases/paper/square45.yaml): the same lattice and solver on a strip 50 cells long and 22 rows high, pre-crack 6 cells;
# hold levels as G (loading.hold_G), so that the stretches follow the height. Not run on
# the development machine. Page: docs/examples/honeycomb.md.
name: square45_paper
geometry:
  kind: square45
  ligament_length: 4.2
  volume_fraction: 0.09
  fillet_radius: 1.0
  cells_x: 50
  cells_y: 22
  precrack_cells: 6
  half_model: false
mesh:
  band_half_height: 2.0
  max_cells: 3.0e+6          # about 2.4e6 cells (estimated before meshing): a cluster run
material: {}
loading:
  hold_G: [0.413, 0.461, 0.512]          # the G levels of cases/square45.yaml
  max_time: 1000.0
  arrest_time: 60.0
solver: {}
output:
  field_interval: 20.0
