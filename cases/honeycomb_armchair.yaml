# Armchair honeycomb (a horizontal crack cuts the inclined walls and meanders): l = 4.2 r,
# 9 % solid, fillets 1 r; whole strip (the crack line is no mirror line), 10 cells (63 r)
# long, H = 18.2 r; hold levels G of about 0.6-0.8 r Wc. Cost: not timed as shipped
# (the Fig. 2.5a armchair points took 15-20 min here). Full size: cases/paper/honeycomb_armchair.yaml. Page: docs/examples/honeycomb.md.
# Not size-independent: on a strip of 98 r (32 x 14 cells, the source's mesh) its crack
# arrests at G = 1.0, runs at 1.1 and 1.25 without a v -> 0 intercept, and branches at 1.4
# (docs/verification/chapter2.md, "The armchair at about 100 r"); the zigzag honeycomb's
# Gamma_0 grows about 12 % a doubling of the height through 8 rows (docs/strip_size.md).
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
# the schema defaults (the zigzag's faster settings were not measured here)
solver: {}
output:
  field_interval: 5.0
