"""A run stopped by SIGTERM or SIGINT and resumed ends as an uninterrupted run does.

The signals are real: `softfoam run` runs as a child process and is signalled while its
second hold level runs.
"""

import json
import signal
import subprocess
import time
from pathlib import Path

import h5py
import numpy as np
import pytest
from conftest import set_args, softfoam

CASE = Path(__file__).parents[1] / "cases" / "tiny_strip.yaml"
# BDF2 and the local-error control carry the most state across a restart: the last
# accepted step's rate and size (both read by the next step), beside the step size and cap.
SOLVER = ["solver.time_scheme=bdf2", "solver.error_tolerance=0.01"]


def _command(tmp: Path, *extra: str) -> list[str]:
    return softfoam("run", CASE, *set_args(f"mesh.cache_dir={tmp / 'meshes'}", *SOLVER), *extra)


def _interrupted(tmp: Path, out: Path, sig: int) -> subprocess.CompletedProcess:
    """Start a run and send sig once its second level has started and run a while."""
    proc = subprocess.Popen(_command(tmp, "--out", str(out)), stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 300
    while not (out / "level_01" / "fields.xdmf").exists():
        assert proc.poll() is None, proc.stderr.read()
        assert time.monotonic() < deadline
        time.sleep(0.05)
    time.sleep(1.0)
    assert proc.poll() is None, "the run finished before it could be interrupted"
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=300)
    return subprocess.CompletedProcess(proc.args, proc.returncode, "", err)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("restart")
    proc = subprocess.run(
        _command(tmp, "--out", str(tmp / "ref")), capture_output=True, text=True, timeout=600
    )
    assert proc.returncode == 0, proc.stderr
    return tmp, json.loads((tmp / "ref" / "summary.json").read_text())


def _xdmf_times(path: Path) -> list[float]:
    import xml.etree.ElementTree as ET

    grids = ET.parse(path).getroot().iter("Time")
    return [float(g.get("Value")) for g in grids]


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_stopped_and_resumed_run_matches_uninterrupted(reference, sig):
    tmp, ref = reference
    out = tmp / f"stopped_{sig.name}"
    stopped = _interrupted(tmp, out, sig)
    assert stopped.returncode == 128 + sig, stopped.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "interrupted"
    assert len(summary["levels"]) == 1  # level 0 finished, level 1 stopped part-way
    assert "--resume" in summary["resume_command"]
    assert f"--resume {out}" in stopped.stderr
    with h5py.File(out / "level_01" / "checkpoint.h5") as f:  # readable with h5py alone
        state = json.loads(f.attrs["state"])
        assert f["functions/w/values"].shape[0] == f["functions/w/keys"].shape[0] > 0
    assert 0 < state["t"] < ref["levels"][1]["end_time"]

    resumed = subprocess.run(
        _command(tmp, "--resume", str(out)), capture_output=True, text=True, timeout=600
    )
    assert resumed.returncode == 0, resumed.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "done"
    assert summary["resumes"] == [{"level": 1, "t": state["t"]}]
    assert summary["gamma_0"] == pytest.approx(ref["gamma_0"], rel=1e-9)
    for level, expected in zip(summary["levels"], ref["levels"]):
        assert level["status"] == expected["status"]
        assert level["solver"]["accepted_steps"] == expected["solver"]["accepted_steps"]
        if "v" in expected:
            assert level["v"] == pytest.approx(expected["v"], rel=1e-9)
    history = np.loadtxt(out / "level_01" / "history.csv", delimiter=",", skiprows=1)
    expected = np.loadtxt(tmp / "ref" / "level_01" / "history.csv", delimiter=",", skiprows=1)
    np.testing.assert_allclose(history, expected, rtol=1e-9, atol=1e-12)
    # Every step tried, the ones before the checkpoint read back from steps.csv.
    steps = np.loadtxt(out / "level_01" / "steps.csv", delimiter=",", skiprows=1)
    expected = np.loadtxt(tmp / "ref" / "level_01" / "steps.csv", delimiter=",", skiprows=1)
    np.testing.assert_allclose(steps, expected, rtol=1e-9, atol=1e-12)
    solver = ref["levels"][1]["solver"]  # the log adds up to the level's statistics
    assert int(steps[:, 2].sum()) == solver["accepted_steps"] == len(history) - 1
    assert int((steps[:, 2] == 0).sum()) == solver["rejected_steps"]
    assert int(steps[:, 4].sum()) == solver["newton_iterations"]
    np.testing.assert_allclose(
        steps[steps[:, 2] == 1, 0] + steps[steps[:, 2] == 1, 1], history[1:, 0], rtol=1e-12
    )  # accepted steps end at history's t
    # One time series, nothing written twice or lost, every dataset readable.
    times = _xdmf_times(out / "level_01" / "fields.xdmf")
    assert times == _xdmf_times(tmp / "ref" / "level_01" / "fields.xdmf")
    with h5py.File(out / "level_01" / "fields.h5") as f:
        assert len(f["Function/phi"]) == len(set(times))
        assert all(np.isfinite(f["Function/phi"][k][()]).all() for k in f["Function/phi"])
    assert not (out / "level_01" / "checkpoint.h5").exists()  # spent once the level is done
    assert not list(out.rglob("*.tmp"))


def test_resume_refuses_another_case_before_meshing(reference):
    tmp, _ = reference
    proc = subprocess.run(
        _command(tmp, "--resume", str(tmp / "ref"), "--set", "loading.ramp_time=0.7"),
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2
    assert "loading.ramp_time" in proc.stderr and "differs" in proc.stderr


def test_resume_of_a_finished_run_does_nothing(reference):
    tmp, ref = reference
    before = (tmp / "ref" / "summary.json").read_text()
    proc = subprocess.run(
        _command(tmp, "--resume", str(tmp / "ref")), capture_output=True, text=True, timeout=120
    )
    assert proc.returncode == 0, proc.stderr
    assert "complete already" in proc.stderr
    assert (tmp / "ref" / "summary.json").read_text() == before


def test_resume_of_a_folder_without_a_run(tmp_path):
    proc = subprocess.run(
        _command(tmp_path, "--resume", str(tmp_path / "nothing")),
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2
    assert "not a results folder" in proc.stderr


def test_levels_appended_to_a_finished_run_run_alone(reference):
    """--resume with hold levels appended keeps the finished levels as they were and runs
    only the new one, which equals the same level run on its own (levels are independent)."""
    import shutil

    from softfoam_app.case.loading import load_case
    from softfoam_app.io import restart

    tmp, ref = reference
    out = tmp / "extended"
    shutil.copytree(tmp / "ref", out)
    levels = "loading.hold_stretches=[1.8,2.3,2.6,2.8]"
    case = load_case(str(CASE), [f"mesh.cache_dir={tmp / 'meshes'}", *SOLVER, levels])
    assert restart.only_levels_added(out, case)
    assert not restart.only_levels_added(
        tmp / "ref", load_case(str(CASE), [f"mesh.cache_dir={tmp / 'meshes'}", *SOLVER])
    )
    proc = subprocess.run(
        _command(tmp, "--resume", str(out), "--set", levels),
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stderr
    assert "running the 1 added" in proc.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["levels"][:3] == ref["levels"]
    assert summary["case"]["loading"]["hold_stretches"] == [1.8, 2.3, 2.6, 2.8]
    assert summary["fit"]["levels_used"] == [*ref["fit"]["levels_used"], 2.8]
    alone = subprocess.run(
        _command(tmp, "--out", str(tmp / "alone"), "--set", "loading.hold_stretches=[2.8]"),
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert alone.returncode == 0, alone.stderr
    single = json.loads((tmp / "alone" / "summary.json").read_text())["levels"][0]
    added = summary["levels"][3]
    assert added["folder"] == "level_03"
    assert added["solver"]["accepted_steps"] == single["solver"]["accepted_steps"]
    for key in ("G", "v", "band_energy", "final_tip", "end_time"):
        if key in single:
            assert added[key] == pytest.approx(single[key], rel=1e-9), key


@pytest.mark.parametrize(
    "levels, why",
    [
        ("loading.hold_stretches=[1.8,2.6,2.3,2.8]", "only be appended"),
        ("loading.hold_stretches=[1.8,2.3]", "only be appended"),
    ],
)
def test_resume_refuses_changed_hold_levels(reference, levels, why):
    tmp, _ = reference
    proc = subprocess.run(
        _command(tmp, "--resume", str(tmp / "ref"), "--set", levels),
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2, proc.stderr
    assert why in proc.stderr
