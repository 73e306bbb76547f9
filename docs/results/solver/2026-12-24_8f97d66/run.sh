#!/bin/bash
# usage: run.sh NAME NP [extra --set ...]
cd /work/main
C="--set mesh.elements_across=0.5 --set mesh.elements_across_far=0.5 --set output.fields=false"
R="--set geometry.resolved_rows=4 --set geometry.resolved_behind=4 --set geometry.continuum.max_stretch=2.45"
L="--set geometry.cells_x=72 --set geometry.cells_y=32 --set geometry.precrack_cells=32 --set loading.hold_stretches=null --set loading.stop_before_end=75 --set loading.steady_window=[0.3,0.7] --set loading.hold_G=[0.9104]"
rm -rf results/par/$1
s=$(date +%s.%N)
PETSC_OPTIONS="-log_view :results/par/$1.log_view.txt" .venv/bin/mpiexec -n $2 .venv/bin/softfoam run cases/honeycomb_zigzag.yaml $C $R $L --set solver.active_set=reduced_kept --set loading.max_time=3 --out results/par/$1 ${@:3} > results/par/$1.log 2>&1
echo "$1 rc=$? wall=$(echo "$(date +%s.%N) - $s" | bc)" >> results/par/walls.txt
