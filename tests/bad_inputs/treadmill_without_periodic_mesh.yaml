# expect: loading\.treadmill_path: a treadmill needs mesh\.periodic: true
geometry: {kind: honeycomb_zigzag, ligament_length: 4.2, volume_fraction: 0.09,
           cells_x: 8, cells_y: 2, precrack_cells: 2}
mesh: {band_half_height: 2.0}
material: {}
loading: {hold_stretches: [2.85], treadmill_path: 50.0}
solver: {}
output: {}
