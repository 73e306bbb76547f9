# expect: mesh\.band_pattern: structured grids a bulk strip's straight band; geometry\.kind 'honeycomb_zigzag' has none
geometry: {kind: honeycomb_zigzag, ligament_length: 4.2, volume_fraction: 0.25,
           cells_x: 5, cells_y: 1, precrack_cells: 1}
mesh: {band_half_height: 1.5, elements_across: 2.0, elements_across_far: 1.0, band_pattern: structured}
material: {}
loading: {hold_stretches: [3.2, 3.6], max_time: 60.0, arrest_time: 30.0, steady_window: [0.2, 1.0]}
solver: {}
output: {field_interval: 5.0}
