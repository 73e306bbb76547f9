"""`softfoam run` on a tiny case, end to end, through the installed entry point."""

import json
import subprocess
from pathlib import Path

import h5py
import pytest
import yaml
from conftest import set_args, softfoam

CASE = Path(__file__).parents[1] / "cases" / "tiny_strip.yaml"


@pytest.fixture(scope="module")
def finished_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    cmd = softfoam("run", CASE, "--out", out / "res", *set_args(f"mesh.cache_dir={out / 'meshes'}"))
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    return out, proc


def test_summary_has_the_headline_and_every_level(finished_run):
    out, proc = finished_run
    summary = json.loads((out / "res" / "summary.json").read_text())
    assert summary["status"] == "done"
    assert summary["ranks"] == 1
    assert summary["mesh"]["cells"] > 0 and summary["mesh"]["dofs"] > summary["mesh"]["cells"]
    assert set(summary["versions"]) >= {"softfoam", "dolfinx", "petsc"}
    statuses = [lv["status"] for lv in summary["levels"]]
    assert statuses == ["arrested", "steady", "steady"]
    arrested = summary["levels"][0]
    assert "v" not in arrested and arrested["stretch"] not in summary["fit"]["levels_used"]
    # Gamma_0 of this coarse mesh lies above the exact bulk value (the tip excess), and
    # G rises with v.
    assert 1.0 < summary["gamma_0"] / summary["gamma_bulk_analytic"] < 1.6
    assert summary["gamma_0_stderr"] is None  # two steady levels: no uncertainty claimed
    assert summary["slope"] > 0
    for level in summary["levels"][1:]:
        assert level["solver"]["accepted_steps"] > 10
        assert level["velocity_fit"]["points"] >= 5
    assert "Gamma_0" in proc.stderr


def test_energy_released_by_the_strip_is_W_H(finished_run):
    # In a steady run under fixed grips the strain energy falls by G per unit advance, so
    # the measured release checks G = W_eff H independently (3 % short here: this strip is
    # only 2.5 heights long, so the far field ahead of the tip is not quite uniform).
    out, _ = finished_run
    summary = json.loads((out / "res" / "summary.json").read_text())
    for level in summary["levels"][1:]:
        assert level["G_released"] == pytest.approx(level["G"], rel=0.05)
        assert level["G_released_stderr"] < 0.01 * level["G"]
    assert "G_released" not in summary["levels"][0]  # arrested: nothing is released
    # what the strip stores ahead of its crack at the end of each ramp: the closed form's
    # W_eff H, within what the pre-crack's field leaves in the window (0.5 % on the shipped strip)
    for level in summary["levels"]:
        assert level["G_far_field"] == pytest.approx(level["G"], rel=0.01)
        assert "far_field_mismatch" not in level


def test_resolved_case_reloads_to_the_same_case(finished_run):
    from softfoam_app.case.loading import case_from_dict

    out, _ = finished_run
    resolved = yaml.safe_load((out / "res" / "case.resolved.yaml").read_text())
    summary = json.loads((out / "res" / "summary.json").read_text())
    assert case_from_dict(resolved).model_dump(mode="json") == summary["case"]


def test_fields_are_written_for_paraview(finished_run):
    out, _ = finished_run
    level = out / "res" / "level_02"
    assert (level / "fields.xdmf").exists()
    with h5py.File(level / "fields.h5") as f:
        assert set(f["Function"]) == {"u", "p", "phi", "W_over_Wc"}
        times = sorted(f["Function/phi"])
        assert len(times) >= 2
        phi_end = f[f"Function/phi/{times[-1]}"][...]
        assert phi_end.min() < 0.05 and phi_end.max() <= 1.0
    history = (level / "history.csv").read_text().splitlines()
    assert history[0] == "t,tip,crack_energy,strain_energy,viscous_dissipation,kinetic_dissipation"


def test_a_level_that_cannot_go_on_stops_cleanly_with_results(tmp_path):
    from softfoam_app.cli import main

    out = tmp_path / "res"
    code = main(
        [
            "run",
            str(CASE),
            "--out",
            str(out),
            "--quiet",
            "--set",
            f"mesh.cache_dir={tmp_path / 'meshes'}",
            "--set",
            "loading.hold_stretches=[2.6]",
            # Two Newton iterations can never converge a step: cut back to dt_min.
            "--set",
            "solver.max_iterations=2",
            "--set",
            "solver.target_iterations=1",
            "--set",
            "solver.dt_min=1e-3",
            "--set",
            "solver.dt_initial=0.01",
        ]
    )
    assert code == 3
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "incomplete"
    assert "hold_stretches=[2.6]" in summary["message"]
    assert "stretch 2.6: time step fell below dt_min" in summary["message"]  # the reason
    level = summary["levels"][0]
    assert level["run_status"] == "solver_failed" and "dt_min" in level["message"]
    assert level["solver"]["rejected_not_converged"] >= 2  # 0.01 -> 0.0025 -> below 1e-3
    assert (out / "level_00" / "history.csv").exists()
    assert (out / "level_00" / "fields.xdmf").exists()


def test_report_prints_the_level_table(finished_run, capsys):
    from softfoam_app.cli import main

    out, _ = finished_run
    assert main(["report", str(out / "res")]) == 0
    text = capsys.readouterr().out
    assert "arrested" in text and "Gamma_0 = " in text
    assert main(["report", str(out / "missing")]) == 2
