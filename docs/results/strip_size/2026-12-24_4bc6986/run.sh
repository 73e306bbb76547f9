#!/bin/bash
# The runs of this folder (2026-12-24, commit 4bc6986), each serial, two side by side:
# the 32-row level G = 0.9104 of docs/strip_size.md "The runs" with the continuum graded.
C="--set mesh.elements_across=0.5 --set mesh.elements_across_far=0.5 --set output.fields=false"
R="--set geometry.resolved_rows=4 --set geometry.resolved_behind=4 --set geometry.continuum.max_stretch=2.45"
L="--set geometry.cells_x=72 --set geometry.cells_y=32 --set geometry.precrack_cells=32 \
   --set loading.hold_stretches=null --set loading.stop_before_end=75 \
   --set loading.steady_window=[0.3,0.7] --set loading.hold_G=[0.9104]"
S=".venv/bin/softfoam run cases/honeycomb_zigzag.yaml $C $R $L --set solver.active_set=reduced_kept"
for g in 0.1 0.2; do
  $S --set mesh.continuum_growth=$g --set loading.max_time=13 --out results/graded/to_t13_growth$g &
done; wait
for g in 0.1 0.2; do
  $S --set mesh.continuum_growth=$g --out results/graded/zz72x32_G0.9104_growth$g &
done; wait
# the uniform continuum, alone on 2 ranks
.venv/bin/mpiexec -n 2 $S --out results/graded/zz72x32_G0.9104_uniform_n2
# tip_advances.csv: the times the tip moved on (each wall rupture), from each run's
# level_00/history.csv
