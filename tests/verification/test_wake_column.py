"""The far wake of a slow crack (materials/closed_form.broken_column, slow_crack_limit).

Far behind a steady crack the strip is a column: its phase-field profile across the line
is not the fully broken 1D profile, because opening it by a finite delta through material
whose stiffness g(phi) grows from the line costs strain energy; phi stays slightly above 0
on the line, which carries a small traction t. These tests hold the column to what any
solution of its equations must satisfy (virtual work, the limit of a wide opening) and
the slow-crack limit to its defining energy balance. The steady states on the bulk strip
converge to it as h -> 0 (docs/steady_state.md, benchmarks/steady_heights.py).
"""

import pytest

from softfoam_app.materials.closed_form import (
    broken_column,
    bulk_fracture_energy,
    slow_crack_limit,
    uniaxial_state,
)

MU, K, WC, KAPPA = 0.2, 200.0, 1.0, 1.0  # the shipped bulk strip's material
GAMMA = bulk_fracture_energy(WC, KAPPA)


def column(stretch, height=8.0):
    return broken_column(stretch, height, MU, K, WC, KAPPA)


def test_the_line_traction_is_the_slope_of_the_column_energy():
    # Virtual work: raising the top edge by d(top) = H/2 d(stretch) on both halves costs
    # 2 t d(top), so dE/d(stretch) = t H.
    height, step = 8.0, 0.01
    low, mid, high = column(2.0 - step), column(2.0), column(2.0 + step)
    slope = (high["energy"] - low["energy"]) / (2 * step)
    assert mid["traction"] > 0
    assert slope == pytest.approx(mid["traction"] * height, rel=5e-4)


def test_a_wider_opening_breaks_the_line_towards_the_1d_profile():
    columns = [column(s) for s in (2.0, 3.0, 4.0)]
    deficits = [GAMMA - c["crack_energy"] for c in columns]
    phis = [c["line_phi"] for c in columns]
    assert all(d > 0 for d in deficits)
    assert deficits[0] > deficits[1] > deficits[2]
    assert deficits[2] < 0.01 * GAMMA  # opened 12 r: within 1 % of the 1D profile
    assert phis[0] > phis[1] > phis[2] > 0
    # The wake's material relaxes sideways to nearly its stress-free stretch
    # sqrt(1 - mu/K) = 0.9995 as the line's traction falls.
    assert columns[0]["lateral_stretch"] < columns[2]["lateral_stretch"] < 0.9996


def test_the_slow_crack_limit_balances_the_far_field_with_the_wake():
    limit = slow_crack_limit(20.0, MU, K, WC, KAPPA)
    far_field = uniaxial_state(limit["stretch"], MU, K)["energy_density"] * 20.0
    assert far_field == pytest.approx(limit["gamma_0"], rel=1e-9)
    # Below the 1D profile on a strip of 20 r, by the unbroken line's saving (positive)
    # less the relaxed wake's prestress energy mu^2/(2K) per unit area (negative).
    assert limit["gamma_0"] < GAMMA
    assert limit["crack_energy"] + limit["strain_energy"] == pytest.approx(limit["gamma_0"])
    taller = slow_crack_limit(40.0, MU, K, WC, KAPPA)
    relaxed = MU**2 / (2 * K)
    assert limit["gamma_0"] + relaxed * 20 < taller["gamma_0"] + relaxed * 40 < GAMMA
