"""Every malformed or hostile case file of tests/bad_inputs, through `softfoam validate` and
`softfoam run --out`.

Each file's first line is `# expect: REGEX`, which the logged error must match; further
`# set: KEY=VALUE` lines are passed as --set. A file must be rejected with a non-zero exit
and a message naming it, before anything is meshed or run (the mesh generator and the
runners are replaced by traps), and without writing anything: the working directory, the
corpus and the --out folder are compared before and after.
"""

from __future__ import annotations

import os
import re
import shutil
import sys
import time
import types
from pathlib import Path

import pytest

from softfoam_app.case import geometry as case_geometry
from softfoam_app.case import safe_yaml
from softfoam_app.case.estimate import estimate_cells
from softfoam_app.case.loading import load_case
from softfoam_app.case.paths import check_paths
from softfoam_app.cli import main

CORPUS = Path(__file__).parents[1] / "bad_inputs"
FILES = sorted(CORPUS.glob("*.yaml"))


def _header(path: Path) -> tuple[str, list[str]]:
    lines = path.read_bytes().decode("ascii", errors="replace").splitlines()
    match = re.fullmatch(r"# expect: (.+)", lines[0]) if lines else None
    assert match, f"{path.name}: the first line must be '# expect: REGEX'"
    sets = []
    for line in lines[1:]:
        if not line.startswith("# set: "):
            break
        sets.append(line.removeprefix("# set: "))
    return match.group(1), sets


def _tree(root: Path) -> list[tuple[str, int]]:
    return sorted(
        (str(p.relative_to(root)), p.stat().st_size if p.is_file() else -1) for p in root.rglob("*")
    )


class ReachedTheSolver(AssertionError):
    pass


@pytest.fixture
def sandbox(tmp_path, monkeypatch):
    """(cases folder, working directory): a copy of the corpus and an empty cwd beside it.

    Meshing and running are traps: a rejected case must never reach them.
    """
    cases = tmp_path / "cases"
    shutil.copytree(CORPUS, cases)
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)

    def trap(*args, **kwargs):
        raise ReachedTheSolver("a bad case reached meshing or the solver")

    from softfoam_app import cli, scenes
    from softfoam_app.geometry import cache

    monkeypatch.setattr(cache, "_generate_file", trap)
    monkeypatch.setattr(cache, "build_domain", trap)
    monkeypatch.setattr(scenes, "run_scene", trap)
    monkeypatch.setattr(cli, "run_scene", trap)
    runner = types.ModuleType("softfoam_app.runner")
    runner.run_case = trap
    monkeypatch.setitem(sys.modules, "softfoam_app.runner", runner)
    effective = types.ModuleType("softfoam_app.measure.effective")
    effective.effective_table = trap
    monkeypatch.setitem(sys.modules, "softfoam_app.measure.effective", effective)
    return cases, work


def test_the_corpus_is_large_and_well_formed():
    assert len(FILES) >= 40
    for path in FILES:
        expect, _ = _header(path)
        re.compile(expect)


@pytest.mark.parametrize("command", ["validate", "run"])
@pytest.mark.parametrize("name", [p.stem for p in FILES])
def test_bad_input_is_rejected_before_meshing(name, command, sandbox, capsys):
    cases, work = sandbox
    path = cases / f"{name}.yaml"
    expect, sets = _header(path)
    out = work / "out"
    argv = ["run", str(path), "--out", str(out)] if command == "run" else ["validate", str(path)]
    for item in sets:
        argv += ["--set", item]
    before = _tree(cases.parent)
    start = time.perf_counter()
    code = main(argv)
    seconds = time.perf_counter() - start
    captured = capsys.readouterr()
    text = captured.err + captured.out
    assert code != 0, text
    assert re.search(expect, text), f"{name}: /{expect}/ not in:\n{text}"
    assert f"softfoam: error: {path}: " in captured.err, captured.err
    assert _tree(cases.parent) == before, "a rejected case wrote files"
    assert not out.exists()
    assert seconds < 10, f"{name} took {seconds:.1f} s to reject"


@pytest.mark.parametrize("command", ["validate", "run"])
def test_oversized_file(command, sandbox, capsys):
    cases, work = sandbox
    path = cases / "oversized.yaml"
    good = (CORPUS / "set_unknown_key.yaml").read_text()
    path.write_text(good + "# padding\n" * (safe_yaml.MAX_BYTES // 10 + 1))
    argv = (
        ["run", str(path), "--out", str(work / "out")]
        if command == "run"
        else ["validate", str(path)]
    )
    assert main(argv) != 0
    assert "is larger than 1024 KiB" in capsys.readouterr().err
    assert not (work / "out").exists() and list(work.iterdir()) == []


def test_case_file_that_is_a_folder(sandbox, capsys):
    cases, _ = sandbox
    assert main(["validate", str(cases / "data")]) != 0
    assert "cannot read the case file (it is a folder)" in capsys.readouterr().err


def test_unreadable_mesh_file(sandbox, capsys, monkeypatch):
    import builtins

    cases, _ = sandbox
    mesh = cases / "data" / "locked.msh"
    mesh.write_text("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n")
    mesh.chmod(0)
    if os.access(mesh, os.R_OK):  # root reads any file: deny it the way the OS would

        def locked_open(path, *args, **kwargs):
            if Path(path) == mesh:
                raise PermissionError(13, "Permission denied", str(path))
            return builtins.open(path, *args, **kwargs)

        monkeypatch.setattr(case_geometry, "open", locked_open, raising=False)
    case = cases / "locked.yaml"
    case.write_text(
        (CORPUS / "mesh_file_garbage.yaml")
        .read_text()
        .replace("data/garbage.msh", "data/locked.msh")
    )
    assert main(["validate", str(case)]) != 0
    assert "cannot read the mesh file (Permission denied)" in capsys.readouterr().err


def test_absolute_paths_are_taken_as_written(tmp_path, monkeypatch):
    """The policy refuses only relative paths that climb out; absolute ones are explicit."""
    monkeypatch.chdir(tmp_path)
    data = {
        "output": {"directory": str(tmp_path.parent / "elsewhere")},
        "mesh": {"cache_dir": "/tmp/meshes"},
        "name": "x",
    }
    check_paths(data, tmp_path / "case.yaml")
    data = {"output": {"directory": "results/./{name}/../{name}"}, "mesh": {"cache_dir": "a/.."}}
    check_paths(data, tmp_path / "case.yaml")


def test_mesh_estimate_is_close_to_the_generated_meshes():
    """estimate_cells against gmsh 4.15's cell counts of the cases in cases/ (measured once)."""
    measured = {
        "bulk_strip.yaml": 2555,
        "honeycomb_zigzag.yaml": 8948,
        "honeycomb_armchair.yaml": 20541,
        "square.yaml": 80017,
        "serpentine.yaml": 25840,
        "square45.yaml": 143496,
        "triangle.yaml": 402242,
    }
    root = Path(__file__).parents[2] / "cases"
    for name, cells in measured.items():
        case = load_case(root / name)
        estimate = estimate_cells(case.geometry, case.mesh)
        assert 0.8 * cells < estimate < 1.2 * cells, (name, estimate, cells)
