"""The fields written for ParaView do not depend on the number of ranks.

W/Wc is cellwise; its nodal output (a lumped L2 projection) must be the same on one rank
and on several, node by node.
"""

import gc
from pathlib import Path

import h5py
import numpy as np
import pytest
from mpi4py import MPI

pytestmark = pytest.mark.mpi

CASE = Path(__file__).parents[1] / "cases" / "tiny_strip.yaml"


def _write(comm, folder: Path, case):
    from softfoam_app.geometry.cache import build_domain
    from softfoam_app.io import results
    from softfoam_app.models.foam import FoamModel

    model = FoamModel(build_domain(case, comm), case)
    model.initial_state()
    # A smooth, non-homogeneous deformation: the cellwise energy varies from cell to cell.
    V, dofs = model.W.sub(0).collapse()
    x = V.tabulate_dof_coordinates()
    dofs = np.asarray(dofs).reshape(-1, 2)
    model.w.x.array[dofs[:, 0]] = 0.02 * x[:, 0] * x[:, 1]
    model.w.x.array[dofs[:, 1]] = 0.05 * x[:, 1] ** 2 / 4 + 0.01 * x[:, 0]
    model.w.x.scatter_forward()
    writer = results.FieldWriter(folder / "fields.xdmf", model)
    writer.write(0.0)
    writer.close()


def _nodal(path: Path, name: str) -> dict:
    with h5py.File(path) as f:
        xy = f["Mesh/mesh/geometry"][()][:, :2]
        (step,) = list(f[f"Function/{name}"])
        values = f[f"Function/{name}/{step}"][()].reshape(len(xy), -1)[:, 0]
    return {tuple(np.round(p, 9)): v for p, v in zip(xy, values)}


def test_energy_density_output_is_rank_independent(tmp_path):
    from softfoam_app.case.loading import load_case

    world = MPI.COMM_WORLD
    folder = Path(world.bcast(str(tmp_path), root=0))
    case = load_case(CASE, [f"mesh.cache_dir={folder / 'meshes'}"])
    _write(world, folder / "world" if world.size > 1 else folder / "one", case)
    gc.collect()  # the world model's PETSc objects go now, on every rank
    world.Barrier()
    if world.rank == 0:
        _write(MPI.COMM_SELF, folder / "self", case)
        other = folder / ("world" if world.size > 1 else "one")
        a = _nodal(other / "fields.h5", "W_over_Wc")
        b = _nodal(folder / "self" / "fields.h5", "W_over_Wc")
        assert a.keys() == b.keys()
        values = np.array([(a[k], b[k]) for k in a])
        assert values[:, 1].max() > 1e-3  # something to compare
        np.testing.assert_allclose(values[:, 0], values[:, 1], rtol=1e-10, atol=1e-14)
    world.Barrier()
