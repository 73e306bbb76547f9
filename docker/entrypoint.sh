#!/bin/bash
# Entry point of the softfoam image (installed as /usr/local/bin/softfoam-entrypoint).
#   IMAGE softfoam run cases/bulk_strip.yaml --out results/bs
#   IMAGE run cases/bulk_strip.yaml --out results/bs          (softfoam is implied)
#   IMAGE mpiexec -n 4 softfoam run cases/bulk_strip.yaml --out results/bs
#   IMAGE bash | python3 ... | pytest ...                      (any other program as given)
#
# Resuming: a `softfoam run ... --out DIR` whose DIR already holds a run (DIR/case.resolved.yaml)
# becomes `softfoam run ... --resume DIR`, so the same command, given again after a time
# limit stopped it (or after `docker stop`), goes on from the checkpoint instead of starting
# over; a finished run is then left as it is. SOFTFOAM_AUTO_RESUME=0 turns this off (the
# command then runs as given, as `softfoam run --out DIR` does outside the image). With or
# without mpiexec, the program
# is exec'd: it is the container's main process and gets the stop signal itself. softfoam
# takes SIGTERM at the next step boundary: it writes the checkpoint and summary.json and
# exits with 143 (give `docker stop -t` enough seconds for one step).
set -euo pipefail

say() { printf 'softfoam-entrypoint: %s\n' "$*" >&2; }

if [[ $# -eq 0 ]]; then
    exec softfoam --help
fi
case "$1" in
    -*|run|validate|defaults|report|plot|converge|sweep|effective|curve)
        set -- softfoam "$@" ;;
esac

# Find `softfoam run` (after a launcher such as mpiexec/srun, if any) and its --out DIR.
run_at=-1 out_at=-1 out_dir="" resume=0
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
    a=${args[i]}
    if ((run_at < 0)); then
        if [[ $a == run && i -gt 0 && ${args[i-1]##*/} == softfoam ]]; then
            run_at=$i
        fi
        continue
    fi
    case "$a" in
        --resume|--resume=*) resume=1 ;;
        --out) out_at=$i; out_dir=${args[i+1]:-} ;;
        --out=*) out_at=$i; out_dir=${a#--out=} ;;
    esac
done

if ((run_at >= 0 && out_at >= 0 && resume == 0)) && [[ -n $out_dir ]] \
        && [[ ${SOFTFOAM_AUTO_RESUME:-1} != 0 ]] && [[ -f $out_dir/case.resolved.yaml ]]; then
    say "$out_dir holds a run already (case.resolved.yaml): resuming it, --out -> --resume" \
        "(SOFTFOAM_AUTO_RESUME=0 starts over)"
    if [[ ${args[out_at]} == --out ]]; then
        args[out_at]=--resume
    else
        args[out_at]=--resume=$out_dir
    fi
    set -- "${args[@]}"
fi
exec "$@"
