# expect: geometry\.resolved_ahead: a band that ends ahead of the pre-crack's tip needs a treadmill
geometry: {kind: honeycomb_zigzag, ligament_length: 4.2, volume_fraction: 0.09,
           cells_x: 16, cells_y: 4, precrack_cells: 4, resolved_rows: 2, resolved_ahead: 4}
mesh: {band_half_height: 2.0}
material: {}
loading: {hold_stretches: [2.0]}
solver: {}
output: {}
