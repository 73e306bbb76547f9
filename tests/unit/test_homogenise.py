"""The homogenised continuum of the reduced strip (materials.continuum, measure.homogenise).

- The law's derivatives are those of its energy (finite differences), and its UFL density
  is the same energy (assembled over a unit square at a homogeneous F).
- The mirror cell's lateral stiffness (measure.effective.lateral_stiffness) of a full
  rectangle is the bulk solid's mu + K stretch^2, and a fit given it still recovers the
  solid.
- Fitted to the bulk solid's closed-form uniaxial curve the fit recovers the solid's own
  coefficients (mu/2 (a + a b + 2 b) + K/2 b^2) and every other term vanishes.
- Fitted to the tiny honeycomb's mirror cell up to stretch 2 (degree 4), the law's own
  uniaxial path, followed by continuation from stretch 1, holds W_eff within 0.5 % over
  stretches 1.2-2 (checked here against the cell's numbers, not the fit's own report).
- A fit that misses (degree 4 to stretch 2.6: a few per cent), and one whose law is
  laterally unstable at the cell's states (degree 4 to stretch 1.6), are refused with what
  to change.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import tiny_honeycomb

from softfoam_app.materials import continuum
from softfoam_app.materials.closed_form import uniaxial_state
from softfoam_app.measure.homogenise import FitError, fit_continuum, terms_of_degree

MU, K = 0.2, 200.0
KEYS = ("stretch", "W_eff", "nominal_stress", "lateral_stretch")


def closed_form_curve(stretches):
    states = [uniaxial_state(s, MU, K) for s in stretches]
    return {
        "stretch": list(stretches),
        **{
            key: [st[name] for st in states]
            for key, name in (
                ("W_eff", "energy_density"),
                ("nominal_stress", "nominal_stress"),
                ("lateral_stretch", "lateral_stretch"),
            )
        },
    }


@pytest.fixture(scope="module")
def honeycomb_cell(tmp_path_factory):
    """The tiny honeycomb's mirror cell, stretches 1-3.6 in steps of 0.05 (about 1 s)."""
    from softfoam_app.measure.effective import effective_energies_at

    case = tiny_honeycomb(tmp_path_factory.mktemp("meshes"))
    curve = effective_energies_at(case, list(np.round(np.arange(1.0, 3.601, 0.05), 6)))
    return {key: np.asarray(curve[key]) for key in KEYS}


def up_to(curve, top):
    keep = curve["stretch"] <= top + 1e-9
    return {key: list(curve[key][keep]) for key in KEYS}


def test_partials_are_derivatives_of_the_energy():
    rng = np.random.default_rng(3)
    coefficients = {term: float(rng.normal()) for term in terms_of_degree(3)}
    lx, ly, h = rng.uniform(0.5, 1.5, 20), rng.uniform(0.8, 2.5, 20), 1e-6

    def W(x, y):
        return continuum.energy(x / y + y / x - 2, x * y - 1, coefficients)

    q = continuum.partials(lx, ly, coefficients)
    np.testing.assert_allclose(q["W"], W(lx, ly), rtol=1e-13)
    np.testing.assert_allclose(
        q["W_lx"], (W(lx + h, ly) - W(lx - h, ly)) / (2 * h), rtol=1e-6, atol=1e-8
    )
    np.testing.assert_allclose(
        q["W_ly"], (W(lx, ly + h) - W(lx, ly - h)) / (2 * h), rtol=1e-6, atol=1e-8
    )
    h = 1e-4
    np.testing.assert_allclose(
        q["W_lxlx"], (W(lx + h, ly) - 2 * W(lx, ly) + W(lx - h, ly)) / h**2, rtol=1e-5, atol=1e-5
    )


@pytest.mark.parametrize("degree", [2, 3])
def test_recovers_the_bulk_solid(degree):
    curve = closed_form_curve(np.linspace(1.0, 3.0, 21))
    fit = fit_continuum(curve, degree=degree)
    expected = continuum.bulk_solid(MU, K)
    assert fit.coefficients[(1, 0)] == pytest.approx(MU / 2, rel=1e-9)
    assert fit.coefficients[(0, 2)] == pytest.approx(K / 2, rel=1e-9)
    # Every term to within 1e-9 of W at the largest stretch, on the states it was fitted to
    # (b = J - 1 stays of order mu/K here, so a b^3 coefficient is weakly determined).
    lx, ly = np.asarray(curve["lateral_stretch"]), np.asarray(curve["stretch"])
    a, b = lx / ly + ly / lx - 2, lx * ly - 1
    for (i, j), k in fit.coefficients.items():
        size = np.max(np.abs(a**i * b**j))
        assert abs(k - expected.get((i, j), 0.0)) * size <= 1e-9 * max(curve["W_eff"]), (i, j)
    assert fit.errors["uniaxial"]["W_eff"] < 1e-10
    assert fit.errors["uniaxial"]["lateral_stretch"] < 1e-12
    assert fit.shear_modulus == pytest.approx(MU)


def test_tiny_honeycomb_within_half_a_percent(honeycomb_cell):
    curve = up_to(honeycomb_cell, 2.0)
    fit = fit_continuum(curve, degree=4, error_range=(1.2, 2.0))
    s = np.asarray(curve["stretch"])
    own = fit.path(s)  # continuation from stretch 1, independent of the fit's report
    inside = s >= 1.2 - 1e-9
    relative = np.abs(own["W"] - curve["W_eff"]) / np.asarray(curve["W_eff"])
    assert relative[inside].max() <= 0.005
    assert relative[inside].max() == pytest.approx(fit.errors["uniaxial"]["W_eff"])
    assert np.abs(own["lateral_stretch"] - curve["lateral_stretch"])[inside].max() < 2e-3
    json.dumps(fit.summary())  # summary.json can record it


def test_a_fit_that_misses_is_refused(honeycomb_cell):
    # Degree 4 to stretch 2.6: a stable law whose own path misses W_eff by a few per cent.
    with pytest.raises(FitError, match=r"misses W_eff by [0-9.]+ %.*raise the degree"):
        fit_continuum(up_to(honeycomb_cell, 2.6), degree=4, error_range=(1.2, 2.6))


def test_a_laterally_unstable_fit_is_refused(honeycomb_cell):
    # Degree 4 on the tiny honeycomb up to 1.6 matches W and the stress, but the cell's
    # states are not lateral minima of the law (d2W/dlx2 <= 0 at most of them).
    with pytest.raises(FitError, match="laterally unstable"):
        fit_continuum(up_to(honeycomb_cell, 1.6), degree=4, error_range=(1.2, 1.6))


def test_curve_without_the_undeformed_state_is_refused():
    curve = closed_form_curve([1.1, 1.5, 2.0, 2.5])
    with pytest.raises(ValueError, match="stretch 1"):
        fit_continuum(curve)


def test_lateral_stiffness_of_a_rectangle_is_the_closed_form():
    from dolfinx import mesh as dmesh
    from mpi4py import MPI

    from softfoam_app.case.material import Foam
    from softfoam_app.measure.effective import effective_energy_curve

    width, height = 2.0, 3.0
    msh = dmesh.create_rectangle(
        MPI.COMM_WORLD, [[0.0, 0.0], [width, height]], [2, 3], dmesh.CellType.triangle
    )
    where = {
        "left": lambda x: np.isclose(x[0], 0.0),
        "right": lambda x: np.isclose(x[0], width),
        "bottom": lambda x: np.isclose(x[1], 0.0),
        "top": lambda x: np.isclose(x[1], height),
    }
    markers = {name: k + 1 for k, name in enumerate(where)}
    found = [(dmesh.locate_entities_boundary(msh, 1, f), markers[k]) for k, f in where.items()]
    facets = np.concatenate([f for f, _ in found])
    values = np.concatenate([np.full(f.size, v, dtype=np.int32) for f, v in found])
    order = np.argsort(facets)
    tags = dmesh.meshtags(msh, 1, facets[order], values[order])
    material = Foam()
    mu, k = material.shear_modulus, material.bulk_modulus
    stretches = [1.0, 1.5, 2.0]
    result = effective_energy_curve(
        msh, tags, markers, material, stretches, (width, height), with_lateral_stiffness=True
    )
    expected = [mu + k * s**2 for s in stretches]
    np.testing.assert_allclose(result["lateral_stiffness"], expected, rtol=1e-6)


def test_fit_with_the_lateral_stiffness_recovers_the_bulk_solid():
    s = np.linspace(1.0, 3.0, 21)
    curve = closed_form_curve(s)
    curve["lateral_stiffness"] = list(MU + K * s**2)
    fit = fit_continuum(curve, degree=2)
    assert fit.coefficients[(1, 0)] == pytest.approx(MU / 2, rel=1e-9)
    assert fit.coefficients[(0, 2)] == pytest.approx(K / 2, rel=1e-9)
    assert fit.errors["uniaxial"]["lateral_stiffness"] < 1e-10


def test_ufl_density_is_the_numpy_energy():
    import ufl
    from dolfinx import fem
    from dolfinx import mesh as dmesh
    from mpi4py import MPI

    coefficients = {(1, 0): 0.1, (0, 1): 0.2, (1, 1): 0.1, (0, 2): 100.0, (2, 1): -0.3}
    lx, ly = 0.8, 1.7
    msh = dmesh.create_unit_square(MPI.COMM_WORLD, 2, 2)
    F2 = ufl.as_matrix([[lx, 0.0], [0.0, ly]])
    area = fem.assemble_scalar(fem.form(continuum.density(F2, coefficients) * ufl.dx(msh)))
    total = MPI.COMM_WORLD.allreduce(area, op=MPI.SUM)
    assert total == pytest.approx(float(continuum.partials(lx, ly, coefficients)["W"]), rel=1e-12)
