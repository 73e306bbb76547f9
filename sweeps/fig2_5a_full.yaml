# Fig. 2.5a, full version for a cluster: honeycombs at 9 % solid, l/r varied, zigzag and
# armchair, on strips whose length and height match within 2 %. Hold levels as G: 1.1,
# 1.2 and 1.35 times 0.522 r Wc x (l / 4.2) (x 2/sqrt(3) for armchair). Not run here.
# Page: docs/verification/chapter2.md.
base: ../cases/honeycomb_zigzag.yaml
set: {geometry.precrack_cells: 4, loading.hold_stretches: null}
points:
- geometry.kind: honeycomb_zigzag
  geometry.ligament_length: 2.4
  loading.hold_G: [0.328, 0.358, 0.402]
  geometry.cells_y: 8
  geometry.cells_x: 30
- geometry.kind: honeycomb_zigzag
  geometry.ligament_length: 3.0
  loading.hold_G: [0.411, 0.448, 0.504]
  geometry.cells_y: 8
  geometry.cells_x: 30
- geometry.kind: honeycomb_zigzag
  geometry.ligament_length: 4.2
  loading.hold_G: [0.574, 0.626, 0.705]
  geometry.cells_y: 8
  geometry.cells_x: 30
- geometry.kind: honeycomb_zigzag
  geometry.ligament_length: 5.4
  loading.hold_G: [0.739, 0.806, 0.906]
  geometry.cells_y: 8
  geometry.cells_x: 30
- geometry.kind: honeycomb_zigzag
  geometry.ligament_length: 6.6
  loading.hold_G: [0.902, 0.984, 1.107]
  geometry.cells_y: 8
  geometry.cells_x: 30
- geometry.kind: honeycomb_zigzag
  geometry.ligament_length: 8.4
  loading.hold_G: [1.148, 1.253, 1.409]
  geometry.cells_y: 8
  geometry.cells_x: 30
- geometry.kind: honeycomb_armchair
  geometry.ligament_length: 2.4
  loading.hold_G: [0.379, 0.414, 0.465]
  geometry.half_model: false
  geometry.cells_y: 14
  geometry.cells_x: 35
  mesh.band_half_height: 4.0
- geometry.kind: honeycomb_armchair
  geometry.ligament_length: 3.0
  loading.hold_G: [0.474, 0.517, 0.581]
  geometry.half_model: false
  geometry.cells_y: 14
  geometry.cells_x: 35
  mesh.band_half_height: 4.0
- geometry.kind: honeycomb_armchair
  geometry.ligament_length: 4.2
  loading.hold_G: [0.663, 0.723, 0.814]
  geometry.half_model: false
  geometry.cells_y: 14
  geometry.cells_x: 35
  mesh.band_half_height: 4.0
- geometry.kind: honeycomb_armchair
  geometry.ligament_length: 5.4
  loading.hold_G: [0.853, 0.93, 1.047]
  geometry.half_model: false
  geometry.cells_y: 14
  geometry.cells_x: 35
  mesh.band_half_height: 4.0
- geometry.kind: honeycomb_armchair
  geometry.ligament_length: 6.6
  loading.hold_G: [1.042, 1.137, 1.279]
  geometry.half_model: false
  geometry.cells_y: 14
  geometry.cells_x: 35
  mesh.band_half_height: 4.0
- geometry.kind: honeycomb_armchair
  geometry.ligament_length: 8.4
  loading.hold_G: [1.326, 1.447, 1.628]
  geometry.half_model: false
  geometry.cells_y: 14
  geometry.cells_x: 35
  mesh.band_half_height: 4.0
x: geometry.ligament_length
group: geometry.kind
