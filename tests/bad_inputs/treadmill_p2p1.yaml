# expect: loading\.treadmill_path: the shift interpolates P1 fields; solver\.elements P2P1 is not P1
geometry: {kind: honeycomb_zigzag, ligament_length: 4.2, volume_fraction: 0.09,
           cells_x: 8, cells_y: 2, precrack_cells: 2}
mesh: {band_half_height: 2.0, periodic: true}
material: {}
loading: {hold_stretches: [2.85], treadmill_path: 50.0}
solver: {elements: P2P1}
output: {}
