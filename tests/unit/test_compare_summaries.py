"""benchmarks/compare_summaries.py: the before/after check of a refactor finds every
difference in the physics and none in timings, versions or paths."""

import json

from benchmarks import compare_summaries


def write(folder, summary):
    folder.mkdir()
    (folder / "summary.json").write_text(json.dumps(summary))
    return str(folder)


SUMMARY = {
    "gamma_0": 0.5202,
    "levels": [{"v": 1.5, "status": "steady", "wall_seconds": 3.0}],
    "versions": {"softfoam": "0.1.0"},
    "mesh": {"file": "/a/mesh.msh", "dofs": 100},
}


def test_equal_up_to_timings_versions_and_paths(tmp_path, capsys):
    other = json.loads(json.dumps(SUMMARY))
    other["levels"][0]["wall_seconds"] = 99.0
    other["versions"]["softfoam"] = "9"
    other["mesh"]["file"] = "/b/mesh.msh"
    other["gamma_0"] *= 1 + 1e-12
    assert (
        compare_summaries.main([write(tmp_path / "a", SUMMARY), write(tmp_path / "b", other)]) == 0
    )
    assert "4 values compared, 0 differ" in capsys.readouterr().out


def test_a_changed_value_a_missing_key_and_a_length_are_reported(tmp_path, capsys):
    other = json.loads(json.dumps(SUMMARY))
    other["gamma_0"] = 0.53
    other["levels"][0]["status"] = "arrested"
    del other["mesh"]["dofs"]
    other["levels"].append({})
    assert (
        compare_summaries.main([write(tmp_path / "a", SUMMARY), write(tmp_path / "b", other)]) == 1
    )
    out = capsys.readouterr().out
    assert "gamma_0: 0.5202 before, 0.53 after" in out
    assert "mesh.dofs: only in before" in out
    assert "levels: 1 items before, 2 after" in out
