# Fig. 2.9: serpentine foam, volume fraction 0.30-0.75 (the serpentine width varied), on
# 7 x 8-cell strips (H = 301 r), no field output; hold stretches per point (at 30 % a
# crack runs fast once it starts; higher fractions arrest). Cost here: 888 s of runs in all.
# Page: docs/examples/serpentine.md. Full version: sweeps/fig2_9_full.yaml.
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
