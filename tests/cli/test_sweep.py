"""`softfoam sweep`: the sweep file is checked strictly, points run once, tables are kept.

Most tests replace runner.run_case by a fake that writes a plausible summary.json, so they
take seconds; one test runs two real points of the tiny strip through the entry point.
"""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from softfoam_app import runner
from softfoam_app.cli import main
from softfoam_app.errors import MeshError
from softfoam_app.studies.sweep import MAX_SLUG, load_sweep, slug

TINY = Path(__file__).parents[1] / "cases" / "tiny_strip.yaml"


@pytest.fixture
def work(tmp_path, monkeypatch):
    """cwd is an empty folder holding cases/base.yaml (the tiny strip) and sweeps/."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "cases").mkdir()
    (tmp_path / "sweeps").mkdir()
    (tmp_path / "cases" / "base.yaml").write_text(TINY.read_text())
    return tmp_path


def _sweep_file(work: Path, spec: dict, name: str = "study") -> Path:
    path = work / "sweeps" / f"{name}.yaml"
    spec = {"base": "../cases/base.yaml", **spec}
    path.write_text(
        yaml.safe_dump({k: v for k, v in spec.items() if v is not None}, sort_keys=False)
    )  # base: None leaves base out
    return path


class FakeRun:
    """Stands in for run_case: writes summary.json as a real run would, counts calls."""

    def __init__(self, fail_on=None, interrupt_on=None, status="done"):
        self.calls: list[str] = []
        self.resumed: list[str] = []
        self.fail_on, self.interrupt_on, self.status = fail_on, interrupt_on, status

    def __call__(self, case, out, comm=None, resume=None, command=None):
        folder = Path(out)
        self.calls.append(folder.name)
        if resume:
            assert Path(resume) == folder
            self.resumed.append(folder.name)
        if self.interrupt_on and self.interrupt_on in folder.name:
            raise KeyboardInterrupt
        if self.fail_on and self.fail_on in folder.name:
            raise MeshError(f"mesh generation failed for {case.geometry.kind}: fake")
        folder.mkdir(parents=True, exist_ok=True)
        viscosity = case.material.viscosity
        summary = {
            "case": case.model_dump(mode="json"),
            "status": self.status,
            "gamma_0": 2.0 + 1000 * viscosity + case.mesh.size_band,
            "gamma_0_stderr": 0.01,
            "fit": {"gamma_0_speed_error": 0.03},
            "gamma_bulk_analytic": 2.0268,
            "levels": [{"status": "arrested"}, {"status": "steady"}, {"status": "steady"}],
            "wall_seconds": {"total": 1.5},
        }
        (folder / "summary.json").write_text(json.dumps(summary))
        return summary


@pytest.fixture
def fake(monkeypatch):
    fake = FakeRun()
    monkeypatch.setattr(runner, "run_case", fake)
    return fake


def _tree(root: Path) -> list[str]:
    return sorted(str(p.relative_to(root)) for p in root.rglob("*"))


def _rejected(argv: list[str], work: Path, capsys) -> list[str]:
    before = _tree(work)
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert _tree(work) == before, "a rejected sweep created files"
    lines = captured.err.strip().splitlines()
    assert all(line.startswith("softfoam: error: ") for line in lines), lines
    return lines


# ---------------------------------------------------------------------------- validation
VISCOSITY = {"material.viscosity": [1.0e-4, 2.0e-4]}
BAD_SWEEPS = {
    "unknown-key": ({"vary": VISCOSITY, "varry": 1}, "varry: unknown key"),
    "unknown-key-suggests": ({"vary": VISCOSITY, "gruop": "x"}, "did you mean 'group'?"),
    "both-vary-and-points": (
        {"vary": VISCOSITY, "points": [{"material.viscosity": 1e-4}]},
        "vary, points: give exactly one",
    ),
    "neither-vary-nor-points": ({}, "vary, points: give exactly one"),
    "vary-not-a-list": ({"vary": {"material.viscosity": 1e-4}}, "vary.material.viscosity: "),
    "vary-empty-list": ({"vary": {"material.viscosity": []}}, "vary.material.viscosity: "),
    "not-a-dotted-key": (
        {"vary": {"material..viscosity": [1]}},
        "vary.material..viscosity: not a dotted key",
    ),
    "vary-repeats": ({"vary": {"material.viscosity": [1e-4, 1e-4]}}, "repeats a value"),
    "points-repeat": (
        {"points": [{"mesh.size_band": 0.5}, {"mesh.size_band": 0.5}]},
        "point 2: repeats point 1",
    ),
    "x-not-varied": (
        {"vary": VISCOSITY, "x": "mesh.size_band"},
        "x: mesh.size_band is not a varied key",
    ),
    "group-is-x": (
        {
            "vary": {**VISCOSITY, "mesh.size_band": [0.5]},
            "x": "mesh.size_band",
            "group": "mesh.size_band",
        },
        "group: ",
    ),
    "set-and-vary": (
        {"vary": VISCOSITY, "set": {"material": {"viscosity": 1}}},
        "set.material: material.viscosity is varied by the sweep",
    ),
    "missing-base": (
        {"base": "../cases/nothing.yaml", "vary": VISCOSITY},
        "cannot read the base case file",
    ),
    "missing-base-key": ({"base": None, "vary": VISCOSITY}, "base: required key is missing"),
}


@pytest.mark.parametrize("bad", list(BAD_SWEEPS), ids=list(BAD_SWEEPS))
def test_bad_sweep_file_names_file_and_key(bad, work, capsys):
    spec, text = BAD_SWEEPS[bad]
    path = _sweep_file(work, spec)
    lines = _rejected(["sweep", str(path)], work, capsys)
    assert len(lines) == 1, lines
    assert lines[0].startswith(f"softfoam: error: {path}: "), lines
    assert text in lines[0], lines


def test_bad_point_names_the_point_and_key_before_anything_runs(work, capsys, fake):
    path = _sweep_file(
        work,
        {
            "points": [
                {"material.shear_modulus": 0.3},
                {"material.shear_modulus": -1},
                {"material.colour": "red"},
            ]
        },
    )
    lines = _rejected(["sweep", str(path)], work, capsys)
    assert fake.calls == []
    assert len(lines) == 2, lines  # every bad point, each on its own line
    assert lines[0].startswith(
        f"softfoam: error: {path}: point 2 (material.shear_modulus=-1): material.shear_modulus: "
    ), lines
    assert lines[0].endswith("(got -1)")
    assert lines[1].startswith(
        f"softfoam: error: {path}: point 3 (material.colour=red): material.colour: unknown key"
    ), lines


def test_a_cross_check_failing_at_one_point_only(work, capsys):
    # band_half_height 2 must stay below half the height: fine at 8, not at 4.
    path = _sweep_file(work, {"vary": {"geometry.height": [8.0, 4.0]}})
    (line,) = _rejected(["sweep", str(path), "--dry-run"], work, capsys)
    assert f"{path}: point 2 (geometry.height=4.0): mesh.band_half_height: " in line


def test_bad_set_on_the_command_line(work, capsys):
    path = _sweep_file(work, {"vary": VISCOSITY})
    (line,) = _rejected(["sweep", str(path), "--set", "material.viscosity=1"], work, capsys)
    assert "--set material.viscosity: material.viscosity is varied by the sweep" in line
    lines = _rejected(["sweep", str(path), "--set", "solver.rtol=abc"], work, capsys)
    assert len(lines) == 2  # once per point, each naming its point
    assert f"{path}: point 1 (material.viscosity=0.0001): solver.rtol: " in lines[0]


def test_yaml_syntax_error_in_the_sweep_file(work, capsys):
    path = work / "sweeps" / "broken.yaml"
    path.write_text("base: ../cases/base.yaml\nvary: [1, 2\n")
    (line,) = _rejected(["sweep", str(path)], work, capsys)
    assert f"{path}: YAML syntax error at line" in line


# ---------------------------------------------------------------------------- points
def test_slugs_are_readable_stable_and_safe():
    assert (
        slug({"geometry.ligament_length": 4.2, "geometry.kind": "square"})
        == "geometry.ligament_length=4.2,geometry.kind=square"
    )
    assert slug({"material.viscosity": 1e-05}) == "material.viscosity=1e-05"
    assert slug({"loading.hold_stretches": [1.8, 1.9]}) == "loading.hold_stretches=1.8_1.9"
    assert slug({"output.fields": False, "name": None}) == "output.fields=false,name=null"
    assert slug({"name": "a/b c*"}) == "name=a_b_c_"
    assert slug({}) == "base"
    long_a = slug({"name": "x" * 300 + "a"})
    long_b = slug({"name": "x" * 300 + "b"})
    assert len(long_a) == MAX_SLUG and long_a != long_b
    assert long_a == slug({"name": "x" * 300 + "a"})


def test_vary_is_a_cartesian_product_in_the_order_written(work):
    path = _sweep_file(
        work,
        {
            "set": {"output.fields": False},
            "vary": {"mesh.size_band": [0.5, 0.25], "material.viscosity": [1e-4, 2e-4]},
        },
    )
    sweep = load_sweep(path, ["loading.max_time=50"])
    assert [p.name for p in sweep.points] == [
        "mesh.size_band=0.5,material.viscosity=0.0001",
        "mesh.size_band=0.5,material.viscosity=0.0002",
        "mesh.size_band=0.25,material.viscosity=0.0001",
        "mesh.size_band=0.25,material.viscosity=0.0002",
    ]
    case = sweep.points[2].case
    assert case.mesh.size_band == 0.25 and case.material.viscosity == 1e-4
    assert case.output.fields is False and case.loading.max_time == 50
    assert case.name == "tiny_strip" and case.geometry.height == 8.0  # the rest from the base
    assert sweep.x == "mesh.size_band" and sweep.out == Path("results/sweeps/study")
    assert sweep.points[0].folder == sweep.out / "points" / sweep.points[0].name


# ---------------------------------------------------------------------------- running
def _table(out: Path) -> tuple[dict, list[dict]]:
    result = json.loads((out / "sweep.json").read_text())
    with (out / "sweep.csv").open(newline="") as handle:
        rows = list(csv.DictReader(handle))
    return result, rows


def test_points_run_then_are_reused(work, fake, capsys):
    path = _sweep_file(
        work,
        {
            "vary": {"material.viscosity": [1e-4, 2e-4], "mesh.size_band": [0.5, 0.25]},
            "x": "material.viscosity",
            "group": "mesh.size_band",
        },
    )
    out = work / "results" / "sweeps" / "study"
    assert main(["sweep", str(path), "--quiet"]) == 0
    assert len(fake.calls) == 4
    result, rows = _table(out)
    assert result["status"] == "done" and result["x"] == "material.viscosity"
    assert [r["status"] for r in result["points"]] == ["done"] * 4
    first = result["points"][0]
    assert first["values"] == {"material.viscosity": 1e-4, "mesh.size_band": 0.5}
    assert first["gamma_0"] == pytest.approx(2.6) and first["steady_levels"] == 2
    assert first["gamma_0_speed_error"] == 0.03  # the summary's fit.gamma_0_speed_error
    assert first["folder"] == "points/material.viscosity=0.0001,mesh.size_band=0.5"
    assert (out / first["folder"] / "summary.json").exists()
    assert list(rows[0]) == [
        "point",
        "material.viscosity",
        "mesh.size_band",
        "gamma_0",
        "gamma_0_stderr",
        "gamma_0_speed_error",
        "status",
        "steady_levels",
        "wall_seconds",
        "folder",
        "message",
    ]
    assert [float(r["gamma_0"]) for r in rows] == pytest.approx([2.6, 2.35, 2.7, 2.45])
    assert rows[3]["folder"] == "points/material.viscosity=0.0002,mesh.size_band=0.25"
    assert (out / "sweep.png").read_bytes().startswith(b"\x89PNG")
    printed = capsys.readouterr().out
    assert "Gamma_0" in printed and "+-v" in printed and "0.0300" in printed

    stamps = {p: p.stat().st_mtime_ns for p in out.glob("points/*/summary.json")}
    assert main(["sweep", str(path), "--quiet"]) == 0
    assert len(fake.calls) == 4, "a finished point ran again"
    assert fake.resumed == []
    assert {p: p.stat().st_mtime_ns for p in stamps} == stamps
    again, _ = _table(out)
    assert all(r["reused"] for r in again["points"])
    assert [r["gamma_0"] for r in again["points"]] == [r["gamma_0"] for r in result["points"]]
    assert [r["wall_seconds"] for r in again["points"]] == [1.5] * 4


def test_a_failed_point_is_recorded_and_the_sweep_goes_on(work, monkeypatch, capsys):
    path = _sweep_file(work, {"vary": {"mesh.size_band": [0.5, 0.25, 0.125]}})
    fake = FakeRun(fail_on="0.25")
    monkeypatch.setattr(runner, "run_case", fake)
    assert main(["sweep", str(path), "--quiet"]) == 3
    assert len(fake.calls) == 3
    result, rows = _table(work / "results" / "sweeps" / "study")
    assert result["status"] == "incomplete"
    assert [r["status"] for r in rows] == ["done", "failed", "done"]
    assert "mesh generation failed" in rows[1]["message"] and rows[1]["gamma_0"] == ""
    assert "point 2/3 mesh.size_band=0.25: failed: mesh generation failed" in (
        capsys.readouterr().err
    )
    # Fixed: only the failed point runs again.
    fixed = FakeRun()
    monkeypatch.setattr(runner, "run_case", fixed)
    assert main(["sweep", str(path), "--quiet"]) == 0
    assert fixed.calls == ["mesh.size_band=0.25"]


def test_an_unfinished_point_runs_again(work, monkeypatch):
    path = _sweep_file(work, {"vary": {"mesh.size_band": [0.5]}})
    monkeypatch.setattr(runner, "run_case", FakeRun(status="incomplete"))
    assert main(["sweep", str(path), "--quiet"]) == 3
    again = FakeRun()
    monkeypatch.setattr(runner, "run_case", again)
    assert main(["sweep", str(path), "--quiet"]) == 0
    assert again.calls == ["mesh.size_band=0.5"]


def test_ctrl_c_leaves_a_consistent_table_and_the_rerun_goes_on(work, monkeypatch, capsys):
    path = _sweep_file(work, {"vary": {"mesh.size_band": [0.5, 0.25, 0.125]}})
    monkeypatch.setattr(runner, "run_case", FakeRun(interrupt_on="0.25"))
    assert main(["sweep", str(path), "--quiet"]) == 130
    assert "sweep interrupted" in capsys.readouterr().err
    out = work / "results" / "sweeps" / "study"
    result, rows = _table(out)
    assert result["status"] == "interrupted"
    assert [r["status"] for r in rows] == ["done", "interrupted", "pending"]
    assert not (out / "sweep.json.tmp").exists() and not (out / "sweep.png").exists()
    rest = FakeRun()
    monkeypatch.setattr(runner, "run_case", rest)
    assert main(["sweep", str(path), "--quiet"]) == 0
    assert rest.calls == ["mesh.size_band=0.25", "mesh.size_band=0.125"]


def test_a_folder_of_another_case_is_an_error(work, fake, capsys):
    path = _sweep_file(work, {"vary": {"mesh.size_band": [0.5, 0.25]}})
    assert main(["sweep", str(path), "--quiet"]) == 0
    capsys.readouterr()
    lines = _rejected(["sweep", str(path), "--set", "material.viscosity=5e-5"], work, capsys)
    assert len(fake.calls) == 2
    assert len(lines) == 2
    assert (
        "points/mesh.size_band=0.5 holds a run of another case (material.viscosity is "
        "0.0001 there, 5e-05 here); choose another out" in lines[0]
    )
    # Another out is a fresh sweep.
    assert (
        main(["sweep", str(path), "--set", "material.viscosity=5e-5", "--out", "other", "--quiet"])
        == 0
    )
    assert len(fake.calls) == 4 and (work / "other" / "sweep.csv").exists()


def test_points_list_and_dry_run(work, fake, capsys):
    path = _sweep_file(
        work,
        {
            "points": [
                {"mesh.size_band": 0.5},
                {"mesh.size_band": 0.25, "material.viscosity": 2e-4},
            ],
            "out": "sweeps_out/{name}",
        },
    )
    before = _tree(work)
    assert main(["sweep", str(path), "--dry-run"]) == 0
    assert _tree(work) == before and fake.calls == []
    text = capsys.readouterr().out
    assert "points/mesh.size_band=0.5" in text and "to run" in text
    assert "points/mesh.size_band=0.25,material.viscosity=0.0002" in text
    assert main(["sweep", str(path), "--quiet"]) == 0
    result, rows = _table(work / "sweeps_out" / "study")
    # The first point does not set the viscosity: its table shows the base case's value.
    assert result["points"][0]["values"] == {"mesh.size_band": 0.5, "material.viscosity": 1e-4}
    assert rows[1]["material.viscosity"] == "0.0002"
    capsys.readouterr()
    assert main(["sweep", str(path), "--dry-run"]) == 0
    assert capsys.readouterr().out.count("reuse") == 2


@pytest.mark.slow
def test_two_real_points_of_the_tiny_strip(tmp_path):
    sweep = tmp_path / "visc.yaml"
    sweep.write_text(
        yaml.safe_dump(
            {
                "base": str(TINY),
                "set": {
                    "output.fields": False,
                    "mesh.cache_dir": str(tmp_path / "meshes"),
                    "loading.hold_stretches": [2.3, 2.6],
                },
                "vary": {"material.viscosity": [1.0e-4, 2.0e-4]},
            }
        )
    )
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "softfoam_app.cli", "sweep", str(sweep), "--out", str(out)]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    result, rows = _table(out)
    assert [r["status"] for r in rows] == ["done", "done"]
    for row in result["points"]:
        summary = json.loads((out / row["folder"] / "summary.json").read_text())
        assert summary["case"]["material"]["viscosity"] == row["values"]["material.viscosity"]
        assert row["gamma_0"] == summary["gamma_0"]
        assert 1.0 < row["gamma_0"] / summary["gamma_bulk_analytic"] < 1.6
        assert row["steady_levels"] == 2
    assert (out / "sweep.png").exists()


def test_a_point_stopped_part_way_is_resumed_not_rerun(work, fake):
    path = _sweep_file(work, {"vary": {"material.viscosity": [1e-4, 2e-4]}})
    assert main(["sweep", str(path), "--quiet"]) == 0
    out = work / "results" / "sweeps" / "study"
    stopped = sorted(out.glob("points/*/summary.json"))[1]
    summary = json.loads(stopped.read_text())
    stopped.write_text(json.dumps({**summary, "status": "interrupted"}))
    fake.calls.clear()
    assert main(["sweep", str(path), "--quiet"]) == 0
    assert fake.calls == fake.resumed == [stopped.parent.name]


def test_points_runs_only_those_and_the_rest_stays_pending(work, monkeypatch, capsys):
    path = _sweep_file(work, {"vary": {"mesh.size_band": [0.5, 0.25, 0.125]}})
    first = FakeRun()
    monkeypatch.setattr(runner, "run_case", first)
    assert main(["sweep", str(path), "--points", "3", "1", "--quiet"]) == 3  # not all done
    assert sorted(first.calls) == ["mesh.size_band=0.125", "mesh.size_band=0.5"]
    _, rows = _table(work / "results" / "sweeps" / "study")
    assert [r["status"] for r in rows] == ["done", "pending", "done"]
    rest = FakeRun()
    monkeypatch.setattr(runner, "run_case", rest)
    assert main(["sweep", str(path), "--quiet"]) == 0  # the finished ones are reused
    assert rest.calls == ["mesh.size_band=0.25"]
    capsys.readouterr()
    lines = _rejected(["sweep", str(path), "--points", "4"], work, capsys)
    assert any("--points 4:" in line and "has points 1 to 3" in line for line in lines)


def test_a_failed_point_stays_failed_until_it_runs_again(work, monkeypatch):
    """A point that failed before writing a summary keeps its failure (failed.json) in the
    tables of later --points runs that skip it, and is run again by one that does not."""
    path = _sweep_file(work, {"vary": {"mesh.size_band": [0.5, 0.25]}})
    monkeypatch.setattr(runner, "run_case", FakeRun(fail_on="0.25"))
    assert main(["sweep", str(path), "--quiet"]) == 3
    out = work / "results" / "sweeps" / "study"
    assert (out / "points" / "mesh.size_band=0.25" / "failed.json").exists()
    monkeypatch.setattr(runner, "run_case", FakeRun())
    assert main(["sweep", str(path), "--points", "1", "--quiet"]) == 3
    _, rows = _table(out)
    assert [r["status"] for r in rows] == ["done", "failed"]
    assert "mesh generation failed" in rows[1]["message"]
    again = FakeRun()
    monkeypatch.setattr(runner, "run_case", again)
    assert main(["sweep", str(path), "--quiet"]) == 0
    assert again.calls == ["mesh.size_band=0.25"]
    assert not (out / "points" / "mesh.size_band=0.25" / "failed.json").exists()


class FakeLevelsRun(FakeRun):
    """A fake run that also writes case.resolved.yaml and one level per hold stretch (the
    levels a resumed run finds already done are kept, as run_case keeps them)."""

    def __call__(self, case, out, comm=None, resume=None, command=None):
        folder = Path(out)
        done = []
        if resume:
            done = json.loads((folder / "summary.json").read_text())["levels"]
        summary = super().__call__(case, out, comm, resume, command)
        stretches = case.loading.hold_stretches
        summary["levels"] = done + [
            {"stretch": s, "status": "steady"} for s in stretches[len(done) :]
        ]
        (folder / "summary.json").write_text(json.dumps(summary))
        (folder / "case.resolved.yaml").write_text(
            yaml.safe_dump(case.model_dump(mode="json"), sort_keys=False)
        )
        return summary


def test_hold_levels_appended_to_a_point_run_only_the_new_levels(work, monkeypatch, capsys):
    fake = FakeLevelsRun()
    monkeypatch.setattr(runner, "run_case", fake)
    spec = {"points": [{"material.viscosity": 1e-4, "loading.hold_stretches": [1.8, 2.3]}]}
    path = _sweep_file(work, spec)
    assert main(["sweep", str(path), "--quiet"]) == 0
    points = work / "results" / "sweeps" / "study" / "points"
    (first,) = points.iterdir()
    (first / "marker").write_text("kept")

    spec["points"][0]["loading.hold_stretches"] = [1.8, 2.3, 2.6]
    _sweep_file(work, spec)
    assert main(["sweep", str(path), "--dry-run"]) == 0
    assert "add levels" in capsys.readouterr().out
    assert main(["sweep", str(path), "--quiet"]) == 0
    (extended,) = points.iterdir()  # the earlier folder, renamed to the point's name
    assert extended != first and "2.6" in extended.name
    assert (extended / "marker").read_text() == "kept"
    assert fake.resumed == [extended.name]
    levels = json.loads((extended / "summary.json").read_text())["levels"]
    assert [lv["stretch"] for lv in levels] == [1.8, 2.3, 2.6]

    # A list that does not begin with the run's levels is a new point, run from scratch.
    spec["points"][0]["loading.hold_stretches"] = [2.0, 2.3, 2.6]
    _sweep_file(work, spec)
    assert main(["sweep", str(path), "--quiet"]) == 0
    assert len(list(points.iterdir())) == 2 and fake.resumed == [extended.name]
