# Fig. 2.5a: honeycomb at 9 % solid, ligament length l/r varied, zigzag and armchair
# (small version, for a 2-core machine: 6 cells long, 2-3 rows).
# Hold levels as G: 1.05, 1.15 and 1.3 times a first estimate of Gamma_0 from the scaling
# law, 0.522 r Wc x (l / 4.2 r) (x 2/sqrt(3) for armchair), 0.522 being the default
# zigzag run. A level below the true Gamma_0 arrests and is reported, not fitted.
# The armchair strip's cell counts are chosen so that its length and height match the
# zigzag's within 2 % (its cells are 1.5 l long and sqrt(3)/2 l high).
base: ../cases/honeycomb_zigzag.yaml
set: {output.fields: false, loading.hold_stretches: null}
points:
- geometry.kind: honeycomb_zigzag
  geometry.ligament_length: 3.0
  loading.hold_G: [0.392, 0.429, 0.485]
  geometry.cells_y: 2
  geometry.cells_x: 6
- geometry.kind: honeycomb_zigzag
  geometry.ligament_length: 4.2
  loading.hold_G: [0.548, 0.6, 0.679]
  geometry.cells_y: 2
  geometry.cells_x: 6
- geometry.kind: honeycomb_zigzag
  geometry.ligament_length: 5.4
  loading.hold_G: [0.705, 0.772, 0.872]
  geometry.cells_y: 2
  geometry.cells_x: 6
- geometry.kind: honeycomb_zigzag
  geometry.ligament_length: 6.6
  loading.hold_G: [0.861, 0.943, 1.066]
  geometry.cells_y: 2
  geometry.cells_x: 6
- geometry.kind: honeycomb_armchair
  geometry.ligament_length: 3.0
  loading.hold_G: [0.452, 0.495, 0.56]
  geometry.half_model: false
  geometry.cells_y: 4
  geometry.cells_x: 7
- geometry.kind: honeycomb_armchair
  geometry.ligament_length: 4.2
  loading.hold_G: [0.633, 0.693, 0.784]
  geometry.half_model: false
  geometry.cells_y: 4
  geometry.cells_x: 7
- geometry.kind: honeycomb_armchair
  geometry.ligament_length: 5.4
  loading.hold_G: [0.814, 0.891, 1.007]
  geometry.half_model: false
  geometry.cells_y: 4
  geometry.cells_x: 7
- geometry.kind: honeycomb_armchair
  geometry.ligament_length: 6.6
  loading.hold_G: [0.995, 1.089, 1.231]
  geometry.half_model: false
  geometry.cells_y: 4
  geometry.cells_x: 7
x: geometry.ligament_length
group: geometry.kind
