"""benchmarks/strip_size.py: the tangent modulus of the uncracked solid and the table."""

import pytest

from benchmarks import strip_size
from softfoam_app.case.loading import case_from_dict


def _bulk_case(mu=0.2, K=200.0):
    return case_from_dict(
        {
            "name": "t",
            "geometry": {"kind": "bulk_strip"},
            "material": {"shear_modulus": mu, "bulk_modulus": K},
            "mesh": {},
            "solver": {},
            "output": {},
            "loading": {"hold_stretches": [1.5]},
        }
    )


@pytest.mark.parametrize("stretch", [1.2, 1.5, 2.0])
def test_tangent_modulus_of_the_solid_is_the_incompressible_closed_form(stretch):
    # Plane-strain uniaxial tension of an incompressible neo-Hookean solid: nominal stress
    # mu (l - l^-3), tangent mu (1 + 3 l^-4); K = 1000 mu is incompressible to 0.2 %.
    mu = 0.2
    (tangent,) = strip_size.tangent_moduli(_bulk_case(mu, 1000 * mu), [stretch])
    assert tangent == pytest.approx(mu * (1 + 3 * stretch**-4), rel=3e-3)


def test_table_has_a_row_per_fitted_level():
    runs = [
        {
            "folder": "a",
            "height": 20.0,
            "gamma_0": 2.0,
            "levels": [
                {
                    "stretch": 1.8,
                    "G": 3.2,
                    "G_released": None,
                    "crack_energy": None,
                    "v": 0.9,
                    "tangent_modulus": 0.25,
                    "length": 8.0,
                    "height_over_length": 2.5,
                },
                {
                    "stretch": 1.9,
                    "G": 3.6,
                    "G_released": 3.5,
                    "crack_energy": 2.5,
                    "v": 1.4,
                    "tangent_modulus": 0.24,
                    "length": 8.3,
                    "height_over_length": 2.4,
                },
            ],
        }
    ]
    lines = strip_size.table(runs).splitlines()
    assert len(lines) == 4
    assert "| a | 20.0 | 2.0000 | 1.8000 | 3.2000 | - | - |" in lines[2]
    assert "| 3.5000 | 2.5000 |" in lines[3] and lines[3].endswith("| 2.40 |")
