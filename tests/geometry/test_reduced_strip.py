"""The reduced strip's model (FoamModel with a continuum law): each energy over its own
cells. At a homogeneous state F = diag(t, s) the strain energy is the lattice's density
over the lattice's cells plus the law's W(t, s) times the continuum's area, and the
residual is finite. The fit measures the continuum's viscous fraction f(s), which falls
with the stretch as the walls swing upright.

The coupling against the resolved lattice: the tiny 5 x 3 strip, pre-cracked, ramped to a
stretch of 2 (no wall breaks): the reduced strip's strain energy lies within 3 % of the
fully resolved strip's with 1 resolved row, closer with 2 (measured 2026-12-22: -2.7 % and
-1.7 %). A tie that carried no load, or a continuum of the wrong stiffness, misses by far
more (the far field alone is a third of the energy per row). A band that starts one cell
behind the pre-crack's tip (geometry.resolved_behind, the pre-cracked band before it left
out) gives the same strain energy after the ramp within 1 % (measured -0.1 %) with fewer
dofs. The armchair's band, which ends off its mirror lines (they run along walls), on the
line through the slanted walls' midpoints, holds its 6 x 4 strip's strain energy within
2 % with 1 and 2 resolved rows. A continuum whose elements grow away from the band
(mesh.continuum_growth) holds the uniform continuum's strain energy after the ramp on a
taller strip within 0.5 % with fewer cells; one that starts to grow only past the
continuum's top (mesh.continuum_growth_from) is the uniform mesh, cell for cell, and one
that starts halfway has as many cells as lie between the two."""

from __future__ import annotations

import numpy as np
import pytest
import ufl
from conftest import tiny_honeycomb
from dolfinx import fem
from mpi4py import MPI

from softfoam_app.geometry.cache import build_domain
from softfoam_app.geometry.lattice_layout import CONTINUUM_TAG, SOLID_TAG
from softfoam_app.measure.homogenise import fit_for_case
from softfoam_app.models.foam import FoamModel
from softfoam_app.solve.integrator import TimeIntegrator


@pytest.fixture(scope="module")
def reduced(tmp_path_factory):
    case = tiny_honeycomb(
        tmp_path_factory.mktemp("meshes"),
        [
            "geometry.cells_y=2",
            "geometry.resolved_rows=1",
            "geometry.continuum.max_stretch=1.5",
            "geometry.continuum.stretch_step=0.025",
            "loading.hold_stretches=[1.4]",
        ],
    )
    fit = fit_for_case(case, [1.4], MPI.COMM_WORLD)
    return FoamModel(build_domain(case), case, fit.law), fit.law


def total(form):
    return MPI.COMM_WORLD.allreduce(fem.assemble_scalar(fem.form(form)), op=MPI.SUM)


def test_each_energy_over_its_own_cells(reduced):
    model, law = reduced
    s = 1.3
    t = float(law.functions([s])["l"][0])
    model.w.x.array[:] = 0.0
    model.w.sub(model.fields["u"]).interpolate(
        lambda x: np.vstack([(t - 1) * x[0], (s - 1) * x[1]])
    )
    model.w.x.array[model.phi_dofs] = 1.0
    model.w.x.scatter_forward()
    dx = ufl.Measure("dx", domain=model.mesh, subdomain_data=model.domain.cell_tags)
    lattice = total(model.strain_density * dx(SOLID_TAG))
    area = total(fem.Constant(model.mesh, 1.0) * dx(CONTINUUM_TAG))
    assert area > 0
    expected = lattice + float(law.energy_at(t, s)) * area
    strain = MPI.COMM_WORLD.allreduce(fem.assemble_scalar(model.strain_energy_form), op=MPI.SUM)
    assert strain == pytest.approx(expected, rel=1e-10)
    b = fem.assemble_vector(fem.form(model.residual))
    assert np.all(np.isfinite(b.array))


def test_continuum_viscosity_is_the_measured_fraction(reduced):
    _, law = reduced
    assert law.viscosity, "the fit measures f(s)"
    f = law.functions([1.0, 1.4])["v"]
    assert f[0] > f[1] > 0


RAMP_STRETCH = 2.0


def ramped_strain_energy(cache_dir, rows, extra=(), dofs=None):
    """The tiny strip of 3 rows (rows resolved, None: all) at the end of its loading ramp;
    (strain energy, crack energy). dofs: a list the model's dof count is appended to."""
    overrides = ["geometry.cells_y=3", f"loading.hold_stretches=[{RAMP_STRETCH}]", *extra]
    if rows is not None:
        overrides += [
            f"geometry.resolved_rows={rows}",
            f"geometry.continuum.max_stretch={RAMP_STRETCH + 0.2}",
            "geometry.continuum.stretch_step=0.025",
        ]
    case = tiny_honeycomb(cache_dir, overrides)
    law = fit_for_case(case, [RAMP_STRETCH], MPI.COMM_WORLD).law if rows else None
    model = FoamModel(build_domain(case), case, law)
    if dofs is not None:
        dofs.append(model.num_dofs())
    integrator = TimeIntegrator(model)
    model.initial_state()
    integrator.reset()
    t, ramp = 0.0, case.loading.ramp_time
    while t < ramp - 1e-12:
        t, _ = integrator.advance(t, RAMP_STRETCH, ramp)
    return model.assemble_scalar(model.strain_energy_form), model.assemble_scalar(
        model.crack_energy_form
    )


def test_the_coupling_against_the_resolved_strip(tmp_path_factory):
    cache = tmp_path_factory.mktemp("ramp_meshes")
    resolved, crack = ramped_strain_energy(cache, None)
    reduced = [ramped_strain_energy(cache, rows) for rows in (1, 2)]
    # the same pre-crack in each, no wall broken: the comparison is of the intact tie
    assert all(c == pytest.approx(crack, rel=0.005) for _, c in reduced)
    errors = [e / resolved - 1 for e, _ in reduced]
    assert all(abs(e) < 0.03 for e in errors), errors
    assert abs(errors[1]) < abs(errors[0]), errors


def test_a_band_that_starts_behind_the_precrack_tip(tmp_path_factory):
    cache = tmp_path_factory.mktemp("behind_meshes")
    longer = ["geometry.cells_x=8", "geometry.precrack_cells=4"]
    dofs = []
    whole, _ = ramped_strain_energy(cache, 1, longer, dofs)
    behind, _ = ramped_strain_energy(cache, 1, [*longer, "geometry.resolved_behind=1"], dofs)
    assert behind == pytest.approx(whole, rel=0.01)
    assert dofs[1] < 0.8 * dofs[0], dofs


def test_the_armchair_band_edge_through_the_walls_midpoints(tmp_path_factory):
    # The armchair's horizontal mirror lines run along walls: a band ending on one loaded
    # the continuum through bent walls (measured 2026-12-23: -11.3 % strain energy with 1
    # resolved row, the ramp stopped at t = 0.71 with 2). Ending on the line through the
    # slanted walls' midpoints, where they carry no moment: -1.0 % and -0.7 %.
    cache = tmp_path_factory.mktemp("armchair_meshes")
    armchair = [
        "geometry.kind=honeycomb_armchair",
        "geometry.half_model=false",
        "geometry.cells_x=6",
        "geometry.cells_y=4",
        "geometry.precrack_cells=2",
    ]
    resolved, _ = ramped_strain_energy(cache, None, armchair)
    errors = [ramped_strain_energy(cache, rows, armchair)[0] / resolved - 1 for rows in (1, 2)]
    assert all(abs(e) < 0.02 for e in errors), errors


@pytest.fixture(scope="module")
def graded_cache(tmp_path_factory):
    """One mesh cache for the graded strips: the uniform and graded meshes are made once."""
    return tmp_path_factory.mktemp("graded_meshes")


# 6 rows, 1 resolved (the graded tests' strip)
TALLER = ["geometry.cells_x=8", "geometry.cells_y=6", "geometry.precrack_cells=3"]


def test_a_graded_continuum_holds_the_uniform_one(graded_cache):
    # 6 rows, 1 resolved: a continuum 5 rows tall, its elements a cell wide at the band's
    # edge, then growing by 0.3 per unit distance (the ramp loads it with the pre-crack's
    # field about the tip, which a coarser continuum resolves less finely).
    cache = graded_cache
    dofs = []
    uniform, _ = ramped_strain_energy(cache, 1, TALLER, dofs)
    graded, _ = ramped_strain_energy(cache, 1, [*TALLER, "mesh.continuum_growth=0.3"], dofs)
    assert dofs[1] < dofs[0], dofs
    assert graded == pytest.approx(uniform, rel=0.005)


def test_growth_from_keeps_cell_wide_elements_by_the_band(graded_cache):
    # the strip of the test above (its uniform and graded meshes cached)
    taller = [*TALLER, "geometry.resolved_rows=1"]

    def cells(*extra):
        mesh = build_domain(tiny_honeycomb(graded_cache, [*taller, *extra])).mesh
        return mesh.topology.index_map(mesh.topology.dim).size_global

    uniform = cells()
    graded = cells("mesh.continuum_growth=0.3")
    # past the strip's top (6 rows of 6.3 r): nothing grows
    assert cells("mesh.continuum_growth=0.3", "mesh.continuum_growth_from=40") == uniform
    halfway = cells("mesh.continuum_growth=0.3", "mesh.continuum_growth_from=6.3")
    assert graded < halfway < uniform, (graded, halfway, uniform)
