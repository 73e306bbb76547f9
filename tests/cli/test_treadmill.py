"""The treadmill (loading.treadmill_path): the shift map against closed forms, and a crack
carried past the end of a tiny honeycomb strip, stopped and resumed."""

from __future__ import annotations

import json
import signal
import subprocess
import time
from pathlib import Path

import h5py
import numpy as np
import pytest
from conftest import TREADMILL_AHEAD, set_args, softfoam, tiny_honeycomb
from dolfinx import fem, mesh
from dolfinx.fem import petsc as fem_petsc
from mpi4py import MPI
from petsc4py import PETSc

from softfoam_app.geometry import lattice_layout
from softfoam_app.geometry.cache import build_domain
from softfoam_app.measure.homogenise import fit_for_case
from softfoam_app.models.foam import FoamModel
from softfoam_app.solve.treadmill import Relaxation, shift_matrix, tie_band_end

CASE = Path(__file__).parents[1] / "cases" / "tiny_honeycomb.yaml"
PERIOD = 3**0.5 * 4.2  # the zigzag cell's width at l = 4.2 r
PATH = 80.0
SETTINGS = [
    f"loading.treadmill_path={PATH}",
    "loading.hold_stretches=[3.2]",
    "loading.max_time=200",
    "mesh.periodic=true",
    "geometry.cells_x=8",
]


def test_shift_matrix_interpolates_a_linear_field_exactly():
    """P1 interpolation is exact for a linear field: every dof whose image lies in the
    strip takes f(X + P), on a mesh whose nodes the shift does not map onto nodes, and the
    last period's extrapolation 2 f(X) - f(X - P) is f(X + P) too."""
    L, P = 10.2, 1.7  # six periods of four cells each
    msh = mesh.create_rectangle(
        MPI.COMM_SELF,
        [[0.0, 0.0], [L, 2.0]],
        [24, 5],
        mesh.CellType.triangle,
        diagonal=mesh.DiagonalType.crossed,
    )
    V = fem.functionspace(msh, ("Lagrange", 1))
    f = fem.Function(V)
    f.interpolate(lambda x: 0.3 + 2.0 * x[0] - 1.5 * x[1])
    X = V.tabulate_dof_coordinates()
    shifted = shift_matrix(V, L, P) @ f.x.array  # every column whole: the limit is L
    inside = X[:, 0] + P <= L
    assert inside.sum() > 0 and (~inside).sum() > 0
    np.testing.assert_allclose(shifted, 0.3 + 2.0 * (X[:, 0] + P) - 1.5 * X[:, 1], atol=1e-12)
    # a band that ends ahead of the tip (geometry.resolved_ahead) at x = 3 P, y <= 1: its
    # last column extrapolates from the column behind, tied to the interpolation at the
    # band's end: exact for the linear field too, the band's end's rows the plain ones,
    # the column's left cut untouched
    end = 3 * P
    tied = tie_band_end(V, shift_matrix(V, L, P), end, 1.0, P)
    np.testing.assert_allclose(tied @ f.x.array, shifted, atol=1e-12)
    plain = shift_matrix(V, L, P)
    last = (X[:, 0] > 2 * P + 1e-9) & (X[:, 0] <= end + 1e-9) & (X[:, 1] <= 1.0 + 1e-9)
    ends = np.nonzero(last & np.isclose(X[:, 0], end))[0]
    assert ends.size == 3 and abs(tied[ends] - plain[ends]).max() < 1e-12
    assert abs(tied[np.nonzero(~last)[0]] - plain[np.nonzero(~last)[0]]).max() == 0.0
    # inside the column, a field curved in x moves by the column behind's difference
    g = fem.Function(V)
    g.interpolate(lambda x: x[0] ** 2)
    inner = np.nonzero(last & (X[:, 0] < end - 1e-9) & np.isclose(X[:, 1], 0.0))[0]
    x = X[inner, 0]
    w = (x - 2 * P) / P
    expected = (2 * x**2 - (x - P) ** 2) + w * ((end + P) ** 2 - (2 * end**2 - (end - P) ** 2))
    np.testing.assert_allclose((tied @ g.x.array)[inner], expected, atol=1e-12)


def _command(tmp: Path, *extra: str) -> list[str]:
    return softfoam("run", CASE, *set_args(f"mesh.cache_dir={tmp / 'meshes'}", *SETTINGS), *extra)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("treadmill")
    proc = subprocess.run(
        _command(tmp, "--out", str(tmp / "ref")), capture_output=True, text=True, timeout=600
    )
    assert proc.returncode == 0, proc.stderr
    return tmp, json.loads((tmp / "ref" / "summary.json").read_text())


def test_the_crack_runs_past_the_strips_end(reference):
    tmp, summary = reference
    level = summary["levels"][0]
    length = summary["lattice"]["length"]
    precrack = summary["lattice"]["precrack_length"]
    assert level["status"] == "steady" and level["run_status"] == "reached_end"
    # The ruptures, in the material's frame, one wall a period apart, past the strip's end.
    xs = [e["x"] for e in level["ruptures"] if abs(e["y"]) < 1e-9]
    np.testing.assert_allclose(np.diff(xs), PERIOD, rtol=1e-9)
    assert xs[-1] >= precrack + PATH > length
    assert abs(level["treadmill"]["shifts"] - (xs[-1] - xs[1]) / PERIOD) <= 1 + 1e-9
    history = np.loadtxt(tmp / "ref" / "level_00" / "history.csv", delimiter=",", skiprows=1)
    assert np.all(np.diff(history[:, 1]) >= -1e-9)  # the tip never moves back
    # The energy the strip releases per unit advance, with the shifts' jumps added back,
    # is the G of its far field, as on a strip without shifts (the same case 12 cells
    # long, no treadmill, releases 1.363 at G = 1.391, 2026-12-25).
    assert level["G_released"] == pytest.approx(level["G"], rel=0.05)


def test_stopped_and_resumed_treadmill_matches_uninterrupted(reference):
    tmp, ref = reference
    out = tmp / "stopped"
    proc = subprocess.Popen(_command(tmp, "--out", str(out)), stderr=subprocess.PIPE, text=True)
    checkpoint, deadline, shifts = out / "level_00" / "checkpoint.h5", time.monotonic() + 300, 0
    while shifts < 2:  # a checkpoint written after the second shift
        assert proc.poll() is None, proc.stderr.read()
        assert time.monotonic() < deadline
        time.sleep(0.05)
        try:
            with h5py.File(checkpoint, "r") as f:
                shifts = json.loads(f.attrs["state"])["treadmill"]["shifts"]
        except (OSError, KeyError):
            continue
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 128 + signal.SIGTERM, err
    resumed = subprocess.run(
        _command(tmp, "--resume", str(out)), capture_output=True, text=True, timeout=600
    )
    assert resumed.returncode == 0, resumed.stderr
    summary = json.loads((out / "summary.json").read_text())
    level, expected = summary["levels"][0], ref["levels"][0]
    assert summary["resumes"][0]["level"] == 0
    assert level["treadmill"] == expected["treadmill"]
    assert level["v"] == pytest.approx(expected["v"], rel=1e-9)
    assert level["G_released"] == pytest.approx(expected["G_released"], rel=1e-9)
    history = np.loadtxt(out / "level_00" / "history.csv", delimiter=",", skiprows=1)
    reference_history = np.loadtxt(
        tmp / "ref" / "level_00" / "history.csv", delimiter=",", skiprows=1
    )
    np.testing.assert_allclose(history, reference_history, rtol=1e-9, atol=1e-12)


def test_the_relaxation_assembles_the_window_alone(tmp_path):
    """The relaxation's residual and Jacobian are integrated over the window's cells alone
    (those with a free dof): at the free dofs they are the whole strip's, to round-off, on a
    stretched strip with a random state, from fewer than half of its cells."""
    settings = [s for s in TREADMILL_AHEAD if not s.startswith("output")]
    case = tiny_honeycomb(tmp_path / "meshes", settings)
    model = FoamModel(build_domain(case), case, fit_for_case(case, [2.7], MPI.COMM_WORLD).law)
    model.initial_state()
    rng = np.random.default_rng(7)
    V, u = model.W.sub(model.fields["u"]).sub(1).collapse()
    y = V.tabulate_dof_coordinates()[:, 1]
    model.w.x.array[u] = 0.3 * y + 0.01 * rng.standard_normal(len(u))
    model.w.x.scatter_forward()
    end = lattice_layout.band_end(case.geometry)
    period = 3**0.5 * case.geometry.ligament_length
    relaxation = Relaxation(model, end - period, end + period)
    n_cells = model.mesh.topology.index_map(2).size_local
    assert 0 < relaxation.cells.size < n_cells / 2
    window_residual, window_jacobian = relaxation.forms(model)
    free = relaxation.solved_local
    vectors = [fem_petsc.assemble_vector(f) for f in (fem.form(model.residual), window_residual)]
    for b in vectors:
        b.ghostUpdate(PETSc.InsertMode.ADD, PETSc.ScatterMode.REVERSE)
    whole, window = (b.array[free] for b in vectors)
    assert np.abs(whole).max() > 1e-3
    np.testing.assert_allclose(window, whole, rtol=0, atol=1e-12 * np.abs(whole).max())
    blocks = []
    for form in (fem.form(model.jacobian), window_jacobian):
        A = fem_petsc.assemble_matrix(form)
        A.assemble()
        blocks.append(A.createSubMatrix(relaxation.solved, relaxation.solved))
    scale = blocks[0].norm()
    blocks[1].axpy(-1.0, blocks[0])
    assert blocks[1].norm() < 1e-12 * scale


def test_a_band_that_ends_ahead_of_the_tip(tmp_path):
    """geometry.resolved_ahead: the band ends 4 cells ahead of the pre-crack's tip and the
    continuum stands for the strip beyond it. The walls that enter the band at each shift
    are relaxed at once (Relaxation), so the strip releases its far field's G per unit
    advance: 0.95 G on this tiny 14 x 4 strip with 2 resolved rows; 1.25 G without the
    relaxation, whose excess the band's end then gives up through the viscous steps
    (2026-12-25)."""
    settings = [*TREADMILL_AHEAD, f"mesh.cache_dir={tmp_path / 'meshes'}"]
    out = tmp_path / "ahead"
    proc = subprocess.run(
        softfoam("run", CASE, *set_args(*settings), "--out", str(out)),
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stderr
    level = json.loads((out / "summary.json").read_text())["levels"][0]
    assert level["status"] == "steady" and level["run_status"] == "reached_end"
    xs = [e["x"] for e in level["ruptures"] if abs(e["y"]) < 1e-9]
    np.testing.assert_allclose(np.diff(xs), PERIOD, rtol=1e-9)
    relaxation = level["treadmill"]["relaxation"]
    assert level["treadmill"]["shifts"] >= 3
    assert relaxation["shifts_relaxed"] == level["treadmill"]["shifts"]
    assert relaxation["failed"] == 0 and relaxation["residual_after_max"] < 1e-9
    assert level["G_released"] == pytest.approx(level["G"], rel=0.10)
