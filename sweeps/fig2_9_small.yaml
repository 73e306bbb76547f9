# Fig. 2.9: serpentine foam, the serpentine width w (the node block side, which sets the
# volume fraction at a fixed wall thickness t = 1 r and cell 18.8 r) varied; 3 folds a
# ligament (cases/serpentine.yaml and the README's "Serpentine foam" describe the design).
# Small version: 7 cells by 8 rows (H = 301 r), no field output, volume fractions 0.30-0.75
# (w = 7.8-14.35 r). G = W_eff H at each hold stretch (summary.json records it).
# The stretches differ per point. A probe with 3.0 and 3.5 everywhere found, at 30 %: at
# 3.0 (G = 6.21 r Wc) the crack ran through the strip at v = 71; at 3.5 (G = 10.1)
# ligaments broke all over the strip during the ramp. So the lower fractions hold at lower
# stretches. On the 75 % foam no crack grew at G up to 6.69 (README), so its levels report
# an initiation bound, not a Gamma_0; a running crack there needs taller strips
# (sweeps/fig2_9_full.yaml, a cluster's job).
base: ../cases/serpentine.yaml
set: {output.fields: false, geometry.cells_y: 8}
points:
- geometry.volume_fraction: 0.3
  loading.hold_stretches: [2.5, 2.7, 2.85, 3.0]
- geometry.volume_fraction: 0.45
  loading.hold_stretches: [2.7, 2.85, 3.0]
- geometry.volume_fraction: 0.6
  loading.hold_stretches: [2.85, 3.0, 3.25]
- geometry.volume_fraction: 0.75
  loading.hold_stretches: [3.25, 3.5]
x: geometry.volume_fraction
