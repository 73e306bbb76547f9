#!/bin/bash
# The run of this folder (2026-12-24, commit 5479940), the two levels side by side, serial:
# the 32-row levels G = 0.9104 and 1.0104 of docs/strip_size.md "The runs" on a continuum
# barely graded (0.01 per unit distance from the band's edge: elements 6.3 r wide there and
# about 10 r at the top, 53 012 dofs against the uniform 54 712), to measure how far the
# uniform continuum's own crack speeds move under a small change of its mesh.
C="--set mesh.elements_across=0.5 --set mesh.elements_across_far=0.5 --set output.fields=false"
R="--set geometry.resolved_rows=4 --set geometry.resolved_behind=4 --set geometry.continuum.max_stretch=2.45"
for G in 0.9104 1.0104; do
  L="--set geometry.cells_x=72 --set geometry.cells_y=32 --set geometry.precrack_cells=32 \
     --set loading.hold_stretches=null --set loading.stop_before_end=75 \
     --set loading.steady_window=[0.3,0.7] --set loading.hold_G=[$G]"
  .venv/bin/softfoam run cases/honeycomb_zigzag.yaml $C $R $L --set solver.active_set=reduced_kept \
     --set mesh.continuum_growth=0.01 \
     --out results/graded/zz72x32_G${G}_growth0.01 > results/graded/G${G}_growth0.01.log 2>&1 &
done; wait
# the same two levels on the uniform continuum, its mesh unchanged, fitted to the mirror
# cell's curve sampled every 0.02 in stretch instead of 0.025 (a law that differs at the
# fit's own error), to see whether the speeds move as much without a change of mesh
for G in 0.9104 1.0104; do
  L="--set geometry.cells_x=72 --set geometry.cells_y=32 --set geometry.precrack_cells=32 \
     --set loading.hold_stretches=null --set loading.stop_before_end=75 \
     --set loading.steady_window=[0.3,0.7] --set loading.hold_G=[$G]"
  .venv/bin/softfoam run cases/honeycomb_zigzag.yaml $C $R $L --set solver.active_set=reduced_kept \
     --set geometry.continuum.stretch_step=0.02 \
     --out results/graded/zz72x32_G${G}_fitstep0.02 > results/graded/G${G}_fitstep0.02.log 2>&1 &
done; wait
# the 8-row reduced strip of docs/theory/reduced_strip.md ("What the continuum's lateral
# stiffness ...", 24 x 8 cells, 4 resolved rows, G = 0.85 and 0.95), uniform and at g = 0.01
Z=".venv/bin/softfoam run cases/honeycomb_zigzag.yaml $C --set geometry.cells_x=24 \
   --set geometry.cells_y=8 --set geometry.precrack_cells=4 --set loading.hold_stretches=null \
   --set loading.hold_G=[0.85,0.95] --set geometry.resolved_rows=4 --set geometry.continuum.max_stretch=2.45"
$Z --out results/graded/zz24x8_k4_uniform > results/graded/zz24x8_uniform.log 2>&1
$Z --set mesh.continuum_growth=0.01 --out results/graded/zz24x8_k4_growth0.01 > results/graded/zz24x8_growth0.01.log 2>&1
# (the refitted runs' rupture times against the uniform strip's: its tip_advances in
# docs/results/strip_size/2026-12-24_4bc6986/tip_advances.csv, run zz72x32_G0.9104_uniform_n2)
