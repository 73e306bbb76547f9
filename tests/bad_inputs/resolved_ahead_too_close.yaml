# expect: geometry\.resolved_ahead: resolved_ahead \(2\): the band must end at least 4 cells ahead of the pre-crack's tip
geometry: {kind: honeycomb_zigzag, ligament_length: 4.2, volume_fraction: 0.09,
           cells_x: 16, cells_y: 4, precrack_cells: 4, resolved_rows: 2, resolved_ahead: 2}
mesh: {band_half_height: 2.0, periodic: true}
material: {}
loading: {hold_stretches: [2.0], treadmill_path: 50.0}
solver: {}
output: {}
