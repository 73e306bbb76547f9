# Triangular cells (Fig. 2.7): l = 4.2 r, 9 % solid, fillets 1 r; a small strip for this
# machine, hold levels from `softfoam effective`. Cost: not timed as shipped; the thin walls make it
# the costliest small case. Full size: cases/paper/triangle.yaml.
# Page: docs/examples/honeycomb.md (all straight-ligament lattices).
# Not size-independent: this 9 % cell's height effect is not measured; Fig. 2.7's 20 %
# triangle needs 11-13 % more G at equal crack speed on 8 rows than on 4 (at the source's
# mesh, docs/verification/chapter2.md), about the zigzag honeycomb's growth a doubling.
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
# the schema defaults (the zigzag's faster settings were not measured here)
solver: {}
output:
  field_interval: 5.0
