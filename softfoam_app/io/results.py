"""The results folder: resolved case, fields (XDMF/HDF5) and summary.json.

Layout of a run's folder:
    case.resolved.yaml       the case with every default filled in
    summary.json             versions, mesh, solver statistics, measurements (see README)
    level_NN/fields.xdmf/.h5 u, p, phi and W/Wc of hold level NN over time
    level_NN/history.csv     t, tip position, energies at every accepted step
    level_NN/steps.csv       every step tried: t, dt, accepted, converged, Newton
                             iterations, phi drop, local error estimate
"""

from __future__ import annotations

import json
import os
import platform
from pathlib import Path

import numpy as np
import yaml
from mpi4py import MPI

from softfoam_app import __version__


def versions() -> dict[str, str]:
    import basix
    import dolfinx
    import ufl
    from petsc4py import PETSc

    return {
        "softfoam": __version__,
        "dolfinx": dolfinx.__version__,
        "basix": basix.__version__,
        "ufl": ufl.__version__,
        "petsc": ".".join(str(v) for v in PETSc.Sys.getVersion()),
        "python": platform.python_version(),
    }


def write_json_atomic(path: Path, data: dict, comm: MPI.Comm = MPI.COMM_WORLD) -> None:
    """Write on rank 0 through a temporary file, so a reader never sees half a file."""
    if comm.rank == 0:
        tmp = path.with_suffix(path.suffix + ".tmp")
        tmp.write_text(json.dumps(data, indent=2, default=_jsonable) + "\n")
        os.replace(tmp, path)
    comm.Barrier()


def _jsonable(obj):
    if isinstance(obj, (np.floating, np.integer)):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"cannot write {type(obj).__name__} to JSON")


def prepare_folder(path: Path, case_dump: dict, comm: MPI.Comm = MPI.COMM_WORLD) -> None:
    if comm.rank == 0:
        path.mkdir(parents=True, exist_ok=True)
        (path / "case.resolved.yaml").write_text(yaml.safe_dump(case_dump, sort_keys=False))
    comm.Barrier()


def write_history(path: Path, columns: dict[str, list[float]], comm=MPI.COMM_WORLD) -> None:
    if comm.rank == 0:
        names = list(columns)
        data = np.column_stack([np.asarray(columns[n], float) for n in names])
        tmp = path.with_suffix(".tmp")
        np.savetxt(tmp, data, delimiter=",", header=",".join(names), comments="")
        os.replace(tmp, path)


def read_columns(path: Path, empty: dict[str, list]) -> dict[str, list[float]]:
    """The columns write_history wrote to path, as lists (every rank reads them), or empty
    where the file is missing (a folder written before it existed)."""
    if not path.exists():
        return empty
    names = path.read_text().splitlines()[0].split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2).reshape(-1, len(names))
    return {name: data[:, k].tolist() for k, name in enumerate(names)}


class FieldWriter:
    """XDMF time series of u, p, phi and W/Wc, interpolated to P1 for output only.

    The file is opened for each time written and closed again, so that the .xdmf and its
    .h5 are complete and consistent between writes (a run killed outright loses at most
    the time being written). append: go on with the series of an earlier, stopped run.
    """

    def __init__(self, path: Path, model, append: bool = False):
        from dolfinx import fem

        msh = model.mesh
        self.model = model
        self.path = str(path)
        if not append or not Path(path).is_file():
            with self._open("w") as file:
                file.write_mesh(msh)
        V1 = fem.functionspace(msh, ("Lagrange", 1))
        V1v = fem.functionspace(msh, ("Lagrange", 1, (2,)))
        self.u = fem.Function(V1v, name="u")
        self.p = fem.Function(V1, name="p")
        self.phi = fem.Function(V1, name="phi")
        self.energy = fem.Function(V1, name="W_over_Wc")
        self.last_time = None
        self._pressure = fem.Expression(model.pressure, V1.element.interpolation_points)
        # W/Wc is cellwise (it depends on Grad u): nodal values by a lumped L2 projection,
        # int W v dx / int v dx, a sum over the cells around each node, so that they do
        # not depend on which cell's value a node would take (that is, on the partition).
        import ufl
        from dolfinx import la

        Wc = model.case.material.fracture_energy_density
        v = ufl.TestFunction(V1)
        self._energy_form = fem.form(model.strain_density / Wc * v * ufl.dx(msh))
        lumped = fem.assemble_vector(fem.form(v * ufl.dx(msh)))
        lumped.scatter_reverse(la.InsertMode.add)
        self._lumped_mass = lumped.array.copy()

    def write(self, t: float) -> None:
        if t == self.last_time:  # the end of a level can fall on an output time
            return
        self.last_time = t
        w = self.model.w
        fields = self.model.fields  # P1_compressible has no p field: p from u and phi
        self.u.interpolate(w.sub(fields["u"]))
        self.p.interpolate(self._pressure if fields["p"] is None else w.sub(fields["p"]))
        self.phi.interpolate(w.sub(fields["phi"]))
        from dolfinx import fem, la

        weighted = fem.assemble_vector(self._energy_form)
        weighted.scatter_reverse(la.InsertMode.add)
        n = self.energy.function_space.dofmap.index_map.size_local
        self.energy.x.array[:n] = weighted.array[:n] / self._lumped_mass[:n]
        self.energy.x.scatter_forward()
        # A model's own cell fields (the DN gel's history xi and dmg), where it has any.
        extra = self.model.output_functions() if hasattr(self.model, "output_functions") else []
        with self._open("a") as file:
            for f in (self.u, self.p, self.phi, self.energy, *extra):
                file.write_function(f, t)

    def _open(self, mode: str):
        from dolfinx import io

        return io.XDMFFile(self.model.mesh.comm, self.path, mode)

    def close(self) -> None:
        """Nothing is held open between writes."""
