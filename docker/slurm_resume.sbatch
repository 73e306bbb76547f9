#!/bin/bash
# A softfoam run on a SLURM cluster from the Apptainer image, resumed across time limits.
#   apptainer build softfoam.sif docker-daemon://softfoam:latest   (or docker://REGISTRY/softfoam)
#   CASE=cases/honeycomb_zigzag.yaml OUT=results/honeycomb sbatch docker/slurm_resume.sbatch
# Five minutes before the time limit SLURM sends SIGTERM to this script, which passes it
# to mpirun; mpirun passes it to every rank; softfoam writes a checkpoint and summary.json
# at the end of the step it is in and exits with status 143. The script then requeues the
# job, and the next start resumes from the checkpoint (--resume OUT) instead of starting
# over. A run that ends by itself (done, or a failure that is not a time limit) is not
# requeued. The MPI library inside the image is MPICH: use the host's MPICH-ABI mpirun
# (MPICH, Intel MPI, Cray MPICH, MVAPICH) to launch the container's processes.
#SBATCH --job-name=softfoam
#SBATCH --ntasks=64
#SBATCH --time=24:00:00
#SBATCH --signal=B:TERM@300
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=softfoam-%j.out
set -u
CASE=${CASE:?set CASE to the case file}
OUT=${OUT:?set OUT to the results folder}
IMAGE=${IMAGE:-softfoam.sif}

if [ -f "$OUT/case.resolved.yaml" ]; then
    WHERE=(--resume "$OUT")           # a restart of this job: go on where it stopped
else
    WHERE=(--out "$OUT")
fi
mpirun -n "$SLURM_NTASKS" apptainer exec "$IMAGE" \
    softfoam run "$CASE" "${WHERE[@]}" --log-file "$OUT.log" &
pid=$!
stopping=0
trap 'stopping=1; kill -TERM "$pid"' TERM
wait "$pid"; status=$?
if [ "$stopping" -eq 1 ]; then wait "$pid"; status=$?; fi   # woken by the trap: wait again
if [ "$status" -eq 143 ]; then
    echo "softfoam stopped for the time limit; requeueing job $SLURM_JOB_ID to resume"
    scontrol requeue "$SLURM_JOB_ID"
fi
exit "$status"
