"""benchmarks/continuum_offsets.py: the error of the lateral term off the path, and its
convexity, on a closed form that a polynomial in r holds and one that it cannot."""

import numpy as np

from benchmarks.continuum_offsets import convex_off_path, offset_errors
from softfoam_app.materials.closed_form import uniaxial_state
from softfoam_app.measure.homogenise import LATERAL_OFFSETS, curve_arrays, fit_continuum

MU, K = 0.2, 200.0
GRID = 1.0 + 0.025 * np.arange(41)


def curve(energy):
    """The bulk solid's free path, and the cell held off it with energy(t, s)."""
    states = [uniaxial_state(s, MU, K) for s in GRID]
    lateral = [st["lateral_stretch"] for st in states]
    return {
        "stretch": list(GRID),
        "W_eff": [st["energy_density"] for st in states],
        "nominal_stress": [st["nominal_stress"] for st in states],
        "lateral_stretch": lateral,
        "lateral_states": [
            sorted([r, energy(lx * np.exp(r), s)] for r in (0.0, *LATERAL_OFFSETS))
            for s, lx in zip(GRID, lateral)
        ],
    }


def bulk(t, s):
    return MU / 2 * (t**2 + s**2 - 2) + K / 2 * (t * s - 1) ** 2


def test_a_polynomial_law_holds_the_bulk_solid_off_its_path():
    data = curve(bulk)
    fit = fit_continuum(data, offset_degree=6)
    assert offset_errors(fit.law, curve_arrays(data)) < 0.05
    assert convex_off_path(fit.law, curve_arrays(data))


def test_a_cell_that_locks_far_off_its_path_is_missed_by_any_quadratic():
    # Soft up to r = 0.8, then far stiffer (a folded wall straightened): the quadratic
    # fitted near the path has the cell's stiffness there and misses the far states by
    # nearly all of their energy; the one fitted over every offset is many times stiffer
    # than the cell on the path.
    def locking(t, s):
        r = np.log(t / uniaxial_state(s, MU, K)["lateral_stretch"])
        return (
            uniaxial_state(s, MU, K)["energy_density"] + 1e-4 * r**2 + np.maximum(r - 0.8, 0) ** 3
        )

    data = curve(locking)
    near = fit_continuum(data, offset_limit=0.1)
    assert offset_errors(near.law, curve_arrays(data)) > 0.9
    assert np.allclose(near.errors["lateral"]["stiffness_ratio"], 1.0, atol=1e-6)
    everywhere = fit_continuum(data)
    assert everywhere.errors["lateral"]["stiffness_ratio"][0] > 10
