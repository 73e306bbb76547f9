# Full-size version of cases/triangle.yaml for a cluster (mpirun -n 64 softfoam run
# cases/paper/triangle.yaml): the same lattice and solver on a strip 70 cells long and 18 rows high, pre-crack 8 cells;
# hold levels as G (loading.hold_G), so that the stretches follow the height. Not run on
# the development machine. Page: docs/examples/honeycomb.md. Its horizontal walls buckle in
# the strip, not in the mirror cell, so G = W_eff H overstates what the strip holds (the
# run warns): read Gamma_0 from the energy it releases (gamma_0_released).
name: triangle_paper
geometry:
  kind: triangle
  ligament_length: 4.2
  volume_fraction: 0.09
  fillet_radius: 0.4  # the largest below the 0.409 r that fits these pores
  cells_x: 70
  cells_y: 18
  precrack_cells: 8
  half_model: false
mesh:
  band_half_height: 2.0
  max_cells: 8.0e+6          # about 7.2e6 cells (estimated before meshing): a cluster run
material: {}
loading:
  hold_G: [0.422, 0.456, 0.528]          # the G levels of cases/triangle.yaml
  max_time: 1000.0
  arrest_time: 60.0
solver: {}
output:
  field_interval: 20.0
