#!/bin/bash
# The runs of this folder, each alone on the machine, in this order (run.sh, beside this
# file, was at results/par/run.sh; the superlu_dist run was stopped at t = 0.97).
P=results/par/run.sh
$P base_n2 2
$P icntl13_n2 2 --set solver.petsc_options.mat_mumps_icntl_13=1
$P par28_n2 2 --set solver.petsc_options.mat_mumps_icntl_28=2 --set solver.petsc_options.mat_mumps_icntl_29=1
$P sludist_n2 2 --set solver.petsc_options.pc_factor_mat_solver_type=superlu_dist
$P base_n1 1
$P metis_n2 2 --set solver.petsc_options.mat_mumps_icntl_7=5
$P scotch_n2 2 --set solver.petsc_options.mat_mumps_icntl_7=3
$P pord_n2 2 --set solver.petsc_options.mat_mumps_icntl_7=4
# then, with D=docs/results/solver/2026-12-24_8f97d66
.venv/bin/python benchmarks/solver_phases.py base_n1=$D/base_n1.summary.json base_n2=$D/base_n2.summary.json icntl13_n2=$D/icntl13_n2.summary.json par28_n2=$D/par28_n2.summary.json metis_n2=$D/metis_n2.summary.json scotch_n2=$D/scotch_n2.summary.json pord_n2=$D/pord_n2.summary.json --json $D/phases.json
