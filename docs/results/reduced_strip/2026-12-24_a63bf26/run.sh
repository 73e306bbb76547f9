#!/bin/bash
# The runs of this folder (2026-12-24, commit a63bf26), serial, each beside another run:
# the armchair's reduced strips (6 resolved rows) with the continuum fitted on a block of
# 3 x 3 mirror cells, at the resolved strips' stretches (docs/theory/reduced_strip.md,
# "The armchair's far field"; the resolved runs are in ../2026-12-23_2209fe3 and
# ../2026-12-23_7d1ee51).
A="--set geometry.kind=honeycomb_armchair --set geometry.half_model=false \
   --set mesh.band_half_height=4.0 --set mesh.elements_across=0.5 \
   --set mesh.elements_across_far=0.5 --set loading.hold_stretches=null \
   --set output.fields=false"
S=".venv/bin/softfoam run cases/honeycomb_zigzag.yaml $A --set geometry.resolved_rows=6 \
   --set mesh.cell_block=3 --set geometry.continuum.max_stretch=2.5"
# 32 x 14 (pre-crack 9): the resolved strip's G = 1.1 level
$S --set geometry.cells_x=32 --set geometry.cells_y=14 --set geometry.precrack_cells=9 \
   --set 'loading.hold_stretches=[2.078993]' --out results/arm/k6_cb3_ms2.5
# 20 x 8 (pre-crack 6): the resolved strip's G = 0.95 and 1.05 levels
$S --set geometry.cells_x=20 --set geometry.cells_y=8 --set geometry.precrack_cells=6 \
   --set 'loading.hold_stretches=[2.37498,2.45441]' --out results/arm/k6_cb3_20x8_ms2.5
# (with geometry.continuum.max_stretch=2.8 the block's fit is refused: it buckles in
# shear from 2.525)
