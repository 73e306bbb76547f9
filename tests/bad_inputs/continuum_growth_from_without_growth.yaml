# expect: mesh\.continuum_growth_from \(25\.2\) is where a graded continuum starts to grow; mesh\.continuum_growth is 0
geometry: {kind: honeycomb_zigzag, cells_x: 8, cells_y: 6, resolved_rows: 2}
mesh: {continuum_growth_from: 25.2}
material: {}
loading: {hold_stretches: [2.8], max_time: 60.0, arrest_time: 30.0}
solver: {}
output: {field_interval: 5.0}
