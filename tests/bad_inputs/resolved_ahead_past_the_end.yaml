# expect: geometry\.resolved_ahead: resolved_ahead \(12\) must be smaller than the cells ahead of the pre-crack, cells_x - precrack_cells \(12\): give at most 11
geometry: {kind: honeycomb_zigzag, ligament_length: 4.2, volume_fraction: 0.09,
           cells_x: 16, cells_y: 4, precrack_cells: 4, resolved_rows: 2, resolved_ahead: 12}
mesh: {band_half_height: 2.0, periodic: true}
material: {}
loading: {hold_stretches: [2.0], treadmill_path: 50.0}
solver: {}
output: {}
