"""The homogenised continuum of the reduced strip (materials.continuum, measure.homogenise).

- The law's UFL density is its numpy energy, shear term included (assembled at a
  homogeneous F), and its lateral term is convex in r with the quadratic default.
- The mirror cell's lateral stiffness (measure.effective.lateral_stiffness) of a full
  rectangle is the bulk solid's mu + K stretch^2, and its lateral states
  (measure.effective.lateral_states) are the bulk solid's closed-form energy.
- Fitted to the bulk solid's closed-form curve, the law's own path holds W_eff, the stress
  and the lateral stretch at stretches the fit left out, the degree-6 law holds the
  energy off the path too, and its small-strain moduli are the solid's.
- Fitted to the shipped zigzag honeycomb's mirror cell (9 %, stretches 1-3.4), the law
  holds W_eff, the stress and the lateral stretch within the 0.5 % tolerance at the
  stretches it left out (checked here against the cell's numbers, not the fit's report).
- The mirror cell's shear modulus (measure.effective.shear_response) of a rectangle is
  the closed form mu t^2; the zigzag cell's is the same from the side and the top shear, and
  the fit holds g(s) within its tolerance; l and g continue past the knots as positive
  exponentials (C1), and a state with det F < 0 has no finite energy.
- Refused with what to change: a curve too coarse for its tolerance, a cell that is
  laterally unstable, an offset_limit that keeps no state on one side of the path.
- The default lateral term is several times the zigzag cell's lateral stiffness on its
  free path; fitted within |r| <= offset_limit it is the cell's; viscosity_factor
  multiplies the law's viscous fraction and nothing else.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from softfoam_app.case.loading import load_case
from softfoam_app.materials.closed_form import uniaxial_state
from softfoam_app.measure.homogenise import LATERAL_OFFSETS, FitError, fit_continuum

MU, K = 0.2, 200.0
SHIPPED = Path(__file__).resolve().parents[2] / "cases"


def bulk_energy(t, s):
    """The intact chapter-2 solid, pressure eliminated, at F = diag(t, s, 1)."""
    return MU / 2 * (t**2 + s**2 - 2) + K / 2 * (t * s - 1) ** 2


def closed_form_curve(stretches):
    states = [uniaxial_state(s, MU, K) for s in stretches]
    curve = {"stretch": list(stretches)}
    for key, name in (
        ("W_eff", "energy_density"),
        ("nominal_stress", "nominal_stress"),
        ("lateral_stretch", "lateral_stretch"),
    ):
        curve[key] = [st[name] for st in states]
    offsets = [0.0, *[r for r in LATERAL_OFFSETS if abs(r) <= 0.3]]
    curve["lateral_states"] = [
        sorted([r, bulk_energy(lx * np.exp(r), s)] for r in offsets)
        for s, lx in zip(stretches, curve["lateral_stretch"])
    ]
    return curve


GRID = 1.0 + 0.025 * np.arange(81)


@pytest.fixture(scope="module")
def bulk_fit():
    return fit_continuum(closed_form_curve(GRID))


@pytest.fixture(scope="module")
def zigzag_curve(tmp_path_factory):
    """The shipped honeycomb's mirror cell, stretches 1-3.4 in steps of 0.025 (about 4 s)."""
    from mpi4py import MPI

    from softfoam_app.geometry.cache import build_domain
    from softfoam_app.measure.effective import effective_energy_curve, mirror_rectangle

    case = load_case(
        SHIPPED / "honeycomb_zigzag.yaml", [f"mesh.cache_dir={tmp_path_factory.mktemp('m')}"]
    )
    cell = build_domain(case, MPI.COMM_WORLD, part="cell")
    _, _, width, height = mirror_rectangle(case.geometry)
    return effective_energy_curve(
        cell.mesh,
        cell.facet_tags,
        cell.markers,
        case.material,
        1.0 + 0.025 * np.arange(97),
        (width, height),
        lateral_offsets=LATERAL_OFFSETS,
        with_shear=True,
    )


def tagged_rectangle(width=2.0, height=3.0, n=(2, 3)):
    """A rectangle of bulk solid as a mirror cell: mesh, edge tags and their markers."""
    from dolfinx import mesh as dmesh
    from mpi4py import MPI

    msh = dmesh.create_rectangle(
        MPI.COMM_WORLD, [[0.0, 0.0], [width, height]], list(n), dmesh.CellType.triangle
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
    return msh, dmesh.meshtags(msh, 1, facets[order], values[order]), markers


def test_shear_modulus_of_a_rectangle_is_the_closed_form():
    # W = mu/2 (F:F - 3) + K/2 (J - 1)^2 (p eliminated): g = W_,C12C12 C11 C22 = K (1 - J) J,
    # which on the free path (S11 = mu + K (J - 1) J / t^2 = 0) is mu t^2.
    from softfoam_app.case.material import Foam
    from softfoam_app.measure.effective import effective_energy_curve

    msh, tags, markers = tagged_rectangle(2.0, 3.0)
    material = Foam()
    result = effective_energy_curve(
        msh, tags, markers, material, [1.0, 1.5, 2.5], (2.0, 3.0), with_shear=True
    )
    expected = material.shear_modulus * np.asarray(result["lateral_stretch"]) ** 2
    np.testing.assert_allclose(result["shear_modulus"], expected, rtol=1e-6)
    np.testing.assert_allclose(result["shear_modulus_top"], expected, rtol=1e-6)


def test_ufl_density_is_the_numpy_energy(bulk_fit):
    import ufl
    from dolfinx import fem
    from dolfinx import mesh as dmesh
    from mpi4py import MPI

    law = bulk_fit.law
    F = np.array([[0.7, 0.2], [0.1, 1.8]])
    C = F.T @ F
    t, s = np.sqrt(C[0, 0]), np.sqrt(C[1, 1])
    q = C[0, 1] ** 2 / (C[0, 0] * C[1, 1])
    expected = float(law.energy_at(t, s, q))
    assert expected == pytest.approx(
        float(law.energy_at(t, s)) + float(law.shear_modulus(s)) / 2 * q / (1 - q), rel=1e-14
    )
    msh = dmesh.create_unit_square(MPI.COMM_WORLD, 2, 2)
    form = fem.form(law.density(ufl.as_matrix(F.tolist())) * ufl.dx(msh))
    total = MPI.COMM_WORLD.allreduce(fem.assemble_scalar(form), op=MPI.SUM)
    assert total == pytest.approx(expected, rel=1e-12)


def test_no_finite_energy_at_negative_det_F(bulk_fit):
    import ufl
    from dolfinx import fem
    from dolfinx import mesh as dmesh
    from mpi4py import MPI

    from softfoam_app.models.kernels import JIT_OPTIONS

    # Through a field and with the models' compiler flags (a literal F2 is folded).
    msh = dmesh.create_unit_square(MPI.COMM_WORLD, 1, 1)
    u = fem.Function(fem.functionspace(msh, ("Lagrange", 1, (2,))))
    law = bulk_fit.law
    for F, finite in (([[0.7, 0.2], [0.1, 1.8]], True), ([[0.7, 0.2], [0.1, -1.8]], False)):
        A = np.asarray(F) - np.eye(2)  # the inverted F has the C of a state with J > 0
        u.interpolate(lambda x, A=A: A @ x[:2])
        density = law.density(ufl.Identity(2) + ufl.grad(u))
        form = fem.form(density * ufl.dx(msh), jit_options=JIT_OPTIONS)
        energy = MPI.COMM_WORLD.allreduce(fem.assemble_scalar(form), op=MPI.SUM)
        assert np.isfinite(energy) == finite


def test_positive_functions_continue_as_exponentials(bulk_fit):
    # l and g past the knots: ln l, ln g's tangent lines (C1 at the ends, positive, finite).
    law = bulk_fit.law
    last, first = law.knots[-1], law.knots[0]
    for s0 in (first, last):
        below, above = np.array([s0 - 1e-9]), np.array([s0 + 1e-9])
        for order in (0, 1):
            a, b = law.functions(below, order), law.functions(above, order)
            for name in ("l", "g", "w"):
                np.testing.assert_allclose(a[name], b[name], rtol=1e-6, atol=1e-8)
    far = np.array([last + 5.0, last + 20.0, 0.2])
    f = law.functions(far)
    assert np.all(f["l"] > 0) and np.all(np.isfinite(f["l"]))
    assert np.all(f["g"] > 0)
    assert np.all(np.isfinite(law.energy_at(f["l"] * 1.1, far, 0.3)))


def test_quadratic_lateral_term_is_convex_in_r(bulk_fit):
    law = bulk_fit.law
    s = np.full(7, 1.7)
    lx = law.functions(s)["l"]
    r = np.linspace(-2.0, 3.0, 7)
    W = law.energy_at(lx * np.exp(r), s)
    assert np.all(np.diff(W, 2) > 0)
    assert np.argmin(W) == np.argmin(np.abs(r))


def test_lateral_stiffness_of_a_rectangle_is_the_closed_form():
    from softfoam_app.case.material import Foam
    from softfoam_app.measure.effective import effective_energy_curve

    msh, tags, markers = tagged_rectangle()
    material = Foam()
    stretches = [1.0, 1.5, 2.0]
    result = effective_energy_curve(
        msh, tags, markers, material, stretches, (2.0, 3.0), with_lateral_stiffness=True
    )
    expected = [material.shear_modulus + material.bulk_modulus * s**2 for s in stretches]
    np.testing.assert_allclose(result["lateral_stiffness"], expected, rtol=1e-6)


def test_lateral_states_of_a_rectangle_are_the_closed_form():
    from softfoam_app.case.material import Foam
    from softfoam_app.measure.effective import effective_energy_curve

    msh, tags, markers = tagged_rectangle()
    result = effective_energy_curve(
        msh, tags, markers, Foam(), [1.0, 2.0], (2.0, 3.0), lateral_offsets=(-0.2, 0.1, 0.3)
    )
    for s, lx, rows in zip(result["stretch"], result["lateral_stretch"], result["lateral_states"]):
        r, W = np.asarray(rows).T
        np.testing.assert_allclose(r, [-0.2, 0.0, 0.1, 0.3])
        np.testing.assert_allclose(W, bulk_energy(lx * np.exp(r), s), rtol=1e-8)


@pytest.fixture(scope="module")
def bulk_fit6():
    return fit_continuum(closed_form_curve(GRID), offset_degree=6)


def test_bulk_solid_off_its_path(bulk_fit6):
    # Off the path the law interpolates its degree-6 polynomials between the knots the
    # uniaxial path chose: 0.4 % here, against K/2 (ts - 1)^2 with K = 1000 mu.
    law = bulk_fit6.law
    s = np.array([1.3, 2.05, 2.9])
    lx = law.functions(s)["l"]
    for r in (-0.25, 0.15, 0.3):
        t = lx * np.exp(r)
        np.testing.assert_allclose(law.energy_at(t, s), bulk_energy(t, s), rtol=5e-3)


def test_bulk_solid_path_and_moduli(bulk_fit6):
    law = bulk_fit6.law
    left_out = list(1.0 + 0.0125 * np.arange(1, 160, 2))
    exact = closed_form_curve(left_out)
    path = law.path(left_out)
    np.testing.assert_allclose(path["W"], exact["W_eff"], rtol=2e-3, atol=1e-6)
    np.testing.assert_allclose(path["nominal_stress"], exact["nominal_stress"], rtol=5e-3)
    np.testing.assert_allclose(path["lateral_stretch"], exact["lateral_stretch"], rtol=1e-3)
    moduli = law.small_strain_moduli()
    assert moduli["C11"] == pytest.approx(MU + K, rel=1e-3)
    # nu = K / (mu + K) = 0.999; the end slope of the lateral stretch is one-sided.
    assert moduli["C12"] / moduli["C11"] == pytest.approx(K / (MU + K), abs=5e-3)


def test_zigzag_honeycomb_within_tolerance(zigzag_curve):
    fit = fit_continuum(zigzag_curve, tolerance=0.005)
    law = fit.law
    s = np.asarray(zigzag_curve["stretch"])
    left_out = ~np.isin(s, law.knots)
    assert left_out.sum() > len(s) / 2
    f = law.functions(s[left_out])
    W = np.asarray(zigzag_curve["W_eff"])
    floor = 0.01 * np.abs(W).max()
    assert np.max(np.abs(f["w"] - W[left_out]) / np.maximum(np.abs(W[left_out]), floor)) < 0.005
    measured = np.asarray(zigzag_curve["lateral_stretch"])[left_out]
    assert np.max(np.abs(f["l"] - measured) / measured) < 0.005
    # The cell shrinks sideways to 0.16 at stretch 3: the law does too.
    assert float(law.path([3.0])["lateral_stretch"][0]) == pytest.approx(0.159, abs=0.002)


def test_zigzag_honeycomb_shear_modulus(zigzag_curve):
    # Measured by a small shear of the balanced cell: the side and the top shear give the
    # same g (the cell is frame-indifferent); the law holds it within the tolerance at the
    # stretches left out; at stretch 1 it is near the isotropic small-strain estimate, and
    # it peaks (4-6 times that) at stretch 1.3-1.4, where the cell's walls swing upright.
    g = np.asarray(zigzag_curve["shear_modulus"])
    np.testing.assert_allclose(zigzag_curve["shear_modulus_top"], g, rtol=1e-6)
    fit = fit_continuum(zigzag_curve, tolerance=0.005)
    law = fit.law
    s = np.asarray(zigzag_curve["stretch"])
    left_out = ~np.isin(s, law.knots)
    assert np.max(np.abs(law.shear_modulus(s[left_out]) / g[left_out] - 1)) < 0.005
    assert fit.errors["shear"]["shear_modulus"] < 0.005
    assert fit.shear["source"] == "measured"
    isotropic = fit_continuum({k: v for k, v in zigzag_curve.items() if k != "shear_modulus"})
    assert isotropic.shear["source"] == "isotropic estimate"
    estimate = float(isotropic.law.shear_modulus(1.0))
    assert g[0] == pytest.approx(estimate, rel=0.1)
    assert 1.2 < s[np.argmax(g)] < 1.5
    assert g.max() / g[0] > 4


def test_a_curve_too_coarse_is_refused(zigzag_curve):
    coarse = {key: zigzag_curve[key][::4] for key in zigzag_curve if key != "statistics"}
    with pytest.raises(FitError, match="finer stretch grid"):
        fit_continuum(coarse, tolerance=1e-4)


def test_a_laterally_unstable_cell_is_refused():
    curve = closed_form_curve(1.0 + 0.025 * np.arange(41))
    rows = curve["lateral_states"][20]
    middle = [W for r, W in rows if r == 0.0][0]
    curve["lateral_states"][20] = [[r, 2 * middle - W] for r, W in rows]  # a maximum
    with pytest.raises(FitError, match="laterally unstable .* at stretch 1.5"):
        fit_continuum(curve)


def test_a_cell_that_buckles_in_shear_is_refused_with_where_and_the_key_to_change():
    curve = closed_form_curve(1.0 + 0.025 * np.arange(41))
    g = np.full(41, 0.1)
    g[[30, 33]] = [-1e-4, 0.0]  # stretches 1.75 and 1.825
    curve["shear_modulus"] = list(g)
    with pytest.raises(FitError, match=r"stretch 1\.75-1\.825 \(2 of 41 .*max_stretch < 1\.75"):
        fit_continuum(curve)


def test_offset_limit_gives_the_cells_lateral_stiffness_on_its_path(zigzag_curve):
    # The default quadratic is a least-squares fit over every offset (-0.05 to 1.5 on this
    # cell), where the cell stiffens several-fold: on the path it is too stiff, and the
    # fit says so. Fitted within |r| <= 0.1 it is the cell's (checked here against the
    # cell's own states at r = -0.05, +0.05, not the fit's report).
    def ratio(law):
        out = []
        for s, lx, rows in zip(
            zigzag_curve["stretch"],
            zigzag_curve["lateral_stretch"],
            zigzag_curve["lateral_states"],
        ):
            r, W = np.asarray(rows).T
            near = np.isin(np.round(r, 6), [-0.05, 0.05])
            base = W[np.argmin(np.abs(r))]
            cell = np.mean((W[near] - base) / r[near] ** 2)
            t = lx * np.exp(r[near])
            model = law.energy_at(t, np.full(t.shape, s)) - law.energy_at(np.array([lx]), s)
            out.append(np.mean(model / r[near] ** 2) / cell)
        return np.asarray(out)

    default = fit_continuum(zigzag_curve)
    near_path = fit_continuum(zigzag_curve, offset_limit=0.1)
    assert ratio(default.law).min() > 2.0
    assert np.all(np.abs(ratio(near_path.law) - 1) < 0.3)
    np.testing.assert_allclose(
        near_path.errors["lateral"]["stiffness_ratio"],
        [ratio(near_path.law).min(), ratio(near_path.law).max()],
        rtol=1e-6,
    )
    assert near_path.law.offset_range == (-0.05, 0.1)
    # The path itself does not change.
    s = np.linspace(1.1, 3.3, 9)
    np.testing.assert_allclose(near_path.law.path(s)["W"], default.law.path(s)["W"], rtol=1e-12)


def test_an_offset_limit_inside_the_nearest_states_is_refused(bulk_fit):
    with pytest.raises(FitError, match=r"offset_limit \(0.01\).*raise it to 0.05"):
        fit_continuum(closed_form_curve(GRID), offset_limit=0.01)


def test_viscosity_factor_multiplies_the_continuums_viscous_fraction():
    curve = closed_form_curve(GRID)
    curve["viscous_fraction"] = list(0.2 + 0.05 * (GRID - 1.0))
    one, two = fit_continuum(curve), fit_continuum(curve, viscosity_factor=2.0)
    s = np.linspace(1.0, 3.0, 11)
    np.testing.assert_allclose(two.law.functions(s)["v"], 2 * one.law.functions(s)["v"], rtol=1e-12)
    # The fit error is that of the measured fraction, the factor recorded beside it.
    assert (
        two.errors["viscosity"]["viscous_fraction"] == one.errors["viscosity"]["viscous_fraction"]
    )
    assert two.errors["viscosity"]["factor"] == 2.0


def test_ufl_law_is_the_numpy_law_on_every_piece():
    """The UFL density and viscous fraction equal the numpy law's at states on every piece
    of s (below the first knot, each interval, above the last) and on both sides of the
    offset range, with shear: one cell's F each (P1, constant in a cell)."""
    import ufl
    from dolfinx import fem
    from dolfinx import mesh as dmesh
    from mpi4py import MPI

    from softfoam_app.materials.continuum import CellLaw
    from softfoam_app.models.kernels import JIT_OPTIONS

    knots = (1.0, 1.3, 1.7, 2.2, 2.6)
    law = CellLaw(
        knots=knots,
        energy=(0.0, 0.02, 0.07, 0.15, 0.22),
        stress=(0.0, 0.12, 0.13, 0.17, 0.19),
        lateral=(1.0, 0.93, 0.86, 0.8, 0.77),
        lateral_slope=(-0.3, -0.2, -0.15, -0.1, -0.05),
        offsets=((0.05, 0.01), (0.06, 0.012), (0.08, -0.01), (0.1, 0.02), (0.12, 0.0)),
        offset_slopes=((0.0, 0.0), (0.02, 0.01), (0.05, 0.0), (0.04, 0.01), (0.02, 0.0)),
        offset_range=(-0.1, 0.15),
        shear=(0.01, 0.012, 0.02, 0.03, 0.035),
        shear_slope=(0.004, 0.01, 0.03, 0.02, 0.01),
        viscosity=(0.09, 0.12, 0.3, 0.5, 0.6),
        viscosity_slope=(0.1, 0.3, 0.5, 0.3, 0.1),
    )
    msh = dmesh.create_rectangle(MPI.COMM_SELF, [[0.0, 0.0], [1.0, 1.0]], [24, 2])
    u = fem.Function(fem.functionspace(msh, ("Lagrange", 1, (2,))))
    # s from 0.8 to 3.0 along x, t from 0.4 to 1.2 (r from about -0.8 to 0.4), J > 0
    u.interpolate(
        lambda x: np.stack([0.05 * np.sin(8 * x[0]) - 0.2 * x[0], (2.2 * x[0] - 0.2) * x[1]])
    )
    F2 = ufl.Identity(2) + ufl.grad(u)
    point = np.array([[1 / 3, 1 / 3]])
    cells = np.arange(msh.topology.index_map(2).size_local, dtype=np.int32)

    def at_cells(expression):
        compiled = fem.Expression(expression, point, jit_options=JIT_OPTIONS)
        return compiled.eval(msh, cells).reshape(len(cells), -1)

    F = at_cells(F2).reshape(-1, 2, 2)
    C = np.einsum("nki,nkj->nij", F, F)
    t, s = np.sqrt(C[:, 0, 0]), np.sqrt(C[:, 1, 1])
    q = C[:, 0, 1] ** 2 / (C[:, 0, 0] * C[:, 1, 1])
    r = np.log(t / law.functions(s)["l"])
    pieces = np.searchsorted(np.array(knots), s, side="right")
    assert set(pieces) == set(range(len(knots) + 1))  # every piece visited
    assert r.min() < law.offset_range[0] and r.max() > law.offset_range[1]
    assert np.abs(q).max() > 1e-3
    np.testing.assert_allclose(
        at_cells(law.density(F2))[:, 0], law.energy_at(t, s, q), rtol=1e-12, atol=1e-14
    )
    np.testing.assert_allclose(
        at_cells(law.viscosity_fraction(F2))[:, 0], law.functions(s)["v"], rtol=1e-12
    )
