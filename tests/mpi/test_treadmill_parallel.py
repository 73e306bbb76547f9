"""The treadmill (loading.treadmill_path) on every rank of the MPI run against one rank: the
shift is built and applied over the whole mesh on rank 0, so the same ligaments break at
the same times, before and after the shifts, up to the round-off that a bursty crack
amplifies over many events (the lattice's own run does the same without shifts)."""

import gc
from pathlib import Path

import numpy as np
import pytest
from conftest import TREADMILL_AHEAD
from mpi4py import MPI

pytestmark = pytest.mark.mpi

CASE = Path(__file__).parents[1] / "cases" / "tiny_honeycomb.yaml"


SETTINGS = [
    "loading.treadmill_path=30.0",
    "loading.hold_stretches=[3.2]",
    "loading.max_time=200",
    "mesh.periodic=true",
    "geometry.cells_x=8",
    "output.fields=false",
]


def _run(comm, folder: Path, settings=SETTINGS):
    from softfoam_app.case.loading import load_case
    from softfoam_app.runner import run_case

    case = load_case(CASE, [*settings, f"mesh.cache_dir={folder / 'meshes'}"])
    return run_case(case, str(folder / "out"), comm)


def test_treadmill_matches_serial(tmp_path):
    world = MPI.COMM_WORLD
    folder = Path(world.bcast(str(tmp_path), root=0))
    parallel = _run(world, folder / "world")
    gc.collect()
    world.Barrier()
    if world.rank == 0:
        serial = _run(MPI.COMM_SELF, folder / "self")
        par, ser = parallel["levels"][0], serial["levels"][0]
        assert par["run_status"] == ser["run_status"] == "reached_end"
        assert par["treadmill"]["shifts"] == ser["treadmill"]["shifts"] >= 2
        events_par, events_ser = par["ruptures"], ser["ruptures"]
        assert len(events_par) == len(events_ser) >= 4
        for a, b in zip(events_par, events_ser):
            assert (a["ligament"], a["x"], a["y"]) == (b["ligament"], b["x"], b["y"])
        np.testing.assert_allclose(
            [e["t"] for e in events_par], [e["t"] for e in events_ser], rtol=1e-6
        )
        assert par["G_released"] == pytest.approx(ser["G_released"], rel=1e-4)
    world.Barrier()


def test_a_band_that_ends_ahead_matches_serial(tmp_path):
    """The relaxation of the band's end on 2 ranks: the same ligaments break, and the speed
    and released energy agree with one rank's. Looser than above: the relaxation passes
    snaps (its Newton fails at some step lengths), where one rank's round-off and two's
    may part (on this strip the third rupture 0.1 % later on 2 ranks, v 0.23 %, G_released
    1.9 %, 2026-12-25)."""
    world = MPI.COMM_WORLD
    if world.size < 2:  # one rank against one: nothing to compare (the serial suite's run)
        pytest.skip("compares a run on several ranks with one rank's")
    folder = Path(world.bcast(str(tmp_path), root=0))
    parallel = _run(world, folder / "world", TREADMILL_AHEAD)
    gc.collect()
    world.Barrier()
    if world.rank == 0:
        serial = _run(MPI.COMM_SELF, folder / "self", TREADMILL_AHEAD)
        par, ser = parallel["levels"][0], serial["levels"][0]
        assert par["run_status"] == ser["run_status"] == "reached_end"
        assert par["treadmill"]["shifts"] == ser["treadmill"]["shifts"] >= 3
        assert par["treadmill"]["relaxation"]["failed"] == 0
        events_par, events_ser = par["ruptures"], ser["ruptures"]
        assert [(e["x"], e["y"]) for e in events_par] == [(e["x"], e["y"]) for e in events_ser]
        assert par["v"] == pytest.approx(ser["v"], rel=0.01)
        assert par["G_released"] == pytest.approx(ser["G_released"], rel=0.05)
    world.Barrier()
