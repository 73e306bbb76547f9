"""The same small run on all ranks and on one rank gives the same results.

Run under `mpiexec -n 2 python -m mpi4py -m pytest -m mpi tests/mpi`; serially it still
checks that a run on COMM_WORLD and one on COMM_SELF agree.
"""

import gc
from pathlib import Path

import numpy as np
import pytest
from mpi4py import MPI

pytestmark = pytest.mark.mpi

CASE = Path(__file__).parents[1] / "cases" / "tiny_strip.yaml"


@pytest.fixture
def shared_tmp(tmp_path):
    """One temporary folder for all ranks: rank 0's, broadcast."""
    return Path(MPI.COMM_WORLD.bcast(str(tmp_path), root=0))


def _run(comm, folder: Path):
    from softfoam_app.case.loading import load_case
    from softfoam_app.runner import run_case

    case = load_case(
        CASE,
        [
            "loading.hold_stretches=[1.8, 2.6]",
            "output.fields=false",
            f"mesh.cache_dir={folder / 'meshes'}",
        ],
    )
    summary = run_case(case, str(folder / "out"), comm)
    history = (
        np.loadtxt(folder / "out" / "level_01" / "history.csv", delimiter=",", skiprows=1)
        if comm.rank == 0
        else None
    )
    return summary, history


def test_parallel_run_matches_serial(shared_tmp):
    world = MPI.COMM_WORLD
    parallel, hist_par = _run(world, shared_tmp / "world")
    gc.collect()  # the world run's solvers go now, on every rank (tests/mpi/conftest.py)
    world.Barrier()
    if world.rank == 0:
        serial, hist_ser = _run(MPI.COMM_SELF, shared_tmp / "self")
        assert parallel["ranks"] == world.size
        assert parallel["mesh"] == {**serial["mesh"], "file": parallel["mesh"]["file"]}
        assert [lv["status"] for lv in parallel["levels"]] == ["arrested", "steady"]
        assert [lv["status"] for lv in serial["levels"]] == ["arrested", "steady"]
        # The same steps, tip positions and energies up to solver tolerance.
        assert hist_par.shape == hist_ser.shape
        np.testing.assert_allclose(hist_par, hist_ser, rtol=1e-6, atol=1e-8)
        assert parallel["levels"][1]["v"] == pytest.approx(serial["levels"][1]["v"], rel=1e-6)
        assert parallel["levels"][1]["G_released"] == pytest.approx(
            serial["levels"][1]["G_released"], rel=1e-6
        )
        for par, ser in zip(parallel["levels"], serial["levels"]):  # summed over the ranks
            assert par["G_far_field"] == pytest.approx(ser["G_far_field"], rel=1e-6)
            assert par["far_field_window"] == ser["far_field_window"]
    world.Barrier()


def test_lattice_ruptures_match_serial(shared_tmp):
    """Rupture events (time and ligament) and W_eff do not depend on the partition."""
    from softfoam_app.case.loading import load_case
    from softfoam_app.runner import run_case

    lattice_case = Path(__file__).parents[1] / "cases" / "tiny_honeycomb.yaml"
    world = MPI.COMM_WORLD

    def run(comm, folder):
        case = load_case(
            lattice_case,
            [
                "loading.hold_stretches=[3.6]",
                "output.fields=false",
                f"mesh.cache_dir={folder / 'meshes'}",
            ],
        )
        return run_case(case, str(folder / "out"), comm)

    parallel = run(world, shared_tmp / "lattice_world")
    gc.collect()
    world.Barrier()
    if world.rank == 0:
        serial = run(MPI.COMM_SELF, shared_tmp / "lattice_self")
        ev_par = parallel["levels"][0]["ruptures"]
        ev_ser = serial["levels"][0]["ruptures"]
        assert len(ev_par) == len(ev_ser) >= 4
        assert [e["ligament"] for e in ev_par] == [e["ligament"] for e in ev_ser]
        np.testing.assert_allclose([e["t"] for e in ev_par], [e["t"] for e in ev_ser], rtol=1e-6)
        assert parallel["levels"][0]["W_eff"] == pytest.approx(
            serial["levels"][0]["W_eff"], rel=1e-8
        )
        assert parallel["levels"][0]["G_far_field"] == pytest.approx(
            serial["levels"][0]["G_far_field"], rel=1e-6
        )
    world.Barrier()
