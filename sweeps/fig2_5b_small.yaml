# Fig. 2.5b: zigzag honeycomb, l = 4.2 r, solid volume fraction varied (small version).
# Hold levels as G: 1.05, 1.15 and 1.3 times 0.522 r Wc x (volume fraction / 0.09).
base: ../cases/honeycomb_zigzag.yaml
set: {geometry.cells_x: 6, geometry.cells_y: 2, output.fields: false, loading.hold_stretches: null}
points:
- geometry.volume_fraction: 0.06
  loading.hold_G: [0.365, 0.4, 0.452]
- geometry.volume_fraction: 0.09
  loading.hold_G: [0.548, 0.6, 0.679]
- geometry.volume_fraction: 0.13
  loading.hold_G: [0.792, 0.867, 0.98]
- geometry.volume_fraction: 0.17
  loading.hold_G: [1.035, 1.134, 1.282]
x: geometry.volume_fraction
