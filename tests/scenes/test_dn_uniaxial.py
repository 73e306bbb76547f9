"""The DN-gel law in uniaxial tension: Fig. 5.8's calibration, the hysteresis, the limits."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from softfoam_app.case.loading import case_from_dict
from softfoam_app.case.material import DNGel
from softfoam_app.cli import main
from softfoam_app.errors import CaseError
from softfoam_app.materials import dn_gel as law
from softfoam_app.scenes.uniaxial import CASE, UniaxialLoading, curve

CASE_FILE = Path(__file__).resolve().parents[2] / "cases" / "dn_gel_uniaxial.yaml"
FIG_5_8 = [0.5, 0.05, 0.005, 0.0005]


@pytest.fixture(scope="module")
def family():
    """The four Fig. 5.8 curves with the DNGel defaults (mu1 = 1)."""
    return [curve(DNGel(second_network_modulus=mu2), UniaxialLoading()) for mu2 in FIG_5_8]


def test_the_four_curves_share_the_yield_stress(family):
    for result in family:
        assert result["yield_stress"] == pytest.approx(0.75, rel=0.02)
        # a true yield: the curve falls after the peak and the plateau end is reached
        assert result["damage_at_turn"] == 0.0 and result["plateau_reached"]


def test_transformation_strains_span_15_to_400_percent(family):
    thetas = [r["theta_T"] for r in family]
    assert thetas == sorted(thetas)  # grows as mu2 falls
    assert thetas[0] <= 0.15 and thetas[-1] >= 4.0
    for r in family:
        assert r["theta_T"] == pytest.approx(r["damaged_stretch"] - r["intact_stretch"])
        assert r["theta_T_over_theta_e"] == pytest.approx(r["theta_T"] / r["theta_e"])


def test_hysteresis_is_the_area_between_the_curves(family):
    for r in family:
        assert r["W_hys_area"] > 0
        assert r["W_hys_area"] == pytest.approx(r["W_hys_damage_integral"], rel=1e-4)
        assert r["W_hys_energy_balance"] == pytest.approx(r["W_hys_damage_integral"], rel=1e-4)
        # fully damaged: int_0^final dmg dxi * mu1/2 with the step's mean 1/2 over its span
        onset, final = r["damage_onset"], r["damage_final"]
        assert r["W_hys_damage_integral"] == pytest.approx(0.5 * (onset + final) / 2, rel=1e-9)


def test_partial_damage_hysteresis():
    """Turning inside the damage range: the loop still closes by the energy balance."""
    material = DNGel(second_network_modulus=0.05)
    onset, final = material.damage_onset_value, material.damage_final_value
    turn = law.uniaxial_stretch((onset + final) / 2)
    r = curve(material, UniaxialLoading(max_stretch=turn))
    assert 0 < r["damage_at_turn"] < 1
    assert r["W_hys_area"] == pytest.approx(r["W_hys_damage_integral"], rel=1e-4)


def test_no_damage_limit_is_neo_hookean_plus_yeoh():
    mu1, mu2, c2, c3 = 1.0, 0.05, 2.0, 0.05
    material = DNGel(second_network_modulus=mu2, damage_onset=1e6)  # dmg = 1 throughout
    r = curve(material, UniaxialLoading(max_stretch=3.0, points=501))
    assert r["W_hys_area"] == 0.0 and r["W_hys_damage_integral"] == 0.0
    assert r["W_hys_energy_balance"] == pytest.approx(0.0, abs=1e-4)
    assert r["yield_stress"] is None
    stretch = np.linspace(1.0, 3.0, 41)
    x = stretch**2 + 2 / stretch - 3
    closed = (stretch - stretch**-2) * (mu1 + mu2 * (1 + 2 * c2 * x + 3 * c3 * x**2))
    d = material.damage(law.uniaxial_invariant(stretch) - 3)
    assert np.all(d == 1.0)
    assert np.allclose(law.uniaxial_stress(stretch, d, mu1, mu2, c2, c3), closed, rtol=1e-13)


def test_stress_is_the_derivative_at_frozen_damage():
    """nominal_stress = dW/dF of d W1st + W2nd with d held fixed (finite differences)."""
    rng = np.random.default_rng(3)
    F = np.eye(3) + 0.3 * rng.standard_normal((3, 3))
    d, params = 0.4, (1.0, 0.05, 2.0, 0.05)

    def energy(G):
        return law.elastic_energy(np.sum(G * G), d, *params)

    numeric = np.zeros((3, 3))
    for i in range(3):
        for j in range(3):
            step = np.zeros((3, 3))
            step[i, j] = 1e-6
            numeric[i, j] = (energy(F + step) - energy(F - step)) / 2e-6
    assert np.allclose(law.nominal_stress(F, d, *params), numeric, rtol=1e-6, atol=1e-8)


def test_damage_step_and_ufl_agree():
    import ufl

    xs = np.linspace(0.0, 1.0, 23)
    for shape in ("linear", "cubic", "quintic"):
        d = law.damage(xs, 0.2, 0.6, shape)
        assert d[0] == 1.0 and d[-1] == 0.0 and np.all(np.diff(d) <= 0)
        inner = np.linspace(0.21, 0.59, 17)
        numeric = (
            law.damage(inner + 1e-7, 0.2, 0.6, shape) - law.damage(inner - 1e-7, 0.2, 0.6, shape)
        ) / 2e-7
        assert np.allclose(law.damage_slope(inner, 0.2, 0.6, shape), numeric, atol=1e-6)
        assert np.all(law.damage_slope(np.array([0.1, 0.7]), 0.2, 0.6, shape) == 0.0)
        for x in (0.1, 0.3, 0.5, 0.7):
            assert float(law.damage(ufl.as_ufl(x), 0.2, 0.6, shape)) == pytest.approx(
                float(law.damage(x, 0.2, 0.6, shape))
            )
            assert float(law.damage_slope(ufl.as_ufl(x), 0.2, 0.6, shape)) == pytest.approx(
                float(law.damage_slope(x, 0.2, 0.6, shape))
            )


def test_pressure_laws():
    """(5.10): p = -g ((1-phi)^4 + floor)/phi^2 (J - 1); the finite-K variant p = -g K (J-1)."""
    J, phi = 1.01, 0.3
    g = law.degradation(phi)
    material = DNGel()
    p = -g * ((1 - phi) ** 4 + material.compliance_floor) / phi**2 * (J - 1)
    h = 1e-7
    assert (material.pressure(J, p + h, phi) - material.pressure(J, p - h, phi)) / (
        2 * h
    ) == pytest.approx(0.0, abs=1e-6)
    assert law.degradation(0.0) == 1.0 and law.degradation(1.0) == 0.0
    assert law.pressure_term(J, 5.0, 1.0) == pytest.approx(-25.0 / (2 * 1e-6))  # floored
    finite = DNGel(pressure_law="finite_bulk", bulk_modulus=100.0)
    p = -g * 100.0 * (J - 1)
    assert (finite.pressure(J, p + h, phi) - finite.pressure(J, p - h, phi)) / (
        2 * h
    ) == pytest.approx(0.0, abs=1e-6)


@pytest.mark.parametrize("material", [{"kind": "dn_gel"}, {}, None])
def test_material_kind_may_be_left_out(material):
    case = case_from_dict({"scene": "uniaxial", "material": material})
    assert isinstance(case, CASE) and case.material == DNGel()


def test_wrong_material_kind_is_rejected():
    with pytest.raises(CaseError, match="material.kind"):
        case_from_dict({"scene": "uniaxial", "material": {"kind": "foam"}}, "c.yaml")


def test_case_file_end_to_end(tmp_path):
    out = tmp_path / "dnu"
    assert main(["run", str(CASE_FILE), "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "done" and summary["scene"] == "uniaxial"
    assert [c["second_network_modulus"] for c in summary["curves"]] == FIG_5_8
    low, high = summary["transformation_strain_range"]
    assert low <= 0.15 and high >= 4.0
    for c in summary["curves"]:
        assert c["yield_stress"] == pytest.approx(0.75, rel=0.02)
        assert c["W_hys_relative_difference"] < 1e-4
    for figure in summary["figures"]:
        png = out / figure["file"]
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_ufl_stress_is_ufl_diff_at_frozen_damage():
    """The 2D model's path: ufl.diff of d W1st + W2nd at fixed d equals nominal_stress."""
    import ufl
    from ufl.algorithms import expand_derivatives

    F = np.eye(3) + 0.1 * np.arange(9.0).reshape(3, 3) / 9
    params = (1.0, 0.05, 2.0, 0.05)
    Fv = ufl.variable(ufl.as_matrix(F.tolist()))
    W = law.elastic_energy(ufl.tr(Fv.T * Fv), 0.4, *params)
    S = expand_derivatives(ufl.diff(W, Fv))
    P = law.nominal_stress(Fv, 0.4, *params)
    expected = law.nominal_stress(F, 0.4, *params)
    for i in range(3):
        for j in range(3):
            assert float(S[i, j]) == pytest.approx(expected[i, j], rel=1e-12, abs=1e-14)
            assert float(P[i, j]) == pytest.approx(expected[i, j], rel=1e-12, abs=1e-14)
    material = DNGel()
    I1 = float(np.sum(F * F))
    for history in (0.0, 0.9 * material.damage_final_value):
        assert float(material.history_damage(ufl.as_ufl(I1), history)) == pytest.approx(
            float(material.history_damage(I1, history))
        )


@pytest.mark.parametrize("shape", ["linear", "cubic", "quintic"])
@pytest.mark.parametrize("ratio", [1.5, 3.0])
def test_calibration_holds_for_every_step(shape, ratio):
    for mu2 in (FIG_5_8[0], FIG_5_8[-1]):
        material = DNGel(second_network_modulus=mu2, damage_shape=shape, damage_final_ratio=ratio)
        peak = law.uniaxial_peak(
            1.0, *material.yeoh, material.damage_onset_value, material.damage_final_value, shape
        )
        assert peak[0] == pytest.approx(0.75, rel=1e-9)


def test_impossible_yield_is_a_case_error():
    with pytest.raises(CaseError, match="material.second_network_modulus: no dmg onset"):
        case_from_dict(
            {"scene": "uniaxial", "material": {"second_network_modulus": 50.0}}, "c.yaml"
        )
    case = case_from_dict(
        {"scene": "uniaxial", "material": {"second_network_modulus": 50.0, "damage_onset": 0.1}}
    )
    assert case.material.damage_onset_value == 0.1  # given: no calibration
