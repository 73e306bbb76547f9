"""`softfoam converge --heights`: the strip-height study on the tiny strip (seconds a
height): each height's case scaled, the table, reuse of finished heights, and the
refusals before any run. The arithmetic is checked against closed forms in
tests/unit/test_heights.py."""

import json
import subprocess
from pathlib import Path

import pytest
from conftest import TINY_STRIP, set_args, softfoam

LEVELS = "loading.hold_G=[3.2,3.6]"


def _heights(tmp: Path, *extra: str, levels: str = LEVELS) -> subprocess.CompletedProcess:
    return subprocess.run(
        softfoam(
            "converge",
            TINY_STRIP,
            "--heights",
            "6",
            "12",
            "--out",
            tmp / "study",
            *extra,
            *set_args(
                f"mesh.cache_dir={tmp / 'meshes'}",
                "loading.hold_stretches=null",
                levels,
                "output.fields=false",
            ),
        ),
        capture_output=True,
        text=True,
        timeout=600,
    )


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("heights")
    proc = _heights(tmp)
    assert proc.returncode == 0, proc.stderr
    return tmp, proc, json.loads((tmp / "study" / "heights.json").read_text())


def test_each_height_runs_its_scaled_strip(study):
    _, proc, result = study
    # the tiny strip: H 8, a 4 r pre-crack, 16 r of path ahead, max_time 60
    expected = {6.0: (3.0, 15.0, 45.0), 12.0: (6.0, 30.0, 90.0)}
    assert [r["height"] for r in result["rows"]] == [6.0, 12.0]
    for row in result["rows"]:
        summary = json.loads((Path(row["folder"]) / "summary.json").read_text())
        geo, load = summary["case"]["geometry"], summary["case"]["loading"]
        pre, length, max_time = expected[row["height"]]
        assert geo["height"] == row["height"]
        assert (geo["precrack_length"], geo["length"], load["max_time"]) == (pre, length, max_time)
        # one height finished before the second: no Gamma_0 trend to shift the levels by
        assert row["level_shift"] == 0.0 and load["hold_G"] == [3.2, 3.6]
        assert row["gamma_0"] == summary["gamma_0"]
        assert [lv["G"] for lv in row["levels"]] == [lv["G"] for lv in summary["levels"]]
    (doubling,) = result["doublings"]
    g6, g12 = (r["gamma_0"] for r in result["rows"])
    assert doubling["change_per_doubling"] == pytest.approx(g12 / g6 - 1)
    assert "a doubling" in proc.stdout and "power law" in proc.stdout
    assert (Path(result["rows"][0]["folder"]).parent / "heights.png").stat().st_size > 0


def test_each_height_has_the_far_field_its_gamma_0_holds(study):
    # G = W_eff H of the uncracked strip at stretch 1 + e is the height's Gamma_0, and the
    # taller strip holds it at a smaller stretch; two heights are too few for its laws
    from softfoam_app.case.loading import load_case
    from softfoam_app.measure.effective import effective_energies_at

    tmp, proc, result = study
    strains = [r["far_field_strain"] for r in result["rows"]]
    assert 0 < strains[1] < strains[0]
    for row in result["rows"]:
        case = load_case(str(Path(row["folder"]) / "case.resolved.yaml"))
        (W,) = effective_energies_at(case, [1.0 + row["far_field_strain"]])["W_eff"]
        assert W * row["height_r"] == pytest.approx(row["gamma_0"], rel=1e-4)
    assert "fewer than three" in result["laws"]["far_field_strain"]["status"]
    assert "far-field strain" in proc.stdout


def test_finished_heights_are_reused(study):
    tmp, _, result = study
    proc = _heights(tmp)
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr.count("reusing") == 2
    assert json.loads((tmp / "study" / "heights.json").read_text()) == result


@pytest.mark.parametrize(
    ("extra", "levels", "message"),
    [
        ([], "loading.hold_stretches=[1.8,2.3]", "give loading.hold_G"),
        (["--sizes", "0.5"], LEVELS, "not both"),
        (["--heights", "6", "6"], LEVELS, "at least two different heights"),
    ],
)
def test_refused_before_any_run(tmp_path, extra, levels, message):
    proc = _heights(tmp_path, *extra, levels=levels)
    assert proc.returncode == 2, proc.stderr
    assert message in proc.stderr
    assert not (tmp_path / "study").exists()


def test_a_height_stopped_part_way_goes_on_from_its_finished_levels(study):
    """The tallest height as if stopped after its first level: the study, run again, keeps
    that level's files and runs only the second, to the same answer (in the module's study
    folder, which ends finished again)."""
    import shutil

    tmp, _, result = study
    sub = tmp / "study" / "H_12"
    summary = json.loads((sub / "summary.json").read_text())
    summary["levels"] = summary["levels"][:1]
    summary["status"] = "interrupted"
    (sub / "summary.json").write_text(json.dumps(summary))
    shutil.rmtree(sub / "level_01")
    kept = (sub / "level_00" / "history.csv").stat().st_mtime_ns
    proc = _heights(tmp)
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr.count("reusing") == 1 and "going on with" in proc.stderr
    assert (sub / "level_00" / "history.csv").stat().st_mtime_ns == kept
    again = json.loads((tmp / "study" / "heights.json").read_text())
    for row, ref in zip(again["rows"], result["rows"]):
        assert [lv["v"] for lv in row["levels"]] == pytest.approx(
            [lv["v"] for lv in ref["levels"]], rel=1e-6
        )
        assert row["gamma_0"] == pytest.approx(ref["gamma_0"], rel=1e-6)
