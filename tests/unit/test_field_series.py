"""A fields series that a kill cut short while dolfinx rewrote its .xdmf: repair_series puts
back the copy kept during the write and drops the datasets that write left in the .h5."""

import shutil

import h5py
import numpy as np
import pytest

import softfoam_app  # noqa: F401  (dolfinx_solver before dolfinx)
from softfoam_app.errors import SoftfoamError
from softfoam_app.io import results


def _series(path, times, mode="w"):
    """phi = t at each time, as FieldWriter writes: the mesh first, then times appended."""
    from dolfinx import fem, io, mesh
    from mpi4py import MPI

    msh = mesh.create_unit_square(MPI.COMM_SELF, 2, 2)
    f = fem.Function(fem.functionspace(msh, ("Lagrange", 1)), name="phi")
    with io.XDMFFile(MPI.COMM_SELF, str(path), mode) as file:
        if mode == "w":
            file.write_mesh(msh)
        for t in times:
            f.x.array[:] = t
            file.write_function(f, t)


def _kill_during_write(xdmf):
    """The state a kill leaves midway through writing time 2: the copy of the .xdmf, the
    .xdmf truncated, and the new time's dataset in the .h5."""
    shutil.copyfile(xdmf, xdmf.with_name(xdmf.name + results.PREVIOUS_SUFFIX))
    with h5py.File(xdmf.with_suffix(".h5"), "a") as f:
        f["Function/phi/2"] = np.zeros((9, 1))
    xdmf.write_text("")


def test_a_series_cut_short_is_put_back_and_written_again(tmp_path):
    xdmf = tmp_path / "fields.xdmf"
    _series(xdmf, [0.0, 1.0])
    _kill_during_write(xdmf)

    results.repair_series(xdmf)

    assert results.xdmf_times(xdmf) == [0.0, 1.0]
    assert not xdmf.with_name(xdmf.name + results.PREVIOUS_SUFFIX).exists()
    with h5py.File(xdmf.with_suffix(".h5")) as f:
        assert sorted(f["Function/phi"]) == ["0", "1"]
        assert "Mesh/mesh/geometry" in f
    _series(xdmf, [2.0], mode="a")  # the time can be written again
    assert results.xdmf_times(xdmf) == [0.0, 1.0, 2.0]
    with h5py.File(xdmf.with_suffix(".h5")) as f:
        assert f["Function/phi/2"][()].ravel() == pytest.approx(np.full(9, 2.0))


def test_a_whole_series_keeps_its_datasets_and_drops_a_stale_copy(tmp_path):
    xdmf = tmp_path / "fields.xdmf"
    _series(xdmf, [0.0, 1.0])
    shutil.copyfile(xdmf, xdmf.with_name(xdmf.name + results.PREVIOUS_SUFFIX))

    results.repair_series(xdmf)

    assert results.xdmf_times(xdmf) == [0.0, 1.0]
    assert not xdmf.with_name(xdmf.name + results.PREVIOUS_SUFFIX).exists()
    with h5py.File(xdmf.with_suffix(".h5")) as f:
        assert sorted(f["Function/phi"]) == ["0", "1"]


def test_a_damaged_series_without_its_copy_says_what_to_do(tmp_path):
    xdmf = tmp_path / "fields.xdmf"
    _series(xdmf, [0.0])
    xdmf.write_text("<Xdmf")
    with pytest.raises(SoftfoamError, match="fields.xdmf is damaged .*move fields.xdmf"):
        results.repair_series(xdmf)
