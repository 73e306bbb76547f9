"""Hold levels given as G: the stretch solved from W_eff reproduces the G asked for."""

from __future__ import annotations

import pytest

from softfoam_app.case.loading import case_from_dict
from softfoam_app.errors import CaseError
from softfoam_app.materials.closed_form import uniaxial_state
from softfoam_app.runner import hold_levels


def bulk(loading):
    return case_from_dict(
        {
            "geometry": {"kind": "bulk_strip"},
            "mesh": {},
            "material": {},
            "loading": loading,
            "solver": {},
            "output": {},
        }
    )


def test_stretches_solved_from_G_reproduce_it():
    case = bulk({"hold_G": [2.2, 3.0, 4.5]})
    stretches, record = hold_levels(case)
    assert record["hold_G"] == [2.2, 3.0, 4.5] and record["stretches"] == stretches
    for g, s in zip([2.2, 3.0, 4.5], stretches):
        w = uniaxial_state(s, 0.2, 200.0)["energy_density"]
        assert w * case.geometry.height == pytest.approx(g, rel=1e-5)


def test_stretches_pass_through():
    assert hold_levels(bulk({"hold_stretches": [1.8, 2.0]})) == ([1.8, 2.0], None)


@pytest.mark.parametrize(
    "loading, message",
    [
        ({"hold_G": [2.0], "hold_stretches": [1.8]}, "loading.hold_G: give either hold_G or"),
        ({"hold_stretches": None}, "loading.hold_stretches: give the hold levels"),
        ({"hold_G": [2.0, 2.0]}, "loading.hold_G: hold_G .* repeats a value"),
        ({"hold_G": [-1.0]}, "loading.hold_G.0: Input should be greater than 0"),
    ],
)
def test_bad_hold_levels(loading, message):
    with pytest.raises(CaseError, match=message):
        bulk(loading)
