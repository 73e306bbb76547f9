# Fig. 2.9: serpentine foam, the serpentine width (volume fraction) varied; full version
# for a cluster (mpirun -n 64 softfoam sweep sweeps/fig2_9_full.yaml). Not run here.
# 12 cells by 64 rows (H = 2406 r): G = W_eff H reaches 20-40 r Wc, around the source's
# Gamma_0 of about 25 at 75 %, at stretches below the folds' damage threshold (W_eff of
# 0.008-0.015 Wc at stretch 3.25-3.65 on the 75 % foam). Hold levels as G; the stretch of
# each is solved from the mirror cell's W_eff; arrested levels are reported, not fitted.
# Pre-crack 2 cells; stop_before_end as in the base (the last crack-line ligament).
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
