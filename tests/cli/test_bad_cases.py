"""`softfoam validate` and `softfoam run` on malformed cases.

Each bad case must exit non-zero with ONE line on stderr, `softfoam: error: FILE: KEY: ...`,
naming the file and the dotted key, and must leave no mesh file and no results folder.
Nothing here reaches dolfinx or gmsh: the case is rejected before any of that starts.
"""

from __future__ import annotations

import copy
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from softfoam_app.cli import main

GOOD = {
    "name": "bad",
    "geometry": {
        "kind": "bulk_strip",
        "height": 20.0,
        "length": 60.0,
        "precrack_length": 10.0,
        "half_model": True,
    },
    "mesh": {"size_band": 0.5, "band_half_height": 3.0, "size_far": 4.0},
    "material": {"shear_modulus": 0.2, "bulk_modulus": 200.0, "viscosity": 1.0e-4},
    "loading": {"hold_stretches": [1.8, 1.9, 2.0]},
    "solver": {},
    "output": {"field_interval": 10.0},
}


def _set(path: str, value):
    def edit(case: dict) -> None:
        *parents, last = path.split(".")
        node = case
        for part in parents:
            node = node.setdefault(part, {})
        node[last] = value

    return edit


def _delete(section: str):
    return lambda case: case.pop(section)


def _both(*edits):
    def edit(case: dict) -> None:
        for e in edits:
            e(case)

    return edit


# id -> (edit of GOOD, dotted key the message must name, further text it must contain)
BAD_CASES = {
    "unknown-top-level-key": (_set("bogus", 1), "bogus", "unknown key"),
    "unknown-key-in-section": (_set("geometry.colour", "red"), "geometry.colour", "unknown key"),
    "unknown-key-in-scatter": (
        _set("material.scatter.seedz", 3),
        "material.scatter.seedz",
        "did you mean 'seed'",
    ),
    "negative-modulus": (_set("material.shear_modulus", -1), "material.shear_modulus", "(got -1)"),
    "missing-section": (_delete("solver"), "solver", "missing"),
    "string-for-number": (
        _set("material.shear_modulus", "soft"),
        "material.shear_modulus",
        "(got 'soft')",
    ),
    "string-in-list": (
        _set("loading.hold_stretches", [1.8, "x"]),
        "loading.hold_stretches.1",
        "(got 'x')",
    ),
    "initial-phase-above-1": (
        _set("material.initial_phase", 1.5),
        "material.initial_phase",
        "(got 1.5)",
    ),
    "scatter-modes-too-few": (
        _set("material.scatter.modes", 4),
        "material.scatter.modes",
        "(got 4)",
    ),
    "precrack-not-shorter": (
        _set("geometry.precrack_length", 60.0),
        "geometry.precrack_length",
        "shorter than length",
    ),
    "dt-min-above-dt-initial": (
        _both(_set("solver.dt_min", 0.1), _set("solver.dt_initial", 0.01)),
        "solver.dt_min",
        "dt_min <= dt_initial",
    ),
    "size-far-below-size-band": (
        _set("mesh.size_far", 0.1),
        "mesh.size_far",
        "size_far (0.1) must not be smaller",
    ),
    "band-wider-than-strip": (
        _set("geometry.height", 4.0),
        "mesh.band_half_height",
        "half the geometry height",
    ),
    "unknown-geometry-kind": (
        _set("geometry.kind", "porous_strip"),
        "geometry.kind",
        "(got 'porous_strip')",
    ),
    "missing-geometry-kind": (
        lambda case: case["geometry"].pop("kind"),
        "geometry.kind",
        "missing",
    ),
    "section-not-a-mapping": (_set("solver", 3), "solver", "(got 3)"),
}


@pytest.fixture
def work(tmp_path, monkeypatch):
    """An empty folder as cwd; returns (folder, cache_dir, out_dir) under it."""
    case_dir = tmp_path / "cases"
    case_dir.mkdir()
    monkeypatch.chdir(tmp_path)
    return tmp_path, tmp_path / "meshes", tmp_path / "out"


def _tree(root: Path) -> list[str]:
    return sorted(str(p.relative_to(root)) for p in root.rglob("*"))


def _write_case(work, edit, name="bad") -> Path:
    root, cache, _ = work
    case = copy.deepcopy(GOOD)
    case["mesh"]["cache_dir"] = str(cache)
    if edit is not None:
        edit(case)
    path = root / "cases" / f"{name}.yaml"
    path.write_text(yaml.safe_dump(case, sort_keys=False))
    return path


def _argv(command: str, path: Path, work, extra=()) -> list[str]:
    _, _, out = work
    if command == "run":
        return ["run", str(path), "--out", str(out), *extra]
    return ["validate", str(path), *extra]


def _one_error_line(err: str, path: Path) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, f"expected one line on stderr, got:\n{err}"
    line = lines[0]
    assert line.startswith("softfoam: error: "), line
    assert str(path) in line, f"the message does not name the file: {line}"
    return line


def _check_rejected(command, argv, path, work, capsys) -> str:
    root = work[0]
    before = _tree(root)
    code = main(argv)
    captured = capsys.readouterr()
    assert code != 0
    assert captured.out == ""
    line = _one_error_line(captured.err, path)
    assert _tree(root) == before, "a rejected case created files"
    assert not work[1].exists() and not work[2].exists()
    assert not (root / "results").exists()
    return line


@pytest.mark.parametrize("command", ["validate", "run"])
@pytest.mark.parametrize("bad", list(BAD_CASES), ids=list(BAD_CASES))
def test_bad_case_is_one_line_naming_file_and_key(bad, command, work, capsys):
    edit, key, text = BAD_CASES[bad]
    path = _write_case(work, edit)
    line = _check_rejected(command, _argv(command, path, work), path, work, capsys)
    assert f"{path}: {key}: " in line, line
    assert text in line, line


@pytest.mark.parametrize("command", ["validate", "run"])
def test_yaml_syntax_error_gives_the_line(command, work, capsys):
    root, cache, _ = work
    path = root / "cases" / "syntax.yaml"
    text = yaml.safe_dump(
        {**GOOD, "mesh": {**GOOD["mesh"], "cache_dir": str(cache)}}, sort_keys=False
    ).splitlines()
    broken = next(i for i, t in enumerate(text) if t.strip().startswith("length:"))
    text[broken] = "  length: 60.0: 70.0"  # a second value on the line
    path.write_text("\n".join(text) + "\n")
    line = _check_rejected(command, _argv(command, path, work), path, work, capsys)
    assert "YAML syntax error" in line
    assert f"line {broken + 1}," in line, line


@pytest.mark.parametrize("command", ["validate", "run"])
def test_missing_file(command, work, capsys):
    path = work[0] / "cases" / "no_such_case.yaml"
    line = _check_rejected(command, _argv(command, path, work), path, work, capsys)
    assert "cannot read the case file" in line


@pytest.mark.parametrize("command", ["validate", "run"])
@pytest.mark.parametrize(
    "item, key, text",
    [
        ("loading.ramp_time", "loading.ramp_time", "--set expects KEY=VALUE"),
        ("loading.ramp_time=[", "loading.ramp_time", "not valid YAML"),
        ("geometry.height.x=2", "geometry.height.x", "is not a section"),
        ("solver.rtol=abc", "solver.rtol", "(got 'abc')"),
        ("loading.hold_stretches=[1.9,0.5]", "loading.hold_stretches.1", "(got 0.5)"),
    ],
    ids=["no-equals", "bad-yaml", "into-a-number", "wrong-type", "out-of-range"],
)
def test_bad_set(command, item, key, text, work, capsys):
    path = _write_case(work, None, name="good")
    argv = _argv(command, path, work, ["--set", item])
    line = _check_rejected(command, argv, path, work, capsys)
    assert key in line and text in line, line


def test_validate_good_case_and_several_files(work, capsys):
    good = _write_case(work, None, name="good")
    assert main(["validate", str(good)]) == 0
    assert f"{good}: ok" in capsys.readouterr().err
    bad = _write_case(work, _set("material.shear_modulus", -1), name="bad")
    assert main(["validate", str(good), str(bad)]) != 0
    err = capsys.readouterr().err
    assert f"{good}: ok" in err
    assert f"softfoam: error: {bad}: material.shear_modulus: " in err


def test_installed_command_in_a_subprocess(work):
    """The real entry point: exit status, stderr and no files, in a fresh interpreter."""
    root, cache, out = work
    path = _write_case(work, _set("material.scatter.seedz", 3))
    before = _tree(root)
    proc = subprocess.run(
        [sys.executable, "-m", "softfoam_app.cli", "run", str(path), "--out", str(out)],
        cwd=root,
        capture_output=True,
        text=True,
        timeout=120,
        stdin=subprocess.DEVNULL,
    )
    assert proc.returncode != 0, proc
    assert proc.stdout == ""
    line = _one_error_line(proc.stderr, path)
    assert f"{path}: material.scatter.seedz: unknown key" in line
    assert _tree(root) == before
    assert not cache.exists() and not out.exists()
