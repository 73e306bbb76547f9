"""Misuse that once crashed, hung or corrupted a run: each gives one line and its exit code.

Exit codes (docs/errors.md): 2 bad input, 4 the environment failed. Everything runs in
process through softfoam_app.cli.main and is refused before any meshing, except where a
test says otherwise.
"""

from __future__ import annotations

import errno
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from conftest import TINY_STRIP
from mpi4py import MPI

from softfoam_app import errors
from softfoam_app.case.defaults import describe_defaults
from softfoam_app.case.loading import case_from_dict, load_case
from softfoam_app.cli import main
from softfoam_app.io import checkpoint, results

ROOT = Path(__file__).parents[2]


def _run(argv: list[str], capsys) -> tuple[int, str]:
    code = main([str(a) for a in argv])
    captured = capsys.readouterr()
    return code, captured.err + captured.out


def _one_error(text: str) -> str:
    """The one error line of text (warnings and progress aside), never a traceback."""
    assert "Traceback" not in text, text
    lines = [line for line in text.splitlines() if line.startswith("softfoam: error: ")]
    assert len(lines) == 1, text
    return lines[0]


def _tree(root: Path) -> list[str]:
    return sorted(str(p.relative_to(root)) for p in root.rglob("*"))


@pytest.fixture
def work(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


def _tiny(work: Path, *sets: str) -> list[str]:
    """A --set list for the tiny strip with its mesh cache in work."""
    return [a for item in [f"mesh.cache_dir={work / 'meshes'}", *sets] for a in ("--set", item)]


# ---------------------------------------------------------------------------- exit codes
def test_the_errors_page_names_every_exit_code_and_error():
    page = (ROOT / "docs" / "errors.md").read_text()
    for code in ("0", "2", "3", "4", "128 + N", "130"):
        assert f"| {code} |" in page, code
    kinds = [
        c
        for c in vars(errors).values()
        if isinstance(c, type) and issubclass(c, errors.SoftfoamError)
    ]
    for kind in kinds:
        assert f"`{kind.__name__}`" in page, kind.__name__
        assert f"| {kind.exit_code} |" in page
    assert errors.EnvironmentFailure.exit_code == 4 and errors.CaseError.exit_code == 2


def test_os_errors_are_sorted_into_bad_input_and_environment():
    full = errors.from_os_error(OSError(errno.ENOSPC, "No space left on device"), "cannot x")
    assert isinstance(full, errors.EnvironmentFailure) and full.exit_code == 4
    assert str(full).startswith("cannot x: No space left on device")
    for number in (errno.EACCES, errno.ENOTDIR, errno.EISDIR, errno.ENAMETOOLONG, errno.EROFS):
        assert errors.from_os_error(OSError(number, os.strerror(number)), "x").exit_code == 2


def test_validate_exits_2_on_a_bad_case(work, capsys):
    code, text = _run(["validate", TINY_STRIP, "--set", "loading.ramp_time=-1"], capsys)
    assert code == 2
    assert "loading.ramp_time" in _one_error(text)


def test_an_os_error_of_a_run_is_one_line_and_exit_4(work, capsys, monkeypatch):
    import softfoam_app.runner as runner

    def disk_full(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device", str(work / "x.h5"))

    monkeypatch.setattr(runner, "run_case", disk_full)
    code, text = _run(["run", TINY_STRIP, *_tiny(work)], capsys)
    assert code == 4
    assert "x.h5: No space left on device" in _one_error(text)


def test_an_unexpected_error_is_one_line_and_a_second_signal_exits_130(work, capsys, monkeypatch):
    import softfoam_app.runner as runner

    def bug(*args, **kwargs):
        raise RuntimeError("boom\nsecond line")

    monkeypatch.setattr(runner, "run_case", bug)
    code, text = _run(["run", TINY_STRIP, *_tiny(work)], capsys)
    assert code == 1 and "RuntimeError: boom" in _one_error(text)
    assert "SOFTFOAM_TRACEBACK=1" in text

    def second_signal(*args, **kwargs):  # as PETSc reports a Ctrl-C inside its callback
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as exc:
            raise RuntimeError("error code 101") from exc

    monkeypatch.setattr(runner, "run_case", second_signal)
    code, text = _run(["run", TINY_STRIP, *_tiny(work)], capsys)
    assert code == 130 and "second signal" in _one_error(text)


# ---------------------------------------------------------------------------- item 1
def _strip_mesh(folder: Path) -> Path:
    """The tiny strip meshed by the project's generator, as a .vtu (meshio)."""
    import gmsh
    import meshio

    from softfoam_app.geometry import bulk_strip

    case = load_case(TINY_STRIP)
    gmsh.initialize(interruptible=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add("strip")
        bulk_strip.generate(gmsh, case.geometry, case.mesh)
        gmsh.write(str(folder / "strip.msh"))
    finally:
        gmsh.finalize()
    meshio.write(folder / "strip.vtu", meshio.read(folder / "strip.msh"))
    return folder / "strip.vtu"


def test_a_degenerate_triangle_is_refused_by_validate_and_run(work, capsys):
    import meshio

    mesh = meshio.read(_strip_mesh(work))
    block = next(b for b in mesh.cells if b.type == "triangle")
    block.data[0, 2] = block.data[0, 1]  # a vertex repeated
    meshio.write(work / "bad.vtu", mesh)
    case = work / "bad.yaml"
    data = yaml.safe_load(TINY_STRIP.read_text())
    data["geometry"] = {
        "kind": "mesh_file",
        "path": "bad.vtu",
        "height": 8.0,
        "length": 20.0,
        "precrack_length": 4.0,
        "half_model": False,
        "cell_data": "gmsh:physical",
        "markers": {"top": 3, "right": 2, "precrack": 6, "bottom": 5},
    }
    case.write_text(yaml.safe_dump(data))
    code, text = _run(["validate", case, *_tiny(work)], capsys)
    line = _one_error(text)
    if "degenerate" not in line:  # the markers of this generator: read them off the file
        pytest.fail(line)
    assert code == 2 and "triangle 1" in line
    code, text = _run(["run", case, "--out", work / "out", *_tiny(work)], capsys)
    assert code == 2 and "degenerate" in _one_error(text)
    assert not list((work / "meshes").glob("*.msh")), "a bad mesh stayed in the cache"


# ---------------------------------------------------------------------------- items 2, 9
_HOLD = """
import sys, time
from pathlib import Path
from mpi4py import MPI
from softfoam_app.io.results import locked_folder
with locked_folder(Path(sys.argv[1]), MPI.COMM_SELF):
    print("held", flush=True)
    time.sleep(60)
"""


def test_a_folder_in_use_by_another_run_is_refused(work, capsys):
    out = work / "out"
    holder = subprocess.Popen(
        [sys.executable, "-c", _HOLD, str(out)], stdout=subprocess.PIPE, text=True
    )
    try:
        assert holder.stdout.readline().strip() == "held"
        code, text = _run(["run", TINY_STRIP, "--out", out, *_tiny(work)], capsys)
        assert code == 2
        line = _one_error(text)
        assert "in use by another softfoam run" in line and f"pid {holder.pid}" in line
        assert _tree(out) == [results.LOCK]  # nothing written beside the other run's files
        code, text = _run(["run", TINY_STRIP, "--resume", out, *_tiny(work)], capsys)
        assert code == 2 and "in use" in _one_error(text)
    finally:
        holder.kill()
        holder.wait()
    with results.locked_folder(out, MPI.COMM_SELF):  # released with its process
        pass


def test_a_sweep_folder_in_use_is_refused(work, capsys):
    sweep = work / "s.yaml"
    sweep.write_text(
        f"base: {TINY_STRIP}\nvary: {{loading.ramp_time: [0.4, 0.5]}}\n"
        f"set: {{mesh.cache_dir: {work / 'meshes'}}}\n"
    )
    with results.locked_folder(work / "sw", MPI.COMM_SELF):
        code, text = _run(["sweep", sweep, "--out", work / "sw"], capsys)
    assert code == 2 and "sweep folder" in _one_error(text) and "in use" in text


def test_run_refuses_another_cases_results_folder(work, capsys):
    out = work / "out"
    other = load_case(TINY_STRIP, ["loading.ramp_time=0.7"])
    results.prepare_folder(out, other.model_dump(mode="json"), MPI.COMM_SELF)
    (out / "level_00").mkdir()
    (out / "summary.json").write_text("{}")
    before = {p: p.read_bytes() for p in out.rglob("*") if p.is_file()}
    code, text = _run(["run", TINY_STRIP, "--out", out, *_tiny(work)], capsys)
    assert code == 2
    line = _one_error(text)
    assert "holds the results of another case" in line and "loading.ramp_time" in line
    assert {
        p: p.read_bytes() for p in out.rglob("*") if p.is_file() and p.name != results.LOCK
    } == {p: b for p, b in before.items()}


def test_a_rerun_of_the_same_case_replaces_the_earlier_run(tmp_path):
    out = tmp_path / "out"
    dump = load_case(TINY_STRIP).model_dump(mode="json")
    results.prepare_folder(out, dump, MPI.COMM_SELF)
    for name in ("level_00", "level_07", "figures"):
        (out / name).mkdir()
        (out / name / "x").write_text("old")
    (out / "summary.json").write_text("{}")
    (out / "notes.txt").write_text("mine")
    results.prepare_folder(out, dump, MPI.COMM_SELF, fresh=True)
    assert _tree(out) == ["case.resolved.yaml", "notes.txt"]


# ---------------------------------------------------------------------------- item 3
def test_field_interval_below_dt_min_is_refused(work, capsys):
    code, text = _run(["validate", TINY_STRIP, "--set", "output.field_interval=1e-9"], capsys)
    assert code == 2 and "output.field_interval" in _one_error(text)
    code, text = _run(["validate", TINY_STRIP, "--set", "output.field_interval=1e-4"], capsys)
    assert code == 2 and "field writes" in _one_error(text)
    code, text = _run(
        [
            "validate",
            TINY_STRIP,
            "--set",
            "output.field_interval=1e-9",
            "--set",
            "output.fields=false",
        ],
        capsys,
    )
    assert code == 0, text


# ---------------------------------------------------------------------------- item 4
def test_a_full_disk_leaves_the_earlier_summary_and_no_temporary_file(tmp_path, monkeypatch):
    path = tmp_path / "summary.json"
    results.write_json_atomic(path, {"a": 1}, MPI.COMM_SELF)
    real_open = open

    def full_open(name, mode="r", *args, **kwargs):
        handle = real_open(name, mode, *args, **kwargs)
        if "w" in mode:
            handle.close()
            raise OSError(errno.ENOSPC, "No space left on device", str(name))
        return handle

    monkeypatch.setattr("builtins.open", full_open)
    with pytest.raises(errors.EnvironmentFailure) as info:
        results.write_json_atomic(path, {"a": 2}, MPI.COMM_SELF)
    monkeypatch.undo()
    assert info.value.exit_code == 4 and "No space left" in str(info.value)
    assert json.loads(path.read_text()) == {"a": 1}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["summary.json"]


def test_a_checkpoint_is_not_started_on_a_full_disk(tmp_path, monkeypatch):
    import numpy as np

    class Usage:
        free = 1000

    monkeypatch.setattr(checkpoint.shutil, "disk_usage", lambda path: Usage)
    gathered = {"w": (np.zeros((10, 3)), np.zeros(10))}
    with pytest.raises(errors.EnvironmentFailure, match="the disk is full"):
        checkpoint._write(tmp_path / "checkpoint.h5", gathered, {"t": 0.0})
    assert list(tmp_path.iterdir()) == []


# ---------------------------------------------------------------------------- item 5
def test_output_paths_that_cannot_work(work, capsys):
    (work / "afile").write_text("x")
    (work / "adir").mkdir()
    long = "x" * 300
    cases = [
        (["run", TINY_STRIP, "--out", "afile"], "is a file, not a folder"),
        (["run", TINY_STRIP, "--out", "afile/sub"], "Not a directory"),
        (["run", TINY_STRIP, "--out", long], "more than the 255"),
        (["run", TINY_STRIP, "--out", work / "o", "--log-file", "adir"], "is a folder"),
        (["run", TINY_STRIP, "--out", work / "o", "--log-file", "afile/x.log"], "cannot open"),
        (["run", TINY_STRIP, "--out", work / "o", "--log-file", TINY_STRIP], "is the input file"),
    ]
    for argv, expect in cases:
        code, text = _run([*argv, *_tiny(work)], capsys)
        assert code == 2, (argv, text)
        assert expect in _one_error(text), (argv, text)
    assert TINY_STRIP.read_text().startswith("# A small bulk strip")
    assert not (work / "o").exists() and not (work / long[:255]).exists()


def test_a_nul_byte_in_output_directory(work, capsys):
    case = work / "nul.yaml"
    case.write_text(TINY_STRIP.read_text().replace("output:\n", 'output:\n  directory: "r\\0s"\n'))
    code, text = _run(["run", case, *_tiny(work)], capsys)
    assert code == 2 and "output.directory: a path cannot contain a NUL byte" in _one_error(text)


def test_a_sweep_whose_out_is_a_file(work, capsys):
    (work / "taken").write_text("x")
    sweep = work / "s.yaml"
    sweep.write_text(f"base: {TINY_STRIP}\nvary: {{loading.ramp_time: [0.4, 0.5]}}\n")
    code, text = _run(["sweep", sweep, "--out", "taken"], capsys)
    assert code == 2 and "is a file, not a folder" in _one_error(text)


def _read_only(folder: Path) -> str | None:
    """Make folder read-only for this process; None, or why it cannot be done here."""
    folder.mkdir()
    if os.geteuid() != 0:
        folder.chmod(0o555)
        return None
    for args in (
        ["mount", "--bind", str(folder), str(folder)],
        ["mount", "-o", "remount,bind,ro", str(folder)],
    ):
        proc = subprocess.run(args, capture_output=True, text=True)
        if proc.returncode:
            return f"root ignores permissions and {' '.join(args[:2])} failed: {proc.stderr}"
    return None


def test_a_read_only_results_folder(work, capsys):
    folder = work / "ro"
    why = _read_only(folder)
    if why:
        pytest.skip(why)
    try:
        code, text = _run(["run", TINY_STRIP, "--out", folder / "run", *_tiny(work)], capsys)
        assert code == 2, text
        assert "Read-only file system" in _one_error(text) or "permission" in text
        code, text = _run(
            ["run", TINY_STRIP, "--out", work / "o", "--log-file", folder / "l.log", *_tiny(work)],
            capsys,
        )
        assert code == 2 and "--log-file" in _one_error(text)
    finally:
        if os.geteuid() == 0:
            subprocess.run(["umount", str(folder)], capture_output=True)


# ---------------------------------------------------------------------------- item 6
def test_a_nul_byte_in_a_case_file(work, capsys):
    case = work / "nul.yaml"
    case.write_bytes(b"name: x\ngeometry: {kind: bulk_strip}\x00\n")
    code, text = _run(["validate", case], capsys)
    assert code == 2 and "nul.yaml: YAML syntax error" in _one_error(text)


def test_a_number_of_thousands_of_digits(work, capsys):
    case = work / "big.yaml"
    case.write_text(TINY_STRIP.read_text().replace("length: 20.0", "length: " + "9" * 5000))
    code, text = _run(["validate", case], capsys)
    assert code == 2 and "thousands of digits" in _one_error(text)
    code, text = _run(["validate", TINY_STRIP, "--set", "loading.max_time=" + "9" * 5000], capsys)
    line = _one_error(text)
    assert code == 2 and "loading.max_time" in line and "thousands of digits" in line
    assert len(line) < 400


# ---------------------------------------------------------------------------- item 7
def test_resume_of_a_damaged_case_resolved_yaml(work, capsys):
    out = work / "out"
    out.mkdir()
    for garbage in ("{[: not yaml", "just a string\n", "\x00"):
        (out / "case.resolved.yaml").write_text(garbage)
        code, text = _run(["run", TINY_STRIP, "--resume", out, *_tiny(work)], capsys)
        line = _one_error(text)
        assert code == 2 and "case.resolved.yaml is damaged" in line, line
        assert "cannot be resumed" in line and "--out" in line


def test_resume_of_a_damaged_summary(work, capsys):
    out = work / "out"
    case = load_case(TINY_STRIP, [f"mesh.cache_dir={work / 'meshes'}"])
    results.prepare_folder(out, case.model_dump(mode="json"), MPI.COMM_SELF)
    (out / "summary.json").write_text('{"levels": [')
    code, text = _run(["run", TINY_STRIP, "--resume", out, *_tiny(work)], capsys)
    assert code == 2 and "summary.json is damaged" in _one_error(text)


def test_a_truncated_checkpoint_is_set_aside(tmp_path):
    import h5py
    import numpy as np

    from softfoam_app import runner

    path = tmp_path / "checkpoint.h5"
    with h5py.File(path, "w") as f:
        f.attrs["state"] = json.dumps({"t": 1.0})
        f["functions/w/keys"] = np.zeros((1000, 3))
        f["functions/w/values"] = np.zeros(1000)
    assert checkpoint.readable(path) is None
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    assert checkpoint.readable(path)
    with pytest.raises(errors.DamagedResults, match="the checkpoint is damaged"):
        checkpoint.load(path, {}, MPI.COMM_SELF)
    assert runner._usable_checkpoint(path, 0, MPI.COMM_SELF) is False
    assert not path.exists()  # the level runs again from its start


# ---------------------------------------------------------------------------- item 8
def test_a_snes_type_without_bounds(work, capsys):
    code, text = _run(
        ["validate", TINY_STRIP, "--set", "solver.petsc_options={snes_type: newtonls}"], capsys
    )
    line = _one_error(text)
    assert code == 2 and "solver.petsc_options" in line and "vinewtonrsls" in line
    code, text = _run(
        ["validate", TINY_STRIP, "--set", "solver.petsc_options={snes_type: vinewtonssls}"], capsys
    )
    assert code == 0, text


# ---------------------------------------------------------------------------- item 10
@pytest.mark.parametrize(
    "setting, key",
    [
        ("loading.stop_before_end=30", "loading.stop_before_end"),
        ("loading.hold_stretches=[1e6]", "loading.hold_stretches.0"),
        ("material.shear_modulus=true", "material.shear_modulus"),
        ("loading.hold_stretches=[2.0, false]", "loading.hold_stretches"),
        ("material.scatter={relative_std: 5}", "material.scatter.relative_std"),
    ],
)
def test_nonsense_values_are_refused(setting, key, work, capsys):
    code, text = _run(["validate", TINY_STRIP, "--set", setting], capsys)
    assert code == 2
    assert f": {key}: " in _one_error(text)


def test_a_sweep_point_that_sets_a_key_twice(work, capsys):
    sweep = work / "s.yaml"
    sweep.write_text(
        f"base: {TINY_STRIP}\npoints:\n  - {{mesh.size_band: 0.5, mesh: {{size_band: 0.4}}}}\n"
    )
    code, text = _run(["sweep", sweep, "--dry-run"], capsys)
    line = _one_error(text)
    assert code == 2 and "point 1: mesh.size_band and mesh both set mesh.size_band" in line
    assert not (work / "results").exists()


def test_defaults_print_a_valid_case():
    data = yaml.safe_load(describe_defaults())
    data["geometry"]["kind"] = data["geometry"].get("kind") or "bulk_strip"
    case = case_from_dict(data)
    assert case.loading.hold_stretches == [1.8, 1.9, 2.0]


def test_defaults_list_the_steady_keys_commented_out():
    from softfoam_app.case.steady import Steady

    text = describe_defaults()
    assert yaml.safe_load(text)["steady"] is None
    lines = text.splitlines()
    start = next(k for k, line in enumerate(lines) if line.startswith("steady: null"))
    commented = [line[2:] for line in lines[start + 1 :] if line.startswith("# ")]
    section = yaml.safe_load("\n".join(commented))
    assert list(section) == list(Steady.model_fields)
    assert section["tip_level"] == Steady.model_fields["tip_level"].default


def test_hold_G_beyond_any_stretch(work, capsys):
    code, text = _run(
        [
            "effective",
            TINY_STRIP,
            "--set",
            "loading.hold_G=[1000]",
            "--set",
            "loading.hold_stretches=null",
        ],
        capsys,
    )
    assert code == 2 and "loading.hold_G: G = 1000 r Wc needs a stretch above 20" in text


# ---------------------------------------------------------------------------- items 3, 4
def test_a_run_stopped_before_any_checkpoint_is_not_told_to_resume(work, capsys, monkeypatch):
    """A failure before a level kept anything: the message gives the command again, not a
    --resume of a checkpoint that does not exist; a failure of the case itself gives none."""
    import softfoam_app.runner as runner

    def full(*args, **kwargs):
        raise errors.EnvironmentFailure("cannot write fields.h5: No space left on device")

    monkeypatch.setattr(runner, "run_level", full)
    out = work / "out"
    code, text = _run(
        ["run", TINY_STRIP, "--out", out, *_tiny(work, "output.fields=false")], capsys
    )
    line = _one_error(text)
    assert code == 4 and "No space left on device" in line and "nothing to resume" in line
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "interrupted" and "--resume" not in summary["resume_command"]

    def damaged(*args, **kwargs):
        raise errors.DamagedResults("checkpoint.h5: the checkpoint is damaged")

    monkeypatch.setattr(runner, "run_level", damaged)
    code, text = _run(
        ["run", TINY_STRIP, "--resume", out, *_tiny(work, "output.fields=false")], capsys
    )
    assert code == 2 and "--resume" not in _one_error(text).split("stopped during")[1]
    assert json.loads((out / "summary.json").read_text())["resume_command"] is None


def test_a_steady_mesh_study_of_two_sizes_is_refused_before_any_run(tmp_path, capsys):
    # (converge --sizes of a steady case once ran its first size, then stopped with
    # KeyError 'gamma_0'; it now runs the steady study, which needs three sizes)
    steady = ROOT / "tests" / "cases" / "steady_strip.yaml"
    out = tmp_path / "conv"
    code, text = _run(["converge", steady, "--sizes", "0.5", "0.25", "--out", out], capsys)
    assert code == 2
    assert "three sizes are extrapolated, 2 given" in _one_error(text)
    assert not out.exists()


def test_the_time_stepped_mesh_study_refuses_a_steady_case():
    from softfoam_app.studies.convergence import convergence

    steady = ROOT / "tests" / "cases" / "steady_strip.yaml"
    with pytest.raises(errors.CaseError, match="a steady case has no time-stepped levels"):
        convergence(str(steady), [0.5, 0.35, 0.25], None, [])


@pytest.mark.parametrize(
    "summary, expected",
    [
        ({"scene": "magnet_chain", "status": "done", "loop_area": 171.1}, "loop_area: 171.1"),
        (
            {"scene": "steady", "status": "no_steady_state", "message": "below the arrest"},
            "status no_steady_state: below the arrest",
        ),
    ],
)
def test_report_of_a_folder_without_levels(summary, expected, tmp_path, capsys):
    # a steady or scene folder once stopped `softfoam report` with KeyError 'levels'
    (tmp_path / "summary.json").write_text(json.dumps(summary))
    code, text = _run(["report", tmp_path], capsys)
    assert code == 0 and expected in text and "Traceback" not in text


def test_a_sweep_row_of_a_steady_point_takes_its_small_v_intercept():
    from softfoam_app.studies.sweep import _fill

    row = {}
    points = [{"v": 1.0, "G": 3.15}, {"v": 0.1, "G": 2.65}]
    summary = {"scene": "steady", "status": "done", "points": points, "fit": {"gamma_0": 2.6}}
    _fill(row, summary, 5.0)
    assert row["gamma_0"] == 2.6 and row["steady_levels"] == 2 and row["status"] == "done"
