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


@pytest.mark.slow
def test_a_steady_case_converges_on_nested_sizes_to_the_strip_limit(tmp_path):
    # converge of a steady case: G(v) on one mesh refined twice (graded towards the
    # line), h -> 0 at each speed, then v -> 0; the estimate must bracket the strip's own
    # v -> 0 value, its wake column (closed_form.slow_crack_limit, H = 8 r: 1.9802)
    steady = Path(__file__).parents[1] / "cases" / "steady_strip.yaml"
    out = tmp_path / "study"
    overrides = set_args(
        f"mesh.cache_dir={tmp_path / 'meshes'}",
        "mesh.line_grading=0.0625",
        "steady.speeds=[0.3,0.01]",
    )
    cmd = softfoam("converge", steady, "--nested", "1.0", "--out", out, *overrides)
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    result = json.loads((out / "steady_convergence.json").read_text())
    assert result["nested"] and result["sizes"] == [1.0, 0.5, 0.25]
    assert [r["v"] for r in result["runs"]] == [[0.01, 0.3]] * 3
    g_slow = [r["G"][0] for r in result["runs"]]
    assert g_slow[0] > g_slow[1] > g_slow[2] > result["gamma_0"]  # from above, towards it
    limit = result["strip_limit"]["gamma_0"]
    assert abs(result["gamma_0"] - limit) <= result["error_estimate"] < 0.05 * limit
    assert result["bracketed"] and (out / "steady_convergence.png").is_file()
    # refused before any run: --nested on a time-stepped case, both --sizes and --nested
    for args in (["--nested", "1.0"], ["--nested", "1.0", "--sizes", "1", "0.5", "0.25"]):
        case = CASE if len(args) == 2 else steady
        proc = subprocess.run(softfoam("converge", case, *args), capture_output=True, text=True)
        assert proc.returncode == 2 and "--nested" in proc.stderr
