# Triangular cells, horizontal walls (a horizontal crack cuts the inclined walls):
# MODEL.md section 1, Fig. 2.7. l = 4.2 r, 9 % solid. A 1 r fillet does not fit these small
# pores at 9 %: the generator reduces it (with a warning) to 0.41 r, where the fillets hold
# half of the solid; walls 0.055 r. Whole strip. Small domain: 12 cells (50 r) long,
# H = 18.2 r.
#
# Hold levels from `softfoam effective cases/triangle.yaml --G ...` for G of about
# 0.4-0.5 r Wc (a first estimate).
name: triangle
geometry:
  kind: triangle
  ligament_length: 4.2
  volume_fraction: 0.09
  fillet_radius: 1.0
  cells_x: 12
  cells_y: 3
  precrack_cells: 2
  half_model: false
mesh:
  band_half_height: 2.0
material: {}
loading:
  hold_stretches: [3.2, 3.3, 3.5]
  max_time: 150.0
  arrest_time: 60.0
# Solver: the schema defaults. cases/honeycomb_zigzag.yaml takes rtol 1e-4 and
# target_iterations 3, measured there and on the bulk strip (1.24-1.50x faster, the same
# Gamma_0); not measured on this lattice, so not taken here (--set solver.rtol=1e-4
# --set solver.target_iterations=3 to use them).
solver: {}
output:
  field_interval: 5.0
