# expect: solver\.elements: P2P1 does not run in a reduced strip
geometry: {kind: honeycomb_zigzag, ligament_length: 4.2, volume_fraction: 0.09,
           cells_x: 8, cells_y: 4, precrack_cells: 2, resolved_rows: 3}
mesh: {band_half_height: 2.0}
material: {}
loading: {hold_stretches: [2.85], max_time: 60.0, arrest_time: 30.0}
solver: {elements: P2P1}
output: {field_interval: 5.0}
