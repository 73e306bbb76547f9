#!/bin/bash
# usage: run.sh NAME ORDERING NP TMAX
cd /work/main
C="--set mesh.elements_across=0.5 --set mesh.elements_across_far=0.5 --set output.fields=false"
R="--set geometry.resolved_rows=4 --set geometry.resolved_behind=4 --set geometry.continuum.max_stretch=2.45"
L="--set geometry.cells_x=72 --set geometry.cells_y=32 --set geometry.precrack_cells=32 --set loading.hold_stretches=null --set loading.stop_before_end=75 --set loading.steady_window=[0.3,0.7] --set loading.hold_G=[0.9104]"
rm -rf results/ord/$1
PETSC_OPTIONS="-log_view :results/ord/$1.petsclog" .venv/bin/mpiexec -n $3 .venv/bin/softfoam run cases/honeycomb_zigzag.yaml $C $R $L --set solver.petsc_options.mat_mumps_icntl_7=$2 --set loading.max_time=$4 --out results/ord/$1 ${@:5} > results/ord/$1.log 2>&1
