# Fig. 2.5b, full version for a cluster: zigzag honeycomb, l = 4.2 r, volume fraction
# varied. Hold levels as G: 1.1, 1.2 and 1.35 times 0.522 r Wc x (fraction / 0.09).
# Not run here. Page: docs/verification/chapter2.md.
base: ../cases/honeycomb_zigzag.yaml
set: {geometry.cells_x: 30, geometry.cells_y: 8, geometry.precrack_cells: 4, loading.hold_stretches: null}
points:
- geometry.volume_fraction: 0.025
  loading.hold_G: [0.159, 0.174, 0.195]
- geometry.volume_fraction: 0.05
  loading.hold_G: [0.32, 0.349, 0.392]
- geometry.volume_fraction: 0.075
  loading.hold_G: [0.479, 0.522, 0.588]
- geometry.volume_fraction: 0.09
  loading.hold_G: [0.574, 0.626, 0.705]
- geometry.volume_fraction: 0.12
  loading.hold_G: [0.766, 0.835, 0.94]
- geometry.volume_fraction: 0.17
  loading.hold_G: [1.084, 1.183, 1.331]
x: geometry.volume_fraction
