# softfoam on the official FEniCSx 0.11 image (dolfinx, PETSc, MPICH and Python 3 come
# with it; the tag matches the dolfinx-solver-real version of pyproject.toml's fenicsx
# extra, which is not installed here: the PyPI wheel would shadow the image's own build).
#   docker build -t softfoam .
#   docker run --rm -v "$PWD/results:/opt/softfoam/results" softfoam softfoam run cases/honeycomb_zigzag.yaml
#   docker run --rm softfoam mpirun -n 4 softfoam run cases/bulk_strip.yaml
# Python packages of the image live in the venv /dolfinx-env, first on PATH, so plain pip
# installs into it (PIP_BREAK_SYSTEM_PACKAGES=1 matters only if pip meets a PEP 668
# system Python instead). tests/cli/test_docker_commands.py runs every RUN command below
# that does not need the image's package manager outside Docker, in a venv that already
# has dolfinx, as this image does.
FROM ghcr.io/fenics/dolfinx/dolfinx:v0.11.0

# The PyPI gmsh wheel links X/GL libraries even when run headless.
RUN apt-get update \
    && apt-get install -y --no-install-recommends libglu1-mesa libxcursor1 libxft2 libxinerama1 \
    && rm -rf /var/lib/apt/lists/*

WORKDIR /opt/softfoam
COPY . .
RUN PIP_BREAK_SYSTEM_PACKAGES=1 python3 -m pip install --no-cache-dir . \
    && python3 -c "import softfoam_app, dolfinx" \
    && softfoam --version \
    && install -m 755 docker/entrypoint.sh /usr/local/bin/softfoam-entrypoint

ENTRYPOINT ["softfoam-entrypoint"]
CMD ["softfoam", "--help"]
