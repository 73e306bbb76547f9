"""benchmarks/far_field_stretch.py on a closed-form structure: a linear cell,
W = W(1) + E0 (lambda - 1)^2 / 2, whose far field solves G = E0 e^2 H / 2."""

import json

import numpy as np
import pytest

from benchmarks import far_field_stretch

E0, W1 = 2.0e-3, -1.0e-5


def linear_curve(tmp_path, stiffening=0.0):
    stretch = np.linspace(1.0, 3.0, 2001)
    e = stretch - 1.0
    # nominal stress E0 e (1 + stiffening e): its slope is the tangent modulus
    W = W1 + E0 * (e**2 / 2 + stiffening * e**3 / 3)
    tangent = E0 * (1 + 2 * stiffening * e)
    path = tmp_path / "curve.json"
    path.write_text(
        json.dumps(
            {
                "stretch": stretch.tolist(),
                "W_eff": W.tolist(),
                "tangent_modulus": tangent.tolist(),
                "initial_modulus": E0,
            }
        )
    )
    return far_field_stretch.load_curve(path)


def test_far_field_of_a_linear_cell_is_the_closed_form(tmp_path):
    curve = linear_curve(tmp_path)
    gamma, height = 0.5, 1000.0
    got = far_field_stretch.far_field(curve, gamma, height)
    e = np.sqrt(2 * gamma / (E0 * height))  # the prestress W(1) is not part of G
    assert got["stretch"] == pytest.approx(1 + e, abs=1e-6)
    assert got["E_t_over_E0"] == pytest.approx(1.0)
    assert got["tip_length"] == pytest.approx(gamma / E0)
    assert got["H_over_gamma_E0"] == pytest.approx(height * E0 / gamma)
    assert far_field_stretch.far_field(curve, gamma, 1e-3)["stretch"] is None  # past the curve


def test_linear_range_finds_where_the_tangent_departs(tmp_path):
    # E_t / E0 = 1 + 2 k e departs by d at e = d / (2 k)
    curve = linear_curve(tmp_path, stiffening=5.0)
    assert far_field_stretch.linear_range(curve, 0.1) == pytest.approx(1.01, abs=1e-6)
    assert far_field_stretch.linear_range(curve, 0.5) == pytest.approx(1.05, abs=1e-6)
