#!/bin/sh
# Entry point of the softfoam image. Both of these work:
#   docker run IMAGE softfoam run cases/honeycomb_zigzag.yaml
#   docker run IMAGE run cases/honeycomb_zigzag.yaml          (softfoam is implied)
# and any other program runs as given (mpirun -n 4 softfoam run ..., bash, python3).
set -e
if [ "$#" -eq 0 ]; then
    exec softfoam --help
fi
case "$1" in
    -*|run|validate|defaults|report|plot|converge|sweep|effective|curve)
        exec softfoam "$@" ;;
    *)
        exec "$@" ;;
esac
