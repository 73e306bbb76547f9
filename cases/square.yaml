# Square cells, walls along x and y (0 degrees) (Fig. 2.7): l = 4.2 r, 9 % solid, fillets 1 r; a small strip for this
# machine, hold levels from `softfoam effective`. Cost: not timed as shipped; the thin walls make it
# the costliest small case. Full size: cases/paper/square.yaml.
# Page: docs/examples/honeycomb.md (all straight-ligament lattices).
# Not size-independent, and its height effect is not measured: the zigzag honeycomb's Gamma_0
# grows about 12 % a doubling of the height through 8 rows (docs/strip_size.md).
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
# the schema defaults (the zigzag's faster settings were not measured here)
solver: {}
output:
  field_interval: 5.0
