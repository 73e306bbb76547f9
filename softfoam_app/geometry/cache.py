"""Generate a case's mesh once (gmsh, rank 0), cache it as .msh, distribute it.

The cache key is a stable hash of the geometry and mesh sections, so a rerun, a sweep
point with the same geometry, or a run on another number of ranks reuses the file. An
external mesh file (kind mesh_file) is converted into the cache instead, keyed by its
bytes and the geometry section.
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass
from pathlib import Path

from mpi4py import MPI

from softfoam_app.case.geometry import LATTICE_KINDS
from softfoam_app.case.schema import Case
from softfoam_app.errors import MeshError
from softfoam_app.geometry import bulk_strip, external, lattice, serpentine
from softfoam_app.geometry.grading import grade_towards_line

GENERATORS = {
    "bulk_strip": bulk_strip,
    **{kind: lattice for kind in LATTICE_KINDS},
    "serpentine": serpentine,
    "mesh_file": external,
}


@dataclass
class Domain:
    mesh: object
    facet_tags: object
    markers: dict[str, int]
    mesh_file: Path
    generated: bool
    seconds: float
    cell_tags: object = None


def _generate_file(case: Case, path: Path, part: str) -> None:
    module = GENERATORS[case.geometry.kind]
    if hasattr(module, "generate_file"):  # converts a file itself, no gmsh model to draw
        tmp = path.with_suffix(f".tmp{os.getpid()}.msh")
        module.generate_file(case, tmp, part)
        tmp.replace(path)
        return
    import gmsh

    gmsh.initialize(interruptible=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add(case.geometry.kind)
        if part == "strip":
            module.generate(gmsh, case.geometry, case.mesh)
        else:
            module.generate_cell(gmsh, case.geometry, case.mesh)
        tmp = path.with_suffix(f".tmp{os.getpid()}.msh")
        gmsh.write(str(tmp))
        tmp.replace(path)
    finally:
        gmsh.finalize()


def _read(path: Path, comm: MPI.Comm):
    """Read a .msh on rank 0 (quietly) and distribute it."""
    import gmsh
    from dolfinx.io import gmsh as dolfinx_gmsh

    if comm.rank == 0:
        gmsh.initialize(interruptible=False)
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.open(str(path))
    try:
        # Ghosts across shared facets: interior-facet integrals (the pressure checkerboard
        # indicator) need both cells of every facet on its rank.
        from dolfinx import mesh

        partitioner = mesh.create_cell_partitioner(mesh.GhostMode.shared_facet, 2)
        return dolfinx_gmsh.model_to_mesh(
            gmsh.model if comm.rank == 0 else None, comm, 0, gdim=2, partitioner=partitioner
        )
    finally:
        if comm.rank == 0:
            gmsh.finalize()


def _mesh_key(case: Case, comm: MPI.Comm) -> str:
    """The cache key; an external mesh's includes its file's bytes (read on rank 0)."""
    module = GENERATORS[case.geometry.kind]
    if not hasattr(module, "mesh_key"):
        return case.mesh_key()
    key, error = None, None
    if comm.rank == 0:
        try:
            key = module.mesh_key(case)
        except OSError as exc:
            error = f"geometry.path: cannot read {case.geometry.path} ({exc.strerror})"
    key, error = comm.bcast((key, error), root=0)
    if error:
        raise MeshError(error)
    return key


def build_domain(case: Case, comm: MPI.Comm = MPI.COMM_WORLD, part: str = "strip") -> Domain:
    """The distributed mesh of a case, generated into the cache on first use.

    part "strip" is the fracture specimen; "cell" the mirror cell of an uncracked
    lattice (for W_eff).
    """
    start = time.perf_counter()
    cache = Path(case.mesh.cache_dir)
    suffix = "" if part == "strip" else f"-{part}"
    path = cache / f"{case.geometry.kind}-{_mesh_key(case, comm)}{suffix}.msh"
    error = None
    generated = False
    if comm.rank == 0 and not path.exists():
        try:
            cache.mkdir(parents=True, exist_ok=True)
            _generate_file(case, path, part)
            generated = True
        except MeshError as exc:  # a message that names the file and the key already
            error = str(exc)
        except Exception as exc:  # reported on every rank below
            error = f"mesh generation failed for {case.geometry.kind}: {exc}"
    error = comm.bcast(error, root=0)
    generated = comm.bcast(generated, root=0)
    if error:
        raise MeshError(error)
    data = _read(path, comm)
    if part == "strip" and case.geometry.kind == "bulk_strip":
        grade_towards_line(data.mesh, case.mesh.band_half_height, case.mesh.line_grading)
    markers = GENERATORS[case.geometry.kind].MARKERS
    return Domain(
        data.mesh,
        data.facet_tags,
        markers,
        path,
        generated,
        time.perf_counter() - start,
        data.cell_tags,
    )
