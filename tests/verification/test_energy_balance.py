"""The strip's energy balance: what the far field releases is the band left behind plus
what the viscous stress and the phase kinetics dissipate.

Under fixed grips (the hold) no work enters the strip, so the stored energy (strain plus
crack band) falls by exactly what the two rate terms dissipate, and for a steady crack
the same holds per unit advance: G_released = band_energy + viscous_dissipation +
kinetic_dissipation. The runner integrates the two dissipation powers over its accepted
steps (history.csv) and fits them per unit advance (summary.json); both are measured
independently of the stored energies, so the balance is a check, not an identity.

The tiny bulk strip with its viscosity raised to 0.02 (from 1e-4), so that the viscous
part is a sixth of the faster level's G_released and the kinetic part a sixth to a half:
a factor wrong in either breaks the balance by percents. Measured 2026-12-23: the rest is
-0.03 % and -0.07 % of G_released at stretches 2.3 and 2.6, and over the whole hold the
stored energy's fall and the dissipation differ by 2.5 % and 0.08 % (the time steps'
own error: backward Euler dissipates a little more than the rate terms measure).

That the rest is the time steps' error, and not a part missing from the balance, shows in
its convergence: under BDF2's local-error control it halves with the tolerance (measured
2026-12-23 at stretch 2.6: per unit advance 0.069 %, 0.035 %, 0.017 % of G_released, over
the hold -0.21 %, -0.10 %, -0.055 %, at tolerances 0.004, 0.002, 0.001), where a factor
wrong in a dissipation would leave a rest that does not shrink.
"""

import numpy as np
import pytest
from conftest import TINY_STRIP

import softfoam_app  # noqa: F401  (imports dolfinx_solver, where present, before dolfinx)
from softfoam_app.case.loading import load_case
from softfoam_app.io import results
from softfoam_app.runner import run_case


@pytest.fixture(scope="module")
def viscous_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("balance") / "run"
    case = load_case(
        TINY_STRIP,
        [
            "loading.hold_stretches=[2.3, 2.6]",
            "material.viscosity=0.02",
            "output.fields=false",
            f"mesh.cache_dir={out.parent / 'meshes'}",
        ],
    )
    return run_case(case, str(out), progress=False), out


def _over_the_hold(level_folder, ramp):
    """(fall of the stored energy, energy dissipated, the dissipation's record) from the
    hold's first record to the level's end, from its history.csv."""
    h = results.read_columns(level_folder / "history.csv", {})
    start = int(np.searchsorted(np.asarray(h["t"]), ramp - 1e-12))  # the hold's first record
    stored = np.asarray(h["strain_energy"]) + np.asarray(h["crack_energy"])
    spent = np.asarray(h["viscous_dissipation"]) + np.asarray(h["kinetic_dissipation"])
    return stored[start] - stored[-1], spent[-1] - spent[start], spent


def test_released_energy_is_the_band_plus_what_the_rate_terms_dissipate(viscous_run):
    summary, _ = viscous_run
    levels = summary["levels"]
    assert [lv["status"] for lv in levels] == ["steady", "steady"]
    for lv in levels:
        released = lv["G_released"]
        assert lv["viscous_dissipation"] > 0.03 * released
        assert lv["kinetic_dissipation"] > 0.02 * released
        balance = lv["energy_balance"]
        assert balance["accounted"] == pytest.approx(
            lv["band_energy"] + lv["viscous_dissipation"] + lv["kinetic_dissipation"]
        )
        assert abs(balance["relative_rest"]) < 3e-3, lv
    # the faster crack dissipates more, the viscous part most of all
    slow, fast = levels
    assert fast["viscous_dissipation"] > 3 * slow["viscous_dissipation"]


def test_over_the_hold_the_stored_energy_falls_by_what_is_dissipated(viscous_run):
    summary, out = viscous_run
    ramp = summary["case"]["loading"]["ramp_time"]
    for k in range(len(summary["levels"])):
        fall, dissipated, spent = _over_the_hold(out / f"level_{k:02d}", ramp)
        assert np.all(np.diff(spent) >= 0)  # a dissipation never runs backwards
        assert fall > 1.0  # the crack ran: most of the stored energy went
        assert dissipated == pytest.approx(fall, rel=0.04)


def _hold_balance(summary, out):
    """(rest per unit advance, relative gap over the hold) of a one-level run."""
    fall, dissipated, _ = _over_the_hold(out / "level_00", summary["case"]["loading"]["ramp_time"])
    return summary["levels"][0]["energy_balance"]["relative_rest"], (dissipated - fall) / fall


def test_the_rest_is_the_time_steps_error_it_halves_with_the_tolerance(tmp_path):
    gaps = []
    for tolerance in (4e-3, 2e-3):
        out = tmp_path / f"tol_{tolerance}"
        case = load_case(
            TINY_STRIP,
            [
                "loading.hold_stretches=[2.6]",
                "material.viscosity=0.02",
                "output.fields=false",
                "solver.time_scheme=bdf2",
                f"solver.error_tolerance={tolerance}",
                f"mesh.cache_dir={tmp_path / 'meshes'}",
            ],
        )
        summary = run_case(case, str(out), progress=False)
        assert summary["levels"][0]["status"] == "steady"
        gaps.append(_hold_balance(summary, out))
    (rest_a, hold_a), (rest_b, hold_b) = gaps
    assert 1e-4 < abs(hold_a) < 1e-2  # measurable, and small
    assert 0.35 < rest_b / rest_a < 0.65
    assert 0.35 < hold_b / hold_a < 0.65
