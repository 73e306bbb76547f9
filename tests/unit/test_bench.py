"""The benchmark's bookkeeping on synthetic records: Pareto front, errors, ratios, table."""

from pathlib import Path

import pytest

from benchmarks import bench


def _row(name, scene, elements, resolution, wall, gamma_0, **extra):
    row = {
        "name": name,
        "scene": scene,
        "elements": elements,
        "resolution": resolution,
        "wall_seconds": wall,
        "gamma_0": gamma_0,
        "gamma_0_stderr": None,
        "gamma_bulk_analytic": 2.0268,
        "dofs": int(1000 / resolution**2),
        "peak_memory_mb": 200.0 / resolution,
        "cells": 10,
        "accepted_steps": 100,
        "rejected_steps": 1,
        "newton_iterations": 400,
        "newton_per_step": 4.0,
        "linear_iterations": 400,
        "levels_fitted": 3,
    }
    row.update(extra)
    return row


def test_pareto_front_keeps_only_undominated_points_sorted_by_cost():
    points = [
        (10.0, 0.30),
        (20.0, 0.10),
        (15.0, 0.35),
        (40.0, 0.02),
        (30.0, 0.10),
        (5.0, float("nan")),
        (50.0, 0.02),
    ]
    # (15, .35) is beaten by (10, .30); (30, .10) by (20, .10); (50, .02) by (40, .02);
    # the NaN point is never on the front.
    assert bench.pareto_front(points) == [0, 1, 3]


def test_pareto_front_keeps_exact_ties_and_a_single_point():
    assert bench.pareto_front([(1.0, 1.0), (1.0, 1.0)]) == [0, 1]
    assert bench.pareto_front([(3.0, 0.5)]) == [0]
    assert bench.pareto_front([]) == []


def test_errors_ratios_and_front_per_scene():
    rows = [
        _row("bulk_P1P1_h0.5", "bulk", "P1P1", 0.5, 10.0, 2.0268 * 1.3),
        _row("bulk_P1P1_h0.25", "bulk", "P1P1", 0.25, 80.0, 2.0268 * 1.1),
        _row("bulk_P2P1_h0.5", "bulk", "P2P1", 0.5, 40.0, 2.0268 * 1.15),
        _row("bulk_P2P1_h0.35", "bulk", "P2P1", 0.35, 100.0, 2.0268 * 1.12),
        _row("honeycomb_P1P1_n2", "honeycomb", "P1P1", 0.5, 30.0, 6.0),
        _row("honeycomb_P1P1_n3", "honeycomb", "P1P1", 1 / 3, 90.0, 5.0),
        _row("bulk_failed", "bulk", "P1P1", 0.7, 5.0, None),
    ]
    bench.analyse(rows)
    by = {r["name"]: r for r in rows}
    assert by["bulk_P1P1_h0.5"]["gamma_0_error"] == pytest.approx(0.3)
    assert by["bulk_failed"]["gamma_0_error"] is None
    # The honeycomb's reference is its finest run.
    assert by["honeycomb_P1P1_n2"]["gamma_0_error"] == pytest.approx(0.2)
    assert by["honeycomb_P1P1_n3"]["gamma_0_error"] == 0.0
    # Baseline: P1P1 at the coarsest resolution of each scene that has a Gamma_0 or not.
    assert by["bulk_P2P1_h0.5"]["baseline"] == "bulk_failed"
    rows = [r for r in rows if r["name"] != "bulk_failed"]
    bench.analyse(rows)
    by = {r["name"]: r for r in rows}
    assert by["bulk_P2P1_h0.5"]["baseline"] == "bulk_P1P1_h0.5"
    assert by["bulk_P1P1_h0.25"]["wall_seconds_ratio"] == pytest.approx(8.0)
    assert by["bulk_P1P1_h0.25"]["error_ratio"] == pytest.approx(1 / 3)
    assert by["bulk_P1P1_h0.25"]["dofs_ratio"] == pytest.approx(4.0)
    assert by["honeycomb_P1P1_n3"]["wall_seconds_ratio"] == pytest.approx(3.0)
    # Front: the 0.35 P2P1 run is slower and less accurate than P1P1 at 0.25.
    assert {r["name"] for r in rows if r["pareto"]} == {
        "bulk_P1P1_h0.5",
        "bulk_P2P1_h0.5",
        "bulk_P1P1_h0.25",
        "honeycomb_P1P1_n2",
    }
    table = bench.format_table(rows)
    assert table.count("\n") == len(rows) + 1
    line = next(l for l in table.splitlines() if "bulk_P2P1_h0.35" in l)
    assert line.rstrip().endswith("|  |") and "+12.0%" in line


def test_log_view_phases():
    text = """\
MatSolve            1594 1.0 5.1919e-01 1.0 6.47e+08 1.0 0.0e+00 0.0e+00 0.0e+00  3 52  0
MatLUFactorSym      1594 1.0 1.9144e+00 1.0 0.00e+00 0.0 0.0e+00 0.0e+00 0.0e+00 11  0  0
MatLUFactorNum      1594 1.0 4.4388e+00 1.0 2.72e+08 1.0 0.0e+00 0.0e+00 0.0e+00 25 22  0
SNESSolve            402 1.0 1.6299e+01 1.0 1.25e+09 1.0 0.0e+00 0.0e+00 0.0e+00 94 100 0
SNESFunctionEval    1996 1.0 1.9268e+00 1.0 0.00e+00 0.0 0.0e+00 0.0e+00 0.0e+00 11  0  0
SNESJacobianEval    1594 1.0 6.3850e+00 1.0 2.94e+08 1.0 0.0e+00 0.0e+00 0.0e+00 37 24  0
"""
    phases = bench.phase_times(bench.parse_log_view(text))
    assert phases["assembly"] == pytest.approx(1.9268 + 6.3850)
    assert phases["factorisation"] == pytest.approx(1.9144 + 4.4388)
    assert phases["solve"] == pytest.approx(0.51919)
    assert phases["lu_factorisations"] == 1594 and phases["snes_total"] == pytest.approx(16.299)
    assert bench.phase_times({}) == {}
    # 1594 factorisations of 3.988 ms on average, plus 0.519 s of triangular solves
    assert bench.lu_cost(phases) == pytest.approx(1594 * (1 + 0.51919 / (1.9144 + 4.4388)))
    assert bench.lu_cost({"lu_factorisations": None}) is None


def test_log_view_phases_count_superlu_dist_factorisations():
    # SuperLU_DIST logs its factorisations as MatLUFactor; the 89 MatLUFactorNum are the
    # effective-energy solves, which use the default package
    text = """\
MatSolve            1427 1.0 1.0523e+00 1.0 6.60e+05 1.0 0.0e+00 0.0e+00 0.0e+00  3  2  0
MatLUFactor         1338 1.0 2.1409e+01 1.0 0.00e+00 0.0 0.0e+00 0.0e+00 0.0e+00 57  0  0
MatLUFactorSym         1 1.0 4.8459e-04 1.0 0.00e+00 0.0 0.0e+00 0.0e+00 0.0e+00  0  0  0
MatLUFactorNum        89 1.0 1.9093e-02 1.0 4.81e+04 1.0 0.0e+00 0.0e+00 0.0e+00  0  0  0
SNESSolve            727 1.0 3.3457e+01 1.0 3.55e+07 1.0 0.0e+00 0.0e+00 0.0e+00 89 100 0
"""
    phases = bench.phase_times(bench.parse_log_view(text))
    assert phases["factorisation"] == pytest.approx(21.409 + 4.8459e-4 + 1.9093e-2)
    assert phases["lu_factorisations"] == 1338 + 89
    no_lu = bench.phase_times({"SNESSolve": {"seconds": 1.0, "count": 1}})
    assert no_lu["lu_factorisations"] is None and no_lu["factorisation"] == 0


def test_baseline_is_monolithic_p1p1_and_configurations_name_the_strategy():
    rows = [
        _row("bulk_P1P1_staggered_h0.7", "bulk", "P1P1", 0.7, 50.0, 2.5, strategy="staggered"),
        _row("bulk_P1P1_h0.5", "bulk", "P1P1", 0.5, 10.0, 2.6),
    ]
    bench.analyse(rows)
    assert rows[0]["baseline"] == "bulk_P1P1_h0.5"
    assert rows[0]["wall_seconds_ratio"] == pytest.approx(5.0)
    full = {c["name"]: c for c in bench.configurations(quick=False)}
    assert "solver.strategy=staggered" in full["bulk_P1P1_staggered_h0.5"]["overrides"]
    quick = bench.configurations(quick=True)
    assert all(not any(o.startswith("solver.strategy") for o in c["overrides"]) for c in quick)
    assert len({c["name"] for c in quick}) == len(quick)


@pytest.mark.parametrize("quick", [True, False])
def test_every_configuration_is_a_valid_case(quick):
    """Each run's overrides load against its case file (a P2P1 or MINI row must switch the
    case's P1P1 pressure stabilisation off, which the schema allows for P1P1 only)."""
    from softfoam_app.case.loading import load_case

    root = Path(bench.__file__).resolve().parent.parent
    for config in bench.configurations(quick=quick):
        case = load_case(root / config["case"], config["overrides"])
        assert case.solver.elements == config["elements"], config["name"]


def test_steady_rows_are_set_against_the_cheapest_time_stepping_as_accurate():
    g = 2.0268
    stepping = [  # the finest is slower and less accurate than the middle one
        _row("bulk_P1P1_h0.5", "bulk", "P1P1", 0.5, 10.0, g * 1.3, lu_factorisations=100),
        _row("bulk_P1P1_h0.25", "bulk", "P1P1", 0.25, 80.0, g * 1.04, lu_factorisations=400),
        _row("bulk_P1P1_h0.125", "bulk", "P1P1", 0.125, 300.0, g * 0.92, lu_factorisations=900),
    ]
    steady = [
        _row("steady_h0.5", "steady", "P1P1", 0.5, 4.0, g * 1.1, lu_factorisations=50),
        _row("steady_h0.25", "steady", "P1P1", 0.25, 8.0, g * 0.97, lu_factorisations=60),
        _row("steady_h0.35", "steady", "P1P1", 0.35, 6.0, g * 1.3, lu_factorisations=55),
    ]
    for row in stepping:
        row["strategy"] = "monolithic"
    for row in steady:
        row["strategy"] = "steady"
    pairs = {c["steady"]: c for c in bench.equal_error(bench.analyse([*stepping, *steady]))}
    assert pairs["steady_h0.5"]["error"] == pytest.approx(0.1)
    assert pairs["steady_h0.5"]["time_stepping"] == "bulk_P1P1_h0.25"  # not the 300 s run
    assert pairs["steady_h0.5"]["wall_ratio"] == pytest.approx(80.0 / 4.0)
    assert pairs["steady_h0.5"]["factorisation_ratio"] == pytest.approx(400 / 50)
    assert pairs["steady_h0.35"]["time_stepping"] == "bulk_P1P1_h0.5"  # equal error counts
    # 3 % is better than every time-stepping row: nothing to set it against.
    assert pairs["steady_h0.25"]["time_stepping"] is None
    assert pairs["steady_h0.25"]["wall_ratio"] is None


def test_three_size_extrapolations_of_both_methods():
    g, sizes = 2.0268, (0.5, 0.3535534, 0.25)
    steady = [  # G0 + 0.4 h^2 at each size: the limit is G0 at order 2
        _row(f"steady_h{h}", "steady", "P1P1", h, 5.0, g + 0.4 * h**2, lu_factorisations=10)
        for h in sizes
    ]
    stepping = [  # G(v) = G0 + 0.4 h^2 + 0.5 v at two speeds per size
        _row(
            f"bulk_P1P1_h{h}",
            "bulk",
            "P1P1",
            h,
            20.0,
            g,
            strategy="monolithic",
            lu_factorisations=None,
            curve=[[v, g + 0.4 * h**2 + 0.5 * v] for v in (0.2, 1.0)],
        )
        for h in sizes
    ]
    found = bench.three_size(bench.analyse([*steady, *stepping]))
    result = {e["method"]: e for e in found}
    assert len(found) == 2 and result["steady"]["sizes"] == list(sizes)
    assert result["steady"]["gamma_0"] == pytest.approx(g, rel=1e-4)
    assert result["steady"]["order"] == pytest.approx(2.0, rel=1e-3)
    assert result["steady"]["wall_seconds"] == 15.0 and result["steady"]["factorisations"] == 30
    assert result["time_stepping"]["gamma_0"] == pytest.approx(g, rel=1e-4)
    assert result["time_stepping"]["factorisations"] is None


def test_solver_phases_splits_a_run_by_phase(tmp_path, capsys):
    import json

    from benchmarks import solver_phases

    log = """\
MatSolve             200 1.0 1.0000e+00 1.0 6.47e+08 1.0 0.0e+00 0.0e+00 0.0e+00  3 52  0
MatLUFactorSym        50 1.0 2.0000e+00 1.0 0.00e+00 0.0 0.0e+00 0.0e+00 0.0e+00 11  0  0
MatLUFactorNum       200 1.0 4.0000e+00 1.0 2.72e+08 1.0 0.0e+00 0.0e+00 0.0e+00 25 22  0
MatCreateSubMats     200 1.0 5.0000e-01 1.0 0.00e+00 0.0 0.0e+00 0.0e+00 0.0e+00  3  0  0
SNESFunctionEval     300 1.0 1.5000e+00 1.0 0.00e+00 0.0 0.0e+00 0.0e+00 0.0e+00 11  0  0
SNESJacobianEval     200 1.0 3.0000e+00 1.0 2.94e+08 1.0 0.0e+00 0.0e+00 0.0e+00 37 24  0
"""
    for name, solve in (("a", 20.0), ("b", 10.0)):
        folder = tmp_path / name
        folder.mkdir()
        level = {"solver": {"newton_iterations": 200, "accepted_steps": 80}, "final_tip": 1.0}
        summary = {"ranks": 1, "levels": [level], "wall_seconds": {"solve": solve}}
        (folder / "summary.json").write_text(json.dumps(summary))
        (tmp_path / f"{name}.log_view.txt").write_text(log)
    out = tmp_path / "phases.json"
    solver_phases.main([f"a={tmp_path / 'a'}", f"b={tmp_path / 'b'}", "--json", str(out)])
    rows = json.loads(out.read_text())
    assert [r["speed_up"] for r in rows] == [1.0, 2.0]
    assert rows[0]["analyses"] == 50
    assert rows[0]["ms_per_iteration"]["lu_numeric"] == pytest.approx(20.0)
    assert rows[0]["ms_per_iteration"]["submatrix"] == pytest.approx(2.5)
    assert rows[1]["ms_per_iteration"]["solve"] == pytest.approx(50.0)
    assert "b " in capsys.readouterr().out
    with pytest.raises(SystemExit, match="no -log_view output"):
        solver_phases.main([f"c={tmp_path / 'a' / 'missing'}"])
    # a kept summary with its log beside it, as in docs/results
    (tmp_path / "k.summary.json").write_text((tmp_path / "a" / "summary.json").read_text())
    (tmp_path / "k.log_view.txt").write_text(log)
    solver_phases.main([f"k={tmp_path / 'k.summary.json'}", "--json", str(out)])
    assert json.loads(out.read_text())[0]["analyses"] == 50
