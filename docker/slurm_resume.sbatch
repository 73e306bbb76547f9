#!/bin/bash
# A softfoam run on a SLURM cluster from the Apptainer image, resumed across time limits.
# docs/cluster.md: building softfoam.sif from either base, the MPI of each, the bind mounts.
#   CASE=cases/honeycomb_zigzag.yaml OUT=results/honeycomb sbatch docker/slurm_resume.sbatch
#   LAUNCH=mpirun CASE=... OUT=... sbatch docker/slurm_resume.sbatch   (host MPICH-ABI mpirun)
#
# The container is started once per MPI rank by the host's launcher (the hybrid model):
# LAUNCH=srun (default: `srun --mpi=pmi2`, SRUN_MPI to change it) or LAUNCH=mpirun (the
# host's MPICH, Intel MPI, Cray MPICH or MVAPICH mpirun: the image's MPI is MPICH, so the
# launcher must speak MPICH's PMI). Five minutes before the time limit SLURM sends SIGTERM
# to this script (--signal=B:TERM@300), which passes it to the launcher; the launcher passes
# it to every rank; softfoam writes a checkpoint and summary.json at the end of the step it
# is in and exits with status 143. The script then requeues the job, and the next start
# resumes from the checkpoint (--resume OUT) instead of starting over. A run that ends by
# itself (done, or a failure that is not a time limit) is not requeued.
# Results go to OUT and the mesh cache to MESHES (default meshes/), both relative to the
# submit directory, which Apptainer mounts; the form compiler's cache goes to
# $XDG_CACHE_HOME/fenics (default ~/.cache/fenics).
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
MESHES=${MESHES:-meshes}
LAUNCH=${LAUNCH:-srun}
NTASKS=${SLURM_NTASKS:?not inside a SLURM job (SLURM_NTASKS is unset): submit with sbatch}

case "$LAUNCH" in
    srun) launcher=(srun --mpi="${SRUN_MPI:-pmi2}" -n "$NTASKS") ;;
    mpirun|mpiexec) launcher=("$LAUNCH" -n "$NTASKS") ;;
    *) echo "slurm_resume.sbatch: LAUNCH=$LAUNCH: give srun or mpirun" >&2; exit 2 ;;
esac
if [ -f "$OUT/case.resolved.yaml" ]; then
    WHERE=(--resume "$OUT")           # a restart of this job: go on where it stopped
else
    WHERE=(--out "$OUT")
fi
"${launcher[@]}" apptainer exec "$IMAGE" \
    softfoam run "$CASE" "${WHERE[@]}" --set "mesh.cache_dir=$MESHES" --log-file "$OUT.log" &
pid=$!
stopping=0
trap 'stopping=1; kill -TERM "$pid"' TERM
wait "$pid"; status=$?
if [ "$stopping" -eq 1 ]; then wait "$pid"; status=$?; fi   # woken by the trap: wait again
if [ "$status" -eq 143 ]; then
    echo "softfoam stopped for the time limit; requeueing job ${SLURM_JOB_ID:-?} to resume"
    scontrol requeue "${SLURM_JOB_ID:?}"
fi
exit "$status"
