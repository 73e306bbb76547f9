"""Checkpoints of a running level: every field by dof coordinates, plus the run's state.

A checkpoint is one HDF5 file (read it with h5py), written on rank 0 through a temporary
file and renamed, so a reader never finds half of one:

    /functions/<name>/keys    (n, 3) float: sub-field id, x, y of every dof
    /functions/<name>/values  (n,)   float, in the order of keys
    attribute "state"         JSON: level, time, step size, statistics, history, events...

Dofs are identified by where they sit, not by their number, so a checkpoint written on
some number of ranks reads back on any other: the mesh is the same file, and a dof's
coordinates do not depend on how the mesh was partitioned.
"""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import numpy as np
from mpi4py import MPI

from softfoam_app.errors import DamagedResults, EnvironmentFailure, SoftfoamError, from_os_error
from softfoam_app.io.results import remove_quietly

# Coordinates are rounded to this before matching (they are computed from the same mesh
# file either way, so they agree to the last bits; the rounding only guards the last bit).
DIGITS = 9


def _leaves(V, field_id: int = 0, parent_map=None):
    """(sub-field id, local indices into the parent array, dof coordinates) of each leaf."""
    if V.num_sub_spaces > 0:
        for i in range(V.num_sub_spaces):
            sub, sub_map = V.sub(i).collapse()
            sub_map = np.asarray(sub_map, dtype=np.int64).reshape(-1)
            indices = sub_map if parent_map is None else parent_map[sub_map]
            yield from _leaves(sub, 10 * field_id + i + 1, indices)
        return
    coords = V.tabulate_dof_coordinates()[:, :2]
    bs = V.dofmap.index_map_bs
    n = coords.shape[0]
    base = np.arange(n * bs, dtype=np.int64) if parent_map is None else parent_map
    for comp in range(bs):
        yield 10 * field_id + comp, base.reshape(n, bs)[:, comp] if bs > 1 else base, coords


def _owned_keys(function) -> tuple[np.ndarray, np.ndarray]:
    """Local indices of the owned dofs of function and their (field, x, y) keys."""
    V = function.function_space
    n_owned = V.dofmap.index_map.size_local * V.dofmap.index_map_bs
    indices, keys = [], []
    for field_id, local, coords in _leaves(V):
        mask = local < n_owned
        indices.append(local[mask])
        k = np.empty((mask.sum(), 3))
        k[:, 0] = field_id
        k[:, 1:] = np.round(coords[mask], DIGITS)
        keys.append(k)
    return np.concatenate(indices), np.concatenate(keys)


def save(path: Path, functions: dict, state: dict, comm: MPI.Comm) -> None:
    """Write functions (name -> dolfinx Function) and the JSON-able state to path."""
    gathered = {}
    for name, function in functions.items():
        local, keys = _owned_keys(function)
        values = function.x.array[local]
        all_keys = comm.gather(keys, root=0)
        all_values = comm.gather(values, root=0)
        if comm.rank == 0:
            keys = np.concatenate(all_keys)
            values = np.concatenate(all_values)
            order = np.lexsort((keys[:, 2], keys[:, 1], keys[:, 0]))
            gathered[name] = (keys[order], values[order])
    error = None
    if comm.rank == 0:
        try:
            _write(Path(path), gathered, state)
        except SoftfoamError as exc:
            error = exc
    error = comm.bcast(error, root=0) if comm.size > 1 else error
    if error is not None:
        raise error


def _write(path: Path, gathered: dict, state: dict) -> None:
    """Write through path.tmp and rename; a failed write leaves the earlier checkpoint as it
    was and no temporary file. The free space is checked first: HDF5 can crash outright
    (not raise) when the disk fills under it."""
    import h5py

    text = json.dumps(state, default=_jsonable)
    payload = len(text) + sum(k.nbytes + v.nbytes for k, v in gathered.values())
    needed = int(1.2 * payload) + (1 << 16)  # the file with HDF5's overhead, and a margin
    tmp = path.with_name(path.name + ".tmp")
    try:
        free = shutil.disk_usage(path.parent).free
        if free < needed:
            raise EnvironmentFailure(
                f"cannot write the checkpoint {path}: the disk is full "
                f"({free} bytes free, about {needed} needed); free some "
                f"space, then --resume the run"
            )
        with h5py.File(tmp, "w") as f:
            f.attrs["state"] = text
            for name, (keys, values) in gathered.items():
                group = f.create_group(f"functions/{name}")
                group["keys"] = keys
                group["values"] = values
        os.replace(tmp, path)
    except OSError as exc:
        remove_quietly(tmp)
        raise from_os_error(exc, f"cannot write the checkpoint {path}") from None
    except BaseException:
        remove_quietly(tmp)
        raise


def readable(path: Path) -> str | None:
    """None when path is a checkpoint that reads back (state and every function), else why
    not (a truncated or garbage file, e.g. a copy cut short)."""
    import h5py

    try:
        with h5py.File(path, "r") as f:
            json.loads(f.attrs["state"])
            for name in f.get("functions", {}):
                f[f"functions/{name}/keys"][()]
                f[f"functions/{name}/values"][()]
    except (OSError, KeyError, ValueError, TypeError) as exc:
        return str(exc).splitlines()[0] if str(exc) else type(exc).__name__
    return None


def read_state(path: Path) -> dict:
    import h5py

    with h5py.File(path, "r") as f:
        return json.loads(f.attrs["state"])


def stored_names(path: Path) -> set[str]:
    """The names of the functions a checkpoint holds."""
    import h5py

    with h5py.File(path, "r") as f:
        return set(f["functions"]) if "functions" in f else set()


def load(path: Path, functions: dict, comm: MPI.Comm, optional: tuple = ()) -> dict:
    """Fill functions from a checkpoint (on any number of ranks); returns its state. Names
    in optional that the file does not hold are left untouched (see stored_names)."""
    try:
        return _load(path, functions, comm, optional)
    except (OSError, KeyError, ValueError) as exc:
        raise DamagedResults(
            f"{path}: the checkpoint is damaged ({exc}); remove it, and the "
            f"level it belongs to runs again from its start"
        ) from None


def _load(path: Path, functions: dict, comm: MPI.Comm, optional: tuple) -> dict:
    import h5py

    with h5py.File(path, "r") as f:
        held = set(f["functions"]) if "functions" in f else set()
        state = json.loads(f.attrs["state"])
        absent = [name for name in functions if name not in held]
        required = [name for name in absent if name not in optional]
        if required:
            raise SoftfoamError(
                f"{path}: checkpoint holds no {', '.join(required)} (written "
                f"by another model or version); cannot resume from it"
            )
        stored = {
            name: (f[f"functions/{name}/keys"][()], f[f"functions/{name}/values"][()])
            for name in functions
            if name in held
        }
    for name, function in functions.items():
        if name not in stored:
            continue
        keys, values = stored[name]
        where = {tuple(k): i for i, k in enumerate(keys)}
        local, mine = _owned_keys(function)
        try:
            rows = np.fromiter((where[tuple(k)] for k in mine), dtype=np.int64, count=len(mine))
            ok = True
        except KeyError:
            ok = False
        # Every stored dof must be someone's: the same set of dofs, not just a subset.
        ok = comm.allreduce(ok, op=MPI.LAND) and comm.allreduce(len(mine)) == len(keys)
        if not ok:
            raise SoftfoamError(
                f"{path}: checkpoint of {name!r} does not match this mesh "
                f"and discretisation (was the case changed?)"
            )
        function.x.array[local] = values[rows]
        function.x.scatter_forward()
    return state


def _jsonable(obj):
    if isinstance(obj, (np.floating, np.integer, np.bool_)):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    raise TypeError(f"cannot write {type(obj).__name__} to a checkpoint")
