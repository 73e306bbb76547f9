# Hexagonal honeycomb, armchair orientation (a horizontal crack cuts the inclined walls and
# meanders): MODEL.md section 1, Figs. 2.3-2.5. l = 4.2 r, 9 % solid, fillets 1 r.
# The crack line is not a mirror line of this lattice, so the whole strip is modelled.
# Small domain for a 2-core machine: 10 cells (63 r) long, H = 18.2 r; full size in
# cases/paper/honeycomb_armchair.yaml.
#
# Hold levels from `softfoam effective cases/honeycomb_armchair.yaml --G ...`: G of about
# 0.6-0.8 r Wc, i.e. 1.05-1.3 times 2/sqrt(3) x the zigzag Gamma_0.
name: honeycomb_armchair
geometry:
  kind: honeycomb_armchair
  ligament_length: 4.2
  volume_fraction: 0.09
  fillet_radius: 1.0
  cells_x: 10
  cells_y: 3
  precrack_cells: 2
  half_model: false
mesh:
  band_half_height: 4.0      # one cell row: the armchair crack meanders off y = 0
material: {}
loading:
  hold_stretches: [3.15, 3.25, 3.4]
  max_time: 150.0
  arrest_time: 60.0
# Solver: the schema defaults. cases/honeycomb_zigzag.yaml takes rtol 1e-4 and
# target_iterations 3, measured there and on the bulk strip (1.24-1.50x faster, the same
# Gamma_0); not measured on this lattice, so not taken here (--set solver.rtol=1e-4
# --set solver.target_iterations=3 to use them).
solver: {}
output:
  field_interval: 5.0
