# softfoam's container image, on one of two bases chosen by the build argument BASE:
#
#   BASE=fenicsx (the default, for clusters): the official FEniCSx 0.11 image
#     ghcr.io/fenics/dolfinx/dolfinx:v0.11.0 (dolfinx, PETSc and MPICH built for it, Python
#     in the venv /dolfinx-env). softfoam is installed without its `fenicsx` extra: the PyPI
#     wheel would shadow the image's own dolfinx.
#   BASE=pypi: a plain Debian or Ubuntu base with Python >= 3.12 (DEBIAN_IMAGE, default
#     debian:trixie-slim, Python 3.13) plus the PyPI FEniCSx wheel, `pip install ".[fenicsx]"`
#     (dolfinx-solver-real: PETSc with MUMPS, the mpich wheel's MPICH), in the venv /opt/venv.
#     This is the one `make image` builds and `make image-test` tests (docker/image.sh).
#
#   docker build -t softfoam .                                     # BASE=fenicsx
#   docker build --build-arg BASE=pypi -t softfoam:pypi .
#   make image          # BASE=pypi with podman, from a Debian base made locally by mmdebstrap
#   docker run --rm -v "$PWD/results:/opt/softfoam/results" softfoam run cases/bulk_strip.yaml
#   docker run --rm softfoam mpiexec -n 4 softfoam run cases/bulk_strip.yaml --out results/bs
#
# Both give the same image layout: the package and its cases in /opt/softfoam (the working
# directory), results in the volume /opt/softfoam/results, the mesh cache in
# /opt/softfoam/meshes, the user softfoam (uid 10001), and the entry point
# softfoam-entrypoint (docker/entrypoint.sh), which runs softfoam subcommands, resumes a
# stopped run given `--out DIR` again, and passes the time-limit signal on. The stage
# `test` (the image plus pytest; `--target test`) is what docker/image_test.sh runs the
# tests in. docs/cluster.md: Apptainer, SLURM, the MPI of each base.
ARG BASE=fenicsx
ARG FENICSX_IMAGE=ghcr.io/fenics/dolfinx/dolfinx:v0.11.0
ARG DEBIAN_IMAGE=docker.io/library/debian:trixie-slim

# --- base fenicsx: dolfinx from the image --------------------------------------------------
FROM ${FENICSX_IMAGE} AS base-fenicsx
# The PyPI gmsh wheel links X/GL libraries even when run headless.
RUN apt-get update \
    && apt-get install -y --no-install-recommends libglu1-mesa libxcursor1 libxft2 libxinerama1 \
    && rm -rf /var/lib/apt/lists/*
# What the common steps below install: the package alone (dolfinx is the image's).
ENV SOFTFOAM_PIP_TARGET="."

# --- base pypi: Debian/Ubuntu's Python plus the PyPI FEniCSx wheel -------------------------
FROM ${DEBIAN_IMAGE} AS base-pypi
# gcc, libc6-dev and python3-dev: the form compiler (FFCx) compiles every new kernel at
# run time. libgl1 ... libx11-6, libgomp1: what the gmsh wheel loads, even headless. It
# never draws, so Mesa's GLX driver (libglx-mesa0, which pulls in LLVM: about 200 MB) is
# replaced by an empty package that provides it; libGL.so.1 loads without it.
RUN mkdir -p /tmp/headless-gl/DEBIAN \
    && printf '%s\n' 'Package: softfoam-headless-gl' 'Version: 1.0' 'Architecture: all' \
        'Maintainer: softfoam' 'Provides: libglx-mesa0' \
        'Description: stands in for Mesa GLX: softfoam loads libGL (gmsh) but never draws' \
        > /tmp/headless-gl/DEBIAN/control \
    && dpkg-deb --build /tmp/headless-gl /tmp/headless-gl.deb >/dev/null \
    && dpkg -i /tmp/headless-gl.deb && rm -rf /tmp/headless-gl /tmp/headless-gl.deb \
    && apt-get update \
    && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
        ca-certificates python3 python3-venv python3-dev gcc libc6-dev \
        libgl1 libglu1-mesa libgomp1 libxcursor1 libxft2 libxinerama1 libxrender1 \
        libxext6 libxfixes3 libx11-6 \
    && rm -rf /var/lib/apt/lists/* /var/cache/apt/* /var/log/apt /var/log/dpkg.log \
    && python3 -c "import sys; sys.exit(0 if sys.version_info >= (3, 12) else \
        'Dockerfile: the base image has Python %d.%d; the FEniCSx wheel needs >= 3.12 (choose DEBIAN_IMAGE=debian:trixie-slim or ubuntu:24.04)' % sys.version_info[:2])" \
    && python3 -m venv /opt/venv
ENV PATH="/opt/venv/bin:$PATH" VIRTUAL_ENV=/opt/venv SOFTFOAM_PIP_TARGET=".[fenicsx]"

# --- the common steps ----------------------------------------------------------------------
FROM base-${BASE} AS runtime
ENV PIP_NO_CACHE_DIR=1 PIP_DISABLE_PIP_VERSION_CHECK=1 PYTHONUNBUFFERED=1 \
    OMP_NUM_THREADS=1
RUN useradd --create-home --uid 10001 --shell /bin/bash softfoam
WORKDIR /opt/softfoam
# The dependencies first (their layer is kept while only the code changes), then the code.
# (An empty README.md stands in for the real one, which pyproject.toml names as the readme.)
COPY pyproject.toml ./
COPY softfoam_app/__init__.py softfoam_app/
RUN touch README.md && python3 -m pip install "${SOFTFOAM_PIP_TARGET}" \
    && python3 -m pip uninstall -y softfoam \
    && rm -rf build softfoam.egg-info /root/.cache
# (The build arguments come after the dependencies' layer, so that a new commit keeps it.)
# VERSION must be the package's (softfoam_app.__version__; checked below), REVISION the
# commit and SOURCE the repository; docker/image.sh passes all three.
ARG BASE
ARG VERSION=0.1.0
ARG REVISION=unknown
ARG SOURCE=unknown
LABEL org.opencontainers.image.title="softfoam" \
      org.opencontainers.image.description="Finite-strain phase-field fracture of soft foams and gels (FEniCSx 0.11), base ${BASE}" \
      org.opencontainers.image.version="${VERSION}" \
      org.opencontainers.image.revision="${REVISION}" \
      org.opencontainers.image.source="${SOURCE}" \
      org.opencontainers.image.licenses="MIT"
COPY . .
RUN python3 -m pip install --no-deps . \
    && rm -rf build softfoam.egg-info /root/.cache \
    && python3 -c "import softfoam_app, dolfinx, gmsh" \
    && installed=$(softfoam --version) \
    && { [ "$installed" = "softfoam ${VERSION}" ] || { echo "Dockerfile: build argument VERSION=${VERSION} but the package says '$installed': pass --build-arg VERSION=<softfoam_app.__version__> (docker/image.sh does)" >&2; exit 1; }; } \
    && install -m 755 docker/entrypoint.sh /usr/local/bin/softfoam-entrypoint \
    && mkdir -p results meshes \
    && chown softfoam:softfoam results meshes
USER softfoam
VOLUME /opt/softfoam/results
ENTRYPOINT ["softfoam-entrypoint"]
CMD ["softfoam", "--help"]

# --- test: the image plus pytest, for docker/image_test.sh (`--target test`) --------------
FROM runtime AS test
USER root
RUN python3 -m pip install "pytest>=8" && rm -rf /root/.cache
USER softfoam

# --- the default target: the image itself ---------------------------------------------------
FROM runtime
