# Fig. 2.9, full version for a cluster (mpirun -n 64 softfoam sweep ...): serpentine foam
# on 12 x 64-cell strips (H = 2406 r), so that G = W_eff H reaches 20-40 r Wc below the
# folds' damage threshold. Hold levels as G. Not run here. Page: docs/examples/serpentine.md.
base: ../cases/serpentine.yaml
set:
  output.fields: false
  geometry.cells_x: 12
  geometry.cells_y: 64
  geometry.precrack_cells: 2
  loading.hold_stretches: null
  loading.hold_G: [12.0, 18.0, 24.0, 30.0]
  mesh.max_cells: 20000000
vary:
  geometry.volume_fraction: [0.3, 0.45, 0.6, 0.75]
