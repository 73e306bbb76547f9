"""benchmarks/lattice_heights.py: levels run one a folder make one height's Gamma_0."""

import json

import pytest

from benchmarks import lattice_heights

CELL = 12.6  # the zigzag cell's height at l = 4.2 r


def _case(rows: int) -> dict:
    geometry = {"kind": "honeycomb_zigzag", "cells_x": 24, "cells_y": rows, "precrack_cells": 2}
    return {"geometry": {**geometry, "resolved_rows": None}}


def _level(G: float, v: float, status: str = "steady") -> dict:
    return {
        "stretch": G,
        "G": G,
        "v": v,
        "status": status,
        "G_released": G - 0.01,
        "band_energy": 0.1,
        "velocity_fit": {"speed_change": 1.0, "v_batch_stderr": 0.1},
        "wall_seconds": 60.0,
    }


def _run(tmp_path, name: str, rows: int, levels: list[dict]):
    folder = tmp_path / name
    folder.mkdir()
    summary = {
        "case": _case(rows),
        "lattice": {"height": CELL * rows},
        "mesh": {"dofs": 1000 * rows},
        "levels": levels,
    }
    (folder / "summary.json").write_text(json.dumps(summary))
    return folder


def test_levels_of_one_height_in_two_folders_make_one_fit(tmp_path):
    # G = 0.7 + 0.04 v through both levels: the fit's intercept is 0.7, in either order
    a = _run(tmp_path, "a", 16, [_level(0.90, 5.0)])
    b = _run(tmp_path, "b", 16, [_level(1.02, 8.0), _level(1.5, 0.0, status="arrested")])
    for folders in ([a, b], [b, a]):
        result = lattice_heights.study(folders)
        (row,) = result["rows"]
        assert row["height"] == 16
        assert row["gamma_0"] == pytest.approx(0.70)
        assert sorted(row["curve"]) == [[5.0, 0.90], [8.0, 1.02]]
        assert row["wall_seconds"] == pytest.approx(180.0)
        assert len(row["folders"]) == 2
        # each v moved by its batch error 0.1, the line through the moved points
        shift_a = 1.02 - 8.0 * 0.12 / 2.9 - 0.70  # v = 5.1, 8
        shift_b = 0.90 - 5.0 * 0.12 / 3.1 - 0.70  # v = 5, 8.1
        assert row["gamma_0_speed_error"] == pytest.approx(
            (shift_a**2 + shift_b**2) ** 0.5, rel=1e-9
        )


def test_a_height_with_one_steady_level_has_no_gamma_0_and_the_study_says_so(tmp_path):
    one = _run(tmp_path, "one", 16, [_level(0.9, 5.0)])
    two = _run(tmp_path, "two", 8, [_level(0.8, 5.0), _level(0.9, 7.5)])
    result = lattice_heights.study([one, two])
    rows = {r["height"]: r for r in result["rows"]}
    assert rows[16]["gamma_0"] is None
    assert "needs at least two steady levels" in rows[16]["fit"]["status"]
    assert rows[8]["gamma_0"] == pytest.approx(0.6)
    assert result["doublings"] == []  # one height with a Gamma_0


def test_reference_heights_come_in_where_no_folder_has_them(tmp_path):
    run = _run(tmp_path, "r", 16, [_level(0.90, 5.0), _level(1.02, 8.0)])
    ref = tmp_path / "strip_size.json"
    ref.write_text(
        json.dumps(
            {
                "runs": [
                    {
                        "folder": f"results/hc_{h}",
                        "height": CELL * h,
                        "gamma_0": g,
                        "levels": [
                            {"G": g + 0.2, "v": 5.0, "G_released": g + 0.2, "crack_energy": 0.1}
                        ],
                    }
                    for h, g in ((8, 0.65), (16, 9.99), (4, 0.58))
                ]
            }
        )
    )
    result = lattice_heights.study([run], ref, ["results/hc_4", "results/hc_8", "results/hc_16"])
    assert [r["height"] for r in result["rows"]] == [4, 8, 16]
    assert [r["gamma_0"] for r in result["rows"]] == pytest.approx([0.58, 0.65, 0.70])
    change = result["doublings"][-1]["change_per_doubling"]
    assert change == pytest.approx(0.70 / 0.65 - 1)
    with pytest.raises(SystemExit, match="no run of folder"):
        lattice_heights.study([run], ref, ["results/hc_32"])


def test_steady_only_leaves_the_levels_flagged_unsteady_out_of_the_fit(tmp_path):
    # the two steady levels on G = 0.7 + 0.04 v; the flagged one ran fast, off that line
    flagged = {**_level(1.02, 10.0), "unsteady": "the crack ran 20% faster ..."}
    run = _run(tmp_path, "r", 16, [_level(0.90, 5.0), flagged, _level(0.96, 6.5)])
    every = lattice_heights.study([run])["rows"][0]
    assert every["gamma_0"] > 0.72
    steady = lattice_heights.study([run], steady_only=True)["rows"][0]
    assert steady["gamma_0"] == pytest.approx(0.70)
    assert [lv["status"] for lv in steady["levels"]] == ["steady", "unsteady", "steady"]
