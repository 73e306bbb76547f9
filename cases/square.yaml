# Square cells, walls along x and y (0 degrees): MODEL.md section 1, Fig. 2.7. l = 4.2 r,
# 9 % solid, fillets 1 r: the fillets hold about half of the solid here, so the walls are
# only 0.088 r thick and the mesh (3 elements across) is fine. Half model on the crack line
# (a mirror line of this lattice). Small domain: 12 cells (50 r) long, H = 25.2 r.
#
# Hold levels from `softfoam effective cases/square.yaml --G ...` for G of about
# 1.0-1.3 r Wc (a first estimate; Fig. 2.7 has the square lattice the toughest).
name: square
geometry:
  kind: square
  ligament_length: 4.2
  volume_fraction: 0.09
  fillet_radius: 1.0
  cells_x: 12
  cells_y: 3
  precrack_cells: 2
  half_model: true
mesh:
  band_half_height: 2.0
material: {}
loading:
  hold_stretches: [3.95, 4.1, 4.35]
  max_time: 150.0
  arrest_time: 60.0
# Solver: the schema defaults. cases/honeycomb_zigzag.yaml takes rtol 1e-4 and
# target_iterations 3, measured there and on the bulk strip (1.24-1.50x faster, the same
# Gamma_0); not measured on this lattice, so not taken here (--set solver.rtol=1e-4
# --set solver.target_iterations=3 to use them).
solver: {}
output:
  field_interval: 5.0
