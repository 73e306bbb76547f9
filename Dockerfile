# softfoam on the official FEniCSx 0.11 image (dolfinx, PETSc, MPI and Python 3 come with it).
#   docker build -t softfoam .
#   docker run --rm -v "$PWD/results:/opt/softfoam/results" softfoam run cases/bulk_strip.yaml
#   docker run --rm softfoam validate cases/bulk_strip.yaml
# Since the 0.9 images (FEniCS/dolfinx PR #3232), Python packages live in the venv
# /dolfinx-env, first on PATH, so plain pip installs into it; PIP_BREAK_SYSTEM_PACKAGES=1
# only matters if pip ever meets the system (PEP 668) Python instead, and is ignored in a
# venv. No [fenicsx] extra: the PyPI dolfinx-solver-real wheel would shadow the image's build.
FROM ghcr.io/fenics/dolfinx/dolfinx:v0.11.0

# The PyPI gmsh wheel links X/GL libraries even when run headless.
RUN apt-get update \
    && apt-get install -y --no-install-recommends libglu1-mesa libxcursor1 libxft2 libxinerama1 \
    && rm -rf /var/lib/apt/lists/*

WORKDIR /opt/softfoam
COPY . .
RUN PIP_BREAK_SYSTEM_PACKAGES=1 python3 -m pip install --no-cache-dir . \
    && python3 -c "import dolfinx, softfoam_app" \
    && softfoam --version

ENTRYPOINT ["softfoam"]
CMD ["--help"]
