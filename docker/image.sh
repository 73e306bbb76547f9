#!/usr/bin/env bash
# `make image`: build the softfoam image on the plain base (BASE=pypi: Debian trixie, Python
# 3.13, the PyPI FEniCSx wheel) and its `test` stage (the image plus pytest).
#
#   docker/image.sh            -> localhost/softfoam:VERSION-pypi, localhost/softfoam-test:VERSION-pypi
#
# The Debian base, first found of:
#   1. SOFTFOAM_DEBIAN_IMAGE, if set (e.g. docker.io/library/debian:trixie-slim, ubuntu:24.04);
#   2. localhost/softfoam-base:trixie in the engine's store (made by step 4 earlier);
#   3. docker.io/library/debian:trixie-slim, in the store or pulled (120 s at most);
#   4. made here when no registry is reachable: `mmdebstrap --variant=minbase trixie` (with
#      ca-certificates, without docs/man pages/locales) into the tarball
#      $SOFTFOAM_IMAGE_CACHE/debian-trixie-minbase.tar (default ~/.cache/softfoam-image), kept
#      for the next time, then `podman import`. Delete the tarball and `podman rmi
#      localhost/softfoam-base:trixie` to take newer Debian packages.
# With podman, the host's CA bundle (SOFTFOAM_CA_BUNDLE, default Debian's
# /etc/ssl/certs/ca-certificates.crt, where it exists) is mounted read-only over the image's
# during the build, so that pip reaches the package index where the site's network re-signs
# TLS; the image keeps Debian's own bundle. Prints the image's size at the end.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
source docker/engine.sh

LOCAL_BASE=localhost/softfoam-base:trixie
REGISTRY_BASE=docker.io/library/debian:trixie-slim
CACHE=${SOFTFOAM_IMAGE_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/softfoam-image}
TARBALL=$CACHE/debian-trixie-minbase.tar
MIRROR=${SOFTFOAM_DEBIAN_MIRROR:-http://deb.debian.org/debian}
SECURITY=${SOFTFOAM_DEBIAN_SECURITY:-http://deb.debian.org/debian-security}

has_image() { engine image exists "$1" 2>/dev/null || engine image inspect "$1" >/dev/null 2>&1; }

make_local_base() {
    if [[ ! -s $TARBALL ]]; then
        command -v mmdebstrap >/dev/null 2>&1 \
            || die "no registry reachable and no mmdebstrap to make a Debian base: apt-get install -y mmdebstrap (or set SOFTFOAM_DEBIAN_IMAGE)"
        mkdir -p "$CACHE"
        say "making a Debian trixie base with mmdebstrap into $TARBALL (about a minute)"
        local start=$SECONDS
        mmdebstrap --variant=minbase --format=tar --include=ca-certificates \
            --aptopt='APT::Install-Recommends "false"' \
            --dpkgopt='path-exclude=/usr/share/doc/*' \
            --dpkgopt='path-include=/usr/share/doc/*/copyright' \
            --dpkgopt='path-exclude=/usr/share/man/*' \
            --dpkgopt='path-exclude=/usr/share/info/*' \
            --dpkgopt='path-exclude=/usr/share/locale/*' \
            trixie "$TARBALL.part" \
            "deb $MIRROR trixie main" "deb $MIRROR trixie-updates main" \
            "deb $SECURITY trixie-security main" >&2 \
            || die "mmdebstrap failed (see above; a Debian mirror must be reachable: SOFTFOAM_DEBIAN_MIRROR)"
        mv "$TARBALL.part" "$TARBALL"
        say "base tarball made in $((SECONDS - start)) s ($(du -h "$TARBALL" | cut -f1))"
    else
        say "using the cached base tarball $TARBALL"
    fi
    engine import --change 'CMD ["/bin/bash"]' "$TARBALL" "$LOCAL_BASE" >/dev/null \
        || die "$ENGINE import $TARBALL failed"
}

if [[ -n ${SOFTFOAM_DEBIAN_IMAGE:-} ]]; then
    BASE_IMAGE=$SOFTFOAM_DEBIAN_IMAGE
elif has_image "$LOCAL_BASE"; then
    BASE_IMAGE=$LOCAL_BASE
elif [[ -s $TARBALL ]]; then
    make_local_base; BASE_IMAGE=$LOCAL_BASE
elif has_image "$REGISTRY_BASE" || timeout 120 "${ENGINE_CMD[@]}" pull -q "$REGISTRY_BASE" >/dev/null 2>&1; then
    BASE_IMAGE=$REGISTRY_BASE
else
    say "$REGISTRY_BASE cannot be pulled (no registry reachable): making the base locally"
    make_local_base; BASE_IMAGE=$LOCAL_BASE
fi
say "base image: $BASE_IMAGE; engine: ${ENGINE_CMD[*]}"

REVISION=$(git rev-parse HEAD 2>/dev/null || echo unknown)
if ! git diff --quiet HEAD 2>/dev/null; then REVISION="$REVISION-modified"; fi
SOURCE=${SOFTFOAM_SOURCE:-$(git remote get-url origin 2>/dev/null || echo unknown)}

CA=${SOFTFOAM_CA_BUNDLE:-/etc/ssl/certs/ca-certificates.crt}
ca_mount=()
if [[ ${ENGINE##*/} == podman && -f $CA ]]; then
    ca_mount=(-v "$CA:/etc/ssl/certs/ca-certificates.crt:ro")
fi

build() {  # build TARGET TAG
    engine build "${BUILD_FLAGS[@]}" ${ca_mount[@]+"${ca_mount[@]}"} \
        --build-arg BASE=pypi --build-arg DEBIAN_IMAGE="$BASE_IMAGE" \
        --build-arg VERSION="$VERSION" --build-arg REVISION="$REVISION" \
        --build-arg SOURCE="$SOURCE" --target "$1" -t "$2" -f Dockerfile . \
        || die "$ENGINE build --target $1 failed (see above)"
}
old_ids=$(engine image inspect --format '{{.Id}}' "$IMAGE" "$TEST_IMAGE" 2>/dev/null || true)
start=$SECONDS
build runtime "$IMAGE"
build test "$TEST_IMAGE"
for id in $old_ids; do  # the images these tags named before, if now untagged
    if [[ -z $(engine image inspect --format '{{.RepoTags}}' "$id" 2>/dev/null | tr -d '[]') ]]; then
        engine rmi "$id" >/dev/null 2>&1 || true
    fi
done
size=$(engine image inspect --format '{{.Size}}' "$IMAGE")
say "built $IMAGE and $TEST_IMAGE in $((SECONDS - start)) s; $IMAGE is $((size / 1000000)) MB ($ENGINE image inspect)"
