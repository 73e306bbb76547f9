# expect: mesh\.continuum_growth \(0\.2\) grades a reduced strip's continuum; this strip has none
geometry: {kind: honeycomb_zigzag, cells_x: 8, cells_y: 2}
mesh: {continuum_growth: 0.2}
material: {}
loading: {hold_stretches: [2.8], max_time: 60.0, arrest_time: 30.0}
solver: {}
output: {field_interval: 5.0}
