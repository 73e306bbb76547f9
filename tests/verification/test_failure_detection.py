"""Failure detection: each failure the integrator can see is counted,
listed under the level's solver.failures, logged, and (as solver.on_failure says) ends
the level as solver_failed with the reason instead of a silently wrong Gamma_0.

- phi rising (irreversibility broken: solver.irreversibility = false drops the bound);
- a state with NaN/inf (a failed step; dt_min then ends the level: not_converged);
- a pressure checkerboard: the indicator of model.PressureOscillation, checked on
  manufactured pressures and on the tiny strip, where P1P1 at K/mu = 1000 is flagged and
  MINI is not.

The tests marked mpi pass under `mpiexec -n 2 python -m mpi4py -m pytest -m mpi FILE`.
"""

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest
from conftest import STRETCH, set_args, softfoam, tiny_strip
from dolfinx import fem
from dolfinx import mesh as dmesh
from mpi4py import MPI

import softfoam_app  # noqa: F401  (imports dolfinx_solver, where present, before dolfinx)
from softfoam_app.geometry.cache import build_domain
from softfoam_app.models.base import PressureOscillation
from softfoam_app.models.foam import FoamModel
from softfoam_app.solve.integrator import FailureDetected, StepTooSmall, TimeIntegrator


def advance(case, prefix, steps=4):
    model = FoamModel(build_domain(case), case)
    integrator = TimeIntegrator(model, prefix=prefix)
    model.initial_state()
    t = 0.0
    for _ in range(steps):
        t, _ = integrator.advance(t, STRETCH, 10.0)
    return model, integrator


@pytest.mark.mpi
def test_healing_is_detected(tmp_path):
    # The initial phi = 1 - 1e-3 heals towards 1 wherever the solid is lightly loaded.
    case = tiny_strip(tmp_path, {"irreversibility": False, "on_failure": "warn"})
    _, integrator = advance(case, "fail_heal_warn_")
    stats = integrator.stats.as_dict()
    assert stats["max_healing"] > 1e-6
    assert stats["failures"]["phi_rising"]["count"] == stats["accepted_steps"]
    assert "irreversibility broken" in stats["failures"]["phi_rising"]["message"]

    case = tiny_strip(tmp_path, {"irreversibility": False})  # on_failure = stop
    with pytest.raises(FailureDetected, match="phi rose by"):
        advance(case, "fail_heal_stop_")


@pytest.mark.mpi
def test_irreversible_default_reports_nothing(tmp_path):
    _, integrator = advance(tiny_strip(tmp_path, {"elements": "MINI"}), "fail_clean_")
    stats = integrator.stats.as_dict()
    assert stats["max_healing"] == 0.0
    assert stats["failures"] == {}


@pytest.mark.mpi
def test_nonfinite_state_fails_the_step(tmp_path, monkeypatch):
    case = tiny_strip(tmp_path, {"dt_min": 1e-3})
    model = FoamModel(build_domain(case), case)
    integrator = TimeIntegrator(model, prefix="fail_nan_")
    model.initial_state()
    real_solve = integrator.problem.solve

    def poisoned():
        real_solve()
        model.w.x.array[model.phi_dofs[:3]] = np.nan  # SNES "converged" to garbage

    monkeypatch.setattr(integrator.problem, "solve", poisoned)
    with pytest.raises(StepTooSmall):
        integrator.advance(0.0, STRETCH, 10.0)
    stats = integrator.stats.as_dict()
    assert stats["accepted_steps"] == 0
    assert stats["rejected_nonfinite"] == stats["rejected_not_converged"] >= 2
    assert "not_converged" in stats["failures"]
    assert np.isfinite(model.w.x.array).all()  # the last good state is kept


def _unit_square_pressure(values):
    msh = dmesh.create_unit_square(MPI.COMM_WORLD, 16, 16)
    V = fem.functionspace(msh, ("Lagrange", 1))
    p = fem.Function(V)
    p.interpolate(values)
    return PressureOscillation(msh, p)()


@pytest.mark.mpi
def test_indicator_on_manufactured_pressures():
    smooth = _unit_square_pressure(lambda x: np.sin(2 * x[0]) + x[1] ** 2)
    # Nodal +-1 on alternate grid lines: the P1 gradient flips from element to element.
    spacing = 1 / 16
    checker = _unit_square_pressure(
        lambda x: np.cos(np.pi * np.rint(x[0] / spacing)) * np.cos(np.pi * np.rint(x[1] / spacing))
    )
    both = _unit_square_pressure(
        lambda x: (
            np.sin(2 * x[0])
            + 0.5
            * np.cos(np.pi * np.rint(x[0] / spacing))
            * np.cos(np.pi * np.rint(x[1] / spacing))
        )
    )
    faint = _unit_square_pressure(
        lambda x: (
            np.sin(2 * x[0])
            + 0.05
            * np.cos(np.pi * np.rint(x[0] / spacing))
            * np.cos(np.pi * np.rint(x[1] / spacing))
        )
    )
    constant = _unit_square_pressure(lambda x: 3.0 + 0 * x[0])
    # Measured: 0.018, 1.70, 1.70, 1.35 (a 5 % checkerboard still reads above the bound 1).
    assert smooth < 0.05
    assert checker > 1.5
    assert both > 1.5
    assert faint > 1.0
    assert constant == 0.0
    assert 0.0 <= checker <= 4.0


@pytest.mark.mpi
def test_checkerboard_p1p1_flagged_mini_not(tmp_path):
    """On a tiny strip (h = 1 r) at K/mu = 1000: P1P1 above the bound, MINI below."""
    values = {}
    for name, solver in (
        ("P1P1", {}),
        ("MINI", {"elements": "MINI"}),
        ("stabilised", {"pressure_stabilisation": 0.5}),
    ):
        case = tiny_strip(tmp_path, {**solver, "on_failure": "warn"})
        _, integrator = advance(case, f"fail_cb_{name}_", steps=3)
        values[name] = integrator.stats.max_pressure_oscillation
        bound = case.solver.checkerboard_bound
        assert ("pressure_checkerboard" in integrator.stats.failures) == (values[name] > bound)
    print(values)
    assert values["P1P1"] > 1.0 > 0.8 > values["MINI"]
    assert values["stabilised"] < 1.0
    # strict: the checkerboard ends the level; stop (the default) only warns.
    with pytest.raises(FailureDetected, match="pressure oscillation"):
        advance(tiny_strip(tmp_path, {"on_failure": "strict"}), "fail_cb_strict_", steps=2)
    advance(tiny_strip(tmp_path, {}), "fail_cb_stop_", steps=2)


def test_cli_level_reports_the_failure(tmp_path):
    """End to end: the level stops as solver_failed with the reason in summary.json."""
    case = Path(__file__).parents[1] / "cases" / "tiny_strip.yaml"
    out = tmp_path / "res"
    sets = set_args(
        f"mesh.cache_dir={tmp_path / 'meshes'}",
        "output.fields=false",
        "loading.hold_stretches=[2.3]",
        "solver.irreversibility=false",
    )
    cmd = softfoam("run", case, "--out", out, *sets)
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert proc.returncode != 0, proc.stderr  # the run is incomplete: a non-zero exit
    assert "irreversibility broken" in proc.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "incomplete" and summary["gamma_0"] is None
    level = summary["levels"][0]
    assert level["run_status"] == "solver_failed"
    assert "phi rose by" in level["message"]
    assert level["solver"]["failures"]["phi_rising"]["count"] == 1
    assert level["status"] != "steady"


@pytest.mark.mpi
@pytest.mark.parametrize("active_set", ["reduced", "reduced_kept"])
def test_a_factorisation_short_of_working_space_is_redone_with_more(tmp_path, active_set):
    # A negative ICNTL(14) gives MUMPS less working space than its own estimate: the DN
    # gel's incompressible u-p system then runs out of it (MUMPS error -9), as the shipped
    # DN strip did at steps of 1e-4 and below with the default 20 %. The step is redone at
    # the same size with the percentage raised, not cut down until dt_min ends the level.
    from petsc4py import PETSc

    from softfoam_app.case.loading import load_case
    from softfoam_app.models.dn_gel import DNGelModel

    dn_case = Path(__file__).parents[1] / "cases" / "tiny_dn_strip.yaml"
    overrides = [f"mesh.cache_dir={tmp_path}", "output.fields=false"]
    # reduced_kept analyses its kept matrix again with the new space (a kept analysis
    # would keep the old one).
    short = [*overrides, "material.pressure_law=degrading", f"solver.active_set={active_set}"]
    case = load_case(dn_case, [*short, "solver.petsc_options={mat_mumps_icntl_14: -90}"])
    model = DNGelModel(build_domain(case), case)
    integrator = TimeIntegrator(model, prefix="fail_workspace_")
    model.initial_state()
    t, dt = integrator.advance(0.0, 1.25, 10.0)
    attempts = integrator.attempts
    assert attempts["converged"][:2] == [0, 1]
    assert attempts["dt"][0] == attempts["dt"][1] == dt
    assert integrator.stats.rejected_failed == 1  # the short attempt, logged and counted
    assert integrator.stats.as_dict()["mumps_workspace_percent"] == 40
    assert PETSc.Options().getInt("fail_workspace_mat_mumps_icntl_14") == 40
    # A later run with the same prefix that does not ask for it starts from MUMPS's default.
    TimeIntegrator(DNGelModel(build_domain(case), load_case(dn_case, short)), "fail_workspace_")
    assert not PETSc.Options().hasName("fail_workspace_mat_mumps_icntl_14")
