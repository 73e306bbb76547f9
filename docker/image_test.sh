#!/usr/bin/env bash
# `make image-test`: build the plain-base image (docker/image.sh), then in it
#   1. `softfoam --version` (printed) and the entry point's default command;
#   2. a quick test subset, from the image's own copy of tests/ in its `test` stage:
#      SOFTFOAM_IMAGE_TESTS (default tests/unit/test_config.py tests/cli/test_end_to_end.py);
#   3. a 2-rank run of tests/cases/tiny_strip.yaml (three hold levels) through the entry
#      point, `mpiexec -n 2 softfoam run ...`, with the image's MPICH, results written into
#      a mounted host folder (the results volume);
# and the same 2-rank run outside the container with .venv (./setup.sh), then compares
# Gamma_0 of the two summary.json files: they must agree to a relative
# SOFTFOAM_IMAGE_RTOL (default 1e-6) and come from meshes of equal size. Prints both.
# Every failure ends the script with a one-line error (exit status 1).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
source docker/engine.sh

CASE=tests/cases/tiny_strip.yaml
RTOL=${SOFTFOAM_IMAGE_RTOL:-1e-6}
read -r -a TESTS <<<"${SOFTFOAM_IMAGE_TESTS:-tests/unit/test_config.py tests/cli/test_end_to_end.py}"
HOST_PY=.venv/bin/python
[[ -x $HOST_PY && -x .venv/bin/mpiexec ]] \
    || die "no .venv with mpiexec for the run outside the container: run ./setup.sh first"

t0=$SECONDS
step() { say "--- $* ($((SECONDS - t0)) s so far)"; }

step "building the image"
docker/image.sh

step "the image's softfoam --version"
version=$(engine run --rm "${RUN_FLAGS[@]}" "$IMAGE" --version) \
    || die "'$ENGINE run $IMAGE --version' failed"
say "image $IMAGE: $version"
[[ $version == "softfoam $VERSION" ]] || die "the image says '$version', the source tree softfoam $VERSION"
engine run --rm "${RUN_FLAGS[@]}" "$IMAGE" >/dev/null \
    || die "the image's default command (softfoam --help) failed"

step "tests in the image: ${TESTS[*]}"
engine run --rm "${RUN_FLAGS[@]}" -e PYTHONDONTWRITEBYTECODE=1 "$TEST_IMAGE" \
    python3 -m pytest -q -p no:cacheprovider "${TESTS[@]}" \
    || die "the tests in the image failed (see above): ${TESTS[*]}"

work=$(mktemp -d "${TMPDIR:-/tmp}/softfoam-image-test.XXXXXX")
cleanup() { rm -rf "$work" 2>/dev/null || engine unshare rm -rf "$work" 2>/dev/null || true; }
trap cleanup EXIT
mkdir -m 0777 "$work/container"   # the image's user (uid 10001) writes here

step "2-rank run in the container: mpiexec -n 2 softfoam run $CASE"
start=$SECONDS
engine run --rm "${RUN_FLAGS[@]}" -v "$work/container:/opt/softfoam/results" "$IMAGE" \
    mpiexec -n 2 softfoam run "$CASE" --out results/tiny --set mesh.cache_dir=results/meshes --quiet \
    || die "the 2-rank run in the container failed (see above)"
container_s=$((SECONDS - start))

step "the same 2-rank run outside the container (.venv)"
start=$SECONDS
.venv/bin/mpiexec -n 2 .venv/bin/softfoam run "$CASE" --out "$work/host/tiny" \
    --set "mesh.cache_dir=$work/host/meshes" --quiet \
    || die "the 2-rank run outside the container failed (see above)"
host_s=$((SECONDS - start))

"$HOST_PY" - "$work/container/tiny/summary.json" "$work/host/tiny/summary.json" "$RTOL" \
    "$container_s" "$host_s" <<'EOF' || die "Gamma_0 inside and outside the container differ (see above)"
import json, sys
inside, outside = (json.load(open(p)) for p in sys.argv[1:3])
rtol, t_in, t_out = float(sys.argv[3]), sys.argv[4], sys.argv[5]
for name, s, t in (("container", inside, t_in), ("host     ", outside, t_out)):
    v = s["versions"]
    print(f"image_test.sh: {name}: Gamma_0 = {s['gamma_0']!r}  status {s['status']}, "
          f"{s['ranks']} ranks, {s['mesh']['cells']} cells, {t} s; python {v['python']}, "
          f"dolfinx {v['dolfinx']}, petsc {v['petsc']}", file=sys.stderr)
ok = True
for s in (inside, outside):
    if s["status"] != "done" or s["ranks"] != 2 or s["gamma_0"] is None:
        print(f"image_test.sh: a run did not finish with Gamma_0 on 2 ranks", file=sys.stderr)
        ok = False
if ok and inside["mesh"]["cells"] != outside["mesh"]["cells"]:
    print(f"image_test.sh: the meshes differ ({inside['mesh']['cells']} against "
          f"{outside['mesh']['cells']} cells): gmsh versions differ?", file=sys.stderr)
    ok = False
if ok:
    rel = abs(inside["gamma_0"] - outside["gamma_0"]) / abs(outside["gamma_0"])
    print(f"image_test.sh: relative difference {rel:.3g} (tolerance {rtol:g})", file=sys.stderr)
    ok = rel <= rtol
sys.exit(0 if ok else 1)
EOF
say "passed in $((SECONDS - t0)) s: $version; the image is $(( $(engine image inspect --format '{{.Size}}' "$IMAGE") / 1000000 )) MB"
