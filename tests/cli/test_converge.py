"""`softfoam converge`: three crack-band sizes, the table, Richardson, and reuse.

On the tiny strip at coarse sizes (seconds each). The extrapolation itself is checked
against a closed form in tests/unit; here: the study runs each size once, reuses finished
sizes, and runs only the hold levels appended to the list.
"""

import json
import subprocess
from pathlib import Path

import pytest
from conftest import set_args, softfoam

CASE = Path(__file__).parents[1] / "cases" / "tiny_strip.yaml"
SIZES = ["1.0", "0.7071068", "0.5"]


def _converge(tmp: Path, *levels: float) -> subprocess.CompletedProcess:
    return subprocess.run(
        softfoam(
            "converge",
            CASE,
            "--sizes",
            *SIZES,
            "--out",
            tmp / "study",
            *set_args(
                f"mesh.cache_dir={tmp / 'meshes'}",
                f"loading.hold_stretches=[{','.join(map(str, levels))}]",
                "output.fields=false",
            ),
        ),
        capture_output=True,
        text=True,
        timeout=900,
    )


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("converge")
    proc = _converge(tmp, 2.6, 2.8)
    assert proc.returncode == 0, proc.stderr
    return tmp, proc, json.loads((tmp / "study" / "convergence.json").read_text())


def test_table_rows_are_the_size_runs(study):
    tmp, proc, result = study
    assert [r["size_band"] for r in result["rows"]] == [float(s) for s in SIZES]
    for row in result["rows"]:
        summary = json.loads((Path(row["folder"]) / "summary.json").read_text())
        assert summary["case"]["mesh"]["size_band"] == row["size_band"]
        assert row["gamma_0"] == summary["gamma_0"]
        assert row["gamma_0_error"] == pytest.approx(summary["gamma_0"] / 2.0268 - 1, abs=1e-4)
    dofs = [r["dofs"] for r in result["rows"]]
    assert dofs == sorted(dofs) and len(set(dofs)) == 3
    assert "extrapolated Gamma_0" in proc.stdout and "analytic bulk value" in proc.stdout
    # two levels a size: the coarse sizes' cracks run slower than the fine ones' at every G
    assert "no crack speed common" in result["gamma_0_equal_speed"]["status"]
    assert "extrapolated at equal crack speed: not possible (no crack speed" in proc.stdout


def test_finished_sizes_are_reused(study):
    tmp, _, result = study
    proc = _converge(tmp, 2.6, 2.8)
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr.count("reusing") == 3
    assert json.loads((tmp / "study" / "convergence.json").read_text()) == result


def test_appended_level_runs_alone_at_each_size(study):
    tmp, _, result = study
    before = {
        r["size_band"]: json.loads((Path(r["folder"]) / "summary.json").read_text())
        for r in result["rows"]
    }
    proc = _converge(tmp, 2.6, 2.8, 3.0)
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr.count("adding hold levels") == 3
    assert proc.stderr.count("running the 1 added") == 3
    extended = json.loads((tmp / "study" / "convergence.json").read_text())
    equal = extended["gamma_0_equal_speed"]
    curves = [r["curve"] for r in extended["rows"]]
    assert equal["v_range"] == [
        max(min(v for v, _ in c) for c in curves),
        min(max(v for v, _ in c) for c in curves),
    ]
    assert equal["value"] is not None and len(equal["G_limit"]) == 5
    assert "extrapolated at equal crack speed (v" in proc.stdout
    for row in extended["rows"]:
        summary = json.loads((Path(row["folder"]) / "summary.json").read_text())
        assert summary["levels"][:2] == before[row["size_band"]]["levels"]
        assert [lv["stretch"] for lv in summary["levels"]] == [2.6, 2.8, 3.0]
        assert row["gamma_0"] == summary["gamma_0"]
