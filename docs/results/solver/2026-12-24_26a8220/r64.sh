#!/bin/bash
cd /work/main
C="--set mesh.elements_across=0.5 --set mesh.elements_across_far=0.5 --set output.fields=false"
R="--set geometry.resolved_rows=4 --set geometry.resolved_behind=4 --set geometry.continuum.max_stretch=2.45"
L="--set geometry.cells_x=144 --set geometry.cells_y=64 --set geometry.precrack_cells=64 --set loading.hold_stretches=null --set loading.stop_before_end=150 --set loading.steady_window=[0.3,0.7] --set loading.hold_G=[0.98]"
.venv/bin/softfoam run cases/honeycomb_zigzag.yaml $C $R $L --set loading.max_time=2 ${@:2} --out results/ord/$1 > results/ord/$1.log 2>&1
