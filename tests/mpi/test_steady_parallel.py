"""The steady-state scene gives the same G(v) on all ranks as on one (on a band graded
towards the crack line: the grading moves each rank's nodes, ghosts included).

Run under `mpiexec -n 2 python -m mpi4py -m pytest -m mpi tests/mpi/test_steady_parallel.py`;
serially it checks COMM_WORLD against COMM_SELF all the same.
"""

import gc
from pathlib import Path

import pytest
from mpi4py import MPI

pytestmark = pytest.mark.mpi

CASE = Path(__file__).parents[1] / "cases" / "steady_strip.yaml"


@pytest.fixture
def shared_tmp(tmp_path):
    return Path(MPI.COMM_WORLD.bcast(str(tmp_path), root=0))


def _points(comm, folder: Path):
    from softfoam_app.case.loading import load_case
    from softfoam_app.steady import solve_points

    case = load_case(
        CASE,
        ["steady.speeds=[2.44, 0.5891]", f"mesh.cache_dir={folder}", "mesh.line_grading=0.25"],
    )
    points = solve_points(case, comm)["points"]
    return [(p["v"], p["G"], p["stretch"], p["wake_line_phi"]) for p in points]


def test_parallel_steady_matches_serial(shared_tmp):
    world = _points(MPI.COMM_WORLD, shared_tmp / "meshes")
    gc.collect()
    MPI.COMM_WORLD.Barrier()
    serial = _points(MPI.COMM_SELF, shared_tmp / "meshes") if MPI.COMM_WORLD.rank == 0 else None
    serial = MPI.COMM_WORLD.bcast(serial, root=0)
    for (v, G, s, line), (v1, G1, s1, line1) in zip(world, serial):
        assert v == v1
        # the Newton tolerance (rtol 1e-8 on the residual) leaves the stretch to ~1e-9
        assert G == pytest.approx(G1, rel=1e-7)
        assert s == pytest.approx(s1, rel=1e-8)
        assert line == pytest.approx(line1, rel=1e-6)  # a mean over both ranks' line nodes
        assert 0 < line < 0.2
