#!/bin/bash
# The run of this folder (2026-12-24, commit a63bf26), serial beside another run: the
# 32-row level G = 0.9104 of docs/strip_size.md "The runs" with the continuum graded at
# 0.2 from 25.2 r (four rows) above the band's edge. It ran through a local patch of the
# size function that mesh.continuum_growth_from now sets; the key's mesh is the patch's
# byte for byte (16 719 cells, 48 944 dofs), so this command reruns it.
C="--set mesh.elements_across=0.5 --set mesh.elements_across_far=0.5 --set output.fields=false"
R="--set geometry.resolved_rows=4 --set geometry.resolved_behind=4 --set geometry.continuum.max_stretch=2.45"
L="--set geometry.cells_x=72 --set geometry.cells_y=32 --set geometry.precrack_cells=32 \
   --set loading.hold_stretches=null --set loading.stop_before_end=75 \
   --set loading.steady_window=[0.3,0.7] --set loading.hold_G=[0.9104]"
S=".venv/bin/softfoam run cases/honeycomb_zigzag.yaml $C $R $L --set solver.active_set=reduced_kept"
$S --set mesh.continuum_growth=0.2 --set mesh.continuum_growth_from=25.2 \
   --out results/graded/zz72x32_G0.9104_growth0.2_from25.2
# the upper level G = 1.0104, graded from the edge and from 25.2 r, the two side by side
# (commit 1df62f8, the key itself)
L2="${L/0.9104/1.0104}"
for D in 0 25.2; do   # and 50.4 for both levels, at 72fbeff
  .venv/bin/softfoam run cases/honeycomb_zigzag.yaml $C $R $L2 --set solver.active_set=reduced_kept \
     --set mesh.continuum_growth=0.2 --set mesh.continuum_growth_from=$D \
     --out results/graded/zz72x32_G1.0104_growth0.2_from$D &
done; wait
# the 64-row level G = 0.98 of docs/strip_size.md to t = 5, uniform and graded (0.2 from
# 25.2 r), serial, side by side (commit 72fbeff)
R64="$R --set solver.active_set=reduced_kept"
L64="--set geometry.cells_x=144 --set geometry.cells_y=64 --set geometry.precrack_cells=64 \
   --set loading.hold_stretches=null --set loading.stop_before_end=150 \
   --set loading.steady_window=[0.3,0.7] --set loading.max_time=5 --set loading.hold_G=[0.98]"
S64=".venv/bin/softfoam run cases/honeycomb_zigzag.yaml $C $R64 $L64"
$S64 --out results/graded/zz144x64_G0.98_to_t5_uniform &
$S64 --set mesh.continuum_growth=0.2 --set mesh.continuum_growth_from=25.2 \
   --out results/graded/zz144x64_G0.98_to_t5_growth0.2_from25.2 &
wait
# tip_advances.csv: the times the tip moved on by more than 1 r (each wall rupture), from
# level_00/history.csv
