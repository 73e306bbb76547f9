# A stand-in for ghcr.io/fenics/dolfinx/dolfinx:v0.11.0, to exercise the Dockerfile's
# BASE=fenicsx stage where that image cannot be pulled (as on the development machine).
# Like the real image: a venv /dolfinx-env first on PATH that already has dolfinx, PETSc and
# MPICH, a C compiler and Python headers, and apt. Unlike it: dolfinx here is the PyPI wheel
# (dolfinx-solver-real) on Debian trixie, and nothing of the image's tuned builds.
#   podman build -f docker/fenicsx_stand_in.Containerfile -t localhost/fenicsx-stand-in .
#   podman build --build-arg BASE=fenicsx --build-arg FENICSX_IMAGE=localhost/fenicsx-stand-in -t softfoam:fenicsx-stand-in .
ARG DEBIAN_IMAGE=localhost/softfoam-base:trixie
FROM ${DEBIAN_IMAGE}
RUN apt-get update \
    && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
        ca-certificates python3 python3-venv python3-dev gcc libc6-dev libgl1 libgomp1 \
    && rm -rf /var/lib/apt/lists/* \
    && python3 -m venv /dolfinx-env \
    && /dolfinx-env/bin/pip install --no-cache-dir "dolfinx-solver-real==0.11.0.post0"
ENV PATH="/dolfinx-env/bin:$PATH" VIRTUAL_ENV=/dolfinx-env
