"""benchmarks/chapter2_claims.py: the claims tables from sweep tables, the 8-row column
beside the small strip's, and the points kept from an earlier run."""

import json
import sys

import pytest

from benchmarks import chapter2_claims


def _sweep(folder, key, rows, extra=None):
    folder.mkdir(parents=True)
    points = [
        {
            "point": k + 1,
            "values": {key: x, **(extra or {})},
            "gamma_0": g,
            "gamma_0_stderr": None,
            "status": "done" if g else "pending",
            "steady_levels": 2 if g else None,
            "folder": f"points/{k}",
        }
        for k, (x, g) in enumerate(rows)
    ]
    (folder / "sweep.json").write_text(json.dumps({"points": points}))


def test_the_tall_column_stands_beside_the_small_strip_with_its_own_fit(
    tmp_path, monkeypatch, capsys
):
    sweeps = tmp_path / "sweeps"
    zigzag = {"geometry.kind": "honeycomb_zigzag"}
    small = [(3.0, 0.35), (4.2, 0.52), (5.4, 0.69), (6.6, 0.88)]
    _sweep(sweeps / "fig2_5a_small", "geometry.ligament_length", small, zigzag)
    # 8 rows: Gamma_0 = 0.02 + 0.14 l exactly, one point not finished
    tall = [(3.0, 0.44), (4.2, 0.608), (5.4, 0.776), (6.6, None)]
    _sweep(sweeps / "fig2_5a_tall", "geometry.ligament_length", tall)
    out = tmp_path / "out"
    monkeypatch.setattr(
        sys, "argv", ["chapter2_claims", "--sweeps", str(sweeps), "--out", str(out)]
    )

    assert chapter2_claims.main() == 0

    text = capsys.readouterr().out
    assert "| 4.2 | 0.5200 | 0.6080 | 1.169 |" in text
    assert "| 6.6 | 0.8800 | not run | - |" in text
    claims = json.loads((out / "claims.json").read_text())
    fit = claims["fig2_5a_tall"]["fit"]
    assert fit["slope"] == pytest.approx(0.14) and fit["intercept"] == pytest.approx(0.02)
    assert fit["r2"] == pytest.approx(1.0) and fit["points"] == 3
    assert (out / "claims.md").read_text().strip() == text.strip()


def test_points_kept_from_an_earlier_run_fill_the_gaps_and_are_marked(
    tmp_path, monkeypatch, capsys
):
    sweeps, earlier = tmp_path / "sweeps", tmp_path / "earlier"
    earlier.mkdir()
    table = {
        "base": "cases/honeycomb_zigzag.yaml",
        "set": {"geometry.volume_fraction": 0.2},
        "points": [
            {
                "values": {"geometry.kind": "square"},
                "gamma_0": 1.26,
                "status": "done",
                "steady_levels": 3,
                "folder": "points/0",
            },
        ],
    }
    (earlier / "fig2_7_small.json").write_text(json.dumps(table))
    monkeypatch.setattr(
        sys,
        "argv",
        [
            "chapter2_claims",
            "--sweeps",
            str(sweeps),
            "--earlier",
            str(earlier),
            "--out",
            str(tmp_path / "out"),
        ],
    )

    assert chapter2_claims.main() == 0

    # alpha from the table's set (fraction 0.2) and the base case's ligament length (4.2 r)
    assert "| square | 3 | 1.2600* | 1.500 |" in capsys.readouterr().out
