# expect: loading\.treadmill_path: the strip ahead of the pre-crack \(14\.55 r, geometry\.length - precrack_length\) must hold at least 6 cells of 7\.275 r
geometry: {kind: honeycomb_zigzag, ligament_length: 4.2, volume_fraction: 0.09,
           cells_x: 4, cells_y: 2, precrack_cells: 2}
mesh: {band_half_height: 2.0, periodic: true}
material: {}
loading: {hold_stretches: [2.85], treadmill_path: 50.0}
solver: {}
output: {}
