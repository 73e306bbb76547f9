# Fig. 2.5b: zigzag honeycomb, l = 4.2 r, solid volume fraction varied (full version).
# Hold levels as G: 1.05, 1.15 and 1.3 times 0.522 r Wc x (volume fraction / 0.09).
base: ../cases/honeycomb_zigzag.yaml
set: {geometry.cells_x: 30, geometry.cells_y: 8, geometry.precrack_cells: 4, loading.hold_stretches: null}
points:
- geometry.volume_fraction: 0.025
  loading.hold_G: [0.152, 0.167, 0.189]
- geometry.volume_fraction: 0.05
  loading.hold_G: [0.305, 0.334, 0.377]
- geometry.volume_fraction: 0.075
  loading.hold_G: [0.457, 0.5, 0.566]
- geometry.volume_fraction: 0.09
  loading.hold_G: [0.548, 0.6, 0.679]
- geometry.volume_fraction: 0.12
  loading.hold_G: [0.731, 0.8, 0.905]
- geometry.volume_fraction: 0.17
  loading.hold_G: [1.035, 1.134, 1.282]
x: geometry.volume_fraction
