"""The reduced strip's case keys: refused where they cannot be used, and a run's own
case.resolved.yaml (every default written out) read back as the same case."""

from pathlib import Path

import pytest
from conftest import TINY_HONEYCOMB

from softfoam_app.case.loading import case_from_dict, load_case
from softfoam_app.errors import CaseError


def test_the_resolved_case_of_a_fully_resolved_lattice_reads_back_as_itself():
    case = load_case(str(TINY_HONEYCOMB))
    assert case.geometry.resolved_rows is None
    dump = case.model_dump(mode="json")
    assert "continuum" in dump["geometry"]  # the defaults, as case.resolved.yaml has them
    assert case_from_dict(dump) == case


def test_fit_settings_without_a_reduced_strip_are_refused_with_the_key():
    with pytest.raises(CaseError, match=r"geometry\.continuum: .* never used; give resolved_rows"):
        load_case(str(TINY_HONEYCOMB), ["geometry.continuum.max_stretch=2.4"])


@pytest.mark.parametrize("rows", [0, 99])
def test_a_band_of_no_rows_or_taller_than_the_strip_is_refused(rows):
    with pytest.raises(CaseError, match=r"geometry\.resolved_rows"):
        load_case(str(TINY_HONEYCOMB), [f"geometry.resolved_rows={rows}"])


class _Meshing(Exception):
    """Raised where the run would mesh: what comes before it is all the test needs."""


def _warnings_before_meshing(case, stretches, monkeypatch, tmp_path, capsys) -> str:
    """What a run of case prints before it would mesh (its hold levels given)."""
    from mpi4py import MPI

    from softfoam_app import runner

    def meshing(case, comm):
        raise _Meshing

    monkeypatch.setattr(runner, "hold_levels", lambda case, comm: (stretches, None))
    monkeypatch.setattr(runner, "build_domain", meshing)
    with pytest.raises(_Meshing):
        runner._run_case(case, tmp_path / "out", MPI.COMM_WORLD, None, "softfoam run", False)
    return capsys.readouterr().err


@pytest.mark.parametrize(
    "kind, warned", [("honeycomb_armchair", True), ("honeycomb_zigzag", False)]
)
def test_a_reduced_strip_of_a_lattice_it_is_not_validated_for_warns(
    kind, warned, monkeypatch, tmp_path, capsys
):
    from types import SimpleNamespace

    from softfoam_app import runner

    overrides = [f"geometry.kind={kind}", "geometry.cells_y=4", "geometry.resolved_rows=2"]
    if kind == "honeycomb_armchair":
        overrides.append("geometry.half_model=false")
    case = load_case(str(TINY_HONEYCOMB), overrides)
    fit = SimpleNamespace(
        errors={"uniaxial": {"W_eff": 1e-4}, "lateral": {"stiffness_ratio": [0.9, 1.1]}},
        law=SimpleNamespace(knots=[1.0, 3.6]),
        stretches=[3.6],
    )
    monkeypatch.setattr(runner, "fit_for_case", lambda case, stretches, comm: fit)
    err = _warnings_before_meshing(case, [3.2, 3.6], monkeypatch, tmp_path, capsys)
    message = "validated against the resolved lattice for honeycomb_zigzag only"
    assert (message in err) == warned, err


@pytest.mark.parametrize(
    "rows, behind, ahead, warned",
    [
        (8, 4, 8, []),
        (16, 4, 16, ["resolved_behind"]),
        (16, 12, 16, []),
        (32, 4, 12, ["resolved_behind", "cells_x"]),
        (32, 16, 12, ["cells_x"]),
        (32, 16, 28, []),
    ],
)
def test_a_treadmill_strip_unlike_the_validated_ones_warns(rows, behind, ahead, warned):
    """The band's start at least 0.28 H behind the pre-crack's tip (4 cells on 8 rows, 16
    on 32) and the strip 0.5 H ahead of it (docs/theory/reduced_strip.md, "A treadmill")."""
    from softfoam_app.runner import treadmill_problems

    case = load_case(
        str(Path(__file__).parents[2] / "cases" / "honeycomb_zigzag.yaml"),
        [
            "geometry.resolved_rows=4",
            f"geometry.cells_y={rows}",
            f"geometry.resolved_behind={behind}",
            "geometry.precrack_cells=32",
            f"geometry.cells_x={32 + ahead}",
            "mesh.periodic=true",
            "loading.treadmill_path=100",
        ],
    )
    problems = treadmill_problems(case)
    assert [p.split(" ")[0].split(".")[1] for p in problems] == warned, problems
    if "resolved_behind" in warned:
        assert f"set resolved_behind to {4 * rows // 8} or more" in problems[0]
    if "cells_x" in warned:
        assert "give cells_x of precrack_cells + 28 or more" in problems[-1]
    no_treadmill = case.model_copy(
        update={"loading": case.loading.model_copy(update={"treadmill_path": None})}
    )
    assert treadmill_problems(no_treadmill) == []
