# expect: mesh\.band_pattern: structured needs geometry\.precrack_length \(50\.3\) to be a whole multiple of mesh\.size_band \(0\.5\); use 50\.5, or band_pattern: unstructured
geometry: {kind: bulk_strip, height: 40.0, length: 150.0, precrack_length: 50.3}
mesh: {size_band: 0.5, band_half_height: 3.0, size_far: 4.0, band_pattern: structured}
material: {}
loading: {hold_stretches: [1.5], max_time: 60.0}
solver: {}
output: {field_interval: 5.0}
