"""Checkpoint and resume on several ranks: the same results as an uninterrupted run, and
checkpoints that read back on another number of ranks.

Run under `mpiexec -n 2 python -m mpi4py -m pytest -m mpi tests/mpi`; serially the same
checks run on one rank.
"""

import gc
import signal
from pathlib import Path

import numpy as np
import pytest
from mpi4py import MPI

pytestmark = pytest.mark.mpi

CASE = Path(__file__).parents[1] / "cases" / "tiny_strip.yaml"
OVERRIDES = ["loading.hold_stretches=[2.3, 2.6]", "output.field_interval=3.0"]


@pytest.fixture
def shared_tmp(tmp_path):
    return Path(MPI.COMM_WORLD.bcast(str(tmp_path), root=0))


def _case(folder: Path):
    from softfoam_app.case.loading import load_case

    return load_case(CASE, [*OVERRIDES, f"mesh.cache_dir={folder / 'meshes'}"])


def test_signal_on_one_rank_stops_all_and_resume_matches(shared_tmp, monkeypatch):
    from softfoam_app.io.restart import Interrupted
    from softfoam_app.runner import run_case
    from softfoam_app.solve.integrator import TimeIntegrator

    world = MPI.COMM_WORLD
    case = _case(shared_tmp)
    reference = run_case(case, str(shared_tmp / "ref"), world, progress=False)

    advance = TimeIntegrator.advance
    calls = {"n": 0}

    def advance_then_signal(self, *args):
        calls["n"] += 1
        if calls["n"] == 60 and world.rank == 0:  # part-way through level 0, rank 0 only
            signal.raise_signal(signal.SIGTERM)
        return advance(self, *args)

    monkeypatch.setattr(TimeIntegrator, "advance", advance_then_signal)
    out = shared_tmp / "stopped"
    with pytest.raises(Interrupted) as stop:
        run_case(case, str(out), world, command="softfoam run tiny", progress=False)
    assert stop.value.exit_code == 143 and stop.value.level == 0
    monkeypatch.setattr(TimeIntegrator, "advance", advance)

    resumed = run_case(case, None, world, resume=str(out), progress=False)
    assert resumed["status"] == "done" and resumed["ranks"] == world.size
    assert resumed["resumes"][0]["level"] == 0
    assert resumed["gamma_0"] == pytest.approx(reference["gamma_0"], rel=1e-9)
    for level, expected in zip(resumed["levels"], reference["levels"]):
        assert level["v"] == pytest.approx(expected["v"], rel=1e-9)
    if world.rank == 0:
        a = np.loadtxt(out / "level_00" / "history.csv", delimiter=",", skiprows=1)
        b = np.loadtxt(shared_tmp / "ref" / "level_00" / "history.csv", delimiter=",", skiprows=1)
        np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-12)
    world.Barrier()


def test_checkpoint_reads_back_on_another_number_of_ranks(shared_tmp):
    import dolfinx_solver  # noqa: F401
    from basix.ufl import element, mixed_element
    from dolfinx import fem, mesh

    from softfoam_app.errors import SoftfoamError
    from softfoam_app.io import checkpoint

    def mixed(comm, degree_u=2):
        msh = mesh.create_unit_square(comm, 6, 5)
        W = fem.functionspace(
            msh,
            mixed_element(
                [
                    element("Lagrange", "triangle", degree_u, shape=(2,)),
                    element("Lagrange", "triangle", 1),
                    element("Lagrange", "triangle", 1),
                ]
            ),
        )
        return fem.Function(W)

    world = MPI.COMM_WORLD
    w = mixed(world)
    # A value that depends on the dof's place and its sub-field: any mix-up shows.
    for i in range(3):
        sub, dofs = w.function_space.sub(i).collapse()
        x = sub.tabulate_dof_coordinates()
        bs = sub.dofmap.index_map_bs
        dofs = np.asarray(dofs).reshape(-1, bs)
        for c in range(bs):
            w.x.array[dofs[:, c]] = np.sin(3 * x[:, 0] + i) + np.cos(2 * x[:, 1] + c)
    path = shared_tmp / "w.h5"
    checkpoint.save(path, {"w": w}, {"t": 1.5}, world)
    expected = w.x.array.copy()
    gc.collect()
    world.Barrier()

    if world.rank == 0:  # read on one rank what all ranks wrote
        single = mixed(MPI.COMM_SELF)
        state = checkpoint.load(path, {"w": single}, MPI.COMM_SELF)
        assert state == {"t": 1.5}

        checkpoint.save(shared_tmp / "w1.h5", {"w": single}, state, MPI.COMM_SELF)
    world.Barrier()
    again = mixed(world)
    checkpoint.load(shared_tmp / "w1.h5", {"w": again}, world)
    np.testing.assert_allclose(again.x.array, expected, rtol=0, atol=1e-14)
    with pytest.raises(SoftfoamError, match="does not match"):
        checkpoint.load(path, {"w": mixed(world, degree_u=1)}, world)


def test_checkpoint_without_an_optional_field(tmp_path):
    """A checkpoint an earlier version wrote (no predictor rate) still loads: the optional
    field is left as it is; a missing required one is refused by name."""
    import dolfinx_solver  # noqa: F401
    from dolfinx import fem, mesh

    from softfoam_app.errors import SoftfoamError
    from softfoam_app.io import checkpoint

    if MPI.COMM_WORLD.rank != 0:
        return
    V = fem.functionspace(mesh.create_unit_square(MPI.COMM_SELF, 4, 4), ("Lagrange", 1))
    w, rate = fem.Function(V), fem.Function(V)
    w.x.array[:] = np.arange(w.x.array.size)
    path = tmp_path / "old.h5"
    checkpoint.save(path, {"w": w}, {"t": 2.0}, MPI.COMM_SELF)
    assert checkpoint.stored_names(path) == {"w"}
    back, rate.x.array[:] = fem.Function(V), 7.0
    state = checkpoint.load(path, {"w": back, "rate": rate}, MPI.COMM_SELF, optional=("rate",))
    assert state == {"t": 2.0}
    np.testing.assert_array_equal(back.x.array, w.x.array)
    assert np.all(rate.x.array == 7.0)
    with pytest.raises(SoftfoamError, match="holds no rate"):
        checkpoint.load(path, {"w": back, "rate": rate}, MPI.COMM_SELF)
