# Square cells rotated by 45 degrees (a horizontal crack cuts the inclined walls):
# MODEL.md section 1, Fig. 2.7. l = 4.2 r, 9 % solid, fillets 1 r (walls 0.088 r).
# Whole strip (the crack line is not a mirror line). Small domain: 10 cells (59 r) long,
# H = 14.8 r.
#
# Hold levels from `softfoam effective cases/square45.yaml --G ...` for G of about
# 0.4-0.5 r Wc (a first estimate; Fig. 2.7 has the rotated square below the square).
name: square45
geometry:
  kind: square45
  ligament_length: 4.2
  volume_fraction: 0.09
  fillet_radius: 1.0
  cells_x: 10
  cells_y: 3
  precrack_cells: 2
  half_model: false
mesh:
  band_half_height: 2.0
material: {}
loading:
  hold_stretches: [3.5, 3.65, 3.8]
  max_time: 150.0
  arrest_time: 60.0
# Solver: the schema defaults. cases/honeycomb_zigzag.yaml takes rtol 1e-4 and
# target_iterations 3, measured there and on the bulk strip (1.24-1.50x faster, the same
# Gamma_0); not measured on this lattice, so not taken here (--set solver.rtol=1e-4
# --set solver.target_iterations=3 to use them).
solver: {}
output:
  field_interval: 5.0
