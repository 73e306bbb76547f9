# Sourced by docker/image.sh and docker/image_test.sh: the container engine and its flags.
#
# SOFTFOAM_ENGINE=podman|docker picks the engine (default: podman if installed, else docker).
# podman gets the settings a container needs on the development and CI machines, harmless
# elsewhere: the runc runtime (SOFTFOAM_PODMAN_RUNTIME; crun is refused there), host
# networking for the build (the default network setup is refused there too), and lowered
# open-file/process limits (the defaults are refused). docker gets none of these.

die() { printf '%s: error: %s\n' "${0##*/}" "$*" >&2; exit 1; }
say() { printf '%s: %s\n' "${0##*/}" "$*" >&2; }

ENGINE=${SOFTFOAM_ENGINE:-}
if [[ -z $ENGINE ]]; then
    if command -v podman >/dev/null 2>&1; then ENGINE=podman
    elif command -v docker >/dev/null 2>&1; then ENGINE=docker
    else die "no container engine: install podman (apt-get install -y podman runc mmdebstrap) or docker, or set SOFTFOAM_ENGINE"
    fi
fi
command -v "$ENGINE" >/dev/null 2>&1 || die "SOFTFOAM_ENGINE=$ENGINE is not installed"

ENGINE_CMD=("$ENGINE")
BUILD_FLAGS=()
RUN_FLAGS=()
if [[ ${ENGINE##*/} == podman ]]; then
    runtime=${SOFTFOAM_PODMAN_RUNTIME:-runc}
    command -v "$runtime" >/dev/null 2>&1 \
        || die "podman's runtime $runtime is not installed (apt-get install -y $runtime, or set SOFTFOAM_PODMAN_RUNTIME)"
    ENGINE_CMD+=(--runtime "$runtime")
    limits=(--ulimit nofile=1024:4096 --ulimit nproc=1000:2000)
    BUILD_FLAGS+=(--network=host "${limits[@]}")
    RUN_FLAGS+=(--network=host "${limits[@]}")
fi

engine() { "${ENGINE_CMD[@]}" "$@"; }

VERSION=$(sed -n 's/^__version__ = "\(.*\)"$/\1/p' "$ROOT/softfoam_app/__init__.py")
[[ -n $VERSION ]] || die "no __version__ = \"...\" line in softfoam_app/__init__.py"
IMAGE=${SOFTFOAM_IMAGE:-localhost/softfoam:$VERSION-pypi}
TEST_IMAGE=${SOFTFOAM_TEST_IMAGE:-localhost/softfoam-test:$VERSION-pypi}
