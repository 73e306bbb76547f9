"""The results folder: resolved case, fields (XDMF/HDF5) and summary.json.

Layout of a run's folder:
    case.resolved.yaml       the case with every default filled in
    summary.json             versions, mesh, solver statistics, measurements (see README)
    level_NN/fields.xdmf/.h5 u, p, phi and W/Wc of hold level NN over time
    level_NN/history.csv     t, tip position, energies and dissipations at every accepted step
    level_NN/steps.csv       every step tried: t, dt, accepted, converged, Newton
                             iterations, phi drop, local error estimate
    .softfoam.lock           held (flock) by the run writing the folder: one run at a time

A folder is written by one run at a time (locked_folder), and a fresh run does not write
into another case's results (prepare_folder). Every OSError on the way is turned into the
project's one-line error (errors.from_os_error): exit 2 for a path that cannot work, 4 for
a full disk or a failing file system.
"""

from __future__ import annotations

import fcntl
import json
import os
import platform
import shutil
import socket
import time
import xml.etree.ElementTree as ET
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import yaml
from mpi4py import MPI

from softfoam_app import __version__, log
from softfoam_app.errors import (
    EnvironmentFailure,
    FolderInUse,
    PathError,
    SoftfoamError,
    from_os_error,
)

LOCK = ".softfoam.lock"
TMP_SUFFIX = ".tmp"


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
    """Write on rank 0 through a temporary file, so a reader never sees half a file; a
    failed write (disk full) leaves the earlier file as it was and no temporary file."""
    error = None
    if comm.rank == 0:
        text = json.dumps(data, indent=2, default=_jsonable) + "\n"
        try:
            write_text_atomic(path, text)
        except SoftfoamError as exc:
            error = exc
    error = comm.bcast(error, root=0) if comm.size > 1 else error
    if error is not None:
        raise error


def write_text_atomic(path: Path, text: str) -> None:
    """path's new text through path.tmp and os.replace (this rank only); OSError becomes
    the project's error, and the temporary file is removed."""
    tmp = path.with_name(path.name + TMP_SUFFIX)
    try:
        with open(tmp, "w") as stream:
            stream.write(text)
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(tmp, path)
    except OSError as exc:
        remove_quietly(tmp)
        raise from_os_error(exc, f"cannot write {path}") from None


def remove_quietly(path: Path) -> None:
    """Remove a file if it is there; a failure to remove it is not an error here."""
    try:
        path.unlink(missing_ok=True)
    except OSError:
        pass


def _jsonable(obj):
    if isinstance(obj, (np.floating, np.integer)):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"cannot write {type(obj).__name__} to JSON")


def _collective(comm: MPI.Comm, action):
    """Run action() on rank 0; every rank raises the project error it raised."""
    error = None
    if comm.rank == 0:
        try:
            action()
        except SoftfoamError as exc:
            error = exc
        except OSError as exc:
            error = from_os_error(exc, "cannot use the results folder")
    error = comm.bcast(error, root=0) if comm.size > 1 else error
    if error is not None:
        raise error


def make_folder(path: Path, what: str = "results folder") -> None:
    """mkdir -p path, with the reason in one line when it cannot be a folder."""
    text = str(path)
    if "\0" in text:
        raise PathError(f"{what} {text!r}: a path cannot contain a NUL byte")
    if path.exists() and not path.is_dir():
        raise PathError(f"{what} {path}: is a file, not a folder; choose another folder")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise from_os_error(exc, f"cannot create the {what} {path}") from None
    if not os.access(path, os.W_OK | os.X_OK):
        raise PathError(f"{what} {path}: no permission to write there; choose another folder")


@contextmanager
def locked_folder(
    path: Path, comm: MPI.Comm = MPI.COMM_WORLD, create: bool = True, what: str = "results folder"
):
    """Hold the folder's lock (LOCK, an flock on rank 0) for the with-block.

    A second run that names the same folder, from this machine or another one sharing the
    file system, is refused at once with FolderInUse (exit 2) instead of mixing its files
    with the first run's. create: make the folder first (a resumed folder must exist).
    """
    holder = {}

    def take():
        if create:
            make_folder(path, what)
        elif not path.is_dir():
            return
        lock = path / LOCK
        try:
            fd = os.open(lock, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as exc:
            raise from_os_error(exc, f"cannot create the lock file {lock}") from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            who = os.pread(fd, 400, 0).decode("utf-8", "replace").strip() or "unknown"
            os.close(fd)
            raise FolderInUse(
                f"{what} {path}: in use by another softfoam run ({who}); wait "
                f"for it to finish, or choose another folder"
            ) from None
        except OSError as exc:  # a file system without locks: go on, say so
            log.warn(
                f"{lock}: the file system does not lock files ({exc.strerror}); make "
                f"sure no other run writes into {path}"
            )
        os.ftruncate(fd, 0)
        os.pwrite(
            fd,
            f"pid {os.getpid()} on {socket.gethostname()}, since "
            f"{time.strftime('%Y-%m-%d %H:%M:%S')}\n".encode(),
            0,
        )
        holder["fd"] = fd
        # Ours alone now: temporary files there are a killed run's, never to be renamed.
        for pattern in ("*.tmp", "level_[0-9]*/*.tmp", "points/*/*.tmp", "figures/*.tmp.png"):
            for tmp in path.glob(pattern):
                remove_quietly(tmp)

    _collective(comm, take)
    try:
        yield path
    finally:
        fd = holder.get("fd")
        if fd is not None:
            os.ftruncate(fd, 0)
            fcntl.flock(fd, fcntl.LOCK_UN)
            os.close(fd)


# what a run writes into its folder, removed before a fresh run of the same case
RUN_FILES = ("summary.json", "figures")


def prepare_folder(
    path: Path, case_dump: dict, comm: MPI.Comm = MPI.COMM_WORLD, fresh: bool = False
) -> None:
    """Make the folder and write case.resolved.yaml there.

    fresh (a run without --resume): a folder holding another case's results is refused
    (PathError, naming the first keys that differ), and one holding an earlier run of this
    same case is emptied of that run's files (level folders, summary.json, figures), so
    that the folder never mixes two runs.
    """

    def prepare():
        make_folder(path)
        resolved = path / "case.resolved.yaml"
        if fresh and resolved.exists():
            _refuse_another_case(path, resolved, case_dump)
            stale = [p for p in path.glob("level_[0-9]*") if p.is_dir()]
            stale += [path / name for name in RUN_FILES if (path / name).exists()]
            if stale:
                log.info(f"{path}: replacing the earlier run of this case there")
            for item in stale:
                try:
                    shutil.rmtree(item) if item.is_dir() else item.unlink()
                except OSError as exc:
                    raise from_os_error(exc, f"cannot remove the earlier run's {item}") from None
        write_text_atomic(resolved, yaml.safe_dump(case_dump, sort_keys=False))

    _collective(comm, prepare)


def _refuse_another_case(path: Path, resolved: Path, case_dump: dict) -> None:
    try:
        before = yaml.safe_load(resolved.read_text())
    except (OSError, yaml.YAMLError, ValueError):
        before = None
    if before == case_dump:
        return
    changed = _differences(before, case_dump) if isinstance(before, dict) else ["(unreadable)"]
    raise PathError(
        f"results folder {path}: holds the results of another case (it differs "
        f"at {', '.join(sorted(changed)[:5])}); choose another --out, remove that "
        f"folder, or go on with its run using its own case and --resume {path}"
    )


def _differences(a, b, prefix: str = "") -> list[str]:
    if isinstance(a, dict) and isinstance(b, dict):
        return [
            d for k in set(a) | set(b) for d in _differences(a.get(k), b.get(k), f"{prefix}{k}.")
        ]
    return [] if a == b else [prefix.rstrip(".") or "(top level)"]


def write_history(path: Path, columns: dict[str, list[float]], comm=MPI.COMM_WORLD) -> None:
    """Write the columns as CSV on rank 0; every rank raises the error of a failed write."""
    _collective(comm, lambda: _write_columns(path, columns))


def _write_columns(path: Path, columns: dict[str, list[float]]) -> None:
    names = list(columns)
    data = np.column_stack([np.asarray(columns[n], float) for n in names])
    tmp = path.with_name(path.name + TMP_SUFFIX)
    try:
        np.savetxt(tmp, data, delimiter=",", header=",".join(names), comments="")
        os.replace(tmp, path)
    except OSError as exc:
        remove_quietly(tmp)
        raise from_os_error(exc, f"cannot write {path}") from None


def read_columns(path: Path, empty: dict[str, list]) -> dict[str, list[float]]:
    """The columns write_history wrote to path, as lists (every rank reads them), or empty
    where the file is missing (a folder written before it existed)."""
    if not path.exists():
        return empty
    names = path.read_text().splitlines()[0].split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2).reshape(-1, len(names))
    return {name: data[:, k].tolist() for k, name in enumerate(names)}


def _check_space(folder: Path, needed: int) -> None:
    """Refuse a write the disk has no room for: HDF5 can crash (not raise) when the disk
    fills under it."""
    try:
        free = shutil.disk_usage(folder).free
    except OSError:
        return
    if free < needed + (1 << 16):
        raise EnvironmentFailure(
            f"cannot write fields into {folder}: the disk is full ({free} "
            f"bytes free); free some space, then --resume the run"
        )


XDMF_NS = {"xi": "https://www.w3.org/2001/XInclude"}


def xdmf_times(path: Path) -> list[float]:
    """The times of the first time series of an XDMF file, in the order listed."""
    root = ET.parse(path).getroot()
    series = next(root.iter("Domain")).findall("Grid[@GridType='Collection']")
    return [float(g.find("Time").get("Value")) for g in series[0].findall("Grid")] if series else []


PREVIOUS_SUFFIX = ".prev"  # not .tmp: the folder's lock removes those before a resume


def repair_series(path: Path) -> None:
    """Undo a write of an XDMF series that a kill cut short. dolfinx rewrites the whole .xdmf
    at each write, so a run killed in that moment leaves it empty or half written: it is put
    back from the copy FieldWriter keeps of it during each write (path.prev). Datasets of
    the .h5 that the .xdmf does not list (the rest of that write) are removed, so that the
    time can be written again."""
    import h5py

    previous = path.with_name(path.name + PREVIOUS_SUFFIX)
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError:
        if not previous.is_file():
            raise SoftfoamError(
                f"{path} is damaged and has no earlier copy ({previous.name}); move "
                f"{path.name} and {path.with_suffix('.h5').name} aside to --resume without "
                "the fields written so far"
            ) from None
        os.replace(previous, path)
        root = ET.parse(path).getroot()
    remove_quietly(previous)
    listed = {
        item.text.split(":", 1)[1].strip()
        for item in root.iter("DataItem")
        if item.text and ":" in item.text
    }
    h5 = path.with_suffix(".h5")
    if not h5.is_file():
        return
    try:
        with h5py.File(h5, "a") as f:
            found: list[str] = []
            f.visititems(
                lambda name, obj: (
                    found.append("/" + name) if isinstance(obj, h5py.Dataset) else None
                )
            )
            for name in found:
                if name not in listed:
                    del f[name]
    except OSError as exc:
        raise SoftfoamError(
            f"{h5} is damaged ({exc}); move {path.name} and {h5.name} aside to --resume "
            "without the fields written so far"
        ) from None


def trim_series(path: Path, t: float) -> float | None:
    """Drop from an XDMF series (and its .h5) every time after t: a run killed after writing
    fields but before its checkpoint writes them again when resumed, and must not list a
    time twice. Returns t when the series holds it (written already), else None."""
    import h5py

    for prefix, uri in XDMF_NS.items():
        ET.register_namespace(prefix, uri)
    tree = ET.parse(path)
    dropped, held = [], False
    for series in tree.getroot().iter("Grid"):
        if series.get("GridType") != "Collection":
            continue
        for grid in list(series.findall("Grid")):
            value = float(grid.find("Time").get("Value"))
            if value > t + 1e-12 * max(1.0, abs(t)):
                dropped += [
                    item.text.split(":", 1)[1]
                    for item in grid.iter("DataItem")
                    if item.text and ":" in item.text
                ]
                series.remove(grid)
            elif abs(value - t) <= 1e-12 * max(1.0, abs(t)):
                held = True
    if dropped:
        h5 = path.with_suffix(".h5")
        with h5py.File(h5, "a") as f:
            for name in dropped:
                if name in f:
                    del f[name]
        text = ET.tostring(tree.getroot(), encoding="unicode", xml_declaration=True)
        write_text_atomic(path, text + "\n")
    return t if held else None


class FieldWriter:
    """XDMF time series of u, p, phi and W/Wc, interpolated to P1 for output only.

    The file is opened for each time written and closed again, so that the .xdmf and its
    .h5 are complete and consistent between writes (a run killed outright loses at most
    the time being written). append: go on with the series of an earlier, stopped run.
    """

    def __init__(self, path: Path, model, append: bool = False, resume_time: float | None = None):
        from dolfinx import fem

        msh = model.mesh
        self.model = model
        self.path = str(path)
        self.last_time = None
        if not append or not Path(path).is_file():
            with self._open("w") as file:
                file.write_mesh(msh)
        else:
            _collective(msh.comm, lambda: repair_series(Path(path)))
            if resume_time is not None:  # times written after the checkpoint: again
                kept = None
                if msh.comm.rank == 0:
                    kept = trim_series(Path(path), resume_time)
                self.last_time = msh.comm.bcast(kept, root=0)
        V1 = fem.functionspace(msh, ("Lagrange", 1))
        V1v = fem.functionspace(msh, ("Lagrange", 1, (2,)))
        self.u = fem.Function(V1v, name="u")
        self.p = fem.Function(V1, name="p")
        self.phi = fem.Function(V1, name="phi")
        self.energy = fem.Function(V1, name="W_over_Wc")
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
        _collective(
            self.model.mesh.comm,
            lambda: _check_space(Path(self.path).parent, 4 * 8 * 3 * self.u.x.array.size),
        )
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
        # dolfinx rewrites the .xdmf at each write: a copy to put back if a kill cuts it short
        xdmf = Path(self.path)
        previous = xdmf.with_name(xdmf.name + PREVIOUS_SUFFIX)
        _collective(self.model.mesh.comm, lambda: write_text_atomic(previous, xdmf.read_text()))
        with self._open("a") as file:
            for f in (self.u, self.p, self.phi, self.energy, *extra):
                file.write_function(f, t)
        if self.model.mesh.comm.rank == 0:
            remove_quietly(previous)

    def _open(self, mode: str):
        from dolfinx import io

        return io.XDMFFile(self.model.mesh.comm, self.path, mode)

    def close(self) -> None:
        """Nothing is held open between writes."""


def results_dir(case, out: str | None) -> Path:
    """The results folder of a case: --out, else output.directory with {name} filled in."""
    return Path(out) if out else Path(case.output.directory.format(name=case.name))
