# Serpentine foam (Figs. 2.8-2.10): square lattice of node spacing 18.8 r, walls 1 r,
# 75 % solid, 3 folds a ligament; half strip 7 cells long, 2 rows high (H = 75.2 r).
# Cost here: about 2 min on one core (60.6k dofs). Every level arrests: no crack grows from
# the pre-crack at these G (0.34-1.15 r Wc), below the folds' damage threshold. Past it
# cracks start, at G = 3.8-4.0, 6.0-7.6 and 9.2-12.0 r Wc on 4, 8 and 16 rows (stretches
# 4.25-4.31 down to 3.75-4.0), and run at v = 15-107, never slower: no Gamma_0 at any
# height run here (docs/examples/serpentine.md).
# Page: docs/examples/serpentine.md.
name: serpentine
geometry:
  kind: serpentine
  cell_size: 18.8
  ligament_thickness: 1.0
  volume_fraction: 0.75
  folds: 3
  fillet_radius: 1.0
  cells_x: 7
  cells_y: 2
  precrack_cells: 1
  half_model: true
mesh:
  band_half_height: 2.5      # the whole crack-line ligament (|y| <= 2.22 r) at 3 elements across
  elements_across: 3.0
  elements_across_far: 1.5
  transition: 3.0
material: {}
loading:
  # G = 0.34-1.15 r Wc; above about 3.65 the intact folds pass the damage threshold
  hold_stretches: [3.0, 3.25, 3.5, 3.75]
  max_time: 500.0
  # ruptures come 18.8 r apart: a crack at v = 0.13 still counts as running
  arrest_time: 150.0
  # the last crack-line ligament sits 9.4 r from the far end
  stop_before_end: 10.0
# the schema defaults (the honeycomb's faster settings were not measured here)
solver: {}
output:
  field_interval: 10.0
